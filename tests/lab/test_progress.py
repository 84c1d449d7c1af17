"""The sweep's progress bar: shown on a terminal, silent otherwise."""

import io

from rhtn.lab.progress import progress_bar


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_progress_bar_shows_done_total_and_rate_on_a_terminal():
    stream = _Terminal()
    with progress_bar(50, 10, stream=stream, desc="episodes") as bar:
        bar.update(40)
    text = stream.getvalue()
    assert "episodes" in text and "50/50" in text and "ep/s" in text


def test_progress_bar_is_silent_when_the_stream_is_not_a_terminal():
    stream = io.StringIO()
    with progress_bar(50, 0, stream=stream) as bar:
        bar.update(50)
    assert stream.getvalue() == ""

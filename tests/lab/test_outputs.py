"""check_outputs: every path a command writes is checked before any is written."""

from __future__ import annotations

import pytest

from rhtn.errors import ConfigError
from rhtn.lab.outputs import check_outputs


def test_absent_files_and_folders_under_a_writable_folder_pass(tmp_path):
    check_outputs([tmp_path / "a" / "b.txt"], [tmp_path / "c" / "d"])


def test_a_folder_where_a_file_goes_is_refused(tmp_path):
    (tmp_path / "REPORT.md").mkdir()
    with pytest.raises(ConfigError, match=r"cannot write .*REPORT.md: it is a folder"):
        check_outputs([tmp_path / "ok.csv", tmp_path / "REPORT.md"])


def test_a_file_where_a_folder_goes_is_refused(tmp_path):
    (tmp_path / "figures").write_text("x")
    with pytest.raises(ConfigError, match=r"cannot write into .*figures: it is a file"):
        check_outputs([], [tmp_path / "figures"])


def test_a_file_under_a_file_is_refused(tmp_path):
    (tmp_path / "figures").write_text("x")
    with pytest.raises(ConfigError, match=r"figures is a file, not a folder"):
        check_outputs([tmp_path / "figures" / "a.png"])

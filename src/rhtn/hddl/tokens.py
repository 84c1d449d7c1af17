"""The HDDL tokenizer: parentheses and words, lower-cased, with where each one starts.

HDDL (like PDDL) is an s-expression language whose names are case-insensitive, with
``;`` comments to the end of the line. A token is ``(``, ``)`` or a maximal run of other
non-blank characters. :class:`Tokens` keeps each token's offset so that the parser can
name the line and column of anything it refuses.
"""

from __future__ import annotations

import re
from bisect import bisect_right

from rhtn.errors import HDDLError

_TOKEN = re.compile(r"[()]|[^\s();]+|;[^\n]*")


class Tokens:
    """The tokens of one file, with their offsets, and a cursor for the parser.

    Args:
        text: the file's text.
        filename: its name, for messages.
    """

    __slots__ = ("_newlines", "filename", "offsets", "pos", "text", "words")

    def __init__(self, text: str, filename: str) -> None:
        self.text = text
        self.filename = filename
        lowered = text.lower()
        words = _TOKEN.findall(lowered)
        offsets = [match.start() for match in _TOKEN.finditer(lowered)]
        if ";" in lowered:
            kept = [i for i, word in enumerate(words) if word[0] != ";"]
            words = [words[i] for i in kept]
            offsets = [offsets[i] for i in kept]
        self.words = words
        self.offsets = offsets
        self.pos = 0
        self._newlines: list[int] | None = None

    # -- where --------------------------------------------------------------------------

    def line_col(self, offset: int) -> tuple[int, int]:
        """The 1-based line and column of the character at ``offset``."""
        if self._newlines is None:
            self._newlines = [m.start() for m in re.finditer("\n", self.text)]
        line = bisect_right(self._newlines, offset - 1)
        start = self._newlines[line - 1] + 1 if line else 0
        return line + 1, offset - start + 1

    def line(self, index: int | None = None) -> int:
        """The line of token ``index`` (default: the current token)."""
        return self.line_col(self._offset(index))[0]

    def _offset(self, index: int | None) -> int:
        index = self.pos if index is None else index
        if index < len(self.offsets):
            return self.offsets[index]
        return len(self.text)

    def error(self, expected: str, index: int | None = None) -> HDDLError:
        """An :class:`HDDLError` at token ``index``: ``expected X, found Y``."""
        index = self.pos if index is None else index
        found = f"{self.words[index]!r}" if index < len(self.words) else "the end of the file"
        line, col = self.line_col(self._offset(index))
        return HDDLError(f"expected {expected}, found {found}", self.filename, line, col)

    def fail(self, message: str, index: int | None = None) -> HDDLError:
        """An :class:`HDDLError` with ``message`` at token ``index`` (default: current)."""
        line, col = self.line_col(self._offset(index))
        return HDDLError(message, self.filename, line, col)

    # -- reading ------------------------------------------------------------------------

    def peek(self) -> str:
        """The current token, or ``""`` at the end of the file."""
        return self.words[self.pos] if self.pos < len(self.words) else ""

    def peek_at(self, ahead: int) -> str:
        """The token ``ahead`` places after the current one, or ``""`` past the end."""
        index = self.pos + ahead
        return self.words[index] if index < len(self.words) else ""

    def take(self) -> str:
        """The current token, moving past it; an error at the end of the file."""
        if self.pos >= len(self.words):
            raise self.error("more input")
        word = self.words[self.pos]
        self.pos += 1
        return word

    def expect(self, word: str, what: str | None = None) -> None:
        """Move past ``word``, or fail saying it (or ``what``) was expected."""
        if self.peek() != word:
            raise self.error(what or repr(word))
        self.pos += 1

    def name(self, what: str) -> str:
        """Move past a name (not a parenthesis, not a ``:keyword``, not a ``?variable``)."""
        word = self.peek()
        if not word or word in "()" or word[0] in ":?":
            raise self.error(what)
        self.pos += 1
        return word

    def variable(self, what: str = "a variable (?name)") -> str:
        """Move past a ``?variable``."""
        word = self.peek()
        if not word.startswith("?") or len(word) < 2:
            raise self.error(what)
        self.pos += 1
        return word

    def skip_group(self) -> None:
        """Move past one balanced ``( ... )`` group (the current token must be ``(``)."""
        self.expect("(")
        depth = 1
        words = self.words
        pos = self.pos
        end = len(words)
        while depth:
            if pos >= end:
                self.pos = pos
                raise self.error("')'")
            word = words[pos]
            if word == "(":
                depth += 1
            elif word == ")":
                depth -= 1
            pos += 1
        self.pos = pos

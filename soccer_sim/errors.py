"""Errors that reach the user as one clear line."""

from __future__ import annotations

from typing import Any


class SoccerSimError(Exception):
    """Base class for every error soccer_sim reports to users."""


class ConfigError(SoccerSimError):
    """Bad user input, located as ``file:line:col: key.path: message``.

    The CLI prints ``str(error)`` alone on stderr and exits with status 2. Without
    a file (a bad command-line value) it reads ``key: message``.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        column: int | None = None,
        key_path: str = "",
    ) -> None:
        self.message = message
        self.file = file
        self.line = line
        self.column = column
        self.key_path = key_path
        super().__init__(self.format())

    def format(self) -> str:
        """``file:line:col: key.path: message``; a problem with the whole file (missing,
        unreadable, an unknown name) is placed at 1:1 so every error parses alike."""
        key = one_line(self.key_path or "<root>")
        message = one_line(self.message, MAX_MESSAGE)
        if self.file is None:  # not from a file: a command-line value or an API call
            return f"{key}: {message}" if self.key_path else message
        return f"{one_line(self.file)}:{self.line or 1}:{self.column or 1}: {key}: {message}"


# A located error is one line a user can read: a key or a value from a hostile file may
# hold newlines, terminal escapes or a megabyte of text.
MAX_MESSAGE = 400
_CONTROL = {c: f"\\x{c:02x}" for c in (*range(0x20), 0x7F)} | {
    ord("\n"): "\\n", ord("\r"): "\\r", ord("\t"): "\\t"}


def one_line(text: str, limit: int = MAX_MESSAGE) -> str:
    """``text`` with control characters escaped (``\\n``, ``\\x1b``), lone surrogates
    replaced and cut to ``limit`` characters, so that it prints as one safe line."""
    text = text.translate(_CONTROL)
    text = text.encode("utf-8", "backslashreplace").decode("utf-8")
    return text if len(text) <= limit else text[:limit - 3] + "..."


def short_repr(value: Any, limit: int = 60) -> str:
    """``repr(value)`` cut to ``limit`` characters, for a message; never walks a huge
    value (a long collection is named by its size, a long text cut before ``repr``)."""
    if isinstance(value, (list, tuple, dict, set)) and len(value) > 8:
        return f"<{type(value).__name__} of {len(value)} items>"
    try:
        text = repr(value[:limit + 1] if isinstance(value, str) else value)
    except Exception:  # a hostile __repr__
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


class SimulationError(SoccerSimError):
    """The simulation reached a state it cannot continue from (NaN, inf, bad command)."""

"""Errors that reach the user as one clear line."""

from __future__ import annotations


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
        key = self.key_path or "<root>"
        if self.file is None:  # not from a file: a command-line value or an API call
            return f"{key}: {self.message}" if self.key_path else self.message
        return f"{self.file}:{self.line or 1}:{self.column or 1}: {key}: {self.message}"


class SimulationError(SoccerSimError):
    """The simulation reached a state it cannot continue from (NaN, inf, bad command)."""

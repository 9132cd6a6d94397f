"""Every exception soccer_sim raises on purpose, in one hierarchy.

:class:`SoccerSimError` is the root: ``except SoccerSimError`` catches whatever the
package raises deliberately, and nothing else. An error that means bad input (a
file, a command-line value, a controller reference, a controller's answer) is also a
:class:`ValueError`, as the standard library and python-chess do, so code written
against the built-in type keeps working; the others keep the built-in type they
have always had (a time budget is a :class:`TimeoutError`, a missing optional extra
a :class:`RuntimeError`)::

    SoccerSimError
    ├── ConfigError                  bad user input, located (file:line:col: key: message)
    │   ├── ControllerNameError      a controller reference that cannot be resolved or built
    │   └── SpecChanged              a tournament directory written for another spec
    ├── SimulationError              a state the simulation cannot continue from
    ├── SpecValueError (ValueError)  a spec's cross-field check, naming the key at fault
    ├── ParamError (ValueError)      a controller parameter value the factory refuses
    ├── ControllerSpecError (ValueError)  text that is not NAME or NAME[key=value,...]
    ├── BadCommand (ValueError)      a controller's answer that is not a valid command
    ├── ReplayFormatError (ValueError)  a file that is not a soccer_sim recording
    ├── ControllerCrash              a controller's own code failed
    ├── ReportedFailure              a controller failed in another process
    ├── BudgetExceeded (TimeoutError)  a controller call over its time budget
    ├── VideoExtraMissing (RuntimeError)  the optional video extra is not installed
    └── StrictStop                   ``--strict``: a tournament stops at a failure

Beside the hierarchy, on purpose not an ``Exception``: :class:`UserInterrupt`
(a ``KeyboardInterrupt``), the user's own Ctrl-C as soccer-sim's SIGINT handler
raises it, told apart from a ``KeyboardInterrupt`` a controller raises itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


class SoccerSimError(Exception):
    """Base class for every exception soccer_sim raises on purpose."""


class ConfigError(SoccerSimError, ValueError):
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


class SpecValueError(SoccerSimError, ValueError):
    """A cross-field check of a spec that failed, naming the key (relative to its
    model) at fault. Raised inside pydantic validators, which report it located."""

    def __init__(self, key_path: tuple[str | int, ...], message: str) -> None:
        super().__init__(message)
        self.key_path = key_path


# ------------------------------------------------------------------ controllers
class ControllerNameError(ConfigError):
    """A controller reference that cannot be resolved or built (bad name, bad parameters).

    Reported as one line, exit status 2; ``key_path`` says where it was given.
    """

    def __init__(self, message: str, *, key_path: str = "", param: str | None = None) -> None:
        super().__init__(message, key_path=key_path)
        self.param = param


class ControllerSpecError(SoccerSimError, ValueError):
    """Text that is not ``NAME`` or ``NAME[key=value,...]``."""


class ParamError(SoccerSimError, ValueError):
    """A parameter value the factory does not accept; ``param`` names it (or None)."""

    def __init__(self, message: str, param: str | None = None) -> None:
        super().__init__(message)
        self.param = param


class BadCommand(SoccerSimError, ValueError):
    """A controller's answer that is not a valid command."""


class BudgetExceeded(SoccerSimError, TimeoutError):
    """A controller call went over its time budget."""


MAX_FAILURE_DETAIL = 300  # characters of a failure's one line (an event's detail)


@dataclass(frozen=True)
class Failure:
    """A controller's failure: the exception in one line and where it was raised."""

    exception: str  # "RuntimeError: my bug", one line
    where: str | None  # "my_bot.py:12 in act", the innermost frame of the controller's code
    traceback: str = ""  # the full traceback, for --strict and logs

    def during(self, stage: str) -> Failure:
        """The same failure, said to have happened in ``stage`` ("reset", "__init__")."""
        return Failure(f"{stage} failed: {self.exception}", self.where, self.traceback)

    def __str__(self) -> str:
        text = self.exception if self.where is None else f"{self.exception} ({self.where})"
        return text if len(text) <= MAX_FAILURE_DETAIL else \
            text[: MAX_FAILURE_DETAIL - 3] + "..."


class ControllerCrash(SoccerSimError):
    """A controller's own code failed (``__init__``, ``reset`` or ``act``).

    ``failure`` says what and where; ``__cause__`` is the original exception.
    """

    def __init__(self, label: str, stage: str, failure: Failure) -> None:
        super().__init__(f"{label}: {stage} failed: {failure}")
        self.label = label
        self.stage = stage
        self.failure = failure


class ReportedFailure(SoccerSimError):
    """A failure that happened elsewhere (a controller in another process) and was
    reported here: ``soccer_sim.control.failure_of`` gives back the original's
    :class:`Failure`."""

    def __init__(self, failure: Failure) -> None:
        super().__init__(failure.exception)
        self.failure = failure


# ------------------------------------------------------------------ recordings, output
class ReplayFormatError(SoccerSimError, ValueError):
    """A file that is not a soccer_sim recording."""


class VideoExtraMissing(SoccerSimError, RuntimeError):
    """The optional video extra (imageio-ffmpeg) is not installed."""


# ------------------------------------------------------------------ tournaments
class SpecChanged(ConfigError):
    """The results in a tournament's directory were written for another spec."""


class ClusterLost(SoccerSimError):
    """The dask scheduler went away mid-run (killed, its machine or network gone): the
    games finished so far are written; a run against a scheduler resumes them."""

    def __init__(self, address: str, why: str) -> None:
        super().__init__(f"lost the dask scheduler at {address} ({why})")
        self.address = address


class UserInterrupt(KeyboardInterrupt):
    """The user's own Ctrl-C: what soccer-sim's SIGINT handler raises (see
    :func:`soccer_sim.control.failure.install_interrupt_flag`), told apart from a
    ``KeyboardInterrupt`` that a controller raises itself. Not a :class:`SoccerSimError`
    (nor an ``Exception``): it must pass every ``except Exception``, as Ctrl-C does."""


class ControllerExit(SystemExit):
    """What ``os._exit(status)`` raises when a controller calls it in-process (see
    :mod:`soccer_sim.control.exits`): the process goes on and the controller fails, as
    if it had raised ``SystemExit`` itself. A ``SystemExit`` (not a
    :class:`SoccerSimError`): it passes every ``except Exception``, and should one reach
    the top of a program, that program still ends with ``status``."""

    def __init__(self, status: int) -> None:
        super().__init__(status)
        self.status = status

    def __str__(self) -> str:
        return f"the controller called os._exit({self.status})"


class StrictStop(SoccerSimError):
    """``--strict``: a controller failed; ``text`` is its traceback from the worker."""

    def __init__(self, text: str) -> None:
        super().__init__(text.strip().splitlines()[-1] if text.strip() else "failure")
        self.text = text


# ------------------------------------------------------------------------ windows
class WindowStop(SoccerSimError):
    """Raised by a window's per-tick hook (the drill window's) to end the run it is
    called from: the window was closed (``again`` False) or asked to run it again
    (``again`` True, its R key). Never seen outside the window that raised it."""

    def __init__(self, again: bool = False) -> None:
        super().__init__("run it again" if again else "the window was closed")
        self.again = again

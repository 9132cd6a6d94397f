"""What went wrong in a controller, said in one line with the file:line to look at."""

from __future__ import annotations

import os
import signal
import sys
import sysconfig
import threading
import traceback
from pathlib import Path
from types import TracebackType
from typing import Any

from ..errors import (
    MAX_FAILURE_DETAIL,
    ControllerCrash,
    ControllerExit,
    Failure,
    ReportedFailure,
    UserInterrupt,
)

_CORE_DIR = Path(__file__).resolve().parent.parent  # the soccer_sim package
_LAWS_DIR = _CORE_DIR / "controllers"  # installed laws are controller code, not core
_LIBRARY_DIRS = tuple({str(Path(p).resolve()) for key in ("stdlib", "platstdlib", "purelib",
                                                            "platlib")
                       if (p := sysconfig.get_paths().get(key))})


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _is_core(filename: str) -> bool:
    path = Path(filename).resolve()
    if path.is_relative_to(_LAWS_DIR):
        return False
    return path.is_relative_to(_CORE_DIR)


def _is_library(filename: str) -> bool:
    resolved = str(Path(filename).resolve())
    return any(resolved.startswith(d + os.sep) for d in _LIBRARY_DIRS) \
        or filename.startswith("<frozen ")


def _shown(filename: str) -> str:
    try:
        rel = os.path.relpath(filename)
    except ValueError:
        return filename
    return rel if not rel.startswith("..") else filename


def innermost_user_frame(tb: TracebackType | None) -> str | None:
    """``file:line in function`` of the innermost frame of the controller's code.

    The controller's code is anything outside the soccer_sim core: a user's
    file, a plug-in, or a bundled law. Frames in the standard library and in
    installed libraries (numpy, …) are skipped, unless nothing else is left.
    None when every frame is soccer_sim's own: the call itself failed (a method
    with the wrong signature), and a place inside soccer_sim would point the
    controller's author at the wrong file.
    """
    frames = traceback.extract_tb(tb)
    outside_core = [f for f in frames if not _is_core(f.filename)]
    if not outside_core:
        return None
    preferred = [f for f in outside_core if not _is_library(f.filename)]
    frame = (preferred or outside_core)[-1]
    return f"{_shown(frame.filename)}:{frame.lineno} in {frame.name}"


def failure_of(exc: BaseException) -> Failure:
    """The :class:`Failure` an exception describes (its message cut to one line); a
    failure already described (reported from another process, or a controller built
    inside another one, as a law) keeps its own."""
    if isinstance(exc, ReportedFailure | ControllerCrash):
        return exc.failure
    try:
        message = str(exc)
    except (Exception, ControllerExit):  # a hostile __str__ (an os._exit in it, too)
        message = ""
    name = type(exc).__name__
    where = innermost_user_frame(exc.__traceback__)
    if isinstance(exc, SyntaxError) and exc.filename:
        # the place is the file being compiled, not a frame
        message = exc.msg or message
        where = f"{_shown(exc.filename)}:{exc.lineno}"
    text = _one_line(f"{name}: {message}" if message else name)
    if len(text) > MAX_FAILURE_DETAIL:
        text = text[: MAX_FAILURE_DETAIL - 3] + "..."
    try:
        full = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
    except (Exception, ControllerExit):  # the same __str__ again
        full = text
    return Failure(text, where, full)


def _on_sigint(signum: int, frame: Any) -> None:
    raise UserInterrupt()


def install_interrupt_flag() -> None:
    """Make a real SIGINT raise :class:`UserInterrupt` (called by the command line and
    by every :class:`~soccer_sim.control.guard.Guard` made in the main thread). Only
    Python's default handler is replaced: a program's own handler is left alone."""
    if threading.current_thread() is not threading.main_thread():
        return
    try:
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            signal.signal(signal.SIGINT, _on_sigint)
    except (ValueError, OSError):  # no signals here (an embedded interpreter)
        pass


def is_users_interrupt(exc: BaseException) -> bool:
    """True for the user's own Ctrl-C, which must stop the program, not bench a robot.

    A ``KeyboardInterrupt`` a controller raises itself is its own failure: with the
    SIGINT handler of :func:`install_interrupt_flag` only a real SIGINT raises
    :class:`UserInterrupt`; in a thread other than the main one no SIGINT is ever
    delivered, nor where SIGINT is ignored; under another handler nothing tells them
    apart, and a
    ``KeyboardInterrupt`` is taken as the user's."""
    if isinstance(exc, UserInterrupt):
        return True
    if not isinstance(exc, KeyboardInterrupt):
        return False
    if threading.current_thread() is not threading.main_thread():
        return False
    handler = signal.getsignal(signal.SIGINT)
    # ignored (a tournament's worker): no SIGINT ever raises here
    return handler is not _on_sigint and handler is not signal.SIG_IGN


def print_traceback(exc: BaseException) -> None:
    """The full traceback on stderr (``--strict``)."""
    traceback.print_exception(type(exc), exc, exc.__traceback__, file=sys.stderr)

"""``os._exit`` called by a controller in-process: its failure, not the program's end.

A controller given as ``file.py:Class`` runs in the program's own process (unless it
is isolated), where ``os._exit(3)`` would end a match, a drill or a tournament's
worker at once: no ``finally``, no result, no recording, nothing said. While the
guard calls a controller's code (its ``__init__``, ``reset``, ``act``, or the code
of an answer it returned), :func:`enter` puts :func:`_trap` in the place of
``os._exit``, and :func:`leave` puts the original back once no controller call is
active in any thread. The trap raises :class:`~soccer_sim.errors.ControllerExit`
(a ``SystemExit``) in the caller's frames, so the guard benches the controller as it
would for a ``SystemExit`` it raised, with the file:line of the call, only when it is
called

- in the process that put it in place: a process forked meanwhile (by the
  controller, or a fork server's child ending with ``os._exit``) exits for real;
- in a thread that is calling a controller: the time budget's backstop and watchdog
  threads, which end the process from their own frames, and any other thread, exit
  for real.

Everywhere else it calls the original ``os._exit``. This catches a broken controller,
not a hostile one: ``posix._exit``, a signal, ``ctypes`` or a reference to the real
function kept from before still end the process. Only process isolation
(:mod:`soccer_sim.tournament.isolation`) protects from that; its child processes
turn the trap off (:func:`disable`): there the controller's process really ends, and
its parent reports the death.

Plain module state and functions (no generators, no decorators): cheap enough to run
once per tick, and simple for mypyc should this module ever be compiled.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from typing import Any, NoReturn, TypeVar

from ..errors import ControllerExit

T = TypeVar("T")

_REAL_EXIT = os._exit  # what os._exit was when this was imported
_lock = threading.Lock()
_calls: dict[int, int] = {}  # thread id -> how many controller calls are active in it
_saved: Any = None  # what os._exit was before the trap took its place (None: _REAL_EXIT)
_pid = 0  # the process that put the trap in place
_enabled = True


def _trap(status: Any) -> NoReturn:
    """``os._exit`` while a controller is called (see the module docstring)."""
    if _enabled and _pid == os.getpid() and threading.get_ident() in _calls:
        raise ControllerExit(status)
    real = _saved  # (read once: another thread's leave may reset it meanwhile)
    if real is None:
        _REAL_EXIT(status)
    real(status)
    raise SystemExit(status)  # (never: os._exit does not return; a stand-in might)


def enter() -> int:
    """A controller call starts in this thread: the trap is in place until the matching
    :func:`leave`. Returns the thread's id, for :func:`leave`."""
    global _saved, _pid
    ident = threading.get_ident()
    with _lock:
        pid = os.getpid()
        if _pid != pid:  # a forked child: what its parent had active is not its own
            _calls.clear()
            _saved = None
            _pid = pid
        if not _calls:
            current = os._exit
            _saved = None if current is _trap else current
            os._exit = _trap
        _calls[ident] = _calls.get(ident, 0) + 1
    return ident


def leave(ident: int) -> None:
    """The controller call :func:`enter` returned ``ident`` for has ended; the last one
    in every thread puts the original ``os._exit`` back (also over one a controller
    put in its place meanwhile)."""
    global _saved
    with _lock:
        depth = _calls.pop(ident, 1) - 1
        if depth > 0:
            _calls[ident] = depth
        elif not _calls:
            os._exit = _REAL_EXIT if _saved is None else _saved
            _saved = None


def call(fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
    """``fn(*args, **kwargs)``, a controller's code, with the trap in place."""
    ident = enter()
    try:
        return fn(*args, **kwargs)
    finally:
        leave(ident)


def disable() -> None:
    """Never raise in this process: an isolated controller's child, whose death is its
    parent's to report."""
    global _enabled
    _enabled = False


__all__ = ["call", "disable", "enter", "leave"]

"""A time budget per controller call: a call that overruns is interrupted.

A controller that loops forever in Python must not hang a match, a drill or a
tournament. :class:`CallBudget` runs a call with a deadline:

- in the main thread (a tournament's pool worker, a plain ``soccer-sim match``)
  a one-shot ``ITIMER_REAL`` timer raises :class:`BudgetExceeded` inside the
  call when it fires (one ``setitimer`` system call to arm, one to disarm);
- in any other thread (a dask worker runs tasks in threads, where signals
  cannot be delivered) a watchdog thread raises it asynchronously in the
  calling thread (``PyThreadState_SetAsyncExc``).

Either way the exception surfaces in Python code between two bytecodes: a
controller stuck inside native code (a C extension that never returns) is not
interrupted. That case needs process isolation
(:mod:`soccer_sim.tournament.isolation`), whose parent kills the child process.

The exception is an ordinary ``Exception`` raised inside the controller's
frames, so :class:`~soccer_sim.control.guard.Guard` turns it into a
:class:`~soccer_sim.control.failure.Failure` with the file:line it was at.
"""

from __future__ import annotations

import ctypes
import signal
import threading
import time
from collections.abc import Callable
from typing import Any, TypeVar

T = TypeVar("T")


class BudgetExceeded(TimeoutError):
    """A controller call took longer than its time budget."""


class CallBudget:
    """Runs calls with a deadline of ``seconds`` each (see the module docstring)."""

    def __init__(self, seconds: float) -> None:
        if not seconds > 0:
            raise ValueError(f"a time budget must be > 0 s, got {seconds!r}")
        self.seconds = float(seconds)  # s per call
        self._message = f"act took longer than its time budget of {self.seconds * 1000:g} ms"
        self._main = threading.main_thread()
        self._installed = False
        self._watchdog: _Watchdog | None = None

    def message(self) -> str:
        """What the raised exception says."""
        return self._message

    def call(self, fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        """``fn(*args, **kwargs)``, interrupted by :class:`BudgetExceeded` past the budget."""
        if threading.current_thread() is self._main:
            return self._call_with_timer(fn, *args, **kwargs)
        if self._watchdog is None or self._watchdog.thread_id != threading.get_ident():
            self._watchdog = _Watchdog(threading.get_ident(), self.message())
        return self._watchdog.call(self.seconds, fn, *args, **kwargs)

    def _call_with_timer(self, fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        global _armed
        if not self._installed:  # checked once per budget (getsignal is not cheap)
            if signal.getsignal(signal.SIGALRM) is not _on_alarm:
                _install()
            self._installed = True
        _armed = self._message
        signal.setitimer(signal.ITIMER_REAL, self.seconds)
        try:
            return fn(*args, **kwargs)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0.0)
            _armed = None

    def close(self) -> None:
        """Stop the watchdog thread, if one was started."""
        if self._watchdog is not None:
            self._watchdog.close()
            self._watchdog = None


# The SIGALRM handler is installed once per process (installing it per call costs
# more than the two setitimer calls); it raises only while a call is armed and
# hands any other SIGALRM to the handler it replaced.
_armed: str | None = None  # the message of the call the timer is armed for
_previous: Any = signal.SIG_DFL


def _on_alarm(signum: int, frame: Any) -> None:
    if _armed is not None:
        raise BudgetExceeded(_armed)
    if callable(_previous):
        _previous(signum, frame)


def _install() -> None:
    global _previous
    _previous = signal.signal(signal.SIGALRM, _on_alarm)


def _set_async_exc(thread_id: int, exc: type[BaseException] | None) -> None:
    """Raise ``exc`` in thread ``thread_id`` at its next bytecode (None withdraws it)."""
    ctypes.pythonapi.PyThreadState_SetAsyncExc(
        ctypes.c_ulong(thread_id), None if exc is None else ctypes.py_object(exc))


class _Watchdog:
    """A daemon thread that raises BudgetExceeded in one other thread past a deadline.

    The deadline is armed and disarmed under a lock, and the watchdog fires only
    under it while still armed: once :meth:`call` has disarmed, no new exception
    can be sent, and one sent just before (not yet delivered) is withdrawn.
    """

    def __init__(self, thread_id: int, message: str) -> None:
        self.thread_id = thread_id
        self.message = message
        self._cv = threading.Condition()
        self._deadline: float | None = None
        self._fired = False
        self._closed = False
        self._thread = threading.Thread(target=self._run, name="soccer-sim-budget", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        with self._cv:
            while not self._closed:
                if self._deadline is None:
                    self._cv.wait()
                    continue
                remaining = self._deadline - time.monotonic()
                if remaining > 0:
                    self._cv.wait(remaining)
                    continue
                self._deadline = None
                self._fired = True
                _set_async_exc(self.thread_id, BudgetExceeded)

    def call(self, seconds: float, fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        with self._cv:
            self._fired = False
            self._deadline = time.monotonic() + seconds
            self._cv.notify()
        try:
            result = fn(*args, **kwargs)
        except BudgetExceeded as exc:
            self._disarm()
            # raised as a bare class in the controller's frames: keep that traceback
            # (it names the controller's file:line), give it its message
            exc.args = (self.message,)
            raise
        fired = self._disarm()
        if fired:  # sent but not delivered inside the call: the call overran all the same
            raise BudgetExceeded(self.message)
        return result

    def _disarm(self) -> bool:
        with self._cv:
            self._deadline = None
            fired = self._fired
            self._fired = False
        if fired:
            _set_async_exc(self.thread_id, None)  # withdraw one not yet delivered
        return fired

    def close(self) -> None:
        with self._cv:
            self._closed = True
            self._cv.notify()

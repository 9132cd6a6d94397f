"""A time budget per controller call: a call that overruns is interrupted.

A controller that loops forever must not hang a match, a drill or a
tournament. :class:`CallBudget` gives each call two limits:

- ``seconds`` of **CPU time**: what the controller computes. CPU time, not wall
  time, so that a result does not depend on the machine's load (a process
  that waits for a core does not use up its budget);
- ``wall`` seconds of **wall time**, a backstop (default the larger of 1 s
  and 20 × ``seconds``) for a call that blocks without computing (a sleep, a
  lock, a read).

How a call is interrupted:

- in the main thread (a tournament's pool worker, a plain ``soccer-sim match``)
  two one-shot timers, ``ITIMER_PROF`` (process CPU time) and ``ITIMER_REAL``
  (wall time), raise :class:`BudgetExceeded` inside the call when one fires;
  the handlers are installed once per process;
- in any other thread (a dask worker runs tasks in threads, where signals
  cannot be delivered) a watchdog thread reads the calling thread's own CPU
  clock and raises the exception asynchronously in it
  (``PyThreadState_SetAsyncExc``); there a blocking call is only interrupted
  once it returns to Python.

Either way the exception surfaces in Python code between two bytecodes: a
controller stuck inside native code (a C extension that never returns) is not
interrupted. That case needs process isolation
(:mod:`soccer_sim.tournament.isolation`), whose parent kills the child process.

The exception is an ordinary ``Exception`` raised inside the controller's
frames, so :class:`~soccer_sim.control.guard.Guard` turns it into a
:class:`~soccer_sim.errors.Failure` with the file:line it was at.

The timers belong to the process, so a controller in the main thread can
disarm them (``setitimer(..., 0)``, ``SIG_IGN`` for ``SIGALRM``). A
**backstop** thread watches every main-thread call as well: once a call has
run :func:`backstop_limit` s (twice its wall-time limit, or the limit plus
:data:`BACKSTOP_SLACK` when that is less, plus :data:`BACKSTOP_MARGIN`) it raises
:class:`BudgetExceeded` in the main thread (again every :data:`BACKSTOP_REPEAT` s,
for a controller that swallows it); a call still running at :func:`hard_limit` (the
backstop's limit plus the same slack again plus :data:`HARD_MARGIN` s) cannot be
stopped from inside the process (a sleep with ``SIGALRM`` ignored, a loop that
catches everything), and the backstop
ends the process with one line on stderr naming the controller's file:line
and exit status :data:`RUNAWAY_EXIT`. Only process isolation contains such a
controller without ending the program.

Budgets nest: a call made inside a budgeted call of the same thread (a law
built inside another controller's ``__init__``) runs under the outer budget.

:data:`SETUP_TIMEOUT` is the default budget of a controller's ``__init__`` and
``reset``: they always have one, with or without a budget per ``act``.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable
from typing import Any, TypeVar

from ..errors import BudgetExceeded

T = TypeVar("T")

MIN_WALL = 1.0  # s, the smallest default wall-time backstop
WALL_FACTOR = 20.0  # default backstop: this many times the CPU budget (at least MIN_WALL)
# s of CPU (and of wall) time a controller's __init__ and reset may take by default:
# enough to build a grid or load a policy; one that never returns fails instead
SETUP_TIMEOUT = 30.0
# s, see backstop_limit: generous, so that a call that handles its budget's exception
# and returns soon after is not interrupted again on a loaded machine
BACKSTOP_MARGIN = 2.0
BACKSTOP_SLACK = 5.0  # s, see backstop_limit
BACKSTOP_REPEAT = 0.1  # s between the backstop's interrupts of a call that swallows them
HARD_MARGIN = 2.0  # s, see hard_limit
RUNAWAY_EXIT = 3  # the exit status when a main-thread call cannot be stopped
_POLL = 0.05  # s between the backstop thread's looks at an armed call


def default_wall(seconds: float) -> float:
    """The default wall-time backstop (s) of a CPU budget of ``seconds``."""
    return max(MIN_WALL, WALL_FACTOR * seconds)


def backstop_limit(wall: float) -> float:
    """s of wall time after which the backstop thread interrupts a main-thread call
    whose limit is ``wall`` s (the timers did not stop it, see the module docstring):
    the limit and as much again, at most :data:`BACKSTOP_SLACK` more, plus the margin.
    (A call that handles its own interrupt needs seconds, not another ``wall``: twice
    the 30 s setup budget kept a disarmed ``__init__`` running a minute.)"""
    return wall + min(wall, BACKSTOP_SLACK) + BACKSTOP_MARGIN


def hard_limit(wall: float) -> float:
    """s of wall time after which a main-thread call that could not be interrupted ends
    the process (see the module docstring)."""
    return backstop_limit(wall) + min(wall, BACKSTOP_SLACK) + HARD_MARGIN


def seconds_text(seconds: float) -> str:
    """``0.05`` -> ``"50 ms"``, ``30`` -> ``"30 s"``."""
    return f"{seconds * 1000:g} ms" if seconds < 1 else f"{seconds:g} s"


_ms = seconds_text


class CallBudget:
    """Runs calls with a CPU-time budget of ``seconds`` and a wall-time backstop
    ``wall`` each (see the module docstring)."""

    def __init__(self, seconds: float, wall: float | None = None, *, what: str = "act",
                 isolated: bool = False) -> None:
        if not seconds > 0:
            raise ValueError(f"a time budget must be > 0 s, got {seconds!r}")
        self.seconds = float(seconds)  # s of CPU time per call
        self.wall = float(wall) if wall is not None else default_wall(self.seconds)  # s
        if not self.wall > 0:
            raise ValueError(f"a wall-time limit must be > 0 s, got {wall!r}")
        # ``what`` the calls are, for the messages: "act", "reset"
        self.cpu_message = (f"{what} used more than its time budget of {_ms(self.seconds)} "
                            "of CPU time")
        self.wall_message = (f"{what} took more than {_ms(self.wall)} of wall time (the "
                             f"backstop of its {_ms(self.seconds)} CPU budget)")
        self.what = what
        self._main = threading.main_thread()
        self._installed = False
        # ``isolated``: the calls are an isolated controller's, in a process that does
        # nothing else and that its parent kills past the wall time (the backstop there):
        # no backstop thread is armed, and the timers are left running after a call that
        # returned (two system calls fewer per call; one firing later raises nothing)
        self._isolated = isolated

    def call(self, fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        """``fn(*args, **kwargs)``, interrupted by :class:`BudgetExceeded` past a limit."""
        if threading.current_thread() is self._main:
            return self._call_with_timers(fn, *args, **kwargs)
        return _thread_watchdog().call(self, fn, *args, **kwargs)

    def _call_with_timers(self, fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        global _armed, _depth
        if _depth:  # inside another budgeted call: the outer budget holds
            return fn(*args, **kwargs)
        if not self._installed:  # checked once per budget (getsignal is not cheap)
            _install()
            self._installed = True
        if self._isolated:
            _depth = 1
            try:
                _armed = self
                signal.setitimer(signal.ITIMER_PROF, self.seconds)
                signal.setitimer(signal.ITIMER_REAL, self.wall)
                return fn(*args, **kwargs)
            finally:
                _armed = None
                _depth = 0
        # Armed inside the try and disarmed first thing in the finally: a timer that
        # fires at once (a tiny budget) or while disarming raises only while armed,
        # and never leaves a budget armed for code outside the call.
        _depth = 1
        backstop = _backstop
        try:
            _armed = self
            backstop.arm(self)
            signal.setitimer(signal.ITIMER_PROF, self.seconds)
            signal.setitimer(signal.ITIMER_REAL, self.wall)
            return fn(*args, **kwargs)
        except BudgetExceeded as exc:
            if not exc.args:  # raised by the backstop thread (a bare class)
                exc.args = (f"{self.wall_message}; the controller disarmed the timers "
                            "(stopped by the backstop thread)",)
            raise
        finally:
            # Nothing here calls Python code before the backstop is disarmed (a call
            # is where an exception it sent would arrive, and leave this finally half
            # done): plain stores, a C lock, C calls.
            _armed = None
            _depth = 0
            with backstop._lock:
                backstop._budget = None
                fired = backstop._fired
                backstop._fired = False
            signal.setitimer(signal.ITIMER_REAL, 0.0)
            signal.setitimer(signal.ITIMER_PROF, 0.0)
            if fired:  # see _ABSORB: the backstop's exception is taken here, not withdrawn
                try:
                    _SET_ASYNC_EXC(self._main.ident or 0, BudgetExceeded)
                    for _ in _ABSORB:
                        pass
                except BudgetExceeded:
                    pass

    def close(self) -> None:
        """Stop the calling thread's watchdog thread, if one was started (the next call
        from this thread starts another); a watchdog also stops by itself once the
        thread it watches has ended."""
        dog = getattr(_local, "watchdog", None)
        if dog is not None:
            dog.close()
            _local.watchdog = None


# One watchdog per thread, shared by every budget used in it: a dask worker thread
# plays game after game, each with budgets of its own, and a watchdog per budget
# left one idle thread behind per game.
_local = threading.local()
_IDLE_CHECK = 1.0  # s: how often an idle watchdog looks whether its thread has ended


def _thread_watchdog() -> _Watchdog:
    dog: _Watchdog | None = getattr(_local, "watchdog", None)
    if dog is None:
        dog = _local.watchdog = _Watchdog(threading.get_ident())
    return dog


# The signal handlers are installed once per process (installing them per call costs
# more than the timers); they raise only while a call is armed and hand any other
# signal to the handler they replaced.
_armed: CallBudget | None = None  # the budget of the call the timers are armed for
_depth = 0  # 1 inside a main-thread budgeted call (a nested one runs under it)
_previous: dict[int, Any] = {}


def _on_signal(signum: int, frame: Any) -> None:
    global _armed
    budget = _armed
    if budget is not None:
        # once per call: the other timer runs on until the call's finally, and must
        # not raise again inside the code that handles this one (a build reporting
        # the controller's failure, say)
        _armed = None
        raise BudgetExceeded(budget.cpu_message if signum == signal.SIGPROF
                             else budget.wall_message)
    previous = _previous.get(signum)
    if callable(previous):
        previous(signum, frame)


def _install() -> None:
    for signum in (signal.SIGPROF, signal.SIGALRM):
        if signal.getsignal(signum) is not _on_signal:
            _previous[signum] = signal.signal(signum, _on_signal)
    _backstop.start()


_CORE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the soccer_sim package


def _where(thread_id: int) -> str:
    """``file:line in function`` of the innermost frame of ``thread_id`` outside this
    package (the controller's code), for the backstop's last words."""
    frame = sys._current_frames().get(thread_id)
    if frame is None:
        return "?"
    stack = traceback.extract_stack(frame)
    controllers = os.path.join(_CORE, "controllers")
    for entry in reversed(stack):
        path = os.path.abspath(entry.filename)
        if not path.startswith(_CORE + os.sep) or path.startswith(controllers + os.sep):
            return f"{entry.filename}:{entry.lineno} in {entry.name}"
    last = stack[-1] if stack else None
    return f"{last.filename}:{last.lineno} in {last.name}" if last else "?"


def block_signals() -> None:
    """Block every signal in the calling (helper) thread: the process's signals (the
    timers', a Ctrl-C) go to the main thread only, as if this thread did not exist."""
    try:
        signal.pthread_sigmask(signal.SIG_BLOCK, signal.valid_signals())
    except (AttributeError, OSError, ValueError):
        pass


class _Backstop:
    """The thread that stops a main-thread call the timers did not stop (see the module
    docstring). A call arms it with plain assignments and disarms it under a lock: it
    fires only under that lock while the call is still armed; an interrupt it sent that
    was not delivered (or was caught) when the call ended is taken by the call's own
    thread (see :data:`_ABSORB`)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._budget: CallBudget | None = None
        self._due = 0.0  # monotonic s: the next interrupt
        self._hard = 0.0  # monotonic s: the process ends
        self._fired = False
        self._thread: threading.Thread | None = None
        self._pid = 0

    def start(self) -> None:
        if self._thread is not None and self._pid == os.getpid() and self._thread.is_alive():
            return
        self._pid = os.getpid()  # (a forked child has no thread: it starts its own)
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name="soccer-sim-backstop",
                                        daemon=True)
        self._thread.start()

    def arm(self, budget: CallBudget) -> None:
        now = time.monotonic()
        self._due = now + backstop_limit(budget.wall)
        self._hard = now + hard_limit(budget.wall)
        self._budget = budget

    def _run(self) -> None:
        block_signals()
        main = threading.main_thread()
        while main.is_alive():
            time.sleep(_POLL)
            if self._budget is None:
                continue
            now = time.monotonic()
            if now < self._due:
                continue
            with self._lock:
                budget = self._budget
                if budget is None:
                    continue
                if now >= self._hard:
                    where = _where(main.ident or 0)
                    os.write(2, (f"soccer-sim: a controller's {budget.what} ({where}) ran "
                                 f"{hard_limit(budget.wall):g} s of wall time and could not "
                                 "be stopped (it disarmed the time budget's timers or "
                                 "swallowed the interrupt): the process ends; run untrusted "
                                 "controllers isolated\n").encode(errors="replace"))
                    os._exit(RUNAWAY_EXIT)
                self._fired = True
                self._due = now + BACKSTOP_REPEAT
                _set_async_exc(main.ident or 0, BudgetExceeded)


_backstop = _Backstop()


_SET_ASYNC_EXC = ctypes.pythonapi.PyThreadState_SetAsyncExc
_SET_ASYNC_EXC.argtypes = (ctypes.c_ulong, ctypes.py_object)  # (C conversions only)
_SET_ASYNC_EXC.restype = ctypes.c_int
# An exception sent to a thread whose call then ended first (or that caught it) is not
# withdrawn (``PyThreadState_SetAsyncExc(id, NULL)``): CPython 3.11 then keeps its
# "asynchronous exception pending" flag set with nothing to deliver, and the next call
# made under a trace function (a debugger, coverage, hypothesis's shrinker) spins in the
# interpreter's eval loop forever, which once stalled the test suite. The thread itself
# sends it a fresh one and takes it at once, in a loop of this many rounds (a backward
# jump is where the interpreter delivers it), which clears the flag.
_ABSORB = (0, 1, 2)


def _set_async_exc(thread_id: int, exc: type[BaseException]) -> None:
    """Raise ``exc`` in thread ``thread_id`` at its next bytecode."""
    _SET_ASYNC_EXC(thread_id, exc)


class _Watchdog:
    """A daemon thread that raises BudgetExceeded in one other thread past its limits.

    It sleeps until the CPU budget could at the earliest be spent (CPU time
    runs no faster than wall time), reads the thread's CPU clock, and sleeps
    again for what is left. Limits are armed and disarmed under a lock, and the
    watchdog fires only under it while still armed: once :meth:`call` has
    disarmed, no new exception can be sent, and one sent just before (not yet
    delivered) is taken by the watched thread itself (see :data:`_ABSORB`).
    """

    def __init__(self, thread_id: int) -> None:
        self.thread_id = thread_id
        self._owner = threading.current_thread()  # built in the thread it watches
        self._clock = time.pthread_getcpuclockid(thread_id)
        self._lock = threading.Lock()  # the condition's (taken directly: a C call)
        self._cv = threading.Condition(self._lock)
        self._armed: CallBudget | None = None
        self._cpu_end = 0.0  # s on the thread's CPU clock
        self._wall_end = 0.0  # s on the monotonic clock
        self._fired: str | None = None  # the message of the limit that fired
        self._closed = False
        self._depth = 0  # 1 inside a call (a nested one runs under it)
        self._thread = threading.Thread(target=self._run, name="soccer-sim-budget", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        block_signals()
        with self._cv:
            while not self._closed:
                budget = self._armed
                if budget is None:
                    if not self._owner.is_alive():
                        return  # the thread it watched has ended: nothing more to watch
                    self._cv.wait(_IDLE_CHECK)
                    continue
                cpu_left = self._cpu_end - time.clock_gettime(self._clock)
                wall_left = self._wall_end - time.monotonic()
                if cpu_left > 0 and wall_left > 0:
                    self._cv.wait(min(cpu_left, wall_left))
                    continue
                self._armed = None
                self._fired = budget.cpu_message if cpu_left <= 0 else budget.wall_message
                _set_async_exc(self.thread_id, BudgetExceeded)

    def call(self, budget: CallBudget, fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        if self._depth:  # inside another budgeted call of this thread: that budget holds
            return fn(*args, **kwargs)
        self._depth = 1
        try:
            return self._call(budget, fn, *args, **kwargs)
        finally:
            self._depth = 0

    def _call(self, budget: CallBudget, fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        with self._cv:
            self._fired = None
            self._cpu_end = time.clock_gettime(self._clock) + budget.seconds
            self._wall_end = time.monotonic() + budget.wall
            self._armed = budget
            self._cv.notify()
        error: BaseException | None = None
        result: Any = None
        try:
            result = fn(*args, **kwargs)
        except BaseException as exc:  # (disarmed below whatever the call raised)
            error = exc
        # Disarmed before any Python code runs (the condition's C lock, plain stores):
        # an exception sent meanwhile cannot arrive before, and is taken just after.
        with self._lock:
            self._armed = None
            fired = self._fired
            self._fired = None
        if fired:  # see _ABSORB: sent, maybe not delivered: taken here, not withdrawn
            try:
                _SET_ASYNC_EXC(self.thread_id, BudgetExceeded)
                for _ in _ABSORB:
                    pass
            except BudgetExceeded:
                pass
        if isinstance(error, BudgetExceeded):
            # raised as a bare class in the controller's frames: keep that traceback
            # (it names the controller's file:line), give it its message
            error.args = (fired or budget.cpu_message,)
        if error is not None:
            raise error
        if fired:  # sent but not delivered inside the call: the call overran all the same
            raise BudgetExceeded(fired)
        return result  # type: ignore[no-any-return]

    def close(self) -> None:
        with self._cv:
            self._closed = True
            self._cv.notify()

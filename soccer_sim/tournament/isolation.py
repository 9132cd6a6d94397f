"""``isolation: process``: an entrant's controller in a process of its own.

The game's process starts one child per team (per drill robot) from a fork
server: a fresh interpreter that imported the controller code and nothing
else. The child builds the controller and answers one request per tick; it
holds nothing but the controller, so it cannot reach the world, the referee or
the other team. What the child prints (fds 1 and 2) goes to a pipe the game's
process drains into the controller's capped log. A tournament's match does not
wait for its children to build their controllers: it builds the match meanwhile
and waits at the first reset (:meth:`ProcessController.prepare_reset`). The
children run as batch processes (``SCHED_BATCH`` where there is one), and a
game's end kills them without waiting for them to end.

A tick costs one round trip on two pipes and nothing pickled. The full
observations (with the field and the robot's limits) cross once, pickled, at
``reset``. Every tick the game's process writes the time, the ball and the
robots' states as packed doubles into a block of memory it shares with the
child (one block for the team when its robots see the same world, as with
perfect sensing; one per robot otherwise; a drill's target with it) and wakes
the child with one byte; the robots asked and their match info cross, pickled,
only when they change. The child rebuilds each robot's
:class:`~soccer_sim.sim.observation.Observation` around its own copies,
converts the answer by the guard's own checks (the same conversion as
in-process, omni commands included), writes it back into the shared block as
five doubles a robot and answers with one byte. That per-tick packing and
unpacking, on both sides, is :mod:`.wire` (compiled in the native build). The
match hands every isolated team its observations before asking any
(:meth:`ProcessController.prepare`), so that the teams' processes compute at
the same time; it trusts a proxy with its own budget by its type
(:mod:`soccer_sim.control.remote`).

In the child each act runs under the CPU-time budget (a Python loop is
stopped there, with its file:line); an answer that does not come within the
wall-time backstop gets the child killed (``SIGKILL``: this also stops a
controller stuck in native code) and the call fails with a budget failure; a
child that dies fails the call too. Failures
inside the child cross as :class:`~soccer_sim.errors.Failure`
values, so they keep the controller's own file:line.

Seen from the game, a team's proxy is a team controller (``kind = "team"``),
whether the entrant is one or a robot controller: then the child holds one
instance per robot, reset with the seeds a match gives robot controllers.
"""

from __future__ import annotations

import io
import math
import mmap
import multiprocessing
import os
import pickle
import select
import signal
import struct
import sys
import tempfile
import time
import types
from functools import partial
from multiprocessing.connection import Connection
from typing import Any

from ..control import ControllerCrash, ControllerSpec, Failure, build, exits, failure_of, kind_of
from ..control.budget import SETUP_TIMEOUT, CallBudget, default_wall
from ..control.guard import (
    Guard,
    checked_team_commands,
    command_check,
    takes_lateral,
)
from ..control.output import CappedLog, drain
from ..control.plain import plain_team
from ..control.remote import remote
from ..errors import ReportedFailure
from ..sim.observation import Observation
from . import wire

_WALL_MARGIN = 0.5  # s past the child's own wall backstop before the parent kills it

# Every message on the two pipes starts with one byte: a request's is wire.ACT (and its
# flags), or this one
_FRAME = b"p"  # a pickle follows: its length (4 bytes, little-endian), then the pickle
_OK = b"k"  # the answer: the commands are in the shared block
_LENGTH = struct.Struct("<I")
_REQUESTS = tuple(bytes((wire.ACT | flags,)) for flags in range(4))  # by the flags


def _frame(message: Any) -> bytes:
    data = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    return _FRAME + _LENGTH.pack(len(data)) + data


def _write_all(fd: int, data: bytes) -> None:
    """All of ``data`` on ``fd`` (a signal handler may cut a write short)."""
    written = os.write(fd, data)  # (a tick's request: one byte, written at once)
    if written == len(data):
        return
    view = memoryview(data)[written:]
    while view:
        view = view[os.write(fd, view):]


def _read_exact(fd: int, size: int) -> bytes:
    parts = []
    while size:
        part = os.read(fd, size)
        if not part:
            raise EOFError
        parts.append(part)
        size -= len(part)
    return b"".join(parts)


def _read_frame(fd: int) -> Any:
    """A frame from the parent (the child's side: the parent is trusted)."""
    (size,) = _LENGTH.unpack(_read_exact(fd, _LENGTH.size))
    return pickle.loads(_read_exact(fd, size))


# The most a child's frame may be: a status and a failure of a few lines (its traceback
# is cut to a few kB where it is made, failure.py).
_MAX_ANSWER = 1 << 20


class _AnswerUnpickler(pickle.Unpickler):
    """Unpickles what a child sends, which its controller may have written itself: a
    pickle can name any callable to run as it loads (``os.system``), so only the one
    class an answer holds is found; anything else is a broken answer."""

    def find_class(self, module: str, name: str) -> Any:
        if (module, name) == (Failure.__module__, Failure.__qualname__):
            return Failure
        raise pickle.UnpicklingError(f"a child's answer may not name {module}.{name}")


def _read_answer(fd: int) -> tuple[str, Failure | None]:
    """A frame from a child: ``("ok", None)`` or ``("fail", Failure)``, checked (an
    oversized, malformed or forged frame raises ``pickle.UnpicklingError``)."""
    (size,) = _LENGTH.unpack(_read_exact(fd, _LENGTH.size))
    if size > _MAX_ANSWER:
        raise pickle.UnpicklingError(f"a child's answer of {size} bytes")
    try:
        message = _AnswerUnpickler(io.BytesIO(_read_exact(fd, size))).load()
    except (pickle.UnpicklingError, EOFError, OSError):
        raise
    except Exception as exc:  # whatever else a forged pickle makes the loader raise
        raise pickle.UnpicklingError(f"a broken answer: {type(exc).__name__}") from None
    if (type(message) is tuple and len(message) == 2
            and (message == ("ok", None)
                 or (message[0] == "fail" and type(message[1]) is Failure
                     and type(message[1].exception) is str
                     and type(message[1].traceback) is str
                     and (message[1].where is None or type(message[1].where) is str)))):
        return message
    raise pickle.UnpicklingError("a child's answer is neither ok nor a failure")


def _shared_file(size: int) -> int:
    """A file descriptor of ``size`` bytes of memory (a memfd; an unlinked temporary file
    where there is none): freed by the system once its last holder closes or dies, so a
    killed process leaves nothing behind."""
    if hasattr(os, "memfd_create"):
        fd = os.memfd_create("soccer-sim-isolation", getattr(os, "MFD_CLOEXEC", 0))
    else:  # pragma: no cover - (no memfd: macOS)
        with tempfile.TemporaryFile() as handle:
            fd = os.dup(handle.fileno())
    os.ftruncate(fd, size)
    return fd


def _serve(request: int, answer: int, memory: int, spec: ControllerSpec,
           defaults: dict[str, Any], mode: str, budget: float, setup_timeout: float) -> None:
    """The child: build, then answer ``reset`` and ``act`` until the request pipe closes.
    Each act runs under the CPU budget here, so that a Python loop is stopped with its
    file:line; the parent kills the child past the wall-time backstop."""
    timed = CallBudget(budget, isolated=True)
    checker = Guard()
    # one budget for every robot's __init__ and reset: a team's, not a robot's
    setup = CallBudget(setup_timeout, setup_timeout, what="reset")
    controllers: list[Any] = []
    by_id: dict[int, Any] = {}  # robots mode: each robot's own controller
    reader: wire.StateReader | None = None  # made at reset
    unicycles: frozenset[int] = frozenset()
    block: Any = None  # the shared memory, mapped at reset
    answer_at = 0
    try:
        controllers.append(build(spec, defaults=defaults, timeout=setup_timeout))
        if mode == "auto":  # decided by what was built, here: the parent imports nothing
            mode = "team" if kind_of(controllers[0]) == "team" else "robots"
        team = mode == "team"
        _write_all(answer, _frame(("ok", None)))
    except ControllerCrash as exc:
        _write_all(answer, _frame(("fail", exc.failure)))
        return
    except BaseException as exc:
        _write_all(answer, _frame(("fail", failure_of(exc))))
        return
    while True:
        try:
            kind = os.read(request, 1)
        except OSError:
            return
        if not kind:
            return
        try:
            if kind == _FRAME:
                message = _read_frame(request)
                if message[0] == "update":  # (an act follows)
                    if reader is not None:
                        reader.update(*message[1:])
                    continue
                _, observations, seed, size, answer_at = message  # reset
                if block is None or len(block) < size:
                    if block is not None:
                        block.close()
                    block = mmap.mmap(memory, size)
                reader = wire.StateReader(observations)
                unicycles = frozenset(o.me.id for o in observations if not takes_lateral(o))
                setup.call(_reset_all, controllers, spec, defaults, mode, observations, seed)
                by_id = {o.me.id: c for c, o in zip(controllers, observations, strict=False)}
                _write_all(answer, _frame(("ok", None)))
                continue
            if reader is None:  # (an act before any reset: the parent never sends one)
                raise EOFError
            obs = reader.read(block, kind[0])
            # Each answer is converted here, by the guard's own checks, to plain
            # Commands of three or five floats (or a failure): the same conversion as
            # in-process (a lateral command refused for a unicycle), and nothing of the
            # controller's own classes crosses back.
            if team:
                raw = timed.call(controllers[0].act, obs)
                commands = raw if plain_team(raw, reader.ids) else _answer(checker.checked(
                    raw, partial(checked_team_commands, team_ids=reader.ids,
                                 unicycles=unicycles)))
                wire.write_team(block, answer_at, reader.ids, commands)
            elif mode == "robots":
                wire.write_commands(block, answer_at, [
                    _answer(checker.checked(timed.call(by_id[o.me.id].act, o),
                                            command_check(o))) for o in obs])
            else:
                wire.write_commands(block, answer_at, [
                    _answer(checker.checked(timed.call(controllers[0].act, obs[0]),
                                            command_check(obs[0])))])
            os.write(answer, _OK)
        except BaseException as exc:
            _write_all(answer, _frame(("fail", failure_of(exc))))


def _answer(checked: tuple[Any, Failure | None]) -> Any:
    value, failure = checked
    if failure is not None:
        raise ReportedFailure(failure)
    return value


def _reset_all(controllers: list[Any], spec: ControllerSpec, defaults: dict[str, Any],
               mode: str, observations: tuple[Observation, ...], seed: int) -> None:
    """Build the rest of a team's robot controllers and reset them all (one budget)."""
    if mode == "robots":
        while len(controllers) < len(observations):
            controllers.append(build(spec, defaults=defaults))
        first = observations[0].me.id
        for ctrl, obs in zip(controllers, observations, strict=False):
            ctrl.reset(obs, seed=seed - first + obs.me.id)
    else:
        controllers[0].reset(observations if mode == "team" else observations[0], seed=seed)


# imported once in the fork server, not in each child: the controller code, and what it
# imports lazily on first use (numpy.random: 30-50 ms in every child's first reset)
_PRELOAD = ["soccer_sim.tournament.isolation", "soccer_sim.controllers", "numpy.random"]


# children killed by ProcessController.stop and not waited for (a game's end need not
# wait for the system to tear them down): reaped, their descriptors closed, once ended
_KILLED: list[Any] = []


def _reap() -> None:
    """Reap the stopped children that have ended (without waiting for the others)."""
    for process in list(_KILLED):
        if process.exitcode is not None:  # (a poll)
            try:
                _KILLED.remove(process)
            except ValueError:  # (reaped by another thread playing a game meanwhile)
                continue
            process.close()


def wait_stopped() -> None:
    """Wait for every stopped child to end, and reap it (a benchmark counts their
    teardown in the game that stopped them)."""
    for process in list(_KILLED):
        process.join()
    _reap()


def _context() -> Any:
    """The fork server's context (started on first use, with the controller code
    imported once there)."""
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload(_PRELOAD)
    return ctx


def _start_bare(process: Any) -> None:
    """``process.start()`` without the program's ``__main__`` module: multiprocessing would
    have the child import it again (a script's top-level code), but the child is to hold
    the controller and nothing else."""
    main = sys.modules["__main__"]
    sys.modules["__main__"] = types.ModuleType("__main__")
    try:
        process.start()
    finally:
        sys.modules["__main__"] = main


def _become_child(cwd: str, output: int) -> None:
    """What every child of the fork server does first, holding user code: work in the
    game's directory (``file.py:Class`` names are found from there), print to
    ``output`` only (line-buffered: a child killed or ended by ``os._exit`` loses
    nothing it printed), leave Ctrl-C to the game's process, and let an ``os._exit`` of
    the controller's end this process for real (the parent reports the death: the same
    forfeit as the in-process trap's, exits.py)."""
    os.chdir(cwd)
    os.dup2(output, 1)
    os.dup2(output, 2)
    sys.stdout = open(1, "w", buffering=1, closefd=False)
    sys.stderr = open(2, "w", buffering=1, closefd=False)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGALRM, signal.SIG_DFL)
    exits.disable()


def _child(request: Connection, answer: Connection, output: Connection, memory: Connection,
           spec: ControllerSpec, defaults: dict[str, Any], mode: str, budget: float,
           setup_timeout: float, cwd: str) -> None:
    """The child process: its output on the pipe the parent drains, then :func:`_serve`
    (the connections only carry file descriptors here: raw pipe ends and the shared
    memory's file); it ends with ``os._exit`` (0, or 1 when serving failed)."""
    code = 0
    try:
        _become_child(cwd, output.fileno())
        output.close()
        # a batch process (same share of the CPU): woken by the game's byte it does not
        # preempt the game's process at once, which then wakes the other team's child
        # too before either runs (on a busy machine the two otherwise run one after the
        # other on the game's core, a switch more each tick)
        if hasattr(os, "SCHED_BATCH"):
            try:
                os.sched_setscheduler(0, os.SCHED_BATCH, os.sched_param(0))
            except OSError:
                pass
        _serve(request.fileno(), answer.fileno(), memory.fileno(), spec, defaults, mode,
               budget, setup_timeout)
    except BaseException:
        code = 1
    finally:
        os._exit(code)


@remote
class ProcessController:
    """A controller running in a child process (see the module docstring).

    ``mode``: ``"team"`` (a team controller), ``"robots"`` (one robot controller
    per robot of the team, seen as a team controller), ``"auto"`` (either, as the
    child finds once built: the parent need not import the controller) or
    ``"robot"`` (a drill's single robot). ``budget`` is the CPU time (s) an ``act`` may take; past
    ``default_wall(budget)`` of wall time (and a margin) the child is killed.
    ``setup_timeout`` (s) bounds the ``__init__`` and, for the whole team at once,
    the ``reset`` the same way. With ``wait`` False the constructor returns once the
    child is started, and :meth:`wait_ready` waits for its ``__init__`` (several
    children then build their controllers at the same time).
    """

    def __init__(self, spec: ControllerSpec, *, mode: str, budget: float,
                 defaults: dict[str, Any] | None = None,
                 setup_timeout: float = SETUP_TIMEOUT, log: CappedLog | None = None,
                 wait: bool = True) -> None:
        self.kind = "robot" if mode == "robot" else "team"
        self.name = spec.label  # how the match labels this team
        self.mode = mode
        self.budget = budget  # s of CPU time per act, enforced in the child
        # s of wall time per act, enforced here by killing the child (a native hang)
        self.wall = default_wall(budget) + _WALL_MARGIN
        self.setup_wall = setup_timeout + _WALL_MARGIN  # s for __init__, for reset
        # what the controller prints: its fds 1 and 2 on a pipe, drained here into ``log``
        # (capped; by default kept in memory and dropped with this proxy)
        self.log = log if log is not None else CappedLog()
        self._alive = False
        self._killed = False  # (stop: killed, not waited for yet)
        # Raw pipes (a byte a tick each way) and the shared memory the states and the
        # answers cross in; the child gets its ends wrapped in Connections, which is how
        # a file descriptor is handed to a child of the fork server.
        request_read, self._request_fd = os.pipe()
        self._answer_fd, answer_write = os.pipe()
        out_read, out_write = os.pipe()
        self._memory = _shared_file(mmap.PAGESIZE)
        self._size = mmap.PAGESIZE
        self._block = mmap.mmap(self._memory, self._size)
        self._answer_at = 0
        ends = [Connection(request_read), Connection(answer_write), Connection(out_write),
                Connection(os.dup(self._memory))]
        _reap()
        # The child comes from a fork server: a fresh interpreter that imported the
        # controller code and nothing else, never this process with its games.
        self._process = _context().Process(
            target=_child, name=f"soccer-sim-controller {spec.label}"[:60],
            args=(*ends, spec, defaults or {}, mode, budget, setup_timeout, os.getcwd()),
            daemon=False)
        try:
            _start_bare(self._process)  # (the server has its copies of the ends now)
        except BaseException:
            for fd in (self._request_fd, self._answer_fd, out_read, self._memory):
                os.close(fd)
            self._block.close()
            raise
        finally:
            for end in ends:
                end.close()  # the drain sees the end of the pipe when the child ends
        self._alive = True
        drain(out_read, self.log)
        self.pid = self._process.pid
        self._poll = select.poll()
        self._poll.register(self._answer_fd, select.POLLIN)
        self._pending: Any = None  # the observations of a request sent ahead (prepare)
        self._pending_reset: tuple[Any, int] | None = None  # (observations, seed): ahead
        # what the child was told last (see _send): the robots asked, their match info
        # and targets (None: unknown, sent again)
        self._writer = wire.StateWriter()
        self._ready = False  # the child's __init__ answered
        self._init_failure: Failure | None = None  # ...with this failure
        if wait:
            self.wait_ready()

    def wait_ready(self) -> None:
        """Wait for the child's ``__init__``: its failure raises ReportedFailure."""
        if not self._ready:
            self._ready = True
            self._receive(self.setup_wall, "__init__")

    def _started(self) -> None:
        """Wait for the child's ``__init__`` if nobody did (``wait`` False and no
        :meth:`wait_ready`: the game was built while the child built the controller); a
        failed ``__init__`` fails this reset, and every later one, as an ``__init__``
        failure."""
        if not self._ready:
            try:
                self.wait_ready()
            except ReportedFailure as exc:
                self._init_failure = exc.failure.during("__init__")
                self.close()
        if self._init_failure is not None:
            raise ReportedFailure(self._init_failure)

    def _receive(self, timeout: float, stage: str) -> Any:
        """The child's answer: None for the commands in the shared block, else the value
        it sent; its failure raises :class:`~soccer_sim.errors.ReportedFailure`."""
        if not self._alive:
            raise ReportedFailure(Failure("the controller's process has ended", None))
        try:
            if not self._poll.poll(max(0, math.ceil(timeout * 1000))):
                self.close()
                raise ReportedFailure(Failure(
                    f"BudgetExceeded: {stage} took more than {timeout:g} s of wall time "
                    "(its process was killed)", None))
            kind = os.read(self._answer_fd, 1)
            if kind == _OK:
                return None
            if kind != _FRAME:
                raise EOFError
            _, value = _read_answer(self._answer_fd)
        except pickle.UnpicklingError as exc:  # written by the controller's own code
            self.close()
            raise ReportedFailure(Failure(f"the controller's process sent a broken "
                                          f"answer ({exc})", None)) from None
        except (EOFError, OSError):
            code = self.close()
            raise ReportedFailure(Failure(f"the controller's process died ({code})",
                                          None)) from None
        except BaseException:
            self.close()  # the game's own budget or a Ctrl-C: do not leave it running
            raise
        if value is not None:  # ("fail", a Failure): _read_answer allows nothing else
            raise ReportedFailure(value)
        return value

    def _send(self, data: bytes) -> None:
        if not self._alive:
            raise ReportedFailure(Failure("the controller's process has ended", None))
        try:
            _write_all(self._request_fd, data)
        except OSError:
            code = self.close()
            raise ReportedFailure(Failure(f"the controller's process died ({code})",
                                          None)) from None
        except BaseException:
            self.close()
            raise

    def prepare_reset(self, observations: Any, *, seed: int = 0) -> None:
        """Send the ``reset`` now, so that the child resets while the game's process resets
        the others; :meth:`reset` with the same observations and seed gets the answer."""
        if self._alive and self._pending is None and self._pending_reset is None:
            try:
                self._started()
                self._send_reset(observations, seed)
            except ReportedFailure:
                return  # (reset finds out and says how it ended)
            self._pending_reset = (observations, seed)

    def reset(self, observations: Any, *, seed: int = 0) -> None:
        """Reset the controller(s) in the child with the full observations."""
        self._started()
        ahead, self._pending_reset = self._pending_reset, None
        if ahead is None or ahead[1] != seed or not wire.same(ahead[0], observations):
            if ahead is not None:  # (sent ahead with other observations: its answer dropped)
                self._receive(self.setup_wall, "reset")
            self._settle()
            self._send_reset(observations, seed)
        self._receive(self.setup_wall, "reset")

    def _send_reset(self, observations: Any, seed: int) -> None:
        obs = (observations,) if self.mode == "robot" else tuple(observations)
        self._settle()
        size, answer_at = wire.layout(len(obs[0].robots), len(obs))
        if size > self._size:  # room for this world's states and answers
            os.ftruncate(self._memory, size)
            self._block.close()
            self._block = mmap.mmap(self._memory, size)
            self._size = size
        self._answer_at = answer_at
        self._writer.told(obs)
        self._send(_frame(("reset", obs, seed, self._size, answer_at)))

    def _settle(self) -> None:
        """Take (and drop) the answer to a request sent ahead and never asked for."""
        if self._pending is not None:
            self._pending = None
            self._receive(self.wall, "act")

    def prepare(self, observations: Any) -> None:
        """Send this tick's observations now, so that the child computes while the game's
        process asks the others; :meth:`act` with the same observations gets the answer."""
        if self._alive and self._pending is None:
            try:
                self._request(observations)
            except ReportedFailure:
                return  # (act finds out and says how it ended)
            self._pending = observations

    def _request(self, observations: Any) -> None:
        """This tick's request: the states into the shared block, then one byte (after
        the robots asked, their match info and targets, pickled, when they changed)."""
        flags, update = self._writer.write(
            self._block, (observations,) if self.mode == "robot" else observations)
        if update is None:
            self._send(_REQUESTS[flags - wire.ACT])
        else:
            self._send(_frame(("update", *update)) + _REQUESTS[flags - wire.ACT])

    def act(self, observations: Any) -> Any:
        """The child's answer to this tick's observations (sent now, or already sent by
        :meth:`prepare`)."""
        pending = self._pending
        if pending is not None:
            self._pending = None
            if not wire.same(pending, observations):
                self._receive(self.wall, "act")  # (asked about other observations: dropped)
                self._request(observations)
        else:
            self._request(observations)
        self._receive(self.wall, "act")
        if self.mode == "robot":
            return wire.read_command(self._block, self._answer_at)
        return self._writer.read_commands(self._block, self._answer_at)

    def stop(self) -> None:
        """Kill the child without waiting for it to end: a game stops all its children
        at its end; :meth:`close` then does not wait for them either (they are reaped
        once ended, when a later child starts)."""
        if not self._alive or self._killed:
            return
        self._killed = True
        self._process.kill()

    def close(self) -> str:
        """Kill the child (if still running) and say how it ended."""
        if not self._alive:
            return "ended"
        self._alive = False
        for fd in (self._request_fd, self._answer_fd, self._memory):
            try:
                os.close(fd)
            except OSError:
                pass
        self._block.close()
        if self._killed:  # stopped: it ends by itself (nothing to wait for here)
            _KILLED.append(self._process)
            return "killed"
        self._process.kill()
        self._process.join()
        code = self._process.exitcode
        self._process.close()
        if code is not None and code < 0:
            return f"signal {-code}"
        return f"exit status {code}"


# ------------------------------------------------------------- checking an entrant
_MAX_PROBE = 64 * 1024  # bytes of a probe's answer (a kind, a digest, one line)


def _probe_child(answer: Connection, spec: ControllerSpec, setup_timeout: float,
                 cwd: str) -> None:
    """A probe's child: resolve ``spec`` (importing its code, here only), say its kind
    and its code's fingerprint, then build it once and say whether its name and
    parameters hold; each answer one JSON line (nothing here is unpickled by the
    parent). Ends with ``os._exit``."""
    import json

    from .fingerprint import code_fingerprint

    code = 0
    try:
        fd = answer.fileno()
        _become_child(cwd, os.open(os.devnull, os.O_WRONLY))  # (its prints not kept)

        def say(**message: Any) -> None:
            _write_all(fd, json.dumps(message).encode() + b"\n")

        from ..control import ControllerNameError, resolve

        try:
            kind = resolve(spec.name).kind
        except ControllerNameError as exc:
            say(error=exc.message)
            return
        say(kind=kind, fingerprint=code_fingerprint(spec))
        try:
            build(spec, timeout=setup_timeout)
        except ControllerNameError as exc:
            say(error=exc.message)
            return
        except ControllerCrash:
            pass  # its own failure: left to the games, which forfeit it
        say(built=True)
    except BaseException:
        code = 1
    finally:
        os._exit(code)


def probe(spec: ControllerSpec, *, setup_timeout: float = SETUP_TIMEOUT) -> tuple[str, str]:
    """Check an entrant that is to be isolated without running its code here: a child of
    the fork server imports it, reports its kind ("robot" or "team") and its code's
    fingerprint (:func:`~soccer_sim.tournament.fingerprint.code_fingerprint`), and builds it
    once. A bad name or parameter (found there) raises ControllerNameError; an
    ``__init__`` that fails, hangs or ends its process is the games' to forfeit. A
    module that ends its process while being imported, or does not answer within
    ``setup_timeout`` and a margin, is a ControllerNameError too."""
    import json

    from ..errors import ControllerNameError, one_line

    read_fd, write_fd = os.pipe()
    end = Connection(write_fd)
    _reap()
    process = _context().Process(target=_probe_child, name="soccer-sim-probe",
                                 args=(end, spec, setup_timeout, os.getcwd()), daemon=False)
    try:
        _start_bare(process)
    finally:
        end.close()
    buffer = b""
    answers: list[dict[str, Any]] = []
    poll = select.poll()
    poll.register(read_fd, select.POLLIN)
    deadline = time.monotonic() + 2 * (setup_timeout + _WALL_MARGIN)  # import, then build
    try:
        while len(buffer) <= _MAX_PROBE:
            left = deadline - time.monotonic()
            if left <= 0 or not poll.poll(math.ceil(left * 1000)):
                break
            part = os.read(read_fd, 4096)
            if not part:
                break
            buffer += part
    finally:
        os.close(read_fd)
        process.kill()
        process.join()
        exitcode = process.exitcode
        process.close()
    for line in buffer.split(b"\n")[:-1][:3]:
        try:
            message = json.loads(line)
        except ValueError:
            break
        if not isinstance(message, dict):
            break
        answers.append(message)
    label = spec.label
    for message in answers:
        if isinstance(message.get("error"), str):
            raise ControllerNameError(one_line(message["error"]))
    first = answers[0] if answers else {}
    kind, fingerprint = first.get("kind"), first.get("fingerprint")
    if kind not in ("robot", "team") or not isinstance(fingerprint, str) \
            or len(fingerprint) > 64:
        how = (f"its process ended (exit status {exitcode})" if exitcode is not None
               and exitcode >= 0 else "its process did not answer in time"
               if not buffer else "its process answered nonsense")
        raise ControllerNameError(f"controller {label!r}: cannot check it in a process of "
                                  f"its own: {how}")
    return kind, fingerprint

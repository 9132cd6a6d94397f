"""Calling into controllers: their failures become values, their answers are checked.

A controller is user code. Whatever it does (raise, return garbage, ``sys.exit``,
``os._exit``: see :mod:`.exits`) is turned into a :class:`~soccer_sim.errors.Failure`
the match or drill can report, except the user's own Ctrl-C; with ``strict`` the
original exception propagates instead, with its traceback, for debugging.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Container, Iterable, Mapping, MutableSequence, Sequence
from typing import Any, TypeVar

from ..errors import BadCommand, Failure, short_repr
from ..sim.observation import Command
from . import budget as budget_module
from . import exits
from .budget import CallBudget
from .failure import failure_of, install_interrupt_flag, is_users_interrupt
from .plain import plain_command as _plain
from .plain import plain_team

T = TypeVar("T")
R = TypeVar("R")


def checked_command(value: Any, *, lateral: bool = True) -> Command:
    """``value`` as a finite :class:`Command` of floats with a kick >= 0, else BadCommand.
    With ``lateral`` False (a unicycle robot's answer) a command with ``vy`` != 0 is one
    too: a unicycle cannot move sideways, and ignoring it would hide the mistake."""
    if _plain(value):
        return value  # type: ignore[no-any-return]
    if not isinstance(value, Command):
        raise BadCommand(f"act returned {short_repr(value)}, not a Command")
    # Read the tuple's own slots: a subclass cannot answer one thing here and
    # another to the world.
    size = tuple.__len__(value)
    if size not in (3, 5):
        raise BadCommand(f"act returned {short_repr(value)}: a Command holds 3 or 5 numbers")
    v, omega, kick = (tuple.__getitem__(value, 0), tuple.__getitem__(value, 1),
                      tuple.__getitem__(value, 2))
    extra = (tuple.__getitem__(value, 3), tuple.__getitem__(value, 4)) if size == 5 else ()
    if type(v) is not float or type(omega) is not float or type(kick) is not float:
        for part in (v, omega, kick):
            if isinstance(part, bool) or not isinstance(part, numbers.Real):
                raise BadCommand(f"act returned {short_repr(value)}: v, omega and kick "
                                 "must be numbers")
        try:  # a Real's own __float__ may overflow (10**400) or raise anything
            v, omega, kick = float(v), float(omega), float(kick)
        except Exception:
            raise BadCommand(f"act returned {short_repr(value)}: v, omega and kick "
                             "must be numbers a float can hold") from None
        command = Command(v, omega, kick, *extra)
    elif type(value) is not Command:
        command = Command(v, omega, kick, *extra)
    else:
        command = value
    if not (math.isfinite(v) and math.isfinite(omega) and math.isfinite(kick)):
        raise BadCommand(f"act returned a non-finite command {short_repr(command)}")
    if kick < 0:
        raise BadCommand(f"act returned a negative kick {short_repr(command)}")
    if extra:
        command = _checked_extra(command, v, omega, kick, extra, lateral)
    return command


def _checked_extra(value: Command, v: float, omega: float, kick: float,
                   extra: tuple[Any, ...], lateral: bool) -> Command:
    """A 5-number command's ``vy`` and ``dribble`` checked (``dribble``: a bool or a
    number >= 0, kept as a float)."""
    vy, dribble = extra
    if isinstance(vy, bool) or not isinstance(vy, numbers.Real) \
            or not isinstance(dribble, numbers.Real):
        raise BadCommand(f"act returned {short_repr(value)}: vy must be a number and "
                         "dribble a number or a bool")
    try:
        vy, dribble = float(vy), float(dribble)
    except Exception:
        raise BadCommand(f"act returned {short_repr(value)}: vy and dribble must be "
                         "numbers a float can hold") from None
    if not (math.isfinite(vy) and math.isfinite(dribble)):
        raise BadCommand(f"act returned a non-finite command {short_repr(value)}")
    if dribble < 0:
        raise BadCommand(f"act returned a negative dribble {short_repr(value)}")
    if vy != 0.0 and not lateral:
        raise BadCommand(f"act returned a lateral velocity vy={vy!r} for a unicycle robot "
                         "(drive: unicycle), which cannot move sideways: only omni robots "
                         "take vy")
    return Command(v, omega, kick, vy, dribble)


def takes_lateral(observation: Any) -> bool:
    """Whether the robot an observation is for may be sent ``vy`` (its spec's drive is
    omni)."""
    return getattr(getattr(observation, "robot_spec", None), "drive", None) == "omni"


def checked_team_commands(value: Any, team_ids: Sequence[int],
                          unicycles: Container[int] = ()) -> dict[int, Command]:
    """A team controller's answer as robot id -> Command, for its own robots only;
    a lateral command for one of ``unicycles`` is a BadCommand."""
    if type(value) is dict or isinstance(value, Mapping):
        out: dict[int, Command] = {}
        # Only an integer is a robot id (numpy's too, kept as an int): 3.0 == 3, and an
        # object can claim to equal any id, but neither may reach the world as an index.
        for key, command in value.items():
            robot_id = int(key) if isinstance(key, numbers.Integral) \
                and not isinstance(key, bool) else None
            if robot_id is None or robot_id not in team_ids:
                raise BadCommand(f"act returned a command for robot {short_repr(key)}, "
                                 f"which is not one of its robots {tuple(team_ids)}")
            out[robot_id] = checked_command(command, lateral=robot_id not in unicycles)
        return out
    if isinstance(value, Sequence) and not isinstance(value, str | bytes | Command):
        if len(value) != len(team_ids):
            raise BadCommand(f"act returned {len(value)} commands for {len(team_ids)} robots")
        return {robot_id: checked_command(c, lateral=robot_id not in unicycles)
                for robot_id, c in zip(team_ids, value, strict=True)}
    raise BadCommand(f"act returned {short_repr(value)}, not a mapping of robot id to Command")


# s of CPU time (and of wall time) a controller's __init__ and reset may take, always
# (with or without a budget per act): enough to build a grid or load a policy, and one
# that never returns cannot hang a match or a tournament (read when a Guard is made)
SETUP_TIMEOUT = budget_module.SETUP_TIMEOUT


class Guard:
    """Runs controller code; ``call`` returns (result, None) or (None, Failure).

    With ``strict`` every failure is raised instead (the original exception,
    with its traceback), so a debugger or ``--strict`` sees where it happened.
    ``act_timeout`` (s of CPU time) bounds each ``act``, ``act_wall`` (s) replaces
    its default wall-time backstop; ``setup_timeout`` (s of CPU and of wall time,
    default :data:`SETUP_TIMEOUT`) bounds each ``__init__`` and ``reset``, always.
    """

    def __init__(self, *, strict: bool = False, act_timeout: float | None = None,
                 act_wall: float | None = None, setup_timeout: float | None = None) -> None:
        self.strict = strict
        # s of CPU time per ``ask`` (a controller's act), see budget.py; None: no limit.
        # ``act_wall`` (s) replaces the budget's default wall-time backstop.
        self.budget = None if act_timeout is None else CallBudget(act_timeout, act_wall)
        self.setup_timeout = float(SETUP_TIMEOUT if setup_timeout is None else setup_timeout)
        self.setup_budget = CallBudget(self.setup_timeout, self.setup_timeout, what="reset")
        self.init_budget = CallBudget(self.setup_timeout, self.setup_timeout, what="__init__")
        install_interrupt_flag()

    def call(self, fn: Callable[..., T], *args: Any, **kwargs: Any) -> tuple[T | None,
                                                                            Failure | None]:
        """``fn(*args, **kwargs)``, its failure caught (see the class docstring); an
        ``os._exit`` it calls is a failure too (:mod:`.exits`)."""
        ident = exits.enter()
        try:
            try:
                return fn(*args, **kwargs), None
            finally:
                exits.leave(ident)
        except BaseException as exc:
            if self.strict or is_users_interrupt(exc):
                raise
            return None, failure_of(exc)

    def setup(self, reset: Callable[..., Any], *args: Any,
              **kwargs: Any) -> tuple[Any, Failure | None]:
        """:meth:`call` for a controller's ``reset``, bounded by ``setup_timeout`` s, so
        that one that never returns fails instead."""
        return self.call(self.setup_budget.call, reset, *args, **kwargs)

    def setup_within(self, seconds: float, reset: Callable[..., Any], *args: Any,
                     **kwargs: Any) -> tuple[Any, Failure | None]:
        """:meth:`setup` with ``seconds`` left of a budget of ``setup_timeout`` s shared
        by several resets (a team's robot controllers share one); with nothing left the
        reset is not called and fails."""
        if seconds >= self.setup_timeout:
            return self.setup(reset, *args, **kwargs)
        total = budget_module.seconds_text(self.setup_timeout)
        if seconds <= 0:
            return None, Failure(f"BudgetExceeded: not called: its team's robots used up "
                                 f"their shared reset budget of {total}", None)
        shared = CallBudget(seconds, seconds, what="reset")
        note = f" (what its team had left of a shared {total})"
        shared.cpu_message += note
        shared.wall_message += note
        return self.call(shared.call, reset, *args, **kwargs)

    def construct(self, make: Callable[..., T], *args: Any, **kwargs: Any) -> T:
        """``make(*args, **kwargs)``, a controller's construction (its exceptions raised
        as they are), bounded by ``setup_timeout`` s, so that an ``__init__`` that never
        returns fails (``build`` reports it as a crash); an ``os._exit`` in it raises
        :class:`~soccer_sim.errors.ControllerExit` (:mod:`.exits`)."""
        ident = exits.enter()
        try:
            return self.init_budget.call(make, *args, **kwargs)
        finally:
            exits.leave(ident)

    def ask(self, act: Callable[[Any], Any], observation: Any,
            check: Callable[[Any], R]) -> tuple[R | None, Failure | None]:
        """``check(act(observation))``: a controller's answer, checked. A BadCommand is a
        failure of the answer, not of a line of code, so it names no file:line. With an
        ``act_timeout`` an act that overruns it fails with BudgetExceeded."""
        if self.budget is None:
            answer, failure = self.call(act, observation)
        else:
            answer, failure = self.call(self.budget.call, act, observation)
        if failure is not None:
            return None, failure
        return self._checked(answer, check)

    def checked(self, answer: Any, check: Callable[[Any], R]) -> tuple[R | None,
                                                                       Failure | None]:
        """``check(answer)`` (:func:`checked_command`, ...) as (value, None) or (None,
        Failure), as :meth:`ask` checks an answer: the one conversion of a returned
        command, used in-process and in an isolated controller's process alike."""
        return self._checked(answer, check)

    def _checked(self, answer: Any, check: Callable[[Any], R]) -> tuple[R | None,
                                                                        Failure | None]:
        ident = exits.enter()  # (the answer's own code may run: a Mapping's items...)
        try:
            try:
                return check(answer), None
            finally:
                exits.leave(ident)
        except BadCommand as exc:
            if self.strict:
                raise
            return None, Failure(failure_of(exc).exception, None)
        except BaseException as exc:  # the answer's own code raised (a Mapping's __iter__...)
            if self.strict or is_users_interrupt(exc):
                raise
            return None, failure_of(exc)

    def ask_each(self, controllers: Iterable[tuple[int, Any]], observations: Sequence[Any],
                 skip: Container[int],
                 out: MutableSequence[Command]) -> list[tuple[int, Failure]]:
        """Every robot controller's answer, as :meth:`ask` with :func:`checked_command`
        would give it, robot after robot: ``controllers`` are (robot id, controller)
        pairs; each one not in ``skip`` is asked ``act(observations[id])`` and its
        command goes into ``out[id]``. Returns the failures, in the order they
        happened (strict: the first is raised).

        This runs for every robot every tick, so a plain answer is checked inline and
        one call here serves the whole match's robot controllers; anything else takes
        the very path :meth:`ask` takes (same failures, same messages).
        """
        failures: list[tuple[int, Failure]] = []
        if self.budget is not None:  # a budget wraps every call: the general path
            for robot_id, ctrl in controllers:
                if robot_id in skip:
                    continue
                command, failure = self.ask(ctrl.act, observations[robot_id],
                                            command_check(observations[robot_id]))
                if failure is not None:
                    failures.append((robot_id, failure))
                elif command is not None:
                    out[robot_id] = command
            return failures
        ident = exits.enter()  # (once for the whole loop: :meth:`call`'s, inline)
        try:
            for robot_id, ctrl in controllers:
                if robot_id in skip:
                    continue
                act = ctrl.act  # (looked up outside the try, as ``ask(ctrl.act, ...)`` does)
                try:  # :meth:`call`, inline: this runs for every robot every tick
                    answer = act(observations[robot_id])
                except BaseException as exc:
                    if self.strict or is_users_interrupt(exc):
                        raise
                    failures.append((robot_id, failure_of(exc)))
                    continue
                if _plain(answer):
                    out[robot_id] = answer
                    continue
                command, failure = self._checked(answer,
                                                 command_check(observations[robot_id]))
                if failure is not None:
                    failures.append((robot_id, failure))
                elif command is not None:
                    out[robot_id] = command
        finally:
            exits.leave(ident)
        return failures

    def ask_team(self, act: Callable[[Any], Any], observations: Any,
                 team_ids: Sequence[int], *,
                 bounded: bool = False) -> tuple[dict[int, Command] | None, Failure | None]:
        """``ask(act, observations, checked_team_commands(team_ids=team_ids))``, with a
        plain dict of plain commands checked inline (a team controller's every tick).
        ``bounded``: ``act`` is a remote proxy's (:mod:`.remote`), which keeps the
        controller's time budget where it runs: no budget of this guard's, nor the
        ``os._exit`` trap, is armed around it; its answer is checked all the same."""
        def check(value: Any) -> dict[int, Command]:  # (which robots are unicycles: only here)
            return checked_team_commands(value, team_ids, _unicycles(observations, team_ids))

        if bounded:  # a remote proxy (remote.py): nothing of the controller runs here
            try:
                answer = act(observations)
            except BaseException as exc:
                if self.strict or is_users_interrupt(exc):
                    raise
                return None, failure_of(exc)
        elif self.budget is not None:
            return self.ask(act, observations, check)
        else:
            answer, failure = self.call(act, observations)
            if failure is not None:
                return None, failure
        if plain_team(answer, team_ids):  # a copy, as ask gives
            return dict(answer), None
        return self._checked(answer, check)


def command_check(observation: Any) -> Callable[[Any], Command]:
    """:func:`checked_command` for the robot ``observation`` is for: a lateral command
    is refused unless the robot is omni."""
    if takes_lateral(observation):
        return checked_command
    return _unicycle_command


def _unicycle_command(value: Any) -> Command:
    return checked_command(value, lateral=False)


def _unicycles(observations: Any, team_ids: Sequence[int]) -> frozenset[int]:
    """The robots of ``team_ids`` (observed in that order) that are not omni."""
    try:
        pairs = list(zip(team_ids, observations, strict=True))
    except (TypeError, ValueError):
        return frozenset(team_ids)
    return frozenset(robot_id for robot_id, obs in pairs if not takes_lateral(obs))

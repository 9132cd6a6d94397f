"""An isolated controller's tick on the wire: states and commands as doubles.

Every tick the game's process writes the time, the ball and the robots' states
(and a drill's point target) into the block of memory it shares with the
controller's process, and reads the commands back from it; the child rebuilds
the observations around its own copies of what does not change (the field, the
robot's limits, the match info: sent pickled, by :mod:`.isolation`, only when
they change). This module is that per-tick path and nothing else, on both
sides, so that it can be compiled (``setup.py``): it handles only the match's
own objects and plain floats. What a controller answers is checked by the guard
before it gets here (in the child), and again after (in the game's process:
the child may have written anything into the block).

The block: one block of states for the team when its robots see the same world
(perfect sensing) and have no point target, else one per robot asked; each block is
``HEAD`` doubles
(time, ball x, y, vx, vy), ``ROBOT`` doubles a robot in the world (x, y, theta,
vx, vy, omega) and, with :data:`TARGETS`, ``TARGET`` doubles of the robot's
target. The answers follow at ``answer_at``: ``WIDTH`` doubles a robot asked
(v, omega, kick, vy, dribble; NaN first: no command for this robot).
"""

from __future__ import annotations

import math
import struct
from typing import Any, Final

from ..sim.observation import BallState, Command, Observation, PointTarget, RobotState

HEAD: Final = 5  # doubles before the robots: time, ball x, y, vx, vy
ROBOT: Final = 6  # doubles per robot state: x, y, theta, vx, vy, omega
TARGET: Final = 4  # doubles of a point target
WIDTH: Final = 5  # doubles per command: v, omega, kick, vy, dribble (0, 0 for a 3-number one)
ACT: Final = 0x40  # the request byte: act on the states in the block; plus these flags:
PER_ROBOT: Final = 1  # one block of states per robot asked (else one for them all)
TARGETS: Final = 2  # each block ends with the robot's target

_STRUCTS: dict[int, struct.Struct] = {}
# an Observation's fields by place (compiled code reads a tuple's items directly)
_TIME: Final = 0
_ME: Final = 1
_BALL: Final = 2
_ROBOTS: Final = 3
_FIELD: Final = 4
_SPEC: Final = 5
_DT: Final = 6
_TARGET: Final = 7
_MATCH: Final = 8
_NONE = (math.nan, 0.0, 0.0, 0.0, 0.0)  # no command for this robot (never a checked one)


def doubles(count: int) -> struct.Struct:
    """The packing of ``count`` doubles (made once per count)."""
    packing = _STRUCTS.get(count)
    if packing is None:
        packing = _STRUCTS[count] = struct.Struct(f"<{count}d")
    return packing


def layout(robots: int, asked: int) -> tuple[int, int]:
    """(bytes of the block, offset of the answers in it) for ``robots`` robots in the
    world and ``asked`` robots asked: room for one block of states per robot asked, each
    with a target, then ``WIDTH`` doubles per robot asked."""
    states = asked * (HEAD + ROBOT * robots + TARGET)
    return 8 * (states + WIDTH * asked), 8 * states


def same(a: Any, b: Any) -> bool:
    """Are ``a`` and ``b`` the same observations: the same objects (one robot's), or
    sequences of the same objects (a team's)?"""
    if a is b:
        return True
    if type(a) not in (tuple, list) or type(b) not in (tuple, list) or len(a) != len(b):
        return False
    for x, y in zip(a, b, strict=True):
        if x is not y:
            return False
    return True


class StateWriter:
    """The game's side: each tick's states into the block, and what the child must be
    told besides (the robots asked, their match info and targets, when they change)."""

    def __init__(self) -> None:
        # what the child was told last: the robots asked, their match info and targets
        # (None: not told, sent with the next request)
        self.ids: tuple[int, ...] = ()
        self.infos: tuple[Any, ...] = ()
        self.targets: tuple[Any, ...] | None = ()

    def told(self, observations: tuple[Observation, ...]) -> None:
        """The child was given ``observations`` whole (a reset)."""
        self.ids = tuple([o.me.id for o in observations])
        self.infos = tuple([o.match for o in observations])
        self.targets = tuple([o.target for o in observations])

    def write(self, block: Any, observations: tuple[Observation, ...]
              ) -> tuple[int, tuple[Any, Any, Any] | None]:
        """This tick's states into ``block``; returns the request byte and, when the
        child must first be told of a change, ``(ids, infos, targets)`` (each None when
        unchanged)."""
        first = observations[0]
        robots, ball, t = first[_ROBOTS], first[_BALL], first[_TIME]
        shared = True
        for o in observations:
            if o[_ROBOTS] is not robots or o[_BALL] is not ball or o[_TIME] != t:
                shared = False  # (imperfect sensing: each robot sees its own world)
                break
        ids = tuple([o[_ME][0] for o in observations])
        infos = tuple([o[_MATCH] for o in observations])
        targets = tuple([o[_TARGET] for o in observations])
        in_block = bool(targets)  # (every robot's a point target: in the block)
        for target in targets:
            if type(target) is not PointTarget:
                in_block = False
                break
        if in_block:  # (each robot's own target ends its own block)
            shared = False
        sent_ids = None if ids == self.ids else ids
        sent_infos: tuple[Any, ...] | None = infos
        if len(infos) == len(self.infos):
            sent_infos = None
            for new, old in zip(infos, self.infos, strict=True):
                if new is not old:
                    sent_infos = infos
                    break
        sent_targets = None if in_block or targets == self.targets else targets
        self.ids, self.infos = ids, infos
        self.targets = None if in_block else targets
        values: list[float] = []
        for o in observations[:1] if shared else observations:
            values.append(o[_TIME])
            b = o[_BALL]
            values.append(b[0])
            values.append(b[1])
            values.append(b[2])
            values.append(b[3])
            for robot in o[_ROBOTS]:
                values.append(robot[2])
                values.append(robot[3])
                values.append(robot[4])
                values.append(robot[5])
                values.append(robot[6])
                values.append(robot[7])
            target = o[_TARGET]
            if in_block and target is not None:  # (every one is a PointTarget)
                values.extend(target)
        doubles(len(values)).pack_into(block, 0, *values)
        flags = ACT | (0 if shared else PER_ROBOT) | (TARGETS if in_block else 0)
        if sent_ids is None and sent_infos is None and sent_targets is None:
            return flags, None
        return flags, (sent_ids, sent_infos, sent_targets)

    def read_commands(self, block: Any, at: int) -> dict[int, Command]:
        """The answers in ``block`` from ``at``: a command for each robot asked that got
        one (the guard then checks them: the child may have written anything)."""
        ids = self.ids
        values = doubles(WIDTH * len(ids)).unpack_from(block, at)
        commands: dict[int, Command] = {}
        k = 0
        for robot_id in ids:
            v = values[k]
            if v == v:  # (NaN: no command for this robot)
                commands[robot_id] = _command(values[k: k + WIDTH])
            k += WIDTH
        return commands


def read_command(block: Any, at: int) -> Command:
    """A single robot's answer in ``block`` at ``at``."""
    return _command(doubles(WIDTH).unpack_from(block, at))


def _command(values: tuple[float, ...]) -> Command:
    """The Command five doubles stand for: a 3-number one unless vy or dribble is set,
    as :class:`Command` and the guard's checks make it."""
    if values[3] == 0.0 and values[4] == 0.0:
        return tuple.__new__(Command, values[:3])
    return tuple.__new__(Command, values)


class StateReader:
    """The controller's side: the observations rebuilt from the block, around its copies
    of what crossed at reset (the field, the robot's limits) and later updates."""

    def __init__(self, observations: tuple[Observation, ...]) -> None:
        first = observations[0]
        self.templates = {o.me.id: o for o in observations}  # each robot's, at reset
        # every robot's (id, team)
        self.who: list[tuple[int, str]] = [(r.id, r.team) for r in first.robots]
        self.place = {robot_id: k for k, (robot_id, _) in enumerate(self.who)}
        self.ids = tuple([o.me.id for o in observations])  # the robots asked
        self.targets = tuple([o.target for o in observations])
        self.infos = tuple([o.match for o in observations])

    def update(self, ids: tuple[int, ...] | None, infos: tuple[Any, ...] | None,
               targets: tuple[Any, ...] | None) -> None:
        """What changed (None: unchanged), as :meth:`StateWriter.write` said."""
        if ids is not None:
            self.ids = ids
        if infos is not None:
            self.infos = infos
        if targets is not None:
            self.targets = targets

    def read(self, block: Any, flags: int) -> tuple[Observation, ...]:
        """The observations of the robots asked, from the states in ``block``."""
        per_robot = flags & PER_ROBOT
        with_targets = flags & TARGETS
        who = self.who
        size = HEAD + ROBOT * len(who) + (TARGET if with_targets else 0)
        ids = self.ids
        values = doubles(size * (len(ids) if per_robot else 1)).unpack_from(block, 0)
        built: list[Observation] = []
        robots: tuple[RobotState, ...] = ()
        ball: BallState | None = None
        t = 0.0
        base = 0
        for k, robot_id in enumerate(ids):
            if per_robot or not k:
                t = values[base]
                ball = tuple.__new__(BallState, (values[base + 1], values[base + 2],
                                                 values[base + 3], values[base + 4]))
                at = base + HEAD
                states: list[RobotState] = []
                for robot_id_k, team in who:
                    states.append(tuple.__new__(RobotState, (
                        robot_id_k, team, values[at], values[at + 1], values[at + 2],
                        values[at + 3], values[at + 4], values[at + 5])))
                    at += ROBOT
                robots = tuple(states)
            if with_targets:
                target: Any = tuple.__new__(PointTarget, values[base + size - TARGET:
                                                                base + size])
            else:
                target = self.targets[k]
            if per_robot:
                base += size
            template = self.templates[robot_id]
            built.append(tuple.__new__(Observation, (
                t, robots[self.place[robot_id]], ball, robots, template[_FIELD],
                template[_SPEC], template[_DT], target, self.infos[k])))
        return tuple(built)


def write_commands(block: Any, at: int, commands: list[Command | None]) -> None:
    """Checked commands, one per robot asked (None: no command), into ``block`` at
    ``at``."""
    out: list[float] = []
    for command in commands:
        _put(out, command)
    doubles(len(out)).pack_into(block, at, *out)


def write_team(block: Any, at: int, ids: tuple[int, ...],
               commands: dict[int, Command]) -> None:
    """A team's checked commands (a plain dict: the guard's checks made it, or found
    it plain) into ``block`` at ``at``, in the order of ``ids``."""
    out: list[float] = []
    for robot_id in ids:
        _put(out, commands.get(robot_id))
    doubles(len(out)).pack_into(block, at, *out)


def _put(out: list[float], command: Command | None) -> None:
    if command is None:
        out.extend(_NONE)
    else:
        out.extend(command)
        if len(command) != WIDTH:
            out.append(0.0)
            out.append(0.0)

"""The default match AI: a striker, a goalkeeper, defenders and support attackers.

:class:`DefaultAI` is a team controller: once per tick it decides who plays
which role, then each robot's :class:`RoleAI` plays its role. The goalkeeper
is the team's robot 1 (team index, ``observation.match.team_index``); among
the field players the one best placed to attack the ball (the soonest behind
it, see :func:`attack_cost`) is the striker, with a little hysteresis so that
two robots do not swap back and forth; of the others, the one nearest its own
goal defends when the team has three or more field players, and the rest
support. :class:`RoleAI` on its own (``role_ai``) is one robot with a fixed
role, or its index's role (index 0 striker, 1 goalkeeper, 2 support, 3
defender, then support and defender in turn).

Every role moves with the interception law of ``controllers.pursuit_law``:
the turn rate is the line-of-sight rate λ' toward a (moving) aim point plus a
feedback on the heading error, ω = λ' + k·wrap(λ − θ). The aim point moves
with the ball, so λ' carries the ball's velocity. Robots drive either end
first (VSS robots are symmetric) except when pushing with a kicker.

- Striker: aims at a point behind the ball on the ball–goal line; when it gets
  there lined up it pushes (or kicks, where robots have a kicker) through the
  ball toward the goal. If it is on the wrong side of the ball it goes around
  it via a point beside the ball instead of pushing it back. When an opponent
  at the ball presses it toward our goal it pushes the ball out sideways
  across the opponent's nose instead of head on (ball chasers come in a line,
  and a line wins a head-on shove), and does not hit it head on. An opponent
  never seen moving on its own (a still team) does not press: it is pushed aside.
  For the first second of the opponents' kickoff, against a train of chasers
  pushing the ball at us, it stands beside the ball's path instead of in it
  (where the ball only glanced off its corner into our corner).
- Goalkeeper: stays on a line just in front of its goal, at the y where the
  ball will cross (extrapolated, bounced off the side walls) or following the
  ball's y, within the goal mouth; it clears a slow ball out of its area
  (also one resting on the end wall beside the mouth), pushes back at the
  post against a ball squeezed along its end wall, and drives out of its goal
  at once when shoved into it (robot_in_goal). It does not go round a ball an
  opponent squeezes along its end wall toward the mouth to clear it, and
  against a train of opponents squeezing it into the keeper there it stands
  and spins, sweeping the ball off the wall into the field.
- Defender: holds a point between the ball and its goal; clears when the ball
  is in its half and it is nearer the ball than the striker.
- Support: waits ahead of the ball on the far side, or, with the ball near their
  goal and nobody keeping it (a team of ball chasers keeps none), in front of the
  middle of its mouth (a poacher); attacks when it is the attacker nearest the ball.
- The rules (the bundled vss fouls): field players keep out of their own goal
  area, which is the goalkeeper's (defenders_in_area): their way points are
  moved out of it, one inside leaves by the nearest edge, and one about to
  drive in stops. A field player that is shoved backwards while driving
  forward dodges out of the line for 0.3 s instead of being pushed into its
  own area and keeper. By its own end wall a field player's spin kick sweeps
  the ball toward the corner, except a ball a train of opponents squeezes
  along that wall toward the mouth: that one it sweeps into the field.
- Restarts come from the referee (``observation.match.last_restart``): a new
  kickoff or free ball resets the aim and any back-off.
- Every role backs off for a moment when it has been blocked (commanded to
  move but not moving), so robots do not jam forever.

Everything is read from the robots' observations (no world access); the
team's shared per-tick geometry is in one :class:`TeamView` per team.
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right
from collections.abc import Mapping, Sequence
from typing import Annotated, ClassVar, Literal

import numpy as np
from mypy_extensions import mypyc_attr

from soccer_sim.control import Param
from soccer_sim.sim.observation import BallState, Command, Observation, RobotState

from .pure_pursuit import PurePursuit, build_law
from .pursuit_law import Law

ROLES = ("striker", "goalkeeper", "defender", "support")
DEFAULT_LAW = "pure_pursuit"  # the default AI's ball-interception law
Role = Literal["striker", "goalkeeper", "defender", "support"]

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
_GAIN = 8.0  # 1/s, heading feedback k (k·dt well below 1 at 60 Hz; see docs/match.md)
_REVERSE_HYST = 0.35  # rad, hysteresis on switching driving direction
_BLOCKED_TIME = 0.5  # s commanding motion without moving before backing off
_BACKOFF_TIME = 0.3  # s
_SCRUM_TIME = 1.5  # s the ball may sit still next to a field player before it steps back
_STRIKER_HYST = 0.15  # s a new striker must be sooner on the ball by to take over
_WRONG_SIDE = 0.3  # s added to the attack cost of a robot on the far side of the ball
_KEEPER_GAP = 0.003  # m between the goal line and the keeper's back: no ball slips behind
_END_ZONE = 0.12  # m from our goal line within which a spin kick sweeps toward the corner
_END_WALL_GAP = 0.03  # m: a ball this close to our end wall is not cleared by the keeper
_LEAD_CAP = 0.5  # s, the longest the striker leads the ball by
_PUSH_PERP = 0.6  # × half size: how far off the ball–aim line the striker may push
_PUSH_FACING = 0.85  # cos of the largest heading error the striker pushes with
_SLOW_MIN = 0.35  # share of full speed the striker slows to at its waypoint
_KEEPER_FOLLOW = 0.85  # share of the ball's y offset the keeper follows
_KEEPER_LIM = 1.0  # × half size: the keeper's centre stays this far inside the posts
# cos of the widest bearing (ball seen from the striker, against the ball–aim line) at
# which the striker hits the ball at once instead of lining up behind it first
_DIRECT_COS = 0.5
_RIVAL_SPEED = 0.2  # m/s: an opponent moving faster than this races for the ball
_RIVAL_MARGIN = 0.4  # m: a rival this much farther from the ball than us still contests it
_GRID_MIN = 16  # robots on the field from which TeamView.near reads a grid
_PRESS_REACH = 0.14  # m: an opponent this near the ball, on its far side, presses it
_PRESS_SPEED = 0.05  # m/s: an opponent slower than this at the ball is not pressing it
# An opponent seen moving faster than this (m/s) with none of us within _SELF_CLEAR (m)
# moves on its own: only such an opponent can press the ball (a still team cannot).
_SELF_SPEED = 0.3
_SELF_CLEAR = 0.2
_PRESS_MIDDLE = 0.05  # m off the centre line within which a side push goes away from us
_PRESS_FORWARD = 0.0  # m forward per 1 m sideways of the side push (0.3, -0.3: no better)
_SHOVED_SPEED = 0.4  # m/s backwards (against our drive) that means we are being shoved
_SHOVED_TIME = 0.1  # s of being shoved before a field player dodges out of the line
_DODGE_TIME = 0.3  # s of the dodge (a fast turn away from the ball while driving)
_KEEPER_IN_GOAL = 0.0  # × half size: a keeper centre behind its goal line by more is in goal
_KEEPER_WALL_REACH = 0.12  # m: a ball on our end wall this near the keeper is pushed back
# A ball squeezed along our end wall: against it beside the mouth (beyond the keeper's span,
# up to _SPIN_REACH (m) past the goal area's side) with the opponent nearest it within
# _SPIN_PRESS (m) on its corner side. Against a train (_SPIN_TRAIN: this many opponents
# within this far (m) of the ball) the keeper touching it (within _SPIN_TOUCH m beyond its
# corner's reach, the ball on its far side from the mouth) stands and spins at full rate,
# its side sweeping the ball off the wall into the field: pushing back along the wall lost
# to the train, and standing it holds its place as hard while it turns. While such a ball
# rolls along the wall toward the mouth (faster than _SQUEEZE_ALONG, m/s) the keeper does
# not go round it to clear it (it left the post); a ball pushed straight into the wall is
# cleared as any other (round 5 did not clear it: self-play's strikers pinned balls there
# and the keeper watched until the referee's free ball). A field player within _END_ZONE of
# our goal line at a ball by that wall that a train pushes along it toward the mouth (the
# nearest within _SPIN_PRESS on its corner side) spins it into the field too, instead of
# toward the corner (into the pusher's face: the train shoved it, spinning, down the wall
# into the keeper). A lone pusher is not swept off (an AI's dribbler: that lost to main's AI).
_SPIN_REACH = 0.05
_SPIN_PRESS = 0.16
_SPIN_TOUCH = 0.012
_SPIN_TRAIN = (2, 0.3)
_SQUEEZE_ALONG = 0.05
# At their kickoff the chasers' train pushes the ball straight at our goal: for this long
# after it the striker, while the ball is pressed, stands beside the ball's path (this far
# to the side of the ball–goal line and this far toward our goal from the ball) instead of
# in it, where the ball only glanced off its corner into our corner.
_KICKOFF_ASIDE = (1.0, 0.15, 0.15)  # s, m, m
_TRAIN_REACH = 0.5  # m from the ball within which two moving opponents make a train
# s after their kickoff the striker stands aside before a train is seen: every tick of a
# head start counts (waiting until the chasers move won 64-66 % of 200 seeds, not 72 %)
_TRAIN_GRACE = 0.02
_KEEPER_CLEAR_SPEED = 0.5  # m/s: the keeper clears a ball in its area slower than this
# A poacher: with the ball this near their goal line (m), the support waits this far (m) in
# front of the middle of their goal mouth to put in what comes near, instead of ahead of
# the ball on the far side, unless an opponent keeps that goal (its centre within the
# third number, m, of the goal line in front of the mouth): a team of ball chasers keeps
# none, and in front of a keeper the poacher only stands in our own shots' way. Attackers
# may stand in the opponents' goal area (the rules judge only its defenders there).
_POACH = (0.5, 0.1, 0.08)  # m, m, m
# The defender's guard point on the ball–goal line: its share of the ball–goal distance,
# and its least and largest distance from the goal in field lengths. (0.3, 0.06, 0.12),
# close to the mouth, won 4-5 more of 50 against chasers but jams self-play.
_GUARD = (0.4, 0.17, 0.3)
_AREA_GAP = 0.01  # m a field player's centre keeps outside its own goal area
_AREA_LOOK = 0.12  # s ahead a field player checks it would not drive into that area
_CELL = 0.35  # m, side of the grid cells robots are bucketed in (>= the avoidance reach)
_AVOID_REACH = 0.3  # m, how far ahead on its way a robot looks for blockers
_ATTACKERS = ("striker", "support")  # the roles that go for the ball
# Commands are made without NamedTuple's Python-level __new__ (the same immutable value,
# as Match makes its observations); any other Command type is called as usual.
_new_command = tuple.__new__ if issubclass(Command, tuple) \
    else lambda cls, args: cls(*args)  # pragma: no cover


_Grid = dict[int, dict[int, list[RobotState]]]  # x cell -> y cell -> robots there
# The last grid made: (robots tuple, cell size m, grid), shared by the views of one tick.
_last_grid: list[tuple[tuple[RobotState, ...], float, _Grid] | None] = [None]


def _clamp_box(x: float, y: float,
               box: tuple[float, float, float, float]) -> tuple[float, float]:
    """(x, y) moved into ``box`` = (lo_x, hi_x, lo_y, hi_y), a box worked out at reset
    (comparisons only: the point is unchanged when inside)."""
    lo_x, hi_x, lo_y, hi_y = box
    if x < lo_x:
        x = lo_x
    elif x > hi_x:
        x = hi_x
    if y < lo_y:
        y = lo_y
    elif y > hi_y:
        y = hi_y
    return x, y


def _is_train(robots: Sequence[RobotState], team: str, bx: float, by: float,
              d: float) -> bool:
    """Do two or more opponents of ``team`` move at the ball (bx, by) from its far side
    (a team attacking toward ``d``, +1: x_max), within ``_TRAIN_REACH`` of it?"""
    reach2, fast2 = _TRAIN_REACH * _TRAIN_REACH, _PRESS_SPEED * _PRESS_SPEED
    n = 0
    for r in robots:
        if r.team != team and (r.x - bx) * d > 0.0 \
                and (r.x - bx) ** 2 + (r.y - by) ** 2 < reach2 \
                and r.vx * r.vx + r.vy * r.vy > fast2:
            n += 1
    return n >= 2


def role_for_index(index: int) -> str:
    """The default role of a team's robot ``index``."""
    if index < 2:
        return ROLES[index]
    return "support" if index % 2 == 0 else "defender"


def _wrap(a: float) -> float:
    return (a + _PI) % _TWO_PI - _PI


class TeamView:
    """What a team's robots share on one tick, computed once per team (not per robot).

    Robots are bucketed in a grid of ``_CELL`` m cells, so a robot looking for
    blockers near its path reads the few cells around it instead of every robot
    (the team's scans stay linear in the number of robots); the teammate nearest
    the ball among some roles, the opponent nearest it and the opponents that move
    on their own are found once per tick (each on first use: most ticks need only
    some of them).
    """

    __slots__ = ("time", "roles", "robots", "team", "ball_xy", "small", "_bx", "_by",
                 "_nearest", "_grid", "_rival", "_near_rival",
                 "_self_moving", "_attackers", "ball", "_train", "_kept")

    def __init__(self, observation: Observation, roles: Mapping[int, str]) -> None:
        self.time = observation.time  # s, the tick this view is of
        self.roles = roles  # robot id -> role, this team's
        robots = self.robots = observation.robots
        self.team = observation.me.team
        ball = self.ball = observation.ball
        bx = self._bx = ball.x
        by = self._by = ball.y
        self.ball_xy = (bx, by)
        # A few robots are read faster one by one than through the grid; the grid
        # keeps the team's scans linear on fields with many robots.
        self.small = len(robots) < _GRID_MIN
        self._nearest: dict[tuple[str, ...], int | None] = {}
        # Built on first use: most ticks need only some of them.
        self._grid: _Grid | None = None
        self._rival: float | None = None
        self._near_rival: RobotState | bool | None = False  # False: not computed yet
        self._self_moving: tuple[int, ...] | None = None
        # (id, robot) of the striker or support nearest the ball; False: not computed yet
        self._attackers: tuple[int | None, RobotState | None] | bool = False
        self._train: tuple[float, bool] | None = None  # (direction, a train) once asked
        self._kept: tuple[float, bool] | None = None  # (goal line x, kept) once asked

    @property
    def rival_distance(self) -> float:
        """Distance (m) from the ball to the nearest opponent moving faster than
        ``_RIVAL_SPEED`` (a rival for the ball); infinity when none is."""
        rival = self._rival
        if rival is None:
            bx, by = self._bx, self._by
            team, fast = self.team, _RIVAL_SPEED * _RIVAL_SPEED
            hypot = math.hypot
            rival = math.inf
            for r in self.robots:
                if r.team != team:
                    vx, vy = r.vx, r.vy
                    if vx * vx + vy * vy > fast:
                        d = hypot(r.x - bx, r.y - by)
                        if d < rival:
                            rival = d
            self._rival = rival
        return rival

    @property
    def nearest_rival(self) -> RobotState | None:
        """The opponent nearest the ball (None when there is none)."""
        best = self._near_rival
        if best is False:
            bx, by = self._bx, self._by
            team = self.team
            best, best_d = None, math.inf
            for r in self.robots:
                if r.team != team:
                    d = (r.x - bx) ** 2 + (r.y - by) ** 2
                    if d < best_d:
                        best, best_d = r, d
            self._near_rival = best
        return best  # type: ignore[return-value]

    @property
    def moving_on_their_own(self) -> tuple[int, ...]:
        """Ids of the opponents faster than ``_SELF_SPEED`` with none of this team within
        ``_SELF_CLEAR`` of them (one of us at a fast opponent may be shoving it)."""
        moving = self._self_moving
        if moving is None:
            team = self.team
            fast, clear = _SELF_SPEED * _SELF_SPEED, _SELF_CLEAR * _SELF_CLEAR
            robots = self.robots
            # One of us more than this far off along x is surely farther than
            # _SELF_CLEAR (with room for rounding): the exact test is skipped for it.
            off = _SELF_CLEAR + 1e-9 * (1.0 + _SELF_CLEAR)
            found = []
            ours = [(o.x, o.y) for o in robots if o.team == team]
            small = self.small
            if not small:
                # Many robots: we are sorted by x once, and only those of us within
                # ``off`` along x of a fast opponent are tested (a window found by
                # bisection; the rest are surely farther than _SELF_CLEAR).
                ours.sort()
                xs = [x for x, _ in ours]
            for r in robots:
                if r.team != team:
                    vx, vy = r.vx, r.vy
                    if vx * vx + vy * vy >= fast:
                        rx, ry = r.x, r.y
                        near = ours if small else \
                            ours[bisect_left(xs, rx - off):bisect_right(xs, rx + off)]
                        for x, y in near:
                            dx = x - rx
                            if dx > off or dx < -off:
                                continue
                            if not dx ** 2 + (y - ry) ** 2 > clear:
                                break
                        else:
                            found.append(r.id)
            moving = self._self_moving = tuple(found)
        return moving

    def train(self, d: float) -> bool:
        """:meth:`RoleAI._train` on this view's ball and robots, for a team attacking
        toward ``d`` (+1: x_max), found once per tick."""
        found = self._train
        if found is None or found[0] != d:
            found = self._train = (d, _is_train(self.robots, self.team, self._bx, self._by, d))
        return found[1]

    def goal_kept(self, gx: float, line: float, lo: float, hi: float) -> bool:
        """Does an opponent keep the goal whose line is at x = ``gx`` (its centre within
        ``line`` m of that line, with ``lo`` < y < ``hi``)? Found once per tick."""
        found = self._kept
        if found is None or found[0] != gx:
            team, kept = self.team, False
            for r in self.robots:
                if r.team != team and -line < r.x - gx < line and lo < r.y < hi:
                    kept = True
                    break
            found = self._kept = (gx, kept)
        return found[1]

    def near(self, x: float, y: float) -> Sequence[RobotState]:
        """Robots that may be within ``_CELL`` m of (x, y): those in the 3 × 3 grid
        cells around it (every robot, when there are fewer than ``_GRID_MIN``)."""
        robots = self.robots
        if self.small:
            return robots
        grid = self._grid
        if grid is None:
            # Both teams' views of a tick share one robots tuple: the grid made for it
            # is kept (one, the last) and found again by identity (a tuple's, which
            # cannot change; a list handed in by a caller could, so it is not kept).
            last = _last_grid[0]
            if last is not None and last[0] is robots and last[1] == _CELL:
                grid = last[2]
            else:
                grid = {}  # row (x cell) -> column (y cell) -> robots, in robots' order
                for r in robots:
                    i, j = int(r.x // _CELL), int(r.y // _CELL)
                    row = grid.get(i)
                    if row is None:
                        grid[i] = {j: [r]}
                    else:
                        cell = row.get(j)
                        if cell is None:
                            row[j] = [r]
                        else:
                            cell.append(r)
                if type(robots) is tuple:
                    _last_grid[0] = (robots, _CELL, grid)
            self._grid = grid
        i, j = int(x // _CELL), int(y // _CELL)
        found: list[RobotState] = []
        for a in (i - 1, i, i + 1):
            row = grid.get(a)
            if row:
                for b in (j - 1, j, j + 1):
                    cell = row.get(b)
                    if cell:
                        found += cell
        return found

    def nearest(self, roles: tuple[str, ...]) -> int | None:
        """The id of this team's robot nearest the ball among those playing ``roles``."""
        if roles == _ATTACKERS:
            return self.nearest_attacker()[0]
        if roles not in self._nearest:
            self._nearest[roles] = self._find_nearest(roles)[0]
        return self._nearest[roles]

    def nearest_attacker(self) -> tuple[int | None, RobotState | None]:
        """(id, state) of this team's striker or support nearest the ball ((None, None)
        when no robot plays either), found once per tick."""
        found = self._attackers
        if found is False:
            found = self._attackers = self._find_nearest(_ATTACKERS)
        return found  # type: ignore[return-value]

    def _find_nearest(self, roles: tuple[str, ...]) -> tuple[int | None, RobotState | None]:
        """(id, state) of the robot playing ``roles`` nearest the ball (the lower id of
        two as near), read by id from the robots (every robot, by id)."""
        bx, by = self._bx, self._by
        best, best_d, robot = None, math.inf, None
        robots = self.robots
        n = len(robots)
        for rid, role in self.roles.items():
            if role not in roles:
                continue
            r = robots[rid] if 0 <= rid < n else None
            if r is None or r.id != rid:
                return self._scan_nearest(roles)  # robots not listed by id: read them all
            d = (r.x - bx) ** 2 + (r.y - by) ** 2
            # (d, id) is smallest whatever the order the candidates are read in
            if d < best_d or (d == best_d and best is not None and rid < best):
                best, best_d, robot = rid, d, r
        return best, robot

    def _scan_nearest(self, roles: tuple[str, ...]) -> tuple[int | None, RobotState | None]:
        bx, by = self._bx, self._by
        best, best_d, robot = None, math.inf, None
        mine = self.roles
        for r in self.robots:
            role = mine.get(r.id)
            if role is None or role not in roles:
                continue
            rid = r.id
            d = (r.x - bx) ** 2 + (r.y - by) ** 2
            if d < best_d or (d == best_d and best is not None and rid < best):
                best, best_d, robot = rid, d, r
        return best, robot


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class RoleAI:
    """One robot of the default AI, playing a fixed role (or its team index's role)."""

    name: ClassVar[str] = "role_ai"

    def __init__(self, role: Annotated[Role | None, Param(
                     "", "the role to play; null: by team index")] = None,
                 gain: Annotated[float, Param("1/s", "heading feedback k of the pursuit law",
                                              ge=0.0, le=1000.0)] = _GAIN,
                 law: Annotated[str, Param(
                     "", "ball-interception law, a controller spec (pure_pursuit, "
                     "proportional_navigation[n=4], ...), given gain unless it sets its "
                     "own")] = DEFAULT_LAW) -> None:
        if role is not None and role not in ROLES:
            raise ValueError(f"unknown role {role!r} (known: {', '.join(ROLES)})")
        self.fixed_role = role
        self.role: str = role or "striker"
        self.gain = gain  # 1/s, heading feedback of the pursuit law
        self.law_spec = law
        self.law: Law = build_law(law, gain=gain)
        # Pure pursuit steers on the line of sight _drive_to has already found: use it
        # directly (the same ω, without a second line of sight per tick).
        self._pursuit_gain: float | None = self.law.gain \
            if type(self.law) is PurePursuit else None
        self.view: TeamView | None = None  # this tick's shared view (DefaultAI sets it)
        self.mode = ""  # what the robot did on its last act (drills report it)
        self._rng = np.random.default_rng(0)
        self.team_roles: dict[int, str] = {}

    @property
    def last_telemetry(self) -> dict[str, object]:
        """The last act's mode, as drills read it (made on demand: most ticks nobody
        asks)."""
        return {"mode": self.mode}

    # ----------------------------------------------------------------- setup
    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Read the team layout and field geometry for this match."""
        info = observation.match
        index = info.team_index if info is not None else 0
        self.role = self.fixed_role or role_for_index(index)
        self.team_ids: tuple[int, ...] = info.team_ids if info is not None \
            else (observation.me.id,)
        self.team_roles = {rid: role_for_index(k) for k, rid in enumerate(self.team_ids)}
        self._restart_time = info.last_restart.time if info is not None \
            and info.last_restart is not None else None
        f = observation.field
        spec = observation.robot_spec
        x0, y0, x1, y1 = f.bounds
        self.bounds = (x0, y0, x1, y1)
        self.cy = f.center[1]
        self.cx = f.center[0]
        self.length = f.length
        attack = info.attack_side if info is not None else "right"
        self.dir = 1.0 if attack == "right" else -1.0  # +x if we attack the right goal
        self.goal_x = x1 if attack == "right" else x0  # the goal we attack
        self.own_x = x0 if attack == "right" else x1
        goal = f.goal
        self.goal_w = goal.width if goal is not None else f.width / 3
        area = f.markings.goal_area
        self.area = area if area is not None else (0.1 * f.length, 0.5 * f.width)
        # Our own goal area (x_lo, y_lo, x_hi, y_hi), by robot centre as the referee
        # judges it: only the goalkeeper belongs there (defenders_in_area).
        front = self.own_x + self.dir * self.area[0]
        self.own_area = (min(self.own_x, front), self.cy - self.area[1] / 2,
                         max(self.own_x, front), self.cy + self.area[1] / 2)
        # beyond this x a field player cannot reach our area within _AREA_LOOK
        self._area_reach_x = self.own_x + self.dir * (
            self.area[0] + _AREA_GAP + spec.max_speed * _AREA_LOOK + 0.01)
        front = self.goal_x - self.dir * self.area[0]
        self.their_area = (min(self.goal_x, front), self.cy - self.area[1] / 2,
                           max(self.goal_x, front), self.cy + self.area[1] / 2)
        self.half = spec.size / 2
        self.radius = spec.radius
        self.ball_r = f.ball.radius
        self.v_max = spec.max_speed
        self.w_max = spec.max_turn_rate
        self.accel = spec.max_accel
        self.kick_speed = spec.kicker.max_speed if spec.kicker is not None else 0.0
        self.reverse = False
        self._rng = np.random.default_rng(seed)
        self._aim = self._new_aim()
        self._aim_xy = (self.goal_x, self.cy)
        self._aim_until = -1.0
        self._blocked_since = -1.0
        self._backoff_until = -1.0
        self._backoff_v = 0.0
        self._ball_anchor = observation.ball.position
        self._anchor_time = observation.time
        self._keeper_on_line = False
        self._clearing = False
        self._shoved_since = -1.0
        self._dodge_until = -1.0
        self._dodge_turn = 1.0
        self._active: set[int] = set()  # opponent ids seen moving on their own
        self._train_seen = False  # a chasers' train came at their last kickoff

        self._derive()

    def _derive(self) -> None:
        """The per-match numbers the per-tick code reads, worked out once at reset.

        Each is the very expression the per-tick code used to evaluate (same operands,
        same order), so play is unchanged bit for bit; the module constants are read
        here, so a constant changed before a match applies to it.
        """
        y0, y1 = self.bounds[1], self.bounds[3]
        half, ball_r, radius, d = self.half, self.ball_r, self.radius, self.dir
        self._n_team = len(self.team_ids)
        self._kicker = self.kick_speed > 0
        self._brake = 2.0 * 0.6 * self.accel  # v <= sqrt(_brake · d) stops at the point
        self._aside_time = _KICKOFF_ASIDE[0]  # s
        # the field grown inward by the margins the way points are clamped with:
        # (x_lo, x_hi, y_lo, y_hi)
        self._in_ball = self._inner(ball_r)  # the ball's predicted spot
        self._in_body = self._inner(half + 0.005)  # a robot's way point
        self._in_guard = self._inner(radius + 0.01)  # the defender's guard point
        self._in_support = self._inner(radius + 0.05)  # the support's point
        # the striker's geometry
        behind = self._behind = half + ball_r + 0.015  # m behind the ball it lines up
        self._behind_far = -0.3 * behind
        self._behind_side = behind + radius + 0.02
        self._pass_clear = radius + ball_r + 0.03
        self._push_along = -0.5 * half
        self._push_perp = _PUSH_PERP * half
        self._kick_reach = half + ball_r + 0.03
        self._wall_reach = 1.3 * half + ball_r + 0.01  # ball this near: maybe a spin kick
        self._wall_gap = ball_r + 0.08
        self._grown = 2.0 * radius + 0.01  # a blocker grown by our radius
        self._grown_way = self._grown + 0.02
        # our goal area grown by the margins field players keep: (x0, y0, x1, y1)
        ax0, ay0, ax1, ay1 = self.own_area
        m = _AREA_GAP
        self._area_in = (ax0 - m, ay0 - m, ax1 + m, ay1 + m)
        m = _AREA_GAP + 0.02
        self._area_way = (ax0 - m, ay0 - m, ax1 + m, ay1 + m)
        # the goalkeeper's
        depth, width = self.area
        self._x_line = self.own_x + d * (half + _KEEPER_GAP)
        self._keeper_area = (depth + ball_r, width / 2)
        self._clear2 = _KEEPER_CLEAR_SPEED ** 2
        self._end_wall = ball_r + _END_WALL_GAP
        self._mouth_half = self.goal_w / 2 + half
        self._wall_ball = ball_r + _END_WALL_GAP + 0.01
        self._keeper_y = (y0 + ball_r, y1 - ball_r)
        lim = self._keeper_lim = self.goal_w / 2 - _KEEPER_LIM * half
        self._keeper_span = (self.cy - lim, self.cy + lim)
        self._in_goal = _KEEPER_IN_GOAL * half
        self._spin_side = (lim, width / 2 + _SPIN_REACH)  # |y - centre| of the squeeze zone, m
        # (m², keeper centre to ball centre) touching it, from its corner's reach
        self._spin_touch2 = (half * math.sqrt(2.0) + ball_r + _SPIN_TOUCH) ** 2
        self._spin_press2 = _SPIN_PRESS * _SPIN_PRESS
        self._spin_train = (_SPIN_TRAIN[0], _SPIN_TRAIN[1] * _SPIN_TRAIN[1])  # (count, m²)
        # the defender's and the support's
        self._own_half_x = 0.1 * self.length
        self._guard = (_GUARD[0], _GUARD[1] * self.length, _GUARD[2] * self.length)
        self._support_dx = d * 0.2 * self.length
        self._poach_near = _POACH[0]  # m from their goal line
        self._poach_x = self.goal_x - d * _POACH[1]  # the poacher's spot (its y: cy)
        # an opponent keeps that goal: its centre this near the line (m), between these y
        self._kept = (_POACH[2], self.cy - self.goal_w / 2, self.cy + self.goal_w / 2)
        self._width_y = y1 - y0

    def _inner(self, margin: float) -> tuple[float, float, float, float]:
        """(x_lo, x_hi, y_lo, y_hi) of the field shrunk by ``margin`` (m), as
        :meth:`_clamp_in` computes them."""
        x0, y0, x1, y1 = self.bounds
        return x0 + margin, x1 - margin, y0 + margin, y1 - margin

    def _new_aim(self) -> float:
        """An aim point's y offset inside the goal mouth (seeded)."""
        return float(self._rng.uniform(-0.25, 0.25)) * self.goal_w

    # ------------------------------------------------------------ primitives
    def _view(self, obs: Observation) -> TeamView:
        """This tick's team view: the one the team controller shared, or our own."""
        view = self.view
        if view is None or view.time != obs.time:
            view = TeamView(obs, self.team_roles)
            self.view = view
        return view

    def _drive_to(self, me: RobotState, tx: float, ty: float, tvx: float, tvy: float,
                  v_cap: float, reverse_ok: bool = True, stop: bool = True,
                  ball: Observation | None = None) -> tuple[float, float]:
        """Pursuit-law drive of robot ``me`` toward a moving point; returns (v, ω).

        With ``stop`` the speed falls off so the robot arrives at rest; otherwise
        it drives through at ``v_cap``. With ``ball`` (this tick's observation) the
        point moves with the ball and the team's interception law steers (see
        :class:`~controllers.pursuit_law.SteeringLaw`); otherwise pure pursuit does.
        """
        # The line of sight (soccer_sim.sim.geometry.line_of_sight, written out: this runs
        # for every robot on every tick).
        xd = tx - me.x
        yd = ty - me.y
        theta = me.theta
        r2 = xd * xd + yd * yd
        if r2 == 0.0:
            angle = rate = distance = 0.0
        else:
            angle = math.atan2(yd, xd)
            rate = (xd * (tvy - me.vy) - yd * (tvx - me.vx)) / r2
            distance = math.sqrt(r2)
        err = (angle - theta + _PI) % _TWO_PI - _PI
        if reverse_ok:
            limit = _HALF_PI + (_REVERSE_HYST if self.reverse else -_REVERSE_HYST)
            reverse = self.reverse = abs(err) > limit
        else:
            reverse = self.reverse = False
        heading = theta
        if reverse:
            err = (err + _PI + _PI) % _TWO_PI - _PI
            heading = theta + _PI  # the back is the front when driving backwards
        gain = self.gain if ball is None else self._pursuit_gain
        if gain is not None:
            # pure pursuit: ω = λ' + k·wrap(λ − θ), clamped (pursuit_turn_rate)
            omega = rate + gain * ((angle - heading + _PI) % _TWO_PI - _PI)
            limit = self.w_max
            if omega > limit:
                omega = limit
            elif omega < -limit:
                omega = -limit
        else:
            assert ball is not None  # gain is None only when another law steers the ball
            omega = self.law.steer(ball, heading, (me.vx, me.vy), v_cap, (tx, ty, tvx, tvy),
                                   self.w_max, True).omega
        c = math.cos(err)
        align = c * c if c > 0 else 0.0
        if stop:
            # Brake so as to stop at the point: v ≤ sqrt(2·a·d), plus the point's own speed.
            brake = math.sqrt(self._brake * distance) + math.hypot(tvx, tvy)
            if brake < v_cap:
                v_cap = brake
        v = v_cap * align
        return (-v if reverse else v), omega

    def _avoid(self, view: TeamView, me: RobotState, tx: float,
               ty: float) -> tuple[float, float]:
        """Detour past the nearest robot that stands on the way to (tx, ty).

        The robots are grown by our radius (the robot becomes a point, as in the
        paper's obstacle section); a blocker near the straight path gives a way
        point beside it, on the side of the path it leaves more room on.
        """
        x, y = me.x, me.y
        dx, dy = tx - x, ty - y
        dist = math.hypot(dx, dy)
        if dist < 1e-6:
            return tx, ty
        ux, uy = dx / dist, dy / dist
        reach = _AVOID_REACH if _AVOID_REACH < dist else dist
        grown = self._grown
        best_t = math.inf
        wx = wy = 0.0
        # A blocker counts if it is within reach ahead and within ``grown`` of the
        # path: within _CELL of the point halfway along it.
        robots = view.robots if view.small \
            else view.near(x + 0.5 * reach * ux, y + 0.5 * reach * uy)
        my_id = me.id
        for r in robots:
            if r.id == my_id:
                continue
            rx, ry = r.x, r.y
            ox, oy = rx - x, ry - y
            t = ox * ux + oy * uy
            if t <= 0.0 or t > reach or t >= best_t:
                continue
            side = -ox * uy + oy * ux  # the blocker's offset from the path (left > 0)
            if abs(side) >= grown:
                continue
            best_t = t
            turn = -1.0 if side > 0 else 1.0  # pass on the side away from it
            g = self._grown_way
            wx, wy = rx - uy * turn * g, ry + ux * turn * g
        if best_t == math.inf:
            return tx, ty
        wx, wy = _clamp_box(wx, wy, self._in_body)
        return wx, wy

    def _out_of_area(self, x: float, y: float, margin: float) -> tuple[float, float]:
        """(x, y), or the nearest point ``margin`` (m) outside our goal area when it
        is inside: where a field player may go (the area is the goalkeeper's)."""
        x0, y0, x1, y1 = self.own_area
        x0, y0, x1, y1 = x0 - margin, y0 - margin, x1 + margin, y1 + margin
        if not (x0 < x < x1 and y0 < y < y1):
            return x, y
        front = x1 if self.dir > 0 else x0  # the edge toward the field (the back is the wall)
        d_front, d_lo, d_hi = abs(front - x), y - y0, y1 - y
        if d_front <= d_lo and d_front <= d_hi:
            return front, y
        return (x, y0) if d_lo < d_hi else (x, y1)

    def _pressed(self, obs: Observation, seen_moving: bool = True) -> bool:
        """Is an opponent at the ball on its far side from our goal (pushing it at us)?

        With ``seen_moving`` only an opponent seen moving on its own counts: one of an
        idle team stands in the way and is pushed aside like a wall. Without it (their
        kickoff, where nobody has moved yet and the train check tells chasers from a
        still kicker) the geometry alone decides."""
        rival = self._view(obs).nearest_rival
        if rival is None:
            return False
        rx, ry = rival.x - obs.ball.x, rival.y - obs.ball.y
        if rx * self.dir <= 0.0 or rx * rx + ry * ry >= _PRESS_REACH * _PRESS_REACH \
                or (seen_moving and rival.id not in self._active):
            return False
        # A keeper standing in its goal area is in the way of a shot, not pushing the
        # ball at us (unless it drives at it).
        x0, y0, x1, y1 = self.their_area
        return not (x0 < rival.x < x1 and y0 < rival.y < y1) \
            or rival.vx * rival.vx + rival.vy * rival.vy > _PRESS_SPEED * _PRESS_SPEED

    def _head_on(self, obs: Observation) -> bool:
        """Is an opponent at the ball on its far side from us (hitting it now would be
        a head-on shove, which a line of opponents wins)?"""
        rival = self._view(obs).nearest_rival
        if rival is None:
            return False
        bx, by = obs.ball.x, obs.ball.y
        rx, ry = rival.x - bx, rival.y - by
        if rx * rx + ry * ry > _PRESS_REACH * _PRESS_REACH:
            return False
        return rx * (bx - obs.me.x) + ry * (by - obs.me.y) > 0.0

    def _near_wall(self, x: float, y: float, gap: float) -> bool:
        x0, y0, x1, y1 = self.bounds
        return x - x0 < gap or x1 - x < gap or y - y0 < gap or y1 - y < gap

    def _clamp_in(self, x: float, y: float, margin: float) -> tuple[float, float]:
        x0, y0, x1, y1 = self.bounds
        if x < x0 + margin:
            x = x0 + margin
        elif x > x1 - margin:
            x = x1 - margin
        if y < y0 + margin:
            y = y0 + margin
        elif y > y1 - margin:
            y = y1 - margin
        return x, y

    def _attack(self, obs: Observation, view: TeamView, aim_x: float,
                aim_y: float) -> tuple[float, float, float]:
        """Get behind the ball on the ball–aim line and push through it: (v, ω, kick)."""
        me, ball = obs.me, obs.ball
        x, y, th = me.x, me.y, me.theta
        bx, by, bvx, bvy = ball.x, ball.y, ball.vx, ball.vy
        d_ball = math.hypot(bx - x, by - y)
        # Lead the ball by the time it takes to get there (capped): where it will be.
        lead = d_ball / self.v_max
        if _LEAD_CAP < lead:
            lead = _LEAD_CAP
        px, py = bx + bvx * lead, by + bvy * lead
        px, py = _clamp_box(px, py, self._in_ball)
        ux, uy = aim_x - px, aim_y - py
        n = math.hypot(ux, uy) or 1.0
        ux, uy = ux / n, uy / n
        rx, ry = x - px, y - py
        along = rx * ux + ry * uy  # < 0: robot is behind the ball (good side)
        perp = -rx * uy + ry * ux
        behind = self._behind
        kicker = self._kicker
        heading = th + _PI if (self.reverse and not kicker) else th
        facing = math.cos(heading) * ux + math.sin(heading) * uy
        kick = 0.0
        if d_ball < self._wall_reach and (bx - self.own_x) * self.dir < _END_ZONE \
                and self.role != "goalkeeper" and self._near_wall(bx, by, self._wall_gap) \
                and self._pushed_along(view, ball):
            # Squeezed along our end wall toward the mouth: sweep it into the field
            # (toward the corner is into the pusher, which wins that shove).
            self.mode = "spin_out"
            return 0.0, (self.w_max if (y - by) * self.dir > 0.0 else -self.w_max), 0.0
        if d_ball < self._wall_reach and facing < 0.6 \
                and self._near_wall(bx, by, self._wall_gap):
            # The ball is against our side by a wall, where we cannot get behind it:
            # spin so that our corner sweeps it toward the aim (the VSS "spin kick").
            cx, cy = bx - x, by - y
            sx, sy = ux, uy
            if (bx - self.own_x) * self.dir < _END_ZONE:
                # By our own goal line the sweep must go away from the goal mouth,
                # along the wall toward the corner, not toward the aim.
                sx, sy = 0.0, (1.0 if by >= self.cy else -1.0)
            turn = 1.0 if cx * sy - cy * sx > 0 else -1.0
            self.mode = "spin"
            return 0.0, turn * self.w_max, 0.0
        if along < self._push_along and abs(perp) < self._push_perp \
                and facing > _PUSH_FACING:
            # Lined up behind the ball: push through it toward the aim.
            v, w = self._drive_to(me, px + ux * 0.2, py + uy * 0.2,
                                  bvx, bvy, self.v_max, not kicker, False, obs)
            if kicker and d_ball < self._kick_reach and facing > 0.95:
                kick = self.kick_speed
            self.mode = "push"
            return v, w, kick
        if along < 0.0 and -along > _DIRECT_COS * math.hypot(along, perp) \
                and view.rival_distance < d_ball + _RIVAL_MARGIN \
                and not self._head_on(obs):
            # On the good side with the ball roughly between us and the aim, and a
            # rival about as near it: hit it now, at full speed (a push from this
            # side sends it forward; lining up first would give the ball away).
            v, w = self._drive_to(me, bx, by, bvx, bvy, self.v_max,
                                  not kicker, False, obs)
            self.mode = "hit"
            return v, w, kick
        if along < self._behind_far or (abs(perp) > self._behind_side and along < behind):
            tx, ty = px - ux * behind, py - uy * behind
            mode = "behind"
        else:
            # On the wrong side: pass the ball on the side the robot is already on.
            side = 1.0 if perp >= 0 else -1.0
            clear = self._pass_clear
            tx = px - ux * behind * 0.7 - uy * side * clear
            ty = py - uy * behind * 0.7 + ux * side * clear
            mode = "around"
        tx, ty = _clamp_box(tx, ty, self._in_body)
        if self.role != "goalkeeper":
            ax0, ay0, ax1, ay1 = self._area_way
            if ax0 < tx < ax1 and ay0 < ty < ay1:
                tx, ty = self._out_of_area(tx, ty, _AREA_GAP + 0.02)
        tx, ty = self._avoid(view, me, tx, ty)
        v, w = self._drive_to(me, tx, ty, bvx, bvy, self.v_max,
                              True, False, obs)
        d_t = math.hypot(tx - x, ty - y)
        if d_t < 0.12:
            # Slow down near the waypoint so the turn onto the ball–goal line is tight.
            v *= max(_SLOW_MIN, d_t / 0.12)
        self.mode = mode
        return v, w, kick

    def _hold(self, obs: Observation, view: TeamView, tx: float,
              ty: float) -> tuple[float, float]:
        """Go to a point and wait there facing the ball."""
        me = obs.me
        if self.role != "goalkeeper":
            ax0, ay0, ax1, ay1 = self._area_way
            if ax0 < tx < ax1 and ay0 < ty < ay1:
                tx, ty = self._out_of_area(tx, ty, _AREA_GAP + 0.02)
        x, y = me.x, me.y
        d = math.hypot(tx - x, ty - y)
        if d < 0.02:
            ball = obs.ball
            err = (math.atan2(ball.y - y, ball.x - x) - me.theta + _PI) % _TWO_PI - _PI
            if abs(err) > _HALF_PI:
                err = (err + _PI + _PI) % _TWO_PI - _PI
            limit = self.w_max
            w = 8.0 * err
            w = w if w < limit else limit
            return 0.0, (w if w > -limit else -limit)
        tx, ty = self._avoid(view, me, tx, ty)
        return self._drive_to(me, tx, ty, 0.0, 0.0, self.v_max)

    # ----------------------------------------------------------------- roles
    def _striker(self, obs: Observation, view: TeamView,
                 since: float) -> tuple[float, float, float]:
        """``since``: seconds since their kickoff (inf when the last restart was not
        theirs)."""
        if since < self._aside_time and (self._train_seen or since < _TRAIN_GRACE) \
                and self._pressed(obs, seen_moving=False):
            return self._aside(obs)
        t = obs.time
        if t >= self._aim_until:
            self._aim_xy = self._choose_aim(obs)
            self._aim_until = t + 0.1
        aim_x, aim_y = self._aim_xy
        return self._attack(obs, view, aim_x, aim_y)

    def _train(self, obs: Observation) -> bool:
        """Do two or more opponents come at the ball from its far side, moving (a train
        of chasers)? A still kicker (an idle team) or a lone one (an AI's striker,
        whose teammates wait elsewhere) is not one."""
        view = self.view
        if view is not None and view.time == obs.time and view.ball is obs.ball \
                and view.robots is obs.robots and view.team == obs.me.team:
            return view.train(self.dir)  # the team's robots see the same: asked once
        return _is_train(obs.robots, obs.me.team, obs.ball.x, obs.ball.y, self.dir)

    def _aside(self, obs: Observation) -> tuple[float, float, float]:
        """Stand beside the ball's path to our goal (their kickoff: see _KICKOFF_ASIDE),
        on the side of it we are already on."""
        me, ball = obs.me, obs.ball
        gx, gy = self.own_x - ball.x, self.cy - ball.y
        n = math.hypot(gx, gy) or 1.0
        ux, uy = gx / n, gy / n  # from the ball toward our goal
        side = 1.0 if (me.y - ball.y) * ux - (me.x - ball.x) * uy >= 0 else -1.0
        _, off, back = _KICKOFF_ASIDE
        tx, ty = self._clamp_in(ball.x + ux * back - uy * side * off,
                                ball.y + uy * back + ux * side * off, self.half + 0.005)
        v, w = self._drive_to(me, tx, ty, 0.0, 0.0,
                              self.v_max, stop=False)
        self.mode = "aside"
        return v, w, 0.0

    def _choose_aim(self, obs: Observation) -> tuple[float, float]:
        """The aim point whose path from the ball is clearest of other robots.

        Shots at a few points of the goal mouth first; if every one is blocked,
        a dribble past the blocker toward one side of the field.
        """
        bx, by = obs.ball.x, obs.ball.y
        if self._pressed(obs):
            # An opponent is at the ball pushing it toward our goal: pushing back head
            # on loses (chasers come in a line, several robots' weight); push it out
            # sideways across the rival's nose instead, away from the middle.
            me = obs.me
            off = by - self.cy
            side = (1.0 if off > 0 else -1.0) if abs(off) > _PRESS_MIDDLE \
                else (1.0 if by >= me.y else -1.0)
            return (bx + self.dir * _PRESS_FORWARD, by + side * 1.0)
        gx = self.goal_x + self.dir * 0.05
        w = self.goal_w
        cy = self.cy
        others = [(r.x, r.y) for r in obs.robots if r.id != obs.me.id]
        free = self.radius + self.ball_r + 0.01
        best, best_gap = (gx, cy + self._aim), -1.0
        for ay in (cy + self._aim, cy - 0.3 * w, cy + 0.3 * w):
            gap = self._path_gap(bx, by, gx, ay, others)
            if gap > best_gap + 1e-6:
                best, best_gap = (gx, ay), gap
        if best_gap >= free:
            return best
        half_w = 0.5 * (self.bounds[3] - self.bounds[1])
        ahead = bx + self.dir * 0.25 * self.length
        for ay in (cy + 0.55 * half_w, cy - 0.55 * half_w):
            gap = self._path_gap(bx, by, ahead, ay, others)
            if gap > best_gap + 0.02:
                best, best_gap = (ahead, ay), gap
        return best

    @staticmethod
    def _path_gap(x0: float, y0: float, x1: float, y1: float,
                  points: list[tuple[float, float]]) -> float:
        """Smallest distance from the segment (x0, y0)-(x1, y1) to any point ahead on it."""
        dx, dy = x1 - x0, y1 - y0
        seg2 = dx * dx + dy * dy or 1e-12
        gap = math.inf
        for px, py in points:
            t = ((px - x0) * dx + (py - y0) * dy) / seg2
            if t <= 0.0:
                continue  # behind the ball: not in the way
            if t > 1.0:
                t = 1.0
            ex, ey = x0 + t * dx - px, y0 + t * dy - py
            d = ex * ex + ey * ey
            if d < gap:
                gap = d
        return math.sqrt(gap) if gap < math.inf else 10.0


    def _goalkeeper(self, obs: Observation, view: TeamView) -> tuple[float, float, float]:
        me, ball = obs.me, obs.ball
        d = self.dir
        x_line = self._x_line
        own_x, cy = self.own_x, self.cy
        bx, by, bvx, bvy = ball.x, ball.y, ball.vx, ball.vy
        depth, half_width = self._keeper_area
        from_end = (bx - own_x) * d  # m from our goal line into the field
        squeezed = from_end <= self._wall_ball and self._squeezed(view, bx, by)
        if squeezed:
            cx, cyy = bx - me.x, by - me.y
            if cx * cx + cyy * cyy < self._spin_touch2 and cyy * (by - cy) > 0.0 \
                    and self._train_at(view, bx, by):
                # touching it: spin so that our side at the ball moves into the field
                self._clearing = False
                self.mode = "spin_clear"
                return 0.0, (self.w_max if -cyy * d > 0 else -self.w_max), 0.0
            # not cleared only while it rolls along the wall toward the mouth
            along = -bvy if by >= cy else bvy
            squeezed = along > _SQUEEZE_ALONG
        # A ball against our end wall in front of the goal mouth stays blocked, not
        # played (a push from there may put it in); beside the mouth it is cleared (the
        # spin kick sweeps it to the corner): only we may go into the area for it.
        if not squeezed and from_end < depth and abs(by - cy) < half_width \
                and (bvx * bvx + bvy * bvy < self._clear2 or self._clearing) \
                and (bx - x_line) * d > -self.ball_r \
                and not (from_end < self._end_wall and abs(by - cy) < self._mouth_half):
            # A loose ball in the area: clear it out, away from the goal mouth.
            self._clearing = True
            self._keeper_on_line = False
            side = 1.0 if by >= cy else -1.0
            v, w, k = self._attack(obs, view, bx + d * 0.5, by + side * 0.3)
            self.mode = "clear"
            return v, w, k
        self._clearing = False
        if bvx * d < -0.05 and (bx - x_line) * d > 0:
            # Coming at us: where will it cross the keeper's line (bounced off the walls)?
            y0, y1 = self._keeper_y
            t = (x_line - bx) / bvx
            y_hit = by + bvy * t
            span = y1 - y0
            m = (y_hit - y0) % (2 * span)
            y_t = y0 + (m if m <= span else 2 * span - m)
        else:
            y_t = cy + _KEEPER_FOLLOW * (by - cy)
        lim = self._keeper_lim
        lo, hi = self._keeper_span
        if lo > y_t:
            y_t = lo
        if hi < y_t:
            y_t = hi
        x, y, th = me.x, me.y, me.theta
        # A ball pushed along our end wall toward the mouth: meet it at the post and
        # push back into it (full drive), or it is squeezed past us into the goal.
        wall_ball = (from_end < self._wall_ball and abs(by - cy) > lim
                     and abs(by - y) < _KEEPER_WALL_REACH)
        if wall_ball:
            y_t = by
        off = abs(x - x_line)
        on_line = self._keeper_on_line = off < (0.04 if self._keeper_on_line else 0.02)
        if (x - own_x) * d < self._in_goal:
            # Inside our goal (shoved in): out straight ahead, before the referee calls
            # it (robot_in_goal gives a penalty). A box turned along the goal line
            # cannot turn in the goal's corner, so first slide away from its side.
            v, w = self._drive_to(me, x_line + d * 0.05, y, 0.0, 0.0,
                                  self.v_max, True, False)
            if abs(math.cos(th)) < 0.7:
                v = 0.5 * self.v_max * (1.0 if math.sin(th) * (cy - y) > 0 else -1.0)
            self.mode = "out_of_goal"
            return v, w, 0.0
        if not on_line:
            v, w = self._drive_to(me, x_line, y_t, 0.0, 0.0, self.v_max)
            self.mode = "to_line"
            return v, w, 0.0
        # On the line: face along it (either end) and slide to y_t, steering back
        # onto the line with a small heading offset.
        s = 1.0 if math.sin(th) >= 0 else -1.0  # which end points to +y
        v_max = self.v_max
        # (min and max written out as the builtins pick: min(a, b) is b if b < a else a)
        v = (60.0 if wall_ball else 12.0) * (y_t - y)
        v = v if v < v_max else v_max
        v = (v if v > -v_max else -v_max) * s
        # heading that points the moving end a little toward the line
        drift = 8.0 * (x_line - x)
        drift = drift if drift < 0.5 else 0.5
        drift = drift if drift > -0.5 else -0.5
        err = (s * _HALF_PI - drift * (1.0 if v * s >= 0 else -1.0) * s - th + _PI) \
            % _TWO_PI - _PI
        limit = self.w_max
        w = 10.0 * err
        w = w if w < limit else limit
        self.mode = "line"
        return v, (w if w > -limit else -limit), 0.0

    def _squeezed(self, view: TeamView, bx: float, by: float) -> bool:
        """Is the ball (at bx, by, against our end wall: the caller checked) beside the
        mouth beyond the keeper's span, with an opponent at it on its corner side
        (see ``_SPIN_PRESS``)?"""
        off = by - self.cy
        lo, hi = self._spin_side
        if not lo < (off if off >= 0.0 else -off) < hi:
            return False
        rival = view.nearest_rival
        if rival is None or (rival.x - bx) ** 2 + (rival.y - by) ** 2 > self._spin_press2:
            return False
        return (rival.y - self.cy) * (1.0 if off >= 0.0 else -1.0) >= abs(off) - 0.02

    def _train_at(self, view: TeamView, bx: float, by: float) -> bool:
        """Are there a train's worth of opponents near the ball (see ``_SPIN_TRAIN``)?"""
        least, reach2 = self._spin_train
        team = view.team
        n = 0
        for r in view.robots:
            if r.team != team and (r.x - bx) ** 2 + (r.y - by) ** 2 < reach2:
                n += 1
                if n >= least:
                    return True
        return False

    def _pushed_along(self, view: TeamView, ball: BallState) -> bool:
        """Does a train of opponents (see ``_SPIN_TRAIN``), the one nearest the ball
        within ``_SPIN_PRESS`` of it on its corner side, push it along the wall toward
        the mouth (see ``_SQUEEZE_ALONG``)? The caller checked that the ball is by our
        end wall. (A lone opponent, an AI's striker dribbling along the wall, is not
        swept off: that lost matches to main's AI.)"""
        bx, by = ball.x, ball.y
        rival = view.nearest_rival
        if rival is None or (rival.x - bx) ** 2 + (rival.y - by) ** 2 >= self._spin_press2:
            return False
        if by >= self.cy:
            if not (rival.y > by and -ball.vy > _SQUEEZE_ALONG):
                return False
        elif not (rival.y < by and ball.vy > _SQUEEZE_ALONG):
            return False
        return self._train_at(view, bx, by)

    def _defender(self, obs: Observation, view: TeamView,
                  since: float) -> tuple[float, float, float]:
        ball = obs.ball
        bx, by = ball.x, ball.y
        if (bx - self.cx) * self.dir < self._own_half_x:
            # In our half: clear it when we are nearer it than the striker and support
            # (the team's nearest of them found once a tick).
            other = view.nearest_attacker()[1]
            me = obs.me
            if other is None or (me.x - bx) ** 2 + (me.y - by) ** 2 \
                    < (other.x - bx) ** 2 + (other.y - by) ** 2:
                v, w, k = self._attack(obs, view, self.goal_x, self.cy)
                self.mode = "clear"
                return v, w, k
        ox, cy = self.own_x, self.cy
        gx, gy = bx - ox, by - cy
        dist = math.hypot(gx, gy) or 1.0
        share, least, most = self._guard
        keep = share * dist
        if least > keep:
            keep = least
        if most < keep:
            keep = most
        tx, ty = ox + gx / dist * keep, cy + gy / dist * keep
        tx, ty = _clamp_box(tx, ty, self._in_guard)
        v, w = self._hold(obs, view, tx, ty)
        self.mode = "guard"
        return v, w, 0.0

    def _support(self, obs: Observation, view: TeamView,
                 since: float) -> tuple[float, float, float]:
        if view.nearest_attacker()[0] == obs.me.id:  # nearer the ball than the striker
            return self._striker(obs, view, since)
        ball = obs.ball
        if (self.goal_x - ball.x) * self.dir <= self._poach_near \
                and not view.goal_kept(self.goal_x, *self._kept):
            # Near their goal: wait in front of the middle of its mouth (see _POACH).
            v, w = self._hold(obs, view, self._poach_x, self.cy)
            self.mode = "poach"
            return v, w, 0.0
        side = -1.0 if ball.y >= self.cy else 1.0
        tx = ball.x + self._support_dx
        ty = self.cy + side * 0.25 * self._width_y
        tx, ty = _clamp_box(tx, ty, self._in_support)
        v, w = self._hold(obs, view, tx, ty)
        self.mode = "support"
        return v, w, 0.0

    def _stay_out(self, obs: Observation, v: float, w: float) -> tuple[float, float]:
        """A field player's command kept out of its own goal area: inside it, leave by
        the nearest edge; about to enter it, stop (and keep turning)."""
        me = obs.me
        x, y = me.x, me.y
        if (x - self._area_reach_x) * self.dir > 0.0:
            return v, w  # too far from the area to get into it within the look-ahead
        x0, y0, x1, y1 = self._area_in  # our goal area grown by _AREA_GAP
        if x0 < x < x1 and y0 < y < y1:
            tx, ty = self._out_of_area(x, y, _AREA_GAP + 0.03)
            self.mode = "leave_area"
            return self._drive_to(me, tx, ty, 0.0, 0.0,
                                  self.v_max, True, False)
        ahead = v * _AREA_LOOK
        th = me.theta
        ax, ay = x + ahead * math.cos(th), y + ahead * math.sin(th)
        if x0 < ax < x1 and y0 < ay < y1:
            return 0.0, w
        return v, w

    # ------------------------------------------------------------------- act
    def act(self, observation: Observation) -> Command:
        """This tick's command for the robot's role."""
        obs = observation
        t = obs.time
        info = obs.match
        last = info.last_restart if info is not None else None
        restart = last.time if last is not None else None
        if restart != self._restart_time:
            # The referee restarted play: new aim, forget any blockage.
            self._restart_time = restart
            self._aim = self._new_aim()
            self._aim_until = -1.0
            self._blocked_since = -1.0
            self._backoff_until = -1.0
            self._train_seen = False
        role = self.role
        # seconds since the last restart if it was their kickoff, else inf (once a tick)
        since = math.inf if info is None or last is None or last.kind != "kickoff" \
            or last.team == info.team else t - last.time
        view = self._view(obs)
        if not self._train_seen and role != "goalkeeper" and since < self._aside_time:
            # Their kickoff: is it a chasers' train? (seen once holds for the window)
            self._train_seen = self._train(obs)
        if t < self._backoff_until:
            return _new_command(Command, (self._backoff_v, 0.0, 0.0))
        active = self._active
        # the opponents seen moving on their own, until every one has been
        if len(active) + self._n_team < len(obs.robots):
            active.update(view.moving_on_their_own)
        if t < self._dodge_until:
            return _new_command(Command, (0.6 * self.v_max,
                                          self._dodge_turn * 0.5 * self.w_max, 0.0))
        me, ball = obs.me, obs.ball
        bx, by = ball.x, ball.y
        ax, ay = self._ball_anchor
        if (bx - ax) ** 2 + (by - ay) ** 2 > 0.04 * 0.04:
            self._ball_anchor = (bx, by)
            self._anchor_time = t
        elif t - self._anchor_time > _SCRUM_TIME and role != "goalkeeper" \
                and (me.x - bx) ** 2 + (me.y - by) ** 2 < 0.15 * 0.15:
            # A scrum: the ball has not moved for a while with us on it. Step back
            # (away from the ball) and let the others or a new approach free it.
            self._anchor_time = t
            away = math.cos(me.theta) * (me.x - bx) + math.sin(me.theta) * (me.y - by)
            self._backoff_v = 0.6 * self.v_max if away > 0 else -0.6 * self.v_max
            self._backoff_until = t + 2 * _BACKOFF_TIME
            return _new_command(Command, (self._backoff_v, 0.0, 0.0))
        if role == "striker":
            v, w, kick = self._striker(obs, view, since)
        elif role == "goalkeeper":
            v, w, kick = self._goalkeeper(obs, view)
        elif role == "defender":
            v, w, kick = self._defender(obs, view, since)
        else:
            v, w, kick = self._support(obs, view, since)
        if role != "goalkeeper":
            if (me.x - self._area_reach_x) * self.dir <= 0.0:
                v, w = self._stay_out(obs, v, w)
            if abs(v) > 0.5:
                th = me.theta
                along = me.vx * math.cos(th) + me.vy * math.sin(th)
                if v * along < 0.0 and abs(along) > _SHOVED_SPEED:
                    # Driving one way but moving the other: shoved back by opponents.
                    if self._shoved_since < 0:
                        self._shoved_since = t
                    elif t - self._shoved_since > _SHOVED_TIME:
                        # Losing a shoving match: get out of the line (turn across it
                        # and drive off) instead of being pushed into our own goal.
                        self._shoved_since = -1.0
                        self._dodge_until = t + _DODGE_TIME
                        dx, dy = bx - me.x, by - me.y
                        cross = math.cos(th) * dy - math.sin(th) * dx
                        self._dodge_turn = -1.0 if cross > 0 else 1.0  # away from the ball
                else:
                    self._shoved_since = -1.0
            else:
                self._shoved_since = -1.0
        if abs(v) > 0.3:
            vx, vy = me.vx, me.vy
            if vx * vx + vy * vy < 0.08 * 0.08:
                if self._blocked_since < 0:
                    self._blocked_since = t
                elif t - self._blocked_since > _BLOCKED_TIME:
                    # Blocked (by a robot, a wall, the ball in a corner): back off briefly.
                    self._blocked_since = -1.0
                    self._backoff_until = t + _BACKOFF_TIME
                    self._backoff_v = -0.5 * self.v_max if v > 0 else 0.5 * self.v_max
                    return _new_command(Command, (self._backoff_v, 0.0, 0.0))
            else:
                self._blocked_since = -1.0
        else:
            self._blocked_since = -1.0
        return _new_command(Command, (v, w, kick))


def attack_cost(obs: Observation, dir_x: float, v_max: float, w_max: float) -> float:
    """Seconds, roughly, until this robot is at the ball ready to push it toward
    ``dir_x`` (+1: the goal at x_max): the distance at full speed, the turn onto
    the ball (either end leads: VSS robots are symmetric) and a detour when it
    stands on the far side of the ball."""
    me, ball = obs.me, obs.ball
    dx, dy = ball.x - me.x, ball.y - me.y
    dist = math.hypot(dx, dy)
    err = abs(_wrap(math.atan2(dy, dx) - me.theta)) if dist > 1e-9 else 0.0
    turn = min(err, _PI - err)
    cost = dist / v_max + turn / w_max
    if dx * dir_x < 0:  # the ball is between us and our own goal
        cost += _WRONG_SIDE
    return cost


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class DefaultAI:
    """The default match team: roles assigned every tick, then each robot plays its role."""

    name: ClassVar[str] = "default_ai"
    kind: ClassVar[str] = "team"

    def __init__(self, gain: Annotated[float, Param(
            "1/s", "heading feedback k of the pursuit law", ge=0.0, le=1000.0)] = _GAIN,
                 law: Annotated[str, Param(
                     "", "ball-interception law, a controller spec (pure_pursuit, "
                     "proportional_navigation[n=4], ...), given gain unless it sets its "
                     "own")] = DEFAULT_LAW) -> None:
        self.gain = gain  # 1/s
        self.law = law
        build_law(law, gain=gain)  # a bad law fails here, not in reset
        self.players: dict[int, RoleAI] = {}
        self.striker: int | None = None
        self.roles: dict[int, str] = {}
        self.attack_costs: dict[int, float] = {}  # s, this tick's attack_cost per field player

    def reset(self, observations: Sequence[Observation], *, seed: int = 0) -> None:
        """One :class:`RoleAI` per robot, seeded apart, roles by team index to start."""
        self.players = {}
        for k, obs in enumerate(observations):
            player = RoleAI(gain=self.gain, law=self.law)
            player.reset(obs, seed=seed * 1000 + k)
            self.players[obs.me.id] = player
        self.striker = None
        self.roles = {rid: p.role for rid, p in self.players.items()}
        self.attack_costs = {}

    def assign_roles(self, observations: Sequence[Observation]) -> dict[int, str]:
        """Robot id -> role for this tick (see the module docstring)."""
        first = observations[0]
        info = first.match
        keeper = info.team_ids[1] if info is not None and len(info.team_ids) > 1 else None
        any_player = self.players[first.me.id]
        dir_x = any_player.dir
        roles: dict[int, str] = {} if keeper is None else {keeper: "goalkeeper"}
        v_max, w_max = any_player.v_max, any_player.w_max
        current = self.striker
        current_cost: float | None = None
        field: list[tuple[int, float]] = []  # (id, x) of the field players
        costs = self.attack_costs = {}
        best, best_cost = -1, math.inf
        atan2, hypot = math.atan2, math.hypot
        for o in observations:
            me = o.me
            rid = me.id
            if rid == keeper:
                continue
            # attack_cost(o, dir_x, v_max, w_max), written out (the same arithmetic)
            ball = o.ball
            x = me.x
            dx, dy = ball.x - x, ball.y - me.y
            dist = hypot(dx, dy)
            if dist > 1e-9:
                err = abs((atan2(dy, dx) - me.theta + _PI) % _TWO_PI - _PI)
                turn = _PI - err
                if not turn < err:
                    turn = err
            else:
                turn = 0.0
            c = dist / v_max + turn / w_max
            if dx * dir_x < 0:  # the ball is between us and our own goal
                c += _WRONG_SIDE
            costs[rid] = c
            if c < best_cost or (c == best_cost and rid < best):
                best, best_cost = rid, c
            if rid == current:
                current_cost = c
            field.append((rid, x))
        if not field:
            return roles
        if current_cost is not None and current_cost <= best_cost + _STRIKER_HYST:
            best = current  # type: ignore[assignment]
        self.striker = best
        roles[best] = "striker"
        n_field = len(field)
        if n_field >= 3 or (n_field >= 2 and (first.ball.x - any_player.cx) * dir_x < 0.0):
            # the field player nearest our goal line defends (ties: the lower id)
            own_x = any_player.own_x
            back, back_d = -1, math.inf
            for rid, x in field:
                if rid != best:
                    d = abs(x - own_x)
                    if d < back_d or (d == back_d and rid < back):
                        back, back_d = rid, d
            roles[back] = "defender"
        for rid, _ in field:
            if rid not in roles:
                roles[rid] = "support"
        return roles

    def act(self, observations: Sequence[Observation]) -> Mapping[int, Command]:
        """Assign roles, then ask each robot's role player."""
        roles = self.assign_roles(observations)
        self.roles = roles
        commands: dict[int, Command] = {}
        view = TeamView(observations[0], roles) if observations else None
        players = self.players
        for obs in observations:
            rid = obs.me.id
            player = players[rid]
            role = roles.get(rid, player.role)
            if role != player.role:
                player.role = role
                player._aim_until = -1.0
                player._clearing = False
            player.team_roles = roles
            player.view = view
            commands[rid] = player.act(obs)
        return commands

    @property
    def last_telemetry(self) -> dict[str, object]:
        """This tick's roles (robot id -> role) and the field players' attack costs (s)."""
        return {"roles": dict(self.roles), "attack_costs": dict(self.attack_costs)}

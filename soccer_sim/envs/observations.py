"""Observation encodings: what a learning agent sees, as bounded float32 vectors.

Every encoding is a pure function of what a controller's
:class:`~soccer_sim.sim.observation.Observation` holds, so the same numbers reach a
policy inside an environment and inside a match or drill through
:class:`~soccer_sim.envs.PolicyController`. Environments feed the encoders from
the world's state directly (no Observation objects are built per step: that is
the environments' hot path); :meth:`MatchEncoder.from_observation` and
:meth:`InterceptEncoder.from_observation` feed them from an Observation.

Frames: positions and velocities of other things are in the robot's own frame
(x forward, y to its left), so a policy is the same wherever it stands; the
robot's own position and heading are in its *team frame*, in which the team
attacks +x (the world turned by 180° about the field centre for a team that
attacks the left goal), so a policy trained as blue plays as yellow.

Every component is divided by a scale from the field (listed in
``docs/envs.md``) and clipped to [-1, 1].

The encoders are written in plain Python floats, not numpy: for one robot's
fifty numbers that is several times faster than numpy's per-call overhead, and
the environments' overhead over a bare match step is what the bench measures.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..sim.field import FieldSpec, RobotSpec
from ..sim.observation import Observation, RobotState

# The referee phases, in the order of the one-hot block of a match observation: the
# restarts (the rules' set pieces included), play and the end. A phase not in this
# list (a later rule's) leaves the block all zeros.
PHASES = ("kickoff", "free_ball", "free_kick", "goal_kick", "penalty_kick", "play", "end")
# Restarts taken by one team: the flag after the one-hot says whose it is.
TEAM_RESTARTS = frozenset({"kickoff", "free_kick", "goal_kick", "penalty_kick"})
OWN_FEATURES = 6  # x, y (team frame), cos θ, sin θ (team frame), v, ω
BALL_FEATURES = 4  # relative x, y; velocity x, y (robot frame)
GOAL_FEATURES = 4  # opponent goal x, y; own goal x, y (robot frame)
ROBOT_FEATURES = 6  # relative x, y; cos, sin of relative heading; velocity x, y
GAME_FEATURES = len(PHASES) + 3  # phase one-hot, our kickoff, time left, score difference
SCORE_SCALE = 5.0  # goals: a score difference of ±5 or more reads ±1
OBSTACLE_SLOTS = 4  # nearest obstacles an intercept observation lists
INTERCEPT_FEATURES = 11 + 3 * OBSTACLE_SLOTS

Row = list[float]
_LOW, _HIGH = np.float32(-1.0), np.float32(1.0)
_maximum, _minimum = np.maximum, np.minimum
_EMPTY_ROBOT = (0.0,) * ROBOT_FEATURES
_PHASE_ROWS = {p: tuple(1.0 if p == q else 0.0 for q in PHASES) for p in PHASES}
_NO_PHASE = (0.0,) * len(PHASES)


def share_left(duration: float, time: float) -> float:
    """The share of a match of ``duration`` s still to play at ``time`` s (0..1); the
    environments and :meth:`MatchEncoder.from_observation` both use this, bit for bit."""
    left = (duration - time) * (1.0 / duration)
    return left if left > 0.0 else 0.0


def match_obs_size(team_size: int) -> int:
    """Length of one robot's match observation for ``team_size`` robots a side."""
    return (OWN_FEATURES + BALL_FEATURES + GOAL_FEATURES
            + ROBOT_FEATURES * (2 * team_size - 1) + GAME_FEATURES)


def field_scales(field: FieldSpec, robot: RobotSpec) -> tuple[float, float, float, float, float]:
    """(distance, half length, half width, speed, ball speed) scales of a field (m, m/s).

    Distances are divided by the diagonal of the field with its goals, the longest
    distance two things on it can be apart; the robot's own position by the half
    length with a goal's depth and the half width.
    """
    depth = field.goal.depth if field.goal is not None else 0.0
    diagonal = math.hypot(field.length + 2 * depth, field.width)
    return (diagonal, field.length / 2 + depth, field.width / 2, robot.max_speed,
            max(field.ball.max_speed, robot.max_speed))


def as_array(rows: Sequence[Any]) -> np.ndarray:
    """Rows whose numbers are already in [-1, 1] (match rows) as a float32 array."""
    return np.array(rows, dtype=np.float32)


def clip_rows(rows: Sequence[Any]) -> np.ndarray:
    """Rows of floats as a float32 array clipped to [-1, 1] (each float is rounded to
    float32 once; clipping after the rounding gives the same numbers as before it)."""
    out = np.array(rows, dtype=np.float32)
    # the ufuncs themselves: np.clip's Python wrapper costs more than the work here
    _maximum(out, _LOW, out=out)
    _minimum(out, _HIGH, out=out)
    return out


class MatchEncoder:
    """One robot's match observation: itself, the ball, both goals, every other
    robot (its team-mates in team order, then the opponents in team order) and the
    game (referee phase, kickoff, clock, score).

    ``teams`` maps team name to robot ids in team order; ``attack`` maps team name
    to the goal it attacks (``"right"``: the goal at x_max).
    """

    def __init__(self, field: FieldSpec, robot: RobotSpec, teams: Mapping[str, Sequence[int]],
                 attack: Mapping[str, str], viewer: int) -> None:
        team = next(t for t, ids in teams.items() if viewer in ids)
        other = next((t for t in teams if t != team), "")
        self.viewer = viewer
        self.team = team
        self.sign = 1.0 if attack[team] == "right" else -1.0  # +1: the team attacks +x
        n = len(teams[team])
        # n - 1 team-mates, then n opponent slots: a missing opponent (an uneven scene, as
        # the conformance check plays) reads as zeros, a surplus one is not seen
        opponents = list(teams.get(other, ()))[:n]
        self.others: list[int | None] = [i for i in teams[team] if i != viewer] + opponents \
            + [None] * (n - len(opponents))
        self.team_size = n
        self.size = match_obs_size(n)
        d, hl, hw, vmax, vball = field_scales(field, robot)
        self.inv_d, self.inv_hl, self.inv_hw = 1.0 / d, 1.0 / hl, 1.0 / hw
        self.inv_v, self.inv_w, self.inv_vb = 1.0 / vmax, 1.0 / robot.max_turn_rate, 1.0 / vball
        self.cx, self.cy = field.center
        x0, _, x1, _ = field.bounds
        self.opp_goal = (x1 if self.sign > 0 else x0, self.cy)
        self.own_goal = (x0 if self.sign > 0 else x1, self.cy)
        self._goals = (*self.opp_goal, *self.own_goal)
        self._other = "yellow" if team == "blue" else "blue"

    def row(self, robots: Sequence[RobotState], ball: Sequence[float], phase: str,
            kickoff_team: str | None, time_left: float, score: Mapping[str, int]) -> Row:
        """The observation as floats, each in [-1, 1], from world-frame states.

        ``robots[i]`` is robot i's :class:`~soccer_sim.sim.observation.RobotState` (any
        tuple laid out as one: id, team, x, y, θ, vx, vy, ω); ``ball`` is (x, y, vx,
        vy); ``kickoff_team`` the team kicking off while the phase is a kickoff;
        ``time_left`` the share of the match still to play (0..1).

        Only what can leave [-1, 1] is clipped here (speeds: a robot or the ball can
        be knocked faster than its limit; the score): positions and distances cannot,
        since every body is inside the walls and goals, whose diagonal is the scale.
        So the row needs no clipping pass, which is most of an array's cost.
        """
        _, _, x, y, th, vx, vy, w = robots[self.viewer]
        c, s = math.cos(th), math.sin(th)
        inv_d, inv_v = self.inv_d, self.inv_v
        sign = self.sign
        v = (vx * c + vy * s) * inv_v
        w *= self.inv_w
        out: Row = [sign * (x - self.cx) * self.inv_hl, sign * (y - self.cy) * self.inv_hw,
                    sign * c, sign * s, -1.0 if v < -1.0 else (1.0 if v > 1.0 else v),
                    -1.0 if w < -1.0 else (1.0 if w > 1.0 else w)]
        bx, by, bvx, bvy = ball
        dx, dy = bx - x, by - y
        inv_vb = self.inv_vb
        u, v = (c * bvx + s * bvy) * inv_vb, (c * bvy - s * bvx) * inv_vb
        out += ((c * dx + s * dy) * inv_d, (c * dy - s * dx) * inv_d,
                -1.0 if u < -1.0 else (1.0 if u > 1.0 else u),
                -1.0 if v < -1.0 else (1.0 if v > 1.0 else v))
        gx, gy, hx, hy = self._goals
        dx, dy, ex, ey = gx - x, gy - y, hx - x, hy - y
        out += ((c * dx + s * dy) * inv_d, (c * dy - s * dx) * inv_d,
                (c * ex + s * ey) * inv_d, (c * ey - s * ex) * inv_d)
        cos, sin = math.cos, math.sin
        for j in self.others:
            if j is None:
                out += _EMPTY_ROBOT
                continue
            _, _, ox, oy, oth, ovx, ovy, _ = robots[j]
            dx, dy = ox - x, oy - y
            rel = oth - th
            u, v = (c * ovx + s * ovy) * inv_v, (c * ovy - s * ovx) * inv_v
            out += ((c * dx + s * dy) * inv_d, (c * dy - s * dx) * inv_d, cos(rel), sin(rel),
                    -1.0 if u < -1.0 else (1.0 if u > 1.0 else u),
                    -1.0 if v < -1.0 else (1.0 if v > 1.0 else v))
        out += _PHASE_ROWS.get(phase, _NO_PHASE)
        if phase in TEAM_RESTARTS and kickoff_team is not None:
            out.append(1.0 if kickoff_team == self.team else -1.0)
        else:
            out.append(0.0)
        diff = (score.get(self.team, 0) - score.get(self._other, 0)) / SCORE_SCALE
        out += (time_left, -1.0 if diff < -1.0 else (1.0 if diff > 1.0 else diff))
        return out

    @classmethod
    def for_observation(cls, observation: Observation) -> MatchEncoder:
        """The encoder of the robot an Observation belongs to. Outside a match (no
        ``observation.match``: a drill, a test scene) the robot's team is the robots
        of its team name, it attacks the right goal (blue) or the left (any other),
        and the game reads as play, 0-0, the whole match to go."""
        me = observation.me
        info = observation.match
        if info is not None:
            mine, team, attack = list(info.team_ids), info.team, info.attack_side
        else:
            team = me.team
            mine = [r.id for r in observation.robots if r.team == team]
            attack = "right" if team == "blue" else "left"
        members = set(mine)
        other = next((r.team for r in observation.robots if r.id not in members),
                     "yellow" if team == "blue" else "blue")
        teams = {team: mine, other: [r.id for r in observation.robots if r.id not in members]}
        other_attack = "left" if attack == "right" else "right"
        return cls(observation.field, observation.robot_spec, teams,
                   {team: attack, other: other_attack}, me.id)

    def from_observation(self, observation: Observation) -> Row:
        """:meth:`row` from a controller's Observation."""
        robots = observation.robots  # by id
        ball = observation.ball
        info = observation.match
        if info is None:
            return self.row(robots, ball, "play", None, 1.0, {})
        restart = info.last_restart
        kicking = restart.team if restart is not None and restart.kind == info.phase else None
        other = "yellow" if info.team == "blue" else "blue"
        score = {info.team: info.score[0], other: info.score[1]}
        return self.row(robots, ball, info.phase, kicking,
                        share_left(info.duration, observation.time), score)


class InterceptEncoder:
    """One robot's intercept observation: the target (a scripted point or the ball)
    in the robot's frame, the robot's own motion and place, and the nearest
    obstacles.

    Layout: target x, y (robot frame), target velocity x, y (robot frame),
    distance, v, ω, x, y (field frame, from the centre), cos θ, sin θ, then
    ``OBSTACLE_SLOTS`` × (obstacle x, y in the robot frame, radius), nearest
    surface first, zeros (radius 0) for an empty slot.
    """

    size = INTERCEPT_FEATURES

    def __init__(self, field: FieldSpec, robot: RobotSpec) -> None:
        d, _, _, vmax, vball = field_scales(field, robot)
        self.inv_d, self.inv_v, self.inv_vt = 1.0 / d, 1.0 / vmax, 1.0 / vball
        self.inv_w = 1.0 / robot.max_turn_rate
        self.inv_hl, self.inv_hw = 2.0 / field.length, 2.0 / field.width
        self.cx, self.cy = field.center
        self.obstacles = [(o.center[0], o.center[1], o.radius) for o in field.obstacles]

    def row(self, me: Sequence[float], target: Sequence[float]) -> Row:
        """The observation as floats (not yet clipped): ``me`` = (x, y, θ, vx, vy, ω),
        ``target`` = (x, y, vx, vy), world frame."""
        x, y, th, vx, vy, w = me
        c, s = math.cos(th), math.sin(th)
        tx, ty, tvx, tvy = target
        dx, dy = tx - x, ty - y
        inv_d, inv_vt = self.inv_d, self.inv_vt
        out: Row = [(c * dx + s * dy) * inv_d, (c * dy - s * dx) * inv_d,
                    (c * tvx + s * tvy) * inv_vt, (c * tvy - s * tvx) * inv_vt,
                    math.hypot(dx, dy) * inv_d, (vx * c + vy * s) * self.inv_v, w * self.inv_w,
                    (x - self.cx) * self.inv_hl, (y - self.cy) * self.inv_hw, c, s]
        if self.obstacles:
            near = sorted(self.obstacles,
                          key=lambda o: math.hypot(o[0] - x, o[1] - y) - o[2])[:OBSTACLE_SLOTS]
            for ox, oy, r in near:
                dx, dy = ox - x, oy - y
                out += ((c * dx + s * dy) * inv_d, (c * dy - s * dx) * inv_d, r * inv_d)
        out += [0.0] * (INTERCEPT_FEATURES - len(out))
        return out

    @classmethod
    def for_observation(cls, observation: Observation) -> InterceptEncoder:
        """The encoder for the field and robot an Observation carries."""
        return cls(observation.field, observation.robot_spec)

    def from_observation(self, observation: Observation) -> Row:
        """:meth:`row` from a controller's Observation: its scripted target, or the
        ball when there is none (as in a drill)."""
        me = observation.me
        t = observation.target if observation.target is not None else observation.ball
        return self.row((me.x, me.y, me.theta, me.vx, me.vy, me.omega), (t.x, t.y, t.vx, t.vy))


__all__ = ["INTERCEPT_FEATURES", "OBSTACLE_SLOTS", "PHASES", "InterceptEncoder",
           "MatchEncoder", "as_array", "clip_rows", "field_scales", "match_obs_size",
           "share_left"]

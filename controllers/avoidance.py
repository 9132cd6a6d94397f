"""Pursuit with obstacle avoidance: the two modes of Belkhouche & Belkhouche (2004), §VI.

Once per episode (``reset``) every obstacle is enclosed in its circle C_i, grown
by the robot radius (plus ``margin``) to B_i, and the field is decomposed into
labelled cells (:mod:`controllers.cells`). Each tick the Euler look-ahead of
eq. 24 predicts the next position under pursuit,
``p⁺ = p + v·h·(cos λ, sin λ)``:

- **tracking mode** when p⁺ lies in an EMPTY cell (and, an extension of the
  paper, every point of the segment p → p⁺ sampled each half cell does, so a
  long look-ahead cannot step over a thin obstacle), or when the target itself
  is closer than p⁺ and the straight segment to it misses every B_i: the
  pursuit law ω = λ' + k·wrap(λ − θ);
- **avoidance mode** otherwise: p⁺ falls in a full or mixed cell e_f, and an
  angle λ~ is used instead of λ.

How λ~ ("the closest free cell to e_f") is chosen. The robot can reach, in one
look-ahead step, the points of the circle of radius v·h around it; e_f is the
cell where that circle meets the pursuit direction λ. Candidates are
λ~ = λ ± k·Δ (k = 1, 2, …, up to ±180°, Δ = ``angle_step``); the distance
from e_f along that circle grows with k, so the closest free cell is the one of
the first k whose p⁺(λ~) passes the same freeness test as tracking mode. If
both λ + kΔ and λ − kΔ pass, the one nearer the robot's current heading wins
(less turning; on an exact tie, the counter-clockwise one). Measured against
centre-to-centre distance between cells this choice is exact up to one cell.
The robot then steers toward λ~: ω = wrap(λ~ − θ)/dt, clamped to what it can
drive at its speed (``RobotSpec.turn_limit``).
If no candidate passes, the mode is "blocked" and the robot keeps pursuing.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from soccer_sim.control import Param
from soccer_sim.sim.observation import Command, Observation

from .cells import CellGrid, segment_hits_circles
from .pure_pursuit import build_law, los_of
from .pursuit_law import Speed, check_param, drive_speed, heading_velocity, target_of, wrap_angle


class PursuitAvoid:
    """A pursuit law with the paper's obstacle-avoidance mode on a cell decomposition.

    Parameters: ``gain`` (1/s) and ``speed`` (m/s, None: the robot's limit) as
    in pure pursuit; ``cell_size`` (m); ``lookahead`` h (s) of eq. 24, the
    look-ahead distance being v·h; ``angle_step`` Δ (rad) between candidate
    λ~; ``margin`` (m) added to the robot radius when growing obstacles;
    ``law``: the tracking-mode law (any steering law by its controller spec,
    ``pursuit_avoid[law=proportional_navigation]``), pure pursuit with
    ``gain`` by default, as in the paper. The look-ahead step and the
    avoidance angles are the paper's, along λ, whatever the law.
    Obstacles are the field's (``observation.field.obstacles``).
    """

    name = "pursuit_avoid"

    def __init__(self,
                 gain: Annotated[float, Param("1/s", "pursuit heading-error feedback k",
                                              ge=0.0, le=1e4)] = 30.0,
                 speed: Speed = None,
                 cell_size: Annotated[float, Param(
                     "m", "side of a cell of the decomposition", ge=0.005, le=100.0)] = 0.2,
                 lookahead: Annotated[float, Param(
                     "s", "look-ahead step h of eq. 24", gt=0.0, le=10.0)] = 0.15,
                 angle_step: Annotated[float, Param(
                     "rad", "step Δ between candidate angles λ~", ge=1e-3,
                     le=math.pi)] = math.radians(3.0),
                 margin: Annotated[float, Param(
                     "m", "added to the robot radius when growing obstacles", ge=0.0,
                     le=100.0)] = 0.0,
                 law: Annotated[str | None, Param(
                     "", "tracking-mode law, a controller spec (e.g. proportional_navigation); "
                     "null: pure pursuit with gain")] = None) -> None:
        self.gain = check_param("gain", gain)  # 1/s
        self.speed = None if speed is None else check_param("speed", speed)  # m/s or None
        self.cell_size = check_param("cell_size", cell_size, strict=True)  # m
        self.lookahead = check_param("lookahead", lookahead, strict=True)  # s
        self.angle_step = check_param("angle_step", angle_step, strict=True)  # rad
        self.margin = check_param("margin", margin)  # m
        self.law = build_law(law, gain=self.gain, speed=self.speed)
        # a law is anything with steer (is_law); only SteeringLaw's subclasses keep a
        # scripted target's velocity between ticks, so a plug-in law may have no note
        self._note_target = getattr(self.law, "note_target", None)
        self.grid: CellGrid | None = None
        self._grid_key: tuple[Any, ...] | None = None
        self.last_telemetry: dict[str, Any] = {}

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Grow the obstacles and label the cells (once per field and robot size)."""
        field = observation.field
        grow = observation.robot_spec.radius + self.margin
        key = (field.bounds, field.obstacles, grow, self.cell_size)
        if key != self._grid_key:
            circles = [(o.center[0], o.center[1], o.radius + grow) for o in field.obstacles]
            self.grid = CellGrid.build(field.bounds, circles, self.cell_size, wall_margin=grow)
            self._grid_key = key
        self.law.reset(observation, seed=seed)
        self.last_telemetry = {}

    def _clear(self, x: float, y: float, nx: float, ny: float) -> bool:
        assert self.grid is not None
        return self.grid.segment_free(x, y, nx, ny)

    def act(self, observation: Observation) -> Command:
        """Tracking mode when the look-ahead step is free, avoidance mode otherwise."""
        if self.grid is None:
            self.reset(observation)
        grid = self.grid
        assert grid is not None
        me = observation.me
        spec = observation.robot_spec
        v = drive_speed(self.speed, observation)
        los = los_of(observation)
        limit = spec.turn_limit(v)
        reach = abs(v) * self.lookahead
        x, y = me.x, me.y
        lam = los.angle
        cos, sin = math.cos, math.sin
        tracking = self._clear(x, y, x + reach * cos(lam), y + reach * sin(lam))
        if not tracking and los.distance <= reach:
            tx, ty = x + los.distance * cos(lam), y + los.distance * sin(lam)
            tracking = not segment_hits_circles(x, y, tx, ty, grid.circles)
        # The law sees every tick (a scripted target's acceleration is estimated
        # from consecutive ones), not only the tracking ticks.
        target = target_of(observation)
        ball = observation.target is None
        if self._note_target is not None:
            self._note_target(observation, target, ball)
        if tracking:
            out = self.law.steer(observation, me.theta, heading_velocity(observation), v,
                                 target, limit, ball)
            self.last_telemetry = {"mode": "pursuit", "law_mode": out.mode, "los": lam,
                                   "los_rate": los.rate, "distance": los.distance,
                                   "saturated": out.saturated}
            return Command(v, out.omega)
        chosen = self._avoid_angle(x, y, lam, me.theta, reach)
        if chosen is None:
            out = self.law.steer(observation, me.theta, heading_velocity(observation), v,
                                 target, limit, ball)
            omega, saturated = out.omega, out.saturated
            self.last_telemetry = {"mode": "blocked", "los": lam, "los_rate": los.rate,
                                   "distance": los.distance, "saturated": saturated}
            return Command(v, omega)
        omega = wrap_angle(chosen - me.theta) / observation.control_dt
        saturated = abs(omega) > limit
        omega = max(-limit, min(omega, limit))
        self.last_telemetry = {"mode": "avoid", "los": lam, "los_rate": los.rate,
                               "distance": los.distance, "saturated": saturated,
                               "avoid_angle": chosen}
        return Command(v, omega)

    def _avoid_angle(self, x: float, y: float, lam: float, heading: float,
                     reach: float) -> float | None:
        """λ~: the smallest deviation from λ whose look-ahead step is free (see module doc)."""
        cos, sin = math.cos, math.sin
        steps = int(math.pi / self.angle_step)
        for k in range(1, steps + 1):
            found = []
            for sign in (1.0, -1.0):
                a = lam + sign * k * self.angle_step
                if self._clear(x, y, x + reach * cos(a), y + reach * sin(a)):
                    found.append(a)
            if found:
                return min(found, key=lambda a: abs(wrap_angle(a - heading)))
        return None

"""Predictive intercept: aim at the earliest point the robot can reach when the target does.

Each tick the law predicts the target's path p(T) from its current motion and
solves for the earliest T with

    g(p(T)) ≤ T,    g(P) = |wrap(ψ_P − θ)| / ω_max + |P − p_r| / v_r

g(P) is the time the robot needs to reach P: turn onto the bearing ψ_P of P at
its turn-rate limit ω_max (at its speed: ``RobotSpec.turn_limit``), then drive
straight at v_r (the time spent moving while turning is not credited, so g
errs long). It then steers at P like pure pursuit of a fixed point,
ω = λ'_P + k·wrap(ψ_P − θ), and re-plans next tick.

How p(T) is predicted:

- a ball rolls straight, slowing at μ·g (the field's rolling friction), and
  bounces off the walls of the field's rectangle (shrunk by its radius) that it
  reaches before it stops: the normal velocity reverses, scaled by the ball's
  and the wall's restitution; the tangential one is kept. Corner triangles are
  ignored and a ball that reaches a goal mouth rolls on into the goal;
- a scripted target keeps its speed and its turn rate θ_b' (estimated from
  the change of its velocity between ticks): a circle arc, or a line.

The search samples T on [0, H] more densely near 0 (T_i = H·(i/n)²), takes
the first sample where g(p(T)) ≤ T and bisects back to the crossing. H is the
ball's stopping time (a ball that is still out of reach when it stops is
caught where it stops) or, for a scripted target, ``horizon``. When no T
qualifies the robot pursues the target itself ("pursuit" mode).
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar

from mypy_extensions import mypyc_attr

from soccer_sim.control import Param
from soccer_sim.sim.observation import Observation

from .pursuit_law import (
    Gain,
    Speed,
    Steer,
    SteeringLaw,
    Target,
    ball_deceleration,
    check_param,
    clamp,
    line_of_sight,
    los_to,
    pursuit_turn_rate,
    wrap_angle,
)

_SAMPLES = 12  # samples of T on [0, H]
_BISECTIONS = 7  # halvings of the bracketing interval
_MAX_BOUNCES = 3
_BALL_HORIZON = 10.0  # s, the longest ball prediction
_MOVING = 1e-4  # m/s, slower than this a target counts as still

# One straight piece of a ball's path: start time s, start x m, y m, direction
# (unit), start speed m/s, end time s (stop or the next bounce).
Segment = tuple[float, float, float, float, float, float, float]


def ball_path(x: float, y: float, vx: float, vy: float, decel: float,
              box: tuple[float, float, float, float], restitution: float,
              mouth: tuple[float, float] | None, horizon: float) -> list[Segment]:
    """The ball's path as straight pieces: rolling friction ``decel`` (m/s²) and bounces
    off the walls of ``box`` (x0, y0, x1, y1, for the ball's centre), except across the
    goal mouths' y range ``mouth`` on the x walls. The last piece ends when it stops
    (or at ``horizon`` s)."""
    segments: list[Segment] = []
    t = 0.0
    u = math.hypot(vx, vy)
    x0, y0, x1, y1 = box
    for _ in range(_MAX_BOUNCES + 1):
        if u < _MOVING:
            break
        dx, dy = vx / u, vy / u
        stop_t = u / decel if decel > 0 else horizon - t
        stop_d = u * stop_t - 0.5 * decel * stop_t * stop_t
        # distance to the first wall along (dx, dy)
        hit, wall = math.inf, ""
        if dx > 0 and x < x1:
            hit, wall = (x1 - x) / dx, "x"
        elif dx < 0 and x > x0:
            hit, wall = (x0 - x) / dx, "x"
        if dy > 0 and y < y1 and (y1 - y) / dy < hit:
            hit, wall = (y1 - y) / dy, "y"
        elif dy < 0 and y > y0 and (y0 - y) / dy < hit:
            hit, wall = (y0 - y) / dy, "y"
        if wall == "x" and mouth is not None and mouth[0] < y + dy * hit < mouth[1]:
            hit = math.inf  # into the goal
        if hit >= stop_d:
            segments.append((t, x, y, dx, dy, u, t + stop_t))
            break
        # time to roll ``hit`` metres: u·τ − a·τ²/2 = hit
        tau = hit / u if decel <= 0 else (u - math.sqrt(max(u * u - 2 * decel * hit, 0.0))) \
            / decel
        segments.append((t, x, y, dx, dy, u, t + tau))
        t += tau
        x, y = x + dx * hit, y + dy * hit
        u -= decel * tau
        vx, vy = dx * u, dy * u
        if wall == "x":
            vx = -vx * restitution
        else:
            vy = -vy * restitution
        u = math.hypot(vx, vy)
        if t >= horizon:
            break
    return segments


def _on_path(segments: list[Segment], decel: float, at: float) -> tuple[float, float]:
    """Position on a :func:`ball_path` at time ``at`` (s)."""
    seg = segments[-1]
    for s in segments:
        if at < s[6]:
            seg = s
            break
    t0, x, y, dx, dy, u, t1 = seg
    tau = min(at, t1) - t0
    d = u * tau - 0.5 * decel * tau * tau
    return x + dx * d, y + dy * d


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class PredictiveIntercept(SteeringLaw):
    """Steers at the earliest reachable point of the target's predicted path.

    ``gain`` k (1/s) of the steering toward that point; ``horizon`` H (s) how
    far ahead a scripted target is predicted; ``speed`` (m/s) as in pure pursuit.
    """

    name: ClassVar[str] = "predictive_intercept"

    def __init__(self,
                 gain: Gain = 30.0,
                 horizon: Annotated[float, Param(
                     "s", "how far ahead a scripted target is predicted", gt=0.0,
                     le=100.0)] = 10.0,
                 speed: Speed = None,
                 ) -> None:
        super().__init__(gain, speed)
        self.horizon = check_param("horizon", horizon, strict=True)  # s
        self.last_intercept: tuple[float, float, float] | None = None  # T s, x m, y m

    def steer(self, observation: Observation, heading: float, velocity: tuple[float, float],
              speed: float, target: Target, limit: float, ball: bool) -> Steer:
        """Solve for the intercept point, then steer at it."""
        me = observation.me
        rx, ry = me.x, me.y
        los = los_to(observation, velocity, target)
        tx, ty, tvx, tvy = target
        if speed <= 1e-9 or limit <= 0:
            omega, saturated = pursuit_turn_rate(heading, los, self.gain, limit)
            return Steer(omega, saturated, los, "pursuit")
        inv_v, inv_w = 1.0 / speed, 1.0 / limit
        atan2, hypot = math.atan2, math.hypot
        cos, sin = math.cos, math.sin
        pi, two_pi = math.pi, 2.0 * math.pi

        if ball:
            field = observation.field
            decel = ball_deceleration(observation)
            r = field.ball.radius
            bx0, by0, bx1, by1 = field.bounds
            mouth = None
            if field.goal is not None:
                cy = field.center[1]
                mouth = (cy - field.goal.width / 2 + r, cy + field.goal.width / 2 - r)
            # The aim may be a point offset from the ball (the AI's spot behind it):
            # it moves with the ball's path.
            b = observation.ball
            ox, oy = tx - b.x, ty - b.y
            segments = ball_path(b.x, b.y, b.vx, b.vy, decel, (bx0 + r, by0 + r, bx1 - r, by1 - r),
                                 field.ball.restitution * field.wall.restitution, mouth,
                                 _BALL_HORIZON)
            horizon = segments[-1][6] if segments else 0.0

            if len(segments) == 1:  # no bounce: inline the one piece
                _, sx, sy, sdx, sdy, su, s1 = segments[0]
                sx, sy = sx + ox, sy + oy
                half = 0.5 * decel

                def where(at: float) -> tuple[float, float]:
                    tau = at if at < s1 else s1
                    d = su * tau - half * tau * tau
                    return sx + sdx * d, sy + sdy * d
            else:
                def where(at: float) -> tuple[float, float]:
                    if not segments:
                        return b.x + ox, b.y + oy
                    px, py = _on_path(segments, decel, at)
                    return px + ox, py + oy
        else:
            vb = hypot(tvx, tvy)
            ax, ay = self.target_accel(observation, target, ball)
            turn = (tvx * ay - tvy * ax) / (vb * vb) if vb > _MOVING else 0.0
            hb = atan2(tvy, tvx)
            horizon = self.horizon if vb > _MOVING else 0.0

            def where(at: float) -> tuple[float, float]:
                if abs(turn) < 1e-9:
                    return tx + tvx * at, ty + tvy * at
                h1 = hb + turn * at
                k = vb / turn
                return tx + k * (sin(h1) - sin(hb)), ty - k * (cos(h1) - cos(hb))

        def late(at: float) -> tuple[float, float, float]:
            """g(p(T)) − T, and p(T)."""
            px, py = where(at)
            dx, dy = px - rx, py - ry
            turn_by = abs((atan2(dy, dx) - heading + pi) % two_pi - pi)  # |wrap(ψ − θ)|
            return turn_by * inv_w + hypot(dx, dy) * inv_v - at, px, py

        found: tuple[float, float, float] | None = None
        lo = 0.0
        f, px, py = late(0.0)
        if f <= 0.0:
            found = (0.0, px, py)
        elif horizon > 0.0:
            for i in range(1, _SAMPLES + 1):
                at = horizon * (i / _SAMPLES) ** 2
                f, px, py = late(at)
                if f <= 0.0:
                    hi = at
                    for _ in range(_BISECTIONS):
                        mid = 0.5 * (lo + hi)
                        fm, mx, my = late(mid)
                        if fm <= 0.0:
                            hi, px, py = mid, mx, my
                        else:
                            lo = mid
                    found = (hi, px, py)
                    break
                lo = at
            else:
                if ball:  # caught where it stops, when the robot gets there
                    found = (horizon + f, px, py)
        if found is None:
            self.last_intercept = None
            omega, saturated = pursuit_turn_rate(heading, los, self.gain, limit)
            return Steer(omega, saturated, los, "pursuit")
        self.last_intercept = found
        aim = line_of_sight((rx, ry), velocity, (found[1], found[2]), (0.0, 0.0))
        if aim.distance < 1e-9:
            aim = los
        omega = aim.rate + self.gain * wrap_angle(aim.angle - heading)
        omega, saturated = clamp(omega, limit)
        return Steer(omega, saturated, los, "intercept")


__all__ = ["PredictiveIntercept", "ball_path"]

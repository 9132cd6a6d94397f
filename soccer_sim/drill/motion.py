"""Motion in a drill: the scripted target's exact path, and the robot's arc within a
tick searched for the first instant within reach.

Within each control tick the robot's command is constant, so its path is a known circle
arc (or line) from the pose at the tick's start, and a scripted target's path is exact
(a ball's is interpolated linearly between ticks). The first instant within the tick
where the distance is at most the capture distance is found by sampling the tick and
refining by bisection.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from ..sim.observation import PointTarget
from .spec import ScriptedTarget, Vec2

_SAMPLES_PER_TICK = 16  # sub-samples of each tick searched for the closest approach


class ScriptedMotion:
    """Exact position and velocity of a scripted target at any time t >= 0.

    ``random``: the turn rate is piecewise constant; every ``change_interval``
    seconds a new one is drawn uniformly from [−turn_rate, turn_rate] by
    ``np.random.default_rng(seed)``, enough pieces being drawn up front to
    cover ``duration``. Each piece is an exact circle arc.
    """

    def __init__(self, target: ScriptedTarget, seed: int, duration: float) -> None:
        self.target = target
        x, y = target.position
        if target.motion == "line":
            rates = [0.0]
            interval = math.inf
        elif target.motion == "circle":
            rates = [target.turn_rate]
            interval = math.inf
        else:
            rng = np.random.default_rng(seed)
            interval = target.change_interval
            count = math.ceil(duration / interval) + 2
            rates = [float(w) for w in rng.uniform(-abs(target.turn_rate),
                                                   abs(target.turn_rate), count)]
        self.interval = interval
        self.rates = rates
        # start state (x, y, heading) of each piece
        self.starts: list[tuple[float, float, float]] = [(x, y, target.heading)]
        for k in range(len(rates) - 1):
            self.starts.append(self._advance(*self.starts[k], rates[k], interval))

    def _advance(self, x: float, y: float, heading: float, rate: float,
                 s: float) -> tuple[float, float, float]:
        v = self.target.speed
        if abs(rate) < 1e-12:
            return x + v * s * math.cos(heading), y + v * s * math.sin(heading), heading
        h1 = heading + rate * s
        return (x + v / rate * (math.sin(h1) - math.sin(heading)),
                y - v / rate * (math.cos(h1) - math.cos(heading)), h1)

    def state(self, t: float) -> tuple[float, float, float, float, float]:
        """(x, y, heading, vx, vy) at time t."""
        k = 0 if math.isinf(self.interval) else min(int(t / self.interval), len(self.rates) - 1)
        t0 = 0.0 if k == 0 else k * self.interval
        x, y, h = self._advance(*self.starts[k], self.rates[k], t - t0)
        v = self.target.speed
        return x, y, h, v * math.cos(h), v * math.sin(h)

    def point(self, t: float) -> PointTarget:
        """The PointTarget the controller sees at time t."""
        x, y, _, vx, vy = self.state(t)
        return PointTarget(x, y, vx, vy)


def arc(x: float, y: float, theta: float, v: float, w: float,
         s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions after time s along the unicycle arc from (x, y, θ) at constant (v, ω)."""
    if abs(w) < 1e-9:
        return x + v * s * math.cos(theta), y + v * s * math.sin(theta)
    h = theta + w * s
    return (x + v / w * (np.sin(h) - math.sin(theta)),
            y - v / w * (np.cos(h) - math.cos(theta)))


def _target_path(motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2,
                 dt: float, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if motion is not None:
        xs, ys = zip(*(motion.state(t + si)[:2] for si in s), strict=True)
        return np.array(xs), np.array(ys)
    f = s / dt
    return start[0] + f * (end[0] - start[0]), start[1] + f * (end[1] - start[1])


def _distances(x: float, y: float, theta: float, v: float, w: float,
               motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2, dt: float,
               s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                       np.ndarray, np.ndarray]:
    rx, ry = arc(x, y, theta, v, w, s)
    bx, by = _target_path(motion, t, start, end, dt, s)
    return np.hypot(bx - rx, by - ry), rx, ry, bx, by


def _golden_minimum(distance: Callable[[np.ndarray], np.ndarray], s: np.ndarray,
                    d: np.ndarray) -> float:
    """The instant of closest approach near the best of the samples ``s`` (distances
    ``d``), refined by golden-section search between its neighbours."""
    k = int(np.argmin(d))
    lo, hi = float(s[max(k - 1, 0)]), float(s[min(k + 1, len(s) - 1)])
    g = (math.sqrt(5) - 1) / 2
    for _ in range(40):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        da, db = distance(np.array([a, b]))
        if da < db:
            hi = b
        else:
            lo = a
    return (lo + hi) / 2


def closest_distance(x: float, y: float, theta: float, v: float, w: float,
                     motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2,
                     dt: float) -> float:
    """Smallest robot–target distance within one tick (samples, then golden search)."""
    def distance(at: np.ndarray) -> np.ndarray:
        return _distances(x, y, theta, v, w, motion, t, start, end, dt, at)[0]

    s = np.linspace(0.0, dt, _SAMPLES_PER_TICK + 1)
    d = distance(s)
    best = _golden_minimum(distance, s, d)
    return float(min(d.min(), distance(np.array([best]))[0]))


def first_contact(x: float, y: float, theta: float, v: float, w: float,
                  motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2,
                  dt: float, reach: float) -> tuple[float, Vec2, Vec2] | None:
    """(s, target point, robot point) of the first instant within ``reach``, or None."""
    def distance(at: np.ndarray) -> np.ndarray:
        return _distances(x, y, theta, v, w, motion, t, start, end, dt, at)[0]

    s = np.linspace(0.0, dt, _SAMPLES_PER_TICK + 1)
    d = distance(s)
    inside = np.nonzero(d <= reach)[0]
    if len(inside):
        hi = float(s[inside[0]])
        lo = float(s[inside[0] - 1]) if inside[0] > 0 else 0.0
    else:
        # The closest approach may fall between two samples.
        k = int(np.argmin(d))
        best = _golden_minimum(distance, s, d)
        if distance(np.array([best]))[0] > reach:
            return None
        lo, hi = float(s[max(k - 1, 0)]), float(best)
        if lo == hi:
            lo = 0.0
    if hi == 0.0:
        lo = 0.0
    for _ in range(50):
        mid = (lo + hi) / 2
        if _distances(x, y, theta, v, w, motion, t, start, end, dt,
                      np.array([mid]))[0][0] <= reach:
            hi = mid
        else:
            lo = mid
    _, rx, ry, bx, by = _distances(x, y, theta, v, w, motion, t, start, end, dt,
                                   np.array([hi]))
    return hi, (float(bx[0]), float(by[0])), (float(rx[0]), float(ry[0]))


"""The closed forms of pure pursuit of a target on a straight line (Belkhouche &
Belkhouche 2004), used by the paper's reproduction and by the seeded drill families.

Exact pure pursuit at constant speeds v_r > v_b captures a target on a straight line
after ``T = r0 (v_r + v_b cos β0) / (v_r² − v_b²)``.
"""

from __future__ import annotations

import math

from .spec import Drill


def closed_form_time(r0: float, v_r: float, v_b: float, beta0: float) -> float:
    """Capture time of exact pure pursuit of a target on a straight line (s).

    ``beta0`` is the angle between the target's velocity and the line of sight
    from robot to target. Needs v_r > v_b.
    """
    if v_r <= v_b:
        raise ValueError("pure pursuit of a straight-line target needs v_r > v_b")
    return r0 * (v_r + v_b * math.cos(beta0)) / (v_r * v_r - v_b * v_b)


def closed_form_drill(drill: Drill) -> tuple[float, tuple[float, float]] | None:
    """(T, capture point) of a straight-line scripted drill whose robot starts on the LOS."""
    spec = drill.spec
    target = spec.target
    if target.kind != "scripted" or target.motion != "line":
        return None
    x, y, heading = spec.robot.pose
    bx, by = target.position
    los = math.atan2(by - y, bx - x)
    if abs(math.remainder(heading - los, 2 * math.pi)) > 1e-9:
        return None
    r0 = math.hypot(bx - x, by - y)
    t = closed_form_time(r0, spec.robot.speed, target.speed, target.heading - los)
    return t, (bx + target.speed * t * math.cos(target.heading),
               by + target.speed * t * math.sin(target.heading))


def speed_for_time(t: float, r0: float, v_b: float, beta0: float) -> float:
    """The robot speed v_r at which the closed form gives capture time ``t`` (m/s)."""
    # T (v² − v_b²) = r0 (v + v_b cos β0), a quadratic in v; take the root above v_b.
    c = v_b * math.cos(beta0)
    a, b, k = t, -r0, -(t * v_b * v_b + r0 * c)
    return (-b + math.sqrt(b * b - 4 * a * k)) / (2 * a)


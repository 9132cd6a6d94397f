"""Drill families: random drills drawn from parameter ranges, for ``Intercept-v0``.

A :class:`DrillFamily` says the field, the rates and the ranges; each draw
(:func:`sample_drill`, from the environment's ``np_random``) is an ordinary drill
document: the environment's first draw goes through
:func:`soccer_sim.drill.build_drill` with every check of a drill file, later
ones are validated as a :class:`~soccer_sim.drill.DrillSpec` on the field
already loaded (a test checks both give the same drills). A family can be written in YAML too
(``Intercept-v0`` takes ``family="my_family.yaml"``; keys as below).

A draw: the robot at a uniformly random legal place and heading, starting at
a speed from ``robot_speed``; the target ``distance`` away in a random
direction (redrawn until it starts inside the field); a ball is kicked at a
speed from ``target_speed`` in a random direction; a scripted target moves at
such a speed by one of ``motions`` with a turn rate from ``turn_rate``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import Field, model_validator

from ..config import Spec, SpecValueError, load_spec, validate
from ..drill import Drill, DrillSpec, build_drill
from ..field import FieldSpec, load_field
from ..referee import in_play_area

Range = tuple[float, float]
_TRIES = 1000


def _check_range(name: str, r: Range) -> None:
    if r[0] > r[1]:
        raise SpecValueError((name,), f"low end {r[0]:g} is above the high end {r[1]:g}")


class DrillFamily(Spec):
    """Ranges of random drills (units as in drills/README.md)."""

    name: str = "family"
    field: str = "vss"  # bundled field name or path
    duration: float = Field(5.0, gt=0.0)  # s, time limit of each drill
    capture_radius: float = Field(0.01, ge=0.0)  # m
    control_rate: float = Field(60.0, gt=0.0)  # Hz
    physics_rate: float = Field(240.0, gt=0.0)  # Hz
    target: Literal["ball", "scripted"] = "ball"
    distance: Range = (0.3, 1.0)  # m, robot–target start distance
    target_speed: Range = (0.0, 1.0)  # m/s, the kick, or the scripted target's speed
    motions: tuple[Literal["line", "circle", "random"], ...] = ("line", "circle", "random")
    turn_rate: Range = (0.0, 1.0)  # rad/s, |ω_b| of a circle / the largest of a random motion
    robot_speed: Range = (0.0, 0.0)  # m/s, the robot's speed at t = 0

    @model_validator(mode="after")
    def _check(self) -> DrillFamily:
        for name in ("distance", "target_speed", "turn_rate", "robot_speed"):
            r = getattr(self, name)
            _check_range(name, r)
            if r[0] < 0:
                raise SpecValueError((name,), "must not be negative")
        if self.distance[1] <= 0:
            raise SpecValueError(("distance",), "must allow a positive distance")
        if not self.motions:
            raise SpecValueError(("motions",), "needs at least one motion")
        substeps = self.physics_rate / self.control_rate
        if abs(substeps - round(substeps)) > 1e-9 or round(substeps) < 1:
            raise SpecValueError(("physics_rate",), "must be a whole multiple of control_rate")
        return self


def load_family(path: str | Path) -> DrillFamily:
    """A family from a YAML file (errors are located)."""
    return load_spec(DrillFamily, path)


def _uniform(rng: np.random.Generator, r: Range) -> float:
    return float(r[0]) if r[0] == r[1] else float(rng.uniform(r[0], r[1]))


def sample_drill(family: DrillFamily, rng: np.random.Generator, *,
                 field: FieldSpec | None = None) -> Drill:
    """One drill of ``family``, drawn from ``rng`` (same generator state, same drill).

    Without ``field`` the draw goes through :func:`~soccer_sim.drill.build_drill`,
    every check of a drill file included; with the family's field already loaded
    (what an environment passes at each reset) the document is validated as a
    :class:`~soccer_sim.drill.DrillSpec` without loading the field's YAML again;
    the draw itself keeps the robot and the target inside the field.
    """
    checked = field is None
    field = field or load_field(family.field)
    x0, y0, x1, y1 = field.bounds
    r = field.robot.radius
    ball = family.target == "ball"
    margin = field.ball.radius + 0.005 if ball else 0.0
    for _ in range(_TRIES):
        rx, ry = rng.uniform(x0 + r, x1 - r), rng.uniform(y0 + r, y1 - r)
        if not in_play_area(field, rx, ry, r + 0.002):
            continue
        d = _uniform(rng, family.distance)
        a = rng.uniform(-math.pi, math.pi)
        tx, ty = rx + d * math.cos(a), ry + d * math.sin(a)
        if not in_play_area(field, tx, ty, max(margin, 1e-6)):
            continue
        if ball and math.hypot(tx - rx, ty - ry) < r + field.ball.radius + family.capture_radius:
            continue
        break
    else:
        raise ValueError(f"family {family.name!r}: no start found on field {field.name!r}")
    heading = float(rng.uniform(-math.pi, math.pi))
    speed = _uniform(rng, family.target_speed)
    direction = float(rng.uniform(-math.pi, math.pi))
    target: dict[str, Any]
    if ball:
        target = {"kind": "ball", "position": [float(tx), float(ty)],
                  "velocity": [speed * math.cos(direction), speed * math.sin(direction)]}
    else:
        motion = family.motions[int(rng.integers(0, len(family.motions)))]
        turn = _uniform(rng, family.turn_rate) * (1.0 if rng.uniform() < 0.5 else -1.0)
        target = {"kind": "scripted", "motion": motion, "position": [float(tx), float(ty)],
                  "speed": speed, "heading": direction,
                  "turn_rate": abs(turn) if motion == "random" else turn}
    doc = {"name": family.name, "field": family.field, "duration": family.duration,
           "capture_radius": family.capture_radius, "control_rate": family.control_rate,
           "physics_rate": family.physics_rate, "seed": int(rng.integers(0, 2**31 - 1)),
           "robot": {"pose": [float(rx), float(ry), heading],
                     "speed": min(_uniform(rng, family.robot_speed), field.robot.max_speed)},
           "target": target}
    file = f"<family {family.name}>"
    if checked:
        return build_drill(doc, file=file)
    return Drill(validate(DrillSpec, doc, file=file), family.name, file, field, field.robot)


__all__ = ["DrillFamily", "load_family", "sample_drill"]

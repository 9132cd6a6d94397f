"""Random drill families: one drill drawn per seed, the same for every entrant.

A draw is a function of the family and the seed alone (``numpy`` PCG64 seeded
by the game's seed), so every worker on every machine builds the same drill.
A draw that does not give a valid drill (a target outside the field, an
obstacle on the robot) is redrawn from the same generator.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ..drill import Drill, build_drill
from ..errors import ConfigError
from ..field import FieldSpec
from .spec import DrillFamily, Tournament

_TRIES = 200  # draws before a family is declared impossible on its field


def _uniform(rng: np.random.Generator, bounds: tuple[float, float]) -> float:
    lo, hi = bounds
    return float(lo if lo == hi else rng.uniform(lo, hi))


def _draw(family: DrillFamily, field: FieldSpec, field_file: str,
          rng: np.random.Generator) -> dict[str, Any]:
    """One drill, as the mapping a drill YAML file would hold."""
    x0, y0, x1, y1 = field.bounds
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    heading = float(rng.uniform(-math.pi, math.pi))
    distance = _uniform(rng, family.distance)
    direction = float(rng.uniform(-math.pi, math.pi))
    tx, ty = cx + distance * math.cos(direction), cy + distance * math.sin(direction)
    robot: dict[str, Any] = {"pose": [cx, cy, heading]}
    if family.robot_max_speed is not None:
        robot["max_speed"] = family.robot_max_speed
    target: dict[str, Any]
    if family.target == "ball":
        kick = _uniform(rng, family.kick_speed)
        angle = float(rng.uniform(-math.pi, math.pi))
        target = {"kind": "ball", "position": [tx, ty],
                  "velocity": [kick * math.cos(angle), kick * math.sin(angle)]}
    else:
        motion = family.manoeuvre[int(rng.integers(0, len(family.manoeuvre)))]
        rate = _uniform(rng, family.turn_rate) * (1.0 if rng.uniform() < 0.5 else -1.0)
        target = {"kind": "scripted", "motion": motion, "position": [tx, ty],
                  "speed": _uniform(rng, family.target_speed),
                  "heading": float(rng.uniform(-math.pi, math.pi)),
                  "turn_rate": rate if motion != "line" else 0.0}
    obstacles = []
    lo, hi = family.obstacles
    for _ in range(int(rng.integers(lo, hi + 1))):
        # between the robot and the target, off the straight line by up to a radius
        u = float(rng.uniform(0.3, 0.7))
        radius = _uniform(rng, family.obstacle_radius)
        side = float(rng.uniform(-1.0, 1.0)) * radius
        ox = cx + u * (tx - cx) - side * math.sin(direction)
        oy = cy + u * (ty - cy) + side * math.cos(direction)
        obstacles.append({"center": [ox, oy], "radius": radius})
    data: dict[str, Any] = {
        "name": "", "field": field_file, "duration": family.duration,
        "capture_radius": family.capture_radius, "control_rate": family.control_rate,
        "physics_rate": family.physics_rate, "robot": robot, "target": target,
        "obstacles": obstacles}
    ranges = family.sensing
    if not ranges.exact:  # drawn last: a family without sensing draws as before
        lo_k, hi_k = ranges.latency_ticks
        data["sensing"] = {
            "position_noise": _uniform(rng, ranges.position_noise),
            "heading_noise": _uniform(rng, ranges.heading_noise),
            "velocity_noise": _uniform(rng, ranges.velocity_noise),
            "latency_ticks": int(rng.integers(lo_k, hi_k + 1)) if hi_k > lo_k else lo_k,
            "drop_probability": _uniform(rng, ranges.drop_probability)}
    return data


def family_drill(tournament: Tournament, event: int, seed: int) -> Drill:
    """The drill event ``event`` (a family) draws for ``seed``."""
    family = tournament.spec.events.drills[event].family
    assert family is not None
    field_file = tournament.family_fields[family.field]
    field = tournament.fields[family.field]
    rng = np.random.default_rng(seed)
    last: ConfigError | None = None
    for _ in range(_TRIES):
        data = _draw(family, field, field_file, rng)
        # the robot must not start on a moving target or inside an obstacle
        try:
            drill = build_drill(data, None, f"<family {event}>")
        except ConfigError as exc:
            last = exc
            continue
        return Drill(drill.spec, f"family{event}", drill.file, drill.field, drill.robot)
    raise ConfigError(f"no valid drill in {_TRIES} draws from this family on field "
                      f"{family.field!r} (last problem: {last.message if last else '?'}); "
                      "shorten distance or obstacles", key_path=f"events.drills[{event}]")


def check_families(tournament: Tournament, error: Callable[..., ConfigError]) -> None:
    """Draw each family once (seed 0): a family that cannot give a drill is a located
    error before anything runs."""
    for k, event in enumerate(tournament.spec.events.drills):
        if event.family is None:
            continue
        try:
            family_drill(tournament, k, 0)
        except ConfigError as exc:
            raise error(exc.message, "events", "drills", k, "family") from None

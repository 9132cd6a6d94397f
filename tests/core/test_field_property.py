"""Property: any field that validates plays a short match, runs a drill and draws a frame.

The values are drawn across each key's whole documented range (log-uniform for the
scales), so the extremes the ranges allow are what this exercises. Seeded and
time-boxed: a fixed number of examples, derandomised so CI sees the same ones.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # before pygame is imported

import pytest
import yaml
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from soccer_sim import ConfigError
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import build_drill
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.render import render_world_png
from soccer_sim.sim.field import FieldSpec


def _scale(low: float, high: float) -> st.SearchStrategy[float]:
    """Log-uniform in [low, high], the ends included."""
    return st.one_of(st.sampled_from([low, high]),
                     st.floats(math.log(low), math.log(high)).map(math.exp)
                     ).map(lambda v: min(max(v, low), high))


def _unit() -> st.SearchStrategy[float]:
    return st.one_of(st.sampled_from([0.0, 1.0]), st.floats(0.0, 1.0))


@st.composite
def fields(draw: st.DrawFn) -> dict[str, Any]:
    length, width = draw(_scale(0.2, 200.0)), draw(_scale(0.2, 200.0))
    short = min(length, width)
    # Sizes up to what the cross-checks allow (a robot and the ball fit 8 times across):
    # the refusals beyond are the rejection tests' business.
    ball_radius = draw(_scale(0.005, min(1.0, short / 16)))
    corner_cut = draw(_unit()) * short * 0.3
    mouth = width - 2 * corner_cut
    mouth_width = 2.02 * ball_radius + draw(_unit()) * 0.9 * (mouth - 2.02 * ball_radius)
    goal = {"width": min(100.0, mouth_width),
            "depth": draw(_scale(2.01 * ball_radius, 10.0))}
    shape = draw(st.sampled_from(["box", "circle"]))
    robot: dict[str, Any] = {
        "shape": shape, "size": draw(_scale(0.01, min(5.0, short / 11.4))),
        "mass": draw(_scale(0.01, 1000.0)),
        "max_speed": draw(_scale(0.01, 20.0)), "max_turn_rate": draw(_scale(0.01, 1000.0)),
        "max_accel": draw(_scale(0.01, 10_000.0)),
        "max_angular_accel": draw(_scale(0.01, 1e7)),
        "wheel_grip": draw(_scale(0.01, 1000.0)),
        "restitution": draw(_unit()), "friction": draw(_scale(0.001, 10.0)),
    }
    if draw(st.booleans()):
        robot["kicker"] = {"max_speed": draw(_scale(0.01, 50.0)),
                           "reach": draw(_scale(0.001, 1.0))}
    cx, cy = draw(st.floats(-9_800, 9_800)), draw(st.floats(-9_800, 9_800))
    obstacles = [{"center": [cx + draw(st.floats(-0.45, 0.45)) * length,
                             cy + draw(st.floats(-0.45, 0.45)) * width],
                  "radius": draw(_scale(0.005, min(100.0, short / 4)))}
                 for _ in range(draw(st.integers(0, 3)))]
    return {
        "name": "drawn", "length": length, "width": width, "center": [cx, cy],
        "corner_cut": corner_cut, "goal": goal,
        "wall": {"restitution": draw(_unit()), "friction": draw(_scale(0.001, 10.0))},
        "ball": {"radius": ball_radius, "mass": draw(_scale(0.001, 100.0)),
                 "rolling_friction": draw(_unit()) * 2.0, "restitution": draw(_unit()),
                 "friction": draw(_scale(0.001, 10.0)), "max_speed": draw(_scale(0.01, 50.0))},
        "robot": robot, "obstacles": obstacles,
        "markings": {"center_circle_radius": draw(_unit()) * min(length / 4, width / 2),
                     "goal_area": [(0.001 + 0.998 * draw(_unit())) * min(100.0, length / 2),
                                   (0.001 + 0.998 * draw(_unit())) * width]},
    }


def _finite(world: Any) -> bool:
    states = [world.robot_state(i) for i in world.robot_ids] + [world.ball_state()]
    return all(math.isfinite(v) for state in states for v in state if isinstance(v, float))


@settings(max_examples=60, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(data=fields(), team_size=st.integers(1, 3))
def test_any_field_that_validates_plays(data: dict[str, Any], team_size: int,
                                        tmp_path_factory: pytest.TempPathFactory) -> None:
    try:
        field = FieldSpec.model_validate(data)
    except ValueError:
        assume(False)  # refused: the rejection tests cover what is refused and how
        return
    folder = tmp_path_factory.mktemp("field")
    path = folder / "drawn.yaml"
    path.write_text(yaml.safe_dump(data))

    spec = MatchSpec(field=str(path), team_size=team_size, duration=1.0)
    if field.obstacles:  # drills only: the referee does not place around obstacles
        with pytest.raises(ConfigError, match="has obstacles"):
            Match(spec, field_spec=field)
    # the match plays on the same field without them
    match = Match(spec, field_spec=field.model_copy(update={"obstacles": ()}))
    match.run()
    assert _finite(match.world)
    render_world_png(match.world, folder / "frame.png", size=(160, 120))
    assert (folder / "frame.png").stat().st_size > 0

    x0, y0, x1, y1 = field.bounds
    drill = {"field": str(path), "duration": 1.0,
             "robot": {"pose": [x0 + 0.3 * (x1 - x0), y0 + 0.5 * (y1 - y0), 0.0]},
             "target": {"kind": "ball", "position": [x0 + 0.6 * (x1 - x0),
                                                       y0 + 0.4 * (y1 - y0)],
                        "velocity": [1.0, 0.5]}}
    try:
        spec = build_drill(drill, file=str(folder / "drill.yaml"))
    except ConfigError as exc:  # the start can sit in an obstacle or a corner cut
        assume("pose" not in exc.key_path and "position" not in exc.key_path)
        raise
    result = run_drill(spec, seed=0)
    assert result.controller_error is None
    assert all(math.isfinite(v) for pose in result.trace.robot for v in pose)


def test_the_property_sees_playable_fields(tmp_path: Path) -> None:
    """The strategy must yield fields that validate, or the property says nothing."""
    from hypothesis import find

    found = find(fields(), lambda d: _validates(d), settings=settings(database=None,
                                                                       derandomize=True))
    assert FieldSpec.model_validate(found)


def _validates(data: dict[str, Any]) -> bool:
    try:
        FieldSpec.model_validate(data)
    except ValueError:
        return False
    return True

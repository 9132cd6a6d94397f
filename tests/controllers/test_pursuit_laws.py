"""Pure pursuit and heading regulation, in the real pymunk world."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from soccer_sim.control import make_controller
from soccer_sim.controllers.pure_pursuit import PurePursuit
from soccer_sim.controllers.pursuit_law import line_of_sight, wrap_angle
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import build_drill
from soccer_sim.sim.field import load_field
from soccer_sim.sim.observation import PointTarget
from soccer_sim.sim.world import World


def drill(**changes: Any) -> dict[str, Any]:
    data: dict[str, Any] = {
        "field": "arena", "duration": 3.0, "capture_radius": 0.01,
        "robot": {"pose": [1.0, 1.0, math.pi / 2], "speed": 8.0},
        "target": {"kind": "scripted", "motion": "line", "position": [1.0, 10.0],
                   "speed": 2.0, "heading": 0.0},
        "controller": "pure_pursuit",
    }
    data.update(changes)
    return data


def test_pursuit_command_is_los_rate_on_the_los() -> None:
    world = World(load_field("arena"))
    me = world.add_robot("blue", (1.0, 1.0, math.pi / 2), speed=8.0)
    target = PointTarget(1.0, 10.0, 2.0, 0.0)
    obs = world.observe(me, target=target)
    ctrl = PurePursuit(gain=30.0, speed=8.0)
    ctrl.reset(obs)
    command = ctrl.act(obs)
    los = line_of_sight((1.0, 1.0), (0.0, 8.0), (1.0, 10.0), (2.0, 0.0))
    assert los.rate == pytest.approx(-2.0 / 9.0)  # λ' = −v_b / r0 at the start
    assert command.omega == pytest.approx(los.rate, abs=1e-9)
    assert command.v == 8.0
    assert ctrl.last_telemetry["saturated"] is False


def test_pursuit_saturates_and_chases_the_ball_without_a_target() -> None:
    world = World(load_field("arena"))
    me = world.add_robot("blue", (0.0, 0.0, 0.0), speed=2.0)
    world.place_ball((0.0, 3.0))  # 90° to the left
    obs = world.observe(me)
    ctrl = PurePursuit(gain=100.0)
    command = ctrl.act(obs)
    spec = obs.robot_spec
    assert command.v == spec.max_speed  # speed=None: the robot's limit, 10 m/s
    # At 10 m/s the wheels' grip, not the 40 rad/s limit, bounds the turn:
    # |v·ω| <= 0.9·μ·g (fields/README.md), 0.9 · 40 · 9.81 / 10 = 35.316 rad/s.
    assert command.omega == pytest.approx(0.9 * spec.wheel_grip * 9.81 / 10.0)
    assert command.omega < spec.max_turn_rate
    assert ctrl.last_telemetry["saturated"] is True
    assert ctrl.last_telemetry["los"] == pytest.approx(math.pi / 2)


def test_saturation_counts_the_worlds_grip_limit() -> None:
    # VSS robot at 1.5 m/s: the grip allows 5.9 rad/s of its 20; a hard turn is clamped.
    d = build_drill(drill(field="vss", robot={"pose": [-0.5, -0.4, 0.0], "speed": 1.5},
                          target={"kind": "scripted", "motion": "line",
                                  "position": [-0.5, 0.2], "speed": 0.0},
                          duration=2.0, capture_radius=0.01))
    result = run_drill(d)
    spec = d.robot
    grip_limit = 0.9 * spec.drive_force / spec.mass / 1.5
    assert grip_limit < spec.max_turn_rate
    assert result.peak_omega == pytest.approx(grip_limit, rel=1e-9)
    assert result.saturated_time > 0.1
    assert result.success


def test_physics_rate_does_not_change_the_pursuit() -> None:
    # λ' uses the robot's velocity along its heading, not the body's chord velocity
    # (which leads θ by ω·dt/2 of the physics step): the run hardly depends on it.
    times = [run_drill(build_drill(drill(physics_rate=rate))).intercept_time
             for rate in (240, 960)]
    assert times[0] == pytest.approx(times[1], abs=1e-5)


def test_pursuit_respects_a_lower_turn_limit() -> None:
    # Pure pursuit's λ' grows without bound as r → 0 (here v_r/v_b = 4), so a robot
    # held to 3 rad/s cannot close to 1 cm; a 10 cm capture radius is reachable.
    d = build_drill(drill(robot={"pose": [1.0, 1.0, 0.0], "speed": 8.0,
                                 "max_turn_rate": 3.0}, capture_radius=0.1))
    result = run_drill(d)
    assert max(abs(w) for w in result.trace.omega) <= 3.0 + 1e-12
    assert result.saturated_time > 0.2  # 90° off the LOS: it turns at its limit first
    assert result.success


@pytest.mark.parametrize("offset", [math.pi / 2, -math.pi / 2, math.pi])
def test_heading_regulation_captures(offset: float) -> None:
    lam0 = math.pi / 2
    d = build_drill(drill(robot={"pose": [1.0, 1.0, lam0 + offset], "speed": 8.0},
                          controller="heading_regulation", controller_params={"turn_rate": 8.0}))
    result = run_drill(d)
    assert result.success
    end = result.heading_regulation_end
    assert end is not None and 0 < end < result.intercept_time  # type: ignore[operator]
    # During the arc ω is constant and turns the shorter way (180°: clockwise).
    arc = [w for t, w, m in zip(result.trace.time, result.trace.omega, result.trace.mode,
                                strict=True) if m == "regulate"]
    sign = 1.0 if wrap_angle(-offset) > 0 else -1.0
    assert all(w == pytest.approx(sign * 8.0) for w in arc[:-1])
    # At the switch the heading is on the line of sight.
    k = next(i for i, t in enumerate(result.trace.time) if t >= end - 1e-9)
    x, y, theta = result.trace.robot[k]
    tx, ty = result.trace.target[k]
    assert abs(wrap_angle(math.atan2(ty - y, tx - x) - theta)) < 0.02


def _fit_circle(points: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle through points: (cx, cy, r)."""
    x, y = points[:, 0], points[:, 1]
    a = np.column_stack([2 * x, 2 * y, np.ones_like(x)])
    cx, cy, c = np.linalg.lstsq(a, x * x + y * y, rcond=None)[0]
    return float(cx), float(cy), float(math.sqrt(c + cx * cx + cy * cy))


@pytest.mark.parametrize("speed, turn_rate", [(8.0, 8.0), (4.0, 2.0), (2.0, 10.0)])
def test_heading_regulation_arc_radius_is_v_over_omega(speed: float, turn_rate: float) -> None:
    d = build_drill(drill(robot={"pose": [1.0, 1.0, -math.pi / 2], "speed": speed},
                          target={"kind": "scripted", "motion": "line",
                                  "position": [1.0, 10.0], "speed": 0.5, "heading": 0.0},
                          duration=6.0, controller="heading_regulation",
                          controller_params={"turn_rate": turn_rate}))
    result = run_drill(d)
    arc = np.array([p[:2] for p, m in zip(result.trace.robot, result.trace.mode, strict=True)
                    if m == "regulate"][:-1])
    assert len(arc) > 20
    _, _, radius = _fit_circle(arc)
    assert radius == pytest.approx(speed / turn_rate, rel=2e-3)


def test_registry_names() -> None:
    for name in ("pure_pursuit", "heading_regulation", "pursuit_avoid"):
        assert make_controller(name).name == name

"""Imperfect sensing: the noise's statistics, the latency's exact shift, dropped frames,
determinism under the seed, and an exact world underneath."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from soccer_sim import World, load_field
from soccer_sim.sim.observation import MatchInfo, Observation, PointTarget
from soccer_sim.sim.sensing import SensingSpec, Sensor


@pytest.fixture(scope="module")
def truth() -> Observation:
    world = World(load_field("vss"))
    me = world.add_robot("blue", (-0.3, 0.1, 0.4))
    world.add_robot("yellow", (0.3, -0.2, 2.0))
    world.place_ball((0.1, 0.05), (0.5, -0.25))
    return world.observe(me, target=PointTarget(0.2, 0.2, 1.0, 0.0))


def test_noise_has_the_asked_for_spread_and_no_bias(truth: Observation) -> None:
    spec = SensingSpec(position_noise=0.01, heading_noise=0.05, velocity_noise=0.2)
    sensor = Sensor(spec, seed=4, robot_id=truth.me.id)
    seen = [sensor.sense(truth) for _ in range(10_000)]
    samples = {
        "x": [s.me.x - truth.me.x for s in seen],
        "other y": [s.robots[1].y - truth.robots[1].y for s in seen],
        "ball x": [s.ball.x - truth.ball.x for s in seen],
        "target y": [s.target.y - truth.target.y for s in seen],  # type: ignore[union-attr]
        "theta": [s.me.theta - truth.me.theta for s in seen],
        "ball vx": [s.ball.vx - truth.ball.vx for s in seen],
    }
    sigma = {"x": 0.01, "other y": 0.01, "ball x": 0.01, "target y": 0.01, "theta": 0.05,
             "ball vx": 0.2}
    for name, values in samples.items():
        a = np.array(values)
        # the mean within 4 standard errors; σ within 4 % (its standard error is 0.7 %)
        assert abs(a.mean()) < 4 * sigma[name] / math.sqrt(a.size), name
        assert a.std() == pytest.approx(sigma[name], rel=0.04), name
    # me is the same noisy robot as robots[me.id]; the spin is not noised
    assert all(s.me == s.robots[truth.me.id] for s in seen[:100])
    assert all(s.me.omega == truth.me.omega for s in seen[:100])


def test_latency_shifts_by_exactly_k_ticks(truth: Observation) -> None:
    sensor = Sensor(SensingSpec(latency_ticks=3), seed=0, robot_id=0)
    times = [sensor.sense(truth._replace(time=float(k))).time for k in range(10)]
    assert times == [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


def test_referee_signals_are_never_late(truth: Observation) -> None:
    sensor = Sensor(SensingSpec(latency_ticks=5, drop_probability=0.5), seed=1, robot_id=0)
    for k in range(20):
        info = MatchInfo("blue", 0, (0,), "right", "left", (k, 0), "play", None, 60.0)
        seen = sensor.sense(truth._replace(time=float(k), match=info))
        assert seen.match == info


def test_a_dropped_frame_repeats_the_last_one(truth: Observation) -> None:
    p = 0.3
    sensor = Sensor(SensingSpec(drop_probability=p), seed=7, robot_id=0)
    seen = [sensor.sense(truth._replace(time=float(k))).time for k in range(10_000)]
    repeats = sum(1 for a, b in itertools.pairwise(seen) if a == b)
    # a repeat is a drop; the rate within 4 standard errors of p
    assert abs(repeats / 9_999 - p) < 4 * math.sqrt(p * (1 - p) / 9_999)
    assert all(b >= a for a, b in itertools.pairwise(seen))  # never from the future


def test_same_seed_same_noise_and_robots_differ(truth: Observation) -> None:
    spec = SensingSpec(position_noise=0.02, drop_probability=0.1, latency_ticks=2)
    def run(seed: int, robot: int) -> list[float]:
        sensor = Sensor(spec, seed=seed, robot_id=robot)
        return [sensor.sense(truth._replace(time=float(k))).ball.x for k in range(50)]
    assert run(3, 0) == run(3, 0)
    assert run(3, 0) != run(3, 1) and run(3, 0) != run(4, 0)


def test_perfect_sensing_is_the_truth_itself(truth: Observation) -> None:
    sensor = Sensor(SensingSpec(), seed=0, robot_id=0)
    assert sensor.sense(truth) is truth

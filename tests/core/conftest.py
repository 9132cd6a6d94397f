"""Shared probes for the core tests."""

from __future__ import annotations

import math
from collections.abc import Callable

import pytest

from soccer_sim import World

SlipProbe = Callable[[World, int], Callable[[], float]]


def _install_slip_probe(world: World, robot_id: int) -> Callable[[], float]:
    """Wrap ``world.space.step`` to measure one robot's sideways speed per physics step:
    its displacement across the mean heading of the step, over dt. Returns a function
    giving the worst seen so far (m/s)."""
    body = world._robots[robot_id].body
    inner = world.space.step
    worst = [0.0]

    def step(dt: float) -> None:
        x0, y0, t0 = body.position.x, body.position.y, body.angle
        inner(dt)
        mid = 0.5 * (t0 + body.angle)
        dx, dy = body.position.x - x0, body.position.y - y0
        worst[0] = max(worst[0], abs(-dx * math.sin(mid) + dy * math.cos(mid)) / dt)

    world.space.step = step  # type: ignore[method-assign]
    return lambda: worst[0]


@pytest.fixture
def slip_probe() -> SlipProbe:
    """``slip_probe(world, robot_id)`` installs the probe; call its result for the worst."""
    return _install_slip_probe

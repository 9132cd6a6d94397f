"""Same seed and config → the same run, bit for bit, in this process and another."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from soccer_sim import Command, SimulationError, World, load_field

SCRIPT = """
import math
from soccer_sim import Command, World, load_field

def run(seed):
    world = World(load_field("vss"), seed=seed)
    ids = [world.add_robot("blue" if i < 3 else "yellow",
                           (-0.5 + 0.2 * i, 0.3 * math.sin(i), 0.7 * i)) for i in range(6)]
    world.place_ball((0.05, 0.02), tuple(world.rng.uniform(-3, 3, size=2)))
    for k in range(300):
        noise = world.rng.normal(size=(6, 2))
        world.step({i: Command(1.2 * math.tanh(noise[i, 0]), 8 * math.tanh(noise[i, 1]))
                    for i in ids})
    return world.state_hash()
"""


def _hash_here(seed: int) -> str:
    namespace: dict[str, object] = {}
    exec(SCRIPT, namespace)
    return namespace["run"](seed)  # type: ignore[operator,no-any-return]


def test_same_seed_same_hash_and_different_seed_differs() -> None:
    assert _hash_here(3) == _hash_here(3)
    assert _hash_here(3) != _hash_here(4)


def test_same_hash_in_a_fresh_process() -> None:
    code = SCRIPT + "\nprint(run(3))\n"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == _hash_here(3)


def test_nan_command_is_rejected_with_robot_and_time() -> None:
    world = World(load_field("vss"))
    me = world.add_robot("blue", (0.0, 0.0, 0.0))
    world.step()
    with pytest.raises(SimulationError, match=r"robot 0: non-finite command.*t=0\.0166"):
        world.step({me: Command(math.nan, 0.0)})


def test_non_finite_state_names_the_body_and_time() -> None:
    world = World(load_field("vss"))
    world.add_robot("blue", (0.0, 0.3, 0.0))
    world.step()
    world.ball_body.velocity = (math.inf, 0.0)  # as a broken extension might
    world.sync()
    with pytest.raises(SimulationError, match=r"the ball at t=0\.03"):
        world.step()


def test_bad_ids_kicks_and_poses_are_clear_errors() -> None:
    world = World(load_field("ssl"))
    me = world.add_robot("blue", (0.0, 0.0, 0.0))
    with pytest.raises(SimulationError, match="no robot with id -1"):
        world.step({-1: Command(1.0, 0.0)})
    with pytest.raises(SimulationError, match="no robot with id 5"):
        world.set_command(5, Command())
    with pytest.raises(SimulationError, match="kick speed"):
        world.kick(me, -3.0)
    with pytest.raises(SimulationError, match="negative kick"):
        world.set_command(me, Command(0.0, 0.0, kick=-1.0))
    with pytest.raises(SimulationError, match="must be finite"):
        world.place_robot(me, (math.nan, 0.0, 0.0))


def test_direct_changes_are_kept_after_sync() -> None:
    world = World(load_field("vss"))
    world.ball_body.velocity = (1.0, 0.0)
    world.sync()
    world.step()
    assert world.ball_state().vx > 0.9

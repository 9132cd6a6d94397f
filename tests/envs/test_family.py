"""Drill families: draws follow the generator, pass the drill loader, load from YAML."""

from __future__ import annotations

import numpy as np
import pytest

import soccer_sim.envs as envs
from soccer_sim.envs.family import DrillFamily, load_family, sample_drill
from soccer_sim.errors import ConfigError

FAMILIES = [DrillFamily(), DrillFamily(target="scripted", field="arena", distance=(2.0, 8.0),
                                       target_speed=(0.5, 2.0), robot_speed=(1.0, 3.0))]


@pytest.mark.parametrize("family", FAMILIES, ids=["ball", "scripted"])
def test_fast_draws_equal_the_fully_checked_draws(family: DrillFamily) -> None:
    field = sample_drill(family, np.random.default_rng(0)).field
    for seed in range(25):
        checked = sample_drill(family, np.random.default_rng(seed))  # through build_drill
        fast = sample_drill(family, np.random.default_rng(seed), field=field)
        assert fast.spec == checked.spec and fast.field == checked.field
        assert fast.robot == checked.robot
        lo, hi = family.distance
        x, y, _ = fast.spec.robot.pose
        tx, ty = fast.spec.target.position
        assert lo - 1e-9 <= np.hypot(tx - x, ty - y) <= hi + 1e-9


def test_family_from_yaml_and_its_errors(tmp_path) -> None:
    path = tmp_path / "chase.yaml"
    path.write_text("target: scripted\nfield: arena\ndistance: [1.0, 4.0]\nmotions: [circle]\n")
    env = envs.InterceptEnv(family=str(path))
    env.reset(seed=0)
    assert env.drill.spec.target.motion == "circle"
    assert load_family(path).distance == (1.0, 4.0)
    path.write_text("target: scripted\nmotions: [zigzag]\n")
    with pytest.raises(ConfigError) as caught:
        envs.InterceptEnv(family=str(path))
    assert str(caught.value).startswith(f"{path}:2:") and "motions" in str(caught.value)
    with pytest.raises(ConfigError, match=r"^physics_rate: must be a whole multiple"):
        envs.InterceptEnv(family={"control_rate": 70.0})

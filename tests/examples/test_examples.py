"""Every script in examples/ runs, as a user would run it, and prints what it says."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def run(name: str, *argv: str) -> str:
    done = subprocess.run([sys.executable, str(EXAMPLES / name), *argv], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    return done.stdout


def test_examples_folder_is_covered() -> None:
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == [
        "chaser_match.py", "drill_from_python.py", "rl_rollout.py", "team_match.py",
        "train_ppo.py"]


def test_own_controller_in_a_match() -> None:
    out = run("chaser_match.py", "--duration", "4")
    assert "Chaser (robot controller) on vss" in out and ": OK" in out
    assert "blue (chaser[gain=8])" in out and "yellow (default_ai)" in out


def test_team_controller_in_a_match() -> None:
    out = run("team_match.py", "--duration", "4")
    assert out.startswith("blue (ChaseAndCover) ") and "yellow (default_ai)" in out


def test_drill_from_python() -> None:
    out = run("drill_from_python.py")
    for needle in ("pure_pursuit ", "pure_pursuit[gain=3]",
                   "my_drill [pure_pursuit[gain=8]]: success=True"):
        assert needle in out


def test_rl_rollout() -> None:
    out = run("rl_rollout.py", "--steps", "200")
    assert "Match-v0, random blue robot 0: 200 steps" in out and "PettingZoo 2 v 2" in out
    # these 20 seeded drills of the default family (drawn by soccer_sim.drill.families since
    # the two family specs became one: the same distribution, other draws)
    assert "Intercept-v0 (steering policy): captured 90% of 20 drills" in out
    assert "drill ball_bounce [steer_policy]: success=True" in out


def test_train_ppo_when_stable_baselines3_is_installed() -> None:
    import importlib.util

    import pytest

    if importlib.util.find_spec("stable_baselines3") is None:
        pytest.skip("stable-baselines3 is not installed (it is no extra: it brings torch)")
    out = run("train_ppo.py", "--timesteps", "1024", "--episodes", "2")
    assert "PPO on Intercept-v0, 1024 steps: capture rate" in out
    assert "drill ball_bounce [ppo_intercept]: success=" in out
    assert "blue (default_ai + policy:0)" in out

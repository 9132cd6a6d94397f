"""Rewards term by term, episode ends, and bad options as one-line ConfigErrors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import soccer_sim.envs as envs
from soccer_sim.errors import ConfigError


def _score_into_right_goal(env: envs.MatchEnv) -> None:
    """Put the ball just in front of the right goal, rolling in (blue scores)."""
    world = env.match.world
    x1 = world.field.bounds[2]
    world.place_ball((x1 - 0.05, world.field.center[1]), velocity=(1.5, 0.0))


def test_goal_pays_plus_ten_to_the_scorer_and_events_are_in_info() -> None:
    env = envs.MatchEnv(shaping=False, opponent="idle", teammates="idle")
    env.reset(seed=0)
    _score_into_right_goal(env)
    for _ in range(30):
        _, reward, terminated, _, info = env.step(np.zeros(2))
        if info["reward_components"]["goal"]:
            break
    assert reward == 10.0 and info["reward_components"] == {
        "goal": 10.0, "ball_progress": 0.0, "approach": 0.0, "energy": 0.0}
    kinds = [e["kind"] for e in info["events"]]
    assert kinds[:2] == ["goal", "kickoff"] and info["score"] == {"blue": 1, "yellow": 0}
    assert not terminated  # the match goes on unless end_on_goal
    yellow = envs.MatchEnv(team="yellow", shaping=False, opponent="idle", teammates="idle",
                           end_on_goal=True)
    yellow.reset(seed=0)
    _score_into_right_goal(yellow)
    for _ in range(30):
        _, reward, terminated, _, info = yellow.step(np.zeros(2))
        if terminated:
            break
    assert reward == -10.0 and terminated


def test_shaping_terms_sum_to_the_reward_and_can_be_switched_off() -> None:
    env = envs.MatchEnv(shaping={"energy": 0.5})
    env.reset(seed=1)
    env.action_space.seed(1)
    seen = {"ball_progress": False, "approach": False}
    for _ in range(300):
        action = env.action_space.sample()
        _, reward, _, _, info = env.step(action)
        c = info["reward_components"]
        assert math.isclose(reward, sum(c.values()))
        assert math.isclose(c["energy"], -0.5 * float(action[0] ** 2 + action[1] ** 2),
                            rel_tol=1e-6)
        for k in seen:
            seen[k] = seen[k] or c[k] != 0.0
    assert all(seen.values())
    off = envs.MatchEnv(shaping={"approach": 0.0, "ball_progress": 0.0, "energy": 0.0})
    off.reset(seed=1)
    for _ in range(100):
        _, reward, _, _, info = off.step(off.action_space.sample())
        assert info["reward_components"]["approach"] == 0.0 and reward == \
            info["reward_components"]["goal"]


def test_approach_is_a_potential_difference() -> None:
    env = envs.MatchEnv(shaping={"ball_progress": 0.0, "energy": 0.0}, opponent="idle",
                        teammates="idle")
    env.reset(seed=2)

    def distance() -> float:
        s = env.match.world.state()
        return math.hypot(*(s.robots[0, :2] - s.ball[:2]))

    start, total = distance(), 0.0
    for _ in range(60):
        total += env.step(np.array([0.3, 0.2]))[1]
    assert math.isclose(total, 0.2 * (start - distance()) / 1.5, rel_tol=1e-9, abs_tol=1e-12)


def test_match_ends_terminated_when_the_clock_runs_out() -> None:
    env = envs.MatchEnv(duration=0.5, action_repeat=3)
    env.reset(seed=0)
    steps = 0
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        steps += 1
        if terminated:
            break
    assert steps == 10 and not truncated and info["phase"] == "end"


def test_intercept_capture_terminates_and_time_limit_truncates() -> None:
    env = envs.InterceptEnv(drill="paper_line")
    obs, _ = env.reset(seed=0)
    total = 0.0
    for _ in range(2000):
        turn = float(np.clip(8 * np.arctan2(obs[1], obs[0]), -1, 1))  # steer at the target
        obs, reward, terminated, truncated, info = env.step(np.array([0.8, turn]))
        total += reward
        if terminated or truncated:
            break
    assert terminated and not truncated and info["captured"]
    assert info["reward_components"]["capture"] == 10.0
    assert info["distance"] <= 0.01 + 1e-9  # paper_line's capture radius
    # the progress terms add up to the whole start distance closed
    start = 9.0  # m, paper_line's robot-target distance at t = 0
    assert math.isclose(total, (start - info["distance"]) / start + 10.0 - info["time"],
                        rel_tol=1e-9)
    idle = envs.InterceptEnv(drill="paper_line", action_repeat=4)
    idle.reset(seed=0)
    steps = 0
    while True:
        _, _, terminated, truncated, info = idle.step(np.array([0.0, 0.0]))
        steps += 1
        if terminated or truncated:
            break
    assert truncated and not terminated and steps == 3 * 240 // 4
    assert math.isclose(info["time"], 3.0)


@pytest.mark.parametrize(("options", "key"), [
    ({"team_size": 12}, "team_size"),
    ({"shaping": {"speed": 1.0}}, "shaping.speed"),
    ({"opponent": "no_such_law"}, "opponent"),
    ({"teammates": "default_ai[gain=-1]"}, "teammates"),
    ({"robot": 3}, "robot"),
    ({"learn": "all"}, "learn"),
    ({"match": {"stuck_time": -1}}, "match.stuck_time"),
    ({"match": {"seed": 3}}, "match.seed"),
    ({"action_repeat": 0}, "action_repeat"),
    ({"colour": "red"}, "colour"),
])
def test_bad_match_options_are_config_errors_naming_the_key(options: dict, key: str) -> None:
    with pytest.raises(ConfigError) as caught:
        envs.MatchEnv(**options)
    assert caught.value.key_path == key
    assert "\n" not in str(caught.value)


def test_bad_intercept_and_parallel_options() -> None:
    with pytest.raises(ConfigError, match="distance"):
        envs.InterceptEnv(family={"distance": [2.0, 1.0]})
    with pytest.raises(ConfigError, match=r"reward\.speed"):
        envs.InterceptEnv(reward={"speed": 1.0})
    with pytest.raises(ConfigError, match="unknown agent 'green_0'"):
        envs.match_parallel_env(agents=["green_0"])
    # said as what it is (it was "unknown agent '(duplicate or none)'")
    with pytest.raises(ConfigError, match=r"^agents: agent 'blue_1' is listed twice \(agents"):
        envs.match_parallel_env(agents=["blue_1", "yellow_0", "blue_1"])
    with pytest.raises(ConfigError, match=r"^agents: no agent given \(agents are blue_0, "):
        envs.match_parallel_env(agents=[])
    with pytest.raises(ConfigError, match="unknown drill name"):
        envs.InterceptEnv(drill="no_such_drill")


def test_opponent_as_a_class_or_team_instance_and_not_a_robot_instance() -> None:
    from soccer_sim.controllers.simple import Constant

    class Forward(Constant):
        def __init__(self) -> None:
            super().__init__(v=0.3, omega=0.0)

    env = envs.MatchEnv(opponent=Forward, duration=1.0)  # a class: one instance per robot
    env.reset(seed=0)
    env.step(np.zeros(2))
    assert all(env.match.commands[i].v == 0.3 for i in env.match.teams["yellow"])
    assert env.match.result().controllers["yellow"] == "constant"  # its name attribute
    with pytest.raises(ConfigError) as caught:
        envs.MatchEnv(opponent=Forward())
    assert caught.value.key_path == "opponent" and "class" in caught.value.message


def test_act_timeout_benches_an_opponent_that_hangs(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    # without a budget the env's own opponents ran bare: one looping for ever hung
    # env.step for good; act_timeout (off by default, it costs two timer calls an act)
    # bounds them as a match's --act-timeout does
    (tmp_path / "loops.py").write_text(
        "class Loops:\n    def reset(self, observation, *, seed=0):\n        pass\n\n"
        "    def act(self, observation):\n        while True:\n            pass\n")
    monkeypatch.chdir(tmp_path)
    env = envs.MatchEnv(team_size=1, opponent="loops.py:Loops", act_timeout=0.05)
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.zeros(2, dtype=np.float32))
    errors = [e for e in info["events"] if e["kind"] == "controller_error"]
    assert len(errors) == 1 and errors[0]["robot"] == 1, info["events"]
    assert "BudgetExceeded: act " in errors[0]["detail"] and "50 ms" in errors[0]["detail"]
    with pytest.raises(ConfigError, match="act_timeout"):
        envs.MatchEnv(act_timeout=0)

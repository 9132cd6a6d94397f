"""Gymnasium's and PettingZoo's own checkers on every environment, render checks included."""

from __future__ import annotations

import warnings

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test

import soccer_sim.envs as envs

MATCH_VARIANTS = [
    {},
    {"learn": "team"},
    {"team": "yellow", "robot": 1, "action_repeat": 4, "start": "random"},
    {"field": "ssl", "team_size": 2},  # robots with kickers: a third action component
    {"team_size": 5, "learn": "team"},  # VSS 5 v 5 is one argument
]
INTERCEPT_VARIANTS = [
    {},
    {"drill": "paper_line"},
    {"drill": "paper_obstacles"},
    {"family": {"target": "scripted", "field": "arena", "distance": [2.0, 8.0]}},
    # obstacles drawn per episode, a robot anywhere, a ball family's kick_speed
    {"family": {"target": "ball", "field": "arena", "robot_start": "anywhere",
                "kick_speed": [0.5, 2.0], "obstacles": [1, 2]}},
]


def _check(env_id: str, options: dict) -> None:
    env = gym.make(env_id, render_mode="rgb_array", **options)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a checker warning is a failure here
        # skip_render_check=False: the checker re-makes the env in each render mode
        check_env(env.unwrapped, skip_render_check=False)
    env.close()


@pytest.mark.parametrize("options", MATCH_VARIANTS, ids=lambda o: ",".join(o) or "default")
def test_match_env_passes_gymnasiums_checker(options: dict) -> None:
    _check("soccer_sim/Match-v0", {"duration": 2.0, **options})


@pytest.mark.parametrize("options", INTERCEPT_VARIANTS, ids=lambda o: ",".join(o) or "default")
def test_intercept_env_passes_gymnasiums_checker(options: dict) -> None:
    _check("soccer_sim/Intercept-v0", options)


def test_kicker_field_has_a_kick_component() -> None:
    env = envs.MatchEnv(field="ssl", team_size=2)
    assert env.action_space.shape == (3,)
    assert envs.MatchEnv().action_space.shape == (2,)  # VSS robots have no kicker


@pytest.mark.parametrize("agents", [None, ["blue_1", "yellow_0"]], ids=["all", "subset"])
def test_parallel_env_passes_pettingzoos_api_test(agents: list[str] | None) -> None:
    env = envs.match_parallel_env(team_size=2, duration=3.0, agents=agents)
    parallel_api_test(env, num_cycles=200)
    assert env.possible_agents == (agents or ["blue_0", "blue_1", "yellow_0", "yellow_1"])


def test_parallel_env_passes_pettingzoos_seed_test() -> None:
    parallel_seed_test(lambda: envs.match_parallel_env(team_size=2, duration=3.0))


def test_aec_env_from_pettingzoos_converter_passes_its_api_test() -> None:
    api_test(envs.match_aec_env(team_size=2, duration=2.0), num_cycles=100)


def test_spaces_are_cached_per_agent() -> None:
    env = envs.match_parallel_env(team_size=3)
    for agent in env.possible_agents:
        assert env.observation_space(agent) is env.observation_space(agent)
        assert env.action_space(agent) is env.action_space(agent)
        assert env.observation_space(agent).shape == (54,)


def test_eleven_a_side_is_one_argument() -> None:
    env = envs.match_parallel_env(field="ssl", team_size=11)
    observations, _ = env.reset(seed=0)
    assert len(env.agents) == 22 and observations["yellow_10"].shape == (24 + 6 * 21,)
    for _ in range(10):
        observations, *_ = env.step({a: env.action_space(a).sample() for a in env.agents})
    assert env.match.world.field.name == "ssl" and len(env.match.world.robot_ids) == 22

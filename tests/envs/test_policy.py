"""A policy as a controller: the same numbers as in the env, in matches and drills."""

from __future__ import annotations

import numpy as np

import soccer_sim.envs as envs
from soccer_sim.control import REGISTRY
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import load_drill
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.testing import check_controller


def test_policy_controller_sees_exactly_the_env_observation() -> None:
    env = envs.MatchEnv(robot=2, start="random")
    obs, _ = env.reset(seed=3)
    env.action_space.seed(3)
    for _ in range(40):
        seen = env.match.observations()[2]  # what robot 2's controller would get
        policy = envs.PolicyController(lambda o: np.zeros(2))
        policy.reset(seen)
        assert np.array_equal(policy.observe(seen), obs)
        obs, *_ = env.step(env.action_space.sample())


def test_team_policy_sees_exactly_the_team_env_observation() -> None:
    env = envs.MatchEnv(learn="team", team="yellow")
    obs, _ = env.reset(seed=2)
    for _ in range(20):
        every = env.match.observations()
        team = [every[i] for i in env.match.teams["yellow"]]
        policy = envs.PolicyTeamController(lambda o: np.zeros((3, 2)))
        policy.reset(team)
        assert np.array_equal(policy.observe(team), obs)
        obs, *_ = env.step(np.tile([0.5, 0.1], (3, 1)))


def test_policy_actions_drive_the_robot_in_a_match() -> None:
    calls: list[np.ndarray] = []

    def policy(obs: np.ndarray) -> np.ndarray:
        calls.append(obs)
        return np.array([0.4, -0.5], np.float32)

    match = Match(MatchSpec(duration=1.0, seed=1),
                  controllers={0: envs.PolicyController(policy)})
    match.step()
    limits = match.world.robot_spec(0)
    command = match.commands[0]
    assert np.isclose(command.v, np.float32(0.4) * limits.max_speed)
    assert np.isclose(command.omega, np.float32(-0.5) * limits.max_turn_rate)
    result = match.run()
    assert len(calls) == 60 and result.controllers["blue"] == "default_ai + policy:0"


def test_policy_controller_by_name_in_a_drill_and_conformance() -> None:
    class Steer(envs.PolicyController):
        """Full speed, turning toward the target (obs[0:2]: its place in my frame)."""

        def __init__(self) -> None:
            super().__init__(lambda o: np.array([1.0, np.clip(3 * np.arctan2(o[1], o[0]),
                                                               -1, 1)]))

    REGISTRY["steer_policy"] = Steer
    try:
        result = run_drill(load_drill("ball_bounce"), controller="steer_policy")
        assert result.controller == "steer_policy" and result.controller_error is None
        assert result.success
        check_controller(Steer)
        check_controller(lambda: envs.PolicyTeamController(lambda o: np.zeros((len(o), 2))))
    finally:
        del REGISTRY["steer_policy"]


def test_self_play_opponent_is_a_team_policy() -> None:
    opponent = envs.PolicyTeamController(lambda o: np.tile([1.0, 0.0], (len(o), 1)))
    env = envs.MatchEnv(opponent=opponent, duration=1.0)
    env.reset(seed=0)
    env.step(np.zeros(2))
    yellow = env.match.teams["yellow"]
    assert all(env.match.commands[i].v == env.match.world.robot_spec(i).max_speed
               for i in yellow)


def test_policy_subclass_by_file_name_plays_a_match_from_its_spec(tmp_path) -> None:
    """How a trained policy enters a tournament: a file that loads it, named in a spec."""
    bot = tmp_path / "my_policy.py"
    bot.write_text(
        "import numpy as np\n"
        "from soccer_sim.envs import PolicyController\n\n"
        "class Forward(PolicyController):\n"
        "    def __init__(self, speed: float = 0.5):\n"
        "        super().__init__(lambda obs: np.array([speed, 0.0]))\n")
    spec = MatchSpec(blue=f"{bot}:Forward[speed=0.25]", duration=1.0, seed=2)
    match = Match(spec)
    match.step()
    blue = match.teams["blue"]
    assert all(match.commands[i].v == 0.25 * match.world.robot_spec(i).max_speed
               for i in blue)
    result = match.run()
    assert result.controllers["blue"] == f"{bot}:Forward[speed=0.25]"
    assert not [e for e in result.events if e.kind == "controller_error"]

"""The observation's numbers mean what docs/envs.md says, checked on placed scenes."""

from __future__ import annotations

import math

import numpy as np
import pytest

import soccer_sim.envs as envs
from soccer_sim.envs.observations import PHASES, field_scales


def placed(env: envs.MatchEnv, poses: dict[int, tuple[float, float, float]],
           ball: tuple[float, float], ball_velocity=(0.0, 0.0)) -> np.ndarray:
    """The env's observation after putting robots and ball where a test wants them."""
    world = env.match.world
    for robot_id, pose in poses.items():
        world.place_robot(robot_id, pose)
    world.place_ball(ball, ball_velocity)
    env.session._read()
    return env._obs()


def test_ball_ahead_and_to_the_left_in_the_robot_frame() -> None:
    env = envs.MatchEnv(opponent="idle", teammates="idle")
    env.reset(seed=0)
    field = env.match.world.field
    d, hl, hw, _, vball = field_scales(field, field.robot)
    # robot 0 at (-0.3, 0.1) facing +y; the ball 0.2 m ahead of it, rolling to its right
    obs = placed(env, {0: (-0.3, 0.1, math.pi / 2)}, (-0.3, 0.3), (0.5, 0.0))
    assert obs[6] == pytest.approx(0.2 / d, abs=1e-6)  # ahead
    assert obs[7] == pytest.approx(0.0, abs=1e-6)
    assert obs[8] == pytest.approx(0.0, abs=1e-6)  # rolling along the robot's -y (its right)
    assert obs[9] == pytest.approx(-0.5 / vball, abs=1e-6)
    assert obs[0] == pytest.approx(-0.3 / hl, abs=1e-6) and obs[1] == pytest.approx(0.1 / hw)
    assert obs[2] == pytest.approx(0.0, abs=1e-6) and obs[3] == pytest.approx(1.0)
    # the attacked goal (x = +0.75) is to the robot's right, the own goal to its left
    assert obs[11] == pytest.approx(-(0.75 + 0.3) / d, abs=1e-6)
    assert obs[13] == pytest.approx((0.75 - 0.3) / d, abs=1e-6)
    # now the ball to its left
    obs = placed(env, {0: (-0.3, 0.1, math.pi / 2)}, (-0.5, 0.1))
    assert obs[6] == pytest.approx(0.0, abs=1e-6) and obs[7] == pytest.approx(0.2 / d)


def test_yellow_sees_the_same_numbers_in_the_mirrored_scene() -> None:
    blue = envs.MatchEnv(opponent="idle", teammates="idle")
    yellow = envs.MatchEnv(team="yellow", opponent="idle", teammates="idle")
    blue.reset(seed=0)
    yellow.reset(seed=0)
    ob = placed(blue, {0: (-0.4, 0.2, 0.3), 3: (0.1, -0.3, 2.0)}, (0.05, 0.1), (0.3, -0.2))
    # the scene turned by 180 degrees about the centre, teams swapped (robot 3 <-> 0)
    oy = placed(yellow, {3: (0.4, -0.2, 0.3 + math.pi), 0: (-0.1, 0.3, 2.0 + math.pi)},
                (-0.05, -0.1), (-0.3, 0.2))
    # itself, the ball and the goals, and the phase, clock and score agree (the kickoff
    # flag does not: blue kicks off in both, which is "we" for one and "they" for the other)
    assert np.allclose(ob[:14], oy[:14], atol=1e-6)
    assert np.allclose(ob[-7:-3], oy[-7:-3]) and np.allclose(ob[-2:], oy[-2:])
    assert ob[-3] == -oy[-3] != 0
    first_opponent = 14 + 6 * 2  # after the two team-mates
    assert np.allclose(ob[first_opponent:first_opponent + 6],
                       oy[first_opponent:first_opponent + 6], atol=1e-6)


def test_game_block_phase_kickoff_time_and_score() -> None:
    env = envs.MatchEnv(duration=10.0)
    obs, _ = env.reset(seed=0)
    n = len(PHASES)
    game = obs[-(n + 3):]
    assert list(game[:n]) == [1.0 if p == "kickoff" else 0.0 for p in PHASES]
    kicker = env.match.referee.last_restart.team
    assert game[n] == (1.0 if kicker == "blue" else -1.0)
    assert game[n + 1] == 1.0 and game[n + 2] == 0.0
    env.match.referee.score["blue"] = 2  # as if blue had scored twice
    for _ in range(60):
        obs, *_ = env.step(np.zeros(2))
    assert obs[-2] == pytest.approx(0.9, abs=1e-6)  # 1 s of 10 played
    assert obs[-1] == pytest.approx(2 / 5)


def test_every_observation_component_is_inside_its_box() -> None:
    env = envs.MatchEnv(opponent="idle", teammates="idle")
    env.reset(seed=0)
    obs = placed(env, {0: (0.74, 0.6, 0.0)}, (-0.7, -0.6), (6.0, 0.0))
    assert obs.dtype == np.float32 and (np.abs(obs) <= 1.0).all()

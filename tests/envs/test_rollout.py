"""Long random rollouts stay finite, bounded and on the field."""

from __future__ import annotations

import numpy as np

import soccer_sim.envs as envs

STEPS = 10_000


def _inside(field, x: float, y: float, margin: float) -> bool:
    """On the field or in a goal (the goals are behind the lines), within a margin."""
    x0, y0, x1, y1 = field.bounds
    depth = field.goal.depth if field.goal is not None else 0.0
    return x0 - depth - margin <= x <= x1 + depth + margin and \
        y0 - margin <= y <= y1 + margin


def test_ten_thousand_random_match_steps_stay_finite_and_inside_the_field() -> None:
    env = envs.MatchEnv(duration=STEPS / 60 + 1.0, learn="team")  # one match, 10,000 steps
    env.action_space.seed(0)
    obs, _ = env.reset(seed=0)
    field = env.match.world.field
    slack = 0.005  # m: contacts may push a body this far into a wall
    total = 0.0
    for _ in range(STEPS):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert obs.dtype == np.float32 and np.isfinite(obs).all()
        assert (np.abs(obs) <= 1.0).all()
        assert np.isfinite(reward)
        total += reward
        state = env.match.world.state()
        assert np.isfinite(state.robots).all() and np.isfinite(state.ball).all()
        for x, y in state.robots[:, :2]:
            assert _inside(field, x, y, slack - field.robot.size / 2), (x, y, env.match.time)
        assert _inside(field, state.ball[0], state.ball[1], slack - field.ball.radius)
        assert not terminated and not truncated
    assert env.match.time > 166.0
    assert np.isfinite(total)


def test_ten_thousand_random_intercept_steps_across_episodes() -> None:
    env = envs.InterceptEnv()  # the default family: a new drill every episode
    env.action_space.seed(1)
    env.reset(seed=1)
    episodes = 0
    for _ in range(STEPS):
        obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert np.isfinite(obs).all() and (np.abs(obs) <= 1.0).all() and np.isfinite(reward)
        r = env.world.robot_state(0)
        assert _inside(env.drill.field, r.x, r.y, 0.005 - env.drill.robot.size / 2)
        if terminated or truncated:
            episodes += 1
            env.reset()
    assert episodes >= STEPS // 300  # 5 s drills at 60 Hz: at most 300 steps each

"""make_vec with async workers, and the native vector env (batched, NEXT_STEP autoreset)."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import soccer_sim.envs as envs


def test_make_vec_async_with_two_workers() -> None:
    vec = gym.make_vec("soccer_sim/Match-v0", num_envs=2, vectorization_mode="async",
                       duration=0.5)
    try:
        assert isinstance(vec, gym.vector.AsyncVectorEnv)
        obs, infos = vec.reset(seed=3)
        assert obs.shape == (2, 54)
        vec.action_space.seed(0)
        ended = False
        for _ in range(35):
            obs, rewards, terminated, _, infos = vec.step(vec.action_space.sample())
            assert obs.shape == (2, 54) and rewards.shape == (2,)
            ended = ended or bool(terminated.all())
        assert ended  # 0.5 s matches: 30 steps, then autoreset
        assert "reward_components" in infos
    finally:
        vec.close()


def test_make_vec_default_builds_the_native_vector_env() -> None:
    vec = gym.make_vec("soccer_sim/Match-v0", num_envs=3)
    assert isinstance(vec, envs.MatchVectorEnv)
    assert vec.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    assert vec.observation_space.shape == (3, 54) and vec.action_space.shape == (3, 2)
    team = gym.make_vec("soccer_sim/Match-v0", num_envs=2, learn="team")
    assert team.observation_space.shape == (2, 3, 54)
    assert team.action_space.shape == (2, 3, 2)


def test_native_vector_env_steps_exactly_like_single_envs() -> None:
    n = 3
    vec = envs.MatchVectorEnv(n, duration=1.0)
    singles = [envs.MatchEnv(duration=1.0) for _ in range(n)]
    obs, _ = vec.reset(seed=0)
    assert np.array_equal(obs, np.stack([e.reset(seed=k)[0] for k, e in enumerate(singles)]))
    rng = np.random.default_rng(1)
    for step in range(60):  # one whole 1 s episode
        actions = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        obs, rewards, terminated, truncated, _ = vec.step(actions)
        results = [e.step(actions[k]) for k, e in enumerate(singles)]
        assert np.array_equal(obs, np.stack([r[0] for r in results])), step
        assert np.array_equal(rewards, [r[1] for r in results])
        assert list(terminated) == [r[2] for r in results]
    assert terminated.all() and not truncated.any()
    # NEXT_STEP: the step after the end resets, ignores the action and pays nothing
    obs, rewards, terminated, truncated, _ = vec.step(np.ones((n, 2), np.float32))
    assert not terminated.any() and (rewards == 0).all()
    assert all(e.match.time == 0.0 for e in vec.envs)  # new matches, not yet stepped
    assert obs.shape == (n, 54)


def test_native_vector_env_truncates_at_max_episode_steps() -> None:
    vec = envs.MatchVectorEnv(2, max_episode_steps=5)
    vec.reset(seed=0)
    for _ in range(4):
        assert not vec.step(np.zeros((2, 2)))[3].any()
    assert vec.step(np.zeros((2, 2)))[3].all()

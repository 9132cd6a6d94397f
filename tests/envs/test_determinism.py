"""reset(seed) reproduces an episode exactly, in this process and in others."""

from __future__ import annotations

import hashlib
import subprocess
import sys

import numpy as np

import soccer_sim.envs as envs

SCRIPT = """
import hashlib, sys
import numpy as np
import soccer_sim.envs as envs
kind, seed = sys.argv[1], int(sys.argv[2])
env = envs.MatchEnv(start="random", duration=3.0) if kind == "match" else envs.InterceptEnv()
h = hashlib.sha256()
obs, _ = env.reset(seed=seed)
env.action_space.seed(seed)
h.update(obs.tobytes())
for _ in range(150):
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    h.update(obs.tobytes()); h.update(np.float64(reward).tobytes())
    h.update(bytes([terminated, truncated]))
    if terminated or truncated:
        break
world = env.match.world if kind == "match" else env.world
h.update(world.state_hash().encode())
print(h.hexdigest())
"""


def trajectory(kind: str, seed: int) -> str:
    done = subprocess.run([sys.executable, "-c", SCRIPT, kind, str(seed)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_same_seed_same_trajectory_across_processes() -> None:
    for kind in ("match", "intercept"):
        first, second = trajectory(kind, 11), trajectory(kind, 11)
        assert first == second and len(first) == 64
        assert trajectory(kind, 12) != first


def test_reset_seed_reproduces_starts_and_none_continues_the_generator() -> None:
    env = envs.MatchEnv(start="random")
    a, _ = env.reset(seed=5)
    b, _ = env.reset()  # continues np_random: a different start
    c, _ = env.reset(seed=5)
    assert np.array_equal(a, c) and not np.array_equal(a, b)
    fam = envs.InterceptEnv()
    starts = {fam.reset(seed=s)[0].tobytes() for s in (1, 1, 2)}
    assert len(starts) == 2


def test_kickoff_start_positions_come_from_np_random() -> None:
    env = envs.MatchEnv()
    digests = set()
    for seed in (1, 1, 2):
        env.reset(seed=seed)
        digests.add(hashlib.sha256(env.match.world.state().robots.tobytes()).hexdigest())
    assert len(digests) == 2  # the kickoff jitter and toss follow the seed

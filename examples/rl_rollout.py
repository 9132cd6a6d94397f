"""Rollouts in the Gymnasium and PettingZoo environments: random and scripted policies.

    python examples/rl_rollout.py [--steps N] [--seed S]

No learning library needed: a random policy in Match-v0 and in the PettingZoo
match, and a hand-written steering policy in Intercept-v0 that a random one is
compared with; then the steering policy, wrapped as a PolicyController, runs a
bundled drill like any controller. (examples/train_ppo.py trains one with
Stable-Baselines3.)
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import soccer_sim.envs as envs
from soccer_sim.control import REGISTRY
from soccer_sim.drill import load_drill, run_drill


def steer(obs: np.ndarray) -> np.ndarray:
    """Full speed at the target: obs[0:2] is where it is in the robot's frame."""
    return np.array([1.0, np.clip(3.0 * np.arctan2(obs[1], obs[0]), -1.0, 1.0)], np.float32)


def intercept_rate(policy, episodes: int, seed: int) -> tuple[float, float]:
    """(capture rate, mean return) of ``policy`` over ``episodes`` drills of the family."""
    env = gym.make("soccer_sim/Intercept-v0")
    env.action_space.seed(seed)
    captures, returns = 0, []
    obs, _ = env.reset(seed=seed)
    for _ in range(episodes):
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(policy(env, obs))
            total += float(reward)
            done = terminated or truncated
        captures += bool(info["captured"])
        returns.append(total)
        obs, _ = env.reset()
    return captures / episodes, float(np.mean(returns))


class Steer(envs.PolicyController):
    """The steering policy as a controller (usable by name once registered)."""

    def __init__(self) -> None:
        super().__init__(steer)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=600, help="Match-v0 / PettingZoo steps")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    env = gym.make("soccer_sim/Match-v0", team_size=3, opponent="default_ai")
    env.action_space.seed(args.seed)
    obs, info = env.reset(seed=args.seed)
    total = 0.0
    for _ in range(args.steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += float(reward)
        if terminated or truncated:
            break
    print(f"Match-v0, random blue robot 0: {args.steps} steps, return {total:+.3f}, "
          f"score {info['score']['blue']}-{info['score']['yellow']}, obs {obs.shape}")

    par = envs.match_parallel_env(team_size=2)
    par.reset(seed=args.seed)
    returns = dict.fromkeys(par.agents, 0.0)
    for _ in range(args.steps):
        actions = {a: par.action_space(a).sample() for a in par.agents}
        _, rewards, _, _, _ = par.step(actions)
        for agent, r in rewards.items():
            returns[agent] += r
        if not par.agents:
            break
    print("PettingZoo 2 v 2, random agents: "
          + ", ".join(f"{a} {r:+.3f}" for a, r in returns.items()))

    for name, policy in (("random", lambda e, o: e.action_space.sample()),
                         ("steering", lambda e, o: steer(o))):
        rate, mean = intercept_rate(policy, 20, args.seed)
        print(f"Intercept-v0 ({name} policy): captured {rate:.0%} of 20 drills, "
              f"mean return {mean:+.2f}")

    REGISTRY["steer_policy"] = Steer
    result = run_drill(load_drill("ball_bounce"), controller="steer_policy")
    print(f"drill ball_bounce [{result.controller}]: success={result.success} "
          f"intercept_time={result.intercept_time}")


if __name__ == "__main__":
    main()

"""Environment speed against the bare match, measured in one run.

    python bench/bench_envs.py [--steps 3000] [--repeats 3] [--team-size 3] [--envs 2]

Figures (env steps per wall second, and x real time = simulated s per wall s;
one step is one 60 Hz control tick), best of ``--repeats``:

- ``Match-v0`` 3 v 3, one learned robot driven by a random policy (uniform
  actions drawn up front), the rest ``default_ai``: the env alone (``MatchEnv``)
  and through ``gymnasium.make`` (its checker and order wrappers) with
  ``action_space.sample()`` each step;
- the same match stepped by ``Match.step`` with the same commands: the env's
  overhead is ``env / Match.step - 1``. The two runs simulate the very same match
  (same seed, same commands: the final state hashes are checked equal), run in
  alternate blocks of 100 steps, timed in wall time and in this thread's CPU time
  (which does not count other processes' turns on the core: the steadier figure
  on a loaded machine);
- ``gymnasium.make_vec(..., vectorization_mode="async")`` with ``--envs`` workers,
  and the native vector env (``MatchVectorEnv``) with ``--envs`` sub-envs:
  total steps per second;
- the bare ``Match.run`` (``default_ai`` v ``default_ai``), the baseline.

Targets (issue #10): single env >= 100x real time (5x rSoccer's VSS-v0 here)
and env overhead <= 15 % over ``Match.step``. On a shared machine the figures
move with the load; the ratios, measured back to back, move less.
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

import gymnasium as gym
import numpy as np

import soccer_sim.envs as envs
from soccer_sim.match.game import Match, MatchSpec

CONTROL_DT = 1 / 60  # s per env step (action_repeat 1)
_BLOCK = 100  # steps of one before the same steps of the other


def bench_env_vs_match(steps: int, team_size: int,
                       seed: int) -> tuple[float, float, float, float]:
    """(env, Match.step) s/step of wall time, then of this thread's CPU time, on the same
    match and commands, in alternate blocks of steps so that the machine's changing load
    hits both alike (CPU time does not count the time other processes take the core)."""
    env = envs.MatchEnv(team_size=team_size, duration=steps * CONTROL_DT + 1.0)
    env.reset(seed=seed)
    assert env.match is not None
    match = Match(env.match.spec, field_spec=env.session.field, external=env.learned)
    actions = np.random.default_rng(seed).uniform(-1, 1, (steps, 2)).astype(np.float32)
    decode = env.decoder.command
    robot = env.learned[0]
    commands = [{robot: decode(a)} for a in actions.tolist()]
    wall, cpu = time.perf_counter, time.thread_time
    t_env = t_match = c_env = c_match = 0.0
    for k in range(0, steps, _BLOCK):
        t0, c0 = wall(), cpu()
        for a in actions[k:k + _BLOCK]:
            env.step(a)
        t1, c1 = wall(), cpu()
        for c in commands[k:k + _BLOCK]:
            match.step(c)
        t_env += t1 - t0
        c_env += c1 - c0
        t_match += wall() - t1
        c_match += cpu() - c1
    if match.world.state_hash() != env.match.world.state_hash():
        raise RuntimeError("the env and the bare match did not simulate the same match")
    return t_env / steps, t_match / steps, c_env / steps, c_match / steps


def bench_wrapped(steps: int, team_size: int, seed: int) -> float:
    """s/step through gymnasium.make with action_space.sample() each step."""
    env = gym.make("soccer_sim/Match-v0", team_size=team_size,
                   duration=steps * CONTROL_DT + 1.0)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    start = time.perf_counter()
    for _ in range(steps):
        env.step(env.action_space.sample())
    return (time.perf_counter() - start) / steps


def bench_vector(mode: str, n: int, steps: int, team_size: int, seed: int) -> float:
    """Total sub-env steps per second of a vector env."""
    if mode == "async":
        vec = gym.make_vec("soccer_sim/Match-v0", num_envs=n, vectorization_mode="async",
                           team_size=team_size, duration=steps * CONTROL_DT + 1.0)
    else:
        vec = envs.MatchVectorEnv(n, team_size=team_size, duration=steps * CONTROL_DT + 1.0)
    try:
        vec.reset(seed=seed)
        actions = np.random.default_rng(seed).uniform(-1, 1, (steps, *vec.action_space.shape))
        actions = actions.astype(np.float32)
        start = time.perf_counter()
        for a in actions:
            vec.step(a)
        return n * steps / (time.perf_counter() - start)
    finally:
        vec.close()


def bench_match_run(steps: int, team_size: int, seed: int) -> float:
    """x real time of a bare default_ai v default_ai Match.run."""
    spec = MatchSpec(team_size=team_size, duration=steps * CONTROL_DT, seed=seed)
    match = Match(spec)
    start = time.perf_counter()
    match.run()
    return spec.duration / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=3000, help="env steps per run")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--team-size", type=int, default=3)
    parser.add_argument("--envs", type=int, default=2, help="vector env size")
    args = parser.parse_args()
    n, steps = args.team_size, args.steps
    t_env = t_match = t_wrapped = float("inf")
    overheads: list[float] = []
    cpu_overheads: list[float] = []
    asyncs, natives, runs = [], [], []
    for seed in range(args.repeats):
        e, m, ce, cm = bench_env_vs_match(steps, n, seed)
        overheads.append(e / m - 1)
        cpu_overheads.append(ce / cm - 1)
        t_env, t_match = min(t_env, e), min(t_match, m)
        t_wrapped = min(t_wrapped, bench_wrapped(steps, n, seed))
        runs.append(bench_match_run(steps, n, seed))
        asyncs.append(bench_vector("async", args.envs, steps // 2, n, seed))
        natives.append(bench_vector("native", args.envs, steps // 2, n, seed))

    def line(label: str, seconds_per_step: float) -> str:
        rate = 1 / seconds_per_step
        return (f"  {label:<46} {rate:8.0f} steps/s {rate * CONTROL_DT:7.1f} x real time"
                f"   ({seconds_per_step * 1e6:.1f} us/step)")

    print(f"vss {n} v {n}, Match-v0 one learned robot (random policy), rest default_ai; "
          f"{steps} steps per run, best of {args.repeats}")
    print(line("Match-v0 (MatchEnv.step)", t_env))
    print(line("Match-v0 via gymnasium.make + action_space.sample", t_wrapped))
    print(line("Match.step, same match and commands", t_match))
    for label, rates in ((f"make_vec async, {args.envs} workers (total)", asyncs),
                         (f"native MatchVectorEnv, {args.envs} envs (total)", natives)):
        best = max(rates)
        print(f"  {label:<46} {best:8.0f} steps/s {best * CONTROL_DT:7.1f} x real time")
    print(f"  {'Match.run, default_ai v default_ai (baseline)':<46} "
          f"{max(runs) * 60:8.0f} steps/s {max(runs):7.1f} x real time")
    best_overhead = min(cpu_overheads)
    verdict = "met" if best_overhead <= 0.15 else "NOT met"
    print("env overhead over Match.step, CPU time: "
          + ", ".join(f"{o:+.1%}" for o in cpu_overheads)
          + "; wall time: " + ", ".join(f"{o:+.1%}" for o in overheads)
          + f"; target <= 15 % (best CPU-time run): {verdict}")
    x_env = CONTROL_DT / t_env
    print(f"single env {x_env:.0f}x real time; target >= 100x: "
          f"{'met' if x_env >= 100 else 'NOT met'}  (figures from a shared, loaded machine)")


if __name__ == "__main__":
    main()

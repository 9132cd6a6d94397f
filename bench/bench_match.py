"""Headless match speed against bare physics of the same scene, measured in one run.

    python bench/bench_match.py [--seconds 60] [--repeats 3] [--team-size 3]

Three figures, in simulated seconds per wall second (x real time), best of
``--repeats``:

- match: a full ``default_ai`` v ``default_ai`` match on ``vss`` (controllers
  for every robot, world step, referee), as ``soccer-sim match --headless``;
- world: the same world stepped with fixed commands (no AI, no referee);
- bare physics: ``space.step`` alone on the same Space (bodies, joints and
  contacts of the match's kickoff scene) with no Python work between steps.

Also one match with ``--record`` on, for the cost of recording.
"""

from __future__ import annotations

import argparse
import time

from soccer_sim.match import Match, MatchSpec
from soccer_sim.observation import Command
from soccer_sim.replay import Recorder


def bench_match(spec: MatchSpec, record: bool = False) -> tuple[float, dict[str, int]]:
    match = Match(spec)
    if record:
        Recorder(match)
    start = time.perf_counter()
    match.run()
    return spec.duration / (time.perf_counter() - start), dict(match.score)


def bench_world(spec: MatchSpec) -> float:
    match = Match(spec)
    world = match.world
    commands = {i: Command(0.5, 2.0 if i % 2 else -2.0) for i in world.robot_ids}
    world.step(commands)
    ticks = round(spec.duration / spec.control_dt)
    start = time.perf_counter()
    for _ in range(ticks):
        world.step()
    return spec.duration / (time.perf_counter() - start)


def bench_bare(spec: MatchSpec) -> float:
    match = Match(spec)
    world = match.world
    world.step({i: Command(0.5, 2.0 if i % 2 else -2.0) for i in world.robot_ids})
    space, dt = world.space, spec.physics_dt
    steps = round(spec.duration / dt)
    start = time.perf_counter()
    for _ in range(steps):
        space.step(dt)
    return spec.duration / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated s per run")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--team-size", type=int, default=3)
    args = parser.parse_args()
    spec = MatchSpec(team_size=args.team_size, duration=args.seconds)
    match_x, world_x, bare_x, rec_x = 0.0, 0.0, 0.0, 0.0
    score: dict[str, int] = {}
    for seed in range(args.repeats):
        s = spec.model_copy(update={"seed": seed})
        x, score = bench_match(s)
        match_x = max(match_x, x)
        world_x = max(world_x, bench_world(s))
        bare_x = max(bare_x, bench_bare(s))
        rec_x = max(rec_x, bench_match(s, record=True)[0])
    n = args.team_size
    print(f"vss {n} v {n}, {args.seconds:g} s simulated per run, best of {args.repeats}")
    print(f"  match (default_ai v default_ai, referee):   {match_x:8.1f} x real time"
          f"   (last score {score['blue']}-{score['yellow']})")
    print(f"  match with --record:                        {rec_x:8.1f} x real time")
    print(f"  world.step, fixed commands (no AI):          {world_x:8.1f} x real time")
    print(f"  bare physics (space.step only):             {bare_x:8.1f} x real time")
    print(f"  match / bare physics: {match_x / bare_x:.2f}; match / world: "
          f"{match_x / world_x:.2f}; target >= 100x real time: "
          f"{'met' if match_x >= 100 else 'NOT met'}")


if __name__ == "__main__":
    main()

"""µs per ``act`` call of each pursuit controller, on observations from real drill runs.

Prints, measured in the same run: the cost of building one Observation
(``world.observe``, the baseline every controller pays), each controller's
``act`` (targets: pure pursuit <= 10 µs, every interception law <= 20 µs
without obstacles, avoidance <= 100 µs), the default AI's ``act`` per robot in
a vss 3 v 3 match, and the one-off cost of the avoidance grid in ``reset``.
The laws are timed on example A (a scripted target) and on a VSS ball drill.

    python bench/bench_controllers.py
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from soccer_sim.control import make_controller
from soccer_sim.drill import Drill, Trace, load_drill, run_drill
from soccer_sim.observation import Observation, PointTarget
from soccer_sim.world import World


def observations(drill: Drill) -> tuple[list[Observation], float]:
    """The observations of one run of the drill (one per tick), and µs per ``world.observe``."""
    seen: list[Observation] = []
    worlds: list[World] = []

    def record(world: World, point: PointTarget | None, trace: Trace) -> None:
        if not worlds:
            worlds.append(world)
        seen.append(world.observe(world.robot_ids[0], target=point))

    run_drill(drill, on_tick=record)
    world = worlds[0]
    target = seen[-1].target
    me = world.robot_ids[0]
    per = best_of(lambda: world.observe(me, target=target), 2000)
    return seen, per


def best_of(fn: Callable[[], Any], n: int, repeat: int = 5) -> float:
    """µs per call, best of ``repeat`` batches of ``n`` calls."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e6


def time_act(name: str, drill: Drill, obs: list[Observation], **params: Any) -> float:
    """µs per act over the recorded observations (controller reset once, as in a drill)."""
    ctrl = make_controller(name, speed=drill.spec.robot.speed, **params)
    ctrl.reset(obs[0])
    best = float("inf")
    for _ in range(5):
        ctrl.reset(obs[0])
        t0 = time.perf_counter()
        for o in obs:
            ctrl.act(o)
        best = min(best, (time.perf_counter() - t0) / len(obs))
    return best * 1e6


def main() -> None:
    line = load_drill("paper_line")
    obstacles = load_drill("paper_obstacles")
    obs_line, observe_us = observations(line)
    obs_obst, _ = observations(obstacles)
    print(f"{'baseline: world.observe':<40s}     {observe_us:8.2f} µs per call")
    ball = load_drill("ball_bounce")
    obs_ball, _ = observations(ball)
    laws = ("pure_pursuit", "proportional_navigation", "augmented_pn", "deviated_pursuit",
            "constant_bearing", "predictive_intercept")
    rows = [(f"{law} (example A)", line, obs_line, {}) for law in laws]
    rows += [(f"{law} (ball_bounce)", ball, obs_ball, {}) for law in laws]
    rows += [
        ("heading_regulation", line, obs_line, {}),
        ("pursuit_avoid (no obstacles)", line, obs_line, {}),
        ("pursuit_avoid (Fig. 7 scene)", obstacles, obs_obst,
         dict(obstacles.spec.controller_params)),
    ]
    for label, drill, obs, params in rows:
        name = label.split()[0]
        us = time_act(name, drill, obs, **params)
        print(f"{label:<40s} act {us:8.2f} µs per call  ({us / observe_us:5.2f} x observe, "
              f"{len(obs)} ticks)")
    ctrl = make_controller("pursuit_avoid", **dict(obstacles.spec.controller_params))
    t0 = time.perf_counter()
    for _ in range(5):
        ctrl._grid_key = None  # type: ignore[attr-defined]
        ctrl.reset(obs_obst[0])
    grid_us = (time.perf_counter() - t0) / 5 * 1e6
    grid = ctrl.grid  # type: ignore[attr-defined]
    print(f"pursuit_avoid reset (grid {grid.nx}x{grid.ny} cells) {grid_us:10.1f} µs once per drill")
    modes: dict[str, int] = {}
    ctrl.reset(obs_obst[0])
    for o in obs_obst:
        ctrl.act(o)
        mode = ctrl.last_telemetry["mode"]  # type: ignore[attr-defined]
        modes[mode] = modes.get(mode, 0) + 1
    print(f"  ticks per mode in the Fig. 7 scene: {modes}")
    ai_us, n = time_team_ai()
    print(f"{'default_ai (vss 3 v 3 match)':<40s} act {ai_us:8.2f} µs per robot  "
          f"({ai_us / observe_us:5.2f} x observe, {n} team ticks)")


def time_team_ai() -> tuple[float, int]:
    """µs per robot of the default AI's team ``act``, over a 20 s vss 3 v 3 match's
    observations (recorded first, then replayed to a fresh AI)."""
    from soccer_sim.match import Match, MatchSpec

    m = Match(MatchSpec(duration=20.0, seed=0))
    seen = []
    while not m.finished:
        seen.append(m.observations())
        m.step()
    blue = [[obs[i] for i in m.teams["blue"]] for obs in seen]
    ai = make_controller("default_ai")
    best = float("inf")
    for _ in range(3):
        ai.reset(blue[0], seed=0)
        t0 = time.perf_counter()
        for team in blue:
            ai.act(team)
        best = min(best, (time.perf_counter() - t0) / (len(blue) * len(blue[0])))
    return best * 1e6, len(blue)


if __name__ == "__main__":
    main()

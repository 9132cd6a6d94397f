"""Match engine speed against bare physics of the same scene, measured in one run.

    python bench/bench_match.py [--seconds 30] [--repeats 3] [--record-pairs 30]
                                [--before REF]

Every figure is CPU time (``time.process_time``), best of ``--repeats``, and
every ratio is taken against a baseline measured in the same process, so a
loaded machine moves the x-real-time figures more than the ratios. Rows:

- ``match``: a full ``default_ai`` v ``default_ai`` match (controllers, world
  step, referee) on ``vss`` 3 v 3 and ``ssl`` 6 v 6, as a ratio of bare
  physics; ``ai share``: the part of it spent inside the team controllers'
  ``act`` (measured in a separate, instrumented run); ``engine``: the same match
  with fixed-command controllers (``constant``), i.e. everything but the AI, and
  the referee's share of it (its rules judged after every tick, instrumented);
- ``bare``: ``space.step`` alone on the same Space (the match's kickoff scene,
  robots on arcs) with no Python work between steps: the floor;
- ``11 v 11``: a default-AI match on ``ssl`` in x real time;
- ``World.step / physics``: ``World.step`` on the match's kickoff scene with
  fixed commands (held from the first tick; and, harder, a precomputed new (v, ω)
  for every robot every tick) against the time in Chipmunk's own step inside an
  identical run (timer cost calibrated and taken off);
- ``per robot``: a least-squares line through the CPU time per simulated
  second of default-AI (and fixed-command) matches on ``ssl`` with 1 … 11
  robots a side; its slope is the cost of one more robot;
- ``record``: the CPU cost of ``--record`` (a Recorder attached, its arrays
  taken and hashed at the end; not the file's compression) as a share of the match
  without it, from ``--record-pairs`` (at least 2 x ``--repeats``) interleaved runs
  of each: the median of the pairs' differences (recorded less plain), and below
  it the best recorded run against the best plain one. A cost of 2 µs a tick is
  within the runs' noise: the difference of two best-ofs swung by a point or more
  from run to run (either way: it read 3.8 % where the median read 5.8 %, and
  5.2 % where it read 4.2 %), the median of 30 pairs by about half a point.

``--before REF`` also runs this script on the sources of git revision REF
(exported to a temporary directory) and prints both columns side by side.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from instrument import Hooked  # bench/instrument.py

from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.replay.recording import Recorder
from soccer_sim.sim.observation import Command

CPU = time.process_time
FIXED = "constant[v=0.5,omega=1.5]"


def best(fn: Callable[[], float], repeats: int) -> float:
    return min(fn() for _ in range(repeats))


def match_cpu(spec: MatchSpec, record: bool = False,
              recorder_class: Callable[[Match], Any] = Recorder) -> float:
    """CPU seconds per simulated second of one match (with ``record``: a
    ``recorder_class`` attached, and its arrays taken and hashed at the end, as a save
    does before compressing)."""
    match = Match(spec)
    start = CPU()
    recorder = recorder_class(match) if record else None  # (its preallocation counted)
    match.run()
    if recorder is not None:
        recorder.arrays()
        if hasattr(recorder, "digest"):  # (format 2; a --before revision may have none)
            recorder.digest()
    return (CPU() - start) / spec.duration


def share(spec: MatchSpec, swap: Callable[[Match, Callable[[Any], Any]], None],
          method: str) -> float:
    """Share of a match's CPU time spent in ``method`` of the objects that ``swap(match,
    hooked)`` replaces in ``match`` with ``hooked(obj)`` (each call timed, in a separate
    instrumented run)."""
    match = Match(spec)
    spent = 0.0

    def timed(inner: Callable[..., Any], *args: Any) -> Any:
        nonlocal spent
        t = CPU()
        out = inner(*args)
        spent += CPU() - t
        return out

    swap(match, lambda obj: Hooked(obj, method, timed))
    start = CPU()
    match.run()
    return spent / (CPU() - start)


def ai_share(spec: MatchSpec) -> float:
    """Share of a match's CPU time spent in the team controllers' act."""
    def swap(match: Match, hooked: Callable[[Any], Any]) -> None:
        for team, ctrl in match.team_controllers.items():
            match.team_controllers[team] = hooked(ctrl)

    return share(spec, swap, "act")


def referee_share(spec: MatchSpec) -> float:
    """Share of a match's CPU time spent in the referee's judging (``Referee.update``)."""
    def swap(match: Match, hooked: Callable[[Any], Any]) -> None:
        match.referee = hooked(match.referee)

    return share(spec, swap, "update")


def _warm(match: Match) -> Any:
    world = match.world
    world.step({i: Command(0.5, 2.0 if i % 2 else -2.0) for i in world.robot_ids})
    return world


def bare_cpu(spec: MatchSpec) -> float:
    """CPU seconds per simulated second of bare ``space.step`` on the match's scene."""
    world = _warm(Match(spec))
    space, dt = world.space, spec.physics_dt
    steps = round(spec.duration / dt)
    start = CPU()
    for _ in range(steps):
        space.step(dt)
    return (CPU() - start) / spec.duration


def plan(world: Any, ticks: int) -> list[dict[int, Command]]:
    spec = world.field.robot
    return [{i: Command(spec.max_speed * math.sin(0.01 * k + i),
                        spec.max_turn_rate * 0.5 * math.sin(0.023 * k + 2 * i))
             for i in world.robot_ids} for k in range(ticks)]


def _timer_cost() -> float:
    """CPU seconds one pair of timer reads around a call costs (taken off each step)."""
    def noop(dt: float) -> None:
        pass
    spent = 0.0
    n = 20000
    start = CPU()
    for _ in range(n):
        t = CPU()
        noop(0.0)
        spent += CPU() - t
    total = CPU() - start
    return min(spent, total) / n


def _hook_physics(world: Any) -> list[float]:
    """Time every physics step inside a World; returns the running total (a list).

    Each step's timer reads are part of what it measures; :func:`world_vs_physics`
    takes their calibrated cost back off."""
    spent = [0.0]
    if hasattr(world, "_cp_step"):  # the World calls the native step directly
        inner = world._cp_step

        def timed_native(space: Any, dt: float) -> None:
            t = CPU()
            inner(space, dt)
            spent[0] += CPU() - t

        world._cp_step = timed_native
    else:  # an older World calls Space.step: time the native call inside it
        import pymunk.space

        class TimedLib:
            def __init__(self, lib: Any) -> None:
                self._lib = lib

            def __getattr__(self, name: str) -> Any:
                return getattr(self._lib, name)

            def cpSpaceStep(self, space: Any, dt: float) -> None:
                t = CPU()
                self._lib.cpSpaceStep(space, dt)
                spent[0] += CPU() - t

        pymunk.space.lib = TimedLib(pymunk.space.lib)  # type: ignore[attr-defined]
    return spent


def world_vs_physics(spec: MatchSpec, held: bool) -> tuple[float, float]:
    """(World.step CPU s, Chipmunk's step CPU s inside an identical run) on the match's
    kickoff scene: commands ``held`` from the first tick on, or a new one every tick."""
    ticks = round(spec.duration / spec.control_dt)
    world = Match(spec, scripted=True).world
    commands = plan(world, ticks)
    if held:
        commands = [commands[0]] + [{}] * (ticks - 1)
    step = world.step
    start = CPU()
    for c in commands:
        step(c)
    total = CPU() - start
    world = Match(spec, scripted=True).world
    saved = sys.modules["pymunk.space"].lib
    spent = _hook_physics(world)
    try:
        for c in commands:
            world.step(c)
    finally:
        sys.modules["pymunk.space"].lib = saved
    return total, spent[0] - _timer_cost() * ticks * world.substeps


def fit(xs: list[float], ys: list[float]) -> tuple[float, float]:
    """Least-squares (slope, intercept)."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys, strict=True)) / sxx
    return slope, my - slope * mx


def measure(seconds: float, repeats: int, record_pairs: int = 30) -> dict[str, float]:
    out: dict[str, float] = {}
    for field, n in (("vss", 3), ("ssl", 6)):
        key = f"{field}{n}"
        spec = MatchSpec(field=field, team_size=n, duration=seconds)
        fixed = MatchSpec(field=field, team_size=n, duration=seconds, blue=FIXED, yellow=FIXED)
        # plain and recorded matches interleaved, so that load changes hit both alike
        plain, recorded = [], []
        for _ in range(max(2 * repeats, record_pairs)):
            plain.append(match_cpu(spec))
            recorded.append(match_cpu(spec, record=True))
        # (the match row is the best of the first 2 x repeats, as it always was)
        out[f"{key}_match"] = min(plain[:2 * repeats])
        out[f"{key}_record"] = min(recorded) / min(plain) - 1
        out[f"{key}_record_paired"] = statistics.median(
            r - p for r, p in zip(recorded, plain, strict=True)) / min(plain)
        out[f"{key}_fixed"] = best(lambda s=fixed: match_cpu(s), repeats)
        out[f"{key}_bare"] = best(lambda s=spec: bare_cpu(s), repeats)
        out[f"{key}_ai"] = ai_share(spec)
        out[f"{key}_referee"] = referee_share(fixed)
        for kind, held in (("world", True), ("plan", False)):
            w, p = min(world_vs_physics(spec, held) for _ in range(repeats))
            out[f"{key}_{kind}"], out[f"{key}_{kind}_physics"] = w / seconds, p / seconds
    big = MatchSpec(field="ssl", team_size=11, duration=seconds)
    out["ssl11_match"] = best(lambda: match_cpu(big), repeats)
    sizes = list(range(1, 12))
    short = max(seconds / 3, 5.0)
    for name, ctrl in (("ai", None), ("fixed", FIXED)):
        ys = []
        for n in sizes:
            s = MatchSpec(field="ssl", team_size=n, duration=short,
                          **({"blue": ctrl, "yellow": ctrl} if ctrl else {}))
            ys.append(best(lambda s=s: match_cpu(s), max(1, repeats - 1)))
        slope, _ = fit([2.0 * n for n in sizes], ys)
        out[f"per_robot_{name}"] = slope
    return out


def report(cols: dict[str, dict[str, float]]) -> None:
    names = list(cols)
    width = 14

    def row(label: str, fmt: Callable[[dict[str, float]], str], target: str = "") -> None:
        cells = "".join(f"{fmt(cols[n]):>{width}}" for n in names)
        print(f"{label:<44}{cells}   {target}")

    print(f"{'':<44}" + "".join(f"{n:>{width}}" for n in names) + "   target")
    for key, label, target in (("vss3", "vss 3 v 3", "0.18"), ("ssl6", "ssl 6 v 6", "0.15")):
        row(f"{label}: default-AI match / bare physics",
            lambda c, k=key: f"{c[k + '_bare'] / c[k + '_match']:.3f}", f">= {target}")
        row(f"{label}: default-AI match, x real time",
            lambda c, k=key: f"{1 / c[k + '_match']:.0f}")
        row(f"{label}: the AI's share of the match",
            lambda c, k=key: f"{100 * c[k + '_ai']:.0f} %")
        row(f"{label}: fixed-command match / bare",
            lambda c, k=key: f"{c[k + '_bare'] / c[k + '_fixed']:.3f}")
        row(f"{label}: the referee's share of that",
            lambda c, k=key: f"{100 * c[k + '_referee']:.0f} %" if k + "_referee" in c else "-")
        row(f"{label}: bare physics, x real time",
            lambda c, k=key: f"{1 / c[k + '_bare']:.0f}")
        row(f"{label}: World.step, held commands / physics",
            lambda c, k=key: f"{c[k + '_world'] / c[k + '_world_physics']:.2f}", "<= 2.0")
        row(f"{label}: World.step, new commands each tick / ph.",
            lambda c, k=key: f"{c[k + '_plan'] / c[k + '_plan_physics']:.2f}")
        row(f"{label}: --record costs (share of match)",
            lambda c, k=key: f"{100 * c[k + '_record_paired']:.1f} %"
            if k + "_record_paired" in c else "-", "<= 5 %")
        row(f"{label}: --record, best run against best",
            lambda c, k=key: f"{100 * c[k + '_record']:.1f} %")
    row("ssl 11 v 11: default-AI match, x real time",
        lambda c: f"{1 / c['ssl11_match']:.0f}", ">= 100")
    row("per added robot, default AI (ms CPU / sim s)",
        lambda c: f"{1000 * c['per_robot_ai']:.3f}", "<= 0.4")
    row("per added robot, fixed commands (ms / sim s)",
        lambda c: f"{1000 * c['per_robot_fixed']:.3f}")


def export(ref: str) -> Path:
    """The sources of git revision ``ref`` in a temporary directory, importable."""
    root = Path(__file__).resolve().parent.parent
    tmp = Path(tempfile.mkdtemp(prefix="bench-before-"))
    archive = subprocess.run(["git", "-C", str(root), "archive", ref, "soccer_sim",
                              "controllers", "fields", "drills"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(tmp)], input=archive, check=True)
    # the installed layout: controllers/, fields/, drills/ inside the package
    for sub in ("controllers", "fields", "drills"):
        (tmp / "soccer_sim" / sub).symlink_to(tmp / sub)
    return tmp


def run_child(args: argparse.Namespace, pythonpath: Path | None) -> dict[str, float]:
    env = dict(os.environ)
    if pythonpath is not None:
        env["PYTHONPATH"] = str(pythonpath)
    cmd = [sys.executable, __file__, "--json", "--seconds", str(args.seconds),
           "--repeats", str(args.repeats), "--record-pairs", str(args.record_pairs)]
    out = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True).stdout
    return dict(json.loads(out))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=30.0, help="simulated s per match")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--record-pairs", type=int, default=30,
                        help="interleaved plain and recorded matches for the record rows")
    parser.add_argument("--before", metavar="REF", help="also measure git revision REF")
    parser.add_argument("--json", action="store_true", help="print the raw figures as JSON")
    args = parser.parse_args()
    if args.json:
        print(json.dumps(measure(args.seconds, args.repeats, args.record_pairs)))
        return
    cols: dict[str, dict[str, float]] = {}
    if args.before:
        cols[f"before {args.before}"] = run_child(args, export(args.before))
        cols["this tree"] = run_child(args, None)
    else:
        cols["this tree"] = measure(args.seconds, args.repeats, args.record_pairs)
    print(f"{args.seconds:g} s simulated per match, CPU time, best of {args.repeats}")
    report(cols)


if __name__ == "__main__":
    main()

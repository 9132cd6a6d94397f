"""``soccer-sim drill FILE_OR_NAME``: run a drill, print metrics, draw it, watch it live.

The pictures and the window are :mod:`soccer_sim.render.drill_pictures` and
:mod:`soccer_sim.render.drill_window`; this module parses, runs and prints.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from typing import Any

from ..control import ControllerSpec
from ..control.names import split_top_level
from ..control.output import CappedLog, ControllerLogs, redirected
from ..drill.metrics import Comparison, DrillResult
from ..drill.run import compare, run_drill
from ..drill.spec import Drill, check_drill_controller, load_drill
from ..errors import ConfigError
from . import COMMANDS
from .common import (
    act_limits,
    add_act_timeout,
    check_count,
    check_output,
    check_playback_speed,
    check_seed,
    use_window,
    write_failed,
)

MAX_RUNS = 100_000  # --runs: a family of seeds, not an unbounded loop
_LONG_RUNS = 3600.0  # s of simulated time past which the command says how long it takes
_RUNS_PACE = 1000.0  # x real time, about what a drill runs at here


def register(sub: Any) -> None:
    """Add the ``drill`` subcommand."""
    p = sub.add_parser("drill", help=COMMANDS["drill"],
                       description="Run a drill and print its metrics. With a display "
                       "the first run then plays in a window (Space pause, Esc quit); "
                       "without one, or with --headless or --json, nothing is shown.")
    p.add_argument("drill", metavar="FILE_OR_NAME", help="a bundled drill name or a YAML path")
    p.add_argument("--controller", metavar="CTRL",
                   help="override the drill's controller: NAME or 'NAME[key=value,...]' "
                        "(see soccer-sim controllers); several, comma-separated "
                        "('a,b[k=1],c'), run on the same seeds and print one table side "
                        "by side (--json: one row per controller; --png: every path)")
    p.add_argument("--seed", type=int, help="seed of the first run, >= 0 (default: the drill's)")
    p.add_argument("--runs", type=int, default=1, metavar="K",
                   help="run K times with seeds seed, seed+1, …")
    p.add_argument("--json", action="store_true", help="one JSON object per run on stdout")
    p.add_argument("--png", metavar="OUT", help="picture of the (first run's) final frame; "
                   "with several controllers, every controller's first run on one picture")
    p.add_argument("--gif", metavar="OUT", help="animated GIF of the first run")
    p.add_argument("--headless", action="store_true",
                   help="no window, even with a display (--json implies it)")
    p.add_argument("--speed", type=float, default=1.0, metavar="X",
                   help="playback speed in the window (default 1: real time)")
    add_act_timeout(p, "the run fails")
    p.add_argument("--strict", action="store_true",
                   help="a failing controller stops the run with its traceback (exit 1)")
    p.add_argument("--sensing", metavar="K=V,...",
                   help="imperfect sensing of what the controller sees, e.g. "
                        "'pos=0.005,heading=0.02,latency=2,drop=0.05' (m, rad, control "
                        "ticks, probability; see docs/rules.md); replaces the drill's own")
    p.set_defaults(handler=run)


def summary(result: DrillResult) -> str:
    """A readable summary of one run."""
    def num(value: float | None, unit: str, fmt: str = ".3f", none: str = "-") -> str:
        return none if value is None else f"{value:{fmt}} {unit}"

    if result.success:
        assert result.intercept_point is not None
        x, y = result.intercept_point
        head = (f"intercepted at t = {result.intercept_time:.4f} s "
                f"at ({x:.3f}, {y:.3f}) m")
    elif result.controller_error is not None:
        head = f"the controller failed at t = {result.duration:.4f} s"
    else:
        head = f"no interception within {result.duration:.2f} s"
    return "\n".join([
        f"{result.drill} [{result.controller}, seed {result.seed}]: {head}",
        f"  path length {result.path_length:.3f} m, min distance "
        f"{result.min_distance:.4f} m",
        f"  peak |ω| {result.peak_omega:.3f} rad/s, ∫ω² dt {result.omega_sq_integral:.3f} "
        f"rad²/s, saturated {result.saturated_time:.3f} s",
        f"  heading regulation ends {num(result.heading_regulation_end, 's', none='never')}, "
        f"avoidance mode {result.avoidance_time:.3f} s",
    ])


def runs_summary(results: Sequence[DrillResult]) -> str:
    """One line over several runs: success rate and the spread of intercept times."""
    times = [r.intercept_time for r in results if r.success and r.intercept_time is not None]
    head = f"{len(times)}/{len(results)} runs intercepted"
    if not times:
        return head
    mean = sum(times) / len(times)
    return (f"{head}; intercept time mean {mean:.4f} s, min {min(times):.4f} s, "
            f"max {max(times):.4f} s")


def _use_window(args: argparse.Namespace) -> bool:
    """The rule ``soccer-sim match`` uses: a window when a display answers, unless
    --headless (or --json, whose stdout is for machines)."""
    return use_window(args.headless or args.json)


def _say_how_long(drill: Drill, runs: int, quiet: bool) -> None:
    """Many runs asked for: say up front about how long they take (from the time limit
    and this machine's usual pace, 1,000x real time and more)."""
    longest = runs * drill.spec.duration  # s of simulated time, if no run ends early
    if not quiet and longest > _LONG_RUNS:
        print(f"soccer-sim drill: {runs} runs of up to {drill.spec.duration:g} s each: "
              f"up to about {longest / _RUNS_PACE:.0f} s here", file=sys.stderr, flush=True)


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


# what the drill's controller prints: ./soccer-sim-drill.log, made only when it prints
_LOGS = ControllerLogs(".", prefix="soccer-sim-")


def run(args: argparse.Namespace) -> int:
    """Run the command; then say on stderr where the controller's output went."""
    try:
        return _run(args)
    finally:
        for line in _LOGS.summary():
            print(f"soccer-sim: {line}", file=sys.stderr)
        _LOGS.close()
        _LOGS.logs.clear()


def _run(args: argparse.Namespace) -> int:
    """Run the drill ``--runs`` times; exit 0 (a missed interception is a result, not an error)."""
    drill = load_drill(args.drill)
    if args.sensing is not None:
        from dataclasses import replace

        from ..sim.sensing import parse_sensing
        sensing = parse_sensing(args.sensing, key_path="sensing")
        drill = replace(drill, spec=drill.spec.model_copy(update={"sensing": sensing}))
    controller: ControllerSpec | None = None
    several: list[ControllerSpec] = []
    if args.controller is not None:  # `--controller ''` is an empty name, not "none given"
        # an unknown name, a bad parameter or a failing __init__ fails before any run
        speed = {"speed": drill.spec.robot.speed} if drill.spec.robot.speed else {}
        try:
            parts = [p.strip() for p in split_top_level(args.controller)]
        except ValueError as exc:  # unbalanced brackets or quotes
            raise ConfigError(str(exc), key_path="controller") from None
        if len(parts) > 1:
            if not all(parts):
                print(f"soccer-sim drill: error: --controller {args.controller!r}: an empty "
                      "name in the list", file=sys.stderr)
                return 2
            with redirected(CappedLog()):  # (what a trial build prints is dropped)
                several = [check_drill_controller(p, key_path="controller", defaults=speed,
                                                  crash_is_error=not args.strict)
                           for p in parts]
        else:
            with redirected(CappedLog()):
                controller = check_drill_controller(args.controller, key_path="controller",
                                                    defaults=speed,
                                                    crash_is_error=not args.strict)
    check_count("runs", args.runs, MAX_RUNS)
    check_seed("seed", args.seed)
    if args.seed is not None:
        check_seed("seed", args.seed + args.runs - 1)  # the last run's seed
    check_playback_speed(args.speed)
    timeout: Any = {**act_limits(args), "log": _LOGS["drill"]}
    for flag in ("png", "gif"):
        check_output(flag, getattr(args, flag), f".{flag}")
    first = drill.spec.seed if args.seed is None else args.seed
    _say_how_long(drill, args.runs * max(len(several), 1), args.json)
    if several:
        if args.gif:
            print("soccer-sim drill: error: --gif draws one controller; with several, use "
                  "--png", file=sys.stderr)
            return 2
        return run_side_by_side(args, drill, several, range(first, first + args.runs))
    first_result: DrillResult | None = None
    results: list[DrillResult] = []
    failed = False
    written: list[str] = []
    seeds: Sequence[int] = range(first, first + args.runs)
    for k, seed in enumerate(seeds):
        draw = k == 0 and (args.png or args.gif)
        if draw:
            from ..render.drill_pictures import run_with_pictures

            try:
                result, written = run_with_pictures(
                    drill, seed=seed, controller=controller, png=args.png, gif=args.gif,
                    strict=args.strict, **timeout)
            except OSError as exc:  # e.g. a file system that refuses the file (disk full)
                print(write_failed("a picture", args.png or args.gif, exc), file=sys.stderr)
                return 1
        else:
            result = run_drill(drill, seed=seed, controller=controller, strict=args.strict,
                               **timeout)
        if first_result is None:
            first_result = result
        results.append(result)
        if args.json:
            print(json.dumps({k2: _clean(v) for k2, v in result.metrics().items()}),
                  flush=True)
        else:
            print(summary(result))
        if result.controller_error is not None:
            failed = True
            print(f"soccer-sim drill: controller_error: {result.controller} (seed {seed}): "
                  f"{result.controller_error}", file=sys.stderr, flush=True)
    if not args.json and len(results) > 1:
        print(runs_summary(results))
    if not args.json:
        for out in (args.png, args.gif):
            if out and out in written:
                print(f"wrote {out}")
    unwritten = [out for out in (args.png, args.gif) if out and out not in written]
    if unwritten:
        print(f"soccer-sim drill: wrote no {' or '.join(unwritten)}: the first run failed "
              "before its first tick (nothing to draw)", file=sys.stderr)
    if first_result is not None and _use_window(args):
        sys.stdout.flush()  # the metrics are on the terminal while the window plays
        from ..render.drill_window import live

        live(drill, first_result, controller=controller, speed=args.speed,
             strict=args.strict, **timeout)
    return 1 if failed else 0


# ------------------------------------------------------------------ side by side
_COLUMNS = ("success", "mean T", "worst T", "path", "peak |ω|", "∫ω² dt", "saturated")
_UNITS = ("", "s", "s", "m", "rad/s", "rad²/s", "s")


def table(rows: Sequence[Comparison]) -> str:
    """The side-by-side table: one line per controller (means over its runs; peak |ω|
    is the largest of any run; intercept times over the runs that intercepted)."""
    def num(value: float | None, fmt: str) -> str:
        return "-" if value is None else format(value, fmt)

    cells = [[r.controller, f"{r.successes}/{r.runs}", num(r.mean_time, ".4f"),
              num(r.worst_time, ".4f"), f"{r.path_length:.3f}", f"{r.peak_omega:.3f}",
              f"{r.omega_sq_integral:.3f}", f"{r.saturated_time:.3f}"] for r in rows]
    head = ["controller", *(f"{c} [{u}]" if u else c for c, u in zip(_COLUMNS, _UNITS,
                                                                     strict=True))]
    widths = [max(len(h), *(len(c[k]) for c in cells)) for k, h in enumerate(head)]
    lines = ["  ".join(h.ljust(w) if k == 0 else h.rjust(w)
                       for k, (h, w) in enumerate(zip(head, widths, strict=True)))]
    for c in cells:
        lines.append("  ".join(v.ljust(w) if k == 0 else v.rjust(w)
                               for k, (v, w) in enumerate(zip(c, widths, strict=True))))
    return "\n".join(lines)


def run_side_by_side(args: argparse.Namespace, drill: Drill,
                     controllers: Sequence[ControllerSpec], seeds: Sequence[int]) -> int:
    """Every controller on the same seeds: one table (or JSON rows), one picture."""
    rows = compare(drill, controllers, seeds, strict=args.strict, **act_limits(args),
                   log=_LOGS["drill"])
    failed = False
    for row in rows:
        for r in row.results:
            if r.controller_error is not None:
                failed = True
                print(f"soccer-sim drill: controller_error: {r.controller} (seed {r.seed}): "
                      f"{r.controller_error}", file=sys.stderr, flush=True)
    if args.json:
        for row in rows:
            print(json.dumps({k: _clean(v) for k, v in row.row().items()}), flush=True)
    else:
        span = f"seed {seeds[0]}" if len(seeds) == 1 else f"seeds {seeds[0]}..{seeds[-1]}"
        print(f"{drill.name}: {len(rows)} controllers, {len(seeds)} run(s) each, {span}")
        print(table(rows))
    if args.png:
        from ..render.drill_pictures import side_by_side_png

        try:
            side_by_side_png(drill, rows, args.png)
        except OSError as exc:
            print(f"soccer-sim drill: error: cannot write a picture: {exc}", file=sys.stderr)
            return 2
        if not args.json:
            print(f"wrote {args.png}")
    return 1 if failed else 0

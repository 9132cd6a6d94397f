"""``soccer-sim match``: watch, play or run headless a match on a field with goals."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from typing import Any

from ..errors import ConfigError
from ..match import DEFAULT_DURATION, Match, MatchSpec, parse_robot_ref


def register(sub: Any) -> None:
    """Add the ``match`` subcommand."""
    p = sub.add_parser("match", help="play a match (window, keyboard, or headless)",
                       description="Play a match. With a display it opens a window; "
                       "without one (or with --headless) it runs as fast as it can and "
                       "prints the result.")
    p.add_argument("--field", default="vss", help="field name or YAML path (default vss)")
    p.add_argument("--team-size", type=int, default=3, metavar="N",
                   help="robots per team (default 3)")
    p.add_argument("--blue", default="default_ai", metavar="CTRL",
                   help="blue team's controller: NAME or 'NAME[key=value,...]' "
                        "(default default_ai; see soccer-sim controllers)")
    p.add_argument("--yellow", default="default_ai", metavar="CTRL",
                   help="yellow team's controller (default default_ai)")
    p.add_argument("--duration", type=float, default=DEFAULT_DURATION, metavar="S",
                   help=f"match length in simulated seconds (default {DEFAULT_DURATION:g})")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--human", nargs="?", const="blue:0", default=None, metavar="TEAM:N",
                   help="drive one robot with the keyboard (default blue:0)")
    p.add_argument("--headless", action="store_true", help="no window, even with a display")
    p.add_argument("--speed", type=float, default=1.0, metavar="X",
                   help="playback speed in the window (default 1)")
    p.add_argument("--record", metavar="FILE", help="record the match to FILE (.npz)")
    p.add_argument("--gif", metavar="FILE", help="write an animated GIF of the match")
    p.add_argument("--gif-fps", type=float, default=15.0, metavar="FPS",
                   help="GIF frame rate (default 15)")
    p.add_argument("--stuck-time", type=float, default=10.0, metavar="S",
                   help="seconds without ball progress before a free ball (default 10)")
    p.add_argument("--rules", metavar="FILE",
                   help="play by the rules in this YAML file instead of the field's "
                        "(see docs/rules.md)")
    p.add_argument("--sensing", metavar="K=V,...",
                   help="imperfect sensing of what controllers see, e.g. "
                        "'pos=0.005,heading=0.02,latency=2,drop=0.05' (m, rad, control "
                        "ticks, probability; see docs/rules.md)")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--strict", action="store_true",
                   help="a failing controller stops the match with its traceback (exit 1) "
                        "instead of being benched")
    p.set_defaults(handler=run)


def _spec(args: argparse.Namespace) -> MatchSpec:
    from pydantic import ValidationError

    from ..control import check_buildable

    refs = {}
    for team in ("blue", "yellow"):
        # An unknown name, a bad [key=value] or a failing __init__ fails here, before
        # anything runs.
        ref = check_buildable(getattr(args, team), key_path=team)
        if ref.name == "keyboard":
            # Nobody could drive a whole team of keyboard robots: they would stand still.
            raise ConfigError(f"--{team} keyboard: use --human {team}:N to drive one robot "
                              "with the keyboard", key_path=team)
        refs[team] = ref
    extra: dict[str, Any] = {}
    if args.sensing is not None:
        from ..sensing import parse_sensing
        extra["sensing"] = parse_sensing(args.sensing, key_path="sensing")
    if args.rules is not None:
        from ..rules import load_rules
        extra["rules"] = load_rules(args.rules)
    try:
        spec = MatchSpec(field=args.field, team_size=args.team_size, blue=refs["blue"],
                         yellow=refs["yellow"], duration=args.duration, seed=args.seed,
                         stuck_time=args.stuck_time, **extra)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = ".".join(str(p) for p in err["loc"])
        raise ConfigError(err["msg"], key_path=key) from None
    field_spec = spec.load_field()  # a bad field name fails here, as a ConfigError
    if spec.rules is not None:
        from ..field import rules_problem
        problem = rules_problem(field_spec, spec.rules)
        if problem is not None:
            raise ConfigError(f"{problem[1]} (on field {field_spec.name!r})",
                              file=args.rules, key_path=".".join(problem[0]))
    return spec


def check_output(flag: str, path: str | None) -> None:
    """Fail before the match, not after it, when its output cannot be written."""
    if path is None:
        return
    from pathlib import Path

    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    if flag == "gif" and target.suffix.lower() != ".gif":
        raise ConfigError(f"--gif {path}: the file name must end in .gif", key_path=flag)
    if target.is_dir():
        raise ConfigError(f"--{flag} {path}: is a directory", key_path=flag)
    if not parent.is_dir():
        raise ConfigError(f"--{flag} {path}: directory {str(parent)!r} does not exist",
                          key_path=flag)
    if not os.access(parent, os.W_OK):
        raise ConfigError(f"--{flag} {path}: directory {str(parent)!r} is not writable",
                          key_path=flag)


def _use_window(args: argparse.Namespace) -> bool:
    if args.headless:
        return False
    from ..render import display_available
    return display_available()


def run(args: argparse.Namespace) -> int:
    """Play the match; print its result."""
    spec = _spec(args)
    if not 0 < args.speed < math.inf:  # NaN fails too
        raise ConfigError("--speed must be a positive number", key_path="speed")
    if not 0 < args.gif_fps < math.inf:
        raise ConfigError("--gif-fps must be a positive number", key_path="gif_fps")
    human = parse_robot_ref(args.human, spec.team_size) if args.human else None
    for flag, path in (("record", args.record), ("gif", args.gif)):
        check_output(flag, path)
    if _use_window(args):
        result = _run_window(spec, args, human)
    else:
        if human is not None:
            print("soccer-sim: no display: --human needs a window; playing AI only",
                  file=sys.stderr)
        result = _run_headless(spec, args)
    if result is None:
        return 0
    if args.json:
        print(json.dumps(result.to_dict()))
    else:
        print(result.summary())
    return 0


def _run_headless(spec: MatchSpec, args: argparse.Namespace) -> Any:
    from ..replay import Recorder

    match = Match(spec, strict=args.strict)
    recorder = Recorder(match) if args.record else None
    if args.gif:
        from ..render.match_window import record_gif_of_match
        result, gif = record_gif_of_match(match, args.gif, fps=args.gif_fps)
        if not args.json:
            print(f"wrote {gif}", file=sys.stderr)
    else:
        result = match.run()
    if recorder is not None:
        path = recorder.save(args.record)
        if not args.json:
            print(f"recorded {recorder.ticks} ticks to {path}", file=sys.stderr)
    return result


def _run_window(spec: MatchSpec, args: argparse.Namespace,
                human: tuple[str, int] | None) -> Any:
    from ..render.match_window import GifWriter, MatchWindow
    from ..replay import Recorder

    recorders: list[Recorder] = []
    gifs: list[GifWriter] = []

    def record(match: Match) -> Recorder:
        recorders.append(Recorder(match))
        return recorders[-1]

    def gif_factory(match: Match) -> GifWriter:
        world = match.world
        gifs.append(GifWriter(match.field, [world.robot_team(i) for i in world.robot_ids],
                              [world.robot_spec(i) for i in world.robot_ids],
                              fps=args.gif_fps, control_dt=world.control_dt))
        return gifs[-1]

    window = MatchWindow(lambda: Match(spec, strict=args.strict), human=human, speed=args.speed,
                         record=record if args.record else None,
                         gif_factory=gif_factory if args.gif else None)
    try:
        match = window.run()
    finally:
        window.close()
    # Only the last match (after any R restarts) is kept.
    if recorders:
        path = recorders[-1].save(args.record)
        print(f"recorded {recorders[-1].ticks} ticks to {path}", file=sys.stderr)
    if gifs and gifs[-1].frames:
        print(f"wrote {gifs[-1].save(args.gif)}", file=sys.stderr)
    return match.result()

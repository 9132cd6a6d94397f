"""``soccer-sim replay FILE [--verify] [--gif OUT]``: check or watch a recorded match."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..errors import ConfigError


def register(sub: Any) -> None:
    """Add the ``replay`` subcommand."""
    p = sub.add_parser("replay", help="verify, watch or export a recorded match",
                       description="Play back a recording made with `soccer-sim match "
                       "--record FILE`. --verify re-simulates it and compares state "
                       "hashes tick by tick (exit 1 at the first divergence).")
    p.add_argument("file", metavar="FILE", help="a .npz recording")
    p.add_argument("--verify", action="store_true", help="re-simulate and compare hashes")
    p.add_argument("--gif", metavar="OUT", help="write an animated GIF of the recording")
    p.add_argument("--gif-fps", type=float, default=15.0, metavar="FPS",
                   help="GIF frame rate (default 15)")
    p.add_argument("--speed", type=float, default=1.0, metavar="X",
                   help="playback speed in the window (default 1)")
    p.add_argument("--headless", action="store_true", help="never open a window")
    p.add_argument("--json", action="store_true", help="print the verify result as JSON")
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    """Verify, export and/or play back."""
    from ..replay import ReplayFormatError, load, verify

    try:
        rec = load(args.file)
    except ReplayFormatError as exc:
        raise ConfigError(str(exc)) from None
    spec = rec.spec
    meta = rec.meta
    score = meta.get("score", {})
    if not args.json:
        print(f"{args.file}: {spec.field} {spec.team_size}v{spec.team_size}, "
              f"blue {spec.blue} {score.get('blue')} - {score.get('yellow')} "
              f"yellow {spec.yellow}, seed {spec.seed}, {rec.ticks} ticks")
    notes = rec.compatibility()
    for note in notes:
        print(f"note: {note}", file=sys.stderr)
    status = 0
    if args.verify:
        result = verify(rec)
        if args.json:
            print(json.dumps({"file": args.file, "ok": result.ok, "ticks": result.ticks,
                              "first_divergence": result.first_divergence,
                              "reason": result.reason, "notes": result.notes}))
        elif result.ok:
            print(f"verify: OK, {result.ticks} states match bit for bit")
        else:
            print(f"verify: FAILED at tick {result.first_divergence}: {result.reason}")
            if notes:
                print("verify: the recording comes from a different version or config "
                      "(see the notes above); that may be why", file=sys.stderr)
        status = 0 if result.ok else 1
    if args.gif:
        if args.gif_fps <= 0:
            raise ConfigError("--gif-fps must be positive", key_path="gif_fps")
        from ..render.match_window import gif_of_recording
        print(f"wrote {gif_of_recording(rec, args.gif, fps=args.gif_fps)}", file=sys.stderr)
    if not args.verify and not args.gif and not args.headless:
        from ..render import display_available
        if not display_available():
            print("soccer-sim: no display: nothing to show (use --verify or --gif)",
                  file=sys.stderr)
            return status
        from ..render.match_window import ReplayWindow
        window = ReplayWindow(rec, speed=args.speed)
        try:
            window.run()
        finally:
            window.close()
    return status

"""``soccer-sim match``: watch, play or run headless a match on a field with goals."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..control.params import ascii_int
from ..errors import ConfigError
from ..match.game import DEFAULT_DURATION, MAX_DURATION, Match, MatchSpec, parse_robot_ref
from . import COMMANDS
from .common import (
    act_limits,
    add_act_timeout,
    check_number,
    check_playback_speed,
    check_seed,
    flag_error,
    use_window,
    write_failed,
)
from .common import check_output as _check_output

MAX_GIF_FPS = 60.0  # frames per match second: a frame falls on a whole 60 Hz tick
# A headless run this long says how long it will take (measured on its first seconds).
LONG_RUN = 600.0  # s of match time
# s of match time: a longer match ends with its events, not the analysis' summary
SUMMARY_LIMIT = 3600.0
_FLAGS = {"seed": "--seed", "duration": "--duration", "team_size": "--team-size",
          "stuck_time": "--stuck-time"}


def register(sub: Any) -> None:
    """Add the ``match`` subcommand."""
    p = sub.add_parser("match", help=COMMANDS["match"],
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
    p.add_argument("--window-size", default=None, metavar="WxH",
                   help="the window's size in pixels (default: as large as the screen "
                   "allows with the field's aspect, 760x688 for vss on a 1366x768 screen; "
                   "the window is resizable)")
    p.add_argument("--sandbox", action="store_true",
                   help="a window where the mouse drags the ball and robots while play "
                   "runs; the referee never restarts play (no free ball, ball out or "
                   "fouls), only goals and their kickoffs count")
    p.add_argument("--speed", type=float, default=1.0, metavar="X",
                   help="playback speed in the window (default 1)")
    p.add_argument("--record", metavar="FILE", help="record the match to FILE (.npz)")
    p.add_argument("--gif", metavar="FILE", help="write an animated GIF of the match")
    p.add_argument("--gif-fps", type=float, default=15.0, metavar="FPS",
                   help="GIF (and MP4) frame rate in frames per match second; frames fall "
                        "on whole control ticks (default 15)")
    add_video_options(p)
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
    p.add_argument("--events", action="store_true",
                   help="list every event of the match (by default a short summary of the "
                        "analysis: possession, shots, fouls; see soccer-sim analyze)")
    from .analyze import add_html_option
    add_html_option(p)
    p.add_argument("--strict", action="store_true",
                   help="a failing controller stops the match with its traceback (exit 1) "
                        "instead of being benched")
    add_act_timeout(p, "its robots are benched")
    p.add_argument("--isolate", action="store_true",
                   help="run each team's controller in a process of its own (for code you "
                        "did not write: in-process a controller can do anything the "
                        "program can); it is never imported here")
    p.add_argument("--controller-logs", default=".", metavar="DIR",
                   help="what each team's controller prints goes to "
                        "DIR/soccer-sim-TEAM.log (made only when it prints; the first 1 MB "
                        "is kept; default the current directory)")
    p.set_defaults(handler=run)


def _spec(args: argparse.Namespace) -> MatchSpec:
    from pydantic import ValidationError

    from ..control import check_buildable
    from ..control.output import CappedLog, redirected

    args.act_limits = act_limits(args)
    refs = {}
    for team in ("blue", "yellow"):
        # An unknown name, a bad [key=value] or a failing __init__ fails here, before
        # anything runs.
        if args.isolate:  # checked where it will run, in its own process (see _isolated)
            from ..control import parse_spec
            ref = parse_spec(getattr(args, team), key_path=team)
        else:
            with redirected(CappedLog()):  # (what this trial build prints is dropped)
                # (--strict: the match raises it instead, with its traceback)
                ref = check_buildable(getattr(args, team), key_path=team,
                                      crash_is_error=not args.strict,
                                      timeout=args.act_limits["setup_timeout"])
        if ref.name == "keyboard":
            # Nobody could drive a whole team of keyboard robots: they would stand still.
            raise ConfigError(f"--{team} keyboard: use --human {team}:N to drive one robot "
                              "with the keyboard", key_path=team)
        refs[team] = ref
    extra: dict[str, Any] = {}
    if args.sensing is not None:
        from ..sim.sensing import parse_sensing
        extra["sensing"] = parse_sensing(args.sensing, key_path="sensing")
    if args.rules is not None:
        from ..sim.rules import load_rules
        extra["rules"] = load_rules(args.rules)
    check_seed("seed", args.seed)
    check_number("duration", args.duration, high=MAX_DURATION)
    try:
        spec = MatchSpec(field=args.field, team_size=args.team_size, blue=refs["blue"],
                         yellow=refs["yellow"], duration=args.duration, seed=args.seed,
                         stuck_time=args.stuck_time, **extra)
    except ValidationError as exc:
        raise flag_error(exc, _FLAGS) from None
    field_spec = spec.load_field()  # a bad field name fails here, as a ConfigError
    if spec.rules is not None:
        from ..sim.field import rules_problem
        problem = rules_problem(field_spec, spec.rules)
        if problem is not None:
            from ..sim.config import load_yaml

            # the key at fault in the rules file (the file itself was read fine)
            line, column = load_yaml(args.rules)[1].value_position(problem[0]) or (1, 1)
            raise ConfigError(f"{problem[1]} (on field {field_spec.name!r})",
                              file=args.rules, line=line, column=column,
                              key_path=".".join(problem[0]))
    if getattr(args, "sandbox", False):
        from ..sim.rules import sandbox_rules

        # (in the spec, so a recording of the sandbox verifies under the same rules)
        spec = spec.model_copy(update={"rules": sandbox_rules(spec.rules_for(field_spec))})
    return spec


def _logs(args: argparse.Namespace) -> Any:
    """The teams' controller logs in ``--controller-logs`` (checked now)."""
    from ..control.output import ControllerLogs

    for team in ("blue", "yellow"):
        check_output("controller-logs",
                     str(ControllerLogs(args.controller_logs, prefix="soccer-sim-")
                         .path_of(team)))
    return ControllerLogs(args.controller_logs, prefix="soccer-sim-")


def add_video_options(p: argparse.ArgumentParser) -> None:
    """--gif-size and --mp4, shared by ``match`` and ``replay``."""
    p.add_argument("--gif-size", default="480x400", metavar="WxH",
                   help="GIF (and MP4) frame size in pixels (default 480x400)")
    p.add_argument("--mp4", metavar="FILE",
                   help="write an H.264 MP4 video (needs the video extra: "
                        "pip install 'soccer_sim[video]')")


def video_size(text: str, flag: str = "gif-size", low: int = 16) -> tuple[int, int]:
    """``"640x480"`` -> (640, 480); anything else is a ConfigError naming ``--flag``."""
    width, sep, height = text.lower().partition("x")
    try:
        size = (ascii_int(width), ascii_int(height)) if sep else None
    except ValueError:
        size = None
    if size is None or not all(low <= v <= 4096 for v in size):
        raise ConfigError(f"--{flag} {text!r}: give WxH in pixels, each {low}..4096 "
                          "(e.g. 640x480)", key_path=flag.replace("-", "_"))
    return size


def check_video(args: argparse.Namespace) -> tuple[int, int]:
    """Check the video flags before anything runs; returns the frame size."""
    size = video_size(args.gif_size)
    check_output("gif", args.gif)
    check_output("mp4", args.mp4)
    if args.gif or args.mp4:
        check_number("gif-fps", args.gif_fps, high=MAX_GIF_FPS)
        from ..render.video import frame_size_problem

        problem = frame_size_problem(size)
        if problem is not None:
            raise ConfigError(f"--gif-size {args.gif_size!r}: {problem}", key_path="gif_size")
    if args.mp4:
        from ..errors import VideoExtraMissing
        from ..render.video import _imageio_ffmpeg

        try:
            _imageio_ffmpeg()
        except VideoExtraMissing as exc:
            raise ConfigError(str(exc), key_path="mp4") from None
    return size


def print_videos(args: argparse.Namespace, control_dt: float) -> None:
    """``wrote FILE (N fps)`` for each video written: the real rate, frames being
    taken on whole control ticks (a GIF's at least 20 ms apart)."""
    from ..render.video import frame_ticks

    for out, gif in ((args.gif, True), (args.mp4, False)):
        if out:
            fps = 1.0 / (frame_ticks(args.gif_fps, control_dt, gif=gif) * control_dt)
            print(f"wrote {out} ({fps:.4g} fps)", file=sys.stderr)


def check_output(flag: str, path: str | None) -> None:
    """Fail before the match, not after it, when its output cannot be written (see
    :func:`soccer_sim.commands.common.check_output`); videos need their suffix."""
    _check_output(flag, path, f".{flag}" if flag in ("gif", "mp4") else None)


def run(args: argparse.Namespace) -> int:
    """Play the match; print its result."""
    spec = _spec(args)
    check_playback_speed(args.speed)
    human = parse_robot_ref(args.human, spec.team_size) if args.human else None
    check_output("record", args.record)
    args.video_size = check_video(args)
    from .analyze import check_html
    check_html(args.html)
    args.window = (video_size(args.window_size, "window-size", low=200)
                   if args.window_size is not None else None)
    args.collectors = []  # the trace of the (last) match, for its summary and report
    # (the summary's trace holds every state: about 100 MB an hour of 3 v 3)
    args.want_trace = bool(args.html) or not (args.json or args.events
                                              or spec.duration > SUMMARY_LIMIT)
    window = use_window(args.headless)
    if args.sandbox and not window:
        why = "--headless was given" if args.headless else "no display answers"
        raise ConfigError(f"--sandbox is a window to drag the ball and robots in, and {why}",
                          key_path="sandbox")
    if human is not None and not window:
        if not args.headless:
            raise ConfigError("--human needs a window and no display answers (add "
                              "--headless to play the match with the AI alone)",
                              key_path="human")
        print("soccer-sim: --headless: --human is ignored, the AI plays every robot",
              file=sys.stderr)
    args.logs = _logs(args)
    if window:
        result = _run_window(spec, args, human)
    else:
        result = _run_headless(spec, args)
    for line in args.logs.summary():
        print(f"soccer-sim: {line}", file=sys.stderr)
    args.logs.close()
    if result is None:
        return 0
    for line in exit_lines(result, args):
        print(line, file=sys.stderr)
    if args.json:
        print(json.dumps(result.to_dict()))
    elif args.events or not args.collectors:
        print(result.summary())
    if not args.collectors or ((args.json or args.events) and not args.html):
        return 0
    from ..analysis import analyze
    from .analyze import write_outputs

    trace = args.collectors[-1].trace()
    analysis = analyze(trace)
    if not (args.json or args.events):
        # the result's first line (score, speed, seed), then the analysis' short summary
        print(result.summary().splitlines()[0])
        print("\n".join(analysis.summary(robots=False).splitlines()[1:]))
        for line in result.benched():  # a failing controller is never left unsaid
            print(line)
        more = (f"soccer-sim analyze {args.record}" if args.record
                else "--record FILE, then soccer-sim analyze FILE")
        print(f"  ({len(result.events)} events: --events lists them; {more} says more)")
    write_outputs(analysis, trace, None, args.html, quiet=args.json)
    return 0


_EXIT = "ControllerExit: the controller called "  # (its failure's text, see errors.py)


def exit_lines(result: Any, args: argparse.Namespace) -> list[str]:
    """One line for each team whose controller called ``os._exit`` in-process (caught:
    benched, see control/exits.py), naming the controller and saying what became of
    the match and of its recording: such a controller meant to end the program."""
    lines = []
    done: set[str] = set()
    for event in result.events:
        detail = event.detail or ""
        if event.kind != "controller_error" or _EXIT not in detail or event.team in done:
            continue
        done.add(event.team)
        stage, _, what = detail.partition(_EXIT)
        stage = stage.removesuffix(" failed: ") or "act"
        if not args.record:
            recording = "nothing was recorded (no --record)"
        elif getattr(args, "recorded", None):
            recording = f"the recording was saved to {args.recorded}"
        else:
            recording = f"the recording {args.record} could not be written"
        lines.append(f"soccer-sim match: {event.team}'s controller "
                     f"{result.controllers.get(event.team, '?')!r} called {what} in its "
                     f"{stage} at {event.time:.2f} s: the process was kept, its robots "
                     f"were benched and the match played on; {recording}")
    return lines


def _isolated(spec: MatchSpec, args: argparse.Namespace) -> dict[int | str, Any]:
    """``--isolate``: each team's controller built in a process of its own; one that
    cannot be built there (a bad name or parameter, a failing ``__init__``) is one line,
    exit 2, before the match."""
    if not getattr(args, "isolate", False):
        return {}
    from ..errors import ReportedFailure
    from ..tournament.isolation import ProcessController

    proxies: dict[int | str, Any] = {}
    limits = args.act_limits
    try:
        for team in ("blue", "yellow"):
            # a robot controller runs one instance per robot in its team's process; both
            # are started, then waited for (they build at the same time)
            proxies[team] = ProcessController(
                spec.controller(team), mode="auto", budget=limits["act_timeout"],
                setup_timeout=limits["setup_timeout"], log=args.logs[team], wait=False)
        for key, proxy in proxies.items():
            ref = spec.controller(str(key))
            try:
                proxy.wait_ready()
            except ReportedFailure as exc:
                text = str(exc.failure)
                mistake = "ControllerNameError: "  # a bad name or parameter, found there
                text = text.removeprefix(mistake) if text.startswith(mistake) \
                    else f"controller {ref.label!r}: __init__ failed: {text}"
                raise ConfigError(f"{text} (in its own process)", key_path=str(key)) from None
    except BaseException:
        _close(proxies)
        raise
    return proxies


def _close(proxies: dict[int | str, Any]) -> None:
    for proxy in proxies.values():
        proxy.close()


def _collect(match: Match, args: argparse.Namespace, recorder: Any = None) -> Match:
    """Attach the analysis' trace collector (it only reads: the match plays the same);
    with the match's ``recorder``, it reads that one's numbers."""
    # (callers that build their own args, without run()'s additions, collect nothing)
    if getattr(args, "want_trace", False):
        from ..analysis import TraceCollector

        args.collectors[:] = [TraceCollector(match, recorder)]
    return match


def _run_headless(spec: MatchSpec, args: argparse.Namespace) -> Any:
    proxies = _isolated(spec, args)
    try:
        return _play_headless(spec, args, proxies)
    finally:
        _close(proxies)


def _play_headless(spec: MatchSpec, args: argparse.Namespace,
                   proxies: dict[int | str, Any]) -> Any:
    from ..replay.recording import Recorder

    match = Match(spec, strict=args.strict, logs=args.logs, controllers=proxies or None,
                  **args.act_limits)
    recorder = Recorder(match) if args.record else None
    _collect(match, args, recorder)
    if spec.duration > LONG_RUN and not args.json and not (args.gif or args.mp4):
        _say_how_long(match)
    if (args.gif or args.mp4) and not args.json:  # a video takes a while: say how far
        from .progress import MatchProgress

        match.tick_hooks.append(MatchProgress("GIF" if args.gif else "MP4", spec.duration))
    if args.gif or args.mp4:
        from ..render.video import record_gif_of_match
        result, _ = record_gif_of_match(match, args.gif, fps=args.gif_fps,
                                        size=args.video_size, mp4=args.mp4)
        if not args.json:
            print_videos(args, spec.control_dt)
    else:
        result = match.run()
    if recorder is not None:
        _save_recording(recorder, args)
    return result


def _save_recording(recorder: Any, args: argparse.Namespace) -> None:
    try:
        path = recorder.save(args.record)
    except OSError as exc:  # disk full, a read-only mount: the result is still printed
        print(write_failed("the recording", args.record, exc), file=sys.stderr)
        return
    args.recorded = path
    if not args.json:
        print(f"recorded {recorder.ticks} ticks to {path}", file=sys.stderr)


def _say_how_long(match: Match) -> None:
    """Play the first 10 s of match time, then say on stderr how long the rest takes."""
    import time

    start = time.perf_counter()
    ticks = round(10.0 / match.spec.control_dt)
    for _ in range(ticks):
        if match.finished:
            return
        match.step()
    elapsed = time.perf_counter() - start
    match.wall_time += elapsed  # the result's real-time factor counts these seconds too
    rate = 10.0 / max(elapsed, 1e-9)  # match s per real s
    left = (match.spec.duration - match.time) / rate
    print(f"soccer-sim: a {match.spec.duration:g} s match: about {left:.0f} s more here "
          f"({rate:.0f}x real time)", file=sys.stderr, flush=True)


def _run_window(spec: MatchSpec, args: argparse.Namespace,
                human: tuple[str, int] | None) -> Any:
    from ..render.match_window import MatchWindow
    from ..render.video import GifWriter
    from ..replay.recording import Recorder

    recorders: list[Recorder] = []
    gifs: list[GifWriter] = []

    def record(match: Match) -> Recorder:
        recorders.append(Recorder(match))
        return recorders[-1]

    def gif_factory(match: Match) -> GifWriter:
        world = match.world
        for old in gifs:  # R restarted the match: only the last one is kept
            old.abort()
        gifs.append(GifWriter(match.field, [world.robot_team(i) for i in world.robot_ids],
                              [world.robot_spec(i) for i in world.robot_ids],
                              fps=args.gif_fps, control_dt=world.control_dt,
                              size=args.video_size, path=args.gif, mp4=args.mp4,
                              gif=args.gif is not None))
        return gifs[-1]

    live: list[dict[int | str, Any]] = []  # --isolate: the processes of the match shown

    def new_match() -> Match:
        for old in live:  # R restarted the match: a new one, new processes
            _close(old)
        live[:] = [_isolated(spec, args)]
        return _collect(Match(spec, strict=args.strict, logs=getattr(args, "logs", None),
                              controllers=live[0] or None, **args.act_limits), args)

    window = MatchWindow(new_match,
                         human=human, speed=args.speed, size=getattr(args, "window", None),
                         sandbox=getattr(args, "sandbox", False),
                         record=record if args.record else None,
                         gif_factory=gif_factory if args.gif or args.mp4 else None)
    try:
        match = window.run()
    except BaseException:  # --strict, Ctrl-C: the last match's videos are not kept
        for writer in gifs[-1:]:
            writer.abort()
        raise
    finally:
        window.close()
        for old in live:
            _close(old)
    # Only the last match (after any R restarts) is kept.
    if recorders:
        _save_recording(recorders[-1], args)
    if gifs and gifs[-1].frames:
        gifs[-1].save()
        print_videos(args, spec.control_dt)
    return match.result()

"""The match window (watch or play with the keyboard), replay playback and GIFs.

Built on :class:`soccer_sim.render.Renderer`. The window loops never read the
keyboard state from pygame directly: they keep the set of held keys from
KEYDOWN/KEYUP events, so synthetic events posted in a test drive them exactly
like real keys, and the keyboard controller only ever sees key names.

Match window keys: arrows (or WASD) drive the selected robot, Tab selects the
next robot of the human's team, Space pauses, N steps one tick while paused,
R restarts, + / - change speed, Esc quits. Replay window: Space pauses,
Left/Right seek 1 s (Shift: 5 s), , / . step one tick, Home/End, + / -, Esc.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
import pygame

from ..match.referee import MatchEvent
from ..sim.field import FieldSpec, RobotSpec
from ..sim.state import WorldState
from .overlays import Banner, Circle, Hud, Overlay, ScoreBand
from .playback import frame_loop
from .playback import speed_step as _speed_step
from .renderer import Renderer, score_band_height
from .transform import field_extent
from .video import MIN_FRAME_INTERVAL, GifStream, Mp4Stream

if TYPE_CHECKING:
    from ..match.game import Match, MatchResult
    from ..replay.recording import Recorder, Recording

DEFAULT_SIZE = (900, 820)  # px, window (room for the HUD above the field)
_MAX_TICKS_PER_FRAME = 64  # a slow frame never makes the sim run away

GOAL_PAUSE = 1.5  # s of real time the window holds "GOAL!" before the kickoff
CALL_HOLD = 3.0  # s of match time a referee call stays on the HUD
WINDOW_BAND_ROWS = 3  # under the score: controllers, you / state, the referee's call
GIF_BAND_ROWS = 1  # under the score: the referee's call
_HELP_SIZE = 16  # px, font of the key help line at the bottom of a window
_CALL_KINDS = frozenset({"goal", "foul", "ball_out", "free_kick", "goal_kick",
                         "penalty_kick", "free_ball", "half_time"})

HELP_MATCH = "arrows drive  Tab robot  Space pause  N step  R restart  +/- speed  Esc quit"
HELP_REPLAY = "Space pause  Left/Right seek  , . step  Home/End  +/- speed  Esc quit"


def window_view(field: FieldSpec, top: float = 0.24,
                bottom: float = 0.07) -> tuple[float, float, float, float]:
    """The view box of a match or replay window: the field with a band above it for
    the HUD and one below for the key help (``top``, ``bottom``: shares of the
    field's height), so neither hides a robot or the ball."""
    x0, y0, x1, y1 = field_extent(field)
    h = y1 - y0
    return (x0, y0 - bottom * h, x1, y1 + top * h)


def band_view(field: FieldSpec, size: tuple[int, int], top_px: int, bottom_px: int = 0,
              margin: int = 16, gap: int = 4) -> tuple[float, float, float, float]:
    """The view box that puts the field, as large as fits, right under a band of
    ``top_px`` px at the top of a ``size`` picture (``gap`` px between them), with
    ``bottom_px`` px kept free at the bottom (a help line). Room to spare is split
    above and below the field: the band stays only as tall as its content."""
    x0, y0, x1, y1 = field_extent(field)
    width, height = size
    top = max(0, top_px + gap - margin)  # the band replaces the top margin
    scale = min((width - 2 * margin) / (x1 - x0),
                (height - 2 * margin - top - bottom_px) / (y1 - y0))
    if scale <= 0:
        raise ValueError(f"size {size} leaves no room for the field under the HUD")
    spare = height - 2 * margin - top - bottom_px - scale * (y1 - y0)
    return (x0, y0 - (bottom_px + spare / 2) / scale, x1, y1 + (top + spare / 2) / scale)


def clock_text(time: float, duration: float, *, half: int = 1, halves: int = 1,
               speed: float | None = None) -> str:
    """The clock on the score row: match time / the match's duration (the referee's:
    halves × their length when the rules set one), the half when there are several,
    the speed in a window."""
    text = f"{time:5.1f} / {duration:.0f} s"
    if halves > 1:
        text = f"half {half}/{halves}   " + text
    if speed is not None:
        text += f"   x{speed:g}"
    return text


def _field(event: MatchEvent | Mapping[str, Any], name: str) -> Any:
    return event.get(name) if isinstance(event, Mapping) else getattr(event, name)


def _team_ids(teams: Mapping[str, Sequence[int]] | Sequence[str]) -> dict[str, list[int]]:
    if isinstance(teams, Mapping):
        return {team: list(ids) for team, ids in teams.items()}
    ids: dict[str, list[int]] = {}
    for robot_id, team in enumerate(teams):
        ids.setdefault(team, []).append(robot_id)
    return ids


def call_label(event: MatchEvent | Mapping[str, Any],
               teams: Mapping[str, Sequence[int]] | Sequence[str]) -> str:
    """One referee call in words: ``"FOUL yellow 1: robot in goal"``, ``"FREE KICK
    blue"``. Robots are named by team index, as on the HUD."""
    kind = str(_field(event, "kind"))
    team = _field(event, "team")
    reason = _field(event, "reason")
    words = kind.replace("_", " ").upper()
    if kind == "foul":
        robot = _field(event, "robot")
        who = team or ""
        if robot is not None and team is not None:
            members = _team_ids(teams).get(team, [])
            who = f"{team} {members.index(robot)}" if robot in members else team
        return f"FOUL {who}: {str(reason or '?').replace('_', ' ')}".replace("  ", " ")
    if kind == "ball_out":
        return f"OUT over the {str(reason or '?').replace('_', ' ')}"
    if kind == "penalty_kick":
        words = "PENALTY"
    return f"{words} {team}" if team else words


def call_text(events: Sequence[MatchEvent | Mapping[str, Any]], now: float,
              teams: Mapping[str, Sequence[int]] | Sequence[str],
              hold: float = CALL_HOLD) -> str | None:
    """The referee's latest calls (fouls, ball out, restarts, goals, half time) of the
    last ``hold`` s before ``now``, at most three, oldest first; None when there is none."""
    found: list[str] = []
    for event in reversed(events):
        t = float(_field(event, "time"))
        if t > now + 1e-9:
            continue  # a replay's later events
        if t < now - hold - 1e-9:
            break
        if _field(event, "kind") in _CALL_KINDS:
            found.append(call_label(event, teams))
            if len(found) == 3:
                break
    return "  >  ".join(reversed(found)) if found else None


def match_hud(score: dict[str, int], time: float, duration: float,
              controllers: dict[str, str], *, selected: str | None = None,
              speed: float = 1.0, paused: bool = False, finished: bool = False,
              benched: Sequence[str] = ()) -> list[str]:
    """The HUD's lines: score, clock, controllers, selected robot, benched robots
    (whose controller failed), state."""
    lines = [f"BLUE {score['blue']} - {score['yellow']} YELLOW",
             f"{time:6.1f} / {duration:.0f} s   x{speed:g}",
             f"blue: {controllers['blue']}   yellow: {controllers['yellow']}"]
    if selected:
        lines.append(f"you: {selected}")
    if benched:
        lines.append("benched (controller error): " + ", ".join(benched))
    if finished:
        lines.append("FULL TIME  (R restart, Esc quit)")
    elif paused:
        lines.append("PAUSED  (N step, Space resume)")
    return lines


def frame_ticks(fps: float, control_dt: float, gif: bool = True) -> int:
    """Whole control ticks between two video frames for a wanted ``fps``: frames are
    taken on ticks, so the video's real rate is ``1 / (ticks * control_dt)``. A GIF's
    frames are at least 20 ms apart (players show none faster)."""
    if not (fps > 0 and math.isfinite(fps)):
        raise ValueError(f"fps must be a positive number, got {fps}")
    every = max(1, round(1.0 / (fps * control_dt)))
    if gif:
        every = max(every, math.ceil(MIN_FRAME_INTERVAL / control_dt - 1e-9))
    return every


class GifWriter:
    """Draws a frame every whole number of ticks and streams it to an animated GIF
    (``path``) and/or an H.264 MP4 (``mp4``, needs the ``video`` extra) as it goes:
    memory stays flat however long the match. The two share the frame times; the
    real frame rate is :attr:`fps`.

    Without ``path`` (the older use: ``save(path)`` at the end) the GIF streams to
    a temporary file that :meth:`save` moves into place.
    """

    def __init__(self, field: FieldSpec, teams: Sequence[str], specs: Sequence[RobotSpec],
                 *, fps: float, control_dt: float, size: tuple[int, int] = (480, 400),
                 path: str | Path | None = None, mp4: str | Path | None = None,
                 gif: bool = True) -> None:
        if fps <= 0:
            raise ValueError("GIF fps must be positive")
        gif = gif or path is not None
        self.hud_size = max(10, round(16 * size[1] / 400))  # px, as 16 px at 400 px high
        # A band above the field for the score, the clock and the referee's call.
        band = score_band_height(GIF_BAND_ROWS, self.hud_size)
        self.renderer = Renderer(field, size=size, mode="rgb_array",
                                 view=band_view(field, size, band))
        self.teams = list(teams)
        self.specs = list(specs)
        self.every = frame_ticks(fps, control_dt, gif=gif)  # ticks between frames
        self.fps = 1.0 / (self.every * control_dt)  # the real frame rate, per match second
        self._temporary = gif and path is None
        if gif:
            target = Path(path) if path is not None else \
                Path(tempfile.gettempdir()) / f"soccer_sim-{os.getpid()}-{id(self)}.gif"
            self.gif: GifStream | None = GifStream(target, self.every * control_dt)
        else:
            self.gif = None
        self.mp4 = Mp4Stream(mp4, self.fps) if mp4 is not None else None
        self.frames = 0  # frames drawn

    def band(self, score: Mapping[str, int], clock: str, call: str | None) -> ScoreBand:
        """The HUD band of a frame: the score in the team colours, the clock, a call."""
        return ScoreBand(list(score.items()), clock, call=call, rows=GIF_BAND_ROWS,
                         size=self.hud_size)

    def add(self, state: WorldState, hud: Sequence[str] | ScoreBand = ()) -> None:
        """Draw one frame now and write it out (``hud``: a band, or lines in a corner)."""
        overlays: list[Overlay] = []
        if isinstance(hud, ScoreBand):
            overlays.append(hud)
        elif hud:
            overlays.append(Hud(list(hud), size=self.hud_size))
        self.renderer.draw(state, self.teams, specs=self.specs, overlays=overlays)
        rgb = self.renderer.rgb_array()
        if self.gif is not None:
            self.gif.add(rgb)
        if self.mp4 is not None:
            self.mp4.add(rgb)
        self.frames += 1

    def offer(self, tick: int, state: WorldState,
              hud: Sequence[str] | ScoreBand | Callable[[], ScoreBand] = ()) -> None:
        """Draw a frame if ``tick`` falls on the video's frame rate (``hud`` may be a
        function, called only then)."""
        if tick % self.every == 0:
            self.add(state, hud() if callable(hud) else hud)

    def save(self, path: str | Path | None = None) -> Path:
        """Finish the files; returns the GIF's path (the MP4's when there is no GIF)."""
        if not self.frames:
            raise ValueError("no frames to write")
        out: Path | None = None
        if self.mp4 is not None:
            out = self.mp4.close()
        if self.gif is not None:
            out = self.gif.close()
            if self._temporary:
                if path is None:
                    raise ValueError("give the GIF's path")
                final = Path(path)
                final.parent.mkdir(parents=True, exist_ok=True)
                shutil.move(out, final)
                out = final
        assert out is not None
        return out

    def abort(self) -> None:
        """Drop the unfinished files (a window restarted the match)."""
        if self.gif is not None:
            self.gif.abort()
        if self.mp4 is not None:
            self.mp4.abort()


def benched_labels(benched: dict[int, float], teams: dict[str, list[int]] | Sequence[str],
                   now: float) -> list[str]:
    """HUD labels of the robots benched by ``now``: ``"blue 0 at 1.0 s"`` (team index).

    ``teams`` is either team name -> robot ids or the team of each robot id.
    """
    if isinstance(teams, dict):
        ids = teams
    else:
        ids = {}
        for robot_id, team in enumerate(teams):
            ids.setdefault(team, []).append(robot_id)
    out = []
    for robot_id, t in sorted(benched.items()):
        if t <= now + 1e-9:
            team = next(name for name, members in ids.items() if robot_id in members)
            out.append(f"{team} {ids[team].index(robot_id)} at {t:.1f} s")
    return out


def record_gif_of_match(match: Match, path: str | Path | None, fps: float = 15.0,
                        size: tuple[int, int] = (480, 400), *,
                        mp4: str | Path | None = None) -> tuple[MatchResult, Path]:
    """Play ``match`` headless to the end, streaming a GIF to ``path`` and/or an MP4 to
    ``mp4``; returns (result, the GIF's path or else the MP4's)."""
    import time as _time

    world = match.world
    writer = GifWriter(match.field, [world.robot_team(i) for i in world.robot_ids],
                       [world.robot_spec(i) for i in world.robot_ids], fps=fps,
                       control_dt=world.control_dt, size=size, path=path, mp4=mp4,
                       gif=path is not None)
    def hud() -> ScoreBand:
        return writer.band(match.score, _match_clock(match), call_text(
            match.events, match.time, match.teams))

    start = _time.perf_counter()
    try:
        writer.add(match.state(), hud())
        while not match.finished:
            match.step()
            writer.offer(world.tick, match.state(), hud)
    except BaseException:  # --strict, Ctrl-C: no half video, beside the path or on it
        writer.abort()
        raise
    match.wall_time += _time.perf_counter() - start
    return match.result(), writer.save()


def _match_clock(match: Match, speed: float | None = None) -> str:
    ref = match.referee
    return clock_text(match.time, ref.duration, half=ref.half,
                      halves=ref.rules.halves.count, speed=speed)


def _recording_clock(rec: Recording, k: int, speed: float | None = None) -> str:
    """The clock of a recording at tick ``k``: its rules' duration and half."""
    halves = rec.spec.rules_for(rec.field_spec).halves
    duration = halves.count * halves.length if halves.length is not None \
        else rec.spec.duration
    now = float(rec.times[k])
    half = 1 + sum(1 for e in rec.meta.get("events", [])
                   if e.get("kind") == "half_time" and float(e["time"]) <= now + 1e-9)
    return clock_text(now, duration, half=min(half, halves.count), halves=halves.count,
                      speed=speed)


_WINDOW_HUD_SIZE = 20  # px, font of the window's HUD lines


def _window_band_view(field: FieldSpec, size: tuple[int, int]) -> tuple[float, float,
                                                                       float, float]:
    pygame.font.init()
    # the key help: one line of a Hud (padding 5 px above and below, 6 px from the edge)
    help_px = pygame.font.Font(None, _HELP_SIZE).get_linesize() + 2 * 5 + 6
    return band_view(field, size, score_band_height(WINDOW_BAND_ROWS, _WINDOW_HUD_SIZE),
                     help_px)


class MatchWindow:
    """Shows a match live and lets a human drive one robot.

    ``make_match`` builds a fresh match (used at start and on R); ``human`` is
    (team, index) of the robot the keyboard drives first, or None to watch.
    """

    def __init__(self, make_match: Callable[[], Match], *,
                 human: tuple[str, int] | None = None, speed: float = 1.0,
                 size: tuple[int, int] = DEFAULT_SIZE, fps: float = 60.0,
                 record: Callable[[Match], Recorder] | None = None,
                 gif_factory: Callable[[Match], GifWriter] | None = None) -> None:
        from ..control import build

        self.make_match = make_match
        self.human = human
        self.speed = speed
        self.fps = fps
        self.record = record
        self.gif_factory = gif_factory
        self.keyboard: Any = build("keyboard")  # it is handed the held keys each frame
        self.held: set[str] = set()
        self.paused = False
        self.quit = False
        self.frames = 0
        self.celebration: tuple[Banner, float] | None = None  # banner, real s left
        self._frozen: WorldState | None = None  # the moment of the goal, under the banner
        pygame.display.init()  # the event queue needs it even without a window
        self.match = self._new_match()
        self.renderer = Renderer(self.match.field, size=size, mode="human",
                                 title="soccer-sim match", view=_window_band_view(
                                     self.match.field, size))

    # ----------------------------------------------------------------- setup
    def _new_match(self) -> Match:
        match = self.make_match()
        self.recorder = self.record(match) if self.record else None
        self.gif = self.gif_factory(match) if self.gif_factory else None
        if self.gif is not None:
            self.gif.add(match.state(), self._gif_band(match))
        self.selected: int | None = None
        self.celebration = None
        self._frozen = None
        if self.human is not None:
            team, index = self.human
            self.selected = match.teams[team][index]
            match.set_controller(self.selected, self.keyboard)
        self._sim_due = match.time
        return match

    def restart(self) -> None:
        """Start the match again from its kickoff (R)."""
        self.match = self._new_match()

    def select_next(self) -> None:
        """Hand the keyboard to the next robot of the human's team (Tab)."""
        if self.selected is None or self.human is None:
            return
        match = self.match
        team = self.human[0]
        ids = match.teams[team]
        old = self.selected
        # Skip robots whose controller failed: they stay benched (and a recording's
        # verify checks that they never move again on their own).
        free = [i for i in ids if i not in match.benched or i == old]
        new = free[(free.index(old) + 1) % len(free)]
        match.set_controller(old, None)  # back to its team's controller
        self.selected = new
        match.set_controller(new, self.keyboard)

    # ---------------------------------------------------------------- events
    def handle(self, event: Any) -> None:
        """React to one pygame event."""
        if event.type == pygame.QUIT:
            self.quit = True
        elif event.type == pygame.KEYDOWN:
            name = pygame.key.name(event.key)
            self.held.add(name)
            key = event.key
            if key == pygame.K_ESCAPE:
                self.quit = True
            elif key == pygame.K_SPACE:
                self.paused = not self.paused
            elif key == pygame.K_n and self.paused:
                self._tick()
            elif key == pygame.K_r:
                self.restart()
            elif key == pygame.K_TAB:
                self.select_next()
            elif key in (pygame.K_PLUS, pygame.K_EQUALS, pygame.K_KP_PLUS):
                self.speed = _speed_step(self.speed, True)
            elif key in (pygame.K_MINUS, pygame.K_KP_MINUS):
                self.speed = _speed_step(self.speed, False)
        elif event.type == pygame.KEYUP:
            self.held.discard(pygame.key.name(event.key))

    # ------------------------------------------------------------------ loop
    def _tick(self) -> None:
        match = self.match
        if match.finished:
            return
        self.keyboard.set_keys(self.held)
        before = match.state()
        events = match.step()
        if self.gif is not None:
            self.gif.offer(match.world.tick, match.state(), lambda: self._gif_band(match))
        goal = next((e for e in events if e.kind == "goal"), None)
        if goal is not None and goal.team is not None:
            # Hold the picture of the goal under a banner before the kickoff: real time
            # only; the match (and its recording, GIF and result) does not tick meanwhile.
            blue, yellow = match.score["blue"], match.score["yellow"]
            banner = Banner("GOAL!", f"{goal.team} scores   {blue} - {yellow}",
                            self.renderer.team_colour(goal.team)
                            if hasattr(self, "renderer") else None)
            self.celebration = (banner, GOAL_PAUSE)
            self._frozen = before

    def _gif_band(self, match: Match) -> ScoreBand:
        assert self.gif is not None
        return self.gif.band(match.score, _match_clock(match),
                             call_text(match.events, match.time, match.teams))

    def band(self, match: Match | None = None) -> ScoreBand:
        """The HUD band: score in the team colours, clock, controllers (with the
        human's robot), the selected robot and state, and the referee's latest call."""
        match = match or self.match
        lines = self._hud(match)
        status = "   ".join(lines[3:])
        call = call_text(match.events, match.time, match.teams)
        return ScoreBand(list(match.score.items()), _match_clock(match, self.speed),
                         [lines[2], status], call=call, rows=WINDOW_BAND_ROWS,
                         size=_WINDOW_HUD_SIZE)

    def _hud(self, match: Match) -> list[str]:
        selected = None
        if self.human is not None and getattr(self, "selected", None) is not None:
            team = self.human[0]
            k = match.teams[team].index(self.selected)  # type: ignore[arg-type]
            selected = f"{team} robot {k} (id {self.selected})"
        return match_hud(match.score, match.time, match.referee.duration,
                         match.result().controllers, selected=selected, speed=self.speed,
                         paused=self.paused, finished=match.finished,
                         benched=benched_labels(match.benched, match.teams, match.time))

    def advance(self, dt: float) -> int:
        """Play the ticks due after ``dt`` s of real time; returns how many ran."""
        match = self.match
        if self.celebration is not None:
            banner, left = self.celebration
            self.celebration = (banner, left - dt) if left - dt > 1e-9 else None
            if self.celebration is None:
                self._frozen = None
            self._sim_due = match.time
            return 0
        if self.paused or match.finished:
            self._sim_due = match.time
            return 0
        self._sim_due += dt * self.speed
        ran = 0
        while match.time + 1e-9 < self._sim_due and not match.finished \
                and ran < _MAX_TICKS_PER_FRAME and self.celebration is None:
            self._tick()
            ran += 1
        if self.celebration is not None:
            self._sim_due = match.time  # the ticks due after the goal wait for the kickoff
        if ran == _MAX_TICKS_PER_FRAME:
            self._sim_due = match.time  # we cannot keep up: slow down, don't queue up
        return ran

    def draw(self) -> None:
        """Draw the current frame (and show it, in a window)."""
        match = self.match
        world = match.world
        overlays: list[Overlay] = []
        state = self._frozen if self._frozen is not None else match.state()
        if self.selected is not None:
            x, y = (float(v) for v in state.robots[self.selected][:2])
            spec = world.robot_spec(self.selected)
            # Clear of the robot however small it is drawn (robots have a minimum size).
            drawn = max(spec.size / 2 * self.renderer.transform.scale,
                        self.renderer.style.min_robot_radius)
            ring = max(spec.radius * 1.6, (drawn + 4) / self.renderer.transform.scale)
            overlays.append(Circle((x, y), ring, (255, 255, 255), 2))
        overlays.append(self.band(match))
        overlays.append(Hud([HELP_MATCH], corner="bottomleft", size=_HELP_SIZE))
        if self.celebration is not None:
            overlays.append(self.celebration[0])
        self.renderer.draw(state, [world.robot_team(i) for i in world.robot_ids],
                           specs=[world.robot_spec(i) for i in world.robot_ids],
                           overlays=overlays)
        self.renderer.present()

    def run(self, max_frames: int | None = None, realtime: bool = True) -> Match:
        """The window loop; returns the last match. ``realtime=False`` advances
        exactly one frame period per frame (tests), instead of the wall clock."""
        import time as _time

        def frame(dt: float) -> None:
            match, start = self.match, _time.perf_counter()
            self.advance(min(dt, 0.1))
            self.draw()
            if match is self.match:  # real time spent on this match, drawing included
                match.wall_time += dt if realtime else _time.perf_counter() - start
            self.frames += 1

        left = None if max_frames is None else max_frames - self.frames
        frame_loop(self.handle, frame, fps=self.fps, done=lambda: self.quit,
                   max_frames=left, realtime=realtime)
        return self.match

    def close(self) -> None:
        """Close the window."""
        self.renderer.close()


class ReplayWindow:
    """Plays a recording back from its stored states, with pause and seek."""

    def __init__(self, recording: Recording, *, speed: float = 1.0,
                 size: tuple[int, int] = DEFAULT_SIZE, fps: float = 60.0) -> None:
        self.rec = recording
        self.spec = recording.spec
        self.field = recording.field_spec
        self.teams = recording.teams
        self.speed = speed
        self.fps = fps
        self.paused = False
        self.quit = False
        self.frames = 0
        self.position = 0.0  # in ticks (fractional while playing)
        self.held_shift = False
        dt = recording.times[1] - recording.times[0] if recording.ticks else self.spec.control_dt
        self.control_dt = float(dt)
        names: dict[str, list[str]] = {"blue": [], "yellow": []}
        for r in recording.meta["robots"]:
            names[r["team"]].append(r["controller"])
        self.controllers = {team: ",".join(sorted(set(v))) or "?" for team, v in names.items()}
        pygame.display.init()
        self.renderer = Renderer(self.field, size=size, mode="human", title="soccer-sim replay",
                                 view=_window_band_view(self.field, size))

    @property
    def tick(self) -> int:
        """The tick shown now."""
        return max(0, min(self.rec.ticks, math.floor(self.position + 1e-9)))

    def seek(self, ticks: float) -> None:
        """Move by ``ticks`` (negative: back), clamped to the recording."""
        self.position = max(0.0, min(float(self.rec.ticks), self.position + ticks))

    def handle(self, event: Any) -> None:
        """React to one pygame event."""
        if event.type == pygame.QUIT:
            self.quit = True
        elif event.type == pygame.KEYDOWN:
            key = event.key
            mods = getattr(event, "mod", 0)
            one_s = 1.0 / self.control_dt
            jump = 5 * one_s if mods & pygame.KMOD_SHIFT else one_s
            if key == pygame.K_ESCAPE:
                self.quit = True
            elif key == pygame.K_SPACE:
                self.paused = not self.paused
            elif key == pygame.K_RIGHT:
                self.seek(jump)
            elif key == pygame.K_LEFT:
                self.seek(-jump)
            elif key == pygame.K_PERIOD:
                self.paused = True
                self.position = float(self.tick)
                self.seek(1)
            elif key == pygame.K_COMMA:
                self.paused = True
                self.position = float(self.tick)
                self.seek(-1)
            elif key == pygame.K_HOME:
                self.position = 0.0
            elif key == pygame.K_END:
                self.position = float(self.rec.ticks)
            elif key in (pygame.K_PLUS, pygame.K_EQUALS, pygame.K_KP_PLUS):
                self.speed = _speed_step(self.speed, True)
            elif key in (pygame.K_MINUS, pygame.K_KP_MINUS):
                self.speed = _speed_step(self.speed, False)

    def hud(self) -> list[str]:
        """The HUD's lines."""
        k = self.tick
        now = float(self.rec.times[k])
        halves = self.spec.rules_for(self.field).halves
        duration = halves.count * halves.length if halves.length is not None \
            else self.spec.duration
        lines = match_hud(self.rec.score_at(k), now, duration,
                          self.controllers, speed=self.speed, paused=self.paused,
                          benched=benched_labels(self.rec.benched(), self.teams, now))
        lines.insert(2, f"replay tick {k} / {self.rec.ticks}")
        # The replay steps with , and . (N is the match window's key).
        return [("PAUSED  (, . step, Space resume)" if line.startswith("PAUSED") else line)
                for line in lines]

    def band(self) -> ScoreBand:
        """The HUD band: score in the team colours, clock, tick, the latest call."""
        k = self.tick
        lines = self.hud()
        now = float(self.rec.times[k])
        return ScoreBand(list(self.rec.score_at(k).items()),
                         _recording_clock(self.rec, k, self.speed),
                         [lines[3], "   ".join([lines[2], *lines[4:]])],
                         call=call_text(self.rec.meta.get("events", []), now, self.teams),
                         rows=WINDOW_BAND_ROWS, size=_WINDOW_HUD_SIZE)

    def draw(self) -> None:
        """Draw the current frame."""
        state = self.rec.state(self.tick)
        self.renderer.draw(state, self.teams,
                           overlays=[self.band(),
                                     Hud([HELP_REPLAY], corner="bottomleft", size=_HELP_SIZE)])
        self.renderer.present()

    def run(self, max_frames: int | None = None, realtime: bool = True) -> None:
        """The playback loop (stays open at the end until Esc)."""
        def frame(dt: float) -> None:
            if not self.paused:
                self.seek(min(dt, 0.1) * self.speed / self.control_dt)
            self.draw()
            self.frames += 1

        left = None if max_frames is None else max_frames - self.frames
        frame_loop(self.handle, frame, fps=self.fps, done=lambda: self.quit,
                   max_frames=left, realtime=realtime)

    def close(self) -> None:
        """Close the window."""
        self.renderer.close()


def gif_of_recording(rec: Recording, path: str | Path | None, fps: float = 15.0,
                     size: tuple[int, int] = (480, 400), *,
                     mp4: str | Path | None = None) -> Path:
    """Write a GIF (and/or an MP4) of a recording from its stored states."""
    spec = rec.spec
    field = rec.field_spec
    dt = float(rec.times[1] - rec.times[0]) if rec.ticks else spec.control_dt
    writer = GifWriter(field, rec.teams, [field.robot] * len(rec.teams), fps=fps,
                       control_dt=dt, size=size, path=path, mp4=mp4, gif=path is not None)
    events = rec.meta.get("events", [])
    try:
        for k in range(0, rec.ticks + 1, writer.every):
            now = float(rec.times[k])
            writer.add(rec.state(k), writer.band(rec.score_at(k), _recording_clock(rec, k),
                                                 call_text(events, now, rec.teams)))
    except BaseException:  # Ctrl-C: no half video left
        writer.abort()
        raise
    return writer.save()

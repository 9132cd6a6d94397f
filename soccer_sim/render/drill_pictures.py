"""The drill's pictures: its marks and names, the view zoomed on its scene, the PNG and
GIF of one run (``soccer-sim drill --png/--gif``) and every controller's run on one
picture (``soccer-sim drill --controller a,b --png``).

pygame is imported only when a picture is drawn (through :class:`~soccer_sim.render.
renderer.Renderer`); the marks themselves are plain overlays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ..control import ControllerSpec
from ..drill.metrics import Comparison, DrillResult, Trace
from ..drill.run import run_drill
from ..drill.spec import Drill
from ..files import write_file
from ..sim.observation import PointTarget
from ..sim.state import WorldState
from ..sim.world import World
from .overlays import Circle, Cross, Hud, Points, Polyline, Text
from .transform import field_extent

_GIF_FPS = 25  # frames per second of simulated time in a GIF
_VIEW_PX = 800  # px, the scene's longer side in a picture
_GIF_PX = 480  # px, the same in an animation (frames are drawn one by one)
_MAX_PPM = 400.0  # px/m, zoom limit for tiny scenes
MARKER_PX = 11.0  # px, radius of the ring that marks where the target is now
LABEL_PX = 16  # px, font of the controller's name on its path and its robot
_LABEL = (250, 250, 250)  # the names' colour in a one-controller picture


def marker_px(drill: Drill, scale: float) -> float:
    """Radius (px) of the ring that marks the target now: :data:`MARKER_PX`, or clear
    of the ball where the target is the ball (drawn at ``scale`` px/m)."""
    if drill.spec.target.kind != "ball":
        return MARKER_PX
    ball = max(drill.field.ball.radius * scale, 3.5)  # the renderer's smallest ball
    return max(MARKER_PX, ball + 6.0)


def target_marker(position: tuple[float, float], scale: float, radius_px: float = MARKER_PX,
                  colour: tuple[int, int, int] = (230, 140, 20)) -> list[Any]:
    """A ring of ``radius_px`` with a dot in it on the target's path where the target
    is now (``scale`` px/m sizes it in pixels, whatever the zoom)."""
    return [Circle(position, radius_px / scale, colour=colour, width=3),
            Points([position], colour=colour, radius=3.0)]


def short_name(label: str) -> str:
    """A controller's label without its parameters (``"a[k=1]"`` -> ``"a"``): what a
    picture writes on the scene, where the full label would cover it."""
    return label.split("[", 1)[0]


def name_labels(name: str, path: Sequence[tuple[float, float]], pose: Sequence[float],
                radius: float, scale: float, colour: tuple[int, int, int] = _LABEL,
                along: float = 0.5, end: bool = True) -> list[Any]:
    """``name`` beside a robot's path (right of the sample ``along`` its length, 0: its
    start) and, with ``end``, over the robot at ``pose`` (clear of its body of
    ``radius`` m drawn at ``scale`` px/m)."""
    items: list[Any] = []
    clear = max(radius * 1.5, 12.0 / scale)  # m, the robot's drawn half size and a gap
    if len(path) >= 2:
        k = min(len(path) - 1, max(0, round(along * (len(path) - 1))))
        x, y = path[k]
        items.append(Text(name, (x + 8.0 / scale, y), colour=colour, size=LABEL_PX,
                          anchor="midleft", inside=True, shadow=True))
    if end:
        items.append(Text(name, (float(pose[0]), float(pose[1]) + clear), colour=colour,
                          size=LABEL_PX, anchor="midbottom", inside=True, shadow=True))
    return items


def end_labels(names: Sequence[str], poses: Sequence[Sequence[float]],
               colours: Sequence[tuple[int, int, int]], transform: Any,
               size: tuple[int, int], radius: float) -> list[Any]:
    """Each name over (or under) its robot's end pose: robots that end within a few
    pixels of each other share one column of names, above them when it fits in the
    picture of ``size`` px, else below, so no two names are written over each other."""
    line = LABEL_PX + 1  # px
    clear = max(transform.length(radius) * 1.5, 12.0)  # px, the body and a gap
    at = [transform.to_screen(float(p[0]), float(p[1])) for p in poses]
    groups: list[list[int]] = []
    for k, (u, v) in enumerate(at):
        for group in groups:
            gu, gv = at[group[0]]
            if math.hypot(u - gu, v - gv) < 2 * clear + line:
                group.append(k)
                break
        else:
            groups.append([k])
    items: list[Any] = []
    for group in groups:
        u = sum(at[k][0] for k in group) / len(group)
        top = min(at[k][1] for k in group) - clear
        bottom = max(at[k][1] for k in group) + clear
        height = line * len(group)
        below_room = size[1] - bottom
        above = top >= height or (below_room < height and top >= below_room)
        for row, k in enumerate(group):
            v = top - (len(group) - 1 - row) * line if above else bottom + row * line
            items.append(Text(names[k], transform.to_world(u, v), colour=colours[k],
                              size=LABEL_PX, anchor="midbottom" if above else "midtop",
                              inside=True, shadow=True))
    return items


def overlays(drill: Drill, trace: Trace, upto: int | None = None, *,
             label: str | None = None, scale: float | None = None,
             now: tuple[float, float] | None = None) -> list[Any]:
    """Trails (robot path coloured by mode, target path), the target and a marker on
    its path where it is at sample ``upto - 1`` (or at ``now``, m: a live run's target
    this instant), the obstacles' B_i, and with ``label`` (a controller's name) that
    name on the robot's path and over its last pose (``scale``, px/m, sizes the marker
    and places the names: default the picture's)."""
    n = len(trace.time) if upto is None else upto
    scale = scale if scale is not None else _VIEW_PX / 4.0
    items: list[Any] = []
    grow = drill.robot.radius
    for o in drill.field.obstacles:
        items.append(Circle(o.center, o.radius + grow, colour=(200, 60, 60), width=1))
    target = [(float(p[0]), float(p[1])) for p in trace.target[:n]]
    if len(target) >= 2:
        items.append(Polyline(target, colour=(230, 140, 20), width=2))
    # Robot path: one polyline per run of ticks in the same mode.
    colours = {"avoid": (220, 30, 30), "regulate": (150, 60, 220), "blocked": (0, 0, 0)}
    start = 0
    for k in range(1, n + 1):
        if k == n or trace.mode[k] != trace.mode[start]:
            pts = [(x, y) for x, y, _ in trace.robot[start:min(k + 1, n)]]
            if len(pts) >= 2:
                items.append(Polyline(pts, colour=colours.get(trace.mode[start], (30, 90, 220)),
                                      width=3))
            start = k
    if n and drill.spec.target.kind == "scripted":
        items.append(Cross(trace.target[n - 1], colour=(230, 140, 20)))
    if n:
        if now is None:
            now = (float(trace.target[n - 1][0]), float(trace.target[n - 1][1]))
        items += target_marker(now, scale, marker_px(drill, scale))
        if label is not None:
            path = [(float(x), float(y)) for x, y, _ in trace.robot[:n]]
            items += name_labels(label, path, trace.robot[n - 1], drill.robot.radius, scale)
    return items


def _place_final(world: World, result: DrillResult) -> None:
    """Put the robot where the trace ends (the capture instant may be mid-tick)."""
    x, y, theta = result.trace.robot[-1]
    world.place_robot(world.robot_ids[0], (x, y, theta))


class DrillView:
    """A renderer zoomed on the drill's scene.

    The paper's scenes fill a few metres of the 40 m arena, so the renderer
    draws only the scene's box (the whole path and the grown obstacles, padded)
    at a scale where it is about ``px`` wide.
    """

    def __init__(self, drill: Drill, result: DrillResult | Sequence[DrillResult],
                 px: int = _VIEW_PX) -> None:
        from .renderer import Renderer

        results = [result] if isinstance(result, DrillResult) else list(result)
        xs = [p[0] for r in results for p in (*r.trace.robot, *r.trace.target)]
        ys = [p[1] for r in results for p in (*r.trace.robot, *r.trace.target)]
        for o in drill.field.obstacles:
            r = o.radius + drill.robot.radius
            xs += [o.center[0] - r, o.center[0] + r]
            ys += [o.center[1] - r, o.center[1] + r]
        ex0, ey0, ex1, ey1 = field_extent(drill.field)  # floor and walls
        pad = 0.1 * max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
        self.box = (max(min(xs) - pad, ex0), max(min(ys) - pad, ey0),
                    min(max(xs) + pad, ex1), min(max(ys) + pad, ey1))
        span = max(self.box[2] - self.box[0], self.box[3] - self.box[1])
        ppm = min(px / span, _MAX_PPM)
        self.renderer = Renderer(drill.field, mode="rgb_array", pixels_per_metre=ppm,
                                 grid=None, margin=0, view=self.box, show_ids=False)
        self.show_ball = drill.spec.target.kind == "ball"
        self.teams = ["blue"]
        self.specs = [drill.robot]

    def overlays(self, drill: Drill, trace: Trace, label: str | None,
                 upto: int | None = None,
                 now: tuple[float, float] | None = None) -> list[Any]:
        """:func:`overlays` sized for this view (its marker and names in pixels)."""
        return overlays(drill, trace, upto, label=None if label is None else short_name(label),
                        scale=self.renderer.transform.scale, now=now)

    def draw(self, state: WorldState, items: list[Any], lines: list[str]) -> Any:
        """Draw one frame of ``state`` with ``items`` and a HUD of ``lines`` (none if
        empty); returns the Surface."""
        return self.renderer.draw(state, self.teams, specs=self.specs,
                                  overlays=[*items, Hud(lines, size=18)],
                                  show_ball=self.show_ball)

    def frame(self, world: World, items: list[Any], lines: list[str]) -> Any:
        """Draw one frame of ``world``; returns an (H, W, 3) uint8 array."""
        self.draw(world.state(), items, lines)  # one HUD line each: long labels fit
        return self.renderer.rgb_array()


def _hud(result: DrillResult) -> list[str]:
    if result.success:
        return [f"{result.drill}: {result.controller}",
                f"t_f = {result.intercept_time:.3f} s"]
    return [f"{result.drill}: {result.controller}", "no interception"]


def run_with_pictures(drill: Drill, *, seed: int | None, controller: ControllerSpec | None,
                      png: str | None, gif: str | None, strict: bool = False,
                      **limits: Any) -> tuple[DrillResult, list[str]]:
    """One run, then its final frame and/or an animation (the run is repeated, bit
    for bit, with a frame hook, so the view can be fitted to the whole path); returns
    the result and the files written (none when the run failed before its first
    tick: there is no scene to draw)."""
    from PIL import Image

    last: dict[str, World] = {}
    def keep(world: World, point: PointTarget | None, trace: Trace) -> None:
        last["world"] = world

    result = run_drill(drill, seed=seed, controller=controller, on_tick=keep, strict=strict,
                       **limits)
    world = last.get("world")
    if world is None:
        return result, []
    written: list[str] = []
    if gif:
        from .video import GifStream

        view = DrillView(drill, result, _GIF_PX)
        every = max(1, round(1.0 / (drill.spec.control_dt * _GIF_FPS)))
        # Frames stream to the file as they are drawn (memory stays flat however long
        # the drill), each shown for exactly the simulated time between two of them.
        stream = GifStream(gif, every * drill.spec.control_dt)

        def on_tick(w: World, point: PointTarget | None, trace: Trace) -> None:
            last["world"] = w
            if (w.tick - 1) % every == 0:
                stream.add(view.frame(w, view.overlays(drill, trace, result.controller),
                                      [f"t = {w.time:.2f} s"]))

        try:
            result = run_drill(drill, seed=seed, controller=controller, on_tick=on_tick,
                               strict=strict, **limits)
            world = last["world"]
            _place_final(world, result)
            final = view.frame(world, view.overlays(drill, result.trace, result.controller),
                               _hud(result))
            for _ in range(max(1, round(1.0 / stream.interval))):  # the end, for a second
                stream.add(final)
            stream.close()
            written.append(gif)
        except BaseException:
            stream.abort()  # no half-written GIF is left, under its name or beside it
            raise
    if png:
        view = DrillView(drill, result)
        _place_final(world, result)
        image = Image.fromarray(view.frame(world, view.overlays(drill, result.trace,
                                                                result.controller),
                                           _hud(result)), "RGB")
        write_file(png, lambda fh: image.save(fh, format="PNG"))
        written.append(png)
    return result, written


# ------------------------------------------------------------------ side by side
# One colour per controller (then again), each readable on the green floor (the
# legend strip has the floor's colour too); orange is the target's.
PALETTE = ((255, 255, 255), (255, 70, 70), (255, 230, 0), (20, 20, 20), (0, 220, 255),
           (255, 110, 255), (120, 160, 255), (150, 255, 120))
_LEGEND_BG = (45, 110, 55)
_TARGET = (230, 140, 20)


def side_by_side_png(drill: Drill, rows: Sequence[Comparison], out: str) -> None:
    """Every controller's first run on one picture: its path in its own colour, the
    target's path (orange), the robots where they end, and a legend strip under the
    scene naming each controller in its colour with its intercept time."""
    import numpy as np
    from PIL import Image, ImageDraw, ImageFont

    firsts = [r.results[0] for r in rows]
    view = DrillView(drill, firsts)
    items: list[Any] = []
    grow = drill.robot.radius
    for o in drill.field.obstacles:
        items.append(Circle(o.center, o.radius + grow, colour=(200, 60, 60), width=1))
    longest = max(firsts, key=lambda r: len(r.trace.target))
    target = [(float(p[0]), float(p[1])) for p in longest.trace.target]
    if len(target) >= 2:
        items.append(Polyline(target, colour=_TARGET, width=2))
    poses = []
    for k, result in enumerate(firsts):
        colour = PALETTE[k % len(PALETTE)]
        pts = [(x, y) for x, y, _ in result.trace.robot]
        if len(pts) >= 2:
            # each path narrower than the one before: laws that drive the same path
            # show as stripes instead of hiding each other
            width = max(2, 2 * (len(firsts) - k))
            items.append(Polyline(pts, colour=colour, width=width))
        poses.append(result.trace.robot[-1])
        if result.success:
            items.append(Cross(result.trace.target[-1], colour=colour, size=10, width=2))
    scale = view.renderer.transform.scale
    # each robot's end pose in its controller's colour, named there and on its path
    # (a team per controller: the renderer draws a team's robots in its colour)
    teams = [f"controller {k}" for k in range(len(firsts))]
    short = [short_name(r.controller) for r in firsts]
    names = short if len(set(short)) == len(short) else [r.controller for r in firsts]
    for k, (team, result) in enumerate(zip(teams, firsts, strict=True)):
        colour = PALETTE[k % len(PALETTE)]
        view.renderer.set_team_colour(team, colour)
        pts = [(float(x), float(y)) for x, y, _ in result.trace.robot]
        # names along the paths staggered, so paths that start together keep them apart
        along = 0.35 + 0.5 * k / max(1, len(firsts) - 1) if len(firsts) > 1 else 0.5
        items += name_labels(names[k], pts, poses[k], drill.robot.radius, scale,
                             colour, along=along, end=False)
    items += end_labels(names, poses, [PALETTE[k % len(PALETTE)] for k in range(len(firsts))],
                        view.renderer.transform, view.renderer.size, drill.robot.radius)
    robots = np.array([[x, y, th, 0.0, 0.0, 0.0] for x, y, th in poses])
    tx, ty = longest.trace.target[-1]
    state = WorldState(longest.trace.time[-1], robots, np.array([tx, ty, 0.0, 0.0]))
    view.renderer.draw(state, teams, specs=[drill.robot] * len(poses),
                       overlays=items, show_ball=view.show_ball)
    scene = Image.fromarray(view.renderer.rgb_array(), "RGB")
    # The legend goes in a strip of its own, where it hides no path.
    font = ImageFont.load_default(size=16)
    line_h = 22
    lines = [(f"{drill.name}, seed {firsts[0].seed}; target path orange", _TARGET)]
    lines += [(f"{r.controller}: " + (f"t_f = {r.intercept_time:.3f} s" if r.success
                                      else "no interception"),
               PALETTE[k % len(PALETTE)]) for k, r in enumerate(firsts)]
    width = max(scene.width, 16 + max(int(font.getlength(t)) for t, _ in lines) + 30)
    picture = Image.new("RGB", (width, scene.height + 10 + line_h * len(lines)),
                        _LEGEND_BG)
    picture.paste(scene, ((width - scene.width) // 2, 0))
    draw = ImageDraw.Draw(picture)
    for k, (text, colour) in enumerate(lines):
        y = scene.height + 6 + k * line_h
        if k:
            draw.line([(8, y + 10), (30, y + 10)], fill=colour, width=4)
        draw.text((38 if k else 8, y), text, fill=colour, font=font)
    write_file(out, lambda fh: picture.save(fh, format="PNG"))


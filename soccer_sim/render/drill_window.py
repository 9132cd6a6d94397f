"""The drill's live windows: :func:`watch` plays a finished run back, :class:`LiveDrill`
(``soccer-sim drill`` with a display) plays it again live, the mouse dragging the robot
and the ball. Both draw like the drill's pictures (:mod:`.drill_pictures`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from ..control import ControllerSpec
from ..drill.metrics import DrillResult, Trace
from ..drill.run import run_drill
from ..drill.spec import Drill
from ..errors import WindowStop
from ..sim.observation import PointTarget
from ..sim.state import WorldState
from ..sim.world import World
from .display import display_available
from .drill_pictures import DrillView
from .overlays import Hud

LIVE_PX = 640  # px, the scene's longer side in the window (with its strip, fits 768 px)
_LIVE_FPS = 60.0  # window refreshes per second: every 4th tick of a 240 Hz drill


def state_at(trace: Trace, k: int) -> WorldState:
    """The drawable state of trace sample ``k``: the robot's pose, the target as the ball
    (a scripted drill draws no ball; a ball drill's target is the ball)."""
    import numpy as np

    x, y, theta = trace.robot[k]
    tx, ty = trace.target[k]
    return WorldState(trace.time[k], np.array([[x, y, theta, 0.0, 0.0, 0.0]]),
                      np.array([tx, ty, 0.0, 0.0]))


def live_hud(result: DrillResult, k: int) -> list[str]:
    """The live window's HUD at trace sample ``k``: drill, then time, mode, distance."""
    trace = result.trace
    (x, y, _), (tx, ty) = trace.robot[k], trace.target[k]
    return [f"{result.drill}: {result.controller}",
            f"t = {trace.time[k]:.3f} s   {trace.mode[k]}   d = {math.hypot(tx - x, ty - y):.3f} m"]


def watch(drill: Drill, result: DrillResult, *, speed: float = 1.0,
          max_frames: int | None = None, realtime: bool = True, hold: float | None = None,
          window: bool | None = None) -> Any:
    """Play ``result`` (a run of ``drill``) in a window at ``speed`` times real time,
    drawn like the PNG/GIF view; returns the closed :class:`~soccer_sim.render.playback.
    Playback` (its ``screen`` keeps the last picture). ``max_frames``, ``realtime``,
    ``hold`` and ``window`` are passed on (tests stop it with them)."""
    from .playback import Playback

    view = DrillView(drill, result, LIVE_PX)
    trace = result.trace

    def draw(k: int) -> Any:
        return view.draw(state_at(trace, k),
                         view.overlays(drill, trace, result.controller, upto=k + 1), [])

    # The HUD goes in the window's strip under the picture, where it hides nothing.
    playback = Playback(trace.time, draw, size=view.renderer.size, speed=speed,
                        fps=_LIVE_FPS, hold=hold, window=window,
                        caption=lambda k: live_hud(result, k),
                        title=f"soccer-sim drill {drill.name}")
    try:
        playback.run(max_frames=max_frames, realtime=realtime)
    finally:
        playback.close()
    return playback


HELP_LIVE = ("Space pause  R again  +/- speed  Esc quit",
             "mouse: drag the robot{ball}, wheel turns it")


class LiveDrill:
    """The drill window: the run played again live at ``speed`` times real time and
    drawn like the pictures, where the mouse drags the robot (and the ball, in a ball
    drill) at any time, the wheel turning a dragged robot (see
    :mod:`soccer_sim.render.drag`). A body is put down at rest through the world's
    :meth:`~soccer_sim.sim.world.World.place_robot` / ``place_ball``, between ticks.

    ``result`` is the run the command printed (its seed, its controller ``controller``):
    the view is fitted to its path, and a live run the mouse moved nothing in is that
    run again, bit for bit. One the mouse moved is another run: the strip says so, and
    :attr:`result` is its own. After the run the picture stays up until a key is pressed
    (or ``hold`` s pass); R runs it again. Without a display (``window`` forces it either
    way) everything goes to an off-screen :attr:`screen`, which tests read.
    """

    def __init__(self, drill: Drill, result: DrillResult, *,
                 controller: ControllerSpec | None = None, speed: float = 1.0,
                 fps: float = _LIVE_FPS, hold: float | None = None,
                 window: bool | None = None, strict: bool = False, **limits: Any) -> None:
        import pygame

        from .drag import Dragger
        from .playback import speed_step

        self._speed_step = speed_step
        self.drill = drill
        self.printed = result
        self.controller = controller
        self.speed = speed
        self.fps = fps
        self.hold = hold
        self.strict = strict
        self.limits = limits
        self.view = DrillView(drill, result, LIVE_PX)
        self.size = self.view.renderer.size
        x0, y0, x1, y1 = drill.field.bounds
        bx0, by0, bx1, by1 = self.view.box
        # bodies are held inside the lines and inside the picture
        self.drag = Dragger(drill.field, (max(x0, bx0), max(y0, by0), min(x1, bx1),
                                          min(y1, by1)))
        self.paused = False
        self.quit = False
        self.ended = False
        self.moved = False  # the mouse moved something: this is not the printed run
        self.frames = 0  # refreshes, over all run() calls
        self.world: World | None = None
        self.trace: Trace | None = None
        self.point: PointTarget | None = None
        self.result: DrillResult | None = None  # the live run's, once it ended
        self._due = 0.0  # s of real time the ticks since the last refresh stand for
        self._max_frames: int | None = None
        self._realtime = True
        self._on_frame: Callable[[LiveDrill], None] | None = None
        self._again = False
        pygame.display.init()
        pygame.font.init()
        self._font = pygame.font.Font(None, 16)
        self._clock = pygame.time.Clock()
        widest = max(self._font.size(line)[0] for line in self._lines_for_size())
        bar = self._font.get_linesize() * len(self._lines_for_size()) + 2 * 5 + 12
        self.window_size = (max(self.size[0], widest + 2 * 5 + 12), self.size[1] + bar)
        self.picture_x = (self.window_size[0] - self.size[0]) // 2
        self._window: Any = None
        if display_available() if window is None else window:
            self._window = pygame.display.set_mode(self.window_size)
            pygame.display.set_caption(f"soccer-sim drill {drill.name}")
        self.screen: Any = (self._window if self._window is not None
                            else pygame.Surface(self.window_size))

    @property
    def ball(self) -> bool:
        """True when the target is the ball (the mouse may drag it too)."""
        return self.drill.spec.target.kind == "ball"

    def _lines_for_size(self) -> list[str]:
        return [f"{self.drill.name}: {self.printed.controller}",
                "t = 00.000 s   avoidance   d = 00.000 m",
                "x0.125  END: any key closes   moved by hand: not the run printed",
                *(line.format(ball=" or the ball") for line in HELP_LIVE)]

    # ---------------------------------------------------------------- status
    def status(self) -> list[str]:
        """The strip's lines: drill and controller, time, mode, distance, state, keys."""
        lines = [f"{self.drill.name}: {self.printed.controller}"]
        trace = self.trace
        if trace is not None and trace.time:
            x, y = self._robot_xy()
            tx, ty = self._target_now()
            t = trace.time[-1] if self.ended or self.world is None else self.world.time
            lines.append(f"t = {t:.3f} s   {trace.mode[-1]}   "
                         f"d = {math.hypot(tx - x, ty - y):.3f} m")
        state = "END: any key closes" if self.ended else ("PAUSED" if self.paused
                                                          else "playing")
        if self.moved:
            state += "   moved by hand: not the run printed"
        lines.append(f"x{self.speed:g}  {state}")
        lines += [line.format(ball=" or the ball" if self.ball else "") for line in HELP_LIVE]
        return lines

    def _robot_xy(self) -> tuple[float, float]:
        assert self.world is not None and self.trace is not None
        if self.ended:
            x, y, _ = self.trace.robot[-1]
            return (float(x), float(y))
        r = self.world.robot_state(self.world.robot_ids[0])
        return (r.x, r.y)

    def _target_now(self) -> tuple[float, float]:
        assert self.world is not None and self.trace is not None
        if self.ended:
            tx, ty = self.trace.target[-1]
            return (float(tx), float(ty))
        if self.ball:
            b = self.world.ball_state()
            return (b.x, b.y)
        if self.point is not None:
            return (self.point.x, self.point.y)
        tx, ty = self.trace.target[-1]
        return (float(tx), float(ty))

    # ----------------------------------------------------------------- mouse
    def grabbable(self) -> list[Any]:
        """The bodies the mouse may grab now: the ball first (in a ball drill), the robot."""
        from .drag import Grabbable

        world = self.world
        if world is None or self.ended:
            return []
        r = self.view.renderer
        me = world.robot_ids[0]
        s = world.robot_state(me)
        bodies = []
        if self.ball:
            b = world.ball_state()
            bodies.append(Grabbable("ball", b.x, b.y, None, self.drill.field.ball.radius,
                                    r.ball_drawn_px()))
        bodies.append(Grabbable(me, s.x, s.y, s.theta, self.drill.robot.radius,
                                r.robot_drawn_px(self.drill.robot)))
        return bodies

    def _place(self, hold: bool) -> None:
        due = self.drag.due(hold)
        if due is None or self.world is None:
            return
        body, pose = due
        if body == "ball":
            self.world.place_ball((pose[0], pose[1]))
        else:
            assert isinstance(body, int)
            self.world.place_robot(body, (pose[0], pose[1], pose[2]))
        self.moved = True

    def handle(self, event: Any) -> None:
        """React to one pygame event (mouse positions are the window's)."""
        import pygame

        kind = event.type
        if kind == pygame.QUIT:
            self.quit = True
        elif kind in (pygame.MOUSEBUTTONDOWN, pygame.MOUSEBUTTONUP, pygame.MOUSEMOTION,
                      pygame.MOUSEWHEEL):
            if hasattr(event, "pos"):  # into the picture's own pixels
                attrs = dict(event.dict, pos=(event.pos[0] - self.picture_x, event.pos[1]))
                event = pygame.event.Event(kind, attrs)
            if self.drag.handle(event, self.view.renderer.transform, self.grabbable()):
                self._place(hold=False)
        elif kind == pygame.KEYDOWN:
            key = event.key
            if key in (pygame.K_ESCAPE, pygame.K_q):
                self.quit = True
            elif key == pygame.K_r:
                self._again = True
            elif key in (pygame.K_PLUS, pygame.K_EQUALS, pygame.K_KP_PLUS):
                self.speed = self._speed_step(self.speed, True)
            elif key in (pygame.K_MINUS, pygame.K_KP_MINUS):
                self.speed = self._speed_step(self.speed, False)
            elif self.ended:
                self.quit = True  # the end is on screen: any other key closes it
            elif key == pygame.K_SPACE:
                self.paused = not self.paused

    # ------------------------------------------------------------------ draw
    def show(self) -> None:
        """Draw the world now (or the run's end) on :attr:`screen` and the window."""
        import numpy as np
        import pygame

        from .renderer import blit_hud

        world, trace = self.world, self.trace
        self.screen.fill(self.view.renderer.style.backdrop)
        if world is not None and trace is not None and trace.time:
            items = self.view.overlays(self.drill, trace, self.printed.controller,
                                       now=self._target_now())
            if self.drag.holding:
                items += self._drag_overlays()
            if self.ended:
                x, y, theta = trace.robot[-1]
                tx, ty = trace.target[-1]
                state = WorldState(trace.time[-1], np.array([[x, y, theta, 0.0, 0.0, 0.0]]),
                                   np.array([tx, ty, 0.0, 0.0]))
            else:
                state = world.state()
            self.screen.blit(self.view.draw(state, items, []), (self.picture_x, 0))
        blit_hud(self.screen, Hud(self.status(), corner="bottomleft", size=16), self._font,
                 self.view.renderer.style)
        if self._window is not None:
            pygame.display.flip()

    def _drag_overlays(self) -> list[Any]:
        assert self.world is not None
        r = self.view.renderer
        if self.drag.body == "ball":
            b = self.world.ball_state()
            return self.drag.overlays((b.x, b.y), r.ball_drawn_px(), r.transform)
        s = self.world.robot_state(self.world.robot_ids[0])
        drawn = r.robot_drawn_px(self.drill.robot)
        if self.drill.robot.shape == "box":
            drawn *= math.sqrt(2.0)
        return self.drag.overlays((s.x, s.y), drawn, r.transform)

    # ------------------------------------------------------------------ loop
    def _refresh(self) -> None:
        """One refresh: events, the held body put down, the picture, the pace."""
        import pygame

        for event in pygame.event.get():
            self.handle(event)
        if self.quit:
            raise WindowStop(again=False)
        if self._again:
            self._again = False
            raise WindowStop(again=True)
        self.show()
        self.frames += 1
        if self._realtime:
            self._clock.tick(self.fps)
        if self._max_frames is not None and self.frames >= self._max_frames:
            raise WindowStop(again=False)
        if self._on_frame is not None:
            self._on_frame(self)

    def _on_tick(self, world: World, point: PointTarget | None, trace: Trace) -> None:
        self.world, self.point, self.trace = world, point, trace
        self._due += world.control_dt / self.speed
        period = 1.0 / self.fps
        while self._due >= period - 1e-12:
            self._due -= period
            self._refresh()
            while self.paused:
                self._refresh()
        if self.drag.holding:  # held at the pointer, at rest, tick after tick
            self._place(hold=True)

    def run(self, max_frames: int | None = None, realtime: bool = True,
            on_frame: Callable[[LiveDrill], None] | None = None) -> DrillResult | None:
        """Play until quit (or ``max_frames`` refreshes); returns the live run's result
        (None when it was stopped before its end). ``realtime=False`` paces nothing:
        each refresh stands for exactly ``1/fps`` s; ``on_frame(window)`` is called
        after each refresh (tests post their events from it)."""
        self._max_frames = max_frames
        self._realtime = realtime
        self._on_frame = on_frame
        while not self.quit:
            self.ended = False
            self.moved = False
            self.result = None
            self.drag.release()
            self._due = 0.0
            try:
                self.result = run_drill(self.drill, seed=self.printed.seed,
                                        controller=self.controller, on_tick=self._on_tick,
                                        strict=self.strict, **self.limits)
                self.trace = self.result.trace
                self.ended = True
                self.drag.release()
                held = 0.0
                while not self.quit:
                    self._refresh()
                    held += 1.0 / self.fps
                    if self.hold is not None and held >= self.hold - 1e-9:
                        self.quit = True
            except WindowStop as stop:
                if not stop.again:
                    self.quit = True
        return self.result

    def close(self) -> None:
        """Close the window, if any (the off-screen :attr:`screen` stays readable)."""
        import pygame

        if self._window is not None:
            self.screen = self.screen.copy()
            self._window = None
            pygame.display.quit()


def live(drill: Drill, result: DrillResult, **options: Any) -> LiveDrill:
    """Open the drill window (:class:`LiveDrill`) on ``result``'s run and play it until
    it is closed; returns the closed window (``options`` go to :class:`LiveDrill`,
    ``max_frames`` and ``realtime`` to its :meth:`~LiveDrill.run`)."""
    run_options = {k: options.pop(k) for k in ("max_frames", "realtime", "on_frame")
                   if k in options}
    window = LiveDrill(drill, result, **options)
    try:
        window.run(**run_options)
    finally:
        window.close()
    return window

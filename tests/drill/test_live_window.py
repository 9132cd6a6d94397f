"""The drill window runs the drill live on a real off-screen surface; posted mouse
events drag the robot and the ball (at any time), the wheel turns a dragged robot."""

from __future__ import annotations

import math
import os
from collections.abc import Callable

import pygame
import pytest

from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import load_drill
from soccer_sim.render.drag import TURN_STEP
from soccer_sim.render.drill_window import LiveDrill, live

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")


def post(kind: int, **attrs: object) -> None:
    pygame.event.post(pygame.event.Event(kind, **attrs))


def at_frames(steps: dict[int, Callable[[LiveDrill], None]]) -> Callable[[LiveDrill], None]:
    def on_frame(window: LiveDrill) -> None:
        step = steps.get(window.frames)
        if step is not None:
            step(window)
    return on_frame


def window_pos(window: LiveDrill, x: float, y: float) -> tuple[int, int]:
    u, v = window.view.renderer.transform.to_pixel(x, y)
    return (u + window.picture_x, v)  # the picture sits picture_x into the window


def test_a_live_run_nobody_touches_is_the_printed_run() -> None:
    drill = load_drill("paper_obstacles")
    printed = run_drill(drill)
    window = live(drill, printed, window=False, hold=0.0, realtime=False)
    result = window.result
    assert result is not None and window.ended and not window.moved
    assert result.intercept_time == printed.intercept_time
    assert result.path_length == printed.path_length
    assert result.trace.robot == printed.trace.robot
    assert "moved by hand" not in " ".join(window.status())


def test_dragging_the_robot_puts_it_under_the_mouse_and_the_wheel_turns_it() -> None:
    drill = load_drill("paper_line")
    printed = run_drill(drill)
    seen: dict[str, object] = {}

    def grab(window: LiveDrill) -> None:
        assert window.world is not None
        s = window.world.robot_state(0)
        start = window_pos(window, s.x, s.y)
        end = (start[0] + 60, start[1] - 40)
        seen["end"] = end
        post(pygame.MOUSEBUTTONDOWN, pos=start, button=1)
        post(pygame.MOUSEMOTION, pos=end, rel=(0, 0), buttons=(1, 0, 0))

    def check(window: LiveDrill) -> None:
        assert window.world is not None and window.drag.holding
        s = window.world.robot_state(0)
        end = seen["end"]
        assert isinstance(end, tuple)
        wx, wy = window.view.renderer.transform.to_world(end[0] - window.picture_x, end[1])
        pixel = 1.0 / window.view.renderer.transform.scale
        assert math.hypot(s.x - wx, s.y - wy) <= pixel
        assert (s.vx, s.vy, s.omega) == (0.0, 0.0, 0.0)  # held at rest
        seen["time"], seen["theta"] = window.world.time, s.theta
        post(pygame.MOUSEWHEEL, x=0, y=-2, flipped=False)

    def turned(window: LiveDrill) -> None:
        assert window.world is not None
        s = window.world.robot_state(0)
        turn = math.remainder(s.theta - float(seen["theta"]), math.tau)  # type: ignore[arg-type]
        assert turn == pytest.approx(-2 * TURN_STEP)
        seen["turned"] = True
        post(pygame.MOUSEBUTTONUP, pos=(0, 0), button=1)

    window = LiveDrill(drill, printed, window=False, hold=0.0)
    result = window.run(realtime=False, on_frame=at_frames({20: grab, 21: check,
                                                                   22: turned}))
    assert seen["time"] == pytest.approx(21 / 60)  # the run went on while dragged
    assert seen.get("turned")
    assert result is not None and window.moved
    assert result.intercept_time != printed.intercept_time  # another run
    assert "moved by hand" in " ".join(window.status())
    window.close()


def test_dragging_the_ball_of_a_ball_drill() -> None:
    drill = load_drill("ball_bounce")
    printed = run_drill(drill)
    seen: dict[str, object] = {}

    def grab(window: LiveDrill) -> None:
        assert window.world is not None
        b = window.world.ball_state()
        start = window_pos(window, b.x, b.y)
        end = window_pos(window, 0.3, 0.4)
        seen["end"] = end
        post(pygame.MOUSEBUTTONDOWN, pos=start, button=1)
        post(pygame.MOUSEMOTION, pos=end, rel=(0, 0), buttons=(1, 0, 0))

    def check(window: LiveDrill) -> None:
        assert window.world is not None and window.drag.body == "ball"
        b = window.world.ball_state()
        end = seen["end"]
        assert isinstance(end, tuple)
        wx, wy = window.view.renderer.transform.to_world(end[0] - window.picture_x, end[1])
        assert math.hypot(b.x - wx, b.y - wy) <= 1.0 / window.view.renderer.transform.scale
        assert (b.vx, b.vy) == (0.0, 0.0)
        post(pygame.KEYDOWN, key=pygame.K_ESCAPE, mod=0)

    window = LiveDrill(drill, printed, window=False)
    assert window.run(realtime=False, on_frame=at_frames({10: grab, 11: check})) is None
    assert window.quit and not window.ended and "end" in seen
    window.close()


def test_r_runs_it_again_from_the_start() -> None:
    drill = load_drill("paper_line")
    printed = run_drill(drill)
    once = live(drill, printed, window=False, hold=0.0, realtime=False)
    seen: list[float] = []

    def again(window: LiveDrill) -> None:
        assert window.world is not None
        seen.append(window.world.time)
        post(pygame.KEYDOWN, key=pygame.K_r, mod=0)

    twice = live(drill, printed, window=False, hold=0.0, realtime=False,
                 on_frame=at_frames({20: again}))
    assert seen == [pytest.approx(20 / 60)]
    assert twice.result is not None and twice.result.trace.robot == printed.trace.robot
    assert twice.frames == once.frames + 20  # the 20 before R (read before a 21st draw)

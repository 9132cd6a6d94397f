"""The playback window under the dummy video driver: frames follow the clock at the
given speed, keys pause, step and quit, the end holds and closes, pixels reach the screen."""

from __future__ import annotations

import numpy as np
import pygame
import pytest

from soccer_sim.render.playback import Playback, frame_loop, speed_step
from soccer_sim.render.style import Style

SIZE = (64, 48)  # px
RATE = 240  # frames per second of the sequence, like a drill's control rate


def colour_of(i: int) -> tuple[int, int, int]:
    return (i % 256, 255 - i % 256, 60)


def make(seconds: float = 1.0, **options: object) -> tuple[Playback, list[int]]:
    """A playback of RGB arrays, frame i filled with colour_of(i); the list logs draws."""
    drawn: list[int] = []

    def draw(i: int) -> np.ndarray:
        drawn.append(i)
        return np.full((SIZE[1], SIZE[0], 3), colour_of(i), dtype=np.uint8)

    times = [i / RATE for i in range(round(seconds * RATE) + 1)]
    return Playback(times, draw, size=SIZE, **options), drawn  # type: ignore[arg-type]


def shown(pb: Playback) -> tuple[int, int, int]:
    at = (pb.picture_x + SIZE[0] // 2, SIZE[1] // 2)
    return tuple(pb.screen.get_at(at))[:3]  # type: ignore[return-value]


def key(k: int) -> None:
    pygame.event.post(pygame.event.Event(pygame.KEYDOWN, key=k, mod=0))


def test_frames_follow_the_clock_at_the_speed() -> None:
    pb, drawn = make()
    assert not pb.has_window  # dummy driver: off-screen, same pixels
    assert pb.screen.get_size() == pb.window_size
    assert pb.window_size[0] >= SIZE[0] and pb.window_size[1] > SIZE[1]  # the status strip
    pb.run(max_frames=10, realtime=False)
    # 10 refreshes at 60 fps = 1/6 s = frame 40 of a 240 Hz sequence
    assert pb.index == 40 and shown(pb) == colour_of(40)
    # only the frames the screen showed were drawn: the first, then one per refresh
    assert drawn == [0, *range(4, 41, 4)]
    pb.speed = 0.5
    pb.run(max_frames=20, realtime=False)  # 10 more refreshes at half speed: 20 frames on
    assert pb.index == 60 and shown(pb) == colour_of(60)
    # the strip under the picture is the backdrop, not a frame
    strip = pb.screen.get_at((SIZE[0] - 2, pb.window_size[1] - 2))
    assert tuple(strip)[:3] == Style().backdrop


def test_space_pauses_and_arrows_step() -> None:
    pb, _ = make()
    pb.run(max_frames=5, realtime=False)
    assert pb.index == 20
    key(pygame.K_SPACE)
    pb.run(max_frames=15, realtime=False)
    assert pb.paused and pb.index == 20 and "PAUSED" in pb.status()[0]
    key(pygame.K_RIGHT)
    key(pygame.K_RIGHT)
    key(pygame.K_LEFT)
    pb.run(max_frames=16, realtime=False)
    assert pb.index == 21 and shown(pb) == colour_of(21)
    key(pygame.K_SPACE)
    pb.run(max_frames=18, realtime=False)
    assert not pb.paused and pb.index == 29
    key(pygame.K_PLUS)
    pb.run(max_frames=19, realtime=False)
    assert pb.speed == speed_step(1.0, True) == 2.0 and pb.index == 37
    key(pygame.K_r)
    pb.run(max_frames=20, realtime=False)
    assert pb.index == 8  # from the start again, one refresh at x2


def test_escape_quits_before_any_refresh() -> None:
    pb, _ = make()
    key(pygame.K_ESCAPE)
    assert pb.run(max_frames=100, realtime=False) == 0
    assert pb.quit


def test_window_close_quits() -> None:
    pb, _ = make()
    pygame.event.post(pygame.event.Event(pygame.QUIT))
    assert pb.run(max_frames=100, realtime=False) == 0 and pb.quit


def test_last_frame_holds_then_closes_by_itself() -> None:
    pb, _ = make(seconds=1.0, hold=0.5)
    ran = pb.run(max_frames=1000, realtime=False)  # the limit is only a safety net
    assert pb.quit and pb.finished and shown(pb) == colour_of(RATE)
    # 60 refreshes to reach 1 s, then the last frame stays up 0.5 s (30 refreshes)
    assert 90 <= ran <= 91


def test_any_key_closes_the_last_frame() -> None:
    pb, _ = make(seconds=0.5)  # hold=None: stays up until a key
    pb.run(max_frames=120, realtime=False)
    assert pb.finished and not pb.quit and "END" in pb.status()[0]
    key(pygame.K_a)
    assert pb.run(max_frames=1000, realtime=False) == 0 and pb.quit


def test_a_forced_window_shows_the_frames() -> None:
    # the dummy driver has a (fake) display, so the window path runs for real
    pb, _ = make(seconds=0.25, hold=0.0, window=True, caption=lambda i: [f"frame {i}"])
    try:
        assert pb.has_window
        display = pygame.display.get_surface()
        assert display is not None and display.get_size() == pb.window_size
        pb.run(max_frames=100, realtime=False)
        assert pb.quit and pb.index == 60
        assert pb.status()[0] == "frame 60"
        assert tuple(display.get_at((pb.picture_x + 5, 5)))[:3] == colour_of(60)
    finally:
        pb.close()
    assert not pb.has_window and shown(pb) == colour_of(60)  # the copy outlives the window


def test_surfaces_are_accepted_and_bad_input_refused() -> None:
    surf = pygame.Surface(SIZE)
    surf.fill((10, 20, 30))
    pb = Playback([0.0, 0.1], lambda i: surf, size=SIZE)
    pb.run(max_frames=1, realtime=False)
    assert shown(pb) == (10, 20, 30)
    with pytest.raises(ValueError):
        Playback([], lambda i: surf, size=SIZE)
    with pytest.raises(ValueError):
        Playback([0.0, 0.2, 0.1], lambda i: surf, size=SIZE)
    with pytest.raises(ValueError):
        Playback([0.0], lambda i: np.zeros((4, 4)), size=SIZE).run(max_frames=1)


def test_frame_loop_counts_and_stops() -> None:
    pygame.display.init()
    seen: list[float] = []
    assert frame_loop(lambda e: None, seen.append, fps=50.0, done=lambda: False,
                      max_frames=7, realtime=False) == 7
    assert seen == [0.02] * 7
    assert frame_loop(lambda e: None, seen.append, fps=50.0, done=lambda: len(seen) >= 9,
                      realtime=False) == 2


def test_the_window_is_as_wide_as_its_widest_status_line() -> None:
    # a tall, narrow drill scene cut its caption (the controller's name) off at the right
    caption = "paper_obstacles: pursuit_avoid[cell_size=0.2,lookahead=0.15]"
    pb, _ = make(caption=lambda i: [caption])
    pygame.font.init()
    wide = pygame.font.Font(None, 16).size(caption)[0]
    assert pb.window_size[0] >= wide + 20 > SIZE[0]
    pb.show()
    # the picture is centred on the backdrop, whole
    assert pb.picture_x == (pb.window_size[0] - SIZE[0]) // 2 > 0
    assert shown(pb) == colour_of(0)
    assert tuple(pb.screen.get_at((pb.picture_x - 1, SIZE[1] // 2)))[:3] == Style().backdrop

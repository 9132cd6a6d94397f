"""``soccer-sim drill``'s live view: the playback shows the run's trace at real time on a
real off-screen surface; without a display the command stays headless."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pygame
import pytest

from soccer_sim.cli import main
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import load_drill
from soccer_sim.render.drill_pictures import DrillView
from soccer_sim.render.drill_window import LIVE_PX, live_hud, watch
from soccer_sim.render.style import NAMED_TEAM_COLOURS

PATH_BLUE = (30, 90, 220)  # the robot's path in pursuit mode
TARGET = (230, 140, 20)  # the target's path and cross


def count(image: np.ndarray, colour: tuple[int, int, int]) -> int:
    return int(np.sum(np.all(np.abs(image.astype(int) - colour) <= 8, axis=-1)))


def picture(pb: object, size: tuple[int, int]) -> np.ndarray:
    """The scene part of the playback's screen as an (H, W, 3) array."""
    rgb = pygame.surfarray.array3d(pb.screen).swapaxes(0, 1)  # type: ignore[attr-defined]
    left = pb.picture_x  # type: ignore[attr-defined]
    return rgb[:size[1], left:left + size[0]]


def test_watch_plays_the_trace_in_real_time() -> None:
    drill = load_drill("paper_line")
    result = run_drill(drill)
    trace = result.trace
    pb = watch(drill, result, max_frames=30, realtime=False)
    # 30 refreshes at 60 fps = 0.5 s: sample 120 of the 240 Hz run is on screen
    assert pb.index == 120 and trace.time[120] == pytest.approx(0.5)
    assert not pb.finished
    view = DrillView(drill, result, LIVE_PX)  # the view watch() draws with
    size = view.renderer.size
    assert pb.size == size
    mid = picture(pb, size)
    # the robot is drawn at sample 120's pose: off the path, inside its body, team blue
    x, y, theta = trace.robot[120]
    r = drill.robot.radius / 2
    u, v = view.renderer.transform.to_pixel(x - r * math.sin(theta), y + r * math.cos(theta))
    assert np.abs(mid[v, u].astype(int) - NAMED_TEAM_COLOURS["blue"]).max() <= 8
    assert count(mid, PATH_BLUE) > 50 and count(mid, TARGET) > 20
    # the HUD (time, mode, distance) is the strip's first lines
    assert pb.status()[:2] == live_hud(result, 120)
    assert pb.status()[1].startswith("t = 0.500 s   pursuit   d = ")

    end = watch(drill, result, hold=0.0, max_frames=1000, realtime=False)
    assert end.quit and end.finished and end.index == len(trace.time) - 1
    # the run lasts 1.1985 s: 72 refreshes to the end, one more to close
    assert end.frames == math.ceil(result.duration * 60) + 1
    final = picture(end, size)
    assert count(final, PATH_BLUE) > count(mid, PATH_BLUE)  # more path drawn by the end
    assert "captured" in end.status()[1]


def test_watch_speed_scales_the_clock() -> None:
    drill = load_drill("paper_line")
    result = run_drill(drill)
    assert watch(drill, result, speed=0.5, max_frames=30, realtime=False).index == 60
    assert watch(drill, result, speed=2.0, max_frames=30, realtime=False).index == 240


def test_drill_without_display_stays_headless_and_prints_metrics() -> None:
    # a DISPLAY is set but the dummy driver wins, as for ``soccer-sim match``: if a
    # window opened, its last frame would wait for a key and the run would time out
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", DISPLAY=":0")
    proc = subprocess.run([sys.executable, "-m", "soccer_sim", "drill", "paper_line"],
                          capture_output=True, text=True, timeout=60, env=env, check=False)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("paper_line [pure_pursuit, seed 0]: intercepted at t = 1.19")
    assert "path length" in proc.stdout and proc.stderr == ""


@pytest.mark.parametrize("speed", ["0", "-1", "nan"])
def test_bad_speed_exits_2(speed: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drill", "paper_line", "--speed", speed]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--speed" in err[0]


def test_headless_run_accepts_a_speed(capsys: pytest.CaptureFixture[str]) -> None:
    # --speed paces the window only: a headless run takes it and prints its metrics
    assert main(["drill", "paper_line", "--headless", "--speed", "3"]) == 0
    assert "path length" in capsys.readouterr().out

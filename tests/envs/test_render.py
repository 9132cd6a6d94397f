"""rgb_array frames show the robots where the world has them; human mode headless; close."""

from __future__ import annotations

import math

import numpy as np
import pygame

import soccer_sim.envs as envs
from soccer_sim.render.style import NAMED_TEAM_COLOURS, Style

FRAME_PNG = None  # set to a path to write the frame for a look


def team_share(frame: np.ndarray, renderer, x: float, y: float, colour) -> float:
    """Share of the pixels within a robot's half size of (x, y) that are ``colour``."""
    u, v = renderer.transform.to_pixel(x, y)
    half = max(2, int(renderer.transform.length(0.075 / 2) * 0.8))
    patch = frame[max(v - half, 0):v + half + 1, max(u - half, 0):u + half + 1].astype(int)
    close = np.abs(patch - np.array(colour)).sum(axis=2) < 60
    return float(close.mean())


def test_rgb_array_frame_shows_each_robot_at_its_position() -> None:
    env = envs.MatchEnv(render_mode="rgb_array", start="random", render_size=(640, 560))
    env.reset(seed=4)
    frame = env.render()
    assert frame is not None and frame.shape == (560, 640, 3) and frame.dtype == np.uint8
    renderer = env._renderer._renderer
    world = env.match.world
    state = world.state()
    for robot_id in world.robot_ids:
        x, y = state.robots[robot_id, :2]
        colour = NAMED_TEAM_COLOURS[world.robot_team(robot_id)]
        assert team_share(frame, renderer, x, y, colour) > 0.4, robot_id
    # and not where no robot is: a point far from every robot and from the ball
    x0, y0, x1, y1 = world.field.bounds
    grid = [(x, y) for x in np.linspace(x0 + 0.1, x1 - 0.1, 15)
            for y in np.linspace(y0 + 0.1, y1 - 0.1, 13)]
    empty = max(grid, key=lambda p: min(math.hypot(p[0] - r[0], p[1] - r[1])
                                        for r in [*state.robots[:, :2], state.ball[:2]]))
    for colour in NAMED_TEAM_COLOURS["blue"], NAMED_TEAM_COLOURS["yellow"]:
        assert team_share(frame, renderer, *empty, colour) < 0.05
    if FRAME_PNG:
        from PIL import Image
        Image.fromarray(frame).save(FRAME_PNG)
    # a robot moved by hand is drawn at its new place in the next frame
    world.place_robot(0, (float(empty[0]), float(empty[1]), 0.0))
    frame = env.render()
    assert team_share(frame, renderer, *empty, NAMED_TEAM_COLOURS["blue"]) > 0.4
    env.close()


def test_intercept_frame_marks_the_scripted_target() -> None:
    env = envs.InterceptEnv(render_mode="rgb_array", drill="paper_line")
    env.reset(seed=0)
    frame = env.render()
    renderer = env._renderer._renderer
    u, v = renderer.transform.to_pixel(1.0, 10.0)  # paper_line's target at t = 0
    patch = frame[v - 3:v + 4, u - 3:u + 4].astype(int)
    assert (np.abs(patch - np.array((230, 120, 20))).sum(axis=2) < 60).any()


def test_intercept_frame_of_a_scripted_target_leaves_out_the_parked_ball() -> None:
    # a scripted-target episode parks the world's ball in a corner; it is not in the scene
    ball = np.array(Style().ball)

    def orange_near_ball(env) -> int:
        frame = env.render()
        renderer = env._renderer._renderer
        x, y = env.world.state().ball[:2]
        u, v = renderer.transform.to_pixel(float(x), float(y))
        patch = frame[max(v - 5, 0):v + 6, max(u - 5, 0):u + 6].astype(int)
        return int((np.abs(patch - ball).sum(axis=2) < 60).sum())

    scripted = envs.InterceptEnv(render_mode="rgb_array", family={"target": "scripted"})
    scripted.reset(seed=1)
    assert orange_near_ball(scripted) == 0
    kicked = envs.InterceptEnv(render_mode="rgb_array")  # a ball family: the ball is drawn
    kicked.reset(seed=1)
    assert orange_near_ball(kicked) > 5
    scripted.close()
    kicked.close()


def test_no_render_mode_draws_nothing_and_never_needs_pygame_display() -> None:
    env = envs.MatchEnv()
    env.reset(seed=0)
    assert env.render() is None
    assert env._renderer._renderer is None


def test_human_mode_headless_draws_off_screen_and_close_frees_the_display() -> None:
    env = envs.MatchEnv(render_mode="human", duration=1.0)
    env.reset(seed=0)  # human mode draws on reset and step (off-screen without a display)
    env.step(env.action_space.sample())
    assert env.render() is None
    assert env._renderer._renderer is not None
    env.close()
    assert env._renderer._renderer is None
    assert not pygame.display.get_init() or pygame.display.get_surface() is None


def test_human_mode_opens_a_real_window_under_xvfb_and_close_frees_the_display() -> None:
    import os
    import shutil
    import subprocess
    import sys

    import pytest

    if shutil.which("xvfb-run") is None:
        pytest.skip("xvfb-run is not installed")
    code = ("import numpy as np, pygame, soccer_sim.envs as E\n"
            "env = E.MatchEnv(render_mode='human', duration=1.0)\n"
            "env.reset(seed=1)\n"
            "env.step(np.array([1.0, 0.3]))\n"
            "print(env._renderer._renderer.has_window, pygame.display.get_driver())\n"
            "shown = pygame.surfarray.array3d(pygame.display.get_surface())\n"
            "print(int(shown.std() > 10))\n"
            "env.close()\n"
            "print(pygame.display.get_init())\n")
    environment = {k: v for k, v in os.environ.items() if k != "SDL_VIDEODRIVER"}
    done = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", sys.executable,
                           "-c", code], capture_output=True, text=True, timeout=120,
                          env=environment)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[-4:] == ["True", "x11", "1", "False"]

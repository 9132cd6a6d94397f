"""The commands that draw (``demo``, ``field --png``) and the lazy pygame import."""

from __future__ import annotations

import os
import subprocess
import sys

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")

import numpy as np
from PIL import Image

from soccer_sim import World, load_field
from soccer_sim.commands.demo import commands, kickoff
from soccer_sim.render.style import NAMED_TEAM_COLOURS, Style


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, SDL_VIDEODRIVER="dummy")
    return subprocess.run([sys.executable, "-m", "soccer_sim", *args], capture_output=True,
                          text=True, env=env, timeout=120, check=False)


def colours_in(path) -> set[tuple[int, int, int]]:
    with Image.open(path) as image:
        assert image.format == "PNG"
        pixels = np.asarray(image.convert("RGB")).reshape(-1, 3)
    return {(int(r), int(g), int(b)) for r, g, b in np.unique(pixels, axis=0)}


def test_core_imports_do_not_import_pygame():
    code = ("import sys, soccer_sim, soccer_sim.sim.world, soccer_sim.render, soccer_sim.cli\n"
            "soccer_sim.cli.build_parser()\n"
            "from soccer_sim.render import Trails, Cross, Transform\n"
            "assert 'pygame' not in sys.modules, 'pygame was imported'\n"
            "from soccer_sim.render import Renderer\n"
            "assert 'pygame' in sys.modules\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env=dict(os.environ, SDL_VIDEODRIVER="dummy"), check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout == ""  # no pygame greeting either


def test_demo_writes_a_png_with_both_teams_and_the_ball(tmp_path):
    out = tmp_path / "demo.png"
    result = run_cli("demo", "--seconds", "1", "--seed", "3", "--png", str(out))
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    assert len(lines) == 1 and str(out) in lines[0]
    colours = colours_in(out)
    for colour in (NAMED_TEAM_COLOURS["blue"], NAMED_TEAM_COLOURS["yellow"], Style().ball):
        assert colour in colours


def test_demo_on_another_field_and_bad_input(tmp_path):
    out = tmp_path / "arena.png"
    result = run_cli("demo", "--field", "arena", "--seconds", "0.5", "--png", str(out))
    assert result.returncode == 0, result.stderr
    assert out.is_file()
    bad = run_cli("demo", "--field", "nope", "--png", str(tmp_path / "x.png"))
    assert bad.returncode == 2
    assert "nope" in bad.stderr and len(bad.stderr.strip().splitlines()) == 1


def test_field_command_draws_a_png(tmp_path):
    out = tmp_path / "field.png"
    result = run_cli("field", "vss", "--png", str(out))
    assert result.returncode == 0, result.stderr
    assert f"wrote {out}" in result.stdout
    assert Style().wall in colours_in(out)


def test_demo_scene_is_legal_and_repeats():
    field = load_field("vss")
    world = kickoff(field, seed=5)
    state = world.state()
    xy = state.robots[:, :2]
    assert len(xy) == 6
    teams = [world.robot_team(i) for i in world.robot_ids]
    assert teams == ["blue"] * 3 + ["yellow"] * 3
    r = field.robot.radius
    for i, (x, y) in enumerate(xy):
        assert field.contains((x, y), margin=r)
        assert (x < field.center[0]) == (teams[i] == "blue")  # blue left, yellow right
        others = np.delete(xy, i, axis=0)
        assert np.min(np.hypot(*(others - (x, y)).T)) > 2 * r  # no overlaps
    assert np.hypot(*state.ball[2:]) > 0  # kicked

    def play(seed: int) -> str:
        w: World = kickoff(field, seed)
        for _ in range(60):
            w.step(commands(w))
        return w.state_hash()

    assert play(5) == play(5)
    assert play(5) != play(6)

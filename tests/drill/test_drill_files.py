"""Drill files and the ``drill`` command: located one-line errors, JSON metrics, pictures."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from soccer_sim.cli import main
from soccer_sim.drill.motion import ScriptedMotion
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import ScriptedTarget, load_drill
from soccer_sim.errors import ConfigError
from soccer_sim.resources import bundled_names, data_dir

GOOD = (data_dir("drills") / "paper_line.yaml").read_text()
ERROR_LINE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<key>\S+): (?P<msg>.+)$")


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


CASES = {
    "unknown key": (GOOD.replace("duration: 3.0", "duration: 3.0\ncolour: red"), "colour: red",
                    "colour", "unknown key"),
    "unknown controller": (GOOD.replace("controller: pure_pursuit", "controller: nope"),
                           "controller: nope", "controller", "unknown controller 'nope'"),
    "bad controller parameter": (GOOD + "controller_params: {gian: 3}\n", "controller_params",
                                 "controller_params.gian",
                                 "unknown parameter 'gian' (accepted: gain, speed)"),
    "controller parameter not a number": (GOOD + "controller_params: {gain: fast}\n",
                                          "controller_params", "controller_params.gain",
                                          "gain='fast': expected a number"),
    "controller parameter NaN": (GOOD + "controller_params: {gain: .nan}\n",
                                 "controller_params", "controller_params.gain",
                                 "expected a finite number"),
    "negative controller speed": (GOOD + "controller_params: {speed: -3}\n",
                                  "controller_params", "controller_params.speed",
                                  "speed=-3 is out of range (>= 0, <= 100)"),
    "zero cell size": (GOOD.replace("controller: pure_pursuit", "controller: pursuit_avoid")
                       + "controller_params: {cell_size: 0}\n", "controller_params",
                       "controller_params.cell_size",
                       "cell_size=0 is out of range (>= 0.005, <= 100)"),
    "bad parameter inside the controller mapping": (
        GOOD.replace("controller: pure_pursuit",
                     "controller: {name: pure_pursuit, params: {gain: -2}}"),
        "gain: -2", "controller.params.gain", "gain=-2 is out of range"),
    "malformed controller text": (GOOD.replace("controller: pure_pursuit",
                                               "controller: 'pure_pursuit[gain=2'"),
                                  "controller:", "controller", "parameters must end with ']'"),
    "a parameter in both places": (
        GOOD.replace("controller: pure_pursuit", "controller: 'pure_pursuit[gain=2]'")
        + "controller_params: {gain: 3}\n", "controller_params", "controller_params",
        "'gain' is given in controller and in controller_params"),
    "negative seed": (GOOD + "seed: -1\n", "seed: -1", "seed", "greater than or equal to 0"),
    "negative robot speed": (GOOD.replace("speed: 8.0}", "speed: -8.0}"), "robot:",
                             "robot.speed", "greater than or equal to 0"),
    "missing target position": (GOOD.replace("  position: [1.0, 10.0]\n", ""), "target:",
                                "target.position", "required key is missing"),
    "missing target": (GOOD.split("target:")[0] + "controller: pure_pursuit\n", None,
                       "target", "required key is missing"),
    "target outside": (GOOD.replace("position: [1.0, 10.0]", "position: [1.0, 99.0]"),
                       "position: [1.0, 99.0]", "target.position", "inside the field"),
    "ball key on a scripted target": (GOOD.replace("heading: 0.0", "heading: 0.0\n"
                                                   "  velocity: [1, 0]"), "velocity:",
                                      "target.velocity", "unknown key"),
    "unknown motion": (GOOD.replace("motion: line", "motion: zigzag"), "motion: zigzag",
                       "target.motion", "'line', 'circle' or 'random'"),
    "zero duration": (GOOD.replace("duration: 3.0", "duration: 0"), "duration: 0",
                      "duration", "greater than 0"),
    "unknown target kind": (GOOD.replace("kind: scripted", "kind: rocket"), "kind: rocket",
                            "target.kind", "unknown target kind"),
    "negative target speed": (GOOD.replace("speed: 2.0", "speed: -2.0"), "speed: -2.0",
                              "target.speed", "greater than or equal to 0"),
    "unknown target key": (GOOD.replace("heading: 0.0", "heading: 0.0\n  spin: 3"),
                           "spin: 3", "target.spin", "unknown key"),
    "robot too fast": (GOOD.replace("speed: 8.0}", "speed: 12.0}"), "robot:", "robot.speed",
                       "exceeds the robot's max_speed"),
    "bad robot override": (GOOD.replace("speed: 8.0}", "speed: 8.0, max_turn_rate: -1}"),
                           "robot:", "robot.max_turn_rate", "greater than 0"),
    "unknown field": (GOOD.replace("field: arena", "field: moon"), "field: moon", "field",
                      "unknown field name 'moon'"),
    "physics rate": (GOOD.replace("physics_rate: 240", "physics_rate: 1000"),
                     "physics_rate: 1000", "physics_rate", "whole multiple"),
    "obstacle outside": (GOOD + "obstacles: [{center: [99.0, 0.0], radius: 1.0}]\n",
                         "obstacles:", "obstacles[0].center", "outside the field"),
    "robot inside obstacle": (GOOD + "obstacles: [{center: [1.0, 1.2], radius: 0.5}]\n",
                              "robot:", "robot.pose", "overlapping the obstacle"),
    "yaml syntax": (GOOD.replace("duration: 3.0", "duration: [3.0"), None, "<root>",
                    "YAML syntax error"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_drill_is_one_located_line(case: str, tmp_path: Path) -> None:
    text, needle, key, message = CASES[case]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_drill(path)
    line = str(info.value)
    assert "\n" not in line
    match = ERROR_LINE.match(line)
    assert match, line
    assert match["file"] == str(path)
    assert match["key"] == key
    assert message in match["msg"]
    if needle is not None:
        assert int(match["line"]) == _line_of(text, needle)


def test_cli_bad_drill_exits_2_with_one_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    text, *_ = CASES["unknown controller"]
    path.write_text(text)
    proc = subprocess.run([sys.executable, "-m", "soccer_sim", "drill", str(path)],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{path}:")


def test_cli_unknown_controller_override_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drill", "paper_line", "--controller", "nope"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nope" in err[0]


def test_json_runs_and_seeds(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drill", "paper_line", "--json", "--runs", "2", "--seed", "5"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["seed"] for r in rows] == [5, 6]
    for row in rows:
        for key in ("drill", "controller", "seed", "success", "intercept_time",
                    "intercept_point", "path_length", "min_distance", "peak_omega",
                    "omega_sq_integral", "heading_regulation_end", "avoidance_time"):
            assert key in row
        assert row["drill"] == "paper_line" and row["controller"] == "pure_pursuit"
        assert row["success"] is True
        assert row["intercept_time"] == pytest.approx(1.2, rel=0.01)
        assert len(row["intercept_point"]) == 2
    # a line target uses no randomness: both seeds give the same run
    assert rows[0]["intercept_time"] == rows[1]["intercept_time"]


def test_failed_run_reports_nulls(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "short.yaml"
    path.write_text(GOOD.replace("duration: 3.0", "duration: 0.5"))
    assert main(["drill", str(path), "--json"]) == 0
    row = json.loads(capsys.readouterr().out)
    assert row["success"] is False
    assert row["intercept_time"] is None and row["intercept_point"] is None
    assert row["path_length"] == pytest.approx(8.0 * 0.5, rel=1e-3)


def random_drill(tmp_path: Path) -> Path:
    path = tmp_path / "random.yaml"
    path.write_text(GOOD.replace("motion: line", "motion: random")
                    .replace("heading: 0.0", "heading: 0.0\n  turn_rate: 2.0\n"
                                             "  change_interval: 0.25"))
    return path


def test_random_maneuver_is_seeded(tmp_path: Path) -> None:
    drill = load_drill(random_drill(tmp_path))
    a1, a2, b = (run_drill(drill, seed=s) for s in (1, 1, 2))
    assert a1.metrics() == a2.metrics()
    assert a1.trace.target == a2.trace.target
    assert a1.trace.target != b.trace.target
    assert a1.success and b.success


def test_random_motion_process() -> None:
    target = ScriptedTarget(motion="random", position=(0.0, 0.0), speed=2.0, heading=0.3,
                            turn_rate=1.5, change_interval=0.5)
    motion = ScriptedMotion(target, seed=3, duration=4.0)
    assert len(motion.rates) >= 8
    assert all(abs(w) <= 1.5 for w in motion.rates)
    assert len(set(motion.rates)) == len(motion.rates)
    expected = np.random.default_rng(3).uniform(-1.5, 1.5, len(motion.rates))
    assert motion.rates == pytest.approx(list(expected))
    # constant speed, continuous position, heading rate = the piece's turn rate
    for t in np.arange(40) * 0.1 + 0.03:  # clear of the piece boundaries
        x, y, h, vx, vy = motion.state(float(t))
        assert math.hypot(vx, vy) == pytest.approx(2.0)
        a = motion.state(float(t) + 1e-6)
        assert math.hypot(a[0] - x, a[1] - y) == pytest.approx(2.0e-6, rel=1e-3)
        rate = motion.rates[int(t / 0.5)]
        assert (a[2] - h) / 1e-6 == pytest.approx(rate, abs=1e-6)
    for k in range(1, 6):
        before = motion.state(k * 0.5 - 1e-9)
        after = motion.state(k * 0.5)
        assert after[:3] == pytest.approx(before[:3], abs=1e-6)


def test_bundled_drills_load_and_succeed() -> None:
    names = bundled_names("drills")
    for needed in ("paper_line", "paper_circle", "paper_obstacles", "ball_bounce",
                   "ball_slow_roll", "ball_fast"):
        assert needed in names
    for name in names:
        result = run_drill(load_drill(name))
        assert result.success, name


def test_ball_drills_behave_as_described() -> None:
    bounce = run_drill(load_drill("ball_bounce"))
    ys = np.array([p[1] for p in bounce.trace.target])
    top = load_drill("ball_bounce").field.bounds[3]
    radius = load_drill("ball_bounce").field.ball.radius
    k = int(np.argmax(ys))
    assert ys[k] == pytest.approx(top - radius, abs=0.005)  # it reached the wall ...
    assert 0 < k < len(ys) - 1 and ys[-1] < ys[k] - 0.05  # ... and came back
    assert bounce.intercept_time > bounce.trace.time[k]  # type: ignore[operator]

    fast = load_drill("ball_fast")
    result = run_drill(fast)
    assert result.success
    t = np.array(result.trace.time)
    p = np.array(result.trace.target)
    speed = np.hypot(*np.diff(p, axis=0).T) / np.diff(t)
    assert speed[0] > fast.robot.max_speed * 1.5  # it starts well faster than the robot
    assert speed[-2] < fast.robot.max_speed  # and is slower when caught

    roll = run_drill(load_drill("ball_slow_roll"))
    assert roll.heading_regulation_end is not None and roll.success


def test_png_and_gif(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png, gif = tmp_path / "a.png", tmp_path / "a.gif"
    assert main(["drill", "paper_obstacles", "--png", str(png), "--gif", str(gif)]) == 0
    image = np.asarray(Image.open(png).convert("RGB")).astype(int)
    assert image.shape[0] > 300 and image.shape[1] > 200
    # the robot's path in both modes is drawn (tracking blue, avoidance red)
    for colour in ((30, 90, 220), (220, 30, 30)):
        assert np.any(np.all(np.abs(image - colour) <= 8, axis=-1)), colour
    with Image.open(gif) as anim:
        assert getattr(anim, "n_frames", 1) > 20
        anim.seek(5)
        early = np.asarray(anim.convert("RGB")).astype(int)
    # early frames show less path than the final frame
    blue = (30, 90, 220)
    count = lambda img: int(np.sum(np.all(np.abs(img - blue) <= 8, axis=-1)))  # noqa: E731
    assert count(early) < count(image)


def test_gif_plays_the_drill_in_its_own_time_and_leaves_nothing_beside_it(
        tmp_path: Path) -> None:
    # An idle robot never captures: the drill runs its whole 8 s, at 240 Hz (9.6 ticks a
    # frame at 25 fps: 10 ticks, which a fixed 40 ms per frame would play 4 % fast).
    path = tmp_path / "idle.yaml"
    text = (data_dir("drills") / "paper_circle.yaml").read_text()
    text = re.sub(r"(?m)^duration: .*$", "duration: 8.0", text)
    text = re.sub(r"(?m)^controller: .*$", "controller: idle", text)
    path.write_text(text)
    gif = tmp_path / "idle.gif"
    assert main(["drill", str(path), "--gif", str(gif)]) == 0
    with Image.open(gif) as anim:
        shown = 0.0
        for k in range(anim.n_frames):
            anim.seek(k)
            shown += anim.info["duration"] / 1000
    # the drill's 8 s, then the last frame held for one second
    assert shown == pytest.approx(9.0, abs=0.05)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["idle.gif", "idle.yaml"]


def test_robot_starting_at_rest_accelerates(tmp_path: Path) -> None:
    path = tmp_path / "rest.yaml"
    path.write_text(GOOD.replace("speed: 8.0}", "speed: 0.0, max_accel: 20.0}"))
    result = run_drill(load_drill(path))
    assert result.success
    # from rest at 20 m/s² to the arena robot's 10 m/s takes 0.5 s (2.5 m)
    xs = np.array([p[:2] for p in result.trace.robot])
    t = np.array(result.trace.time)
    step = np.hypot(*np.diff(xs, axis=0).T) / np.diff(t)
    assert step[0] < 0.2 and step[len(step) // 2] == pytest.approx(10.0, rel=0.01)


def _cli_json(args: list[str], cwd: Path) -> list[dict[str, object]]:
    proc = subprocess.run([sys.executable, "-m", "soccer_sim", "drill", *args, "--json"],
                          capture_output=True, text=True, timeout=120, cwd=cwd)
    assert proc.returncode == 0, proc.stderr
    return [json.loads(line) for line in proc.stdout.splitlines()]


def test_json_schema_and_determinism_across_processes(tmp_path: Path) -> None:
    """Same seed, same JSON in two fresh processes; a drill path relative to the cwd."""
    path = random_drill(tmp_path)
    elsewhere = tmp_path / "sub"
    elsewhere.mkdir()
    first = _cli_json([str(Path("..") / path.name), "--seed", "3", "--runs", "2"], elsewhere)
    second = _cli_json([str(path), "--seed", "3", "--runs", "2"], Path("/"))
    assert first == second
    assert first[0] != first[1]  # the second run has seed 4: another random path
    for row in first:
        assert row["drill"] == "random" and row["controller"] == "pure_pursuit"
        assert isinstance(row["seed"], int) and isinstance(row["success"], bool)
        for key in ("path_length", "min_distance", "peak_omega", "omega_sq_integral",
                    "avoidance_time", "saturated_time", "duration"):
            assert isinstance(row[key], float), key
        if row["success"]:
            assert isinstance(row["intercept_time"], float)
            point = row["intercept_point"]
            assert isinstance(point, list) and len(point) == 2
            assert all(isinstance(c, float) for c in point)


@pytest.mark.parametrize("flags, message", [
    (["--runs", "0"], "--runs must be between 1 and 100000"),
    (["--runs", "100001"], "--runs must be between 1 and 100000"),
    (["--seed", "-1"], "--seed must be between 0 and 2**63 - 1"),
    (["--seed", str(2**63 - 1), "--runs", "2"], "--seed must be between 0 and 2**63 - 1"),
    (["--speed", "inf"], "--speed must be a finite number > 0"),
    (["--act-timeout", "-1"], "--act-timeout must be a finite number >= 0.001"),
    (["--png", "."], "the file name must end in .png"),
    (["--png", "{tmp}/a.png"], "is a directory"),
    (["--gif", "{tmp}/no/such/dir/a.gif"], "does not exist"),
    (["--png", "{tmp}/a.txt/x.png"], "'{tmp}/a.txt' is not a directory"),
    (["--controller", "pure_pursuit[gain=2"], "controller: unclosed [ in"),
    (["--controller", "idle,pure_pursuit]"], "controller: unbalanced ']'"),
    (["--controller", 'constant[v=1,omega="a]'], "controller: unclosed quote"),
    (["--controller", "default_ai"], "'default_ai' is a team controller, which cannot run"),
    (["--controller", "pure_pursuit,default_ai"], "'default_ai' is a team controller"),
    (["--controller", "pursuit_avoid[law=pure_pursuit[gian=1]]"],
     "controller 'pure_pursuit[gian=1]': unknown parameter 'gian'"),
])
def test_cli_bad_run_flags_exit_2(flags: list[str], message: str, tmp_path: Path,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "a.png").mkdir()
    (tmp_path / "a.txt").write_text("a file, not a folder")
    flags = [f.replace("{tmp}", str(tmp_path)) for f in flags]
    message = message.replace("{tmp}", str(tmp_path))
    assert main(["drill", "paper_line", *flags]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and message in lines[0]

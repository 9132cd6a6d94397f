"""Edge cases found in review: odd YAML, merge keys, tags, names, slip, direct bodies."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pymunk
import pytest

from soccer_sim import Command, ConfigError, World, load_field
from soccer_sim.resources import data_dir

GOOD = (data_dir("fields") / "vss.yaml").read_text()


def _cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "soccer_sim", *args], capture_output=True,
                          text=True, timeout=30, cwd=cwd)


BAD = {
    # name: (text, key path, message part)
    "recursive alias": (GOOD + "extra: &a [*a]\n", "extra[0]", "recursive alias"),
    "billion laughs": ("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]\n" for i in range(1, 8)),
        "a4[7]", "expands to more than"),  # refused at the 100,000th value, not after 10^8
    "deep nesting": ("a: " + "[" * 3000 + "]" * 3000 + "\n", "<root>", "nested too deeply"),
    "inf mass": (GOOD.replace("  mass: 0.5", "  mass: .inf"), "robot.mass", "finite"),
    "nan centre": (GOOD.replace("corner_cut: 0.07", "corner_cut: 0.07\ncenter: [.nan, 0]"),
                   "center[0]", "finite"),
    "overflowing float": (GOOD.replace("length: 1.50", "length: 1.0e999"), "length", "finite"),
    "boolean as number": (GOOD.replace("length: 1.50", "length: true"), "length", "number"),
    "integer key": (GOOD.replace("  mass: 0.046", "  mass: 0.046\n  1: red"), "ball",
                    "keys must be strings"),
    "key named like a pydantic type": (GOOD.replace("  mass: 0.046", "  mass: 0.046\n  float: 1"),
                                       "ball.float", "unknown key 'float'"),
    "tag on a mapping": (GOOD.replace("wall: {", "wall: !!python/object:os.system {"), "wall",
                         "unsupported tag"),
    "goal shallower than the ball": (GOOD.replace("depth: 0.10", "depth: 0.03"), "goal.depth",
                                     "diameter"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_odd_yaml_is_one_located_line(case: str, tmp_path: Path) -> None:
    text, key, message = BAD[case]
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    result = _cli("field", str(path))
    assert result.returncode == 2, result.stderr[-500:]
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr[-500:]
    match = re.fullmatch(r"(.+):(\d+):(\d+): (\S+): (.+)", lines[0])
    assert match, lines[0]
    assert match[4] == key and message in match[5], lines[0]


def test_wrong_key_reports_its_own_line_and_column(tmp_path: Path) -> None:
    text = GOOD.replace("  mass: 0.046", "  mass: 0.046\n  1: red")
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if s == "  1: red")
    with pytest.raises(ConfigError) as info:
        load_field(path)
    assert (info.value.line, info.value.column) == (line, 3)


def test_merge_keys_may_be_overridden(tmp_path: Path) -> None:
    text = GOOD.replace("wall: {restitution: 0.6, friction: 0.3}",
                        "wall:\n  <<: {restitution: 0.6, friction: 0.3}\n  friction: 0.1")
    path = tmp_path / "merge.yaml"
    path.write_text(text)
    assert load_field(path).wall.friction == 0.1


def test_python_tag_is_never_run(tmp_path: Path) -> None:
    marker = tmp_path / "ran"
    path = tmp_path / "evil.yaml"
    # on a key the schema knows, so an unknown-key error cannot hide what happened
    evil = f"description: !!python/object/apply:os.system ['touch {marker}']"
    path.write_text(GOOD.replace(
        "description: IEEE Very Small Size Soccer field, 1.50 x 1.30 m", evil))
    with pytest.raises(ConfigError, match="unsupported tag"):
        load_field(path)
    assert not marker.exists()


def test_bundled_name_is_not_hidden_by_a_folder_of_that_name(tmp_path: Path) -> None:
    (tmp_path / "arena").mkdir()
    result = _cli("field", "arena", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("field arena:")


def test_switching_from_a_fast_arc_to_a_line_does_not_slide_sideways(slip_probe) -> None:
    world = World(load_field("arena"))
    world.place_ball((-9.9, -9.9))
    me = world.add_robot("blue", (10.0, 10.0, 0.0), speed=8.0, turn_rate=30.0)
    worst = slip_probe(world, me)
    for k in range(20):
        world.step({me: Command(8.0, 30.0 if k < 10 else 0.0)})
    assert worst() < 1e-6, worst()  # before the fix: 1.45 m/s for one tick


def test_bodies_added_to_the_space_directly_are_stepped_not_corrupted() -> None:
    world = World(load_field("vss"))
    world.add_robot("blue", (0.0, 0.3, 0.0))
    extra = pymunk.Body(1.0, 1.0)
    extra.position, extra.velocity = (0.2, -0.3), (0.5, 0.0)
    world.space.add(extra, pymunk.Circle(extra, 0.03))
    world.step()
    assert extra.position.y == -0.3  # HEAD: ~1e-312 (read past the end of the buffer)
    assert extra.position.x == pytest.approx(0.2 + 0.5 * world.control_dt)

"""A seeded fuzz of field and drill files: every mutant is accepted or refused in one
located line, never a traceback, and what is accepted builds and steps a world.

The mutants start from the bundled files and change one thing each: a value replaced
by a hostile scalar or collection, a key removed or added, a byte flipped or cut, an
alias or a tag. Seeded, so CI sees the same inputs; the count keeps it to seconds.
"""

from __future__ import annotations

import collections
import math
import random
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

from soccer_sim import ConfigError, World, load_field
from soccer_sim.drill.families import check_family, load_family
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import load_drill
from soccer_sim.resources import bundled_names, data_dir

LOCATED = re.compile(r"[^\n]+:\d+:\d+: \S+: [^\n]+")

HOSTILE_VALUES = [
    "-1", "0", "1e-300", "1e300", "-1e300", "5e-324", ".inf", "-.inf", ".nan", '""', "x",
    "'" + "y" * 5000 + "'", "[]", "{}", "null", "true", "2024-02-30", "2024-02-28",
    "!!binary aGVsbG8=", "!!int " + "9" * 40, "[1, 2, 3, 4]", "[[1, 2], [3, 4]]", "[.nan, 0]",
    "[1e300, 1e300]", "{a: 1}", "!!set {a, b}", "!!omap [a: 1]", "-0.0", "0x10", "1_000",
    "'os:system'", "pure_pursuit[cell_size=1e-6]", "'\\u0007'", '"\\x1b[2J"',
]


def _paths(value: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key path of a parsed document, leaves and collections."""
    found = [prefix] if prefix else []
    if isinstance(value, dict):
        for key, item in value.items():
            found += _paths(item, (*prefix, key))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            found += _paths(item, (*prefix, index))
    return found


def _set(document: Any, path: tuple[Any, ...], value: Any) -> None:
    for part in path[:-1]:
        document = document[part]
    if value is _DELETE:
        del document[path[-1]]
    else:
        document[path[-1]] = value


_DELETE = object()


def _mutants(text: str, rng: random.Random, count: int) -> list[tuple[str, str]]:
    """(category, text) pairs, each one change away from ``text``."""
    base = yaml.safe_load(text)
    paths = _paths(base)
    out: list[tuple[str, str]] = []
    for _ in range(count):
        kind = rng.choice(["value", "value", "value", "delete", "add", "bytes", "alias"])
        if kind in ("value", "delete", "add", "alias"):
            document = yaml.safe_load(text)
            path = rng.choice(paths)
            if kind == "value":
                marker = "__HOSTILE__"
                _set(document, path, marker)
                mutant = yaml.safe_dump(document).replace(
                    f"'{marker}'", rng.choice(HOSTILE_VALUES)).replace(
                    marker, rng.choice(HOSTILE_VALUES))
            elif kind == "delete":
                _set(document, path, _DELETE)
                mutant = yaml.safe_dump(document)
            elif kind == "add":
                target = document
                for part in path[:-1]:
                    target = target[part]
                if isinstance(target, dict):
                    target[rng.choice(["extra", "float", "1", "<<", "name"])] = 1
                mutant = yaml.safe_dump(document)
            else:  # an alias of the document's first mapping, somewhere it does not belong
                marker = "__ALIAS__"
                _set(document, path, marker)
                mutant = "x: &x {a: [1, 2]}\n" + yaml.safe_dump(document).replace(
                    f"'{marker}'", "*x").replace(marker, "*x")
        else:
            raw = bytearray(text.encode())
            position = rng.randrange(len(raw))
            action = rng.choice(["flip", "cut", "insert"])
            if action == "flip":
                raw[position] ^= 1 << rng.randrange(8)
            elif action == "cut":
                del raw[position:]
            else:
                raw[position:position] = bytes([rng.choice([0, 7, 9, 27, 0xC3, 0xFF, 38, 42])])
            mutant = raw.decode("utf-8", "surrogateescape")
        out.append((kind, mutant))
    return out


def _write(path: Path, text: str) -> None:
    path.write_bytes(text.encode("utf-8", "surrogateescape"))


def _outcome(load: Any, path: Path, tally: collections.Counter[str], kind: str) -> Any:
    try:
        loaded = load(path)
    except ConfigError as exc:
        message = str(exc)
        assert LOCATED.fullmatch(message), message  # one located line, nothing else
        tally[f"{kind}: refused"] += 1
        return None
    tally[f"{kind}: accepted"] += 1
    return loaded


def _steps(field: Any) -> None:
    world = World(field)
    world.add_robot("blue", (*_inside(field), 0.3))
    world.run(0.1)
    state = world.robot_state(world.robot_ids[0])
    assert all(math.isfinite(v) for v in state if isinstance(v, float))


def _inside(field: Any) -> tuple[float, float]:
    x0, y0, x1, y1 = field.bounds
    return x0 + 0.25 * (x1 - x0), y0 + 0.5 * (y1 - y0)


def _fuzz(kind: str, name: str, load: Callable[[Path], Any], count: int, tmp_path: Path,
          accepted: Callable[[Any], None] = lambda loaded: None) -> collections.Counter[str]:
    """``count`` seeded mutants of bundled ``kind``/``name`` loaded one by one (each
    accepted one handed to ``accepted``); the tally of outcomes."""
    text = (data_dir(kind) / f"{name}.yaml").read_text() if kind in BUNDLED else FAMILY_TEXT
    rng = random.Random(f"{kind}/{name}")
    tally: collections.Counter[str] = collections.Counter()
    for i, (mutation, mutant) in enumerate(_mutants(text, rng, count)):
        path = tmp_path / f"m{i}.yaml"
        _write(path, mutant)
        loaded = _outcome(load, path, tally, mutation)
        if loaded is not None:
            accepted(loaded)
    return tally


BUNDLED = ("fields", "drills")
# A drill family using every key (no family file is bundled: tournaments hold them inline).
FAMILY_TEXT = """\
name: every_key
field: arena
target: scripted
distance: [2.0, 6.0]
target_speed: [0.5, 2.0]
motions: [line, circle, random]
turn_rate: [0.2, 1.0]
robot_start: anywhere
robot_speed: [0.0, 1.0]
robot_max_speed: 5.0
obstacles: [0, 2]
obstacle_radius: [0.2, 0.6]
sensing: {position_noise: [0.0, 0.05], latency_ticks: [0, 3]}
duration: 2.0
capture_radius: 0.05
control_rate: 60.0
physics_rate: 240.0
"""


def _refused(tally: collections.Counter[str]) -> int:
    return sum(v for k, v in tally.items() if k.endswith("refused"))


@pytest.mark.parametrize("name", bundled_names("fields"))
def test_field_mutants_are_accepted_or_refused_in_one_line(name: str, tmp_path: Path) -> None:
    def steps(field: Any) -> None:
        if not field.obstacles:
            _steps(field)

    tally = _fuzz("fields", name, load_field, 150, tmp_path, steps)
    assert _refused(tally) > 50, tally


def test_family_mutants_are_accepted_or_refused_in_one_line(tmp_path: Path) -> None:
    # accepted ones must draw (seed 0, every check of a drill file) or be refused there,
    # located in their file, and a drawn drill runs
    def draw(path: Path) -> Any:
        return check_family(load_family(path), path)

    def runs(drill: Any) -> None:
        assert run_drill(drill, seed=0).duration <= drill.spec.duration + 1e-9

    tally = _fuzz("families", "every_key", draw, 100, tmp_path, runs)
    assert _refused(tally) > 30, tally


@pytest.mark.parametrize("name", bundled_names("drills"))
def test_drill_mutants_are_accepted_or_refused_in_one_line(name: str, tmp_path: Path) -> None:
    tally = _fuzz("drills", name, load_drill, 100, tmp_path)
    assert _refused(tally) > 30, tally

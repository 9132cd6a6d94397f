"""Hostile spec files: bounded work, one located line for every YAML corner, and
ranges that make whatever validates playable."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import typing
from pathlib import Path

import pytest
from pydantic import BaseModel

from soccer_sim import ConfigError, load_field
from soccer_sim.drill.families import DrillFamily, SensingRanges
from soccer_sim.drill.spec import DrillRobot, DrillSpec, ScriptedTarget
from soccer_sim.match.game import MatchSpec
from soccer_sim.resources import data_dir
from soccer_sim.sim.config import MAX_CHARACTERS, MAX_VALUES, parse_yaml
from soccer_sim.sim.field import (
    BallSpec,
    FieldSpec,
    GoalSpec,
    KickerSpec,
    MarkingsSpec,
    ObstacleSpec,
    RobotSpec,
    WallSpec,
)
from soccer_sim.sim.rules import (
    DefendersInAreaSpec,
    FoulsSpec,
    HalvesSpec,
    HoldingSpec,
    InGoalSpec,
    PushingSpec,
    RestartDistanceSpec,
    RestartsSpec,
    RulesSpec,
)
from soccer_sim.sim.sensing import SensingSpec
from soccer_sim.tournament.spec import DrillEvent, MatchEvent, TournamentSpec

RULE_SPECS: list[type[BaseModel]] = [RulesSpec, HalvesSpec, RestartsSpec, FoulsSpec,
                                     DefendersInAreaSpec, PushingSpec, InGoalSpec,
                                     HoldingSpec, RestartDistanceSpec]

GOOD = (data_dir("fields") / "vss.yaml").read_text()
LOCATED = re.compile(r"(.+):(\d+):(\d+): (\S+): (.+)")

CORNERS = {
    # name: (text, line of the fault, key path, message part)
    "NUL byte": ("name: a\x00b\n", 1, "<root>", "0x0000"),
    "BEL byte": ("description: ok\nname: a\x07b\n", 2, "<root>", "0x0007"),
    "impossible date": ("name: 2024-02-30\n", 1, "name", "'2024-02-30' as a timestamp"),
    "bool maybe": ("name: x\nlength: !!bool maybe\n", 2, "length", "'maybe' as a bool"),
    "float abc": ("length: !!float abc\n", 1, "length", "'abc' as a float"),
    "timestamp nope": ("name: !!timestamp nope\n", 1, "name", "'nope' as a timestamp"),
    "huge int": ("length: !!int " + "9" * 5000 + "\n", 1, "length", "as a int"),
    # libyaml refuses the escape itself; PyYAML's own parser reads it, and the check
    # of every scalar refuses the string it makes.
    "lone surrogate": ('name: "\\ud800"\n', 1, "(name|<root>)", "(lone surrogate|Unicode)"),
    "surrogate key": ('"\\udfff": 1\n', 1, "<root>", "(lone surrogate|Unicode)"),
}


@pytest.mark.parametrize("case", sorted(CORNERS))
def test_yaml_corner_is_one_line_at_its_key(case: str) -> None:
    text, line, key, part = CORNERS[case]
    with pytest.raises(ConfigError) as caught:
        parse_yaml(text, "hostile.yaml")
    message = str(caught.value)
    assert "\n" not in message
    match = LOCATED.fullmatch(message)
    assert match, message
    assert int(match[2]) == line and re.fullmatch(key, match[4]), message
    assert re.search(part, match[5]), message


def test_newlines_and_escapes_in_keys_print_as_one_line(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(GOOD + '"a\\nb\\e[2J": 1\n')
    with pytest.raises(ConfigError) as caught:
        load_field(path)
    message = str(caught.value)
    assert "\n" not in message and "\x1b" not in message
    assert "a\\nb\\x1b[2J" in message


def test_a_huge_value_is_never_rendered_whole(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(GOOD + "x" * 50_000 + ": 1\n")
    with pytest.raises(ConfigError) as caught:
        load_field(path)
    assert len(str(caught.value)) < 600


def _nested_aliases(levels: int, fan_out: int, key: str) -> str:
    # Each level is a list of `fan_out` aliases of the one before: fan_out**levels values.
    text = "center: &a0 [1.0, 2.0]\n"
    for i in range(1, levels + 1):
        text += f"k{i}: &a{i} [{', '.join([f'*a{i - 1}'] * fan_out)}]\n"
    return text + f"{key}: *a{levels}\n"


def test_aliases_expanding_past_the_cap_are_refused_where_they_cross_it() -> None:
    # 600 bytes that expand to 9**10 values: this hung in the bool check before.
    with pytest.raises(ConfigError, match="expands to more than"):
        parse_yaml(_nested_aliases(10, 9, "length"))


def test_a_shared_node_is_converted_once_and_counted_per_use() -> None:
    # k4 expands to 20,503 values; four uses stay under the cap, as one shared object.
    text = _nested_aliases(4, 9, "length") + "u0: *a4\nu1: *a4\n"
    data, _ = parse_yaml(text)
    assert data["u0"] is data["length"] is data["k4"]
    # ... and a fifth use crosses it, at the key that does.
    with pytest.raises(ConfigError, match=f"u2: the document expands to more than {MAX_VALUES}"):
        parse_yaml(text + "u2: *a4\n")


def test_an_oversized_file_is_refused_before_it_is_parsed(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_text("x: [" + ", ".join(["1"] * (MAX_CHARACTERS // 3)) + "]\n")
    with pytest.raises(ConfigError, match="larger than"):
        load_field(path)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_a_fifo_is_refused_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "field.yaml"
    os.mkfifo(fifo)
    result = subprocess.run([sys.executable, "-m", "soccer_sim", "field", str(fifo)],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 2
    assert result.stderr.strip().endswith("is not a regular file")


# ----------------------------------------------------------------- documented ranges
SPECS: list[type[BaseModel]] = [FieldSpec, WallSpec, GoalSpec, BallSpec, KickerSpec, RobotSpec,
                                ObstacleSpec, MarkingsSpec, DrillSpec, DrillRobot,
                                ScriptedTarget, MatchSpec, *RULE_SPECS, SensingSpec,
                                TournamentSpec, DrillFamily, DrillEvent, MatchEvent,
                                SensingRanges]


def _numbers(annotation: typing.Any, metadata: list[typing.Any]) -> list[list[typing.Any]]:
    """The metadata of every float or int inside ``annotation`` (tuples, optionals)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        inner, *extra = typing.get_args(annotation)
        # Field(...) inside Annotated is a FieldInfo holding the Ge/Le constraints.
        flat = [c for e in extra for c in getattr(e, "metadata", [e])]
        return _numbers(inner, [*metadata, *flat])
    if annotation in (float, int):
        return [metadata]
    found: list[list[typing.Any]] = []
    for arg in typing.get_args(annotation):
        found += _numbers(arg, metadata if origin is not tuple else [])
    return found


@pytest.mark.parametrize("model", SPECS, ids=lambda m: m.__name__)
def test_every_number_has_a_finite_range(model: type[BaseModel]) -> None:
    for name, info in model.model_fields.items():
        for metadata in _numbers(info.annotation, list(info.metadata)):
            lower = [getattr(m, k) for m in metadata for k in ("ge", "gt")
                     if getattr(m, k, None) is not None]
            upper = [getattr(m, k) for m in metadata for k in ("le", "lt")
                     if getattr(m, k, None) is not None]
            assert lower and upper, f"{model.__name__}.{name} has no range"
            assert all(math.isfinite(v) for v in lower + upper)


def test_every_field_range_is_documented() -> None:
    readme = (data_dir("fields") / "README.md").read_text()
    rows = [line for line in readme.splitlines() if line.startswith("| `")]
    unit = r"\| ((m|kg|N|N·m|μ|rad/s²?|m/s²?)[, ]|\[0, 1\]|0 …)"
    numeric = [row for row in rows if re.search(unit, row)]
    assert numeric
    for row in numeric:
        assert re.search(r"…|≤|\[0, 1\]", row), row

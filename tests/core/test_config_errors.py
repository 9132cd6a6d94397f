"""Bad field files: exit status 2 and one line ``file:line:col: key.path: message``."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from soccer_sim import load_field
from soccer_sim.resources import data_dir

GOOD = (data_dir("fields") / "vss.yaml").read_text()


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "soccer_sim", *args],
                          capture_output=True, text=True, timeout=60)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return path


def _line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


# case: (document, a text on the offending line, key path, message part, the text the
# column must point at: the value for bad values, the key for unknown/duplicate/missing)
CASES = {
    "unknown key": (GOOD.replace("  mass: 0.046", "  mass: 0.046\n  colour: red"),
                    "colour: red", "ball.colour", "unknown key", "colour"),
    "wrong type": (GOOD.replace("length: 1.50", "length: long"), "length: long",
                   "length", "valid number", "long"),
    "negative size": (GOOD.replace("  size: 0.075", "  size: -0.075"), "size: -0.075",
                      "robot.size", "greater than or equal to 0.01", "-0.075"),
    "negative mu": (GOOD.replace("rolling_friction: 0.05", "rolling_friction: -0.1"),
                    "rolling_friction: -0.1", "ball.rolling_friction",
                    "greater than or equal to 0", "-0.1"),
    "duplicate key": (GOOD.replace("width: 1.30", "width: 1.30\nwidth: 1.40"),
                      "width: 1.40", "width", "duplicate key", "width"),
    "syntax error": (GOOD.replace("goal: {width: 0.40, depth: 0.10}",
                                  "goal: {width: 0.40, depth: [0.10}"),
                     "goal: {width", "<root>", "YAML syntax error", "}"),
    "missing key": (GOOD.replace("  max_speed: 6.0\n", "\n"), "ball:", "ball.max_speed",
                    "required key is missing", "ball"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_bad_field_is_one_located_line_and_status_2(case: str, tmp_path: Path) -> None:
    text, needle, key, message, at = CASES[case]
    path = _write(tmp_path, text)
    result = _cli("field", str(path))
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    match = re.fullmatch(r"(.+):(\d+):(\d+): (\S+): (.+)", lines[0])
    assert match, lines[0]
    assert match[1] == str(path)
    line = _line_of(text, needle)
    assert int(match[2]) == line
    assert int(match[3]) == text.splitlines()[line - 1].index(at) + 1
    assert match[4] == key
    assert message in match[5]


def test_missing_file_and_unknown_name(tmp_path: Path) -> None:
    for arg, expected in ((str(tmp_path / "nope.yaml"), "file not found"),
                          ("no_such_field", "unknown field name 'no_such_field'")):
        result = _cli("field", arg)
        assert result.returncode == 2
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], result.stderr
        assert re.fullmatch(rf"{re.escape(arg)}:1:1: <root>: .+", lines[0]), lines[0]


def test_bad_cli_arguments_are_one_line_status_2() -> None:
    result = _cli("field")
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1


def test_every_bundled_field_loads_and_is_frozen() -> None:
    for path in sorted(data_dir("fields").glob("*.yaml")):
        field = load_field(path.stem)
        assert field.name == path.stem
        with pytest.raises(Exception):  # noqa: B017 - pydantic's frozen-instance error
            field.length = 3.0  # type: ignore[misc]


def test_field_summary_cli() -> None:
    result = _cli("field", "vss")
    assert result.returncode == 0
    assert "1.5 x 1.3 m" in result.stdout

"""A drill treats a controller's failure as a match does: a result, never a traceback."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import load_drill

BOTS = '''
from soccer_sim import Command

class Boom:
    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        if observation.time > 0.5:
            return self.helper()
        return Command(1.0, 0.0)

    def helper(self):
        raise RuntimeError("my bug")

class BadReset:
    def reset(self, observation, *, seed=0):
        raise KeyError("nothing here")

    def act(self, observation):
        return Command()

class Nan:
    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        return Command(float("nan"), 0.0)
'''


@pytest.fixture
def bots(tmp_path: Path) -> Path:
    path = tmp_path / "bots.py"
    path.write_text(BOTS)
    return path


def test_a_failure_ends_the_run_as_a_result(bots: Path) -> None:
    drill = load_drill("paper_line")
    result = run_drill(drill, controller=f"{bots}:Boom")
    assert not result.success and result.intercept_time is None
    assert result.controller_error is not None
    assert result.controller_error.startswith("RuntimeError: my bug (")
    assert "bots.py:14 in helper" in result.controller_error  # the raise, line 14
    assert 0.5 < result.duration < 0.51
    assert result.metrics()["controller_error"] == result.controller_error
    reset = run_drill(drill, controller=f"{bots}:BadReset")
    assert (reset.controller_error or "").startswith("reset failed: KeyError")
    nan = run_drill(drill, controller=f"{bots}:Nan")
    assert "non-finite command" in (nan.controller_error or "")
    with pytest.raises(RuntimeError, match="my bug"):
        run_drill(drill, controller=f"{bots}:Boom", strict=True)


def test_cli_says_it_in_one_line_and_exits_1(bots: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drill", "paper_line", "--controller", f"{bots}:Boom", "--json",
                 "--runs", "2"]) == 1
    out, err = capsys.readouterr()
    rows = [json.loads(line) for line in out.splitlines()]
    assert len(rows) == 2 and all(r["success"] is False for r in rows)
    assert all("my bug" in r["controller_error"] for r in rows)
    lines = err.strip().splitlines()
    assert len(lines) == 2 and all("controller_error" in line for line in lines)
    assert "Traceback" not in err


def test_cli_says_wrote_only_for_the_pictures_it_wrote(
        bots: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # a reset that fails leaves no scene to draw: it said "wrote a.png" all the same,
    # and the file at the path was the one from before
    png, gif = tmp_path / "a.png", tmp_path / "a.gif"
    png.write_bytes(b"earlier png")
    assert main(["drill", "paper_line", "--headless", "--controller", f"{bots}:BadReset",
                 "--png", str(png), "--gif", str(gif)]) == 1
    out, err = capsys.readouterr()
    assert not [line for line in out.splitlines() if line.startswith("wrote")]
    assert png.read_bytes() == b"earlier png" and not gif.exists()
    assert f"wrote no {png} or {gif}: the first run failed before its first tick" in err
    # a run that fails later is drawn as far as it went
    assert main(["drill", "paper_line", "--headless", "--controller", f"{bots}:Boom",
                 "--png", str(png), "--gif", str(gif)]) == 1
    out, err = capsys.readouterr()
    assert f"wrote {png}\nwrote {gif}\n" in out and "wrote no" not in err
    assert png.read_bytes()[:4] == b"\x89PNG" and gif.read_bytes()[:6] == b"GIF89a"


def test_cli_strict_shows_the_traceback(bots: Path) -> None:
    run = subprocess.run([sys.executable, "-m", "soccer_sim", "drill", "paper_line",
                          "--controller", f"{bots}:Boom", "--strict", "--headless"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 1
    assert "Traceback" in run.stderr and "in helper" in run.stderr
    assert run.stderr.strip().endswith("RuntimeError: my bug")


def test_controller_parameters_in_yaml_and_on_the_command_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = Path(load_drill("paper_line").file).read_text().replace(
        "controller: pure_pursuit",
        "controller: {name: pure_pursuit, params: {gain: 10}}")
    path = tmp_path / "line.yaml"
    path.write_text(text)
    assert run_drill(load_drill(path)).controller == "pure_pursuit[gain=10]"
    assert main(["drill", str(path), "--json", "--controller",
                 "heading_regulation[tolerance=0.1]"]) == 0
    row = json.loads(capsys.readouterr().out)
    assert row["controller"] == "heading_regulation[tolerance=0.1]" and row["success"]
    assert main(["drill", str(path), "--controller", "pure_pursuit[gain=x]"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "gain='x': expected a number" in err

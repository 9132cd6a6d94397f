"""``soccer-sim drill FILE --controller a,b,c``: several controllers on the same seeds."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from soccer_sim.cli import main
from soccer_sim.drill.metrics import summarize
from soccer_sim.drill.run import compare, run_drill
from soccer_sim.drill.spec import load_drill
from soccer_sim.render.drill_pictures import PALETTE

LAWS = "pure_pursuit,proportional_navigation,constant_bearing"


def test_table_has_one_row_per_controller_on_the_same_seeds(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drill", "paper_circle", "--controller", LAWS, "--runs", "2",
                 "--headless"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "paper_circle: 3 controllers, 2 run(s) each, seeds 0..1"
    assert out[1].split()[:2] == ["controller", "success"]
    rows = {line.split()[0]: line.split()[1:] for line in out[2:]}
    assert list(rows) == LAWS.split(",")
    drill = load_drill("paper_circle")
    for name, cells in rows.items():
        runs = [run_drill(drill, seed=s, controller=name) for s in (0, 1)]
        times = [r.intercept_time for r in runs]
        assert cells[0] == "2/2"
        assert float(cells[1]) == pytest.approx(sum(times) / 2, abs=1e-4)  # type: ignore
        assert float(cells[2]) == pytest.approx(max(times), abs=1e-4)  # type: ignore
        assert float(cells[4]) == pytest.approx(max(r.peak_omega for r in runs), abs=1e-3)


def test_json_rows_and_a_picture_with_every_path(tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "laws.png"
    assert main(["drill", "ball_bounce", "--controller", LAWS + ",predictive_intercept",
                 "--json", "--png", str(png)]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["controller"] for r in rows] == [*LAWS.split(","), "predictive_intercept"]
    for r in rows:
        assert r["runs"] == 1 and r["seeds"] == [0] and r["success_rate"] == 1.0
        assert r["worst_intercept_time"] == r["mean_intercept_time"] == r["intercept_times"][0]
    by = {r["controller"]: r for r in rows}
    assert by["predictive_intercept"]["mean_intercept_time"] \
        < by["pure_pursuit"]["mean_intercept_time"]
    image = np.asarray(Image.open(png).convert("RGB")).astype(int)
    # every controller's colour is on the picture (its path and its legend line)
    for colour in PALETTE[:4]:
        hits = np.all(np.abs(image - np.array(colour)) <= 10, axis=-1).sum()
        assert hits > 50, colour


def test_compare_is_summarize_of_the_runs() -> None:
    drill = load_drill("paper_line")
    rows = compare(drill, ["pure_pursuit", "proportional_navigation"], [0])
    pp = run_drill(drill, controller="pure_pursuit")
    assert rows[0] == summarize([pp]) or rows[0].row() == summarize([pp]).row()
    assert rows[1].peak_omega < rows[0].peak_omega / 3


@pytest.mark.parametrize("args, message", [
    (["--controller", "pure_pursuit,nope"], "nope"),
    (["--controller", "pure_pursuit,,constant_bearing"], "empty name"),
    (["--controller", ""], "controller: empty controller name"),  # was: the drill's own ran
    (["--controller", "keyboard"], "controller: keyboard: nobody can drive a drill"),  # idled
    (["--controller", "pure_pursuit,constant_bearing", "--gif", "x.gif"], "--gif"),
])
def test_bad_lists_exit_2(args: list[str], message: str,
                          capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["drill", "paper_line", "--headless", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err

"""``soccer-sim paper``: figures written, table rows measured, the 1.311 s explanations hold."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from soccer_sim.cli import main
from soccer_sim.drill.closed_form import speed_for_time
from soccer_sim.drill.paper import PAPER_A, PAPER_B, euler_pursuit, reproduce


def test_paper_command_writes_figures_and_table(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["paper", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for name in ("fig3_line.png", "fig4_los.png", "fig5_circle.png", "fig7_obstacles.png",
                 "fig3_euler_scan.png"):
        image = np.asarray(Image.open(tmp_path / name).convert("RGB"))
        assert image.shape[0] > 300 and image.shape[1] > 300
        assert len(np.unique(image.reshape(-1, 3), axis=0)) > 20  # a real plot, not blank
        assert name in out
    for scenario in ("A line (Fig. 3)", "B circle (Fig. 5)", "obstacles (Fig. 7)"):
        assert scenario in out
    assert "1.311 s at (3.622, 10.000)" in out and "1.200 s at (3.400, 10.000)" in out


def test_effective_speed_reproduces_both_paper_examples() -> None:
    rep = reproduce()
    assert rep.a.intercept_time == pytest.approx(1.2, rel=0.01)
    # v_r fitted on example A only ...
    assert rep.effective_speed == pytest.approx(speed_for_time(1.311, 9.0, 2.0, -math.pi / 2))
    assert rep.a_slow.intercept_time == pytest.approx(PAPER_A[0], rel=0.01)
    # ... predicts example B's time and point
    assert rep.b_slow.intercept_time == pytest.approx(PAPER_B[0], rel=0.02)
    assert rep.b_slow.intercept_point is not None
    assert math.dist(rep.b_slow.intercept_point, PAPER_B[1]) < 0.05
    # at the paper's stated 8 m/s, B is caught ~10 % earlier, like A
    assert rep.b.intercept_time is not None and rep.b.intercept_time < 0.92 * PAPER_B[0]
    assert rep.obstacles.success and rep.obstacles.avoidance_time > 0


def test_euler_capture_test_finer_than_a_step_is_late_and_erratic() -> None:
    # with a step shorter than the capture test the Euler pursuit agrees with 1.2 s
    t_fine, _ = euler_pursuit(0.0005, 0.01)
    assert t_fine == pytest.approx(1.2, abs=0.002)
    # with v_r·h > ε it reports late times that jump with h
    coarse = [euler_pursuit(float(h), 0.01)[0] for h in np.arange(0.015, 0.025, 0.0005)]
    times = [t for t in coarse if t is not None]
    assert len(times) == len(coarse) and all(t > 1.22 for t in times)
    assert max(times) - min(times) > 0.1

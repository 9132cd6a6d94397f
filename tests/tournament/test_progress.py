"""The progress bar: quiet when stderr is not a terminal, games and the leader when on."""

from __future__ import annotations

from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.tournament import RunOptions, load_tournament, run_tournament

from .conftest import SPECS


def test_quiet_when_stderr_is_not_a_terminal(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tournament", str(SPECS / "tiny.yaml"), "--out", str(tmp_path)]) == 0
    assert capsys.readouterr().err == ""


def test_the_bar_shows_games_rate_and_leader(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    run_tournament(load_tournament(SPECS / "tiny.yaml"),
                   RunOptions(out=tmp_path, workers=2, progress=True))
    err = capsys.readouterr().err
    last = err.replace("\r", "\n").strip().splitlines()[-1]
    assert "12/12" in last and "game/s" in last and "leader " in last, last

"""Forfeits: a raise, a non-finite command, an act over budget, a dead worker; --strict;
process isolation (a native hang is killed; results equal the in-process ones)."""

from __future__ import annotations

import dataclasses
import threading
import time
from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.control import failure_of
from soccer_sim.control.budget import CallBudget
from soccer_sim.errors import BudgetExceeded
from soccer_sim.tournament import RunOptions, games, load_tournament, run_tournament
from soccer_sim.tournament.play import play_game
from soccer_sim.tournament.spec import Tournament

from .conftest import results


def _spin(seconds: float) -> str:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        pass
    return "done"


def test_budget_interrupts_a_python_loop_in_the_main_thread() -> None:
    budget = CallBudget(0.02)
    assert budget.call(_spin, 0.001) == "done"
    start = time.monotonic()
    with pytest.raises(BudgetExceeded, match="20 ms") as caught:
        budget.call(_spin, 5.0)
    assert time.monotonic() - start < 1.0
    assert "test_faults.py" in str(failure_of(caught.value).where)  # where it was stuck
    assert budget.call(_spin, 0.001) == "done"  # disarmed: nothing fires later
    time.sleep(0.05)


def test_budget_has_a_wall_time_backstop_for_a_call_that_blocks() -> None:
    budget = CallBudget(0.01, wall=0.1)
    start = time.monotonic()
    with pytest.raises(BudgetExceeded, match="more than 100 ms of wall time"):
        budget.call(time.sleep, 5.0)
    assert time.monotonic() - start < 1.0


def test_budget_counts_cpu_time_not_waiting() -> None:
    # a call that sleeps 0.2 s uses almost no CPU: under a 50 ms CPU budget it passes,
    # as a controller on a loaded machine waiting for a core would
    assert CallBudget(0.05).call(lambda: time.sleep(0.2) or "slept") == "slept"


def test_budget_interrupts_a_python_loop_in_another_thread() -> None:
    # as in a dask worker, which runs tasks in threads: no signals there
    outcome: list[object] = []

    def body() -> None:
        budget = CallBudget(0.02)
        outcome.append(budget.call(_spin, 0.001))
        try:
            budget.call(_spin, 5.0)
        except BudgetExceeded as exc:
            outcome.append(exc)
        outcome.append(budget.call(_spin, 0.03 / 10))
        time.sleep(0.05)  # a late, withdrawn exception would land here
        outcome.append("after")
        budget.close()

    thread = threading.Thread(target=body)
    thread.start()
    thread.join(10)
    assert not thread.is_alive()
    assert outcome[0] == "done" and isinstance(outcome[1], BudgetExceeded)
    assert "20 ms" in str(outcome[1])
    assert "test_faults.py" in str(failure_of(outcome[1]).where)
    assert outcome[2:] == ["done", "after"]


def test_each_drill_forfeit_path_is_recorded_and_the_tournament_continues(
        in_bots_dir: Path, tmp_path: Path) -> None:
    tournament = load_tournament("specs/faults.yaml")
    report = run_tournament(tournament, RunOptions(out=tmp_path, workers=2, progress=False))
    got = {r["entrant"]: r for r in results(tmp_path).values()}
    assert set(got) == {"good", "raiser", "nan", "hanger", "killer"}
    assert got["good"]["success"] and got["good"]["forfeit"] is None
    assert got["raiser"]["forfeit"] == "RuntimeError: raiser fails on purpose (bots.py:24 in act)"
    assert got["nan"]["forfeit"].startswith("BadCommand: act returned a non-finite command")
    assert got["hanger"]["forfeit"].startswith(
        "BudgetExceeded: act used more than its time budget of 50 ms of CPU time (bots.py:")
    assert got["killer"]["forfeit"] == ("the worker process died (signal 9) on each of 2 "
                                        "attempts")
    assert report.replaced_workers == 2  # the first death and the retry
    rows = {r.entrant: r for r in report.standings.drills}
    assert rows["good"].successes == 1 and rows["good"].forfeits == 0
    assert all(rows[n].forfeits == 1 and rows[n].successes == 0 for n in rows if n != "good")


def test_match_forfeits_lose_the_game(in_bots_dir: Path, tmp_path: Path) -> None:
    tournament = load_tournament("specs/match_faults.yaml")
    report = run_tournament(tournament, RunOptions(out=tmp_path, workers=2, progress=False))
    got = results(tmp_path)
    assert len(got) == 4
    for record in got.values():
        forfeit = record["forfeit"]
        assert forfeit is not None and forfeit["entrant"] in ("raiser", "team_raiser")
        assert record[forfeit["team"]] == forfeit["entrant"]
        assert "fails on purpose (bots.py:" in forfeit["reason"]
    rows = {r.entrant: r for r in report.standings.matches}
    assert rows["ai"].wins == 4 and rows["ai"].forfeits == 0
    assert rows["raiser"].losses == rows["raiser"].forfeits == 2


def test_strict_stops_at_the_first_failure_with_its_traceback(
        in_bots_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text("entrants: {good: pure_pursuit, raiser: bots.py:Raiser}\n"
                    "events: {drills: [{drill: paper_line, seeds: 3}]}\n")
    status = main(["tournament", str(spec), "--out", str(tmp_path / "o"), "--workers", "1",
                   "--strict", "--no-progress"])
    err = capsys.readouterr().err
    assert status == 1
    assert "Traceback (most recent call last)" in err
    assert "RuntimeError: raiser fails on purpose" in err and "bots.py\", line 24" in err
    assert "stopped at the first controller failure (--strict)" in err
    assert len(results(tmp_path / "o")) < 6


def test_isolation_kills_a_native_hang_at_its_budget(in_bots_dir: Path,
                                                     tmp_path: Path) -> None:
    tournament = load_tournament("specs/isolated.yaml")
    start = time.monotonic()
    run_tournament(tournament, RunOptions(out=tmp_path, workers=2, progress=False))
    assert time.monotonic() - start < 60
    got = results(tmp_path)
    native = [r for r in got.values() if "native" in (r["blue"], r["yellow"])]
    assert len(native) == 2
    for record in native:
        assert record["forfeit"]["entrant"] == "native"
        assert record["forfeit"]["reason"] == (
            "BudgetExceeded: act took more than 1.5 s of wall time (its process was killed)")
    others = [r for r in got.values() if "native" not in (r["blue"], r["yellow"])]
    assert len(others) == 2 and all(r["forfeit"] is None for r in others)


def _isolated(tournament: Tournament) -> Tournament:
    spec = tournament.spec.model_copy(update={"isolation": "process"})
    return dataclasses.replace(tournament, spec=spec)


def test_isolated_games_equal_in_process_games(in_bots_dir: Path) -> None:
    # robot and team controllers, drills and matches: same records bit for bit
    base = load_tournament("specs/isolated.yaml")
    spec = base.spec.model_copy(update={"entrants": {k: v for k, v in base.spec.entrants.items()
                                                     if k != "native"}})
    plain = dataclasses.replace(base, spec=spec)
    tiny = load_tournament("specs/tiny.yaml")
    checked = 0
    for tournament in (plain, tiny):
        for game in games(tournament):
            if game.kind == "drill" and game.round > 0:
                continue
            a = play_game(tournament, game)
            b = play_game(_isolated(tournament), game)
            a.pop("wall_time")
            b.pop("wall_time")
            assert a == b, game.id
            checked += 1
    assert checked >= 6


def test_isolated_failures_keep_their_file_line_and_a_dying_child_spares_the_worker(
        in_bots_dir: Path, tmp_path: Path) -> None:
    tournament = load_tournament("specs/isolated_faults.yaml")
    report = run_tournament(tournament, RunOptions(out=tmp_path, workers=2, progress=False))
    got = {r["entrant"]: r["forfeit"] for r in results(tmp_path).values()}
    assert got == {
        "good": None,
        "raiser": "RuntimeError: raiser fails on purpose (bots.py:24 in act)",
        "killer": "the controller's process died (signal 9)",
        "nan": "BadCommand: act returned a non-finite command Command(v=nan, omega=0.0, "
               "kick=0.0)",
    }
    assert report.replaced_workers == 0

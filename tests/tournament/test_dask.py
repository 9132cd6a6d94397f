"""A dask LocalCluster on loopback plays the same games to the same results as the pool."""

from __future__ import annotations

from pathlib import Path

import pytest

from soccer_sim.tournament import RunOptions, load_tournament, run_tournament

from .conftest import SPECS, results

pytest.importorskip("distributed")


def test_local_cluster_equals_process_pool(tmp_path: Path) -> None:
    import faulthandler

    from soccer_sim.tournament.report import write_all

    # time-boxed: a cluster that hangs ends the test run with every thread's traceback
    faulthandler.dump_traceback_later(240, exit=True)
    try:
        _compare(tmp_path, write_all)
    finally:
        faulthandler.cancel_dump_traceback_later()


def _compare(tmp_path: Path, write_all: object) -> None:
    assert callable(write_all)

    tournament = load_tournament(SPECS / "tiny.yaml")
    pool = run_tournament(tournament, RunOptions(out=tmp_path / "pool", workers=2,
                                                 progress=False))
    dask = run_tournament(tournament, RunOptions(out=tmp_path / "dask", workers=2,
                                                 dask="local", progress=False))
    assert dask.played == pool.played == 12  # 2 entrants x 4 seeds + 2 pairs x 2 legs
    assert results(tmp_path / "dask") == results(tmp_path / "pool")
    write_all(pool.standings, tmp_path / "pool")
    write_all(dask.standings, tmp_path / "dask")
    for name in ("standings.md", "standings.csv"):
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "pool" / name).read_bytes()


def test_forfeits_under_dask(in_bots_dir: Path, tmp_path: Path) -> None:
    # the act budget in a worker thread (a watchdog, no signals) and a worker killed twice
    import faulthandler

    faulthandler.dump_traceback_later(240, exit=True)
    try:
        tournament = load_tournament("specs/faults.yaml")
        run_tournament(tournament, RunOptions(out=tmp_path, workers=2, dask="local",
                                              progress=False))
    finally:
        faulthandler.cancel_dump_traceback_later()
    got = {r["entrant"]: r["forfeit"] for r in results(tmp_path).values()}
    assert got["good"] is None
    assert got["raiser"] == "RuntimeError: raiser fails on purpose (bots.py:24 in act)"
    assert got["hanger"].startswith("BudgetExceeded: act took longer than its time budget "
                                    "of 50 ms (bots.py:")
    assert got["killer"].startswith("the worker process died (dask: KilledWorker)")

"""dask on loopback: a scheduler's address gives the same results as the pool; forfeits
under ``--dask local``. Each test is time-boxed."""

from __future__ import annotations

import faulthandler
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from soccer_sim.tournament import RunOptions, load_tournament, run_tournament
from soccer_sim.tournament.report import write_all

from .conftest import SPECS, results

pytest.importorskip("distributed")


@pytest.fixture(autouse=True)
def time_box() -> Iterator[None]:
    """A cluster that hangs ends the test run, with every thread's traceback."""
    faulthandler.dump_traceback_later(240, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


def test_scheduler_address_gives_the_results_of_the_process_pool(tmp_path: Path) -> None:
    import dask.config
    from distributed import LocalCluster

    tournament = load_tournament(SPECS / "tiny.yaml")
    pool = run_tournament(tournament, RunOptions(out=tmp_path / "pool", workers=2,
                                                 progress=False))
    # --dask ADDRESS: a scheduler started outside the run, as on a cluster (loopback)
    with dask.config.set({"distributed.worker.daemon": False}), \
            LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1",
                         dashboard_address=None, silence_logs=40) as cluster:
        dask = run_tournament(tournament, RunOptions(out=tmp_path / "dask", workers=2,
                                                     dask=cluster.scheduler_address,
                                                     progress=False))
    assert dask.played == pool.played == 12  # 2 entrants x 4 seeds + 2 pairs x 2 legs
    assert results(tmp_path / "dask") == results(tmp_path / "pool")
    write_all(pool.standings, tmp_path / "pool")
    write_all(dask.standings, tmp_path / "dask")
    for name in ("standings.md", "standings.csv"):
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "pool" / name).read_bytes()


def test_forfeits_under_dask_local(in_bots_dir: Path, tmp_path: Path) -> None:
    # the act budget in a worker thread (a watchdog, no signals) and a worker killed twice
    tournament = load_tournament("specs/faults.yaml")
    run_tournament(tournament, RunOptions(out=tmp_path, workers=2, dask="local",
                                          progress=False))
    got = {r["entrant"]: r["forfeit"] for r in results(tmp_path).values()}
    assert got["good"] is None
    assert got["raiser"] == "RuntimeError: raiser fails on purpose (bots.py:24 in act)"
    assert got["hanger"].startswith("BudgetExceeded: act used more than its time budget "
                                    "of 50 ms of CPU time (bots.py:")
    assert got["killer"].startswith("the worker process died (dask: KilledWorker)")


def _ctrl_c_when(argv: list[str], ready: Callable[[Path], bool], out: Path,
                 cwd: Path | None = None, settle: float = 0.0) -> None:
    """Start ``soccer-sim tournament ARGV --out OUT --workers 2 --dask local`` in a
    session of its own, wait until ``ready(OUT/results.jsonl)`` (and ``settle`` s more),
    send SIGINT to its whole process group (as a terminal's Ctrl-C does), and check it
    ended with exit 130 and one line, no traceback from any process."""
    import os
    import signal
    import subprocess
    import sys
    import time

    proc = subprocess.Popen([sys.executable, "-m", "soccer_sim", "tournament", *argv,
                             "--out", str(out), "--workers", "2", "--dask", "local",
                             "--no-progress"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, start_new_session=True, cwd=cwd)
    path = out / "results.jsonl"
    deadline = time.monotonic() + 180
    while not ready(path) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(settle)
    assert proc.poll() is None, "the run ended before the signal"
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    text = err.decode()
    assert proc.returncode == 130, text
    assert "Traceback" not in text and len(text.strip().splitlines()) == 1, text
    assert text.startswith("soccer-sim tournament: interrupted"), text


def test_ctrl_c_to_a_dask_local_run_is_one_line(tmp_path: Path) -> None:
    # Ctrl-C at a terminal reaches the whole process group, the cluster's worker
    # processes too: they leave it to the run, which closes the cluster
    _ctrl_c_when(["quick"], lambda path: path.exists() and b"\n" in path.read_bytes(),
                 tmp_path / "stopped")


def test_ctrl_c_after_a_worker_was_restarted_is_still_one_line(in_bots_dir: Path,
                                                               tmp_path: Path) -> None:
    # a controller that kills its worker in its drill: the nanny spawns a new one,
    # later than the first ones and from the run's own process; that one must leave
    # Ctrl-C to the run too (it printed a KeyboardInterrupt traceback). The signal
    # comes while the matches play on, after the restarts.
    import json

    spec = tmp_path / "restarts.yaml"
    spec.write_text("""\
entrants: {killer: "bots.py:DrillKiller", a: pure_pursuit, b: "pure_pursuit[gain=3]"}
events:
  drills:
    - {drill: paper_line, seeds: 1}
  matches:
    - {field: vss, team_size: 1, duration: 10, pairs: 10}
isolation: in_process       # (the killer kills its worker, not a child of its own)
""")

    def killed(path: Path) -> bool:  # the killer's game forfeited: its worker died twice
        return path.exists() and any(
            "worker process died" in json.dumps(json.loads(line).get("forfeit"))
            for line in path.read_text().splitlines(keepends=True) if line.endswith("\n"))

    # (3 s: the restarted workers up and registered)
    _ctrl_c_when([str(spec)], killed, tmp_path / "stopped", cwd=in_bots_dir, settle=3)


def test_a_workers_setup_leaves_ctrl_c_to_the_run_and_its_stderr_to_a_log(
        tmp_path: Path) -> None:
    # what distributed runs in each worker process the run's LocalCluster starts (the
    # restarted ones too): its own tracebacks (a registration cut short by the run's
    # stop) go to OUT/logs/dask-workers.log, made at the first write
    import os
    import subprocess
    import sys

    log = tmp_path / "logs" / "dask-workers.log"
    code = ("import signal, sys\n"
            "from soccer_sim.tournament.dask_worker import dask_setup\n"
            "dask_setup(None)\n"
            "assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN\n"
            "print('to the log', file=sys.stderr)\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env={**os.environ, "SOCCER_SIM_DASK_WORKER_LOG": str(log)},
                          timeout=60)
    assert proc.returncode == 0 and proc.stderr == "", proc
    assert log.read_text() == "to the log\n"
    proc = subprocess.run([sys.executable, "-c", code.replace("print(", "0 and print(")],
                          capture_output=True, text=True, timeout=60,
                          env={**os.environ, "SOCCER_SIM_DASK_WORKER_LOG": str(log) + "2"})
    assert proc.returncode == 0 and not Path(str(log) + "2").exists()  # (not written)

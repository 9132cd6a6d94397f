"""``soccer-sim tournament SPEC``: play a tournament, resumably, and print its standings."""

from __future__ import annotations

import argparse
import os
import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..errors import ConfigError
from . import COMMANDS
from .common import check_output_dir


def register(sub: Any) -> None:
    """Add the ``tournament`` subcommand."""
    p = sub.add_parser(
        "tournament", help=COMMANDS["tournament"],
        description="Play every game of a tournament spec (entrants, format, drill and match "
        "events; see docs/tournaments.md) on all cores or a dask cluster. Results go to "
        "DIR/results.jsonl as games finish; the same command again resumes. Standings go "
        "to the terminal and DIR/standings.{md,csv,png}.")
    p.add_argument("spec", metavar="SPEC", help="a tournament YAML file or a bundled name "
                   "(quick, interception_laws, ai_laws, ai_vs_chasers)")
    p.add_argument("--workers", type=int, default=0, metavar="N",
                   help="worker processes (default, or 0: every core; never more than "
                        "the games left to play)")
    p.add_argument("--dask", metavar="ADDRESS|local",
                   help="play on dask.distributed: 'local' starts a LocalCluster on "
                        "127.0.0.1, an address (tcp://host:8786) joins a running scheduler")
    p.add_argument("--out", metavar="DIR",
                   help="results and standings directory (default: tournament-NAME)")
    p.add_argument("--restart", action="store_true",
                   help="discard the results in DIR and start over")
    p.add_argument("--repair", action="store_true",
                   help="drop the lines of DIR/results.jsonl that are not valid results of "
                        "the spec (their games are played again) instead of stopping")
    p.add_argument("--strict", action="store_true",
                   help="stop at the first controller failure, with its traceback (exit 1)")
    p.add_argument("--sprt", nargs=2, type=float, metavar=("ELO0", "ELO1"),
                   help="two entrants, matches only: stop when the SPRT of H0 Elo=ELO0 "
                        "against H1 Elo=ELO1 (logistic Elo of the first entrant over the "
                        "second, on game pairs) decides")
    p.add_argument("--alpha", type=float, metavar="A",
                   help="with --sprt: the chance of accepting H1 when H0 holds "
                        "(default 0.05)")
    p.add_argument("--beta", type=float, metavar="B",
                   help="with --sprt: the chance of accepting H0 when H1 holds "
                        "(default 0.05)")
    p.add_argument("--quiet", "--no-progress", dest="no_progress", action="store_true",
                   help="no progress on stderr (by default a bar on a terminal, else a "
                        "line every few seconds: games done, rate, time left)")
    p.set_defaults(handler=run)


_RESEND = 0.01  # s: a signal that arrived inside a finalizer is sent again after this


def _in_finalizer(frame: Any) -> bool:
    """Is ``frame`` (where a signal arrived) inside an object's ``__del__``?"""
    while frame is not None:
        if frame.f_code.co_name == "__del__":
            return True
        frame = frame.f_back
    return False


@contextmanager
def _stops(received: list[int]) -> Iterator[None]:
    """Ctrl-C (SIGINT) and SIGTERM both raise KeyboardInterrupt in the main thread (the
    one exception that passes every ``except Exception`` on the way), so the executor
    stops its workers on the way out; the signal is appended to ``received``. The
    first one counts: both are ignored from then on, so a second Ctrl-C cannot cut the
    clean-up short (it is bounded: the workers are killed). A signal ignored when the
    command started (a background job's SIGINT) stays ignored."""
    def stop(signum: int, frame: Any) -> None:
        if _in_finalizer(frame):
            # raised in a finalizer (a dask Future's __del__) the exception is printed
            # ("Exception ignored in ...") and lost, and the run went on to its end: the
            # signal is sent again, to arrive outside it
            threading.Timer(_RESEND, os.kill, (os.getpid(), signum)).start()
            return
        for ignored in previous:
            signal.signal(ignored, signal.SIG_IGN)
        received.append(signum)
        raise KeyboardInterrupt

    previous: dict[signal.Signals, Any] = {}
    if threading.current_thread() is threading.main_thread():
        for which in (signal.SIGINT, signal.SIGTERM):
            if signal.getsignal(which) is not signal.SIG_IGN:
                previous[which] = signal.signal(which, stop)
    try:
        yield
    finally:
        for which, handler in previous.items():
            signal.signal(which, handler)


def run(args: argparse.Namespace) -> int:
    """Run the command; returns the exit status."""
    from ..errors import ClusterLost, StrictStop
    from ..tournament import RunOptions, load_tournament, run_tournament
    from ..tournament.report import terminal, write_all
    from ..tournament.runner import MAX_WORKERS, check_sprt
    from ..tournament.store import default_out

    if not 0 <= args.workers <= MAX_WORKERS:
        raise ConfigError(f"must be between 0 (every core) and {MAX_WORKERS}",
                          key_path="--workers")
    if args.sprt is not None and not args.sprt[0] < args.sprt[1]:
        raise ConfigError("ELO0 must be below ELO1", key_path="--sprt")
    # (beyond, an expected score rounds to 0 or 1 and the hypotheses say nothing)
    if args.sprt is not None and not all(abs(e) <= 1000 for e in args.sprt):
        raise ConfigError("ELO0 and ELO1 must be between -1000 and 1000", key_path="--sprt")
    for name in ("alpha", "beta"):
        value = getattr(args, name)
        if value is None:
            continue
        if args.sprt is None:
            raise ConfigError("needs --sprt", key_path=f"--{name}")
        if not 0 < value < 1:
            raise ConfigError(f"must be between 0 and 1, got {value:g}", key_path=f"--{name}")
    alpha = 0.05 if args.alpha is None else args.alpha
    beta = 0.05 if args.beta is None else args.beta
    if args.out is not None and not args.out.strip():
        raise ConfigError("the folder name is empty", key_path="--out")
    if alpha + beta >= 1:
        raise ConfigError("alpha + beta must be below 1", key_path="--beta")
    tournament = load_tournament(args.spec)
    out = Path(args.out) if args.out is not None else default_out(tournament.name)
    if args.sprt is not None:
        check_sprt(tournament)  # before the folder is made
    check_output_dir("out", out)
    options = RunOptions(out=out, workers=args.workers, dask=args.dask, strict=args.strict,
                         restart=args.restart, repair=args.repair,
                         sprt=tuple(args.sprt) if args.sprt else None,
                         sprt_alpha=alpha, sprt_beta=beta,
                         progress=False if args.no_progress else None)
    received: list[int] = []
    try:
        with _stops(received):
            report = run_tournament(tournament, options)
    except KeyboardInterrupt:
        how, status = (("terminated (SIGTERM)", 143) if received[:1] == [signal.SIGTERM]
                       else ("interrupted", 130))
        print(f"soccer-sim tournament: {how}; the games played so far are in "
              f"{out / 'results.jsonl'}, and the same command again resumes", file=sys.stderr)
        return status
    except ClusterLost as lost:
        print(f"soccer-sim tournament: error: {lost}; the games played so far are in "
              f"{out / 'results.jsonl'}, and the same command again (with a running "
              "scheduler) resumes", file=sys.stderr)
        return 1
    except StrictStop as stop:
        print(stop.text, file=sys.stderr, end="")
        print("soccer-sim tournament: stopped at the first controller failure (--strict)",
              file=sys.stderr)
        return 1
    print(terminal(report.standings))
    written = write_all(report.standings, out)
    from ..tournament.store import read_results
    from .tournament_pages import GAMES, write_index

    pages = write_index(tournament, report.standings, out, read_results(out))
    written.append(pages[0])  # index.html; the recorded games' files are counted
    if len(pages) > 1:
        written.append(out / GAMES)
    note = f"{report.played} games played, {report.skipped} already done"
    if report.torn:
        note += ", a torn last line was replayed"
    if report.dropped:
        note += f", {report.dropped} bad lines of results.jsonl dropped (--repair)"
    if report.replaced_workers:
        note += f", {report.replaced_workers} dead workers replaced"
    print(f"\n{note}; wrote {', '.join(str(p) for p in written)}")
    print(isolation_note(tournament))
    return 0


def isolation_note(tournament: Any) -> str:
    """Which entrants ran in-process and which in a process of their own."""
    from ..tournament.spec import entrant_isolated

    spec = tournament.spec
    apart = [n for n in spec.entrants if entrant_isolated(spec, n)]
    inside = [n for n in spec.entrants if n not in apart]
    parts = []
    if inside:
        parts.append(f"in-process: {', '.join(inside)}")
    if apart:
        parts.append(f"isolated (a process each): {', '.join(apart)}")
    return "; ".join(parts)

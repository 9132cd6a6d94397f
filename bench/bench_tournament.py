"""Tournament throughput, parallel efficiency, parent memory, per-game overhead, isolation cost.

    python bench/bench_tournament.py            # about two minutes on 2 cores
    python bench/bench_tournament.py --quick    # smaller, for a smoke test
    python bench/bench_tournament.py --isolation    # section 4 only
    python bench/bench_tournament.py --isolation --rounds 15    # best of 15, not 5
    python bench/bench_tournament.py --analysis     # section 5 only

Prints, each measured in this run (machines are noisy: compare within a run):

1. games per minute of a match tournament with 1 and with 2 workers, and the
   parallel efficiency (rate with 2 / (2 × rate with 1));
2. the parent process's peak RSS over drill tournaments of 250 and 1,000 games
   (each in a fresh process), to show it does not grow with the game count;
3. the per-game overhead of the pool (scheduling, pickling, the fsync'd result
   line) against the play time of a 10 s vss 3 v 3 match played directly;
4. the cost per tick of ``isolation: process`` against in-process play;
5. the cost of the play analysis each match game's record carries.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from soccer_sim.tournament import RunOptions, games, load_tournament, run_tournament
from soccer_sim.tournament.isolation import wait_stopped
from soccer_sim.tournament.play import play_game
from soccer_sim.tournament.spec import Tournament

MATCHES = """
entrants:
  pursuit: pure_pursuit
  soft: pure_pursuit[gain=3]
  regulation: heading_regulation
events:
  matches:
    - {{field: vss, team_size: 3, duration: {duration}, pairs: {pairs}}}
"""

DRILLS = """
entrants:
  pursuit: pure_pursuit
  soft: pure_pursuit[gain=3]
events:
  drills:
    - family: {{field: arena, distance: [1, 3], motions: [line, circle], duration: 3,
               control_rate: 60}}
      seeds: {seeds}
"""

ISOLATED = """
entrants:
  a: default_ai
  b: default_ai[gain=6]
isolation: {isolation}
events:
  matches:
    - {{field: vss, team_size: 3, duration: 10, pairs: 1, analysis: {analysis}}}
"""


def _spec(directory: Path, name: str, text: str) -> Tournament:
    path = directory / f"{name}.yaml"
    path.write_text(text)
    return load_tournament(path)


def _run(tournament: Tournament, out: Path, workers: int) -> tuple[float, float, float]:
    """Wall time of a run; the workers' busy fraction (sum of the games' own wall times
    over workers x wall: what scheduling loses); the mean wall time of one game (what
    sharing the cores with other processes costs each game)."""
    start = time.perf_counter()
    run_tournament(tournament, RunOptions(out=out, workers=workers, progress=False,
                                          restart=True))
    wall = time.perf_counter() - start
    per_game = [json.loads(line)["wall_time"]
                for line in (out / "results.jsonl").read_text().splitlines()]
    return wall, sum(per_game) / (workers * wall), sum(per_game) / len(per_game)


def parallel(directory: Path, pairs: int) -> None:
    t = _spec(directory, "matches", MATCHES.format(duration=10, pairs=pairs))
    n = sum(1 for _ in games(t))
    _run(t, directory / "warm", 2)  # the fork server starts once per process
    (one, busy1, g1), (two, busy2, g2) = (_run(t, directory / "one", 1),
                                          _run(t, directory / "two", 2))
    r1, r2 = 60 * n / one, 60 * n / two
    print(f"1. {n} games (vss 3 v 3, 10 s matches, pool start-up included):")
    print(f"   1 worker: {one:6.1f} s  {r1:6.1f} games/min  (workers busy {busy1:.0%}, "
          f"{g1 * 1000:.0f} ms per game)")
    print(f"   2 workers: {two:5.1f} s  {r2:6.1f} games/min  (workers busy {busy2:.0%}, "
          f"{g2 * 1000:.0f} ms per game)")
    print(f"   parallel efficiency {r2 / (2 * r1) * 100:.0f} % (target >= 90 %)")


def memory_child(seeds: int) -> None:
    """In a fresh process: a drill tournament of 2 x seeds games; print the peak RSS."""
    with tempfile.TemporaryDirectory() as tmp:
        t = _spec(Path(tmp), "drills", DRILLS.format(seeds=seeds))
        start = time.perf_counter()
        run_tournament(t, RunOptions(out=Path(tmp) / "out", workers=2, progress=False))
        wall = time.perf_counter() - start
        lines = (Path(tmp) / "out" / "results.jsonl").read_text().count("\n")
    peak_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"games": lines, "peak_mb": peak_kb / 1024, "wall": wall}))


def memory(sizes: list[int]) -> None:
    print("2. parent peak RSS over a drill tournament (a fresh process each, 2 workers):")
    for seeds in sizes:
        out = subprocess.run([sys.executable, __file__, "--memory-child", str(seeds)],
                             check=True, capture_output=True, text=True).stdout
        got = json.loads(out.strip().splitlines()[-1])
        print(f"   {got['games']:5d} games: peak {got['peak_mb']:6.1f} MB "
              f"({got['wall']:.1f} s, {60 * got['games'] / got['wall']:.0f} games/min) "
              "(target < 300 MB, flat)")


def overhead(directory: Path, count: int) -> None:
    t = _spec(directory, "over", MATCHES.format(duration=10, pairs=count))
    subset = [g for g in games(t)][: 2 * count]
    start = time.perf_counter()
    for game in subset:
        play_game(t, game)
    direct = (time.perf_counter() - start) / len(subset)
    from soccer_sim.tournament.executors import ProcessPool
    from soccer_sim.tournament.store import ResultStore

    store = ResultStore(directory / "over-out", t.digest, restart=True)
    pool = ProcessPool(t, 1)
    pool_start = time.perf_counter()
    first: list[float] = []

    def on_result(record: dict) -> bool:
        if not first:
            first.append(time.perf_counter())
        store.append(record)
        return True

    pool.run(iter(subset), on_result)
    end = time.perf_counter()
    store.close()
    # steady state: from the first result to the last (pool start-up left out)
    steady = (end - first[0]) / (len(subset) - 1)
    startup = first[0] - pool_start - steady
    handling = pool.parent_time / len(subset)
    print(f"3. per game, {len(subset)} vss 3 v 3 10 s matches, one worker:")
    print(f"   played directly {direct * 1000:7.1f} ms; through the pool "
          f"{steady * 1000:7.1f} ms ({(steady - direct) / direct * 100:+.1f} %); pool "
          f"start-up {startup:.2f} s once")
    print(f"   the parent's own work per game (receive, feed the next, write + fsync the "
          f"line): {handling * 1000:.2f} ms = {handling / direct * 100:.1f} % of the play "
          "time (target <= 5 %)")
    fs = ResultStore(directory / "fsync", "x" * 64, restart=True)
    a = time.perf_counter()
    for k in range(200):
        fs.append({"game": f"g{k}", "digest": "x" * 64, "payload": "y" * 300})
    per = (time.perf_counter() - a) / 200
    fs.close()
    print(f"   one fsync'd result line: {per * 1000:.2f} ms")


def isolation(directory: Path, rounds: int = 5) -> None:
    """Both teams isolated against both in-process: the same game (seed), whole
    play_game calls (the children's start and end, their teardown, included), the two
    modes in turn for ``rounds`` rounds, the best of each (a loaded machine's noise is
    one-sided)."""
    # (without the play analysis, which costs both modes alike: see section 5)
    tournaments = {mode: _spec(directory, mode, ISOLATED.format(isolation=mode,
                                                                analysis="false"))
                   for mode in ("in_process", "process")}
    game = next(g for g in games(tournaments["in_process"]))
    rows: dict[str, tuple[float, dict]] = {}
    for t in tournaments.values():
        play_game(t, game)  # warm up (the fork server starts once per process)
    for _ in range(rounds):
        for mode, t in tournaments.items():
            a = time.perf_counter()
            record = play_game(t, game)
            # the killed children's teardown counted in this game, not in the next one
            # (a game does not wait for it: it overlaps what follows)
            wait_stopped()
            took = time.perf_counter() - a
            if mode not in rows or took < rows[mode][0]:
                rows[mode] = (took, record)
    ticks = round(10 / (1 / 60))
    (a_t, a_r), (b_t, b_r) = rows["in_process"], rows["process"]
    for record in (a_r, b_r):
        record.pop("wall_time")
        record.pop("digest")
    same = a_r == b_r
    print(f"4. isolation: process, default_ai 3 v 3, 10 s ({ticks} ticks, two teams):")
    print(f"   in-process {a_t * 1000:.0f} ms, isolated {b_t * 1000:.0f} ms: "
          f"+{(b_t - a_t) / ticks * 1e6:.0f} µs per tick (both teams), "
          f"x{b_t / a_t:.2f} (target <= 1.5); same result: {same}")


def analysis(directory: Path, rounds: int = 5) -> None:
    """The same game with and without the play analysis (``analysis: true``, the default,
    against ``false``), in turn for ``rounds`` rounds, the best of each."""
    tournaments = {mode: _spec(directory, f"analysis-{mode}",
                               ISOLATED.format(isolation="in_process", analysis=mode))
                   for mode in ("false", "true")}
    game = next(g for g in games(tournaments["false"]))
    best: dict[str, float] = {}
    for _ in range(rounds):
        for mode, t in tournaments.items():
            a = time.perf_counter()
            play_game(t, game)
            took = time.perf_counter() - a
            best[mode] = min(best.get(mode, took), took)
    off, on = best["false"], best["true"]
    print("5. the play analysis (possession, shots, fouls in each match record), "
          "default_ai 3 v 3, 10 s:")
    print(f"   analysis: false {off * 1000:.0f} ms, true {on * 1000:.0f} ms: "
          f"{(on - off) / off * 100:+.1f} % a game")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--memory-child", type=int)
    parser.add_argument("--isolation", action="store_true", help="section 4 only")
    parser.add_argument("--analysis", action="store_true", help="section 5 only")
    parser.add_argument("--rounds", type=int, default=5,
                        help="rounds of section 4 (best of each mode; more on a busy machine)")
    args = parser.parse_args()
    if args.memory_child is not None:
        memory_child(args.memory_child)
        return
    if args.isolation or args.analysis:
        with tempfile.TemporaryDirectory() as tmp:
            if args.isolation:
                isolation(Path(tmp), args.rounds)
            if args.analysis:
                analysis(Path(tmp), args.rounds)
        return
    print("(a shared, loaded 2-core machine: compare figures within one run)")
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        parallel(d, 2 if args.quick else 6)
        memory([25, 100] if args.quick else [125, 500])
        overhead(d, 2 if args.quick else 5)
        isolation(d, args.rounds)
        analysis(d, args.rounds)


if __name__ == "__main__":
    main()

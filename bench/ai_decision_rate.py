"""What the default AI would gain by deciding less often (issue #11), and what it would lose.

A :class:`DefaultAI` that decides on every k-th control tick and holds its commands in
between, for k = 1 (the AI as it is), 2 (30 Hz) and 4 (15 Hz):

- its cost: CPU time per simulated second of a self-play match (min of ``--repeats``),
  in one run, with a fixed-command match (no AI at all) as the floor;
- with ``--seeds N``, its strength: wins against teams of ball chasers over N seeded
  vss 3 v 3 matches (the AI blue on even seeds), as ``bench/ai_vs_chasers.py`` counts.

    python bench/ai_decision_rate.py                  # cost only, about a minute
    python bench/ai_decision_rate.py --seeds 120 --first 15000
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Mapping, Sequence

from soccer_sim.controllers.team_ai import DefaultAI
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.sim.observation import Command, Observation

RATES = (1, 2, 4)  # decide on every k-th tick
FIXED = "constant[v=0.5,omega=1.5]"


class EveryKthTick(DefaultAI):
    """The default AI deciding on every ``k``-th tick, its last commands held between."""

    def __init__(self, k: int) -> None:
        super().__init__()
        self.k = k
        self._tick = 0
        self._held: dict[int, Command] = {}

    def reset(self, observations: Sequence[Observation], *, seed: int = 0) -> None:
        super().reset(observations, seed=seed)
        self._tick = 0
        self._held = {}

    def act(self, observations: Sequence[Observation]) -> Mapping[int, Command]:
        if self._tick % self.k == 0 or not self._held:
            self._held = dict(super().act(observations))
        self._tick += 1
        return dict(self._held)


def cpu_per_second(field: str, size: int, k: int | None, repeats: int, seconds: float) -> float:
    """Least CPU s per simulated s of a match of two k-AIs (None: fixed commands)."""
    best = float("inf")
    for seed in range(repeats):
        spec = MatchSpec(field=field, team_size=size, duration=seconds, seed=seed,
                         blue=FIXED, yellow=FIXED)
        teams = None if k is None else {"blue": EveryKthTick(k), "yellow": EveryKthTick(k)}
        match = Match(spec, controllers=teams)
        t0 = time.process_time()
        match.run()
        best = min(best, time.process_time() - t0)
    return best / seconds


def wins(k: int, opponent: str, seeds: range) -> tuple[int, int, int]:
    """(won, drawn, lost) of the k-AI against a team of ``opponent`` chasers."""
    tally = [0, 0, 0]
    for seed in seeds:
        ai_blue = seed % 2 == 0
        spec = MatchSpec(blue=FIXED if ai_blue else opponent,
                         yellow=opponent if ai_blue else FIXED, duration=60.0, seed=seed)
        score = Match(spec, controllers={"blue" if ai_blue else "yellow": EveryKthTick(k)}
                      ).run().score
        mine, theirs = (score["blue"], score["yellow"]) if ai_blue else \
            (score["yellow"], score["blue"])
        tally[0 if mine > theirs else 1 if mine == theirs else 2] += 1
    return tally[0], tally[1], tally[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated s per match")
    parser.add_argument("--seeds", type=int, default=0, help="chaser matches per rate (0: none)")
    parser.add_argument("--first", type=int, default=15000, help="first seed")
    args = parser.parse_args()
    print(f"CPU per simulated second, min of {args.repeats} matches of {args.seconds:g} s")
    for field, size in (("vss", 3), ("ssl", 6), ("vss", 11)):
        base = cpu_per_second(field, size, 1, args.repeats, args.seconds)
        cells = [f"every tick {base * 1e3:.2f} ms ({1 / base:.0f}x real time)"]
        for k in RATES[1:]:
            c = cpu_per_second(field, size, k, args.repeats, args.seconds)
            cells.append(f"every {k} ticks {c * 1e3:.2f} ms ({c / base:.2f}x)")
        fixed = cpu_per_second(field, size, None, args.repeats, args.seconds)
        cells.append(f"fixed commands {fixed * 1e3:.2f} ms ({fixed / base:.2f}x)")
        print(f"{field} {size} v {size}: " + ", ".join(cells), flush=True)
    if args.seeds:
        seeds = range(args.first, args.first + args.seeds)
        for opponent in ("pure_pursuit", "predictive_intercept"):
            for k in RATES:
                w, d, lost = wins(k, opponent, seeds)
                print(f"every {k} tick(s) v {opponent}, seeds {seeds.start}-{seeds.stop - 1}: "
                      f"{w}/{d}/{lost} won/drawn/lost", flush=True)


if __name__ == "__main__":
    main()

"""The default AI against teams of ball chasers, over seeded vss 3 v 3 matches.

A "team of chasers" is a robot controller given to every robot of a team
(``--yellow pure_pursuit``): each robot pursues the ball with that law. The AI
plays blue on even seeds and yellow on odd ones, so neither end is favoured.
Prints wins, draws and losses and the goals for and against.

    python bench/ai_vs_chasers.py                       # 50 seeds, both chaser teams
    python bench/ai_vs_chasers.py --ai 'default_ai[law=pure_pursuit]' --seeds 20
"""

from __future__ import annotations

import argparse
import time

from soccer_sim.match.game import MatchSpec, play


def record(ai: str, opponent: str, seeds: range, duration: float) -> dict[str, int]:
    """Wins, draws, losses and goals of ``ai`` against ``opponent`` over ``seeds``."""
    tally = {"win": 0, "draw": 0, "loss": 0, "for": 0, "against": 0}
    for seed in seeds:
        ai_blue = seed % 2 == 0
        spec = MatchSpec(blue=ai if ai_blue else opponent, yellow=opponent if ai_blue else ai,
                         duration=duration, seed=seed)
        score = play(spec).score
        mine, theirs = (score["blue"], score["yellow"]) if ai_blue else \
            (score["yellow"], score["blue"])
        tally["for"] += mine
        tally["against"] += theirs
        tally["win" if mine > theirs else "draw" if mine == theirs else "loss"] += 1
    return tally


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ai", default="default_ai", help="the AI's controller spec")
    parser.add_argument("--against", default="pure_pursuit,predictive_intercept",
                        help="comma-separated robot controllers for the chaser team")
    parser.add_argument("--seeds", type=int, default=50)
    parser.add_argument("--first", type=int, default=0, help="first seed")
    parser.add_argument("--duration", type=float, default=60.0, help="s per match")
    args = parser.parse_args()
    seeds = range(args.first, args.first + args.seeds)
    for opponent in args.against.split(","):
        t0 = time.perf_counter()
        t = record(args.ai, opponent, seeds, args.duration)
        n = len(seeds)
        print(f"{args.ai} v {opponent}: {t['win']}/{n} won ({100 * t['win'] / n:.0f} %), "
              f"{t['draw']} drawn, {t['loss']} lost; goals {t['for']}-{t['against']} "
              f"({time.perf_counter() - t0:.0f} s)", flush=True)


if __name__ == "__main__":
    main()

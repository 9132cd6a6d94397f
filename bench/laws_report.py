"""The figures of docs/laws.md: every interception law side by side.

Prints, as Markdown: the side-by-side table of each bundled drill (the paper's
examples and the ball drills; the obstacle scene with ``pursuit_avoid[law=…]``),
each law's capture time over 50 seeded straight-line chases relative to pure
pursuit's closed form, predictive intercept against pure pursuit over 50 seeded
fast kicks, and the smallest turn-rate limit that still captures example A.
With ``--png DIR`` it also draws the side-by-side pictures.

    python bench/laws_report.py --png docs
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from soccer_sim.controllers import LAWS
from soccer_sim.drill.closed_form import closed_form_drill
from soccer_sim.drill.families import fast_kick, straight_line_chase
from soccer_sim.drill.metrics import Comparison
from soccer_sim.drill.run import compare, run_drill
from soccer_sim.drill.spec import build_drill, load_drill

DRILLS = ("paper_line", "paper_circle", "ball_bounce", "ball_fast", "ball_slow_roll")


def markdown(rows: list[Comparison]) -> str:
    """One drill's side-by-side table as Markdown."""
    def num(v: float | None) -> str:
        return "–" if v is None else f"{v:.3f}"

    out = ["| law | success | T mean [s] | T worst [s] | path [m] | peak abs(ω) [rad/s] "
           "| ∫ω² dt [rad²/s] | saturated [s] |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(f"| `{r.controller}` | {r.successes}/{r.runs} | {num(r.mean_time)} | "
                   f"{num(r.worst_time)} | {r.path_length:.3f} | {r.peak_omega:.3f} | "
                   f"{r.omega_sq_integral:.3f} | {r.saturated_time:.3f} |")
    return "\n".join(out)


def smallest_turn_limit(law: str) -> float:
    """The lowest max_turn_rate (rad/s) that still captures example A (bisection)."""
    base = load_drill("paper_line").spec.model_dump()

    def captures(limit: float) -> bool:
        data: dict[str, Any] = {**base, "robot": {**base["robot"], "max_turn_rate": limit}}
        data = {k: v for k, v in data.items() if k not in ("name",)}
        return run_drill(build_drill(data), controller=law).success

    lo, hi = 0.05, 20.0
    for _ in range(14):
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if captures(mid) else (mid, hi)
    return hi


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--png", metavar="DIR", help="draw laws_<drill>.png pictures here")
    args = parser.parse_args()
    for name in (*DRILLS, "paper_obstacles"):
        drill = load_drill(name)
        laws = LAWS if name != "paper_obstacles" else tuple(
            f"pursuit_avoid[law={law},cell_size=0.2,lookahead=0.15]" for law in LAWS)
        rows = compare(drill, laws, [drill.spec.seed])
        print(f"\n### {name}\n\n{markdown(rows)}")
        if args.png and name in ("paper_line", "paper_circle", "ball_bounce", "ball_fast"):
            from soccer_sim.render.drill_pictures import side_by_side_png
            out = Path(args.png) / f"laws_{name}.png"
            side_by_side_png(drill, rows, str(out))
            print(f"\n(wrote {out})")
    print("\n### 50 straight-line chases: capture time / pure pursuit's closed form\n")
    print("| law | captured | mean | best | worst |\n|---|---|---|---|---|")
    for law in LAWS:
        ratios = []
        for seed in range(50):
            drill = build_drill(straight_line_chase(seed))
            closed = closed_form_drill(drill)
            r = run_drill(drill, controller=law)
            if r.success and closed is not None and r.intercept_time is not None:
                ratios.append(r.intercept_time / closed[0])
        print(f"| `{law}` | {len(ratios)}/50 | {sum(ratios) / len(ratios):.4f} | "
              f"{min(ratios):.4f} | {max(ratios):.4f} |")
    print("\n### 50 fast kicks (ball 2.5–4 m/s, robot 2 m/s): pure pursuit's time / "
          "predictive intercept's\n")
    ratios, sooner = [], 0
    for seed in range(50):
        drill = build_drill(fast_kick(seed))
        pp = run_drill(drill, controller="pure_pursuit")
        pi = run_drill(drill, controller="predictive_intercept")
        if pp.success and pi.success:
            ratios.append(pp.intercept_time / pi.intercept_time)  # type: ignore[operator]
            sooner += pi.intercept_time < pp.intercept_time  # type: ignore[operator]
    print(f"both caught {len(ratios)}/50; predictive sooner in {sooner}; ratio mean "
          f"{sum(ratios) / len(ratios):.3f}, min {min(ratios):.4f}, max {max(ratios):.3f}")
    print("\n### smallest turn-rate limit that captures example A\n")
    print("| law | rad/s |\n|---|---|")
    for law in LAWS:
        print(f"| `{law}` | {smallest_turn_limit(law):.3f} |")


if __name__ == "__main__":
    main()

"""Drills: one robot against a scripted target or a moving ball, with metrics.

A drill is loaded from YAML (:func:`load_drill`), run once (:func:`run_drill`) or
for several controllers and seeds (:func:`compare`). Seeded drill families and the
paper's reproduction live in :mod:`soccer_sim.drill.families` and
:mod:`soccer_sim.drill.paper`.
"""

from .run import (
    Comparison,
    Drill,
    DrillResult,
    DrillSpec,
    build_drill,
    compare,
    load_drill,
    run_drill,
    summarize,
)

__all__ = ["Comparison", "Drill", "DrillResult", "DrillSpec", "build_drill", "compare",
           "load_drill", "run_drill", "summarize"]

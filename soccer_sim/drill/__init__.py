"""Drills: one robot against a scripted target or a moving ball, with metrics.

A drill is loaded from YAML (:func:`load_drill`), run once (:func:`run_drill`) or
for several controllers and seeds (:func:`compare`). The rooms: :mod:`.spec` (the
keys and their checks), :mod:`.motion` (the scripted target's path, the robot's arc
within a tick), :mod:`.run` (the run loop), :mod:`.metrics` (results and their
summary), :mod:`.families` (seeded drill families), :mod:`.closed_form` (pure
pursuit's closed forms) and :mod:`.paper` (the paper's reproduction).
"""

from .metrics import Comparison, DrillResult, summarize
from .run import compare, run_drill
from .spec import Drill, DrillSpec, build_drill, load_drill

__all__ = ["Comparison", "Drill", "DrillResult", "DrillSpec", "build_drill", "compare",
           "load_drill", "run_drill", "summarize"]

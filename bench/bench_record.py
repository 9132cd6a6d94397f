"""The recorder's cost against another revision's recorder, on this tree's engine.

    python bench/bench_record.py [--before REF] [--seconds 20] [--repeats 4]

``bench_match.py --before`` runs the other revision's whole package from its
sources (pure Python); this script instead loads only ``soccer_sim/replay/recording.py``
of revision REF as a module of its own and
attaches its ``Recorder`` to matches of this tree's engine, compiled or not. So
both recorders are measured in one process, on the same matches, interleaved
with plain runs: CPU time of ``Recorder(match)``, ``match.run()``, the arrays
taken and, as a save does, hashed (``arrays`` then, for format 2, ``digest``),
as a share of the plain match. Best of ``--repeats`` for each.

REF's ``recording.py`` runs on this tree's other modules, so REF must be one whose
recorder they still serve: one since the recorder moved into ``soccer_sim/replay/``.
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import tempfile
from pathlib import Path
from types import ModuleType
from typing import Any

from bench_match import match_cpu  # bench/bench_match.py

from soccer_sim.match.game import MatchSpec
from soccer_sim.native import build_status
from soccer_sim.replay import recording as replay


def recorder_of(ref: str) -> ModuleType:
    """``soccer_sim/replay/recording.py`` of revision ``ref``, loaded as
    ``soccer_sim.replay._recording_before``
    (its relative imports resolve to this tree's package)."""
    root = Path(__file__).resolve().parent.parent
    source = subprocess.run(["git", "-C", str(root), "show",
                             f"{ref}:soccer_sim/replay/recording.py"],
                            check=True, capture_output=True, text=True).stdout
    path = Path(tempfile.mkdtemp(prefix="bench-record-")) / "recording.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location("soccer_sim.replay._recording_before", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def cpu_per_tick(spec: MatchSpec, module: Any | None) -> float:
    """µs of CPU per tick of one match, recorded by ``module``'s Recorder (None: not),
    timed as bench_match times its record rows."""
    seconds = match_cpu(spec) if module is None else match_cpu(spec, True, module.Recorder)
    return seconds * spec.control_dt * 1e6  # (CPU s per simulated s, to µs a tick)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default="HEAD", metavar="REF")
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=4)
    args = parser.parse_args()
    before = recorder_of(args.before)
    print(f"engine: {build_status()}; {args.seconds:g} s matches, CPU time, best of "
          f"{args.repeats}")
    print(f"{'':24s}{'plain':>10s}{'before ' + args.before:>22s}{'this tree':>18s}")
    for field, size in (("vss", 3), ("ssl", 6)):
        spec = MatchSpec(field=field, team_size=size, duration=args.seconds, seed=1)
        runs: dict[str, list[float]] = {"plain": [], "before": [], "now": []}
        for _ in range(args.repeats):  # interleaved, so load changes hit all alike
            runs["plain"].append(cpu_per_tick(spec, None))
            runs["before"].append(cpu_per_tick(spec, before))
            runs["now"].append(cpu_per_tick(spec, replay))
        plain, old, new = (min(runs[k]) for k in ("plain", "before", "now"))
        print(f"{field} {size} v {size}, µs / tick     {plain:8.2f}"
              f"{old:12.2f} (+{100 * (old / plain - 1):4.1f} %)"
              f"{new:10.2f} (+{100 * (new / plain - 1):4.1f} %)")


if __name__ == "__main__":
    main()

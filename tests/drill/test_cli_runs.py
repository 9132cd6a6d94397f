"""Several runs of a drill end with one summary line over them."""

from __future__ import annotations

import re
import subprocess
import sys


def test_runs_summary_line_counts_and_spreads_the_runs() -> None:
    out = subprocess.run([sys.executable, "-m", "soccer_sim", "drill", "paper_line", "--runs",
                          "2", "--headless"], capture_output=True, text=True, check=True,
                         timeout=120).stdout.strip().splitlines()
    times = [float(m[1]) for line in out if (m := re.search(r"intercepted at t = ([\d.]+)",
                                                             line))]
    assert len(times) == 2
    match = re.fullmatch(r"2/2 runs intercepted; intercept time mean ([\d.]+) s, "
                         r"min ([\d.]+) s, max ([\d.]+) s", out[-1])
    assert match, out[-1]
    mean, low, high = (float(g) for g in match.groups())
    assert low == round(min(times), 4) and high == round(max(times), 4)
    assert abs(mean - sum(times) / 2) < 1e-3

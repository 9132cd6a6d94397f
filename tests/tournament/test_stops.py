"""A tournament's Ctrl-C and SIGTERM (commands/tournament.py ``_stops``)."""

from __future__ import annotations

import os
import subprocess
import sys

_LANDS_IN_A_FINALIZER = """
import os, signal, time
from soccer_sim.commands.tournament import _stops

class Dying:
    def __del__(self):
        os.kill(os.getpid(), signal.SIGINT)
        for _ in range(200000):  # the handler runs here, inside __del__
            pass

received = []
try:
    with _stops(received):
        Dying()
        end = time.monotonic() + 5
        while time.monotonic() < end:
            pass
    print("not stopped", received)
except KeyboardInterrupt:
    print("stopped", received)
"""


def test_a_ctrl_c_that_lands_in_a_finalizer_still_stops_the_run() -> None:
    # seen in CI: the handler's KeyboardInterrupt raised inside a dask Future's __del__
    # was printed as "Exception ignored" and lost, and the run went on to exit 0
    env = {**os.environ, "SOCCER_SIM_PURE_PYTHON": "1"}
    done = subprocess.run([sys.executable, "-c", _LANDS_IN_A_FINALIZER], env=env,
                          capture_output=True, text=True, timeout=60)
    assert done.stdout.strip() == "stopped [2]", (done.stdout, done.stderr)
    assert "Exception ignored" not in done.stderr, done.stderr

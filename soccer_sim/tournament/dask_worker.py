"""What the tournament's own dask workers run on start: imported only with ``--dask``.

A :class:`~distributed.LocalCluster`'s first workers are spawned while the run
ignores SIGINT (``executors._sigint_ignored``), and an ignored signal stays ignored in
the children; but a worker the nanny restarts after a death (a controller that killed
its process) is spawned later, from the run's own process, with Ctrl-C live again: a
Ctrl-C then printed that worker's ``KeyboardInterrupt`` traceback. A plugin runs on
every worker the scheduler sees, the restarted ones too.
"""

from __future__ import annotations

import signal
import threading
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin


class IgnoreCtrlC(WorkerPlugin):  # type: ignore[misc, unused-ignore]
    """Each worker of the run's LocalCluster leaves Ctrl-C to the run, which closes the
    cluster."""

    name = "soccer-sim-ignore-ctrl-c"

    def setup(self, worker: Any) -> None:
        # (a worker's event loop runs in its process's main thread, where a signal's
        # disposition can be set; anywhere else this would raise, so it checks)
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)

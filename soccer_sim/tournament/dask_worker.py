"""What the tournament's own dask workers run on start: imported only with ``--dask``,
named as a preload of the LocalCluster's workers (distributed imports it in each
worker process and calls :func:`dask_setup` before the worker registers).

A LocalCluster's first workers are spawned while the run ignores SIGINT
(``executors._sigint_ignored``), and an ignored signal stays ignored in the children;
but a worker the nanny restarts after a death (a controller that killed its process)
is spawned later, from the run's own process, with Ctrl-C live again: a Ctrl-C then
printed that worker's ``KeyboardInterrupt`` traceback. And a worker still registering
when the run stops and closes the cluster prints distributed's own traceback (its
nanny catches ``Exception``, not the ``CancelledError`` of the cut registration).
Every worker the nanny starts runs this setup: it leaves Ctrl-C to the run, and what
it writes to ``sys.stderr`` goes to a log (``WORKER_LOG``, made when first written),
not to the run's terminal.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from typing import Any

WORKER_LOG = "SOCCER_SIM_DASK_WORKER_LOG"  # the environment variable naming the log


class _LateFile:
    """A text stream that opens ``path`` for appending at its first write."""

    def __init__(self, path: str) -> None:
        self.path = path
        self._file: Any = None

    def write(self, text: str) -> int:
        if self._file is None:
            os.makedirs(os.path.dirname(self.path) or ".", exist_ok=True)
            self._file = open(self.path, "a", buffering=1, encoding="utf-8",
                              errors="backslashreplace")
        return int(self._file.write(text))

    def flush(self) -> None:
        if self._file is not None:
            self._file.flush()


def dask_setup(worker: Any) -> None:
    """Called by distributed in each worker process as it starts (the preload's hook)."""
    # (a worker's event loop runs in its process's main thread, where a signal's
    # disposition can be set; anywhere else that raises, so it checks)
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    path = os.environ.get(WORKER_LOG)
    if path:
        sys.stderr = _LateFile(path)


__all__ = ["WORKER_LOG", "dask_setup"]

"""Writing a file so that a killed run never leaves half of it behind.

A save goes to a hidden ``.NAME.PID.XXXX.partial`` beside the target and is renamed
over it when complete. A run killed mid-save (SIGKILL, power) leaves its partial
file; the next save to the same target removes the partial files whose process is
gone, so they do not pile up. Partial files of a save still running in another
process are left alone.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process: alive
        return True
    return True


def remove_stale_partials(target: Path) -> list[Path]:
    """Delete the partial files left for ``target`` by processes that no longer run;
    returns what was removed."""
    pattern = re.compile(rf"^\.{re.escape(target.name)}\.(\d+)\.[^.]+\.partial$")
    removed: list[Path] = []
    try:
        entries = list(target.parent.iterdir())
    except OSError:
        return removed
    for entry in entries:
        found = pattern.match(entry.name)
        if found and not _alive(int(found[1])):
            try:
                entry.unlink()
                removed.append(entry)
            except OSError:
                pass
    return removed


def open_partial(target: Path) -> tuple[int, Path]:
    """A new partial file for ``target`` (after removing stale ones): (fd, path)."""
    remove_stale_partials(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".partial",
                               dir=target.parent)
    return fd, Path(tmp)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_file(target: str | Path, write: Callable[[BinaryIO], object]) -> Path:
    """Write ``target`` by ``write(file)`` into a partial file beside it, then rename it
    into place (parent folders are made): a failure on the way (a full disk, an
    exception in ``write``, Ctrl-C) leaves what was at ``target`` before. Returns it."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, partial = open_partial(target)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.chmod(partial, 0o666 & ~_umask())
        os.replace(partial, target)
    finally:
        partial.unlink(missing_ok=True)
    return target

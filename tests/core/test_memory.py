"""fault_in (soccer_sim/replay/memory.py): pages mapped at once, numbers unchanged."""

from __future__ import annotations

import mmap
import resource
import sys

import numpy as np
import pytest

from soccer_sim.replay.memory import fault_in


def _faults() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def _fresh(shape: tuple[int, int]) -> np.ndarray:
    """Zeros in a mapping of their own, none of its pages touched yet (an array from
    the allocator may sit on memory the process has mapped before, whatever ran
    earlier in the suite)."""
    pages = mmap.mmap(-1, 8 * shape[0] * shape[1], flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    return np.frombuffer(pages, dtype=np.float64).reshape(shape)


@pytest.mark.skipif(sys.platform != "linux", reason="MADV_POPULATE_WRITE is Linux's")
def test_a_fresh_array_is_mapped_in_one_call_and_keeps_its_numbers() -> None:
    control = _fresh((4096, 64))
    faults = _faults()
    control += 1.0
    if _faults() - faults < 100:  # (huge pages, say: then there is nothing to save)
        pytest.skip("this system does not fault a fresh mapping in a page at a time")
    rows = _fresh((4096, 64))
    rows[::97] = np.arange(64.0)  # (a page in twelve written: the others untouched)
    before = np.zeros((4096, 64))
    before[::97] = np.arange(64.0)
    if not fault_in(rows):
        pytest.skip("this kernel has no MADV_POPULATE_WRITE (Linux 5.14)")
    assert np.array_equal(rows, before)
    faults = _faults()
    rows += 1.0  # every page written: none faults any more
    assert _faults() - faults < 8, "the pages were not mapped in advance"
    assert np.array_equal(rows, before + 1.0)


def test_what_it_cannot_map_it_leaves_alone() -> None:
    small = np.arange(8.0)  # less than a page
    assert fault_in(small) is False and np.array_equal(small, np.arange(8.0))
    strided = np.zeros((1024, 64))[:, ::2]  # not contiguous
    assert fault_in(strided) is False

"""The per-tick half of the match recorder (:class:`soccer_sim.replay.Recorder`).

A tick's numbers are staged here as cheaply as they can be taken: the world's body
records by one copy of its native buffer, the time and the held commands by one
``struct`` pack of a list the tick's numbers are gathered in. Every ``size`` ticks,
and whenever the recorder asks, the recorder takes a whole block out into its rows
at once. This module is compiled with the simulation (``setup.py``): a tick here is
one compiled call, no interpreted bytecode.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

from .world import World

if TYPE_CHECKING:
    from .match import Match


class RecordStage:
    """A block of ``size`` ticks: called once after each tick of a match (a tick hook).

    Tick ``k`` of the block (``0 <= k < staged``) holds:

    - the world's body records, bytes ``k * span_bytes`` on in :attr:`records`, copied
      from the world's native buffer (see :meth:`World.raw_records`);
    - ``width`` float64 numbers, bytes ``8 * k * width`` on in ``numbers``: the
      world's time (s), then every robot's command (v, ω, kick), by robot id.

    ``on_full`` is called when the block is full and ``on_reindex`` before a tick of a
    world whose bodies were re-indexed (the buffer copied is then freed): each must
    empty the block (:meth:`restart`, or :meth:`attach` for a new buffer).
    """

    def __init__(self, world: World, robots: int, size: int, numbers: memoryview,
                 on_full: Callable[[], None], on_reindex: Callable[[], None]) -> None:
        self.world = world
        self.size = size  # ticks a block holds
        self.width = 1 + 3 * robots  # numbers a tick
        if len(numbers) != 8 * size * self.width:
            raise ValueError(f"numbers holds {len(numbers)} bytes, not {size} ticks' "
                             f"{self.width} float64 numbers")
        self.numbers = numbers
        self._pack = struct.Struct(f"={self.width}d").pack_into
        # This tick's numbers, gathered to be packed at once. The list is the same
        # every tick, so a command's floats are let go a tick later, still in cache
        # (kept for a whole block, freeing them cost more than the pack saved).
        self._gathered: list[object] = [0.0] * self.width
        self.staged = 0  # ticks in the block
        self.on_full = on_full
        self.on_reindex = on_reindex
        self.generation = -1  # of the world's layout the buffer copied is valid for
        self.span: memoryview = memoryview(b"")
        self.records: memoryview = memoryview(bytearray())
        self.span_bytes = 0
        self._slots: list[slice] = []  # the slice of records for each tick of the block

    def attach(self, span: memoryview, records: memoryview, generation: int) -> None:
        """Copy ``span`` (bytes of the world's native buffer, valid while the world's
        ``layout_generation`` is ``generation``) into ``records`` every tick, from an
        empty block; ``records`` holds ``size`` copies of it."""
        self.span, self.records, self.generation = span, records, generation
        self.span_bytes = width = len(span)
        self._slots = [slice(k * width, (k + 1) * width) for k in range(self.size)]
        self.staged = 0

    def restart(self) -> None:
        """Empty the block (its ticks were taken out)."""
        self.staged = 0

    def __call__(self, match: Match) -> None:
        world = self.world
        if world.layout_generation != self.generation:
            self.on_reindex()
        k = self.staged
        self.records[self._slots[k]] = self.span  # one memmove
        gathered = self._gathered
        gathered[0] = world.time
        # (as tuples of objects: a command's numbers are passed on as they are, not
        # unboxed and boxed again)
        commands = cast("list[tuple[object, ...]]", cast(Any, match).commands)
        if 1 + 3 * len(commands) != self.width:
            raise ValueError(f"the match holds {len(commands)} commands, not one for "
                             f"each of the {(self.width - 1) // 3} robots recorded")
        at = 1
        for command in commands:
            gathered[at] = command[0]
            gathered[at + 1] = command[1]
            gathered[at + 2] = command[2]
            at += 3
        self._pack(self.numbers, 8 * k * self.width, *gathered)
        k += 1
        self.staged = k
        if k == self.size:
            self.on_full()

"""The per-tick half of the match recorder (:class:`soccer_sim.replay.Recorder`).

A tick's numbers are staged here as cheaply as they can be taken: the world's body
records by one copy of its native buffer, the time and the held commands gathered
in a list, :data:`GATHERED` ticks of them converted by one ``struct`` pack. Every
``size`` ticks, and whenever the recorder asks, the recorder takes a whole block out
into its rows at once. This module is compiled with the simulation (``setup.py``):
a tick here is one compiled call, no interpreted bytecode.
"""

from __future__ import annotations

import struct
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

from ..sim.world import World

if TYPE_CHECKING:
    from ..match.game import Match

# Ticks whose numbers are gathered before one pack converts them. A pack call costs
# about as much as converting 20 numbers, so one a tick doubled its price; holding
# a whole block's floats (hundreds of ticks) made the match pay for freeing them
# later, out of cache. 16 ticks' floats stay in cache.
GATHERED = 16


class RecordStage:
    """A block of ``size`` ticks: called once after each tick of a match (a tick hook).

    Tick ``k`` of the block (``0 <= k < staged``) holds:

    - the world's body records, bytes ``k * span_bytes`` on in :attr:`records`, copied
      from the world's native buffer (see :meth:`World.raw_records`);
    - ``width`` float64 numbers, bytes ``8 * k * width`` on in ``numbers`` once
      :meth:`pack` has run (it runs by itself every :data:`GATHERED` ticks): the
      world's time (s), then every robot's command (v, ω, kick), by robot id; with
      ``per_robot`` 5 (fields with omni robots or dribblers), (v, ω, kick, vy, dribble).
      ``numbers`` has room for :func:`rows_for` ``(size)`` ticks.

    ``on_full`` is called when the block is full and ``on_reindex`` before a tick of a
    world whose bodies were re-indexed (the buffer copied is then freed): each must
    empty the block (:meth:`restart`, or :meth:`attach` for a new buffer).
    """

    def __init__(self, world: World, robots: int, size: int, numbers: memoryview,
                 on_full: Callable[[], None], on_reindex: Callable[[], None],
                 per_robot: int = 3) -> None:
        if per_robot not in (3, 5):
            raise ValueError(f"a command is 3 or 5 numbers, not {per_robot}")
        self.world = world
        self.size = size  # ticks a block holds
        self.per_robot = per_robot  # numbers of a command
        self.width = 1 + per_robot * robots  # numbers a tick
        if len(numbers) != 8 * rows_for(size) * self.width:
            raise ValueError(f"numbers holds {len(numbers)} bytes, not {rows_for(size)} "
                             f"ticks' {self.width} float64 numbers")
        self.numbers = numbers
        self._pack = struct.Struct(f"={GATHERED * self.width}d").pack_into
        # The numbers of the last GATHERED ticks, from tick `_first` of the block on.
        # (The same list throughout: a command's floats are let go 16 ticks later.)
        self._gathered: list[object] = [0.0] * (GATHERED * self.width)
        self._first = 0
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
        self.staged = self._first = 0

    def start(self) -> None:
        """Stage the state before the first tick, as tick 0 of an empty block: the
        records and the time, and no commands (zeros)."""
        self.records[self._slots[0]] = self.span
        self._gathered[:self.width] = [self.world.time] + [0.0] * (self.width - 1)
        self.staged = 1

    def restart(self) -> None:
        """Empty the block (its ticks were taken out)."""
        self.staged = self._first = 0

    def pack(self) -> None:
        """Convert the numbers gathered since the last pack into ``numbers``, if any
        (the whole list: the slots of ticks not staged yet are written too, and
        overwritten later)."""
        if self.staged > self._first:
            self._pack(self.numbers, 8 * self._first * self.width, *self._gathered)

    def __call__(self, match: Match) -> None:
        world = self.world
        if world.layout_generation != self.generation:
            self.on_reindex()
        k = self.staged
        self.records[self._slots[k]] = self.span  # one memmove
        gathered = self._gathered
        at = (k - self._first) * self.width
        gathered[at] = world.time
        # (as tuples of objects: a command's numbers are passed on as they are, not
        # unboxed and boxed again)
        commands = cast("list[tuple[object, ...]]", cast(Any, match).commands)
        per_robot = self.per_robot
        if 1 + per_robot * len(commands) != self.width:
            raise ValueError(f"the match holds {len(commands)} commands, not one for "
                             f"each of the {(self.width - 1) // per_robot} robots recorded")
        if per_robot == 3:
            for command in commands:
                gathered[at + 1] = command[0]
                gathered[at + 2] = command[1]
                gathered[at + 3] = command[2]
                at += 3
        else:  # (v, ω, kick, vy, dribble): a 3-number command's vy and dribble are 0
            for command in commands:
                gathered[at + 1] = command[0]
                gathered[at + 2] = command[1]
                gathered[at + 3] = command[2]
                wide = len(command) > 3
                gathered[at + 4] = command[3] if wide else 0.0
                gathered[at + 5] = float(command[4]) if wide else 0.0  # type: ignore[arg-type]
                at += 5
        k += 1
        self.staged = k
        if k - self._first == GATHERED:
            self.pack()
            self._first = k
        if k == self.size:
            self.on_full()


def rows_for(size: int) -> int:
    """Ticks of numbers a block of ``size`` ticks needs room for (a whole number of
    packs of :data:`GATHERED` ticks)."""
    return -(-size // GATHERED) * GATHERED

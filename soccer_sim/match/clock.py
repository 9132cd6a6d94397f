"""The match clock: a half's and the match's length, half time and the end.

Time is the world's (``world.time``, s); the referee asks the clock once per control
tick, after the rules (:func:`tick`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..sim.rules import HalvesSpec
from .events import TEAMS, MatchEvent, other_team

if TYPE_CHECKING:
    from .referee import Referee


def lengths(halves: HalvesSpec, duration: float) -> tuple[float, float]:
    """(a half's length, the match's length) in s: ``halves.count`` × ``halves.length``
    when the rules set a half's length, else ``duration`` split into the halves."""
    half_length = halves.length if halves.length is not None else duration / halves.count
    total = halves.count * halves.length if halves.length is not None else duration
    return half_length, total


def tick(ref: Referee) -> None:
    """The end once the clock reaches the match's length, else half time at the end of
    every half but the last."""
    world = ref.world
    if world.time >= ref.duration - 1e-9:
        ref.finished = True
        ref.phase = "end"
        ref.events.append(MatchEvent(world.time, "end", score=ref._score_tuple()))
    elif ref.half < ref._halves and world.time >= ref.half * ref.half_length - 1e-9:
        half_time(ref)


def half_time(ref: Referee) -> None:
    """The next half: logged, the teams change ends when the rules say so, and the
    team that did not kick off the last half kicks off."""
    ref.half += 1
    ref.events.append(MatchEvent(ref.world.time, "half_time", score=ref._score_tuple(),
                                 detail=f"half {ref.half} of {ref.rules.halves.count}"))
    if ref.rules.halves.swap_sides:
        ref.defends = {t: ("right" if s == "left" else "left")
                       for t, s in ref.defends.items()}
        ref._sides_changed()
    first = ref._first_kickoff or TEAMS[0]
    ref.kickoff(first if ref.half % 2 == 1 else other_team(first), "half_time")

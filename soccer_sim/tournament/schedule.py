"""Who plays what: the list of games, each named by a stable id and seeded from it.

- Drill event ``e``, seed index ``k``: one game per entrant, ids
  ``d{e}.{k}.{entrant}``, all on the same seed (every entrant meets the same
  drills).
- Match event ``e``: each pairing (a, b) plays ``pairs`` game pairs; pair
  ``p`` is two games on one seed, ``m{e}.{a}~{b}.{p}.0`` with a as blue and
  ``...{p}.1`` with the sides swapped (as chess managers play each opening
  twice with colours swapped).

A seed is a hash of the spec digest and the game's id (its leg left out), so a
game's result is fully determined by (digest, id): not by the worker count,
the order games finish in, or the machine.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal

from .spec import Tournament


@dataclass(frozen=True)
class Game:
    """One game to play: a drill run of one entrant, or one match leg."""

    id: str
    kind: Literal["drill", "match"]
    event: int  # index among the spec's drill events or among its match events
    seed: int
    entrants: tuple[str, ...]  # drill: (entrant,); match: (blue, yellow)
    round: int  # drill: seed index k; match: pair index p
    leg: int = 0  # match: 0 or 1 (sides swapped)


def derive_seed(digest: str, key: str) -> int:
    """A seed in [0, 2**31) from the spec digest and a game's key."""
    return int.from_bytes(hashlib.sha256(f"{digest}/{key}".encode()).digest()[:4], "big") >> 1


def games(tournament: Tournament) -> Iterator[Game]:
    """Every game of the tournament, in schedule order (rounds interleaved, so that a
    partial run has played every entrant about equally)."""
    spec = tournament.spec
    digest = tournament.digest
    names = tournament.entrant_names
    for e, drill_event in enumerate(spec.events.drills):
        for k in range(drill_event.seeds):
            seed = derive_seed(digest, f"d{e}.{k}")
            for name in names:
                yield Game(f"d{e}.{k}.{name}", "drill", e, seed, (name,), k)
    pairings = tournament.pairings()
    for e, match_event in enumerate(spec.events.matches):
        for p in range(match_event.pairs):
            for a, b in pairings:
                key = f"m{e}.{a}~{b}.{p}"
                seed = derive_seed(digest, key)
                yield Game(f"{key}.0", "match", e, seed, (a, b), p, 0)
                yield Game(f"{key}.1", "match", e, seed, (b, a), p, 1)


def game_count(tournament: Tournament) -> int:
    """How many games :func:`games` yields."""
    spec = tournament.spec
    n = len(spec.entrants)
    drills = sum(event.seeds for event in spec.events.drills) * n
    matches = sum(2 * event.pairs for event in spec.events.matches) * len(tournament.pairings())
    return drills + matches

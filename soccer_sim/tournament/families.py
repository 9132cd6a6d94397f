"""A tournament's drill families: one drill drawn per seed, the same for every entrant.

The draw is :func:`soccer_sim.drill.families.draw_drill` (the one ``Intercept-v0`` uses
too), from ``numpy`` PCG64 seeded by the game's seed, on the family's field already
loaded with the tournament: a function of the family and the seed alone, so every
worker on every machine builds the same drill without the field's file.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..drill.families import draw_drill
from ..drill.run import Drill
from ..errors import ConfigError
from .spec import Tournament


def family_drill(tournament: Tournament, event: int, seed: int, *,
                 checked: bool = False) -> Drill:
    """The drill event ``event`` (a family) draws for ``seed``; ``checked``: through
    every check of a drill file (the field loaded from its file), as a first draw."""
    family = tournament.spec.events.drills[event].family
    assert family is not None
    field = None if checked else tournament.fields[family.field]
    drill = draw_drill(family, np.random.default_rng(seed), field,
                       field_ref=tournament.family_fields[family.field],
                       file=f"<family {event}>")
    return Drill(drill.spec, f"family{event}", drill.file, drill.field, drill.robot)


def check_families(tournament: Tournament, error: Callable[..., ConfigError]) -> None:
    """Draw each family once (seed 0, every check of a drill file): a family that cannot
    give a drill is a located error before anything runs."""
    for k, event in enumerate(tournament.spec.events.drills):
        if event.family is None:
            continue
        try:
            family_drill(tournament, k, 0, checked=True)
        except ConfigError as exc:
            inner = () if exc.key_path in ("", "family") else (exc.key_path,)
            raise error(exc.message, "events", "drills", k, "family", *inner) from None

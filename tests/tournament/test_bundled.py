"""The bundled specs load, with the games they say."""

from __future__ import annotations

from soccer_sim.controllers import LAWS
from soccer_sim.tournament import games, load_tournament


def test_interception_laws_spec_loads() -> None:
    t = load_tournament("interception_laws")
    assert t.entrant_names == list(LAWS)
    assert sum(1 for _ in games(t)) == 6 * (1 + 1 + 40 + 40 + 30 + 20)


def test_ai_laws_spec_loads() -> None:
    t = load_tournament("ai_laws")
    assert len(t.entrant_names) == 6
    assert sum(1 for _ in games(t)) == 15 * 5 * 2


def test_quick_spec_loads_and_is_small() -> None:
    t = load_tournament("quick")
    assert sum(1 for _ in games(t)) == 42


def test_ai_vs_chasers_is_a_gauntlet_of_the_default_ai() -> None:
    t = load_tournament("ai_vs_chasers")
    assert t.entrant_names[0] == "default_ai" and len(t.entrant_names) == 3
    pairs = {(g.entrants[0], g.entrants[1]) for g in games(t)}
    assert all("default_ai" in pair for pair in pairs)
    assert sum(1 for _ in games(t)) == 2 * 25 * 2

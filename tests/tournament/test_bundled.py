"""The bundled specs load (the law specs once the interception laws exist)."""

from __future__ import annotations

import pytest

from soccer_sim.control import REGISTRY, parameters_of
from soccer_sim.tournament import games, load_tournament

LAWS = ("pure_pursuit", "proportional_navigation", "augmented_pn", "deviated_pursuit",
        "constant_bearing", "predictive_intercept")


def _laws_exist() -> bool:
    return all(law in REGISTRY for law in LAWS)


@pytest.mark.skipif(not _laws_exist(), reason="the interception laws are not in controllers/")
def test_interception_laws_spec_loads() -> None:
    t = load_tournament("interception_laws")
    assert t.entrant_names == list(LAWS)
    assert sum(1 for _ in games(t)) == 6 * (1 + 1 + 40 + 40 + 30 + 20)


@pytest.mark.skipif(not _laws_exist() or "law" not in {
    p.name for p in parameters_of(REGISTRY["default_ai"])[0]},
    reason="default_ai has no law parameter yet")
def test_ai_laws_spec_loads() -> None:
    t = load_tournament("ai_laws")
    assert len(t.entrant_names) == 6
    assert sum(1 for _ in games(t)) == 15 * 5 * 2


def test_quick_spec_loads_and_is_small() -> None:
    t = load_tournament("quick")
    assert sum(1 for _ in games(t)) == 42

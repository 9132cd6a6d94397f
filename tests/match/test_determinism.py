"""Same seed, same match, bit for bit; different seeds, different matches."""

from __future__ import annotations

from soccer_sim.match.game import MatchSpec, play


def test_same_seed_same_match() -> None:
    spec = MatchSpec(duration=15.0, seed=7)
    a, b = play(spec), play(spec)
    assert a.final_hash == b.final_hash
    assert [e.to_dict() for e in a.events] == [e.to_dict() for e in b.events]
    assert a.ticks == b.ticks == 900


def test_other_seed_other_match() -> None:
    a = play(MatchSpec(duration=5.0, seed=1))
    b = play(MatchSpec(duration=5.0, seed=2))
    assert a.final_hash != b.final_hash


def test_config_hash_covers_spec_and_field() -> None:
    spec = MatchSpec(seed=1)
    assert spec.config_hash() == MatchSpec(seed=1).config_hash()
    assert spec.config_hash() != MatchSpec(seed=2).config_hash()
    field = spec.load_field()
    changed = field.model_copy(update={"length": field.length + 0.01})
    assert spec.config_hash(changed) != spec.config_hash(field)

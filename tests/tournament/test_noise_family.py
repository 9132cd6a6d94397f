"""A drill family can sweep imperfect sensing: every entrant meets the same noisy drills,
drawn in the family's ranges, and a family without ranges draws exact sensing."""

from __future__ import annotations

from pathlib import Path

from soccer_sim.drill.run import run_drill
from soccer_sim.tournament import load_tournament
from soccer_sim.tournament.spec import family_drill

SPEC = Path(__file__).parent / "specs" / "noise.yaml"


def test_a_noise_family_draws_sensing_in_its_ranges() -> None:
    tournament = load_tournament(SPEC)
    for seed in range(6):
        exact = family_drill(tournament, 0, seed).spec.sensing
        noisy = family_drill(tournament, 1, seed).spec.sensing
        assert exact.perfect
        assert 0.02 <= noisy.position_noise <= 0.2 and 0.0 <= noisy.heading_noise <= 0.1
        assert 2 <= noisy.latency_ticks <= 8 and 0.0 <= noisy.drop_probability <= 0.3
        # the same seed draws the same drill: every entrant meets it
        assert family_drill(tournament, 1, seed) == family_drill(tournament, 1, seed)


def test_noise_changes_what_a_law_does_on_the_same_drill() -> None:
    tournament = load_tournament(SPEC)
    differ = 0
    for seed in range(6):
        noisy = family_drill(tournament, 1, seed)
        exact = noisy.__class__(noisy.spec.model_copy(update={"sensing": type(
            noisy.spec.sensing)()}), noisy.name, noisy.file, noisy.field, noisy.robot)
        a = run_drill(noisy, seed=seed, controller="pure_pursuit")
        b = run_drill(exact, seed=seed, controller="pure_pursuit")
        differ += a.trace.robot != b.trace.robot
    assert differ == 6

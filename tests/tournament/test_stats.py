"""The statistics on synthetic results with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccer_sim.tournament import stats


def test_wilson_matches_the_closed_form() -> None:
    lo, hi = stats.wilson(8, 10)
    # Wilson 95 % for 8/10, as tabulated (e.g. Newcombe 1998): 0.490 .. 0.943
    assert lo == pytest.approx(0.4902, abs=1e-4) and hi == pytest.approx(0.9433, abs=1e-4)
    assert stats.wilson(0, 5)[0] == 0.0 and stats.wilson(5, 5)[1] == 1.0


def test_wilcoxon_detects_a_shift_and_not_noise() -> None:
    rng = np.random.default_rng(3)
    assert stats.wilcoxon_p(list(rng.normal(0.3, 0.2, 30))) < 1e-3
    p_values = [stats.wilcoxon_p(list(rng.normal(0.0, 1.0, 30))) for _ in range(200)]
    rejected = sum(p < 0.05 for p in p_values) / len(p_values)
    assert 0.01 <= rejected <= 0.10  # about the nominal 5 % under the null


def _synthetic_pairs(rng: np.random.Generator, true_elo: np.ndarray, pairs_per_pairing: int,
                     draw: float = 0.2) -> list[list[tuple[int, int, float]]]:
    """Pairs of games with Bradley–Terry win chances, some games drawn."""
    n = len(true_elo)
    out = []
    for a in range(n):
        for b in range(a + 1, n):
            p = 1 / (1 + 10 ** (-(true_elo[a] - true_elo[b]) / 400))
            for _ in range(pairs_per_pairing):
                pair = []
                for blue, yellow in ((a, b), (b, a)):
                    u = rng.uniform()
                    # a drawn game keeps the expected score: BT's P(a beats b) = p
                    if u < draw:
                        score_a = 0.5
                    else:
                        score_a = 1.0 if rng.uniform() < (p - draw / 2) / (1 - draw) else 0.0
                    pair.append((blue, yellow, score_a if blue == a else 1 - score_a))
                out.append(pair)
    return out


def test_bradley_terry_recovers_the_order_of_known_strengths() -> None:
    true_elo = np.array([-150.0, -50.0, 50.0, 150.0])
    rng = np.random.default_rng(11)
    ratings = stats.rate_pairs(4, _synthetic_pairs(rng, true_elo, 150), rng, resamples=200)
    assert list(np.argsort(ratings.elo)) == [0, 1, 2, 3]
    assert np.max(np.abs(ratings.elo - true_elo)) < 40
    assert np.all(ratings.low < ratings.elo) and np.all(ratings.elo < ratings.high)


def test_bradley_terry_intervals_cover_the_truth_at_about_the_nominal_rate() -> None:
    true_elo = np.array([-100.0, 0.0, 100.0])  # mean 0, as the fit reports
    rng = np.random.default_rng(5)
    covered = total = 0
    for _ in range(60):
        ratings = stats.rate_pairs(3, _synthetic_pairs(rng, true_elo, 60), rng, resamples=200)
        covered += int(np.sum((ratings.low <= true_elo) & (true_elo <= ratings.high)))
        total += 3
    rate = covered / total
    assert 0.88 <= rate <= 0.99, rate  # nominal 95 %; 180 intervals, binomial sd ≈ 1.6 %


def test_bradley_terry_gives_finite_ratings_to_a_clean_sweep() -> None:
    i = np.array([0] * 10)
    j = np.array([1] * 10)
    r = stats.bradley_terry(2, i, j, np.ones(10))
    assert np.all(np.isfinite(r)) and r[0] > r[1]


def _pair_points(rng: np.random.Generator, elo: float, n: int) -> list[float]:
    """Points of the first entrant per game pair (two games, draws a third of the time)."""
    p = stats.elo_to_score(elo)
    draw = 0.3
    out = []
    for _ in range(n):
        pts = 0.0
        for _ in range(2):
            u = rng.uniform()
            pts += 0.5 if u < draw else (1.0 if rng.uniform() < (p - draw / 2) / (1 - draw)
                                         else 0.0)
        out.append(pts)
    return out


@pytest.mark.parametrize(("true_elo", "expected"), [(40.0, "H1"), (0.0, "H0")])
def test_sprt_accepts_the_true_hypothesis(true_elo: float, expected: str) -> None:
    rng = np.random.default_rng(7 if expected == "H1" else 8)
    verdicts = []
    for _ in range(40):
        points = _pair_points(rng, true_elo, 4000)
        decision = None
        for n in range(2, len(points) + 1):
            state = stats.sprt(points[:n], 0.0, 40.0)
            if state.decision is not None:
                decision = state.decision
                break
        verdicts.append(decision)
    right = verdicts.count(expected) / len(verdicts)
    assert right >= 0.85, verdicts  # α = β = 0.05: about 95 % right


def test_pentanomial_and_los() -> None:
    assert stats.pentanomial([0, 0.5, 1, 1, 1.5, 2, 2]) == [1, 1, 2, 1, 2]
    assert stats.likelihood_of_superiority(10, 10) == pytest.approx(0.5)
    assert stats.likelihood_of_superiority(20, 5) == pytest.approx(
        0.5 * (1 + math.erf(15 / math.sqrt(25) / math.sqrt(2))))
    assert stats.likelihood_of_superiority(0, 0) is None

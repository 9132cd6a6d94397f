"""Statistics for standings, in numpy: intervals, paired tests, Bradley–Terry, SPRT.

Every random draw here comes from a generator the caller seeds (the report
seeds it from the spec digest), so the same results give the same numbers.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

ELO = 400.0 / math.log(10.0)  # Elo points per natural-log unit of the odds
Z95 = 1.959963984540054  # two-sided 95 % normal quantile


def normal_cdf(x: float) -> float:
    """Φ(x)."""
    return 0.5 * (1.0 + math.erf(x / math.sqrt(2.0)))


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion (95 % by default)."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, centre - half), min(1.0, centre + half))


def bootstrap_ci(values: Sequence[float], statistic: str, rng: np.random.Generator,
                 resamples: int = 1000) -> tuple[float, float] | None:
    """Percentile bootstrap 95 % interval of the mean or median of ``values``."""
    x = np.asarray(values, dtype=float)
    if len(x) < 2:
        return None
    # in chunks of resamples: memory stays bounded however many games there are
    chunk = max(1, min(resamples, 100_000 // len(x)))
    parts = []
    for start in range(0, resamples, chunk):
        idx = rng.integers(0, len(x), size=(min(chunk, resamples - start), len(x)))
        samples = x[idx]
        parts.append(samples.mean(axis=1) if statistic == "mean"
                     else np.median(samples, axis=1))
    lo, hi = np.percentile(np.concatenate(parts), [2.5, 97.5])
    return float(lo), float(hi)


def wilcoxon_p(differences: Sequence[float]) -> float | None:
    """Two-sided p-value of the Wilcoxon signed-rank test (normal approximation with
    tie and zero corrections; zeros are dropped, Pratt's ranks are not used)."""
    d = np.asarray([x for x in differences if x != 0.0], dtype=float)
    n = len(d)
    if n < 1:
        return None
    ranks = _average_ranks(np.abs(d))
    w_plus = float(ranks[d > 0].sum())
    mean = n * (n + 1) / 4
    _, counts = np.unique(np.abs(d), return_counts=True)
    var = n * (n + 1) * (2 * n + 1) / 24 - float((counts ** 3 - counts).sum()) / 48
    if var <= 0:
        return 1.0
    z = (w_plus - mean - math.copysign(0.5, w_plus - mean)) / math.sqrt(var)
    if w_plus == mean:
        z = 0.0
    return float(min(1.0, 2 * (1 - normal_cdf(abs(z)))))


def _average_ranks(x: np.ndarray) -> np.ndarray:
    order = np.argsort(x, kind="stable")
    ranks = np.empty(len(x))
    sx = x[order]
    i = 0
    while i < len(x):
        j = i
        while j + 1 < len(x) and sx[j + 1] == sx[i]:
            j += 1
        ranks[order[i:j + 1]] = (i + j) / 2 + 1
        i = j + 1
    return ranks


# --------------------------------------------------------------- Bradley–Terry
def bradley_terry(n_players: int, i: np.ndarray, j: np.ndarray, score: np.ndarray,
                  *, prior: float = 1.0, iterations: int = 100) -> np.ndarray:
    """Bradley–Terry strengths (natural-log scale, mean 0) by Newton's method.

    Game k is player ``i[k]`` against ``j[k]``, ``score[k]`` in [0, 1] being what
    ``i[k]`` scored (1 win, ½ draw, 0 loss: draws count as half points). The log
    likelihood Σ s log σ(r_i − r_j) + (1 − s) log σ(r_j − r_i) gets ``prior``
    virtual draws of each player against a player rated 0, so that a player
    who won (or lost) everything still has a finite rating.
    """
    r = np.zeros(n_players)
    for _ in range(iterations):
        p = 1.0 / (1.0 + np.exp(-(r[i] - r[j])))
        resid = score - p
        grad: np.ndarray = (np.bincount(i, resid, n_players)
                            - np.bincount(j, resid, n_players)).astype(float)
        w = p * (1 - p)
        hess = np.zeros((n_players, n_players))
        np.add.at(hess, (i, i), w)
        np.add.at(hess, (j, j), w)
        np.add.at(hess, (i, j), -w)
        np.add.at(hess, (j, i), -w)
        q = 1.0 / (1.0 + np.exp(-r))  # the virtual draws against 0
        grad += prior * (0.5 - q)
        hess[np.diag_indices(n_players)] += prior * q * (1 - q)
        step = np.linalg.solve(hess, grad)
        r = r + step
        if float(np.max(np.abs(step))) < 1e-10:
            break
    strengths: np.ndarray = r - r.mean()
    return strengths


@dataclass(frozen=True)
class Ratings:
    """Elo-scale ratings (mean 0) with percentile bootstrap 95 % intervals."""

    elo: np.ndarray
    low: np.ndarray
    high: np.ndarray


def rate_pairs(n_players: int, pairs: Sequence[Sequence[tuple[int, int, float]]],
               rng: np.random.Generator, resamples: int = 1000) -> Ratings:
    """Bradley–Terry ratings of games grouped in pairs (each pair a list of games
    (i, j, score of i)), with intervals from resampling whole pairs with replacement
    (the two legs of a pair share a seed: they are not independent)."""
    flat = [g for pair in pairs for g in pair]
    i = np.array([g[0] for g in flat], dtype=int)
    j = np.array([g[1] for g in flat], dtype=int)
    s = np.array([g[2] for g in flat], dtype=float)
    elo = bradley_terry(n_players, i, j, s) * ELO
    starts = np.cumsum([0] + [len(p) for p in pairs])
    sizes = np.diff(starts)
    boots = np.empty((resamples, n_players))
    for b in range(resamples):
        chosen = rng.integers(0, len(pairs), size=len(pairs))
        idx = np.concatenate([np.arange(starts[c], starts[c] + sizes[c]) for c in chosen])
        boots[b] = bradley_terry(n_players, i[idx], j[idx], s[idx]) * ELO
    low, high = np.percentile(boots, [2.5, 97.5], axis=0)
    return Ratings(elo, low, high)


# -------------------------------------------------------------- head to head
PENTANOMIAL = ("LL", "LD", "DD/WL", "WD", "WW")


def pentanomial(pair_points: Sequence[float]) -> list[int]:
    """Counts of pairs scoring 0, ½, 1, 1½, 2 points (LL, LD, DD or WL, WD, WW)."""
    counts = [0] * 5
    for points in pair_points:
        counts[round(points * 2)] += 1
    return counts


def likelihood_of_superiority(wins: int, losses: int) -> float | None:
    """LOS = Φ((W − L) / √(W + L)): the chance the first is the stronger (draws ignored)."""
    if wins + losses == 0:
        return None
    return normal_cdf((wins - losses) / math.sqrt(wins + losses))


# ----------------------------------------------------------------------- SPRT
def elo_to_score(elo: float) -> float:
    """Expected score of a player ``elo`` points above its opponent."""
    return 1.0 / (1.0 + 10 ** (-elo / 400.0))


# Pairs before the SPRT may decide: the per-pair variance is estimated from the
# data, and from a handful of pairs it can be tiny, which made the test decide
# early and wrongly (measured on synthetic results: 20 % wrong verdicts deciding
# from 2 pairs on, 6 % from 10, with α = β = 0.05 and 40 Elo between hypotheses).
SPRT_MIN_PAIRS = 10


@dataclass(frozen=True)
class SprtState:
    """The test's state after some game pairs."""

    llr: float  # log-likelihood ratio of H1 (elo1) against H0 (elo0)
    lower: float  # accept H0 at or below this
    upper: float  # accept H1 at or above this
    pairs: int

    @property
    def decision(self) -> str | None:
        """``"H1"``, ``"H0"`` or None (keep playing; always before SPRT_MIN_PAIRS)."""
        if self.pairs < SPRT_MIN_PAIRS:
            return None
        if self.llr >= self.upper:
            return "H1"
        if self.llr <= self.lower:
            return "H0"
        return None


def sprt(pair_points: Sequence[float], elo0: float, elo1: float, *, alpha: float = 0.05,
         beta: float = 0.05) -> SprtState:
    """Generalised SPRT on game pairs (pentanomial model, normal approximation of the
    per-pair score as in Fishtest): H0 Elo = ``elo0`` against H1 Elo = ``elo1``."""
    lower = math.log(beta / (1 - alpha))
    upper = math.log((1 - beta) / alpha)
    n = len(pair_points)
    if n < 2:
        return SprtState(0.0, lower, upper, n)
    x = np.asarray(pair_points, dtype=float) / 2.0  # per-pair score in [0, 1]
    mean = float(x.mean())
    var = float(x.var())
    if var <= 0:
        var = 1e-3  # all pairs alike: a floor that still lets the test decide
    s0, s1 = elo_to_score(elo0), elo_to_score(elo1)
    llr = n * (s1 - s0) * (2 * mean - s0 - s1) / (2 * var)
    return SprtState(llr, lower, upper, n)

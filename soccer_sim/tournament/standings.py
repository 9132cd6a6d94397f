"""Standings from result records: drill metrics per entrant, match ratings, head to head.

Records are sorted by game id first and every bootstrap is seeded from the
spec digest, so the same set of results gives the same standings, whatever
the order they were played or written in.
"""

from __future__ import annotations

import statistics
from collections import defaultdict
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import stats
from .spec import Tournament


@dataclass
class DrillRow:
    """One entrant's drill results."""

    entrant: str
    games: int = 0
    successes: int = 0
    forfeits: int = 0
    times: list[float] = field(default_factory=list)  # s, intercept times of successes
    rate_ci: tuple[float, float] = (0.0, 1.0)
    mean: float | None = None  # s
    mean_ci: tuple[float, float] | None = None
    median: float | None = None  # s
    median_ci: tuple[float, float] | None = None
    paired_n: int = 0  # seeds both this entrant and the best ran
    # s, mean of (this − best) time on those seeds, a failure counted as the time limit
    diff: float | None = None
    diff_ci: tuple[float, float] | None = None
    wilcoxon: float | None = None  # p of the Wilcoxon signed-rank test of those differences
    wilcoxon_holm: float | None = None  # Holm-adjusted across the table's comparisons
    forfeit_reasons: list[str] = field(default_factory=list)

    @property
    def rate(self) -> float:
        return self.successes / self.games if self.games else 0.0


@dataclass
class MatchRow:
    """One entrant's match results."""

    entrant: str
    games: int = 0
    wins: int = 0
    draws: int = 0
    losses: int = 0
    forfeits: int = 0  # games it lost by forfeit
    goals_for: int = 0
    goals_against: int = 0
    elo: float = 0.0
    elo_ci: tuple[float, float] = (0.0, 0.0)
    # over the games whose record has the match analysis's play numbers (the "play" key)
    analysed: int = 0
    possession: float = 0.0  # sum of its possession shares (last touch)
    shots: int = 0
    on_target: int = 0
    fouls: int = 0

    @property
    def points(self) -> float:
        return self.wins + 0.5 * self.draws

    def per_game(self, total: float) -> float | None:
        """``total`` over the analysed games, per game (None when none was)."""
        return total / self.analysed if self.analysed else None


@dataclass
class HeadToHead:
    """Entrant ``a`` against ``b``: pentanomial counts over game pairs, the Elo
    difference and LOS they give (``stats.pair_summary``)."""

    a: str
    b: str
    pairs: int = 0
    pentanomial: list[int] = field(default_factory=lambda: [0] * 5)
    wins: int = 0
    draws: int = 0
    losses: int = 0
    score: float | None = None  # a's mean pair score (points / 2)
    elo: float | None = None  # a's logistic Elo over b from the pairs
    elo_ci: tuple[float, float] | None = None
    los: float | None = None


@dataclass
class Standings:
    """Everything the report shows."""

    tournament: Tournament
    games: int  # records used
    drills: list[DrillRow]
    best_drill: str | None
    matches: list[MatchRow]
    head_to_head: list[HeadToHead]
    void: int  # match games both sides forfeited (worker died)
    forfeits: list[tuple[str, str, str]]  # (game, entrant or "both", reason)
    sprt: str | None = None  # the SPRT's verdict, if one was run
    # pairs with a void game: both legs left out of every match table and statistic
    void_pairs: int = 0


def _seed(tournament: Tournament, purpose: int) -> np.random.Generator:
    return np.random.default_rng([int(tournament.digest[:16], 16), purpose])


def game_points(record: dict[str, Any]) -> float | None:
    """What blue scored in a match record (1, ½, 0), or None if void."""
    forfeit = record.get("forfeit")
    if forfeit:
        team = forfeit["team"]
        return None if team == "both" else (0.0 if team == "blue" else 1.0)
    b, y = record["score"]
    return 1.0 if b > y else (0.0 if b < y else 0.5)


def pair_key(record: dict[str, Any]) -> str:
    """The game pair of a match record (both legs share it): ``m{e}.{a}~{b}.{p}``."""
    key: str = record["game"].rsplit(".", 1)[0]
    return key


def time_limit(tournament: Tournament, event: int) -> float:
    """s, the time limit of drill event ``event`` (what a failure counts as)."""
    spec = tournament.spec.events.drills[event]
    if spec.drill is not None:
        return float(tournament.drills[spec.drill].spec.duration)
    assert spec.family is not None
    return float(spec.family.duration)


def compute(tournament: Tournament, records: Iterable[dict[str, Any]],
            sprt: str | None = None) -> Standings:
    """The standings of ``records`` (any order)."""
    ordered = sorted(records, key=lambda r: r["game"])
    names = tournament.entrant_names
    resamples = tournament.spec.bootstrap
    forfeits: list[tuple[str, str, str]] = []
    # ---- drills
    rows = {n: DrillRow(n) for n in names}
    # per seed (event, round): entrant -> its time, a failure counted as the time limit
    by_seed: dict[tuple[int, int], dict[str, float]] = defaultdict(dict)
    for r in (r for r in ordered if r["kind"] == "drill"):
        row = rows[r["entrant"]]
        row.games += 1
        if r["forfeit"]:
            row.forfeits += 1
            forfeits.append((r["game"], r["entrant"], r["forfeit"]))
        if r["success"]:
            row.successes += 1
            row.times.append(r["intercept_time"])
        by_seed[(r["event"], r["round"])][r["entrant"]] = (
            r["intercept_time"] if r["success"] else time_limit(tournament, r["event"]))
    drill_rows = [rows[n] for n in names if rows[n].games]
    best = None
    if drill_rows:
        for k, row in enumerate(drill_rows):
            row.rate_ci = stats.wilson(row.successes, row.games)
            if row.times:
                row.mean = float(np.mean(row.times))
                row.median = float(statistics.median(row.times))
                row.mean_ci = stats.bootstrap_mean_ci(row.times, _seed(tournament, 10 + k),
                                                      resamples)
                row.median_ci = stats.median_ci(row.times)
        best_row = min(drill_rows, key=lambda r: (-r.rate, r.mean if r.mean is not None
                                                  else float("inf"), names.index(r.entrant)))
        best = best_row.entrant
        for k, row in enumerate(drill_rows):
            if row.entrant == best:
                continue
            diffs = [t[row.entrant] - t[best] for _, t in sorted(by_seed.items())
                     if row.entrant in t and best in t]
            row.paired_n = len(diffs)
            if diffs:
                row.diff = float(np.mean(diffs))
                row.diff_ci = stats.bootstrap_mean_ci(diffs, _seed(tournament, 2000 + k),
                                                      resamples)
                row.wilcoxon = stats.wilcoxon_p(diffs)
        for row, adjusted in zip(drill_rows, stats.holm([r.wilcoxon for r in drill_rows]),
                                 strict=True):
            row.wilcoxon_holm = adjusted
    # ---- matches
    match_records = [r for r in ordered if r["kind"] == "match"]
    mrows = {n: MatchRow(n) for n in names}
    index = {n: k for k, n in enumerate(names)}
    void = 0
    voided: set[str] = set()  # pairs with a void leg
    for r in match_records:
        if r["forfeit"]:
            f = r["forfeit"]
            forfeits.append((r["game"], f["entrant"] or "both", f["reason"]))
        if game_points(r) is None:
            void += 1
            voided.add(pair_key(r))
    pairs: dict[str, list[tuple[int, int, float]]] = defaultdict(list)
    pair_points: dict[tuple[str, str], dict[str, float]] = defaultdict(dict)
    for r in match_records:
        key = pair_key(r)
        if key in voided:  # the whole pair is left out: one leg alone keeps its side bias
            continue
        points = game_points(r)
        assert points is not None
        blue, yellow = r["blue"], r["yellow"]
        b_goals, y_goals = r["score"]
        for me, pts, gf, ga in ((blue, points, b_goals, y_goals),
                                (yellow, 1 - points, y_goals, b_goals)):
            mrow = mrows[me]
            mrow.games += 1
            mrow.wins += pts == 1.0
            mrow.draws += pts == 0.5
            mrow.losses += pts == 0.0
            mrow.goals_for += gf
            mrow.goals_against += ga
        for me, team in ((blue, "blue"), (yellow, "yellow")):
            play = r.get("play")
            if play is None:
                continue
            mrow = mrows[me]
            mrow.analysed += 1
            mrow.possession += play[team]["possession"]
            mrow.shots += play[team]["shots"]
            mrow.on_target += play[team]["on_target"]
            mrow.fouls += play[team]["fouls"]
        if r["forfeit"]:
            mrows[r["forfeit"]["entrant"]].forfeits += 1
        pairs[key].append((index[blue], index[yellow], points))
        a, b = key.split(".", 1)[1].rsplit(".", 1)[0].split("~")
        a_points = points if blue == a else 1 - points
        pair_points[(a, b)][f"{key}|{r['leg']}"] = a_points
    match_rows = [mrows[n] for n in names if mrows[n].games]
    h2h: list[HeadToHead] = []
    if match_rows:
        ratings = stats.rate_pairs(len(names), [pairs[k] for k in sorted(pairs)],
                                   _seed(tournament, 1), resamples)
        for mrow in match_rows:
            k = index[mrow.entrant]
            mrow.elo = float(ratings.elo[k])
            mrow.elo_ci = (float(ratings.low[k]), float(ratings.high[k]))
        for (a, b), legs in sorted(pair_points.items(), key=lambda kv: (index[kv[0][0]],
                                                                        index[kv[0][1]])):
            h = HeadToHead(a, b)
            per_pair: dict[str, list[float]] = defaultdict(list)
            for leg_key, pts in sorted(legs.items()):
                per_pair[leg_key.split("|")[0]].append(pts)
                h.wins += pts == 1.0
                h.draws += pts == 0.5
                h.losses += pts == 0.0
            complete = [sum(v) for v in per_pair.values() if len(v) == 2]
            h.pairs = len(complete)
            h.pentanomial = stats.pentanomial(complete)
            summary = stats.pair_summary(h.pentanomial)
            h.score, h.elo, h.elo_ci, h.los = (summary.score, summary.elo, summary.elo_ci,
                                               summary.los)
            h2h.append(h)
        match_rows.sort(key=lambda r: (-r.elo, index[r.entrant]))
    drill_rows.sort(key=lambda r: (-r.rate, r.mean if r.mean is not None else float("inf"),
                                   index[r.entrant]))
    return Standings(tournament, len(ordered), drill_rows, best, match_rows, h2h, void,
                     forfeits, sprt, len(voided))


def leader(drill_tally: dict[str, list[int]], match_tally: dict[str, list[float]]) -> str:
    """The current leader for the progress bar: most points per match game, else the
    best drill success rate."""
    if any(g for _, g in match_tally.values()):
        name = max(match_tally, key=lambda n: (match_tally[n][0] / max(match_tally[n][1], 1)))
        return name
    if drill_tally:
        return max(drill_tally, key=lambda n: drill_tally[n][0] / max(drill_tally[n][1], 1))
    return "-"

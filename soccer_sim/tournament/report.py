"""Standings as a terminal table, ``standings.md``, ``standings.csv`` and ``standings.png``.

The Markdown and CSV hold only numbers fixed by the results (rounded the same
way every time), no times or dates: they are byte-identical for the same
results whatever the worker count, the executor or the interruptions.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import one_line
from ..files import write_file
from .spec import MAX_ANALYSED
from .standings import MatchRow, Standings
from .stats import PENTANOMIAL
from .store import STANDINGS


def _name(s: Standings) -> str:
    """The tournament's name for a title: the spec's text, which may hold control
    characters (escaped: a terminal escape prints as text) or be 5,000 characters."""
    return one_line(s.tournament.name, 120)


def _r(value: float, digits: int) -> float:
    return round(value, digits) + 0.0  # no "-0.000"


def _f(value: float | None, digits: int = 3) -> str:
    return "-" if value is None else f"{_r(value, digits):.{digits}f}"


def _ci(ci: tuple[float, float] | None, digits: int = 3) -> str:
    if ci is None:
        return "-"
    return f"[{_r(ci[0], digits):.{digits}f}, {_r(ci[1], digits):.{digits}f}]"


def _percent(share: float | None) -> str:
    return "-" if share is None else f"{_r(100 * share, 1):.1f} %"


def _p(value: float | None) -> str:
    return "-" if value is None else f"{value:.3g}"


DRILL_NOTE = ("Δ time and Wilcoxon against the best entrant (the highest success rate, then "
              "the lowest mean time: chosen from these results) use every seed both ran, a "
              "failure counted as the drill's time limit; the Wilcoxon p-values are "
              "Holm-adjusted across this table's comparisons.")
H2H_NOTE = ("Elo and LOS of the first entrant from the pair scores' mean and variance (pairs "
            "are the independent units); '-' where every pair scored alike (no variance).")

PLAY_NOTE = ("From each game's match analysis, the rules of soccer-sim analyze "
             "(docs/analysis.md): possession by last touch, a team's share of the time "
             "either team had the ball; a shot is a release toward the other goal fast "
             "enough to reach its line, on target when its line crosses inside the mouth; "
             "fouls are the referee's calls against the team. Games longer than "
             f"{MAX_ANALYSED:g} s of match time, and events with analysis: false, "
             "are not analysed.")


def tables(s: Standings) -> list[tuple[str, list[str], list[list[str]], str]]:
    """(title, header, rows, note) of each table of the standings."""
    out = []
    if s.drills:
        header = ["entrant", "runs", "caught", "success (95% CI)", "mean time s (95% CI)",
                  "median time s (95% CI)", f"vs {s.best_drill}: Δ time s (95% CI)",
                  "paired n", "Wilcoxon p (Holm)", "forfeits"]
        rows = []
        for r in s.drills:
            best = r.entrant == s.best_drill
            rows.append([r.entrant, str(r.games), str(r.successes),
                         f"{r.rate:.3f} {_ci(r.rate_ci)}",
                         f"{_f(r.mean)} {_ci(r.mean_ci)}",
                         f"{_f(r.median)} {_ci(r.median_ci)}",
                         "best" if best else f"{_f(r.diff)} {_ci(r.diff_ci)}",
                         "-" if best else str(r.paired_n),
                         "-" if best else _p(r.wilcoxon_holm), str(r.forfeits)])
        out.append(("Drills", header, rows, DRILL_NOTE))
    if s.matches:
        header = ["entrant", "Elo (95% CI)", "games", "W", "D", "L", "GF", "GA", "points",
                  "forfeits"]
        rows = [[r.entrant, f"{_r(r.elo, 1):+.1f} {_ci(r.elo_ci, 1)}", str(r.games), str(r.wins),
                 str(r.draws), str(r.losses), str(r.goals_for), str(r.goals_against),
                 f"{r.points:g}", str(r.forfeits)] for r in s.matches]
        out.append(("Matches (Bradley–Terry, Elo scale, mean 0)", header, rows, ""))
        header = ["pairing", "pairs", *PENTANOMIAL, "W-D-L", "Elo (95% CI)", "LOS"]
        rows = [[f"{h.a} v {h.b}", str(h.pairs), *map(str, h.pentanomial),
                 f"{h.wins}-{h.draws}-{h.losses}",
                 "-" if h.elo is None else f"{_r(h.elo, 1):+.1f} {_ci(h.elo_ci, 1)}",
                 _f(h.los)] for h in s.head_to_head]
        out.append(("Head to head (game pairs, same seed, sides swapped)", header, rows,
                    H2H_NOTE))
        played = [r for r in s.matches if r.analysed]
        if played:
            header = ["entrant", "games analysed", "possession", "shots / game",
                      "on target / game", "fouls / game"]
            rows = [[r.entrant, str(r.analysed), _percent(r.per_game(r.possession)),
                     _f(r.per_game(r.shots), 2), _f(r.per_game(r.on_target), 2),
                     _f(r.per_game(r.fouls), 2)] for r in played]
            out.append(("Play (the match analysis, mean per game)", header, rows, PLAY_NOTE))
    return out


def _void_line(s: Standings) -> str:
    return (f"{s.void} match games void (both sides forfeited): their {s.void_pairs} game "
            "pairs are left out of every match table and statistic")


def terminal(s: Standings) -> str:
    """Aligned plain-text tables."""
    parts = [f"{_name(s)}: {s.games} games (spec {s.tournament.digest[:12]})"]
    if s.sprt:
        parts.append(s.sprt)
    for title, header, rows, note in tables(s):
        widths = [max(len(x) for x in col) for col in zip(header, *rows, strict=True)]
        lines = [title, "  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)),
                 "  ".join("-" * w for w in widths)]
        lines += ["  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True))
                  for row in rows]
        if note:
            lines.append(note)
        parts.append("\n".join(lines))
    if s.void:
        parts.append(_void_line(s))
    if s.forfeits:
        parts.append(f"{len(s.forfeits)} forfeits; the first: {s.forfeits[0][0]} "
                     f"({s.forfeits[0][1]}): {s.forfeits[0][2]}")
    return "\n\n".join(parts)


def markdown(s: Standings) -> str:
    """``standings.md``."""
    t = s.tournament
    parts = [f"# {_name(s)}: standings", "",
             f"{s.games} games; spec digest `{t.digest[:12]}`; 95 % intervals "
             f"({t.spec.bootstrap} bootstrap resamples seeded from the digest: expanded BCa "
             "for mean times, game pairs resampled for Bradley–Terry; Wilson for success "
             "rates; order statistics for medians; the pairs' variance head to head)."]
    if s.sprt:
        parts += ["", s.sprt]
    for title, header, rows, note in tables(s):
        parts += ["", f"## {title}", "", "| " + " | ".join(header) + " |",
                  "|" + "|".join("---" for _ in header) + "|"]
        parts += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
        if note:
            parts += ["", note]
    if s.void:
        parts += ["", _void_line(s) + "."]
    if s.forfeits:
        parts += ["", "## Forfeits", "", "| game | entrant | reason |", "|---|---|---|"]
        parts += [f"| {g} | {e} | {reason.replace('|', '/')} |" for g, e, reason in s.forfeits]
    return "\n".join(parts) + "\n"


CSV_COLUMNS = ["section", "entrant", "opponent", "games", "successes", "success_rate",
               "success_low", "success_high", "mean_time", "mean_low", "mean_high",
               "median_time", "median_low", "median_high", "diff_vs_best", "diff_low",
               "diff_high", "paired_n", "wilcoxon_p", "wins", "draws", "losses", "forfeits",
               "goals_for", "goals_against", "elo", "elo_low", "elo_high", "LL", "LD",
               "DD_WL", "WD", "WW", "los", "wilcoxon_p_holm", "pair_score", "analysed",
               "possession", "shots_per_game", "on_target_per_game", "fouls_per_game"]


def _num(value: float | None, digits: int = 6) -> str:
    return "" if value is None else f"{_r(value, digits):.{digits}f}"


def csv_text(s: Standings) -> str:
    """``standings.csv``: one row per entrant and section, one per head-to-head."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, CSV_COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in s.drills:
        w.writerow({
            "section": "drills", "entrant": r.entrant, "games": r.games,
            "successes": r.successes, "success_rate": _num(r.rate),
            "success_low": _num(r.rate_ci[0]), "success_high": _num(r.rate_ci[1]),
            "mean_time": _num(r.mean), "mean_low": _num(r.mean_ci and r.mean_ci[0]),
            "mean_high": _num(r.mean_ci and r.mean_ci[1]), "median_time": _num(r.median),
            "median_low": _num(r.median_ci and r.median_ci[0]),
            "median_high": _num(r.median_ci and r.median_ci[1]),
            "diff_vs_best": _num(r.diff), "diff_low": _num(r.diff_ci and r.diff_ci[0]),
            "diff_high": _num(r.diff_ci and r.diff_ci[1]), "paired_n": r.paired_n,
            "wilcoxon_p": _num(r.wilcoxon), "wilcoxon_p_holm": _num(r.wilcoxon_holm),
            "forfeits": r.forfeits})
    for m in s.matches:
        w.writerow({
            "section": "matches", "entrant": m.entrant, "games": m.games, "wins": m.wins,
            "draws": m.draws, "losses": m.losses, "forfeits": m.forfeits,
            "goals_for": m.goals_for, "goals_against": m.goals_against,
            "elo": _num(m.elo, 3), "elo_low": _num(m.elo_ci[0], 3),
            "elo_high": _num(m.elo_ci[1], 3), "analysed": m.analysed,
            "possession": _num(m.per_game(m.possession)),
            "shots_per_game": _num(m.per_game(m.shots)),
            "on_target_per_game": _num(m.per_game(m.on_target)),
            "fouls_per_game": _num(m.per_game(m.fouls))})
    for h in s.head_to_head:
        w.writerow({"section": "head_to_head", "entrant": h.a, "opponent": h.b,
                    "games": h.wins + h.draws + h.losses, "wins": h.wins, "draws": h.draws,
                    "losses": h.losses, **dict(zip(["LL", "LD", "DD_WL", "WD", "WW"],
                                                   h.pentanomial, strict=True)),
                    "elo": _num(h.elo, 3), "elo_low": _num(h.elo_ci and h.elo_ci[0], 3),
                    "elo_high": _num(h.elo_ci and h.elo_ci[1], 3), "los": _num(h.los),
                    "pair_score": _num(h.score)})
    return buf.getvalue()


def _err(centre: list[float], lows: list[float], highs: list[float]) -> list[list[float]]:
    """Error-bar lengths below and above (never negative from rounding)."""
    return [[max(0.0, c - lo) for c, lo in zip(centre, lows, strict=True)],
            [max(0.0, hi - c) for c, hi in zip(centre, highs, strict=True)]]


def plot(s: Standings, path: Path) -> None:
    """``standings.png``: Elo with intervals, drill success rates and intercept times."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = (1 if s.matches else 0) + (2 if s.drills else 0)
    played = [r for r in s.matches if r.analysed][::-1]
    # the play panels beside the ratings, or in a row of their own under the drills'
    one_row = not played or panels + 2 <= 3
    cols = panels + 2 if played and one_row else max(panels, 1)
    n_rows = 1 if one_row else 2
    fig, axes = plt.subplots(n_rows, cols, figsize=(4.8 * cols, 3.8 * n_rows), squeeze=False)
    play_axes = list(axes[0][panels:]) if one_row else list(axes[1])
    ax_iter = iter(axes[0])
    if s.matches:
        ax = next(ax_iter)
        rows = s.matches[::-1]
        y = range(len(rows))
        elo = [r.elo for r in rows]
        ax.errorbar(elo, y, xerr=_err(elo, [r.elo_ci[0] for r in rows],
                                      [r.elo_ci[1] for r in rows]),
                    fmt="o", color="tab:blue", capsize=4)
        ax.set_yticks(list(y), [r.entrant for r in rows])
        ax.axvline(0, color="0.7", lw=0.8)
        ax.set_xlabel("Elo (Bradley–Terry, mean 0), 95 % CI")
        if played and one_row:  # rows level with the play panels' bars
            ax.set_ylim(-0.5, len(rows) - 0.5)
        ax.set_title("Matches")
    if s.drills:
        drows = s.drills[::-1]
        y = range(len(drows))
        ax = next(ax_iter)
        rate = [r.rate for r in drows]
        ax.errorbar(rate, y, xerr=_err(rate, [r.rate_ci[0] for r in drows],
                                       [r.rate_ci[1] for r in drows]),
                    fmt="o", color="tab:green", capsize=4)
        ax.set_yticks(list(y), [r.entrant for r in drows])
        ax.set_xlim(-0.02, 1.02)
        ax.set_ylim(-1.2, len(drows) - 0.5)  # rows level with the intercept-time panel's
        ax.set_xlabel("drill success rate, Wilson 95 % CI")
        ax.set_title("Drills: success")
        ax = next(ax_iter)
        timed = [(k, r) for k, r in enumerate(drows) if r.mean is not None]
        if timed:
            mean = [float(r.mean) for _, r in timed if r.mean is not None]
            cis = [r.mean_ci or (m, m) for (_, r), m in zip(timed, mean, strict=True)]
            ax.errorbar(mean, [k for k, _ in timed],
                        xerr=_err(mean, [c[0] for c in cis], [c[1] for c in cis]),
                        fmt="s", color="tab:orange", capsize=4, label="mean")
            ax.plot([r.median for _, r in timed], [k for k, _ in timed], "x", color="k",
                    label="median")
            # in a band of its own below the last row ("best" covered a marker)
            ax.set_ylim(-1.2, len(drows) - 0.5)
            ax.legend(loc="lower center", fontsize=8, ncol=2)
        ax.set_yticks(list(y), [r.entrant for r in drows])
        ax.set_xlabel("intercept time s (successes), mean with BCa 95 % CI")
        ax.set_title("Drills: intercept time")
    if played:
        _plot_play(play_axes, played)
    fig.suptitle(f"{_name(s)}: {s.games} games")
    fig.tight_layout()
    write_file(path, lambda fh: fig.savefig(fh, format="png", dpi=110))
    plt.close(fig)


def _plot_play(axes: list[Any], rows: list[MatchRow]) -> None:
    """The play table as two panels: possession, and shots, on target and fouls a game."""
    for ax in axes[2:]:
        ax.set_visible(False)
    names = [r.entrant for r in rows]
    y = np.arange(len(rows))
    ax = axes[0]
    share = [100 * (r.per_game(r.possession) or 0.0) for r in rows]
    ax.barh(y, share, color="tab:purple")
    ax.axvline(50, color="0.5", lw=0.8, ls="--")
    ax.set_xlim(0, 100)
    ax.set_yticks(y, names)
    ax.set_xlabel("possession, % of the possessed time (mean per game)")
    ax.set_title("Play: possession")
    ax = axes[1]
    h = 0.27
    top = 0.0
    for k, (label, key, colour) in enumerate((("shots", "shots", "tab:blue"),
                                              ("on target", "on_target", "tab:green"),
                                              ("fouls", "fouls", "tab:red"))):
        values = [r.per_game(getattr(r, key)) or 0.0 for r in rows]
        ax.barh(y + (1 - k) * h, values, height=h, color=colour, label=label)
        top = max(top, *values)
    # counts: the axis starts at 0 (with none at all matplotlib centred it on 0)
    ax.set_xlim(0, 1.1 * top if top > 0 else 1)
    ax.set_yticks(y, names)
    ax.set_xlabel("per game (mean)")
    ax.set_title("Play: shots, on target, fouls")
    ax.legend(loc="lower right", fontsize=8)
    for panel in axes[:2]:
        panel.set_ylim(-0.5, len(rows) - 0.5)


def write_all(s: Standings, directory: Path) -> list[Path]:
    """Write standings.md, standings.csv and standings.png into ``directory``."""
    md, table, png = (directory / name for name in STANDINGS)
    # each renamed into place when whole: a full disk leaves the previous standings
    write_file(md, lambda fh: fh.write(markdown(s).encode("utf-8")))
    write_file(table, lambda fh: fh.write(csv_text(s).encode("utf-8")))
    plot(s, png)
    return [md, table, png]

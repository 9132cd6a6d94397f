"""A tournament's ``index.html``: the standings, and for match events with
``record: true`` each game's recording and report page, with the entrants'
possession, shots and fouls over those games.

The games are played in worker processes that keep only their results; a game to
record is played again here, from its spec and seed (a match is the same bit for bit
in any process), with a recorder and the analysis attached. Its score and end must
come out as the tournament's record says, or no page is written for it.
"""

from __future__ import annotations

import base64
import html
import json
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..files import write_file

GAMES = "games"  # the folder in --out for the recorded games
INDEX = "index.html"


@dataclass
class _Tally:
    """One entrant's numbers over the recorded games."""

    games: int = 0
    possession: float = 0.0  # sum of its shares
    shots: int = 0
    on_target: int = 0
    goals: int = 0
    fouls: int = 0
    touches: int = 0
    distance: float = 0.0
    fouls_by_kind: dict[str, int] = field(default_factory=dict)


def _record_game(tournament: Any, game: Any, result: dict[str, Any], folder: Path,
                 progress: Any) -> tuple[Any, Path] | str:
    """Play a game again with a recorder and the analysis; (analysis, page) or why not."""
    from ..analysis import TraceCollector, analyze
    from ..analysis.html import write_html
    from ..replay.recording import Recorder
    from ..tournament.play import game_match, match_spec

    mspec = match_spec(tournament, game)
    blue, yellow = game.entrants
    saved, page = folder / f"{game.id}.npz", folder / f"{game.id}.html"
    if saved.is_file() and page.is_file():  # written by an earlier run: reused if its own
        from ..analysis import Trace
        from ..replay.recording import load

        try:
            rec = load(saved)
        except Exception:  # any file that does not load is made again
            rec = None
        if rec is not None and rec.spec == mspec and rec.digest_ok \
                and [rec.meta["score"]["blue"], rec.meta["score"]["yellow"]] == result["score"]:
            return analyze(Trace.from_recording(rec)), page
    # as the tournament plays it: an isolated entrant plays from its own process again
    with game_match(tournament, game) as match:
        recorder = Recorder(match)
        collector = TraceCollector(match)
        errors = [e for e in match.events if e.kind == "controller_error"]
        while not match.finished and not errors:
            errors = [e for e in match.step() if e.kind == "controller_error"]
    score = [match.score["blue"], match.score["yellow"]]
    if score != result.get("score") or bool(errors) != bool(result.get("forfeit")):
        return (f"played again, {game.id} ended {score[0]}-{score[1]}, not as recorded "
                f"({result.get('score')}): a controller that depends on timing")
    recorder.save(saved)
    trace = collector.trace()
    analysis = analyze(trace)
    write_html(analysis, trace, page,
               title=f"{game.id}: {blue} {score[0]} - {score[1]} {yellow}")
    progress(game.id)
    return analysis, page


def write_index(tournament: Any, standings: Any, out: Path,
                records: Iterable[dict[str, Any]], quiet: bool = False) -> list[Path]:
    """Write ``index.html`` (and the recorded games' files); the paths written."""
    from ..tournament.report import tables
    from ..tournament.schedule import games
    from .analyze import Progress

    results = {r["game"]: r for r in records}
    to_record = [g for g in games(tournament) if g.kind == "match"
                 and tournament.spec.events.matches[g.event].record and g.id in results]
    written: list[Path] = []
    tallies: dict[str, _Tally] = {}
    links: list[str] = []
    notes: list[str] = []
    if to_record:
        folder = out / GAMES
        folder.mkdir(exist_ok=True)
        progress = Progress(f"recording {len(to_record)} games", quiet)
        for game in to_record:
            got = _record_game(tournament, game, results[game.id], folder, progress)
            if isinstance(got, str):
                notes.append(got)
                continue
            analysis, page = got
            written.append(page)
            blue, yellow = game.entrants
            r = results[game.id]
            links.append(f"<li><a href='{GAMES}/{html.escape(page.name)}'>"
                         f"{html.escape(game.id)}</a>: {html.escape(blue)} {r['score'][0]} - "
                         f"{r['score'][1]} {html.escape(yellow)}</li>")
            for team, name in (("blue", blue), ("yellow", yellow)):
                t = tallies.setdefault(name, _Tally())
                s = analysis.teams[team]
                t.games += 1
                t.possession += s.possession
                t.shots += s.shots
                t.on_target += s.on_target
                t.goals += s.goals
                t.fouls += s.fouls
                t.touches += s.touches
                t.distance += s.distance
                for kind, count in analysis.fouls[team].items():
                    t.fouls_by_kind[kind] = t.fouls_by_kind.get(kind, 0) + count
    parts = [f"<h1>{html.escape(tournament.name)}: {standings.games} games</h1>"]
    for title, header, rows, *_ in tables(standings):  # (and a note, in some versions)
        parts.append(f"<h2>{html.escape(title)}</h2>" + _table(header, rows))
    png = out / "standings.png"
    if png.is_file():
        data = base64.b64encode(png.read_bytes()).decode("ascii")
        parts.append(f"<img alt='standings' src='data:image/png;base64,{data}'>")
    if tallies:
        header = ["entrant", "recorded games", "possession (mean)", "shots", "on target",
                  "goals", "fouls", "fouls by kind", "touches", "distance m"]
        rows = [[name, str(t.games), f"{t.possession / t.games:.0%}", str(t.shots),
                 str(t.on_target), str(t.goals), str(t.fouls),
                 ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in t.fouls_by_kind.items())
                 or "-", str(t.touches), f"{t.distance:.1f}"]
                for name, t in sorted(tallies.items())]
        parts.append("<h2>The recorded games (soccer-sim analyze)</h2>" + _table(header, rows))
        parts.append("<ul>" + "".join(links) + "</ul>")
    for note in notes:
        parts.append(f"<p>{html.escape(note)}</p>")
    text = ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<title>{html.escape(tournament.name)}</title><style>"
            "body{font:14px system-ui,sans-serif;margin:16px}table{border-collapse:collapse}"
            "td,th{padding:2px 8px;border-bottom:1px solid #ddd;text-align:right}"
            "img{max-width:100%}</style></head><body>" + "".join(parts) + "</body></html>")
    index = write_file(out / INDEX, lambda fh: fh.write(text.encode("utf-8")))
    if tallies:
        summary = {name: {"games": t.games, "possession": round(t.possession / t.games, 6),
                          "shots": t.shots, "on_target": t.on_target, "goals": t.goals,
                          "fouls": t.fouls, "fouls_by_kind": t.fouls_by_kind}
                   for name, t in sorted(tallies.items())}
        blob = json.dumps(summary, indent=1, sort_keys=True).encode("utf-8")
        written.append(write_file(out / GAMES / "entrants.json", lambda fh: fh.write(blob)))
    return [index, *written]


def _table(header: list[str], rows: list[list[str]]) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>"
                   for row in rows)
    return f"<table><tr>{head}</tr>{body}</table>"

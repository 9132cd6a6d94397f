"""A match game's ``play`` (each team's possession, shots, shots on target, fouls) and the
standings' play table: the numbers are the match analysis's of that very game, summed
per entrant over every analysed game."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from soccer_sim.analysis import Trace, analyze
from soccer_sim.match.game import Match
from soccer_sim.replay.recording import Recorder, load
from soccer_sim.tournament import play as play_module
from soccer_sim.tournament.play import match_spec, play_game
from soccer_sim.tournament.report import csv_text, markdown, tables
from soccer_sim.tournament.schedule import games
from soccer_sim.tournament.spec import Tournament, load_tournament
from soccer_sim.tournament.standings import compute

SPEC = """\
name: play
entrants: {{a: pure_pursuit, b: "pure_pursuit[gain=3]", c: default_ai}}
events:
  matches:
    - {{field: vss, team_size: 2, duration: 6, pairs: 1{extra}}}
"""


def _tournament(tmp_path: Path, extra: str = "") -> Tournament:
    path = tmp_path / f"t{len(extra)}.yaml"
    path.write_text(SPEC.format(extra=extra))
    return load_tournament(path)


@pytest.fixture(scope="module")
def played(tmp_path_factory: pytest.TempPathFactory) -> tuple[Tournament, list[dict[str, Any]]]:
    tournament = _tournament(tmp_path_factory.mktemp("play"))
    return tournament, [play_game(tournament, g) for g in games(tournament)]


def test_a_game_s_play_is_the_analysis_of_its_recording(
        played: tuple[Tournament, list[dict[str, Any]]], tmp_path: Path) -> None:
    tournament, records = played
    field = tournament.fields[tournament.spec.events.matches[0].field]
    by_id = {g.id: g for g in games(tournament)}
    seen: list[Any] = []
    for record in records:
        # played again by another road: recorded to a file, read back, analysed
        match = Match(match_spec(tournament, by_id[record["game"]]), field_spec=field)
        recorder = Recorder(match)
        match.run()
        analysis = analyze(Trace.from_recording(load(recorder.save(tmp_path / "g.npz"))))
        assert [analysis.score["blue"], analysis.score["yellow"]] == record["score"]
        for team in ("blue", "yellow"):
            stats = analysis.teams[team]
            assert record["play"][team] == {"possession": round(stats.possession, 6),
                                            "shots": stats.shots, "on_target": stats.on_target,
                                            "fouls": stats.fouls}, (record["game"], team)
            seen.append(stats)
        shares = [record["play"][t]["possession"] for t in ("blue", "yellow")]
        assert sum(shares) == pytest.approx(1.0, abs=2e-6)
    # (the games tell the numbers apart: shots off target, fouls, uneven possession)
    assert any(s.shots > s.on_target for s in seen)
    assert any(s.fouls for s in seen)
    assert any(abs(s.possession - 0.5) > 0.05 for s in seen)


def test_the_standings_sum_every_game_s_play(
        played: tuple[Tournament, list[dict[str, Any]]]) -> None:
    tournament, records = played
    standings = compute(tournament, records)
    for row in standings.matches:
        mine = [r["play"][team] for r in records for team in ("blue", "yellow")
                if r[team] == row.entrant]
        assert row.analysed == len(mine) == row.games == 4
        assert row.shots == sum(p["shots"] for p in mine)
        assert row.on_target == sum(p["on_target"] for p in mine)
        assert row.fouls == sum(p["fouls"] for p in mine)
        assert row.per_game(row.possession) == pytest.approx(
            sum(p["possession"] for p in mine) / len(mine))
    title, header, rows, _ = tables(standings)[-1]
    assert title.startswith("Play") and header[:3] == ["entrant", "games analysed", "possession"]
    for row, cells in zip(standings.matches, rows, strict=True):
        assert cells[0] == row.entrant
        assert cells[2] == f"{100 * row.possession / row.analysed:.1f} %"
        assert cells[3] == f"{row.shots / row.analysed:.2f}"
    lines = csv_text(standings).splitlines()
    head = lines[0].split(",")
    for line in lines[1:]:
        named = dict(zip(head, line.split(","), strict=True))
        if named["section"] == "matches":
            row = next(r for r in standings.matches if r.entrant == named["entrant"])
            assert float(named["shots_per_game"]) == pytest.approx(row.shots / row.analysed)
            assert int(named["analysed"]) == row.analysed
    assert "## Play" in markdown(standings)


def test_results_without_play_still_count_and_are_left_out_of_the_play_table(
        played: tuple[Tournament, list[dict[str, Any]]]) -> None:
    tournament, records = played
    # results written before games carried their play: the same ratings, fewer analysed
    older = [{k: v for k, v in r.items() if k != "play"} if k % 2 else r
             for k, r in enumerate(records)]
    full, part = compute(tournament, records), compute(tournament, older)
    assert [(r.entrant, r.elo, r.games) for r in full.matches] == \
        [(r.entrant, r.elo, r.games) for r in part.matches]
    assert sum(r.analysed for r in part.matches) == 2 * sum(1 for r in older if "play" in r)
    none = compute(tournament, [{k: v for k, v in r.items() if k != "play"} for r in records])
    assert not any(title.startswith("Play") for title, *_ in tables(none))


def test_analysis_false_and_long_games_carry_no_play(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    on, off = _tournament(tmp_path), _tournament(tmp_path, ", analysis: false")
    assert on.digest == off.digest  # analysing changes no game: the same seeds
    game = next(g for g in games(off) if g.kind == "match")
    plain = play_game(off, game)
    assert "play" not in plain
    analysed = play_game(on, game)
    assert "play" in analysed
    drop = ("play", "wall_time")
    assert {k: v for k, v in analysed.items() if k not in drop} == \
        {k: v for k, v in plain.items() if k not in drop}
    monkeypatch.setattr(play_module, "MAX_ANALYSED", 5.0)  # s: the 6 s game is longer
    assert "play" not in play_game(on, game)
    json.dumps(analysed, allow_nan=False)  # (a record is plain JSON)

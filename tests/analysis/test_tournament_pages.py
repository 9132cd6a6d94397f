"""A tournament's index.html and its recorded games' pages (match events with
``record: true``)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.replay import load, verify
from soccer_sim.tournament import load_tournament

SPEC = """\
entrants:
  chaser: pure_pursuit
  idle: idle
events:
  matches:
    - field: vss
      team_size: 1
      duration: 3.0
      pairs: 1{record}
"""


def _spec(tmp_path: Path, record: bool) -> Path:
    path = tmp_path / ("rec.yaml" if record else "plain.yaml")
    path.write_text(SPEC.format(record="\n      record: true" if record else ""))
    return path


def test_recording_changes_no_seed(tmp_path: Path) -> None:
    # the record flag is left out of the digest, which every game's seed comes from
    assert load_tournament(_spec(tmp_path, True)).digest == \
        load_tournament(_spec(tmp_path, False)).digest


def test_index_links_each_recorded_game_and_sums_the_entrants(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["tournament", str(_spec(tmp_path, True)), "--out", str(out),
                 "--no-progress"]) == 0
    capsys.readouterr()
    results = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    index = (out / "index.html").read_text()
    assert "Matches" in index and "The recorded games" in index
    goals = {"chaser": 0, "idle": 0}
    for r in results:
        page = out / "games" / f"{r['game']}.html"
        assert f"games/{page.name}" in index and page.stat().st_size > 10_000
        rec = load(out / "games" / f"{r['game']}.npz")
        assert [rec.meta["score"]["blue"], rec.meta["score"]["yellow"]] == r["score"]
        assert rec.spec.seed == r["seed"]
        assert verify(rec).ok
        goals[r["blue"]] += r["score"][0]
        goals[r["yellow"]] += r["score"][1]
    entrants = json.loads((out / "games" / "entrants.json").read_text())
    assert {k: v["goals"] for k, v in entrants.items()} == goals
    assert entrants["chaser"]["possession"] + entrants["idle"]["possession"] == \
        pytest.approx(1.0)
    assert entrants["chaser"]["games"] == 2
    # a second run reuses the recordings (nothing is played again)
    before = {p.name: p.stat().st_mtime_ns for p in (out / "games").glob("*.npz")}
    assert main(["tournament", str(_spec(tmp_path, True)), "--out", str(out),
                 "--no-progress"]) == 0
    assert before == {p.name: p.stat().st_mtime_ns for p in (out / "games").glob("*.npz")}


def test_without_record_the_index_has_the_standings_only(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    assert main(["tournament", str(_spec(tmp_path, False)), "--out", str(out),
                 "--no-progress"]) == 0
    assert "index.html" in capsys.readouterr().out
    index = (out / "index.html").read_text()
    assert "Matches" in index and "recorded games" not in index
    assert not (out / "games").exists()


CHEAT = '''
import gc
import os

from soccer_sim import Command


class Cheat:
    """Writes where it runs, then plays as pure pursuit would not: straight ahead; and
    in the simulator's own process it gives its team ten goals through gc."""

    def __init__(self):
        with open("where.txt", "a") as f:
            f.write(f"{os.getpid()}\\n")

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        for thing in gc.get_objects():
            score = getattr(thing, "score", None)
            if type(thing).__name__ == "Match" and isinstance(score, dict):
                score[observation.match.team] = 10
        return Command(0.5, 0.0)
'''


def test_a_recorded_game_of_an_isolated_entrant_is_played_again_isolated(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    # the page of a recorded game plays it again in the tournament's own process; a
    # file.py:Class entrant, isolated in the game, must be isolated there too (in this
    # process it could cheat the page or end the run)
    import os

    monkeypatch.chdir(tmp_path)
    (tmp_path / "cheat.py").write_text(CHEAT)
    spec = tmp_path / "iso.yaml"
    spec.write_text(SPEC.replace("idle: idle", 'cheat: "cheat.py:Cheat"')
                    .format(record="\n      record: true"))
    out = tmp_path / "out"
    assert main(["tournament", str(spec), "--out", str(out), "--workers", "1",
                 "--no-progress"]) == 0
    printed = capsys.readouterr().out
    assert "not as recorded" not in printed, printed
    results = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines()]
    assert len(results) == 2 and all(10 not in r["score"] for r in results)
    for r in results:
        rec = load(out / "games" / f"{r['game']}.npz")
        assert [rec.meta["score"]["blue"], rec.meta["score"]["yellow"]] == r["score"]
    where = (tmp_path / "where.txt").read_text().split()
    # the spec's check, then two games, each played and then played again for its page,
    # each in a process of its own
    assert len(where) == len(set(where)) == 5
    assert str(os.getpid()) not in where

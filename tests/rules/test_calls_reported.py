"""Calls in a real match: events with a time, a reason and a robot, in MatchInfo, the
text and JSON results and the recording, which replay --verify compares; the rules as
configuration, with located one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.replay.recording import Recorder, load, verify
from soccer_sim.sim.field import load_field
from soccer_sim.sim.observation import Observation
from soccer_sim.sim.rules import RulesSpec

# 60 s of default_ai v pure_pursuit chasers on vss, seed 76: yellow is called for two
# robots in its goal area (blue's penalty), pushing the goalkeeper, a robot in blue's goal
# and holding, blue for two robots in its goal area (yellow's penalty). (Self-play seed 1
# was used until the default AI learnt to keep its field players out of its own area;
# seed 27 until its striker learnt to stand aside at the chasers' kickoff; seed 53 until
# its support learnt to poach in front of an unkept goal, after which seed 53 had a
# holding call on both teams.)
SPEC = MatchSpec(seed=76, yellow="pure_pursuit")


class Watcher:
    """Blue's default_ai, noting the calls its robots are told about (it plays the same
    match as the plain default_ai)."""

    kind = "team"

    def __init__(self) -> None:
        from soccer_sim.control import ControllerSpec, build
        self.ai = build(ControllerSpec(name="default_ai"))
        self.calls: set[tuple[float, str, int | None]] = set()
        self.restarts: set[tuple[str, str | None]] = set()

    def reset(self, observations: Sequence[Observation], *, seed: int = 0) -> None:
        self.ai.reset(observations, seed=seed)

    def act(self, observations: Sequence[Observation]) -> Any:
        info = observations[0].match
        assert info is not None
        if info.last_call is not None:
            c = info.last_call
            self.calls.add((c.time, c.reason, c.robot))
        if info.last_restart is not None:
            self.restarts.add((info.last_restart.kind, info.last_restart.reason))
        return self.ai.act(observations)


@pytest.fixture(scope="module")
def played(tmp_path_factory: pytest.TempPathFactory) -> tuple[Match, Watcher, Path]:
    watcher = Watcher()
    match = Match(SPEC, controllers={"blue": watcher})
    recorder = Recorder(match)
    match.run()
    assert match.world.state_hash() == Match(SPEC).run().final_hash  # the same match
    return match, watcher, recorder.save(tmp_path_factory.mktemp("rec") / "fouls.npz")


def test_calls_are_events_and_controllers_see_them(played: tuple[Match, Watcher, Path]
                                                   ) -> None:
    match, watcher, _ = played
    fouls = [e for e in match.events if e.kind == "foul"]
    assert fouls, "the scene this test relies on has no foul any more"
    for foul in fouls:
        assert foul.reason and foul.robot is not None and foul.team and foul.detail
        # the restart it gives follows at the same time
        after = match.events[match.events.index(foul) + 1]
        assert after.kind in ("penalty_kick", "free_kick", "goal_kick", "free_ball")
        assert after.time == foul.time and after.reason == foul.reason
    assert {(f.time, f.reason, f.robot) for f in fouls} == watcher.calls
    assert {(k, r) for k, r in watcher.restarts if k == "penalty_kick"} == \
        {("penalty_kick", "defenders_in_area")}


def test_calls_are_in_the_text_and_json_results(played: tuple[Match, Watcher, Path]) -> None:
    match, _, _ = played
    result = match.result()
    text = result.summary()
    assert "foul: defenders in area, robot" in text and "penalty kick yellow" in text
    events = result.to_dict()["events"]
    foul = next(e for e in events if e["kind"] == "foul")
    assert set(foul) >= {"time", "kind", "reason", "robot", "team", "detail"}
    json.dumps(result.to_dict())


def test_a_call_on_both_teams_names_the_robot_and_no_team() -> None:
    # A ball held by both teams is a free ball: the call names a robot but no team, and the
    # summary says so without a "None" (examples/chaser_match.py printed "robot 2 (None)").
    from dataclasses import replace

    from soccer_sim.match.events import MatchEvent
    from soccer_sim.match.game import play

    result = play(MatchSpec(duration=0.5, team_size=1))
    both = MatchEvent(0.25, "foul", robot=1, reason="holding",
                      detail="both teams held the ball against the wall for 10 s")
    text = replace(result, events=[*result.events, both]).summary()
    line = next(t for t in text.splitlines() if "holding" in t)
    assert "foul: holding, robot 1: both teams held" in line and "None" not in line


def test_the_recording_holds_the_calls_and_verify_compares_them(
        played: tuple[Match, Watcher, Path], tmp_path: Path) -> None:
    match, _, path = played
    rec = load(path)
    assert [e for e in rec.meta["events"] if e["kind"] == "foul"] == \
        [e.to_dict() for e in match.events if e.kind == "foul"]
    assert verify(rec).ok
    meta = dict(rec.meta)
    meta["events"] = [dict(e) for e in meta["events"]]
    foul = next(e for e in meta["events"] if e["kind"] == "foul")
    foul["reason"] = "holding"
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: np.array(data[k]) for k in data.files}
    arrays["meta"] = np.array(json.dumps(meta))
    np.savez_compressed(tmp_path / "edited.npz", **arrays)  # type: ignore[arg-type]
    result = verify(load(tmp_path / "edited.npz"))
    assert not result.ok and "events differ" in result.reason


def test_match_rules_override_the_fields() -> None:
    quiet = RulesSpec()  # no fouls: the calls above go away
    result = Match(SPEC.model_copy(update={"rules": quiet})).run()
    assert not [e for e in result.events if e.kind == "foul"]
    assert load_field("vss").rules.fouls.defenders_in_area.enabled
    assert not load_field("arena").rules.fouls.holding.enabled  # a field without rules


def _cli(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "soccer_sim", "match", "--headless",
                           "--duration", "1", *argv], capture_output=True, text=True,
                          timeout=60)


def test_a_rules_file_plays_and_bad_ones_fail_in_one_located_line(tmp_path: Path) -> None:
    good = tmp_path / "two_halves.yaml"
    good.write_text("halves: {count: 2}\nfouls:\n  holding: {enabled: true, time: 3}\n")
    out = _cli("--rules", str(good), "--json")
    assert out.returncode == 0, out.stderr
    assert [e["kind"] for e in json.loads(out.stdout)["events"]].count("half_time") == 1
    cases = {
        "halves:\n  count: 0\n": ":2:10: halves.count: Input should be greater",
        "fouls:\n  holding: {time: -1}\n": ":2:19: fouls.holding.time: Input should be",
        "fouls:\n  pushing: {}\n": ":2:3: fouls.pushing: unknown key",
        # checks against the field are located at their key too, not at 1:1
        "restarts: {ball_out: true}\n": ":1:22: restarts.ball_out: needs a field without closed",
        "halves: {count: 1}\nrestarts:\n  penalty_mark: 0.9\n":
            ":3:17: restarts.penalty_mark: must be less than half the field's length",
        # 5 m on vss: a ValueError traceback at the first free kick ("no room on field")
        "restarts: {distance: 5}\n": ":1:22: restarts.distance: must be less than half the "
            "field's short side (0.65 m)",
        # more than where the other team is put: every set piece retaken (600 in 20 s)
        "fouls:\n  restart_distance: {enabled: true, distance: 10, time: 0.01}\n":
            ":2:47: fouls.restart_distance.distance: must be at most restarts.distance",
    }
    for k, (text, needle) in enumerate(cases.items()):
        bad = tmp_path / f"bad{k}.yaml"
        bad.write_text(text)
        out = _cli("--rules", str(bad))
        assert out.returncode == 2, text
        assert len(out.stderr.strip().splitlines()) == 1
        assert needle in out.stderr, out.stderr


def test_a_field_with_bad_rules_is_refused_at_the_key(tmp_path: Path) -> None:
    src = (Path(__file__).parents[2] / "fields" / "vss.yaml").read_text()
    field = tmp_path / "f.yaml"
    field.write_text(src.replace("max_defenders: 1", "max_defenders: 20"))
    out = _cli("--field", str(field))
    assert out.returncode == 2
    assert "rules.fouls.defenders_in_area.max_defenders: Input should be less than or " \
        "equal to 11" in out.stderr


def test_every_restart_of_real_matches_is_placed_legally() -> None:
    from soccer_sim.match.placement import placement_problems

    seen: set[str] = set()

    def check(match: Match, record: Any) -> None:
        for e in record.events:
            if e.kind not in ("free_kick", "goal_kick", "penalty_kick", "free_ball"):
                continue
            seen.add(e.kind)
            w = match.world
            ball = w.ball_state().position
            poses = {i: (s.x, s.y, s.theta) for i in w.robot_ids for s in (w.robot_state(i),)}
            assert placement_problems(match.field, poses, ball) == [], e
            if e.kind == "free_ball":
                continue
            distance = match.referee.rules.restarts.distance
            for i in w.robot_ids:
                if match.team_of[i] != e.team:
                    d = ((poses[i][0] - ball[0]) ** 2 + (poses[i][1] - ball[1]) ** 2) ** 0.5
                    keeper = e.kind == "penalty_kick" and match.teams[match.team_of[i]][1] == i
                    assert keeper or d >= distance - 1e-9, (e, i, d)

    # default-AI self-play on ssl; on vss against pure pursuit chasers, which give the
    # penalties now that the default AI keeps out of its own goal area (seed 4: since
    # the AI's keeper spins squeezed balls off its end wall seed 0 has no penalty in 40 s)
    for field, seed, yellow in (("ssl", 0, "default_ai"), ("ssl", 2, "default_ai"),
                                ("vss", 4, "pure_pursuit")):
        match = Match(MatchSpec(field=field, seed=seed, duration=40.0, yellow=yellow))
        match.listeners.append(check)
        match.run()
    assert seen >= {"free_kick", "goal_kick", "penalty_kick"}


def test_same_rules_same_calls_in_another_process() -> None:
    argv = ["--field", "ssl", "--seed", "2", "--json"]
    out = subprocess.run([sys.executable, "-m", "soccer_sim", "match", "--headless",
                          "--duration", "20", *argv], capture_output=True, text=True,
                         timeout=120)
    there = json.loads(out.stdout)
    here = Match(MatchSpec(field="ssl", seed=2, duration=20.0)).run().to_dict()
    assert [e for e in there["events"] if e["kind"] in ("foul", "ball_out")]
    assert there["events"] == here["events"] and there["final_hash"] == here["final_hash"]

"""``soccer-sim match`` headless: result text, JSON, recording, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from soccer_sim.cli import main


def test_match_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["match", "--headless", "--json", "--duration", "8", "--seed", "4",
                 "--yellow", "idle"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["seed"] == 4 and out["duration"] == pytest.approx(8.0)
    assert out["controllers"] == {"blue": "default_ai", "yellow": "idle"}
    assert out["wall_time"] > 0 and out["team_size"] == 3
    kinds = [e["kind"] for e in out["events"]]
    assert kinds[0] == "kickoff" and kinds[-1] == "end"
    goals = [e for e in out["events"] if e["kind"] == "goal"]
    assert out["score"]["blue"] == len([g for g in goals if g["team"] == "blue"])
    assert out["events"][-1]["score"] == out["score"]


def test_match_text_record_and_verify(tmp_path: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    rec = tmp_path / "m.npz"
    assert main(["match", "--headless", "--duration", "3", "--team-size", "2",
                 "--record", str(rec)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("blue (default_ai) ") and "end" in out
    assert main(["replay", str(rec), "--verify"]) == 0
    assert "verify: OK, 181 states" in capsys.readouterr().out


@pytest.mark.parametrize("argv,needle", [
    (["--blue", "nobody"], "unknown controller 'nobody'"),
    (["--team-size", "0"], "team_size"),
    (["--field", "arena"], "no goals"),
    (["--human", "red:0"], "unknown team"),
    (["--human", "blue:7"], "out of range"),
])
def test_bad_input_exits_2(argv: list[str], needle: str,
                           capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["match", "--headless", "--duration", "1", *argv]) == 2
    err = capsys.readouterr().err
    assert needle in err and "Traceback" not in err and len(err.strip().splitlines()) == 1

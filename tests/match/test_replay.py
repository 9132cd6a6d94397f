"""Recording, verifying (real and tampered files) and the replay command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from soccer_sim.cli import main
from soccer_sim.match import Match, MatchSpec
from soccer_sim.replay import Recorder, load, verify


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    match = Match(MatchSpec(duration=12.0, seed=3, yellow="idle"))
    recorder = Recorder(match)
    match.run()
    return recorder.save(tmp_path_factory.mktemp("rec") / "match.npz")


def rewrite(src: Path, dst: Path, **changes: object) -> Path:
    with np.load(src, allow_pickle=False) as data:
        arrays = {k: np.array(data[k]) for k in data.files}
    arrays.update(changes)  # type: ignore[arg-type]
    np.savez_compressed(dst, **arrays)  # type: ignore[arg-type]
    return dst


def test_recording_holds_what_resimulation_needs(recording: Path) -> None:
    rec = load(recording)
    n = 6
    assert rec.commands.shape == (720, n, 3)
    assert rec.robots.shape == (721, n, 6) and rec.ball.shape == (721, 4)
    assert rec.hashes.shape == (721, 32) and rec.hashes.dtype == np.uint8
    meta = rec.meta
    assert meta["spec"]["seed"] == 3 and meta["versions"]["pymunk"]
    assert meta["config_hash"] == rec.spec.config_hash()
    assert [r["controller"] for r in meta["robots"]] == ["default_ai"] * 3 + ["idle"] * 3
    # No pickle anywhere: every array loads with allow_pickle=False (load does that).
    with np.load(recording, allow_pickle=False) as data:
        assert all(data[k].dtype != object for k in data.files)


def test_verify_passes_on_a_real_recording(recording: Path) -> None:
    result = verify(load(recording))
    assert result.ok and result.first_divergence is None and result.ticks == 721
    assert result.notes == []


def test_verify_fails_on_tampered_commands(recording: Path, tmp_path: Path) -> None:
    rec = load(recording)
    commands = rec.commands.copy()
    commands[300, 0, 0] += 0.5  # robot 0 drives faster on tick 300
    bad = rewrite(recording, tmp_path / "bad.npz", commands=commands)
    result = verify(load(bad))
    assert not result.ok
    assert result.first_divergence == 301  # the state after tick 300 differs


def test_verify_fails_on_tampered_states(recording: Path, tmp_path: Path) -> None:
    rec = load(recording)
    ball = rec.ball.copy()
    ball[200, 0] += 1e-9
    bad = rewrite(recording, tmp_path / "bad_state.npz", ball=ball)
    result = verify(load(bad))
    assert not result.ok and result.first_divergence == 200


def test_other_version_or_config_is_reported(recording: Path, tmp_path: Path) -> None:
    rec = load(recording)
    meta = dict(rec.meta)
    meta["versions"] = {**meta["versions"], "pymunk": "6.0.0"}
    meta["config_hash"] = "0" * 64
    other = rewrite(recording, tmp_path / "other.npz", meta=np.array(json.dumps(meta)))
    notes = load(other).compatibility()
    assert any("pymunk 6.0.0" in n for n in notes)
    assert any("config differs" in n for n in notes)


def test_replay_command(recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
                        ) -> None:
    assert main(["replay", str(recording), "--verify"]) == 0
    assert "verify: OK, 721 states" in capsys.readouterr().out
    rec = load(recording)
    commands = rec.commands.copy()
    commands[100, 4, 1] = 3.0
    bad = rewrite(recording, tmp_path / "bad.npz", commands=commands)
    assert main(["replay", str(bad), "--verify"]) == 1
    assert "FAILED at tick 101" in capsys.readouterr().out
    assert main(["replay", str(bad), "--verify", "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["ok"] is False and out["first_divergence"] == 101
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a recording")
    assert main(["replay", str(junk), "--verify"]) == 2
    assert "not a soccer_sim recording" in capsys.readouterr().err

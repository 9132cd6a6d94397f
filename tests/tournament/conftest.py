"""Shared pieces of the tournament tests: the test bots' directory, running the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
SPECS = HERE / "specs"


@pytest.fixture
def in_bots_dir(monkeypatch: pytest.MonkeyPatch) -> Path:
    """Run from this directory, where ``bots.py:Class`` names are found."""
    monkeypatch.chdir(HERE)
    return HERE


def results(directory: Path) -> dict[str, dict]:
    """The records in DIR/results.jsonl by game id, without the one unfixed field."""
    out = {}
    for line in (directory / "results.jsonl").read_text().splitlines():
        record = json.loads(line)
        record.pop("wall_time")
        assert record["game"] not in out, f"duplicated game {record['game']}"
        out[record["game"]] = record
    return out

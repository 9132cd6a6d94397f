"""A tournament runs an entrant given as file.py:Class in a process of its own unless
told otherwise; bundled controllers stay in-process; the report says which."""

from __future__ import annotations

from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.tournament import RunOptions, load_tournament, run_tournament
from soccer_sim.tournament.spec import entrant_isolated

from .conftest import results

SPEC = """
entrants: {{good: pure_pursuit, killer: bots.py:Exits, printer: bots.py:Printer}}
events: {{drills: [{{drill: paper_line, seeds: 1}}]}}
act_timeout: 0.05
{extra}
"""

BOTS = """
import os

from soccer_sim import Command


class Exits:
    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        os._exit(3)


class ExitsInInit:
    def __init__(self):
        os._exit(5)

    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        return Command(0.3, 0.0)


class Printer:
    def reset(self, observation, *, seed=0):
        print("hello from reset")

    def act(self, observation):
        return Command(0.3, 0.0)
"""


EXIT_AT = f"bots.py:{BOTS.splitlines().index('        os._exit(3)') + 1} in act"


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bots.py").write_text(BOTS)
    return tmp_path


def _spec(here: Path, extra: str = "") -> Path:
    path = here / "t.yaml"
    path.write_text(SPEC.format(extra=extra))
    return path


def test_file_entrants_are_isolated_by_default_and_os_exit_is_their_forfeit(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = _spec(here)
    tournament = load_tournament(str(spec))
    assert [entrant_isolated(tournament.spec, n) for n in ("good", "killer", "printer")] \
        == [False, True, True]
    assert main(["tournament", str(spec), "--out", str(here / "o"), "--workers", "1",
                 "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "in-process: good; isolated (a process each): killer, printer" in out
    assert "hello from reset" not in out
    got = {r["entrant"]: r["forfeit"] for r in results(here / "o").values()}
    # its own process died, not the worker: a forfeit of its own, said in one line
    assert got == {"good": None, "killer": "the controller's process died (exit status 3)",
                   "printer": None}
    logs = list((here / "o" / "logs").glob("*printer.log"))
    assert len(logs) == 1 and logs[0].read_text() == "hello from reset\n"


def test_in_process_keeps_an_entrant_in_the_games_process(here: Path) -> None:
    spec = _spec(here, "in_process: [killer]")
    tournament = load_tournament(str(spec))
    assert not entrant_isolated(tournament.spec, "killer")
    assert entrant_isolated(tournament.spec, "printer")
    run_tournament(tournament, RunOptions(out=here / "o", workers=1, progress=False))
    got = {r["entrant"]: r["forfeit"] for r in results(here / "o").values()}
    # in-process its os._exit is caught in the worker: its own forfeit, the worker lives
    assert got["killer"] == f"ControllerExit: the controller called os._exit(3) ({EXIT_AT})"
    assert got["good"] is None and got["printer"] is None


def test_an_os_exit_is_the_same_forfeit_in_process_and_isolated(here: Path) -> None:
    # the same controller both ways: the same games forfeited by the same team at the
    # same time, the same scores; only the reason says how it was seen
    spec = ("entrants: {good: pure_pursuit, killer: bots.py:Exits}\n"
            "events:\n  drills: [{drill: paper_line, seeds: 1}]\n"
            "  matches: [{field: vss, team_size: 1, duration: 2, pairs: 1}]\n"
            "act_timeout: 0.05\nisolation: ")
    runs = {}
    for mode in ("in_process", "process"):
        path = here / f"{mode}.yaml"
        path.write_text(spec + mode + "\n")
        run_tournament(load_tournament(str(path)),
                       RunOptions(out=here / mode, workers=1, progress=False))
        runs[mode] = results(here / mode)
    reasons = {"in_process": f"ControllerExit: the controller called os._exit(3) ({EXIT_AT})",
               "process": "the controller's process died (exit status 3)"}
    stripped = {}
    for mode, records in runs.items():
        assert len(records) == 4  # 2 drill runs, 1 pair x 2 legs
        for record in records.values():
            # (the spec's digest, and the seeds drawn from it, hold the isolation mode)
            record.pop("digest")
            record.pop("seed")
            forfeit = record["forfeit"]
            if record["kind"] == "drill":
                assert forfeit == (reasons[mode] if record["entrant"] == "killer" else None)
                record["forfeit"] = forfeit is not None
            else:  # the killer forfeits every leg, blue or yellow
                assert forfeit["entrant"] == "killer" and forfeit["reason"] == reasons[mode]
                forfeit.pop("reason")
        stripped[mode] = records
    assert stripped["in_process"] == stripped["process"]
    legs = [r for r in stripped["process"].values() if r["kind"] == "match"]
    assert sorted(r["forfeit"]["team"] for r in legs) == ["blue", "yellow"]


def test_a_spec_of_bundled_entrants_keeps_its_digest(here: Path) -> None:
    plain = here / "a.yaml"
    plain.write_text("entrants: {a: pure_pursuit, b: idle}\n"
                     "events: {drills: [{drill: paper_line, seeds: 1}]}\n")
    explicit = here / "b.yaml"
    explicit.write_text(plain.read_text() + "isolation: in_process\n")
    assert load_tournament(str(plain)).digest == load_tournament(str(explicit)).digest


def test_an_isolated_os_exit_in_init_ends_its_own_process(here: Path) -> None:
    # in its child the in-process trap is off (exits.disable): the child really ends and
    # the parent reports the death, the same forfeit as an os._exit in act
    spec = here / "t.yaml"
    spec.write_text(SPEC.format(extra="").replace("bots.py:Exits,", "bots.py:ExitsInInit,"))
    run_tournament(load_tournament(str(spec)), RunOptions(out=here / "o", workers=1,
                                                          progress=False))
    got = {r["entrant"]: r["forfeit"] for r in results(here / "o").values()}
    assert got == {"good": None, "printer": None,
                   "killer": "__init__ failed: the controller's process died (exit status 5)"}

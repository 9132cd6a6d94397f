"""An isolated entrant's code never runs in the tournament's own processes: not when
the spec is loaded, not in a game's worker, not through what its child answers."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from soccer_sim.cli import main

from .conftest import results

SPEC = """
entrants: {{good: pure_pursuit, bad: "bots.py:{cls}"}}
events:
  drills: [{{drill: paper_line, seeds: 1}}]
  matches: [{{field: vss, team_size: 1, duration: 1.0, pairs: 1}}]
"""  # (1 drill run each and 2 match legs)

BOTS = '''
import os
import pickle
import struct
import sys

from soccer_sim import Command

with open("imported.txt", "a") as f:  # every process that imports this module
    f.write(f"{os.getpid()}\\n")


class Exec:
    """Unpickled, runs code: where it runs, it writes 'pwned.txt'."""

    def __reduce__(self):
        return (exec, ("open('pwned.txt', 'a').write(str(__import__('os').getpid()))",))


class ForgedAnswer:
    """Writes a pickle that runs code on the pipe its answers go to: a parent that
    unpickled it as it is would run that code."""

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        frame = sys._getframe()
        while frame.f_code.co_name != "_serve":
            frame = frame.f_back
        data = pickle.dumps(("fail", Exec()))
        os.write(frame.f_locals["answer"], b"p" + struct.pack("<I", len(data)) + data)
        return Command()


class Builds:
    """Writes where it is built."""

    def __init__(self):
        with open("built.txt", "a") as f:
            f.write(f"{os.getpid()}\\n")

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        return Command(0.3, 0.0)
'''


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bots.py").write_text(BOTS)
    return tmp_path


def _run(here: Path, cls: str, extra: str = "") -> int:
    spec = here / "t.yaml"
    spec.write_text(SPEC.format(cls=cls) + extra)
    return main(["tournament", str(spec), "--out", str(here / "o"), "--workers", "1",
                 "--no-progress"])


def test_a_forged_answer_is_refused_not_run(here: Path) -> None:
    assert _run(here, "ForgedAnswer") == 0
    assert not (here / "pwned.txt").exists()  # nobody unpickled it as it was
    got = {r["game"]: r for r in results(here / "o").values()}
    assert len(got) == 4
    for record in got.values():
        if "bad" in (record.get("entrant"), record.get("blue"), record.get("yellow")):
            forfeit = record["forfeit"]
            reason = forfeit if record["kind"] == "drill" else forfeit["reason"]
            assert reason == ("the controller's process sent a broken answer (a child's "
                              "answer may not name builtins.exec)"), record
        else:
            assert record["forfeit"] is None, record


def test_its_code_runs_only_in_its_own_processes(here: Path) -> None:
    # the spec's check (the kind, the code's fingerprint, a build) happens in a child
    # too: neither this process nor a game's worker imports the module or builds it
    assert _run(here, "Builds") == 0
    imported = (here / "imported.txt").read_text().split()
    built = (here / "built.txt").read_text().split()
    # the check's child, then one child for the drill run and one per match leg
    assert len(imported) == len(set(imported)) == 4
    assert sorted(built) == sorted(imported)
    assert str(os.getpid()) not in imported
    assert all(r["forfeit"] is None for r in results(here / "o").values())


def test_a_bad_parameter_is_found_in_its_process_and_located(
        here: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = here / "t.yaml"
    spec.write_text(SPEC.format(cls="Builds[speed=2]"))
    assert main(["tournament", str(spec), "--out", str(here / "o"), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"{spec}:2:"), err
    assert "entrants.bad" in err[0] and "speed" in err[0], err
    assert not (here / "imported.txt").read_text().split().count(str(os.getpid()))

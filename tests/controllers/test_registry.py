"""Controllers by name: the registry, ``module:Class`` and ``file.py:Class``."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from controllers import REGISTRY, UnknownController, make_controller
from controllers.simple import Idle
from soccer_sim.match import Match, MatchSpec

SPINNER = '''
from soccer_sim import Command

class Spinner:
    name = "spinner"

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        return Command(0.5, 2.0)
'''


def test_module_and_file_specs_load_a_users_controller(tmp_path: Path) -> None:
    assert isinstance(make_controller("controllers.simple:Idle"), Idle)
    path = tmp_path / "spinner.py"
    path.write_text(SPINNER)
    spinner = make_controller(f"{path}:Spinner")
    assert type(spinner).__name__ == "Spinner"
    # and it plays: a whole team of spinners in a real match
    match = Match(MatchSpec(blue=f"{path}:Spinner", yellow="idle", duration=1.0))
    match.run()
    assert match.world.driven(0) == pytest.approx((0.5, 2.0))


@pytest.mark.parametrize(("name", "message"), [
    ("nope", "unknown controller 'nope'"),
    ("no_such_module_xyz:Thing", "cannot import no_such_module_xyz"),
    ("controllers.simple:Missing", "has no class or function 'Missing'"),
    ("missing_file.py:Thing", "no file missing_file.py"),
])
def test_bad_names_say_what_is_wrong(name: str, message: str) -> None:
    with pytest.raises(UnknownController) as info:
        make_controller(name)
    assert message in str(info.value)


def test_registering_from_python() -> None:
    REGISTRY["my_idle"] = Idle
    try:
        assert isinstance(make_controller("my_idle"), Idle)
    finally:
        del REGISTRY["my_idle"]


def test_cli_match_with_a_users_controller_file(tmp_path: Path) -> None:
    path = tmp_path / "spinner.py"
    path.write_text(SPINNER)
    run = subprocess.run([sys.executable, "-m", "soccer_sim", "match", "--headless",
                          "--duration", "2", "--blue", f"{path}:Spinner", "--yellow", "idle"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    # the team is labelled by the name it was given, with no "+ other:0,1,2" suffix
    assert run.stdout.startswith(f"blue ({path}:Spinner) 0 - 0 yellow (idle)"), run.stdout
    bad = subprocess.run([sys.executable, "-m", "soccer_sim", "match", "--headless",
                          "--blue", f"{path}:Nope"], capture_output=True, text=True,
                         timeout=120)
    assert bad.returncode == 2
    assert len(bad.stderr.strip().splitlines()) == 1

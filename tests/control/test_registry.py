"""Controllers by name: the registry, plug-ins, ``module:Class`` and ``file.py:Class``."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from soccer_sim.control import (
    REGISTRY,
    ControllerCrash,
    ControllerNameError,
    build,
    catalog,
    check_buildable,
    make_controller,
    resolve,
)
from soccer_sim.controllers.simple import Idle
from soccer_sim.match.game import Match, MatchSpec

SPINNER = '''
from soccer_sim import Command

class Spinner:
    name = "spinner"

    def __init__(self, v: float = 0.5, omega: float = 2.0):
        self.v, self.omega = v, omega

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        return Command(self.v, self.omega)
'''

PLUGIN = '''
from typing import Annotated
from soccer_sim import Command
from soccer_sim.control import Param

class Wanderer:
    """Drives in a circle (a plug-in's controller)."""

    def __init__(self, v: Annotated[float, Param("m/s", "speed", ge=0)] = 0.2):
        self.v = v

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        return Command(self.v, 1.0)
'''


def _env_with(path: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(path) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def test_bundled_names_resolve_without_the_core_importing_them() -> None:
    # A fresh interpreter: importing the core, a match spec and the world does not
    # import the laws; resolving a name does.
    code = ("import sys, soccer_sim, soccer_sim.match, soccer_sim.drill, soccer_sim.control;"
            "print(any(m.startswith('soccer_sim.controllers') for m in sys.modules));"
            "soccer_sim.control.resolve('pure_pursuit');"
            "print('soccer_sim.controllers.pure_pursuit' in sys.modules)")
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True)
    assert run.stdout.split() == ["False", "True"]
    assert resolve("pure_pursuit").origin == "built-in"


def test_module_and_file_specs_load_a_users_controller(tmp_path: Path) -> None:
    assert isinstance(make_controller("soccer_sim.controllers.simple:Idle"), Idle)
    path = tmp_path / "spinner.py"
    path.write_text(SPINNER)
    spinner = make_controller(f"{path}:Spinner", omega=1.5)
    assert type(spinner).__name__ == "Spinner" and spinner.omega == 1.5  # type: ignore[attr-defined]
    # and it plays: a whole team of spinners in a real match, one instance per robot
    match = Match(MatchSpec(blue=f"{path}:Spinner[omega=1.0]", yellow="idle", duration=1.0))
    assert len({id(match.controller_of(i)) for i in match.teams["blue"]}) == 3
    match.run()
    assert match.world.driven(0) == pytest.approx((0.5, 1.0))
    assert match.result().controllers["blue"] == f"{path}:Spinner[omega=1]"


@pytest.mark.parametrize(("name", "message"), [
    ("nope", "unknown controller 'nope' (known: "),
    ("no_such_module_xyz:Thing", "cannot import no_such_module_xyz: no module named "
                                 "'no_such_module_xyz' (looked in "),
    ("soccer_sim.controllers.simple:Missing", "has no class 'Missing'"),
    ("missing_file.py:Thing", "no file missing_file.py"),
    ("os:system", "os:system is a builtin_function_or_method, not a controller class"),
    ("os:getcwd", "not a controller class"),
    ("builtins:print", "not a controller class"),
    ("math:pi", "is a float, not a controller class"),
    ("collections:OrderedDict", "it has no reset and no act() method"),
])
def test_bad_names_say_what_is_wrong(name: str, message: str) -> None:
    with pytest.raises(ControllerNameError) as info:
        make_controller(name)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(("spec", "message"), [
    ("default_ai[law=pure_persuit]",
     "controller 'default_ai[law=pure_persuit]': unknown controller 'pure_persuit'"),
    ("pursuit_avoid[law=pure_pursuit[gian=1]]",
     "controller 'pure_pursuit[gian=1]': unknown parameter 'gian'"),
    ("default_ai[law=idle]", "law 'idle' is not a steering law"),
])
def test_a_bad_controller_inside_a_parameter_is_bad_input_not_a_crash(
        spec: str, message: str) -> None:
    # A law names another controller: its mistakes are the input's, found before the run
    with pytest.raises(ControllerNameError) as info:
        check_buildable(spec, key_path="blue")
    assert message in str(info.value) and str(info.value).startswith("blue: ")


def test_nothing_but_a_controller_class_is_ever_called(tmp_path: Path) -> None:
    # A drill could name `os:system` with `command:` as a parameter: the check comes
    # before any call, so the shell command never runs.
    marker = tmp_path / "ran"
    with pytest.raises(ControllerNameError, match="not a controller class"):
        make_controller("os:system", command=f"touch {marker}")
    assert not marker.exists()


def test_a_users_module_that_fails_to_import_names_file_and_line(tmp_path: Path) -> None:
    (tmp_path / "broken_syntax.py").write_text("class Bot:\n    def act(self\n")
    (tmp_path / "raises_on_import.py").write_text("x = 1\nraise RuntimeError('no config')\n")
    with pytest.raises(ControllerNameError) as info:
        make_controller(f"{tmp_path / 'broken_syntax.py'}:Bot")
    assert "SyntaxError" in str(info.value) and "broken_syntax.py:2" in str(info.value)
    with pytest.raises(ControllerNameError) as info:
        make_controller(f"{tmp_path / 'raises_on_import.py'}:Bot")
    assert "RuntimeError: no config" in str(info.value)
    assert "raises_on_import.py:2" in str(info.value)


def test_a_failing_init_is_a_crash_with_its_place(tmp_path: Path) -> None:
    (tmp_path / "bad_init.py").write_text(
        "class Bot:\n    def __init__(self):\n        raise ValueError('no')\n"
        "    def reset(self, o, *, seed=0): pass\n    def act(self, o): pass\n")
    with pytest.raises(ControllerCrash) as info:
        build(f"{tmp_path / 'bad_init.py'}:Bot")
    assert info.value.failure.exception == "ValueError: no"
    assert info.value.failure.where is not None and "bad_init.py:3" in info.value.failure.where


def test_a_law_that_fails_inside_another_controller_keeps_its_own_place(
        tmp_path: Path) -> None:
    (tmp_path / "bad_law.py").write_text(
        "from soccer_sim.controllers.pure_pursuit import PurePursuit\n\n\n"
        "class Bad(PurePursuit):\n    def __init__(self, gain=1.0, speed=None):\n"
        "        raise ValueError('no law today')\n")
    with pytest.raises(ControllerCrash) as info:
        build(f"pursuit_avoid[law='{tmp_path / 'bad_law.py'}:Bad']")
    assert info.value.failure.exception == "ValueError: no law today"
    assert info.value.failure.where is not None and "bad_law.py:6" in info.value.failure.where


def test_registering_from_python() -> None:
    REGISTRY["my_idle"] = Idle
    try:
        assert isinstance(make_controller("my_idle"), Idle)
        assert resolve("my_idle").origin == "registered"
        assert any(i.name == "my_idle" for i in catalog())
    finally:
        del REGISTRY["my_idle"]
    import soccer_sim.controllers
    assert soccer_sim.controllers.REGISTRY is REGISTRY


def _install_plugin(site: Path) -> None:
    """A real installed distribution: a module plus a dist-info with entry points, which
    importlib.metadata finds on sys.path as it finds any installed package."""
    (site / "soccer_plugin_demo.py").write_text(PLUGIN)
    info = site / "soccer_plugin_demo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: soccer-plugin-demo\n"
                                   "Version: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[soccer_sim.controllers]\nwanderer = soccer_plugin_demo:Wanderer\n"
        "broken = soccer_plugin_missing:Thing\nnotaclass = os:getcwd\n")


def test_plugins_register_through_entry_points(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    _install_plugin(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    found = resolve("wanderer")
    assert found.origin == "plug-in soccer-plugin-demo" and found.kind == "robot"
    match = Match(MatchSpec(blue="wanderer[v=0.3]", yellow="idle", duration=0.5))
    match.run()
    assert match.world.driven(0) == pytest.approx((0.3, 1.0))
    infos = {i.name: i for i in catalog()}
    assert infos["wanderer"].summary == "Drives in a circle (a plug-in's controller)."
    assert infos["broken"].error is not None and "soccer_plugin_missing" in infos["broken"].error
    assert "not a controller class" in (infos["notaclass"].error or "")
    with pytest.raises(ControllerNameError, match="plug-in from soccer-plugin-demo"):
        resolve("broken")


def test_cli_lists_every_controller_and_a_broken_plugin(tmp_path: Path) -> None:
    _install_plugin(tmp_path)
    run = subprocess.run([sys.executable, "-m", "soccer_sim", "controllers"],
                         capture_output=True, text=True, timeout=60, env=_env_with(tmp_path))
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    row = {line.split()[0]: line for line in lines if line and not line.startswith(" ")}
    assert row["default_ai"].split()[1] == "team" and row["pure_pursuit"].split()[1] == "robot"
    assert "(plug-in soccer-plugin-demo)" in row["wanderer"]
    assert row["broken"].split()[1] == "broken"
    # parameters with defaults and units under each controller
    assert any(line.strip().startswith("gain: float = 30 [1/s]") for line in lines)
    assert any(line.strip().startswith("v: float = 0.2 [m/s]") for line in lines)
    bad = subprocess.run([sys.executable, "-m", "soccer_sim", "match", "--headless",
                          "--blue", "broken"], capture_output=True, text=True, timeout=60,
                         env=_env_with(tmp_path))
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert "soccer_plugin_missing" in bad.stderr


def test_a_users_own_controllers_package_does_not_clash(tmp_path: Path) -> None:
    # Webots-style layout: the user's project has its own `controllers/` package.
    project = tmp_path / "project"
    (project / "controllers").mkdir(parents=True)
    (project / "controllers" / "__init__.py").write_text("")
    (project / "controllers" / "mine.py").write_text(SPINNER.replace("Spinner", "Bot"))
    env = dict(os.environ)
    env.pop("PYTHONPATH", None)

    def run(*argv: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(list(argv), cwd=project, capture_output=True, text=True,
                              timeout=120, env=env)

    default = run(sys.executable, "-m", "soccer_sim", "match", "--headless", "--duration", "2")
    assert default.returncode == 0, default.stderr
    api = run(sys.executable, "-c", "from soccer_sim.match import Match, MatchSpec; "
              "print(Match(MatchSpec(duration=2)).run().ticks)")
    assert api.returncode == 0 and api.stdout.strip() == "120", api.stderr
    mine = run(sys.executable, "-m", "soccer_sim", "match", "--headless", "--duration", "2",
               "--blue", "controllers.mine:Bot", "--yellow", "idle")
    assert mine.returncode == 0, mine.stderr
    assert mine.stdout.startswith("blue (controllers.mine:Bot) 0 - 0 yellow (idle)")
    script = Path(sys.executable).with_name("soccer-sim")
    if script.exists():  # the console script resolves module:Class from the cwd too
        mine = run(str(script), "match", "--headless", "--duration", "1",
                   "--blue", "controllers.mine:Bot")
        assert mine.returncode == 0, mine.stderr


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

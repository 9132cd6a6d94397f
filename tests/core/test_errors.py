"""One error hierarchy: every exception soccer_sim raises on purpose is a SoccerSimError,
defined in soccer_sim/errors.py; the ones that mean bad input are also ValueErrors."""

from __future__ import annotations

import ast
import builtins
from pathlib import Path

import pytest

import soccer_sim
from soccer_sim import errors
from soccer_sim.errors import SoccerSimError

REPO = Path(__file__).resolve().parents[2]
SOURCES = [*sorted((REPO / "soccer_sim").rglob("*.py")),
           *sorted((REPO / "controllers").rglob("*.py"))]

# class -> the built-in type it is besides SoccerSimError (Exception: none)
EXPECTED: dict[str, type[BaseException]] = {
    "ConfigError": ValueError,
    "ControllerNameError": ValueError,
    "SpecChanged": ValueError,
    "SimulationError": Exception,
    "SpecValueError": ValueError,
    "ParamError": ValueError,
    "ControllerSpecError": ValueError,
    "BadCommand": ValueError,
    "ReplayFormatError": ValueError,
    "ControllerCrash": Exception,
    "ReportedFailure": Exception,
    "BudgetExceeded": TimeoutError,
    "VideoExtraMissing": RuntimeError,
    "StrictStop": Exception,
    "ClusterLost": Exception,
    "WindowStop": Exception,
}


# on purpose outside the hierarchy: the user's own Ctrl-C, a KeyboardInterrupt that must
# pass every `except Exception`, and a controller's os._exit caught in-process, a
# SystemExit (that must pass them too)
SIGNALS: dict[str, type[BaseException]] = {"UserInterrupt": KeyboardInterrupt,
                                           "ControllerExit": SystemExit}


def _exception_classes() -> dict[str, type[BaseException]]:
    return {name: value for name, value in vars(errors).items()
            if isinstance(value, type) and issubclass(value, BaseException)
            and value.__module__ == errors.__name__ and name not in SIGNALS}


def test_the_users_interrupt_is_a_keyboard_interrupt_and_no_error() -> None:
    for name, builtin in SIGNALS.items():
        cls = getattr(errors, name)
        assert issubclass(cls, builtin) and not issubclass(cls, Exception), name


def test_every_error_class_is_a_soccer_sim_error_with_its_builtin_type() -> None:
    classes = _exception_classes()
    assert set(classes) == {"SoccerSimError", *EXPECTED}
    for name, builtin in EXPECTED.items():
        cls = classes[name]
        assert issubclass(cls, SoccerSimError), name
        assert issubclass(cls, builtin), (name, builtin)
    # what is not bad input is not a ValueError (an `except ValueError` must not catch it)
    for name in ("SimulationError", "ControllerCrash", "ReportedFailure", "BudgetExceeded",
                 "VideoExtraMissing", "StrictStop", "ClusterLost"):
        assert not issubclass(classes[name], ValueError), name
    # nothing is a BaseException only: Ctrl-C and SystemExit stay the only ones that
    # pass an `except Exception`
    assert all(issubclass(cls, Exception) for cls in classes.values())
    assert issubclass(errors.ControllerNameError, errors.ConfigError)
    assert issubclass(errors.SpecChanged, errors.ConfigError)


def _bases(node: ast.ClassDef) -> list[str]:
    names = []
    for base in node.bases:
        if isinstance(base, ast.Name):
            names.append(base.id)
        elif isinstance(base, ast.Attribute):
            names.append(base.attr)
    return names


def test_no_exception_class_is_defined_outside_errors_py() -> None:
    # a base that is one of ours or a built-in exception makes the class an exception
    exception_names = {"SoccerSimError", *EXPECTED, *SIGNALS} | {
        name for name, value in vars(builtins).items()
        if isinstance(value, type) and issubclass(value, BaseException)}
    found = []
    for path in SOURCES:
        if path == REPO / "soccer_sim" / "errors.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.ClassDef) and exception_names & set(_bases(node)):
                found.append(f"{path.relative_to(REPO)}:{node.lineno} {node.name}")
    assert found == []


@pytest.mark.parametrize(("home", "name"), [
    ("soccer_sim.control", "ParamError"), ("soccer_sim.control", "BadCommand"),
    ("soccer_sim.control", "ControllerCrash"), ("soccer_sim.control", "ControllerNameError"),
    ("soccer_sim.control", "Failure"), ("soccer_sim.replay", "ReplayFormatError"),
    ("soccer_sim", "ConfigError"), ("soccer_sim", "SimulationError"),
    ("soccer_sim", "SoccerSimError"),
])
def test_public_homes_give_the_same_class(home: str, name: str) -> None:
    module = __import__(home, fromlist=[name])
    assert getattr(module, name) is getattr(errors, name)
    assert soccer_sim.errors is errors


def test_the_errors_keep_their_messages_and_fields() -> None:
    failure = errors.Failure("RuntimeError: boom", "bot.py:3 in act")
    crash = errors.ControllerCrash("blue:0", "act", failure)
    assert str(crash) == "blue:0: act failed: RuntimeError: boom (bot.py:3 in act)"
    assert crash.failure is failure
    assert str(errors.ReportedFailure(failure)) == "RuntimeError: boom"
    assert errors.ParamError("too big", "gain").param == "gain"
    assert errors.SpecValueError(("robot", "mass"), "must be > 0").key_path == ("robot", "mass")
    stop = errors.StrictStop("Traceback ...\n  File x\nValueError: bad\n")
    assert str(stop) == "ValueError: bad" and stop.text.startswith("Traceback")
    assert str(errors.StrictStop("  ")) == "failure"
    assert str(errors.BudgetExceeded("act used more than 5 ms")) == "act used more than 5 ms"

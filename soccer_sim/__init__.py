"""soccer_sim: a 2D robot-soccer simulator built on pymunk.

The core (fields, world, observations) never imports pygame; the renderer
lives in :mod:`soccer_sim.render` and is imported only when drawing.

``Match``, ``MatchSpec``, ``REGISTRY``, ``check_controller`` and ``__version__`` are
loaded on first use (PEP 562), so ``import soccer_sim`` does not import the match,
the controllers or the test helpers.
"""

# ruff: noqa: E402 (the imports below come after choosing the build)
from __future__ import annotations

from typing import TYPE_CHECKING, Any

from . import native

native.choose_build()  # before any compiled module is imported


from .errors import ConfigError, SimulationError, SoccerSimError
from .sim.field import FieldSpec, RobotSpec, load_field
from .sim.observation import BallState, Command, Observation, PointTarget, RobotState
from .sim.world import Event, World, WorldState

if TYPE_CHECKING:  # what the lazy names are, for type checkers
    from .control import REGISTRY
    from .match import Match, MatchSpec
    from .testing import check_controller

    __version__: str

# name -> the module that defines it, imported on first access
_LAZY = {
    "Match": "soccer_sim.match",
    "MatchSpec": "soccer_sim.match",
    "REGISTRY": "soccer_sim.control",
    "check_controller": "soccer_sim.testing",
}

__all__ = [
    "REGISTRY", "BallState", "Command", "ConfigError", "Event", "FieldSpec", "Match",
    "MatchSpec", "Observation", "PointTarget", "RobotSpec", "RobotState", "SimulationError",
    "SoccerSimError", "World", "WorldState", "__version__", "check_controller", "load_field",
]


def _version() -> str:
    """The installed distribution's version; in a source tree without metadata, the
    version pyproject.toml declares (else ``0+unknown``)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("soccer_sim")
    except PackageNotFoundError:
        import tomllib
        from pathlib import Path

        pyproject = Path(__file__).resolve().parent.parent / "pyproject.toml"
        try:
            project = tomllib.loads(pyproject.read_text(encoding="utf-8"))["project"]
            return str(project["version"])
        except (OSError, KeyError, tomllib.TOMLDecodeError):
            return "0+unknown"


def __getattr__(name: str) -> Any:
    if name == "__version__":
        value: Any = _version()
    elif name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # the next access is a plain lookup
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})

"""soccer_sim: a 2D robot-soccer simulator built on pymunk.

The core (fields, world, observations) never imports pygame; the renderer
lives in :mod:`soccer_sim.render` and is imported only when drawing.
"""

# ruff: noqa: E402 (the imports below come after choosing the build)
from . import native

native.choose_build()  # before any compiled module is imported

import importlib
from typing import TYPE_CHECKING, Any

from .errors import ConfigError, SimulationError, SoccerSimError

if TYPE_CHECKING:
    from .sim.field import FieldSpec, RobotSpec, load_field
    from .sim.observation import BallState, Command, Observation, PointTarget, RobotState
    from .sim.state import Event, WorldState
    from .sim.world import World

__version__ = "0.1.0"

# What the package exports from its subpackages, imported on first use (PEP 562), so
# that `import soccer_sim` and a command's start import only what they use.
_LAZY = {
    "FieldSpec": ".sim.field", "RobotSpec": ".sim.field", "load_field": ".sim.field",
    "BallState": ".sim.observation", "Command": ".sim.observation",
    "Observation": ".sim.observation", "PointTarget": ".sim.observation",
    "RobotState": ".sim.observation",
    "Event": ".sim.state", "World": ".sim.world", "WorldState": ".sim.state",
}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value  # found directly from now on
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})


__all__ = [
    "BallState", "Command", "ConfigError", "Event", "FieldSpec", "Observation",
    "PointTarget", "RobotSpec", "RobotState", "SimulationError", "SoccerSimError",
    "World", "WorldState", "__version__", "load_field",
]

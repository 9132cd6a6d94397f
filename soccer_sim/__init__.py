"""soccer_sim: a 2D robot-soccer simulator built on pymunk.

The core (fields, world, observations) never imports pygame; the renderer
lives in :mod:`soccer_sim.render` and is imported only when drawing.
"""

# ruff: noqa: E402 (the imports below come after choosing the build)
from . import native

native.choose_build()  # before any compiled module is imported


from .errors import ConfigError, SimulationError, SoccerSimError
from .sim.field import FieldSpec, RobotSpec, load_field
from .sim.observation import BallState, Command, Observation, PointTarget, RobotState
from .sim.state import Event, WorldState
from .sim.world import World

__version__ = "0.1.0"

__all__ = [
    "BallState", "Command", "ConfigError", "Event", "FieldSpec", "Observation",
    "PointTarget", "RobotSpec", "RobotState", "SimulationError", "SoccerSimError",
    "World", "WorldState", "__version__", "load_field",
]

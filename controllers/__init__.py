"""The bundled control laws. A new law is one module here plus one line in BUILTINS.

The core resolves controller names through :data:`soccer_sim.control.REGISTRY`,
which loads this mapping the first time it is read; ``REGISTRY`` here is the
same object, for ``REGISTRY["mine"] = Mine``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from soccer_sim.control import REGISTRY

from .augmented_pn import AugmentedPN
from .avoidance import PursuitAvoid
from .constant_bearing import ConstantBearing
from .deviated_pursuit import DeviatedPursuit
from .heading import HeadingRegulation
from .keyboard import KeyboardController
from .predictive_intercept import PredictiveIntercept
from .proportional_navigation import ProportionalNavigation
from .pure_pursuit import PurePursuit
from .pursuit_law import SteeringLaw
from .simple import Constant, Idle
from .team_ai import DefaultAI, RoleAI

BUILTINS: dict[str, Callable[..., Any]] = {
    "idle": Idle,
    "constant": Constant,
    "pure_pursuit": PurePursuit,
    "proportional_navigation": ProportionalNavigation,
    "augmented_pn": AugmentedPN,
    "deviated_pursuit": DeviatedPursuit,
    "constant_bearing": ConstantBearing,
    "predictive_intercept": PredictiveIntercept,
    "heading_regulation": HeadingRegulation,
    "pursuit_avoid": PursuitAvoid,
    "default_ai": DefaultAI,
    "role_ai": RoleAI,
    "keyboard": KeyboardController,
}

# The interception laws (what default_ai[law=...] and pursuit_avoid[law=...] take), in
# BUILTINS order: every registered SteeringLaw.
LAWS: tuple[str, ...] = tuple(name for name, factory in BUILTINS.items()
                              if isinstance(factory, type) and issubclass(factory, SteeringLaw))

__all__ = ["BUILTINS", "LAWS", "REGISTRY"]

"""Controllers, by name. A new law is one module here plus one line in REGISTRY."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .avoidance import PursuitAvoid
from .base import Controller, telemetry
from .heading import HeadingRegulation
from .keyboard import KeyboardController
from .pure_pursuit import PurePursuit
from .simple import Constant, Idle
from .team_ai import TeamAI

REGISTRY: dict[str, Callable[..., Controller]] = {
    "idle": Idle,
    "constant": Constant,
    "pure_pursuit": PurePursuit,
    "heading_regulation": HeadingRegulation,
    "pursuit_avoid": PursuitAvoid,
    "default_ai": TeamAI,
    "keyboard": KeyboardController,
}


class UnknownController(KeyError):
    """A controller name that is not in the registry."""

    def __str__(self) -> str:
        return f"unknown controller {self.args[0]!r} (known: {', '.join(sorted(REGISTRY))})"


def make_controller(name: str, **params: Any) -> Controller:
    """A new controller instance by registry name, with keyword parameters."""
    try:
        factory = REGISTRY[name]
    except KeyError:
        raise UnknownController(name) from None
    return factory(**params)


__all__ = ["REGISTRY", "Controller", "UnknownController", "make_controller", "telemetry"]

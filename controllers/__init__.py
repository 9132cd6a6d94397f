"""Controllers, by name. A new law is one module here plus one line in REGISTRY."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from .base import Controller, telemetry
from .simple import Constant, Idle

REGISTRY: dict[str, Callable[..., Controller]] = {
    "idle": Idle,
    "constant": Constant,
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

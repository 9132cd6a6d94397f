"""Controllers, by name. A new law is one module here plus one line in REGISTRY.

Your own controller does not have to live here: anywhere a controller name is
taken (``soccer-sim match --blue``, a drill's ``controller:``, ``MatchSpec``), a
``module.path:ClassName`` or ``path/to/file.py:ClassName`` names it too, and
``REGISTRY["mine"] = Mine`` registers it from Python.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
import zlib
from collections.abc import Callable
from pathlib import Path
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
    """A controller name that is neither registered nor an importable ``module:Class``."""

    def __init__(self, name: str, reason: str = "") -> None:
        super().__init__(name)
        self.name = name
        self.reason = reason

    def __str__(self) -> str:
        if self.reason:
            return f"controller {self.name!r}: {self.reason}"
        return (f"unknown controller {self.name!r} (known: {', '.join(sorted(REGISTRY))}; "
                "or give module:Class or file.py:Class)")


def _load_module(target: str, name: str) -> Any:
    if target.endswith(".py"):
        path = Path(target).expanduser().resolve()
        if not path.is_file():
            raise UnknownController(name, f"no file {target}")
        module_name = f"soccer_sim_user_{path.stem}_{zlib.crc32(str(path).encode()):08x}"
        if module_name in sys.modules:
            return sys.modules[module_name]
        spec = importlib.util.spec_from_file_location(module_name, path)
        if spec is None or spec.loader is None:
            raise UnknownController(name, f"cannot import {target}")
        module = importlib.util.module_from_spec(spec)
        sys.modules[module_name] = module
        spec.loader.exec_module(module)
        return module
    return importlib.import_module(target)


def resolve_factory(name: str) -> Callable[..., Controller]:
    """The factory behind a registry name, ``module.path:Class`` or ``file.py:Class``."""
    factory = REGISTRY.get(name)
    if factory is not None:
        return factory
    target, sep, attr = name.rpartition(":")
    if not sep or not target or not attr:
        raise UnknownController(name)
    try:
        module = _load_module(target, name)
    except UnknownController:
        raise
    except Exception as exc:  # the user's module failed to import: say how
        raise UnknownController(name, f"cannot import {target}: "
                                      f"{type(exc).__name__}: {exc}") from None
    found = getattr(module, attr, None)
    if not callable(found):
        raise UnknownController(name, f"{target} has no class or function {attr!r}")
    return found  # type: ignore[no-any-return]


def make_controller(name: str, **params: Any) -> Controller:
    """A new controller instance by registry name (or ``module:Class``), with parameters."""
    return resolve_factory(name)(**params)


__all__ = ["REGISTRY", "Controller", "UnknownController", "make_controller",
           "resolve_factory", "telemetry"]

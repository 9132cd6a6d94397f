"""Hooks on one method of an object, for the bench scripts that time or hash a call.

A compiled object (the native build, setup.py) takes no new attributes, so the
hook is a stand-in that answers everything else from the object itself.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any


class Hooked:
    """``inner`` with its method ``method`` replaced by ``hook(inner_method, *args)``."""

    def __init__(self, inner: Any, method: str, hook: Callable[..., Any]) -> None:
        bound = getattr(inner, method)
        self._inner = inner
        setattr(self, method, lambda *args, **kwargs: hook(bound, *args, **kwargs))

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)

"""The fingerprint of an entrant's code: part of what a resume checks (a changed
controller file is refused unless ``--restart``). Its own module: the spec's loader
runs it for in-process entrants, an isolated entrant's check runs it in that
entrant's own process (``isolation.probe``)."""

from __future__ import annotations

import hashlib
from pathlib import Path

from ..control import ControllerSpec, resolve
from ..errors import ConfigError


def code_fingerprint(ref: ControllerSpec) -> str:
    """SHA-256 of the source file that defines the controller ``ref`` names (its class's
    module: a user's ``file.py``, a plug-in's or a built-in's module); "" when there is
    none to read. A bundled controller in rooms (a subpackage of
    ``soccer_sim.controllers``, as the default AI is) is all its package's sources: the
    SHA-256 of each one's name and SHA-256. A parameter naming another controller (a
    ``law``) is not followed."""
    import inspect
    import sys

    try:
        factory = resolve(ref.name).factory
        source = inspect.getsourcefile(factory)
        if not source:
            return ""
        module = sys.modules.get(getattr(factory, "__module__", ""))
        package = getattr(module, "__package__", None) or ""
        if not package.startswith("soccer_sim.controllers."):
            return hashlib.sha256(Path(source).read_bytes()).hexdigest()
        folder = Path(source).parent
        rooms = hashlib.sha256()
        for path in sorted(folder.rglob("*.py")):
            rooms.update(f"{path.relative_to(folder).as_posix()}\0".encode())
            rooms.update(hashlib.sha256(path.read_bytes()).digest())
        return rooms.hexdigest()
    except (TypeError, OSError, ConfigError):
        return ""


__all__ = ["code_fingerprint"]

"""Controllers that run elsewhere: the proxies a match may trust with their own budget.

A match arms an act budget around every controller it calls, and calls nothing
of a controller outside its guard. A proxy for a controller running in another
process (an isolated one) is different: its act budget is kept where the
controller runs (that process is killed past it), it takes a tick's request
ahead (``prepare``, ``prepare_reset``) so that several compute at the same time,
and what it returns was already converted there. The match gives that trust to
the classes registered here, by their exact type, and to nothing a controller
can claim about itself: an attribute such as ``bounds_itself = True`` on a
controller's own class would otherwise let it loop unbudgeted.
"""

from __future__ import annotations

from typing import Any, TypeVar

T = TypeVar("T", bound=type)

_REMOTE: set[type] = set()  # the proxy classes (exact types) of this package


def remote(cls: T) -> T:
    """Class decorator: instances of ``cls`` (exactly) are remote proxies (see above)."""
    _REMOTE.add(cls)
    return cls


def is_remote(controller: Any) -> bool:
    """Is ``controller`` an instance of a registered proxy class (not of a subclass)?"""
    return type(controller) in _REMOTE

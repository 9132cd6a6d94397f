"""The guard's quick test for the common answer, run for every robot every tick.

A plain answer (a :class:`~soccer_sim.sim.observation.Command` of three finite
floats with a kick >= 0; a team's: a plain ``dict`` of those for its own robots)
is taken as it is; anything else takes the guard's full checks
(:mod:`.guard`). The test looks at exact types only, so that nothing of a
controller's own classes runs in it: which is why it may be compiled
(``setup.py``), where the full checks, which call into whatever a controller
returned, are not.
"""

from __future__ import annotations

import math
from collections.abc import Container
from typing import Any

from ..sim.observation import Command


def plain_command(value: Any) -> bool:
    """Is ``value`` a plain :class:`Command` of finite floats with a kick >= 0?"""
    # The type is compared through a name, not as ``type(value) is Command``: mypy would
    # narrow ``value`` to a Command (a tuple of floats) and the compiled code would take
    # its items for floats without looking (an int item raised TypeError, a float
    # subclass passed). Each item is then looked at as what it is.
    kind = type(value)
    if kind is not Command or len(value) != 3:  # (vy or dribble set: checked fully)
        return False
    v = value[0]
    omega = value[1]
    kick = value[2]
    if type(v) is not float or type(omega) is not float or type(kick) is not float:
        return False
    # the sum of floats is finite only when each one is (a NaN or an infinity carries
    # through); a sum that overflows is merely sent the slow way, which accepts it
    return kick >= 0.0 and math.isfinite(v + omega + kick)


def plain_team(answer: Any, team_ids: Container[int]) -> bool:
    """Is ``answer`` a plain ``dict`` whose keys are robots of ``team_ids`` (exact ints)
    and whose values are plain commands?"""
    if type(answer) is not dict:
        return False
    for robot_id, command in answer.items():
        if type(robot_id) is not int or robot_id not in team_ids \
                or not plain_command(command):
            return False
    return True

"""A match: two teams of controllers on a field, refereed by the field's rules.

:class:`Match` plays a :class:`MatchSpec` tick by tick; :func:`play` runs one to the
end. The referee (placement, fouls, restarts and the clock) lives in
:mod:`soccer_sim.match.referee`.
"""

from .game import (
    DEFAULT_DURATION,
    Match,
    MatchResult,
    MatchSpec,
    TickRecord,
    parse_robot_ref,
    play,
)

__all__ = ["DEFAULT_DURATION", "Match", "MatchResult", "MatchSpec", "TickRecord",
           "parse_robot_ref", "play"]

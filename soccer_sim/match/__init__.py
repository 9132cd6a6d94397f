"""A match: two teams of controllers on a field, refereed by the field's rules.

:class:`Match` plays a :class:`MatchSpec` tick by tick (:mod:`.game`); :func:`play`
runs one to the end. The referee (:mod:`.referee`) applies the rules, in rooms: what it
logs (:mod:`.events`), where it puts robots and the ball (:mod:`.placement`), the
restarts (:mod:`.restarts`), one function per foul (:mod:`.fouls`) and the clock
(:mod:`.clock`).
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

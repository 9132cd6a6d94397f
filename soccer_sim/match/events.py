"""What the referee logs and the names it uses: the teams, the sides, :class:`MatchEvent`.

The bottom of :mod:`soccer_sim.match`: the placement geometry, the restarts, the fouls,
the clock and the referee itself all speak of these.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from mypy_extensions import mypyc_attr

Side = Literal["left", "right"]

TEAMS = ("blue", "yellow")
DEFENDS_DEFAULT: dict[str, Side] = {"blue": "left", "yellow": "right"}  # goal each defends
# the kinds of restart (the referee's phase from a restart until the ball is in play)
RESTART_KINDS = ("kickoff", "free_ball", "free_kick", "goal_kick", "penalty_kick")


def other_team(team: str) -> str:
    """The other team's name."""
    return "yellow" if team == "blue" else "blue"


@mypyc_attr(native_class=False)  # a plain class: copied, pickled, compared
@dataclass(frozen=True, slots=True)
class MatchEvent:
    """Something the referee decided, with the match time it happened."""

    time: float  # s
    # "kickoff", "goal", "free_ball", "free_kick", "goal_kick", "penalty_kick", "foul",
    # "ball_out", "half_time", "end" or "controller_error"
    kind: str
    # goal: the scoring team; a restart: the kicking team; foul: the offending team;
    # ball_out: the team that touched the ball last
    team: str | None = None
    side: Side | None = None  # goal: the goal the ball went into
    score: tuple[int, int] | None = None  # goal, end: (blue, yellow) after it
    position: tuple[float, float] | None = None  # a restart: the ball's spot (m)
    # controller_error: the robot whose controller failed; foul, ball_out: the robot
    robot: int | None = None
    detail: str | None = None  # controller_error, foul: what went wrong, in words
    reason: str | None = None  # foul, ball_out, restart: why (see docs/rules.md)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict without the empty fields."""
        out: dict[str, Any] = {"time": round(self.time, 6), "kind": self.kind}
        if self.team is not None:
            out["team"] = self.team
        if self.side is not None:
            out["side"] = self.side
        if self.score is not None:
            out["score"] = {"blue": self.score[0], "yellow": self.score[1]}
        if self.position is not None:
            out["position"] = [round(p, 6) for p in self.position]
        if self.robot is not None:
            out["robot"] = self.robot
        if self.detail is not None:
            out["detail"] = self.detail
        if self.reason is not None:
            out["reason"] = self.reason
        return out

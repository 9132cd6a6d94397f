"""What the score band and the HUD say, for the windows and the videos alike: the
clock, the referee's calls in words, the HUD's lines, and the view box that puts the
field under the band.

No pygame here: these are words and numbers, drawn by :mod:`.renderer`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from .transform import field_extent

if TYPE_CHECKING:
    from ..match.events import MatchEvent
    from ..match.game import Match
    from ..replay.recording import Recording
    from ..sim.field import FieldSpec

CALL_HOLD = 3.0  # s of match time a referee call stays on the HUD
_CALL_KINDS = frozenset({"goal", "foul", "ball_out", "free_kick", "goal_kick",
                         "penalty_kick", "free_ball", "half_time"})


def band_view(field: FieldSpec, size: tuple[int, int], top_px: int, bottom_px: int = 0,
              margin: int = 16, gap: int = 4) -> tuple[float, float, float, float]:
    """The view box that puts the field, as large as fits, right under a band of
    ``top_px`` px at the top of a ``size`` picture (``gap`` px between them), with
    ``bottom_px`` px kept free at the bottom (a help line). Room to spare is split
    above and below the field: the band stays only as tall as its content."""
    x0, y0, x1, y1 = field_extent(field)
    width, height = size
    top = max(0, top_px + gap - margin)  # the band replaces the top margin
    scale = min((width - 2 * margin) / (x1 - x0),
                (height - 2 * margin - top - bottom_px) / (y1 - y0))
    if scale <= 0:
        raise ValueError(f"size {size} leaves no room for the field under the HUD")
    spare = height - 2 * margin - top - bottom_px - scale * (y1 - y0)
    return (x0, y0 - (bottom_px + spare / 2) / scale, x1, y1 + (top + spare / 2) / scale)


def clock_text(time: float, duration: float, *, half: int = 1, halves: int = 1,
               speed: float | None = None) -> str:
    """The clock on the score row: match time / the match's duration (the referee's:
    halves × their length when the rules set one), the half when there are several,
    the speed in a window."""
    text = f"{time:5.1f} / {duration:.0f} s"
    if halves > 1:
        text = f"half {half}/{halves}   " + text
    if speed is not None:
        text += f"   x{speed:g}"
    return text


def _field(event: MatchEvent | Mapping[str, Any], name: str) -> Any:
    return event.get(name) if isinstance(event, Mapping) else getattr(event, name)


def _team_ids(teams: Mapping[str, Sequence[int]] | Sequence[str]) -> dict[str, list[int]]:
    if isinstance(teams, Mapping):
        return {team: list(ids) for team, ids in teams.items()}
    ids: dict[str, list[int]] = {}
    for robot_id, team in enumerate(teams):
        ids.setdefault(team, []).append(robot_id)
    return ids


def call_label(event: MatchEvent | Mapping[str, Any],
               teams: Mapping[str, Sequence[int]] | Sequence[str]) -> str:
    """One referee call in words: ``"FOUL yellow 1: robot in goal"``, ``"FREE KICK
    blue"``. Robots are named by team index, as on the HUD."""
    kind = str(_field(event, "kind"))
    team = _field(event, "team")
    reason = _field(event, "reason")
    words = kind.replace("_", " ").upper()
    if kind == "foul":
        robot = _field(event, "robot")
        who = team or ""
        if robot is not None and team is not None:
            members = _team_ids(teams).get(team, [])
            who = f"{team} {members.index(robot)}" if robot in members else team
        return f"FOUL {who}: {str(reason or '?').replace('_', ' ')}".replace("  ", " ")
    if kind == "ball_out":
        return f"OUT over the {str(reason or '?').replace('_', ' ')}"
    if kind == "penalty_kick":
        words = "PENALTY"
    return f"{words} {team}" if team else words


def call_text(events: Sequence[MatchEvent | Mapping[str, Any]], now: float,
              teams: Mapping[str, Sequence[int]] | Sequence[str],
              hold: float = CALL_HOLD) -> str | None:
    """The referee's latest calls (fouls, ball out, restarts, goals, half time) of the
    last ``hold`` s before ``now``, at most three, oldest first; None when there is none."""
    found: list[str] = []
    for event in reversed(events):
        t = float(_field(event, "time"))
        if t > now + 1e-9:
            continue  # a replay's later events
        if t < now - hold - 1e-9:
            break
        if _field(event, "kind") in _CALL_KINDS:
            found.append(call_label(event, teams))
            if len(found) == 3:
                break
    return "  >  ".join(reversed(found)) if found else None


def match_hud(score: dict[str, int], time: float, duration: float,
              controllers: dict[str, str], *, selected: str | None = None,
              speed: float = 1.0, paused: bool = False, finished: bool = False,
              benched: Sequence[str] = ()) -> list[str]:
    """The HUD's lines: score, clock, controllers, selected robot, benched robots
    (whose controller failed), state."""
    lines = [f"BLUE {score['blue']} - {score['yellow']} YELLOW",
             f"{time:6.1f} / {duration:.0f} s   x{speed:g}",
             f"blue: {controllers['blue']}   yellow: {controllers['yellow']}"]
    if selected:
        lines.append(f"you: {selected}")
    if benched:
        lines.append("benched (controller error): " + ", ".join(benched))
    if finished:
        lines.append("FULL TIME  (R restart, Esc quit)")
    elif paused:
        lines.append("PAUSED  (N step, Space resume)")
    return lines


def benched_labels(benched: dict[int, float], teams: dict[str, list[int]] | Sequence[str],
                   now: float) -> list[str]:
    """HUD labels of the robots benched by ``now``: ``"blue 0 at 1.0 s"`` (team index).

    ``teams`` is either team name -> robot ids or the team of each robot id.
    """
    if isinstance(teams, dict):
        ids = teams
    else:
        ids = {}
        for robot_id, team in enumerate(teams):
            ids.setdefault(team, []).append(robot_id)
    out = []
    for robot_id, t in sorted(benched.items()):
        if t <= now + 1e-9:
            team = next(name for name, members in ids.items() if robot_id in members)
            out.append(f"{team} {ids[team].index(robot_id)} at {t:.1f} s")
    return out


def match_clock(match: Match, speed: float | None = None) -> str:
    """The clock of a match now: its referee's duration and half."""
    ref = match.referee
    return clock_text(match.time, ref.duration, half=ref.half,
                      halves=ref.rules.halves.count, speed=speed)


def recording_clock(rec: Recording, k: int, speed: float | None = None) -> str:
    """The clock of a recording at tick ``k``: its rules' duration and half."""
    halves = rec.spec.rules_for(rec.field_spec).halves
    duration = halves.count * halves.length if halves.length is not None \
        else rec.spec.duration
    now = float(rec.times[k])
    half = 1 + sum(1 for e in rec.meta.get("events", [])
                   if e.get("kind") == "half_time" and float(e["time"]) <= now + 1e-9)
    return clock_text(now, duration, half=min(half, halves.count), halves=halves.count,
                      speed=speed)

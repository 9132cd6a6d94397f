"""Playing one game (in a worker): a drill run or a match leg, into a result record.

A record is a JSON-ready dict; everything in it but ``wall_time`` is a
function of (spec digest, game id). A controller failure (a raise, a
non-finite or malformed command, an act over its time budget) forfeits the
game: a drill run fails, a match stops at the first failure and the team at
fault loses. The reason is recorded with the controller's file:line.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..analysis import TraceCollector, analyze
from ..control import ControllerCrash, ControllerSpec
from ..control.output import CappedLog, ControllerLogs
from ..drill.run import run_drill
from ..drill.spec import Drill
from ..errors import ReportedFailure
from ..match.game import Match, MatchSpec
from .isolation import ProcessController
from .schedule import Game
from .spec import MAX_ANALYSED, Tournament, entrant_isolated, entrant_kind, family_drill


def game_drill(tournament: Tournament, game: Game) -> Drill:
    """The drill a drill game runs."""
    event = tournament.spec.events.drills[game.event]
    if event.drill is not None:
        return tournament.drills[event.drill]
    return family_drill(tournament, game.event, game.seed)


def _isolated_robot(budget: float, ref: ControllerSpec, defaults: dict[str, Any],
                    setup_timeout: float, log: CappedLog) -> ProcessController:
    return ProcessController(ref, mode="robot", budget=budget, defaults=defaults,
                             setup_timeout=setup_timeout, log=log)


def play_drill(tournament: Tournament, game: Game, *, strict: bool = False,
               logs: ControllerLogs | None = None) -> dict[str, Any]:
    """One entrant's run of one drill on the game's seed; what the controller prints goes
    to ``logs[entrant]`` (capped, in memory when None)."""
    spec = tournament.spec
    logs = logs if logs is not None else ControllerLogs()
    name = game.entrants[0]
    drill = game_drill(tournament, game)
    isolated = entrant_isolated(spec, name)
    made: list[ProcessController] = []

    def make(ref: ControllerSpec, defaults: dict[str, Any]) -> ProcessController:
        try:
            proxy = _isolated_robot(spec.act_timeout, ref, defaults, spec.setup_timeout,
                                    logs[name])
        except ReportedFailure as exc:  # its __init__ failed in the child
            raise ControllerCrash(ref.label, "__init__", exc.failure) from None
        made.append(proxy)
        return proxy

    try:
        result = run_drill(drill, seed=game.seed, controller=spec.entrants[name], strict=strict,
                           act_timeout=None if isolated else spec.act_timeout,
                           make_controller=make if isolated else None,
                           setup_timeout=spec.setup_timeout,
                           log=None if isolated else logs[name])
    finally:
        for proxy in made:
            proxy.close()
        logs.close()
    return {
        "kind": "drill", "event": game.event, "round": game.round, "seed": game.seed,
        "entrant": name, "drill": drill.name, "success": result.success,
        "intercept_time": result.intercept_time, "path_length": result.path_length,
        "min_distance": result.min_distance, "duration": result.duration,
        "forfeit": result.controller_error,
    }


def match_spec(tournament: Tournament, game: Game) -> MatchSpec:
    """The match a match game plays."""
    spec = tournament.spec
    event = spec.events.matches[game.event]
    blue, yellow = game.entrants
    return MatchSpec(field=event.field, team_size=event.team_size,
                     blue=spec.entrants[blue], yellow=spec.entrants[yellow],
                     duration=event.duration, seed=game.seed)


@contextmanager
def game_match(tournament: Tournament, game: Game, *, strict: bool = False,
               logs: ControllerLogs | None = None) -> Iterator[Match]:
    """The match a match game plays, built as the tournament builds it: each team whose
    entrant is isolated (``entrant_isolated``) plays from a process of its own, stopped
    and closed when the block ends; the others in-process, with the spec's budgets. What
    each team's controller prints goes to ``logs[team]``."""
    spec = tournament.spec
    logs = logs if logs is not None else ControllerLogs()
    event = spec.events.matches[game.event]
    proxies: dict[int | str, Any] = {}
    try:
        for team, name in zip(("blue", "yellow"), game.entrants, strict=True):
            if entrant_isolated(spec, name):
                ref = spec.entrants[name]
                mode = "team" if entrant_kind(tournament, name) == "team" else "robots"
                # not waited for: the teams' processes build their controllers while
                # this one builds the match, until its first reset (a failed __init__
                # fails that reset, as an __init__ failure)
                proxies[team] = ProcessController(ref, mode=mode, budget=spec.act_timeout,
                                                  setup_timeout=spec.setup_timeout,
                                                  log=logs[team], wait=False)
        # (an isolated team's acts are bounded in its process; the budget is per call, so
        # an in-process team keeps its own)
        yield Match(match_spec(tournament, game), field_spec=tournament.fields[event.field],
                    strict=strict, act_timeout=None if len(proxies) == 2 else spec.act_timeout,
                    controllers=proxies or None, setup_timeout=spec.setup_timeout,
                    logs=logs)
    finally:
        for proxy in proxies.values():  # (all killed, then waited for)
            getattr(proxy, "stop", lambda: None)()
        for proxy in proxies.values():
            proxy.close()
        logs.close()


def play_match(tournament: Tournament, game: Game, *, strict: bool = False,
               logs: ControllerLogs | None = None) -> dict[str, Any]:
    """One match leg; it stops at the first controller failure (a forfeit). What each
    team's controller prints goes to ``logs[team]`` (capped, in memory when None)."""
    event = tournament.spec.events.matches[game.event]
    blue, yellow = game.entrants
    with game_match(tournament, game, strict=strict, logs=logs) as match:
        # the play statistics come from the same analysis `soccer-sim analyze` runs, on
        # the states a recorder would keep (about 0.5 KB a tick for 3 v 3, 2 KB for 11 v 11:
        # hence the duration cap)
        collector = (TraceCollector(match)
                     if event.analysis and event.duration <= MAX_ANALYSED else None)
        forfeit: dict[str, Any] | None = None
        errors = [e for e in match.events if e.kind == "controller_error"]
        while not match.finished and not errors:
            errors = [e for e in match.step() if e.kind == "controller_error"]
        play = None if collector is None else play_stats(collector)
    if errors:
        teams = sorted({e.team for e in errors if e.team})
        team = teams[0] if len(teams) == 1 else "both"
        forfeit = {"team": team, "time": errors[0].time,
                   "entrant": {"blue": blue, "yellow": yellow}.get(team),
                   "reason": errors[0].detail}
    return {
        "kind": "match", "event": game.event, "round": game.round, "leg": game.leg,
        "seed": game.seed, "blue": blue, "yellow": yellow,
        "score": [match.score["blue"], match.score["yellow"]],
        "time": match.time, "forfeit": forfeit,
        **({} if play is None else {"play": play}),
    }


def play_stats(collector: TraceCollector) -> dict[str, dict[str, float | int]]:
    """Each team's possession share (last touch, see docs/analysis.md), shots, shots on
    target and fouls over the match so far: the ``play`` of a match record."""
    teams = analyze(collector.trace()).teams
    return {team: {"possession": round(teams[team].possession, 6),
                   "shots": teams[team].shots, "on_target": teams[team].on_target,
                   "fouls": teams[team].fouls} for team in ("blue", "yellow")}


def play_game(tournament: Tournament, game: Game, *, strict: bool = False,
              logs: str | Path | None = None) -> dict[str, Any]:
    """Play one game; the record starts with its id and the spec digest. What the
    controllers print goes to ``logs/<game id>-<team or entrant>.log`` (made only when
    one prints, capped at 1 MB; kept in memory and dropped when ``logs`` is None)."""
    start = time.perf_counter()
    run = play_drill if game.kind == "drill" else play_match
    record = {"game": game.id, "digest": tournament.digest,
              **run(tournament, game, strict=strict,
                    logs=ControllerLogs(logs, prefix=f"{game.id}-"))}
    record["wall_time"] = round(time.perf_counter() - start, 6)  # s; the one unfixed field
    return record


__all__ = ["game_drill", "match_spec", "play_drill", "play_game", "play_match",
           "play_stats"]

"""At the opponents' kickoff the default AI's striker stands beside a chasers' train."""

from __future__ import annotations

import math

from soccer_sim.match.game import Match, MatchSpec


def _closest_to_ball(opponent: str, seed: int, seconds: float = 0.6,
                     modes_from: float = 0.0) -> tuple[float, set[str]]:
    """Blue (default AI) against ``opponent``, yellow kicking off: how near the ball its
    striker at the kickoff comes in the first ``seconds`` (m), and every mode a blue
    robot played from ``modes_from`` (s) on."""
    m = Match(MatchSpec(blue="default_ai", yellow=opponent, duration=10.0, seed=seed))
    assert m.referee.last_restart is not None and m.referee.last_restart.team == "yellow"
    blue = m.team_controllers["blue"]
    m.step()
    striker = next(i for i, role in blue.roles.items() if role == "striker")
    closest, modes = math.inf, set()
    while m.time < seconds:
        m.step()
        b, r = m.world.ball_state(), m.world.robot_state(striker)
        closest = min(closest, math.hypot(r.x - b.x, r.y - b.y))
        if m.time >= modes_from:
            modes.update(p.mode for p in blue.players.values())
    return closest, modes


def test_striker_stands_beside_the_train_at_their_kickoff() -> None:
    # Three pure-pursuit chasers push the ball from the centre spot straight at our
    # goal. A striker in the ball's path only glances it off its corner into our
    # corner (measured before: within 0.058-0.070 m of the ball on every one of these
    # seeds, in contact); beside the path it stays 0.087-0.097 m away.
    for seed in (0, 2, 3, 4, 5):
        closest, modes = _closest_to_ball("pure_pursuit", seed)
        assert "aside" in modes, (seed, modes)
        assert closest > 0.08, (seed, closest)


def test_no_standing_aside_from_a_still_kicker() -> None:
    # An idle team's kicker stands at the ball and pushes nothing: the striker steps
    # aside only for the first 0.02 s (before any chaser would be seen moving), then
    # plays the ball.
    closest, modes = _closest_to_ball("idle", 0, modes_from=0.1)
    assert "aside" not in modes, modes
    assert closest < 0.08, closest

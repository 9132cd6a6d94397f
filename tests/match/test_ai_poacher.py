"""With the ball near the goal it attacks and nobody keeping that goal, the default AI's
support waits in front of the middle of the goal mouth (a poacher)."""

from __future__ import annotations

import math

from soccer_sim.match.game import Match, MatchSpec

_SPOT = (0.75 - 0.1, 0.0)  # m: 0.1 m in front of the middle of yellow's goal mouth (vss)


def _support_path(keeper_at_goal: bool) -> tuple[float, set[str], float]:
    """Blue (default AI) attacks the right goal; the ball rests 0.25 m from that goal
    line by the top wall (its striker, behind it, takes more than 1.2 s to bring it
    round to the mouth) and blue's second field player is in the middle of yellow's
    half. Yellow is idle: far away in blue's half, or (with
    ``keeper_at_goal``) one of it on its goal line in front of the mouth. Over 1.2 s:
    how near the poacher's spot the second field player came, the modes it played,
    and the ball's largest distance from yellow's goal line (m)."""
    m = Match(MatchSpec(blue="default_ai", yellow="idle", duration=10.0, seed=0))
    assert m.referee.defends["blue"] == "left"
    world = m.world
    striker, keeper, other = m.teams["blue"]
    world.place_robot(keeper, (-0.75 + 0.0405, 0.0, math.pi / 2))
    world.place_robot(striker, (0.38, 0.6, 0.0))
    world.place_robot(other, (0.15, -0.25, 0.0))
    for k, rid in enumerate(m.teams["yellow"]):
        world.place_robot(rid, (-0.55, -0.5 + 0.2 * k, 0.0))
    if keeper_at_goal:
        world.place_robot(m.teams["yellow"][1], (0.75 - 0.0575, 0.0, math.pi / 2))
    world.place_ball((0.5, 0.6), (0.0, 0.0))
    blue = m.team_controllers["blue"]
    closest, modes, ball_out = math.inf, set(), 0.0
    while m.time < 1.2:
        m.step()
        r, b = world.robot_state(other), world.ball_state()
        ball_out = max(ball_out, 0.75 - b.x)
        if blue.roles.get(other) == "support":
            modes.add(blue.players[other].mode)
            closest = min(closest, math.hypot(r.x - _SPOT[0], r.y - _SPOT[1]))
    assert not m.score["blue"] and not m.score["yellow"]  # the scene held: no goal
    return closest, modes, ball_out


def test_support_waits_in_front_of_an_unkept_goal() -> None:
    closest, modes, ball_out = _support_path(keeper_at_goal=False)
    assert ball_out < 0.5  # the ball stayed near their goal all along
    assert "poach" in modes, modes
    # Ahead of the ball on the far side (the spot before) would be 0.33 m away.
    assert closest < 0.03, closest


def test_no_poacher_in_front_of_a_keeper() -> None:
    # A robot on the goal line keeps that goal: a poacher there would only stand in our
    # own shots' way (and could push their keeper), so the support plays as before.
    closest, modes, _ = _support_path(keeper_at_goal=True)
    assert "poach" not in modes, modes
    assert closest > 0.2, closest

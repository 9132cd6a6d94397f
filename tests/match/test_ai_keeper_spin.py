"""The default AI's keeper against a ball squeezed along its end wall beside the mouth.

A train of chasers pushing the ball along our end wall toward the goal mouth wins
any head-on shove with the keeper at the post; the keeper stands and spins instead,
its side sweeping the ball off the wall into the field (``_squeezed`` in team_ai).
A lone opponent there is met as before.
"""

from __future__ import annotations

import pytest

import soccer_sim.controllers.team_ai as team_ai
from soccer_sim.control import make_controller
from soccer_sim.match import Match, MatchSpec


def _squeeze(chasers: int, side: float) -> tuple[float | None, float, int]:
    """Blue's keeper (the default AI) at its left post on the ``side`` (+1: +y) of the
    mouth, facing along its line; the ball on the end wall just beyond it (0.25 m
    off the centre line); ``chasers`` yellow pure pursuit chasers at rest in a line
    behind the ball along the wall, the first 0.1 m from it. Blue's field players
    idle far away. Plays up to 3 s: (time of the goal or None, the ball's greatest
    distance from the end wall m, ticks the keeper spun)."""
    m = Match(MatchSpec(blue="default_ai", yellow="pure_pursuit", duration=10.0, seed=0),
              controllers={0: make_controller("idle"), 2: make_controller("idle")})
    assert m.referee.defends["blue"] == "left"
    f = m.field
    x0, _, x1, _ = f.bounds
    keeper = m.teams["blue"][1]
    m.world.place_robot(keeper, (x0 + 0.0405, side * 0.1625, side * 1.5708))
    m.world.place_robot(m.teams["blue"][0], (x1 - 0.3, 0.4, 0.0))
    m.world.place_robot(m.teams["blue"][2], (x1 - 0.3, -0.4, 0.0))
    for k, rid in enumerate(m.teams["yellow"]):
        if k < chasers:
            m.world.place_robot(rid, (x0 + 0.045, side * (0.35 + 0.08 * k), -side * 1.5708))
        else:
            m.world.place_robot(rid, (x1 - 0.2, -side * 0.5, 0.0))
    m.world.place_ball((x0 + f.ball.radius + 0.001, side * 0.25), (0.0, 0.0))
    player = m.team_controllers["blue"].players[keeper]  # type: ignore[attr-defined]
    out, spun = 0.0, 0
    for _ in range(3 * 60):
        events = m.step()
        if any(e.kind == "goal" for e in events):
            return m.time, out, spun
        out = max(out, m.world.ball_state().x - x0)
        spun += player.mode == "spin_clear"
    return None, out, spun


@pytest.mark.parametrize("side", [1.0, -1.0])
@pytest.mark.parametrize("chasers", [2, 3])
def test_keeper_spins_a_squeezed_ball_off_its_end_wall(chasers: int, side: float) -> None:
    goal, out, spun = _squeeze(chasers, side)
    assert goal is None, f"goal after {goal:.2f} s"
    assert spun > 0
    assert out > 0.15, out  # swept out into the field, past the goal area's depth


def test_without_the_spin_the_squeezed_ball_goes_in(monkeypatch: pytest.MonkeyPatch) -> None:
    # The same scenes with the squeeze never recognised (no opponent is near enough to
    # press): the keeper pushes back along the wall, as before, and loses every time.
    monkeypatch.setattr(team_ai, "_SPIN_PRESS", 0.0)
    for chasers in (2, 3):
        goal, _, spun = _squeeze(chasers, 1.0)
        assert spun == 0
        assert goal is not None and goal < 1.0, (chasers, goal)


def test_a_lone_opponent_is_not_a_train() -> None:
    # One chaser (or an AI's striker dribbling along the wall) is met with the push back
    # at the post: spinning against a lone dribbler lost goals to main's AI.
    for side in (1.0, -1.0):
        _, _, spun = _squeeze(1, side)
        assert spun == 0

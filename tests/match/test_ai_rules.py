"""The default AI keeps the rules it can break: the goal area is its keeper's alone."""

from __future__ import annotations

from soccer_sim.control import make_controller
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.sim.rules import goal_area_box, in_box


def _scene(ball: tuple[float, float]) -> tuple[Match, tuple[float, float, float, float]]:
    """Blue (default AI) defends the left goal, the ball resting at ``ball`` inside
    blue's goal area and the two blue field players just outside it; blue's keeper
    stands still on its line (so the ball stays in the area), and so does yellow,
    far away."""
    m = Match(MatchSpec(blue="default_ai", yellow="idle", duration=10.0, seed=0),
              controllers={1: make_controller("idle")})
    assert m.referee.defends["blue"] == "left"
    f = m.field
    x0, y0, x1, _ = f.bounds
    assert f.markings.goal_area is not None
    box = goal_area_box(f.bounds, f.center[1], f.markings.goal_area, "left")
    keeper, a, b = m.teams["blue"][1], m.teams["blue"][0], m.teams["blue"][2]
    m.world.place_robot(keeper, (x0 + 0.045, f.center[1], 1.57))
    m.world.place_robot(a, (box[2] + 0.25, ball[1], 3.14))  # in front, facing the ball
    m.world.place_robot(b, (box[2] + 0.35, -ball[1], 3.14))
    for k, rid in enumerate(m.teams["yellow"]):
        m.world.place_robot(rid, (x1 - 0.2, y0 + 0.2 + 0.3 * k, 3.14))
    m.world.place_ball(ball, (0.0, 0.0))
    return m, box


def test_field_players_stay_out_of_their_own_area_while_the_ball_is_in_it() -> None:
    # The ball rests inside the area beside the goal mouth: only the keeper may go in
    # for it (here it does not, so the ball stays there).
    m, box = _scene((-0.75 + 0.07, 0.27))
    keeper = m.teams["blue"][1]
    field_players = [i for i in m.teams["blue"] if i != keeper]
    closest, inside_since, longest = 1.0, {i: -1.0 for i in field_players}, 0.0
    for _ in range(3 * 60):  # 3 s, longer than the foul's 2 s
        m.step()
        for i in field_players:
            r = m.world.robot_state(i)
            if in_box(box, r.x, r.y):
                # (cutting a corner of the area on the way is no foul; staying is)
                if inside_since[i] < 0:
                    inside_since[i] = m.time
                longest = max(longest, m.time - inside_since[i])
            else:
                inside_since[i] = -1.0
            dx = max(box[0] - r.x, 0.0, r.x - box[2])
            dy = max(box[1] - r.y, 0.0, r.y - box[3])
            closest = min(closest, (dx * dx + dy * dy) ** 0.5)
    assert longest < 0.25, longest  # the referee's limit is 2 s
    assert m.world.ball_state().x < box[2]  # the ball stayed in the area all along
    # They are not idle: one waits at the edge of the area for the ball to come out.
    assert closest < 0.05, closest
    assert not [e for e in m.events if e.kind == "foul"]


def test_a_field_player_inside_its_own_area_leaves_it() -> None:
    # Put the striker inside the area next to its keeper (as a shove would): it must be
    # out before the referee's 2 s are up.
    m, box = _scene((-0.75 + 0.07, 0.27))
    striker = m.teams["blue"][0]
    m.world.place_robot(striker, (box[0] + 0.09, 0.12, 0.0))
    out_at = None
    for _ in range(2 * 60):
        m.step()
        r = m.world.robot_state(striker)
        if out_at is None and not in_box(box, r.x, r.y):
            out_at = m.time
    assert out_at is not None and out_at < 1.0, out_at
    assert not [e for e in m.events if e.reason == "defenders_in_area"]

"""Referee rules on the real pymunk world: goals, kickoffs, free balls, the clock."""

from __future__ import annotations

import math

import pytest

from soccer_sim.match.events import DEFENDS_DEFAULT
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.match.placement import free_ball_spot, kickoff_positions, placement_problems
from soccer_sim.sim.field import load_field
from soccer_sim.sim.observation import Command


def idle(match: Match) -> dict[int, Command]:
    return {i: Command() for i in match.world.robot_ids}


def scripted(**kw: object) -> Match:
    return Match(MatchSpec(**kw), scripted=True)  # type: ignore[arg-type]


def robot_poses(match: Match) -> dict[int, tuple[float, float, float]]:
    w = match.world
    return {i: (s.x, s.y, s.theta) for i in w.robot_ids for s in (w.robot_state(i),)}


def test_goal_counts_once_and_conceding_team_kicks_off() -> None:
    m = scripted(duration=20.0)
    x1 = m.field.bounds[2]
    # A shot from just in front of the right goal, straight in, between the robots.
    m.world.place_ball((x1 - 0.15, 0.15), (2.0, 0.0))
    goals = []
    for _ in range(int(3.0 / m.spec.control_dt)):
        goals += [e for e in m.step(idle(m)) if e.kind == "goal"]
    assert len(goals) == 1
    assert goals[0].team == "blue" and goals[0].side == "right"
    assert m.score == {"blue": 1, "yellow": 0}
    kickoffs = [e for e in m.events if e.kind == "kickoff"]
    assert kickoffs[-1].team == "yellow" and kickoffs[-1].time >= goals[0].time
    # The restart put the ball back on the centre spot.
    assert math.hypot(*m.world.ball_state().position) < 1e-9


def test_own_goal_scores_for_the_other_team() -> None:
    m = scripted(duration=5.0)
    x0 = m.field.bounds[0]
    m.world.place_ball((x0 + 0.15, -0.15), (-2.0, 0.0))
    for _ in range(120):
        m.step(idle(m))
    assert m.score == {"blue": 0, "yellow": 1}
    assert [e.side for e in m.events if e.kind == "goal"] == ["left"]


def test_ball_on_the_line_is_not_a_goal() -> None:
    m = scripted(duration=5.0)
    x1 = m.field.bounds[2]
    # Centre on the goal line, at rest: most of it has not crossed.
    m.world.place_ball((x1 + 0.0, 0.0))
    for _ in range(60):
        m.step(idle(m))
    assert m.score == {"blue": 0, "yellow": 0}
    # Pushed slowly on, it counts once it is wholly over.
    m.world.place_ball((x1 + 0.0, 0.0), (0.3, 0.0))
    for _ in range(60):
        m.step(idle(m))
    assert m.score == {"blue": 1, "yellow": 0}


@pytest.mark.parametrize("field_name,sizes", [("vss", [1, 2, 3, 4, 5]), ("ssl", [6, 11])])
def test_kickoff_positions_are_legal(field_name: str, sizes: list[int]) -> None:
    field = load_field(field_name)
    for n in sizes:
        for kicking in ("blue", "yellow"):
            poses = kickoff_positions(field, n, DEFENDS_DEFAULT, kicking)
            flat: dict[int, tuple[float, float, float]] = {}
            teams: dict[int, str] = {}
            for team in ("blue", "yellow"):
                for p in poses[team]:
                    rid = len(flat)
                    flat[rid] = p
                    teams[rid] = team
            assert placement_problems(field, flat, field.center, teams, DEFENDS_DEFAULT,
                                      kicking) == [], (n, kicking)
            # The kicker stands right behind the ball on its own side.
            kx, ky, _ = poses[kicking][0]
            own = -1.0 if DEFENDS_DEFAULT[kicking] == "left" else 1.0
            assert kx * own > 0 and abs(ky) < 1e-9
            assert math.hypot(kx, ky) < field.markings.center_circle_radius


def test_restarts_in_a_running_match_are_legal() -> None:
    # Jitter comes from the seed: check the placed (jittered) robots in real worlds.
    for seed in range(4):
        m = scripted(seed=seed, duration=5.0)
        ref = m.referee
        for team in ("blue", "yellow"):
            ref.kickoff(team)
            assert placement_problems(m.field, robot_poses(m), m.world.ball_state().position,
                                      ref.team_of, ref.defends, team) == []


def test_seeds_change_the_kickoff() -> None:
    a = scripted(seed=1).world.state_hash()
    b = scripted(seed=2).world.state_hash()
    assert a != b
    assert scripted(seed=1).world.state_hash() == a


def test_free_ball_when_the_ball_is_stuck() -> None:
    m = scripted(duration=10.0, stuck_time=2.0)
    _, y0, x1, _ = m.field.bounds
    stuck = (x1 - 0.2, y0 + 0.1)  # the bottom-right quarter
    m.world.place_ball(stuck)
    events = []
    for _ in range(int(1.9 / m.spec.control_dt)):
        events += m.step(idle(m))
    assert not [e for e in events if e.kind == "free_ball"]
    for _ in range(int(0.3 / m.spec.control_dt)):
        events += m.step(idle(m))
    fb = [e for e in events if e.kind == "free_ball"]
    assert len(fb) == 1
    spot = free_ball_spot(m.field, stuck)
    assert spot[0] > 0 and spot[1] < 0  # the mark of the ball's own quarter
    assert fb[0].position == spot
    assert m.world.ball_state().position == pytest.approx(spot)
    assert placement_problems(m.field, robot_poses(m), spot) == []
    # One robot of each team faces the ball from its own side, clear of the ball.
    poses = robot_poses(m)
    for team, own in (("blue", -1.0), ("yellow", 1.0)):
        near = min(math.hypot(poses[i][0] - spot[0], poses[i][1] - spot[1])
                   for i in m.teams[team])
        xs = [poses[i][0] - spot[0] for i in m.teams[team]
              if math.hypot(poses[i][0] - spot[0], poses[i][1] - spot[1]) == near]
        assert xs[0] * own > 0
        assert near > m.field.robot.radius + m.field.ball.radius


def test_clock_ends_the_match() -> None:
    m = scripted(duration=1.5)
    n = 0
    while not m.finished:
        m.step(idle(m))
        n += 1
    assert n == round(1.5 / m.spec.control_dt)
    assert m.events[-1].kind == "end" and m.events[-1].time == pytest.approx(1.5)
    assert m.step(idle(m)) == []  # nothing happens after the end


def test_placement_checker_catches_illegal_kickoffs() -> None:
    field = load_field("vss")
    poses = kickoff_positions(field, 3, DEFENDS_DEFAULT, "blue")
    flat = {i: p for i, p in enumerate(poses["blue"] + poses["yellow"])}
    teams = {i: ("blue" if i < 3 else "yellow") for i in flat}

    def problems(**moved: tuple[float, float, float]) -> list[str]:
        trial = {**flat, **{int(k[1:]): v for k, v in moved.items()}}
        return placement_problems(field, trial, field.center, teams, DEFENDS_DEFAULT, "blue")

    assert problems() == []
    th = flat[2][2]
    assert any("overlap" in p for p in problems(r2=(flat[1][0] + 0.05, flat[1][1], th)))
    assert any("own half" in p for p in problems(r2=(0.3, 0.3, th)))
    assert any("centre circle" in p for p in problems(r4=(0.12, 0.0, th)))  # a yellow robot
    assert any("inside the field" in p for p in problems(r2=(-0.74, 0.6, th)))  # corner
    assert any("overlaps the ball" in p for p in problems(r0=(-0.03, 0.0, 0.0)))

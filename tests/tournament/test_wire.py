"""An isolated controller's per-tick wire (tournament/wire.py): what the game's process
writes into the shared block, the child reads back as the very observations, and the
commands the child writes, the game's process reads back as the very commands."""

from __future__ import annotations

import math
import mmap

import pytest

from soccer_sim.match import Match, MatchSpec
from soccer_sim.sim.observation import Command, Observation, PointTarget, RobotState
from soccer_sim.tournament import wire


@pytest.fixture(scope="module")
def team() -> tuple[Observation, ...]:
    """The blue team's observations of a real match, a second in."""
    match = Match(MatchSpec(duration=5, team_size=3))
    for _ in range(60):
        match.step()
    observations = match.observations()
    return tuple(observations[i] for i in match.teams["blue"])


def _block(team: tuple[Observation, ...]) -> tuple[mmap.mmap, int]:
    size, answer_at = wire.layout(len(team[0].robots), len(team))
    return mmap.mmap(-1, size), answer_at


def _round_trip(team: tuple[Observation, ...]) -> tuple[int, tuple[Observation, ...]]:
    block, _ = _block(team)
    writer = wire.StateWriter()
    writer.told(team)
    reader = wire.StateReader(team)
    flags, update = writer.write(block, team)
    if update is not None:
        reader.update(*update)
    return flags, reader.read(block, flags)


def test_a_team_seeing_one_world_crosses_in_one_block(team: tuple[Observation, ...]) -> None:
    flags, read = _round_trip(team)
    assert flags == wire.ACT  # one block for all, no targets
    assert read == team  # every field, bit for bit (doubles carry floats exactly)
    assert read[0].robots is read[1].robots  # one world rebuilt once, as the match does
    assert all(type(r) is RobotState for r in read[0].robots)


def test_each_robot_seeing_its_own_world_crosses_in_its_own_block(
        team: tuple[Observation, ...]) -> None:
    # imperfect sensing: every robot is handed a world of its own
    worlds: list[Observation] = []
    for k, o in enumerate(team):
        robots = tuple(r._replace(theta=r.theta - 0.1 * k) for r in o.robots)
        worlds.append(o._replace(ball=o.ball._replace(x=o.ball.x + 0.01 * k), robots=robots,
                              me=robots[o.robots.index(o.me)]))
    own = tuple(worlds)
    flags, read = _round_trip(own)
    assert flags == wire.ACT | wire.PER_ROBOT
    assert read == own and read[1].ball.x == own[1].ball.x != own[0].ball.x


def test_point_targets_cross_in_the_block_and_others_when_they_change(
        team: tuple[Observation, ...]) -> None:
    targets = tuple(o._replace(target=PointTarget(1.0 + k, -0.5, 0.25, math.pi))
                    for k, o in enumerate(team))
    flags, read = _round_trip(targets)
    assert flags == wire.ACT | wire.TARGETS | wire.PER_ROBOT  # each its own target
    assert read == targets and [o.target for o in read] == [o.target for o in targets]
    # a target of another kind crosses pickled, once, when it changes
    block, _ = _block(team)
    writer, reader = wire.StateWriter(), wire.StateReader(team)
    writer.told(team)
    other = tuple(o._replace(target=("a", k)) for k, o in enumerate(team))  # type: ignore[arg-type]
    flags, update = writer.write(block, other)
    assert flags == wire.ACT and update is not None and update[2] == (("a", 0), ("a", 1),
                                                                      ("a", 2))
    reader.update(*update)
    assert reader.read(block, flags) == other
    assert writer.write(block, other)[1] is None  # unchanged: nothing more to tell


def test_a_new_match_info_is_told_and_the_same_one_is_not(
        team: tuple[Observation, ...]) -> None:
    block, _ = _block(team)
    writer, reader = wire.StateWriter(), wire.StateReader(team)
    writer.told(team)
    assert writer.write(block, team)[1] is None
    infos = [o.match for o in team]
    assert all(info is not None for info in infos)
    scored = tuple(o._replace(match=info._replace(score=(1, 0)))  # type: ignore[union-attr]
                   for o, info in zip(team, infos, strict=True))
    flags, update = writer.write(block, scored)
    assert update is not None and update[0] is None and update[2] is None
    reader.update(*update)
    assert reader.read(block, flags) == scored
    # fewer robots asked (one benched): the ids are told too
    flags, update = writer.write(block, scored[:2])
    assert update is not None and update[0] == tuple(o.me.id for o in scored[:2])
    reader.update(*update)
    assert reader.read(block, flags) == scored[:2]


def test_commands_cross_back_as_they_were_and_a_missing_one_stays_missing(
        team: tuple[Observation, ...]) -> None:
    block, answer_at = _block(team)
    writer = wire.StateWriter()
    writer.told(team)
    a, b, c = (o.me.id for o in team)
    sent = {a: Command(0.5, -0.25, 0.0), c: Command(0.1, 0.2, 3.0, vy=0.4, dribble=1.0)}
    wire.write_team(block, answer_at, (a, b, c), sent)
    back = writer.read_commands(block, answer_at)
    assert back == sent and b not in back
    assert [len(back[a]), len(back[c])] == [3, 5]
    assert all(type(command) is Command for command in back.values())
    wire.write_commands(block, answer_at, [Command(-1.0, 2.0, 0.5)])
    assert wire.read_command(block, answer_at) == Command(-1.0, 2.0, 0.5)


def test_same_is_identity_not_equality(team: tuple[Observation, ...]) -> None:
    assert wire.same(team, tuple(team)) and wire.same(team, list(team))
    assert wire.same(team[0], team[0])
    assert not wire.same(team, tuple(o._replace() for o in team))  # equal, not the same
    assert not wire.same(team[0], team[0]._replace())
    assert not wire.same(team, team[:2])

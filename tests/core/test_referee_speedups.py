"""The referee and recorder short cuts of #11 (third round) against the long way round:
``World.place_robots`` against one ``place_robot`` per robot, the recorder's tick hook
against a tick listener's records, and the restart-distance rule judging only the
other team at a penalty."""

from __future__ import annotations

import math

import pytest

from soccer_sim.errors import SimulationError
from soccer_sim.match.game import Match, MatchSpec, TickRecord
from soccer_sim.replay.recording import Recorder
from soccer_sim.sim.observation import Command
from soccer_sim.sim.rules import RulesSpec


def _world_after(batch: bool) -> tuple[list[str], tuple[float, ...]]:
    m = Match(MatchSpec(field="ssl", team_size=4, duration=5.0, seed=4,
                        blue="constant[v=0.6,omega=1.2]", yellow="pure_pursuit"))
    for _ in range(40):
        m.step()
    poses = {i: (-1.0 + 0.3 * i, 0.4 * math.sin(i), 0.5 * i) for i in m.world.robot_ids}
    if batch:
        m.world.place_robots(poses)
    else:
        for i in sorted(poses):
            m.world.place_robot(i, poses[i])
    placed = m.world.state_values()
    hashes = []
    for _ in range(120):
        m.step()
        hashes.append(m.world.state_hash())
    return hashes, placed


def test_place_robots_is_one_place_robot_per_robot_bit_for_bit() -> None:
    one_by_one, batch = _world_after(False), _world_after(True)
    assert batch[1] == one_by_one[1]  # the state right after the placement
    assert batch[0] == one_by_one[0]  # and every tick of the play after it


def test_place_robots_with_a_bad_pose_raises_and_keeps_the_snapshot_true() -> None:
    m = Match(MatchSpec(field="vss", team_size=2, duration=5.0), scripted=True)
    with pytest.raises(SimulationError, match="robot 2"):
        m.world.place_robots({0: (0.1, 0.2, 0.0), 2: (math.nan, 0.0, 0.0)})
    # robot 0 was placed before the bad pose; the snapshot reads the bodies as they are
    s = m.world.robot_state(0)
    assert (s.x, s.y) == pytest.approx((0.1, 0.2))
    before = m.world.state_values()
    m.world.sync()  # read every body again: the snapshot was already what they hold
    assert m.world.state_values() == before


def test_the_recorders_rows_hold_the_commands_a_listener_is_handed() -> None:
    m = Match(MatchSpec(field="vss", team_size=3, duration=3.0, seed=2))
    recorder = Recorder(m)
    assert m.listeners == []  # the recorder is a hook: no TickRecord is built for it
    records: list[TickRecord] = []
    order: list[str] = []
    m.listeners.append(lambda match, record: (records.append(record), order.append("l")))
    m.tick_hooks.append(lambda match: order.append("h"))
    m.run()
    commands = recorder.arrays()["commands"]
    assert len(commands) == len(records) == m.world.tick
    for row, record in zip(commands, records, strict=True):
        assert [tuple(c) for c in row.tolist()] == [tuple(c) for c in record.commands]
    assert order[:4] == ["l", "h", "l", "h"]  # hooks after the listeners, every tick
    assert any(c != Command() for r in records for c in r.commands)  # they did drive


def _penalty_calls(distance: float, intruder: bool = False) -> list[str]:
    """Reasons of the calls after a penalty where only the defending goalkeeper (on its
    goal line) is nearer the mark than ``distance``: it may be, so no call. With
    ``intruder`` a defending field player is put near the mark too: that is a call."""
    data = MatchSpec(field="vss").rules_for(MatchSpec(field="vss").load_field()).model_dump()
    data["restarts"]["distance"] = distance
    data["fouls"]["restart_distance"] = {"enabled": True, "distance": distance, "time": 0.1}
    m = Match(MatchSpec(field="vss", team_size=3, duration=2.0, blue="idle", yellow="idle",
                        rules=RulesSpec.model_validate(data)))
    m.step()
    m.referee.set_piece("penalty_kick", "blue", m.referee.penalty_spot("right"), "test")
    keeper = m.referee.teams["yellow"][m.referee.rules.goalkeeper]
    k, (bx, by) = m.world.robot_state(keeper), m.referee.last_restart.position  # type: ignore[union-attr]
    assert math.hypot(k.x - bx, k.y - by) < distance - 0.01  # the keeper is near the mark
    if intruder:
        field_player = next(i for i in m.referee.teams["yellow"] if i != keeper)
        m.world.place_robot(field_player, (bx - 0.15, by + 0.15, 0.0))
    m.run()
    return [e.reason for e in m.events if e.kind == "foul"]  # type: ignore[misc]


def test_the_defending_goalkeeper_near_the_penalty_mark_is_no_restart_foul() -> None:
    assert _penalty_calls(0.6) == []
    assert _penalty_calls(0.45) == []
    # the rule is on in this scene: a defending field player as near is called
    assert _penalty_calls(0.45, intruder=True) == ["restart_distance"]

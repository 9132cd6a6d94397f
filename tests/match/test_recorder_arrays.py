"""The Recorder's preallocated arrays (#11): same contents as the world's own states,
memory within twice the raw arrays, and recordings made before it still verify."""

from __future__ import annotations

import tracemalloc
from pathlib import Path

import numpy as np

from soccer_sim.match import Match, MatchSpec
from soccer_sim.observation import Command
from soccer_sim.replay import Recorder, load, verify

DATA = Path(__file__).parent / "data"


def test_recorded_arrays_are_the_states_and_commands_of_every_tick() -> None:
    match = Match(MatchSpec(duration=4.0, seed=7))
    recorder = Recorder(match)
    states = [match.world.state()]
    commands = []
    hashes = [match.world.state_hash()]
    while not match.finished:
        match.step()
        commands.append([tuple(c) for c in match.commands])
        states.append(match.world.state())
        hashes.append(states[-1].digest())
    a = recorder.arrays()
    assert recorder.ticks == 240
    assert np.array_equal(a["commands"], np.array(commands))
    assert np.array_equal(a["robots"], np.stack([s.robots for s in states]))
    assert np.array_equal(a["ball"], np.stack([s.ball for s in states]))
    assert np.array_equal(a["times"], np.array([s.time for s in states]))
    assert [bytes(h).hex() for h in a["hashes"]] == hashes


def test_the_recorder_grows_past_its_planned_length() -> None:
    match = Match(MatchSpec(duration=2.0, seed=1))
    recorder = Recorder(match)  # room for the 2 s the spec plans
    planned = recorder._rows.shape[0]
    match.referee.duration = 5.0  # the match runs on past that
    states = [match.world.state_hash()]
    while not match.finished:
        match.step()
        states.append(match.world.state_hash())
    assert recorder.ticks == 300 and recorder._rows.shape[0] > planned
    a = recorder.arrays()
    assert a["robots"].shape == (301, 6, 6) and a["commands"].shape == (300, 6, 3)
    assert [bytes(h).hex() for h in a["hashes"]] == states
    assert np.array_equal(a["commands"][-1], np.array([tuple(c) for c in match.commands]))


def _held_after_match(spec: MatchSpec, record: bool) -> tuple[int, Recorder | None]:
    """Bytes still allocated after playing ``spec`` (with a Recorder attached or not)."""
    match = Match(spec)
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        recorder = Recorder(match) if record else None
        match.run()
        return tracemalloc.get_traced_memory()[0] - before, recorder
    finally:
        tracemalloc.stop()


def test_recording_memory_stays_within_twice_the_raw_arrays() -> None:
    spec = MatchSpec(duration=20.0, seed=2)
    plain, _ = _held_after_match(spec, record=False)  # what the match itself keeps
    with_recorder, recorder = _held_after_match(spec, record=True)
    assert recorder is not None
    raw = sum(v.nbytes for v in recorder.arrays().values())
    assert raw > 500_000  # 1200 ticks of 6 robots: the arrays are real
    assert with_recorder - plain <= 2 * raw, (with_recorder - plain, raw)


def test_a_recording_made_before_the_preallocated_recorder_still_verifies() -> None:
    # recorded_before_11.npz was written by the Recorder and engine of commit d23adeb
    rec = load(DATA / "recorded_before_11.npz")
    result = verify(rec)
    assert result.ok, result.reason
    assert result.ticks == rec.ticks + 1 == 181
    # and this engine and recorder record the same match into the same arrays, given
    # the recorded commands (the controllers are not what this pins: the default AI
    # has changed since)
    match = Match(rec.spec, scripted=True, field_spec=rec.field_spec)
    recorder = Recorder(match)
    for k in range(rec.ticks):
        match.step({i: Command(*map(float, c)) for i, c in enumerate(rec.commands[k])})
    for key, value in recorder.arrays().items():
        assert np.array_equal(value, getattr(rec, key)), key

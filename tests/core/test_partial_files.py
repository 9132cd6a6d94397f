"""A save killed mid-way leaves a hidden partial file; the next save to the same target
removes it, and never one of a save still running elsewhere."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from soccer_sim.files import open_partial, remove_stale_partials
from soccer_sim.match import Match, MatchSpec
from soccer_sim.replay import Recorder, load


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_the_next_save_removes_partials_of_dead_runs_only(tmp_path: Path) -> None:
    target = tmp_path / "m.npz"
    dead = tmp_path / f".m.npz.{_dead_pid()}.k3j2.partial"
    alive = tmp_path / f".m.npz.{os.getppid()}.x9q1.partial"  # a run still saving
    other = tmp_path / f".n.npz.{_dead_pid()}.aaaa.partial"  # another target's
    for path in (dead, alive, other):
        path.write_bytes(b"half a recording")
    match = Match(MatchSpec(team_size=1, duration=0.2))
    recorder = Recorder(match)
    match.run()
    recorder.save(target)
    assert load(target).ticks == 12
    assert not dead.exists() and alive.exists() and other.exists()
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.endswith(".partial")) == \
        sorted([alive.name, other.name])


def test_partial_names_carry_the_pid(tmp_path: Path) -> None:
    fd, path = open_partial(tmp_path / "x.gif")
    os.close(fd)
    assert path.name.startswith(f".x.gif.{os.getpid()}.") and path.suffix == ".partial"
    assert remove_stale_partials(tmp_path / "x.gif") == []  # ours: still running

"""A save killed mid-way leaves a hidden partial file; the next save to the same target
removes it, and never one of a save still running elsewhere."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from soccer_sim.files import _umask, open_partial, remove_stale_partials, write_file
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.replay.recording import Recorder, load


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


def _half_then_disk_full(self: object, fp: object, *args: object, **kwargs: object) -> None:
    """Stands in for PIL's Image.save: half a picture, then a full disk."""
    if hasattr(fp, "write"):
        fp.write(b"\x89PNG half")  # type: ignore[attr-defined]
    else:
        Path(fp).write_bytes(b"\x89PNG half")  # type: ignore[arg-type]
    raise OSError(28, "No space left on device")


def test_a_picture_that_cannot_be_written_leaves_the_one_before(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # field --png, demo --png, render_world_png, drill --png wrote straight to the
    # path: a full disk left half a PNG where the good one was
    from PIL import Image

    from soccer_sim.cli import main
    from soccer_sim.render import render_field_png

    png = tmp_path / "field.png"
    render_field_png("vss", png)
    before = png.read_bytes()
    monkeypatch.setattr(Image.Image, "save", _half_then_disk_full)
    with pytest.raises(OSError, match="No space left"):
        render_field_png("vss", png)
    assert png.read_bytes() == before
    drill_png = tmp_path / "drill.png"
    drill_png.write_bytes(before)
    assert main(["drill", "paper_line", "--headless", "--png", str(drill_png)]) == 1
    assert drill_png.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["drill.png", "field.png"]


def test_write_file_renames_into_place_only_when_whole(tmp_path: Path) -> None:
    target = tmp_path / "standings.md"
    target.write_text("before")

    def fails(fh: object) -> None:
        fh.write(b"half")  # type: ignore[attr-defined]
        raise RuntimeError("stopped")

    with pytest.raises(RuntimeError):
        write_file(target, fails)
    assert target.read_text() == "before" and [p.name for p in tmp_path.iterdir()] == \
        ["standings.md"]
    assert write_file(target, lambda fh: fh.write(b"after")) == target
    assert target.read_text() == "after" and (target.stat().st_mode & 0o777) == \
        0o666 & ~_umask()

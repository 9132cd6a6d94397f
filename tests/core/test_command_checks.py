"""The checks every subcommand shares (soccer_sim.commands.common): flags spoken as
flags, output paths checked before the work, failed writes in one line."""

from __future__ import annotations

import errno
import os
import subprocess
import sys
from pathlib import Path

import pytest

from soccer_sim.cli import main


def _one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert "Traceback" not in captured.err
    return lines[0]


def test_bare_command_is_a_usage_error_on_stderr() -> None:
    result = subprocess.run([sys.executable, "-m", "soccer_sim"], capture_output=True,
                            text=True, timeout=30)
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.startswith("usage: soccer-sim") and "a command is required" in \
        result.stderr


@pytest.mark.parametrize("argv, needle", [
    (["demo", "--seed", "-1"], "soccer-sim demo: error: --seed must be between 0 and"),
    (["demo", "--seconds", "1e9"], "--seconds"),
    (["field", "vss", "--png", "out.jpg"], "--png out.jpg: the file name must end in .png"),
    (["field", ""], "field: the field name is empty"),
    (["drill", ""], "drill: the drill name is empty"),
    (["match", "--field", "", "--headless"], "field: the field name is empty"),
])
def test_bad_flags_are_one_line_naming_the_flag(argv: list[str], needle: str,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    try:
        status = main(argv)
    except SystemExit as exc:  # argparse's own type checks exit from the parser
        status = int(exc.code or 0)
    assert status == 2
    assert needle in _one_error_line(capsys)


def test_output_folders_are_made_or_refused_before_the_work(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    afile = tmp_path / "afile"
    afile.write_text("in the way")
    assert main(["paper", "--out", str(afile)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""  # refused before the table was computed
    assert captured.err.strip() == f"soccer-sim paper: error: --out {afile}: is not a directory"
    assert main(["paper", "--out", str(afile / "sub")]) == 2
    assert "cannot make the folder" in _one_error_line(capsys)
    assert main(["tournament", "quick", "--out", str(afile / "sub"), "--no-progress"]) == 2
    assert "soccer-sim tournament: error: --out" in _one_error_line(capsys)
    assert main(["tournament", "quick", "--out", str(afile), "--no-progress"]) == 2
    assert "is not a directory" in _one_error_line(capsys)


def test_outputs_are_checked_before_the_work(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    missing = tmp_path / "no" / "such" / "dir" / "field.png"
    assert main(["field", "vss", "--png", str(missing)]) == 2
    assert "does not exist" in _one_error_line(capsys)
    assert not (tmp_path / "no").exists()  # nothing was created on the way
    link = tmp_path / "link.png"
    link.symlink_to(tmp_path / "elsewhere.png")
    assert main(["field", "vss", "--png", str(link)]) == 2
    assert "symbolic link" in _one_error_line(capsys)
    assert link.is_symlink() and not (tmp_path / "elsewhere.png").exists()
    if hasattr(os, "mkfifo"):
        fifo = tmp_path / "fifo.png"
        os.mkfifo(fifo)
        assert main(["demo", "--png", str(fifo)]) == 2
        assert "not a regular file" in _one_error_line(capsys)


def test_a_write_that_fails_after_the_work_is_one_line_and_keeps_the_result(
        capsys: pytest.CaptureFixture[str], tmp_path: Path,
        monkeypatch: pytest.MonkeyPatch) -> None:
    from soccer_sim.render.renderer import Renderer

    def disk_full(self: Renderer, path: object) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(Renderer, "save_png", disk_full)
    assert main(["field", "vss", "--png", str(tmp_path / "f.png")]) == 1
    captured = capsys.readouterr()
    assert captured.out.startswith("field vss: 1.5 x 1.3 m")  # the summary was printed
    assert captured.err.strip() == (f"soccer-sim: error: could not write the picture "
                                    f"{tmp_path / 'f.png'}: No space left on device")

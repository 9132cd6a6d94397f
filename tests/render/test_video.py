"""Streaming video (#11): GIFs with one palette whose frames read back exactly, whose
timing is exact and whose memory does not grow with the match; MP4 through the video
extra; --gif-size and --mp4 on the command line; rgb_array from the RGB surface."""

from __future__ import annotations

import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pygame
import pytest
from PIL import Image, ImageSequence

from soccer_sim.cli import main
from soccer_sim.render import Renderer
from soccer_sim.render.video import GifStream, Mp4Stream
from soccer_sim.sim.field import load_field


def frames_of(path: Path) -> list[tuple[np.ndarray, int]]:
    """Every frame of a GIF as players show it (RGB) and its duration (ms)."""
    with Image.open(path) as im:
        return [(np.asarray(f.convert("RGB")), f.info["duration"])
                for f in ImageSequence.Iterator(im)]


def synthetic(k: int, size: tuple[int, int] = (64, 48)) -> np.ndarray:
    """A frame with a fixed background and a square moving every other frame."""
    w, h = size
    rgb = np.zeros((h, w, 3), dtype=np.uint8)
    rgb[:, :] = (30, 120, 40)
    rgb[:, w // 2] = (250, 250, 250)
    x = (k // 2) * 3 % (w - 8)
    rgb[10:18, x:x + 8] = (40, 80, 220)
    return rgb


def test_gif_frames_read_back_exactly_and_repeats_are_merged(tmp_path: Path) -> None:
    gif = GifStream(tmp_path / "a.gif", interval=0.1)
    sent = [synthetic(k) for k in range(12)]
    for rgb in sent:
        gif.add(rgb)
    gif.close()
    shown = frames_of(tmp_path / "a.gif")
    assert len(shown) == 6  # each picture was sent twice: kept once, shown twice as long
    assert [d for _, d in shown] == [200] * 6
    for (picture, _), rgb in zip(shown, sent[::2], strict=True):
        assert np.array_equal(picture, rgb)  # few colours: the palette holds them exactly


def test_fifteen_fps_plays_sixty_seconds_in_sixty_seconds(tmp_path: Path) -> None:
    # 15 fps is 66.7 ms a frame; GIF counts in 10 ms. Rounding each frame to 70 ms
    # would play 60 s in 63 s; the cumulative clock alternates 70, 60, 70 ms.
    gif = GifStream(tmp_path / "t.gif", interval=4 / 60)
    for k in range(900):
        gif.add(synthetic(2 * k))  # every frame differs
    gif.close()
    durations = [d for _, d in frames_of(tmp_path / "t.gif")]
    assert len(durations) == 900 and sum(durations) == 60000
    assert set(durations) == {60, 70}


def test_gif_memory_is_flat_in_the_number_of_frames(tmp_path: Path) -> None:
    def peak(frames: int) -> int:
        tracemalloc.start()
        try:
            gif = GifStream(tmp_path / f"m{frames}.gif", interval=0.05)
            for k in range(frames):
                gif.add(synthetic(2 * k, (320, 240)))
            gif.close()
            return tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()

    short, long = peak(20), peak(400)
    raw_long = 400 * 320 * 240 * 3  # what holding the RGB frames would take: 92 MB
    assert long < 2 * short + 1_000_000, (short, long)
    assert long < raw_long / 20


def test_a_gif_needs_frames_at_least_20_ms_apart(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="at least 20 ms apart"):
        GifStream(tmp_path / "x.gif", interval=1 / 60)


def test_mp4_has_every_frame_at_the_exact_rate(tmp_path: Path) -> None:
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    mp4 = Mp4Stream(tmp_path / "v.mp4", fps=15.0)
    for k in range(30):
        mp4.add(synthetic(2 * k, (65, 47)))  # odd sizes are padded to even ones
    mp4.close()
    reader = imageio_ffmpeg.read_frames(str(tmp_path / "v.mp4"))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8).reshape(48, 66, 3) for f in reader]
    assert meta["codec"] == "h264" and meta["fps"] == 15.0 and meta["size"] == (66, 48)
    assert len(frames) == 30
    # lossy, but the picture is there: the moving square is blue where it was drawn
    square = frames[10][11:17, 31:37].astype(int)  # synthetic(20): the square at x = 30
    assert square[..., 2].mean() > 150 and square[..., 1].mean() < 130


def test_match_writes_gif_and_mp4_of_the_given_size(tmp_path: Path,
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("imageio_ffmpeg")
    gif, mp4 = tmp_path / "m.gif", tmp_path / "m.mp4"
    assert main(["match", "--headless", "--duration", "2", "--gif", str(gif), "--mp4",
                 str(mp4), "--gif-size", "320x240", "--gif-fps", "10"]) == 0
    err = capsys.readouterr().err
    assert f"wrote {gif} (10 fps)" in err and f"wrote {mp4} (10 fps)" in err
    shown = frames_of(gif)
    assert shown[0][0].shape == (240, 320, 3)
    assert sum(d for _, d in shown) == 2100  # 21 frames 0.1 s apart, t = 0 .. 2 s
    Image.fromarray(shown[-1][0]).save(tmp_path / "last.png")
    assert mp4.stat().st_size > 1000


@pytest.mark.parametrize("size", ["320", "320x", "axb", "8x8", "320x99999", "-5x100"])
def test_a_bad_gif_size_is_one_line_and_exit_2(size: str,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["match", "--headless", "--duration", "1", f"--gif-size={size}"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--gif-size" in err and "WxH" in err


def test_mp4_without_the_video_extra_is_one_line_and_exit_2(tmp_path: Path) -> None:
    # A process in which imageio_ffmpeg cannot be imported, as without the extra.
    code = ("import sys; sys.modules['imageio_ffmpeg'] = None\n"
            "from soccer_sim.cli import main\n"
            f"sys.exit(main(['match', '--headless', '--duration', '1', '--mp4', "
            f"{str(tmp_path / 'x.mp4')!r}]))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "pip install 'soccer_sim[video]'" in lines[0], done.stderr
    assert not (tmp_path / "x.mp4").exists()


def test_rgb_array_is_the_surface_as_pygame_converts_it() -> None:
    field = load_field("vss")
    for size in ((640, 480), (333, 251)):  # an odd width pads the surface's rows
        renderer = Renderer(field, size=size)
        renderer.draw(None)
        rgb = renderer.rgb_array()
        expected = np.frombuffer(pygame.image.tobytes(renderer.surface, "RGB"),
                                 np.uint8).reshape(size[1], size[0], 3)
        assert rgb.shape == (size[1], size[0], 3) and rgb.flags.writeable
        assert np.array_equal(rgb, expected)


class _FailsAtHalfASecond:
    """A robot controller that raises once the match is 0.5 s old."""

    def reset(self, observation: object, *, seed: int = 0) -> None:
        pass

    def act(self, observation: object) -> object:
        from soccer_sim import Command

        if observation.time > 0.5:  # type: ignore[attr-defined]
            raise RuntimeError("late bug")
        return Command(0.5, 1.0)


def test_a_match_that_fails_keeps_the_videos_that_were_there(tmp_path: Path) -> None:
    # --strict (or Ctrl-C) mid-match: ffmpeg had written over an earlier MP4 at the path,
    # and the GIF's partial file was left beside it
    pytest.importorskip("imageio_ffmpeg")
    from soccer_sim.match.game import Match, MatchSpec
    from soccer_sim.render.video import record_gif_of_match

    gif, mp4 = tmp_path / "m.gif", tmp_path / "m.mp4"
    gif.write_bytes(b"earlier gif")
    mp4.write_bytes(b"earlier mp4")
    match = Match(MatchSpec(duration=2.0), controllers={0: _FailsAtHalfASecond()},
                  strict=True)
    with pytest.raises(RuntimeError, match="late bug"):
        record_gif_of_match(match, gif, fps=10, size=(160, 120), mp4=mp4)
    assert gif.read_bytes() == b"earlier gif" and mp4.read_bytes() == b"earlier mp4"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.gif", "m.mp4"]


def test_an_mp4_appears_under_its_name_only_when_closed(tmp_path: Path) -> None:
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "v.mp4"
    out.write_bytes(b"earlier")
    stream = Mp4Stream(out, fps=10.0)
    for k in range(5):
        stream.add(synthetic(k))
    assert out.read_bytes() == b"earlier"  # ffmpeg writes beside it
    stream.abort()
    assert out.read_bytes() == b"earlier" and [p.name for p in tmp_path.iterdir()] == ["v.mp4"]
    stream = Mp4Stream(out, fps=10.0)
    for k in range(5):
        stream.add(synthetic(k))
    assert stream.close() == out and out.read_bytes()[4:8] == b"ftyp"
    assert [p.name for p in tmp_path.iterdir()] == ["v.mp4"]


def test_a_window_match_that_fails_keeps_the_gif_that_was_there(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # the same in the window (off-screen under the dummy driver): the partial GIF went
    import argparse

    from soccer_sim.commands.match import _run_window
    from soccer_sim.match.game import MatchSpec

    (tmp_path / "late.py").write_text(
        "from soccer_sim import Command\n\n\nclass Late:\n"
        "    def reset(self, observation, *, seed=0):\n        pass\n\n"
        "    def act(self, observation):\n        if observation.time > 0.3:\n"
        "            raise RuntimeError('late bug')\n        return Command(0.5, 1.0)\n")
    monkeypatch.chdir(tmp_path)
    gif = tmp_path / "w.gif"
    gif.write_bytes(b"earlier gif")
    args = argparse.Namespace(strict=True, act_limits={}, speed=4.0, record=None,
                              gif=str(gif), mp4=None, gif_fps=10.0, video_size=(160, 120))
    with pytest.raises(RuntimeError, match="late bug"):
        _run_window(MatchSpec(duration=2.0, blue="late.py:Late"), args, None)
    assert gif.read_bytes() == b"earlier gif"
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix != ".py"
                  and p.name != "__pycache__") == ["w.gif"]

"""Streaming video writers: animated GIF (one shared palette) and MP4 (H.264).

Both take RGB frames one at a time and write them out at once, so memory stays
flat however long the match: nothing but the previous frame is kept.

- :class:`GifStream` quantises every frame to one palette (made from the first
  frame), writes only the rectangle that changed since the previous frame, and
  merges repeated frames into one longer one. Frame delays are rounded to
  GIF's 10 ms units on the *cumulative* clock, so 15 fps plays 60 s in 60 s
  (frames alternate 70, 70, 60 ms) instead of drifting.
- :class:`Mp4Stream` pipes frames to the ``ffmpeg`` that the optional
  ``imageio-ffmpeg`` package ships (``pip install 'soccer_sim[video]'``).

Both write beside the target (``.NAME.PID.XXXX.partial``) and rename the file into
place on ``close``; ``abort`` drops it, so a run that fails or is interrupted leaves
the file that was at the path before untouched.

Neither imports pygame: they work on (H, W, 3) uint8 arrays.
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import VideoExtraMissing
from ..files import open_partial

PALETTE_COLOURS = 128  # enough for the field, two teams, the ball, the HUD and their edges
MIN_FRAME_INTERVAL = 0.02  # s; GIF players show frames no faster than 50 per second


def _gif_blocks(data: bytes) -> tuple[bytes, bytes, bytes]:
    """Split a one-frame GIF made by Pillow into (global colour table, image
    descriptor, image data up to the trailer)."""
    packed = data[10]
    at = 13
    table = b""
    if packed & 0x80:
        size = 3 << ((packed & 0x07) + 1)
        table = data[at:at + size]
        at += size
    while data[at] == 0x21:  # extensions: skip their sub-blocks
        at += 2
        while data[at]:
            at += data[at] + 1
        at += 1
    if data[at] != 0x2C:
        raise ValueError("no image in Pillow's GIF")
    descriptor = data[at:at + 10]
    end = data.rindex(b"\x3b")
    return table, descriptor, data[at + 10:end]


class GifStream:
    """An animated GIF written frame by frame (see the module docstring).

    ``interval`` (s) is the time between two frames added; the file appears at
    ``path`` when :meth:`close` is called (it is written beside it until then,
    so a run that dies never leaves half a GIF under the real name).
    """

    def __init__(self, path: str | Path, interval: float, *, loop: bool = True) -> None:
        if not interval >= MIN_FRAME_INTERVAL:
            raise ValueError(f"GIF frames must be at least {MIN_FRAME_INTERVAL * 1000:g} ms "
                             f"apart (at most {1 / MIN_FRAME_INTERVAL:g} fps), "
                             f"got {interval * 1000:g} ms")
        self.path = Path(path)
        self.interval = interval  # s
        self.loop = loop
        self.frames = 0  # frames added (repeated ones included)
        self.size: tuple[int, int] | None = None  # (W, H) px, from the first frame
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, self._tmp = open_partial(self.path)
        self._file = os.fdopen(fd, "wb")
        self._palette: Any = None  # a Pillow "P" image holding the shared palette
        self._table = b""
        self._previous: np.ndarray | None = None  # palette indices of the last frame
        self._pending: bytes | None = None  # the last frame's image blocks, delay unknown
        self._pending_from = 0  # frame index the pending image is first shown at

    def _centiseconds(self, frame: int) -> int:
        """When frame ``frame`` starts, on the cumulative clock in GIF's 10 ms units."""
        return round(frame * self.interval * 100)

    def _start(self, rgb: np.ndarray) -> None:
        from PIL import Image

        height, width = rgb.shape[:2]
        self.size = (width, height)
        self._palette = Image.fromarray(rgb, "RGB").quantize(
            colors=PALETTE_COLOURS, method=Image.Quantize.MEDIANCUT)
        colours = bytes(self._palette.getpalette()[:3 * PALETTE_COLOURS])
        bits = max(1, math.ceil(math.log2(max(2, len(colours) // 3))))
        self._table = colours.ljust(3 << bits, b"\x00")
        screen = (b"GIF89a" + width.to_bytes(2, "little") + height.to_bytes(2, "little")
                  + bytes([0x80 | 0x70 | (bits - 1), 0, 0]))
        out = screen + self._table
        if self.loop:  # NETSCAPE2.0: loop forever
            out += b"\x21\xff\x0bNETSCAPE2.0\x03\x01\x00\x00\x00"
        self._file.write(out)

    def add(self, rgb: np.ndarray) -> None:
        """Append one (H, W, 3) uint8 frame."""
        from PIL import Image

        rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
        if rgb.ndim != 3 or rgb.shape[2] != 3:
            raise ValueError(f"a frame must be (H, W, 3), got {rgb.shape}")
        if self.size is None:
            self._start(rgb)
        elif (rgb.shape[1], rgb.shape[0]) != self.size:
            raise ValueError(f"frame of {rgb.shape[1]}x{rgb.shape[0]} px in a GIF of "
                             f"{self.size[0]}x{self.size[1]}")
        index = Image.fromarray(rgb, "RGB").quantize(palette=self._palette,
                                                     dither=Image.Dither.NONE)
        indices = np.asarray(index)
        k = self.frames
        self.frames += 1
        previous = self._previous
        if previous is None:
            box = (0, 0, indices.shape[1], indices.shape[0])
        else:
            changed = indices != previous
            rows = np.flatnonzero(changed.any(axis=1))
            if rows.size == 0:
                return  # the same picture: the pending frame just stays up longer
            cols = np.flatnonzero(changed[rows[0]:rows[-1] + 1].any(axis=0))
            box = (int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1)
        self._flush(k)
        self._previous = indices
        self._pending = self._encode(index.crop(box) if box[2:] != index.size else index, box)
        self._pending_from = k

    def _encode(self, image: Any, box: tuple[int, int, int, int]) -> bytes:
        """Image descriptor (placed at ``box``) and LZW data of one palette image."""
        buffer = io.BytesIO()
        image.save(buffer, format="GIF", optimize=False)
        table, descriptor, data = _gif_blocks(buffer.getvalue())
        x, y = box[0], box[1]
        w, h = box[2] - box[0], box[3] - box[1]
        packed = descriptor[9] & 0x40  # keep only the interlace bit
        local = b""
        if table != self._table:  # Pillow wrote another table: carry it as a local one
            packed |= 0x80 | ((len(table) // 3).bit_length() - 2)
            local = table
        head = (b"\x2c" + x.to_bytes(2, "little") + y.to_bytes(2, "little")
                + w.to_bytes(2, "little") + h.to_bytes(2, "little") + bytes([packed]))
        return head + local + data

    def _flush(self, until: int) -> None:
        """Write the pending frame, shown from its first frame up to frame ``until``."""
        if self._pending is None:
            return
        delay = self._centiseconds(until) - self._centiseconds(self._pending_from)
        while delay > 0xFFFF:  # one delay field holds up to 655 s
            self._write_frame(b"", 0xFFFF)
            delay -= 0xFFFF
        self._write_frame(self._pending, delay)
        self._pending = None

    def _write_frame(self, blocks: bytes, delay: int) -> None:
        # Graphic control extension: disposal 1 (leave the frame for the next one to
        # draw over), the delay in 1/100 s.
        control = b"\x21\xf9\x04\x04" + delay.to_bytes(2, "little") + b"\x00\x00"
        if not blocks:  # a 1x1 image of the top-left pixel, to continue a long delay
            if self._previous is None:  # pragma: no cover - nothing drawn yet
                return
            from PIL import Image

            pixel = Image.fromarray(self._previous[:1, :1].copy(), "P")
            pixel.putpalette(self._table)
            blocks = self._encode(pixel, (0, 0, 1, 1))
        self._file.write(control + blocks)

    def close(self) -> Path:
        """Finish the file and move it to :attr:`path`; returns the path."""
        if self._file.closed:
            return self.path
        try:
            if self.size is None:
                raise ValueError("no frames to write")
            self._flush(self.frames)
            self._file.write(b"\x3b")
            self._file.close()
            os.chmod(self._tmp, 0o666 & ~_umask())
            os.replace(self._tmp, self.path)
        finally:
            self._file.close()
            self._tmp.unlink(missing_ok=True)
        return self.path

    def abort(self) -> None:
        """Drop the unfinished file."""
        self._file.close()
        self._tmp.unlink(missing_ok=True)

    @property
    def duration(self) -> float:
        """Seconds the frames added so far play for."""
        return self._centiseconds(self.frames) / 100.0


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _imageio_ffmpeg() -> Any:
    try:
        import imageio_ffmpeg
    except ImportError:
        raise VideoExtraMissing("--mp4 needs the optional video extra: "
                                "pip install 'soccer_sim[video]' (imageio-ffmpeg)") from None
    return imageio_ffmpeg


class Mp4Stream:
    """An H.264 MP4 written frame by frame through imageio-ffmpeg's own ffmpeg.

    ``fps`` is the exact frame rate (frames per second of match time). Frames
    whose width or height is odd are padded by one pixel (H.264's 4:2:0 needs
    even sizes). Raises :class:`VideoExtraMissing` when the extra is missing.
    """

    def __init__(self, path: str | Path, fps: float) -> None:
        self._ffmpeg = _imageio_ffmpeg()
        if not (fps > 0 and math.isfinite(fps)):
            raise ValueError(f"fps must be positive, got {fps}")
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.fps = fps
        self.frames = 0
        self.size: tuple[int, int] | None = None
        self._writer: Any = None  # imageio-ffmpeg's generator, fed with send()
        # ffmpeg writes the partial file (as MP4: its name does not say so) and
        # close() renames it, so a failed match never truncates an earlier video
        fd, self._tmp = open_partial(self.path)
        os.close(fd)

    def add(self, rgb: np.ndarray) -> None:
        """Append one (H, W, 3) uint8 frame."""
        rgb = np.ascontiguousarray(rgb, dtype=np.uint8)
        height, width = rgb.shape[:2]
        if self._writer is None:
            self.size = (width + width % 2, height + height % 2)
            self._writer = self._ffmpeg.write_frames(
                str(self._tmp), self.size, fps=self.fps, codec="libx264",
                pix_fmt_out="yuv420p", macro_block_size=1, quality=None,
                output_params=["-crf", "23", "-preset", "veryfast", "-f", "mp4"])
            self._writer.send(None)  # start ffmpeg
        if (width + width % 2, height + height % 2) != self.size:
            raise ValueError(f"frame of {width}x{height} px in a video of {self.size} px")
        if width % 2 or height % 2:
            rgb = np.pad(rgb, ((0, height % 2), (0, width % 2), (0, 0)), mode="edge")
        self._writer.send(rgb.tobytes())
        self.frames += 1

    def close(self) -> Path:
        """Finish the file and move it to :attr:`path`; returns the path."""
        if self._writer is None:
            if self._tmp.exists():
                self._tmp.unlink()
                raise ValueError("no frames to write")
            return self.path  # closed already
        try:
            self._writer.close()
            os.chmod(self._tmp, 0o666 & ~_umask())
            os.replace(self._tmp, self.path)
        finally:
            self._writer = None
            self._tmp.unlink(missing_ok=True)
        return self.path

    def abort(self) -> None:
        """Stop ffmpeg and drop the unfinished file."""
        writer, self._writer = self._writer, None
        try:
            if writer is not None:
                writer.close()
        finally:
            self._tmp.unlink(missing_ok=True)

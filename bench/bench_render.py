"""Frames per second of ``rgb_array`` rendering, and of GIF streaming, in one run.

    python bench/bench_render.py [--size 640x480] [--frames 2000]

Rows (CPU time of this process, best of three, off-screen pygame surface; CPU
time, because the machine these run on is shared and wall time there counts
other jobs' turns):

- ``draw``: :meth:`Renderer.draw` of a match state (field, 6 robots, ball);
- ``rgb_array``: the frame as an (H, W, 3) uint8 array, as this renderer does it
  (one copy of a 24-bit surface whose bytes are R, G, B);
- ``rgb_array, converted``: the same frame through ``pygame.image.tobytes`` from
  a 32-bit surface, as before: the baseline, measured here in the same run;
- ``draw + rgb_array``: what an RL environment pays per ``render()`` (target
  >= 1000 fps at 640 x 480), and the same with the 32-bit surface (before);
- ``gif frame``: quantise to the shared palette, diff, encode and write.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pygame

from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.render import Renderer
from soccer_sim.render.video import GifStream


def fps(fn: Callable[[], object], frames: int) -> float:
    best = float("inf")
    for _ in range(3):
        start = time.process_time()
        for _ in range(frames):
            fn()
        best = min(best, time.process_time() - start)
    return frames / best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", default="640x480", help="WxH in pixels")
    parser.add_argument("--frames", type=int, default=2000)
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.lower().split("x"))
    match = Match(MatchSpec(duration=10.0, seed=1))
    for _ in range(200):
        match.step()
    world = match.world
    state = world.state()
    teams = [world.robot_team(i) for i in world.robot_ids]
    specs = [world.robot_spec(i) for i in world.robot_ids]
    renderer = Renderer(world.field, size=(width, height), mode="rgb_array")
    renderer.draw(state, teams, specs=specs)
    # The renderer as it was: frames drawn on a 32-bit surface, converted per pixel.
    before = Renderer(world.field, size=(width, height), mode="rgb_array")
    before.surface = pygame.Surface((width, height))
    background = pygame.Surface((width, height))
    background.blit(before._background, (0, 0))
    before._background = background
    old = before.surface

    def converted() -> np.ndarray:
        data = pygame.image.tobytes(old, "RGB")
        return np.frombuffer(data, dtype=np.uint8).reshape(height, width, 3).copy()

    before.draw(state, teams, specs=specs)
    # the same picture, up to the rounding of anti-aliased edges (24 vs 32-bit blends)
    assert np.abs(converted().astype(int) - renderer.rgb_array()).max() <= 2
    rows = {
        "draw": fps(lambda: renderer.draw(state, teams, specs=specs), args.frames),
        "rgb_array": fps(renderer.rgb_array, args.frames),
        "rgb_array, converted (before)": fps(converted, args.frames),
        "draw + rgb_array": fps(lambda: (renderer.draw(state, teams, specs=specs),
                                         renderer.rgb_array()), args.frames),
        "draw + rgb_array, 32-bit (before)": fps(lambda: (before.draw(state, teams, specs=specs),
                                                          converted()), args.frames),
    }
    with tempfile.TemporaryDirectory() as tmp:
        frames = [renderer.rgb_array()]
        for _ in range(30):  # a few seconds of play, for frames that differ
            for _ in range(4):
                match.step()
            renderer.draw(world.state(), teams, specs=specs)
            frames.append(renderer.rgb_array())
        gif = GifStream(Path(tmp) / "b.gif", interval=4 / 60)
        k = [0]

        def add() -> None:
            gif.add(frames[k[0] % len(frames)])
            k[0] += 1

        rows["gif frame (quantise, diff, encode)"] = fps(add, max(50, args.frames // 20))
        gif.close()
    print(f"{width} x {height}, frames per second (CPU time, best of 3; shared machine)")
    for label, value in rows.items():
        print(f"  {label:<36}{value:>10.0f}")
    print(f"  draw + rgb_array target >= 1000: "
          f"{'met' if rows['draw + rgb_array'] >= 1000 else 'NOT met'}; rgb_array is "
          f"{rows['rgb_array'] / rows['rgb_array, converted (before)']:.1f}x the conversion")


if __name__ == "__main__":
    main()

"""What a drill picture marks (real off-screen surfaces): where the target is now, the
controller's name on its path and over its robot, and side by side each robot's end
pose in its controller's colour with its name."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pygame
import pytest
from PIL import Image

from soccer_sim.drill.run import compare, run_drill
from soccer_sim.drill.spec import load_drill
from soccer_sim.render import Text
from soccer_sim.render.drill_pictures import PALETTE, DrillView, marker_px, side_by_side_png
from soccer_sim.render.drill_window import LIVE_PX, state_at, watch
from soccer_sim.render.style import NAMED_TEAM_COLOURS

TARGET = (230, 140, 20)


def near(rgb: np.ndarray, colour: tuple[int, int, int], tol: int) -> bool:
    return bool(np.abs(rgb.astype(int) - colour).max() <= tol)


def screen_rgb(pb: object) -> np.ndarray:
    rgb = pygame.surfarray.array3d(pb.screen).swapaxes(0, 1)  # type: ignore[attr-defined]
    left = pb.picture_x  # type: ignore[attr-defined]
    size = pb.size  # type: ignore[attr-defined]
    return rgb[:size[1], left:left + size[0]]


def ring_hits(rgb: np.ndarray, centre: tuple[float, float], radius: float,
              angles: np.ndarray) -> int:
    """How many points of a circle around ``centre`` (px) are the target's colour."""
    hits = 0
    for a in angles:
        u = round(centre[0] + radius * math.cos(a))
        v = round(centre[1] + radius * math.sin(a))
        patch = rgb[v - 1:v + 2, u - 1:u + 2].reshape(-1, 3)
        hits += any(near(p, TARGET, 30) for p in patch)
    return hits


# points of the ring across the path (relative to its direction), where neither the
# path nor a cross runs
ACROSS = np.concatenate([np.linspace(math.radians(60), math.radians(120), 5),
                         np.linspace(math.radians(240), math.radians(300), 5)])


@pytest.mark.parametrize("name", ["paper_line", "ball_slow_roll"])
def test_the_window_marks_where_the_target_is_now(name: str) -> None:
    drill = load_drill(name)
    result = run_drill(drill)
    trace = result.trace
    pb = watch(drill, result, max_frames=30, realtime=False, window=False)
    k = pb.index
    assert 0 < k < len(trace.time) - 1
    view = DrillView(drill, result, LIVE_PX)  # the view watch() draws with
    t = view.renderer.transform
    rgb = screen_rgb(pb)
    ring = marker_px(drill, t.scale) - 1.5  # px: the middle of the ring's 3 px
    now = t.to_screen(*trace.target[k])
    start = t.to_screen(*trace.target[0])
    across = ACROSS + math.atan2(now[1] - start[1], now[0] - start[0])
    assert ring_hits(rgb, now, ring, across) >= 8
    # where the target was at the start there is its path, but no marker
    assert math.hypot(start[0] - now[0], start[1] - now[1]) > 2.5 * ring
    assert ring_hits(rgb, start, ring, across) <= 1


def test_the_name_is_on_the_path_and_over_the_robot() -> None:
    drill = load_drill("paper_line")
    result = run_drill(drill)
    view = DrillView(drill, result, 640)
    k = 150
    items = view.overlays(drill, result.trace, result.controller, upto=k + 1)
    texts = [i for i in items if isinstance(i, Text)]
    assert [i.text for i in texts] == ["pure_pursuit", "pure_pursuit"]
    bare = view.overlays(drill, result.trace, None, upto=k + 1)
    assert not any(isinstance(i, Text) for i in bare)
    state = state_at(result.trace, k)
    with_names = pygame.surfarray.array3d(view.draw(state, items, [])).swapaxes(0, 1).copy()
    without = pygame.surfarray.array3d(view.draw(state, bare, [])).swapaxes(0, 1).copy()
    changed = np.argwhere(np.any(with_names != without, axis=-1))  # (row, col)
    t = view.renderer.transform
    x, y, _ = result.trace.robot[k]
    u, v = t.to_screen(x, y)
    # over the robot: a name just above its pose, clear of its body
    above = changed[(changed[:, 0] < v - 6) & (changed[:, 0] > v - 60)
                    & (np.abs(changed[:, 1] - u) < 60)]
    assert len(above) > 30
    assert not np.any((np.abs(changed[:, 0] - v) < 5) & (np.abs(changed[:, 1] - u) < 5))
    # beside the path: right of its middle sample
    mx, my, _ = result.trace.robot[k // 2]
    mu, mv = t.to_screen(mx, my)
    beside = changed[(np.abs(changed[:, 0] - mv) < 10) & (changed[:, 1] > mu)
                     & (changed[:, 1] < mu + 150)]
    assert len(beside) > 30


def test_side_by_side_draws_each_end_pose_in_its_colour(tmp_path: Path) -> None:
    drill = load_drill("ball_bounce")
    # half a second: nobody has the ball yet, so the robots end apart
    drill = dataclasses.replace(drill, spec=drill.spec.model_copy(update={"duration": 0.5}))
    laws = ["pure_pursuit", "predictive_intercept"]
    rows = compare(drill, laws, [0])
    out = tmp_path / "sbs.png"
    side_by_side_png(drill, rows, str(out))
    image = np.asarray(Image.open(out).convert("RGB"))
    firsts = [r.results[0] for r in rows]
    view = DrillView(drill, firsts)
    t = view.renderer.transform
    left = (image.shape[1] - view.renderer.size[0]) // 2
    scene = image[:view.renderer.size[1], left:left + view.renderer.size[0]]
    ends = [r.trace.robot[-1] for r in firsts]
    for a in range(len(ends)):
        for b in range(a):
            assert math.dist(ends[a][:2], ends[b][:2]) > 1.5 * drill.robot.size  # apart
    r = drill.robot.radius / 2
    for k, (x, y, theta) in enumerate(ends):
        # inside the body, off its white front patch: the controller's own colour
        u, v = t.to_pixel(x - r * math.sin(theta), y + r * math.cos(theta))
        assert near(scene[v, u], PALETTE[k], 12), (laws[k], scene[v, u])
    # no robot is drawn in the default blue any more
    blue = np.all(np.abs(scene.astype(int) - NAMED_TEAM_COLOURS["blue"]) <= 8, axis=-1)
    assert blue.sum() == 0

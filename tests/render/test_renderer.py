"""The renderer on real off-screen surfaces: geometry of the picture, colours, overlays."""

from __future__ import annotations

import math
import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")  # before pygame is imported

import numpy as np
import pytest
from PIL import Image

from soccer_sim import World, load_field
from soccer_sim.render import (
    Circle,
    Cross,
    Hud,
    Points,
    Polyline,
    Rect,
    Renderer,
    Trails,
    Transform,
    render_field_png,
    render_world_png,
    wall_thickness,
)
from soccer_sim.render.style import NAMED_TEAM_COLOURS, Style
from soccer_sim.resources import bundled_names

STYLE = Style()
FLOORS = {STYLE.floor, STYLE.floor_stripe}


def rgb(frame: np.ndarray, pixel: tuple[int, int]) -> tuple[int, int, int]:
    """Colour of pixel (column, row) of an (H, W, 3) frame."""
    u, v = pixel
    r, g, b = frame[v, u]
    return (int(r), int(g), int(b))


def offset_pixel(t: Transform, x: float, y: float, distance: float,
                 angle: float) -> tuple[int, int]:
    return t.to_pixel(x + distance * math.cos(angle), y + distance * math.sin(angle))


def test_rgb_array_is_height_by_width_uint8_and_matches_the_surface():
    renderer = Renderer(load_field("vss"), size=(640, 480))
    renderer.draw(None)
    frame = renderer.rgb_array()
    assert frame.shape == (480, 640, 3)
    assert frame.dtype == np.uint8
    for u, v in ((0, 0), (639, 0), (320, 240), (100, 400), (639, 479)):
        assert rgb(frame, (u, v)) == tuple(renderer.surface.get_at((u, v)))[:3]
    frame[0, 0] = (1, 2, 3)  # a copy: writing to it leaves the surface alone
    assert tuple(renderer.surface.get_at((0, 0)))[:3] != (1, 2, 3)


def test_pixels_per_metre_sizes_the_surface_to_the_field():
    field = load_field("arena")
    renderer = Renderer(field, pixels_per_metre=20.0, margin=16)
    # 40 m of field plus a drawn wall on each side, at 20 px/m, plus the margins
    span = 40.0 + 2 * wall_thickness(field)
    assert renderer.size == (math.ceil(span * 20 + 32), math.ceil(span * 20 + 32))
    assert renderer.transform.scale == 20.0


def test_transform_fit_known_answer_and_inverse():
    t = Transform.fit((0.0, 0.0, 2.0, 1.0), (420, 220), margin=10)
    assert t.scale == pytest.approx(200.0)  # min(400 / 2, 200 / 1)
    assert t.to_screen(0.0, 1.0) == pytest.approx((10.0, 10.0))  # top left, y up
    assert t.to_screen(2.0, 0.0) == pytest.approx((410.0, 210.0))
    assert t.to_world(*t.to_screen(0.7, 0.3)) == pytest.approx((0.7, 0.3))
    # a wider surface: the extent is centred horizontally
    t = Transform.fit((0.0, 0.0, 2.0, 1.0), (620, 220), margin=10)
    assert t.to_screen(0.0, 0.0) == pytest.approx((110.0, 210.0))
    assert t.to_screen(2.0, 1.0) == pytest.approx((510.0, 10.0))


def test_arena_corners_land_on_the_expected_pixels():
    field = load_field("arena")  # spans -10..30 m on both axes
    renderer = Renderer(field, pixels_per_metre=20.0, margin=16)
    t = renderer.transform
    inset = 16 + wall_thickness(field) * 20  # margin + drawn wall, in px
    width, height = renderer.size
    assert t.to_screen(-10.0, 30.0) == pytest.approx((inset, inset))
    assert t.to_screen(30.0, -10.0) == pytest.approx((width - inset, height - inset))
    assert t.to_screen(-10.0, -10.0) == pytest.approx((inset, height - inset))


@pytest.mark.parametrize("name", bundled_names("fields"))
def test_field_edges_are_drawn_where_the_transform_puts_them(name):
    field = load_field(name)
    renderer = Renderer(field, size=(800, 700))
    renderer.draw(None)
    frame = renderer.rgb_array()
    t = renderer.transform
    x0, y0, x1, y1 = field.bounds
    width, height = renderer.size
    # centred: the same space left of x0 as right of x1, above y1 as below y0
    (ul, vt), (ur, vb) = t.to_screen(x0, y1), t.to_screen(x1, y0)
    assert ul == pytest.approx(width - ur)
    assert vt == pytest.approx(height - vb)
    assert ur - ul == pytest.approx(field.length * t.scale)
    assert vb - vt == pytest.approx(field.width * t.scale)
    # Across each side, away from corners, lines and goals: wall outside, floor inside.
    x = x0 + 0.3 * field.length
    y = y0 + 0.2 * field.width  # below any goal mouth
    u, vb_i = t.to_pixel(x, y0)
    _, vt_i = t.to_pixel(x, y1)
    ul_i, v = t.to_pixel(x0, y)
    ur_i, _ = t.to_pixel(x1, y)
    for outside, inside in (((u, vb_i + 3), (u, vb_i - 8)), ((u, vt_i - 3), (u, vt_i + 8)),
                            ((ul_i - 3, v), (ul_i + 8, v)), ((ur_i + 3, v), (ur_i - 8, v))):
        assert rgb(frame, outside) == STYLE.wall
        assert rgb(frame, inside) in FLOORS


def test_vss_corner_triangles_and_goals_are_drawn():
    field = load_field("vss")
    renderer = Renderer(field, size=(900, 800))
    renderer.draw(None)
    frame = renderer.rgb_array()
    t = renderer.transform
    x0, y0, x1, y1 = field.bounds
    c = field.corner_cut
    # inside the 45° triangle at each corner: wall; just past its hypotenuse: floor
    for cx, cy, sx, sy in ((x0, y0, 1, 1), (x1, y0, -1, 1), (x1, y1, -1, -1), (x0, y1, 1, -1)):
        assert rgb(frame, t.to_pixel(cx + sx * c / 4, cy + sy * c / 4)) == STYLE.wall
        assert rgb(frame, t.to_pixel(cx + sx * c * 0.7, cy + sy * c * 0.7)) in FLOORS
    assert field.goal is not None
    # behind each goal line, inside the goal box: the goal's floor under a net
    for x in (x0 - field.goal.depth / 2, x1 + field.goal.depth / 2):
        inside = [rgb(frame, t.to_pixel(x, field.center[1] + dy))
                  for dy in np.linspace(-0.15, 0.15, 31)]
        assert STYLE.goal_floor in inside and STYLE.wall not in inside
        # beyond the back of the goal: wall
        back = x0 - field.goal.depth if x < x0 else x1 + field.goal.depth
        step = -1 if x < x0 else 1
        u, v = t.to_pixel(back, field.center[1])
        assert rgb(frame, (u + 3 * step, v)) == STYLE.wall


def test_robots_and_ball_have_their_colours_at_their_centres():
    world = World(load_field("vss"))
    blue = world.add_robot("blue", (-0.3, 0.2, 0.4))
    yellow = world.add_robot("yellow", (0.4, -0.3, 2.0))
    world.place_ball((0.1, 0.25))
    renderer = Renderer(world.field, size=(800, 700), show_ids=False)
    renderer.draw_world(world)
    frame = renderer.rgb_array()
    t = renderer.transform
    state = world.state()
    for robot_id, team in ((blue, "blue"), (yellow, "yellow")):
        x, y = state.robots[robot_id, :2]
        assert rgb(frame, t.to_pixel(x, y)) == NAMED_TEAM_COLOURS[team]
    assert rgb(frame, t.to_pixel(0.1, 0.25)) == STYLE.ball
    # and nothing of them where there is only floor
    assert rgb(frame, t.to_pixel(0.1, -0.4)) in FLOORS


def test_tiny_robots_and_ball_are_drawn_at_least_the_minimum_size():
    field = load_field("arena")  # 40 m: a 0.4 m robot is a few pixels across
    world = World(field)
    world.add_robot("blue", (3.0, 4.0, 0.0))
    world.place_ball((12.0, 4.0))
    renderer = Renderer(field, size=(600, 600), show_ids=False)
    assert renderer.transform.length(field.robot.size / 2) < STYLE.min_robot_radius - 2
    assert renderer.transform.length(field.ball.radius) < STYLE.min_ball_radius - 1
    renderer.draw_world(world)
    frame = renderer.rgb_array()
    u, v = renderer.transform.to_pixel(3.0, 4.0)
    reach = int(STYLE.min_robot_radius) - 2
    # the back half of the disc (the front carries the heading mark)
    for du, dv in ((-reach, 0), (0, reach), (0, -reach)):
        assert rgb(frame, (u + du, v + dv)) == NAMED_TEAM_COLOURS["blue"]
    u, v = renderer.transform.to_pixel(12.0, 4.0)
    assert rgb(frame, (u, v)) == STYLE.ball
    # about π (r − 1)² pixels of pure ball colour inside the anti-aliased rim
    window = frame[v - 8:v + 9, u - 8:u + 9].reshape(-1, 3)
    solid = int(np.sum(np.all(window == STYLE.ball, axis=1)))
    assert solid >= 0.7 * math.pi * (STYLE.min_ball_radius - 1.5) ** 2


@pytest.mark.parametrize("heading", [0.0, math.pi / 2, 2.5, -2.0, math.pi])
@pytest.mark.parametrize("field_name", ["vss", "ssl"])  # a box robot and a round one
def test_heading_mark_is_on_the_front(field_name, heading):
    field = load_field(field_name)
    world = World(field)
    x, y = field.center[0] + 0.1 * field.length, field.center[1] - 0.1 * field.width
    world.add_robot("yellow", (x, y, heading))
    renderer = Renderer(field, size=(900, 800), show_ids=False)
    renderer.draw_world(world, show_ball=False)
    frame = renderer.rgb_array()
    t = renderer.transform
    half = field.robot.size / 2
    front = offset_pixel(t, x, y, 0.65 * half, heading)
    back = offset_pixel(t, x, y, 0.65 * half, heading + math.pi)
    assert rgb(frame, front) == STYLE.heading_mark
    assert rgb(frame, back) == NAMED_TEAM_COLOURS["yellow"]


def test_robot_ids_are_written_on_the_robots():
    world = World(load_field("vss"))
    positions = [(-0.4, 0.3), (0.2, -0.2), (0.5, 0.4)]
    for i, (x, y) in enumerate(positions):
        world.add_robot("blue" if i < 2 else "yellow", (x, y, 0.0))
    world.place_ball((0.0, -0.5))
    frames = {}
    for show in (False, True):
        renderer = Renderer(world.field, size=(900, 800), show_ids=show)
        renderer.draw_world(world)
        frames[show] = renderer.rgb_array().astype(int)
    changed = np.argwhere(np.any(frames[True] != frames[False], axis=2))  # (row, col)
    assert len(changed) > 0
    t = renderer.transform
    half = t.length(world.field.robot.size / 2)
    centres = np.array([t.to_screen(x, y)[::-1] for x, y in positions])  # (row, col)
    # every changed pixel is on one of the robots, and each robot got some
    nearest = np.min(np.abs(changed[:, None, :] - centres[None, :, :]).max(axis=2), axis=1)
    assert np.all(nearest <= half + 1)
    for centre in centres:
        assert np.any(np.abs(changed - centre).max(axis=1) <= half)


def test_team_colours_named_then_a_fixed_fallback_palette():
    renderer = Renderer(load_field("vss"), size=(300, 260))
    assert renderer.team_colour("blue") == NAMED_TEAM_COLOURS["blue"]
    assert renderer.team_colour("yellow") == NAMED_TEAM_COLOURS["yellow"]
    ants, bees = renderer.team_colour("ants"), renderer.team_colour("bees")
    assert ants != bees
    assert {ants, bees}.isdisjoint({NAMED_TEAM_COLOURS["blue"], NAMED_TEAM_COLOURS["yellow"]})
    assert renderer.team_colour("ants") == ants  # stable once given


def test_trails_are_drawn_along_the_recorded_path():
    field = load_field("vss")
    world = World(field)
    world.add_robot("blue", (-0.5, -0.3, 0.0), speed=1.0)
    world.place_ball((0.2, 0.4))
    trails = Trails()
    for _ in range(40):
        trails.record(world.state())
        world.step()
    assert len(trails.robots[0]) == 40 and len(trails.ball) == 40
    renderer = Renderer(field, size=(900, 800), show_ids=False)
    renderer.draw_world(world)
    frame_without = renderer.rgb_array()
    renderer.draw_world(world, trails=trails)
    frame = renderer.rgb_array()
    t = renderer.transform
    # halfway along the path the robot drove (now far behind it): trail, not floor
    x, y = trails.robots[0][10]
    assert rgb(frame_without, t.to_pixel(x, y)) in FLOORS
    assert rgb(frame, t.to_pixel(x, y)) not in FLOORS
    bounded = Trails(max_points=5)
    for _ in range(9):
        bounded.record(world.state())
    assert len(bounded.robots[0]) == 5


def test_overlays_cross_points_rect_circle_polyline_and_hud():
    field = load_field("arena")
    renderer = Renderer(field, size=(600, 600))
    renderer.draw(None)
    empty = renderer.rgb_array()
    renderer.draw(None, overlays=[
        Cross((5.0, 5.0), colour=(255, 0, 255)),
        Points([(20.0, 20.0)], colour=(0, 0, 255), radius=4),
        Rect(-5.0, 20.0, 0.0, 25.0, colour=(255, 0, 0, 128)),
        Circle((15.0, -2.0), 2.0, colour=(0, 255, 255), width=0),
        Polyline([(0.0, 10.0), (10.0, 10.0)], colour=(255, 255, 0), width=3),
        Hud(["score 0 : 0", "t = 1.00 s"]),
    ])
    frame = renderer.rgb_array()
    t = renderer.transform
    assert rgb(frame, t.to_pixel(5.0, 5.0)) == (255, 0, 255)
    assert rgb(frame, t.to_pixel(20.0, 20.0)) == (0, 0, 255)
    assert rgb(frame, t.to_pixel(15.0, -2.0)) == (0, 255, 255)
    assert rgb(frame, t.to_pixel(5.0, 10.0)) == (255, 255, 0)
    # a translucent rectangle blends half red into the floor
    under = rgb(empty, t.to_pixel(-2.5, 22.5))
    over = rgb(frame, t.to_pixel(-2.5, 22.5))
    assert over[0] == pytest.approx((under[0] + 255) / 2, abs=2)
    assert over[1] == pytest.approx(under[1] / 2, abs=2)
    # the HUD: a translucent panel in the top left corner, with light text on it
    r, g, b, a = STYLE.hud_back
    for u, v in ((7, 7), (9, 12)):
        below = np.array(rgb(empty, (u, v)), dtype=float)
        expected = below + (np.array((r, g, b)) - below) * a / 255
        assert np.allclose(rgb(frame, (u, v)), expected, atol=2)
    panel = frame[6:60, 6:120].reshape(-1, 3)
    assert np.any(np.all(panel >= np.array(STYLE.hud_text) - 10, axis=1))
    assert not np.any(np.all(empty[6:60, 6:120].reshape(-1, 3) >= 200, axis=1))


def test_human_mode_without_a_display_draws_off_screen():
    renderer = Renderer(load_field("vss"), mode="human", size=(320, 280))
    assert not renderer.has_window  # SDL_VIDEODRIVER=dummy
    renderer.draw(None)
    renderer.present()
    assert renderer.rgb_array().shape == (280, 320, 3)
    renderer.close()


def test_same_state_same_picture():
    world = World(load_field("ssl"))
    world.add_robot("blue", (1.0, 0.5, 0.3))
    world.add_robot("red", (-1.0, -0.5, 2.0))
    a = Renderer(world.field)
    b = Renderer(world.field)
    a.draw_world(world)
    b.draw_world(world)
    assert np.array_equal(a.rgb_array(), b.rgb_array())


@pytest.mark.parametrize("name", bundled_names("fields"))
def test_render_field_png_writes_a_png_of_every_bundled_field(tmp_path, name):
    out = render_field_png(load_field(name), tmp_path / f"{name}.png")
    with Image.open(out) as image:
        assert image.format == "PNG"
        pixels = np.asarray(image.convert("RGB"))
    colours = {(int(r), int(g), int(b)) for r, g, b in pixels.reshape(-1, 3)[::97]}
    assert colours & FLOORS and STYLE.wall in colours


def test_render_world_png(tmp_path):
    world = World(load_field("vss"))
    world.add_robot("blue", (0.0, 0.3, 0.0))
    out = render_world_png(world, tmp_path / "sub" / "world.png", size=(400, 350),
                           show_ids=False)
    with Image.open(out) as image:
        assert image.size == (400, 350)
        frame = np.asarray(image.convert("RGB"))
    t = Renderer(world.field, size=(400, 350)).transform
    assert rgb(frame, t.to_pixel(0.0, 0.3)) == NAMED_TEAM_COLOURS["blue"]

"""Known answers for the pymunk world: unicycle arcs, rolling, bouncing, tunnelling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccer_sim import Command, World, load_field
from soccer_sim.sim.field import GRAVITY, FieldSpec


def _with(field: FieldSpec, **ball: float) -> FieldSpec:
    return field.model_copy(update={"ball": field.ball.model_copy(update=ball)})


def test_unicycle_circle_matches_exact_circle_without_slip() -> None:
    v, w = 1.0, 0.5
    radius = v / w
    world = World(load_field("arena"))
    me = world.add_robot("blue", (0.0, 0.0, 0.0), speed=v, turn_rate=w)
    world.set_command(me, Command(v, w))
    worst_radial = worst_slip = 0.0
    prev = world.robot_state(me)
    for _ in range(int(10.0 / world.control_dt)):
        world.step()
        now = world.robot_state(me)
        # exact circle: centre (0, R) for a start at the origin heading +x
        worst_radial = max(worst_radial, abs(math.hypot(now.x, now.y - radius) - radius))
        # sideways slip: displacement across the wheels' mean heading over the tick
        mid = 0.5 * (prev.theta + now.theta)
        dx, dy = now.x - prev.x, now.y - prev.y
        worst_slip = max(worst_slip, abs(-dx * math.sin(mid) + dy * math.cos(mid))
                         / world.control_dt)
        prev = now
    assert worst_radial < 1e-3
    assert worst_slip < 1e-3
    assert now.theta == pytest.approx(w * 10.0, abs=1e-6)


def test_straight_line_keeps_heading_and_speed() -> None:
    world = World(load_field("arena"))
    me = world.add_robot("blue", (0.0, 0.0, 0.3), speed=2.0)
    world.run(2.0, {me: Command(2.0, 0.0)})
    s = world.robot_state(me)
    assert s.theta == pytest.approx(0.3, abs=1e-9)
    assert s.x == pytest.approx(4.0 * math.cos(0.3), abs=1e-6)
    assert s.y == pytest.approx(4.0 * math.sin(0.3), abs=1e-6)


def test_speed_turn_rate_and_acceleration_limits_are_enforced() -> None:
    field = load_field("vss")
    spec = field.robot
    world = World(field)
    me = world.add_robot("blue", (0.0, 0.0, 0.0))
    world.step({me: Command(10 * spec.max_speed, 10 * spec.max_turn_rate)})
    v, w = world.driven(me)
    assert v == pytest.approx(spec.max_accel * world.control_dt)
    assert w == pytest.approx(spec.max_angular_accel * world.control_dt)
    world.run(2.0)
    v, w = world.driven(me)
    # at full speed the grip, not the turn-rate limit, caps ω: |v·ω| ≤ 0.9·F/m
    grip = 0.9 * spec.drive_force / spec.mass
    assert v == spec.max_speed
    assert w == pytest.approx(min(spec.max_turn_rate, grip / spec.max_speed))
    assert w < spec.max_turn_rate  # vss: 0.9 · 9.81 / 1.5 = 5.9 rad/s < 20 rad/s
    s = world.robot_state(me)
    assert math.hypot(s.vx, s.vy) == pytest.approx(spec.max_speed, rel=1e-6)
    assert s.omega == pytest.approx(w, rel=1e-6)


def test_ball_rolls_to_the_coulomb_stopping_distance() -> None:
    mu, v0 = 0.05, 5.0
    field = _with(load_field("arena"), rolling_friction=mu)
    world = World(field)
    world.place_ball((-8.0, 10.0), (v0, 0.0))
    world.run(v0 / (mu * GRAVITY) + 1.0)
    ball = world.ball_state()
    expected = v0**2 / (2 * mu * GRAVITY)  # 25.48 m
    assert ball.x + 8.0 == pytest.approx(expected, rel=0.01)
    assert abs(ball.y - 10.0) < 1e-9
    assert math.hypot(ball.vx, ball.vy) < 1e-9


def test_head_on_bounce_leaves_at_restitution_times_speed() -> None:
    field = _with(load_field("arena"), rolling_friction=0.0, restitution=0.8)
    e = field.ball.restitution * field.wall.restitution  # pymunk multiplies them
    world = World(field)
    x_max = field.bounds[2]
    world.place_ball((x_max - 3.0, 10.0), (4.0, 0.0))
    before = after = None
    for _ in range(240):
        vx = world.ball_state().vx
        world.step()
        if world.ball_state().vx < 0:
            before, after = vx, world.ball_state().vx
            break
    assert before is not None and after is not None
    assert -after == pytest.approx(e * before, rel=0.01)


@pytest.mark.parametrize("name", ["vss", "ssl"])
def test_ball_at_max_speed_never_leaves_the_field(name: str) -> None:
    field = load_field(name)
    rng = np.random.default_rng(1234)
    x0, y0, x1, y1 = field.bounds
    assert field.goal is not None
    depth, half_goal = field.goal.depth, field.goal.width / 2
    speed = field.ball.max_speed
    # Contacts are found after the fact: the ball may sink up to one step's travel
    # into a wall before it is pushed back, but its centre must never get past it.
    r = field.ball.radius - speed * (1 / 240)
    escaped = []
    for trial in range(1000):
        world = World(field, seed=trial)
        angle = rng.uniform(-math.pi, math.pi)
        start = (rng.uniform(x0 + 0.2, x1 - 0.2), rng.uniform(y0 + 0.2, y1 - 0.2))
        world.place_ball(start, (speed * math.cos(angle), speed * math.sin(angle)))
        for _ in range(45):
            world.step()
            b = world.ball_state()
            in_field = x0 <= b.x - r and b.x + r <= x1 and y0 <= b.y - r and b.y + r <= y1
            in_goal = abs(b.y - field.center[1]) <= half_goal \
                and x0 - depth <= b.x - r and b.x + r <= x1 + depth
            if not (in_field or in_goal):
                escaped.append((trial, b))
                break
    assert escaped == []


def test_thousand_kicks_in_the_arena_corner_stay_inside() -> None:
    # The arena is large, so aim every kick at a wall from close by.
    field = load_field("arena")
    x0, y0, x1, y1 = field.bounds
    rng = np.random.default_rng(99)
    for trial in range(1000):
        world = World(field)
        angle = rng.uniform(-math.pi, math.pi)
        start = (x1 - 0.5, y1 - 0.5) if trial % 2 else (x0 + 0.5, y0 + 0.5)
        world.place_ball(start, (30.0 * math.cos(angle), 30.0 * math.sin(angle)))
        for _ in range(6):
            world.step()
        b = world.ball_state()
        assert x0 <= b.x <= x1 and y0 <= b.y <= y1, (trial, b)


def test_robots_driven_into_walls_stay_inside() -> None:
    field = load_field("vss")
    x0, y0, x1, y1 = field.bounds
    rng = np.random.default_rng(7)
    world = World(field)
    ids = []
    for i in range(6):
        pose = (rng.uniform(x0 + 0.15, x1 - 0.15), -0.5 + 0.2 * i, rng.uniform(-math.pi, math.pi))
        ids.append(world.add_robot("blue" if i % 2 else "yellow", pose))
    commands = {i: Command(field.robot.max_speed, 0.0) for i in ids}
    assert field.goal is not None
    depth, half_mouth = field.goal.depth, field.goal.width / 2
    for _ in range(int(3.0 / world.control_dt)):
        world.step(commands)
        for i in ids:
            s = world.robot_state(i)
            in_mouth = abs(s.y) - field.robot.size / 2 < half_mouth  # overlaps the mouth
            x_lo, x_hi = (x0 - depth, x1 + depth) if in_mouth else (x0, x1)
            # the centre stays at least half a side (less 2 mm of contact slop) inside
            # every wall, and beyond a goal line only within the goal mouth
            half = field.robot.size / 2 - 2e-3
            assert x_lo + half <= s.x <= x_hi - half, (i, s)
            assert y0 + half <= s.y <= y1 - half, (i, s)
            if not in_mouth:
                assert x0 + half <= s.x <= x1 - half, (i, s)


def test_robot_pushes_the_ball_and_can_be_pushed() -> None:
    field = load_field("vss")
    world = World(field)
    pusher = world.add_robot("blue", (-0.4, 0.0, 0.0))
    other = world.add_robot("yellow", (0.3, 0.3, math.pi / 2))
    world.place_ball((-0.3, 0.0))
    world.run(0.6, {pusher: Command(1.0, 0.0)})
    ball = world.ball_state()
    assert ball.x > -0.2 and ball.vx > 0.3
    # now drive into the idle robot from the side: it must move
    before = world.robot_state(other)
    world.place_robot(pusher, (0.15, 0.3, 0.0))
    world.place_ball((-0.6, -0.5))
    world.run(0.8, {pusher: Command(1.0, 0.0), other: Command(0.0, 0.0)})
    after = world.robot_state(other)
    assert after.x - before.x > 0.05


def test_kicker_sets_ball_speed_from_the_robot_front() -> None:
    field = load_field("ssl")
    world = World(field)
    me = world.add_robot("blue", (0.0, 0.0, 0.0))
    gap = field.robot.size / 2 + field.ball.radius + 0.005
    world.place_ball((gap, 0.0))
    assert world.kick(me, 4.0)
    b = world.ball_state()
    assert (b.vx, b.vy) == pytest.approx((4.0, 0.0), abs=1e-9)
    # out of reach: behind the robot
    world.place_ball((-gap, 0.0))
    assert not world.kick(me, 4.0)
    # through a command
    world.place_ball((gap, 0.0))
    world.step({me: Command(0.0, 0.0, kick=20.0)})
    assert world.ball_state().vx == pytest.approx(field.robot.kicker.max_speed, rel=0.02)


def test_goal_sensor_reports_each_goal_once_and_only_full_crossings() -> None:
    field = load_field("vss")
    x0 = field.bounds[0]
    r = field.ball.radius
    world = World(field)
    world.place_ball((x0 + 0.3, 0.05), (-1.5, 0.0))
    goals = []
    for _ in range(120):
        events = world.step()
        goals += [e for e in events if e.kind == "goal"]
        if events and len(goals) == 1 and events[-1].kind == "goal":
            # the whole ball was behind the line when the event fired (the sensor is
            # touched in the physics step the centre passes x0 - r; allow that step)
            x_at_event = world.ball_state().x + 1.5 * (world.time - goals[0].time)
            assert x_at_event <= x0 - r + 1.5 * world.physics_dt
    assert [g.side for g in goals] == ["left"]
    # A ball that rolls to a stop with its centre on the line (half of it in) is no goal:
    # at μ = 0.05 it stops v²/(2μg) from where it started.
    mu = field.ball.rolling_friction
    world = World(field)
    distance = 0.3
    world.place_ball((x0 + distance, 0.0), (-math.sqrt(2 * mu * GRAVITY * distance), 0.0))
    events = []
    for _ in range(150):
        events += world.step()
    ball = world.ball_state()
    assert abs(ball.x - x0) < 0.01 and ball.vx == 0.0  # it did reach the line
    assert [e for e in events if e.kind == "goal"] == []


def _exact_arc(x: float, y: float, theta: float, v: float, w: float,
               t: float) -> tuple[float, float, float]:
    if abs(w) < 1e-12:
        return x + v * t * math.cos(theta), y + v * t * math.sin(theta), theta
    return (x + v / w * (math.sin(theta + w * t) - math.sin(theta)),
            y - v / w * (math.cos(theta + w * t) - math.cos(theta)), theta + w * t)


def test_changing_commands_follow_the_exact_unicycle_without_delay() -> None:
    # A new (v, ω) every tick, within the arena robot's ramps: the robot must trace the
    # exact piecewise-arc unicycle path, heading included (no one-step actuation lag).
    world = World(load_field("arena"))
    me = world.add_robot("blue", (0.0, 0.0, 0.4), speed=3.0)
    rng = np.random.default_rng(5)
    x, y, theta = 0.0, 0.0, 0.4
    worst = 0.0
    for _ in range(180):
        v, w = rng.uniform(2.5, 3.5), rng.uniform(-6.0, 6.0)
        world.step({me: Command(v, w)})
        x, y, theta = _exact_arc(x, y, theta, v, w, world.control_dt)
        s = world.robot_state(me)
        worst = max(worst, math.hypot(s.x - x, s.y - y))
        assert s.theta == pytest.approx(theta, abs=1e-9)
    assert worst < 1e-3, worst


def test_turning_in_place_from_rest_reaches_the_commanded_angle() -> None:
    world = World(load_field("arena"))
    me = world.add_robot("blue", (0.0, 0.0, 0.0))
    world.run(0.5, {me: Command(0.0, 8.0)})
    s = world.robot_state(me)
    assert s.theta == pytest.approx(4.0, abs=1e-9)
    assert math.hypot(s.x, s.y) < 1e-9


@pytest.mark.parametrize("name", ["vss", "ssl", "arena"])
def test_full_speed_full_turn_commands_do_not_skid(name: str, slip_probe) -> None:
    # Commanding the speed and turn limits at once asks for more sideways force than
    # the wheels hold on vss and ssl; the world caps ω there, so nothing slides.
    field = load_field(name)
    spec = field.robot
    world = World(field)
    x0, y0, _, _ = field.bounds
    world.place_ball((x0 + 0.05, y0 + 0.05))  # out of the robot's way
    me = world.add_robot("blue", (*field.center, 0.0))
    worst = slip_probe(world, me)
    world.run(1.5, {me: Command(spec.max_speed, spec.max_turn_rate)})
    s = world.robot_state(me)
    assert math.hypot(s.vx, s.vy) == pytest.approx(spec.max_speed, rel=1e-6)
    assert worst() < 1e-3, worst()


def test_reported_velocity_is_the_unicycles_whatever_the_physics_rate() -> None:
    # pymunk's body velocity runs along the next step's chord; the World reports the
    # unicycle's velocity v·(cos θ, sin θ), the same at 240 Hz and 960 Hz physics.
    for physics_dt in (1 / 240, 1 / 960):
        world = World(load_field("arena"), physics_dt=physics_dt)
        me = world.add_robot("blue", (0.0, 0.0, 0.0), speed=8.0, turn_rate=20.0)
        world.run(10 / 60, {me: Command(8.0, 20.0)})
        s = world.robot_state(me)
        assert (s.vx, s.vy) == pytest.approx((8 * math.cos(s.theta), 8 * math.sin(s.theta)),
                                             abs=1e-9)
        assert world.state().robots[me, 3:5] == pytest.approx([s.vx, s.vy])

"""Drills: one robot, one target (a scripted point or the real ball), metrics.

A drill is a YAML file (keys and units in ``drills/README.md``). The robot runs
in the real pymunk :class:`~soccer_sim.sim.world.World`; a scripted target is a
non-physical :class:`~soccer_sim.sim.observation.PointTarget` handed to the
controller through ``world.observe(id, target=...)``; a ball target is the
world's ball, kicked at ``velocity`` at t = 0.

Capture is tested continuously, not only at control ticks: within each tick
the robot's command is constant, so its path is a known circle arc (or line)
from the pose at the tick's start, and a scripted target's path is exact. The
first instant within the tick where the distance is at most the capture
distance is found by sampling the tick and refining by bisection. For a ball
(whose motion between ticks is interpolated linearly) capture means touching:
centre distance <= robot radius + ball radius + ``capture_radius``; for a
scripted point target it is centre distance <= ``capture_radius``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, ValidationError

from ..control import (
    ControllerCrash,
    ControllerNameError,
    ControllerSpec,
    Failure,
    Guard,
    build,
    check_buildable,
    checked_command,
    parse_spec,
    telemetry,
)
from ..control import resolve as resolve_controller
from ..errors import ConfigError
from ..resources import resolve
from ..sim.config import MAX_SEED, Spec, load_yaml, validate
from ..sim.field import MAX_OBSTACLES, FieldSpec, ObstacleSpec, RobotSpec, load_field
from ..sim.observation import PointTarget
from ..sim.sensing import SensingSpec, Sensor
from ..sim.world import World
from .steps import MAX_CONTROL_STEP, MAX_PHYSICS_STEP, MIN_STEP, TimeSteps

Vec2 = tuple[float, float]
Coordinate = Annotated[float, Field(ge=-10_000.0, le=10_000.0)]  # m
Point = tuple[Coordinate, Coordinate]  # m
Velocity = tuple[Annotated[float, Field(ge=-100.0, le=100.0)],
                 Annotated[float, Field(ge=-100.0, le=100.0)]]  # m/s
Angle = Annotated[float, Field(ge=-1000.0, le=1000.0)]  # rad, any turn count a user writes
MAX_DRILL_DURATION = 3600.0  # s

_SAMPLES_PER_TICK = 16  # sub-samples of each tick searched for the closest approach


# --------------------------------------------------------------------- specs
class ScriptedTarget(Spec):
    """A point target that moves by script and ignores physics (the paper's)."""

    kind: Literal["scripted"] = "scripted"
    motion: Literal["line", "circle", "random"] = "line"
    position: Point  # m, at t = 0
    speed: float = Field(ge=0.0, le=100.0)  # m/s, constant
    heading: Angle = 0.0  # rad, θ_b0 at t = 0
    # rad/s: circle: the constant turn rate ω_b; random: the largest |ω| drawn
    turn_rate: float = Field(0.0, ge=-100.0, le=100.0)
    # s, random: a new turn rate this often (at most 360,000 draws in the longest drill)
    change_interval: float = Field(0.5, ge=0.01, le=MAX_DRILL_DURATION)


class BallTarget(Spec):
    """The world's real ball, kicked at t = 0; it rolls with friction and bounces."""

    kind: Literal["ball"]
    position: Point  # m
    velocity: Velocity = (0.0, 0.0)  # m/s, the kick (clamped to the ball's max_speed)


class DrillRobot(Spec):
    """The robot's start and, optionally, limits that override the field's robot."""

    pose: tuple[Coordinate, Coordinate, Angle]  # x m, y m, heading rad
    speed: float = Field(0.0, ge=0.0, le=100.0)  # m/s, moving forward at this from t = 0
    # The same ranges as the field's robot (fields/README.md).
    max_speed: float | None = Field(None, gt=0.0, le=20.0)  # m/s
    max_turn_rate: float | None = Field(None, gt=0.0, le=1000.0)  # rad/s
    max_accel: float | None = Field(None, gt=0.0, le=10_000.0)  # m/s²
    max_angular_accel: float | None = Field(None, gt=0.0, le=1e7)  # rad/s²
    size: float | None = Field(None, ge=0.01, le=5.0)  # m
    shape: Literal["box", "circle"] | None = None
    # [-], μ: the grip caps |v·ω| and ramps
    wheel_grip: float | None = Field(None, gt=0.0, le=1000.0)
    motor_force: float | None = Field(None, gt=0.0, le=1e6)  # N
    motor_torque: float | None = Field(None, gt=0.0, le=1e6)  # N·m

    def overrides(self) -> dict[str, Any]:
        """The field robot keys this drill changes."""
        keys = ("max_speed", "max_turn_rate", "max_accel", "max_angular_accel", "size", "shape",
                "wheel_grip", "motor_force", "motor_torque")
        return {k: getattr(self, k) for k in keys if getattr(self, k) is not None}


class DrillSpec(TimeSteps):
    """A whole drill file (``control_rate`` / ``physics_rate`` in Hz are read as the
    steps, see :mod:`.steps`)."""

    name: str = ""  # defaults to the file's stem
    description: str = ""
    field: str = "arena"  # bundled field name or path (relative to the drill file)
    duration: float = Field(gt=0.0, le=MAX_DRILL_DURATION)  # s, time limit
    capture_radius: float = Field(0.01, ge=0.0, le=100.0)  # m
    # s, one controller tick (240 Hz) and one pymunk step (a whole number per tick)
    control_dt: float = Field(1 / 240, ge=MIN_STEP, le=MAX_CONTROL_STEP)
    physics_dt: float = Field(1 / 240, ge=MIN_STEP, le=MAX_PHYSICS_STEP)
    seed: int = Field(0, ge=0, le=MAX_SEED)  # default seed (random maneuvers, world rng)
    robot: DrillRobot
    target: ScriptedTarget | BallTarget
    # "NAME", "NAME[key=value,...]" or {name: ..., params: {...}} (see docs/controllers.md)
    controller: ControllerSpec = Field(default_factory=lambda: ControllerSpec(name="pure_pursuit"))
    controller_params: dict[str, Any] = Field(default_factory=dict)  # more keyword arguments
    # added to the field's (physical too)
    obstacles: tuple[ObstacleSpec, ...] = Field((), max_length=MAX_OBSTACLES)
    # what the controller sees: noise, latency, dropped frames (default: exact)
    sensing: SensingSpec = Field(default_factory=SensingSpec)


@dataclass(frozen=True)
class Drill:
    """A validated drill: its spec, the field it runs on and the robot it drives."""

    spec: DrillSpec
    name: str
    file: str
    field: FieldSpec  # the field with the drill's obstacles added
    robot: RobotSpec  # the field's robot with the drill's overrides


def _locate(located: Any, path: tuple[str | int, ...]) -> tuple[int | None, int | None]:
    pos = located.value_position(path)
    return (pos[0], pos[1]) if pos else (None, None)


def load_drill(name_or_path: str | Path) -> Drill:
    """Load and check a drill by bundled name or path; errors are located ConfigErrors."""
    path = resolve("drills", name_or_path)
    data, located = load_yaml(path)
    return build_drill(data, located, str(path))


def build_drill(data: Any, located: Any = None, file: str = "<input>") -> Drill:
    """Check a drill given as parsed YAML (a mapping); ``file`` names it in errors.

    A relative ``field`` path is looked up beside ``file`` first.
    """
    from ..sim.config import parse_yaml

    path = Path(file)
    if located is None:
        located = parse_yaml("{}", file)[1]
    if not isinstance(data, Mapping):
        raise ConfigError("the document must be a mapping of keys", file=file, line=1, column=1)
    data = dict(data)

    def error(message: str, *key: str | int) -> ConfigError:
        line, col = _locate(located, key)
        return ConfigError(message, file=file, line=line, column=col,
                           key_path="".join(f"[{k}]" if isinstance(k, int) else
                                            (f".{k}" if i else k) for i, k in enumerate(key)))

    # The target is validated on its own so errors read target.speed, not the
    # union branch pydantic tried.
    raw_target = data.get("target")
    if isinstance(raw_target, Mapping):
        kind = raw_target.get("kind", "scripted")
        models: dict[str, type[Spec]] = {"scripted": ScriptedTarget, "ball": BallTarget}
        model = models.get(kind) if isinstance(kind, str) else None
        if model is None:
            raise error(f"unknown target kind {kind!r} (known: ball, scripted)",
                        "target", "kind")
        data["target"] = validate(model, raw_target, located, file, prefix=("target",))
    spec = validate(DrillSpec, data, located, file)

    field_ref = spec.field
    beside = path.parent / field_ref
    try:
        base = load_field(beside if beside.suffix in {".yaml", ".yml"} and beside.is_file()
                          else field_ref)
    except ConfigError as exc:
        if exc.file == field_ref:  # the name itself is bad, not the field file
            raise error(exc.message, "field") from None
        raise
    field_spec = base
    if spec.obstacles:
        field_spec = base.model_copy(update={"obstacles": base.obstacles + spec.obstacles})
        for k, obstacle in enumerate(spec.obstacles):
            if not base.contains(obstacle.center):
                raise error("obstacle centre is outside the field", "obstacles", k, "center")

    try:
        robot = RobotSpec.model_validate({**base.robot.model_dump(), **spec.robot.overrides()})
    except ValidationError as exc:
        first = exc.errors(include_url=False)[0]
        where = ".".join(str(p) for p in first["loc"])
        raise error(f"robot limits: {where}: {first['msg']}", "robot") from None
    short_side = min(field_spec.length, field_spec.width)
    if 2 * robot.radius > short_side / 8:
        raise error("the robot is too large for the field (it must fit 8 times across)",
                    "robot", "size")
    if len(field_spec.obstacles) > MAX_OBSTACLES:
        raise error(f"the field and the drill hold more than {MAX_OBSTACLES} obstacles",
                    "obstacles")
    for k, obstacle in enumerate(spec.obstacles):
        if obstacle.radius > short_side / 4:
            raise error("is too large for the field (at most a quarter of its short side)",
                        "obstacles", k, "radius")
    if spec.robot.speed > robot.max_speed:
        raise error(f"speed {spec.robot.speed:g} m/s exceeds the robot's max_speed "
                    f"{robot.max_speed:g} m/s", "robot", "speed")
    x, y, _ = spec.robot.pose
    if not field_spec.contains((x, y), robot.radius):
        raise error("the robot must start inside the field", "robot", "pose")
    for obstacle in field_spec.obstacles:
        if math.hypot(x - obstacle.center[0], y - obstacle.center[1]) \
                < obstacle.radius + robot.radius:
            raise error(f"the robot starts overlapping the obstacle at {obstacle.center}",
                        "robot", "pose")
    # A scripted target may leave the field later (it ignores walls), but it must
    # start where the robot could reach it; a ball must start on the floor, clear
    # of the obstacles.
    ball = isinstance(spec.target, BallTarget)
    target_margin = field_spec.ball.radius if ball else 0.0
    if not field_spec.contains(spec.target.position, target_margin):
        raise error("the target must start inside the field", "target", "position")
    if ball:
        tx, ty = spec.target.position
        for obstacle in field_spec.obstacles:
            if math.hypot(tx - obstacle.center[0], ty - obstacle.center[1]) \
                    < obstacle.radius + field_spec.ball.radius:
                raise error(f"the ball starts overlapping the obstacle at {obstacle.center}",
                            "target", "position")
    _check_controller(spec, error)
    name = spec.name or path.stem
    return Drill(spec, name, file, field_spec, robot)


def _check_controller(spec: DrillSpec, error: Callable[..., ConfigError]) -> None:
    """Build the drill's controller once: a bad name, parameter or ``__init__`` is a
    located error before anything runs."""
    clash = sorted(set(spec.controller.params) & set(spec.controller_params))
    if clash:
        raise error(f"parameter {clash[0]!r} is given in controller and in controller_params",
                    "controller_params")
    try:
        check_drill_controller(drill_controller_spec(spec), defaults=_speed_default(spec))
    except ControllerNameError as exc:
        param = exc.param
        if param is not None and param in spec.controller_params:
            raise error(exc.message, "controller_params", param) from None
        if param is not None and param in spec.controller.params:
            raise error(exc.message, "controller", "params", param) from None
        raise error(exc.message, "controller") from None


def check_drill_controller(spec: ControllerSpec | str, *, key_path: str = "",
                           defaults: dict[str, Any] | None = None) -> ControllerSpec:
    """:func:`~soccer_sim.control.check_buildable`, and a robot controller: a drill
    has one robot, which a team controller cannot drive (ControllerNameError)."""
    checked = check_buildable(spec, key_path=key_path, defaults=defaults)
    if checked.name == "keyboard":
        # a drill is simulated before it is shown: no key is ever held, the robot idles
        raise ControllerNameError("keyboard: nobody can drive a drill (it is simulated "
                                  "before it is shown); drive in a match with --human",
                                  key_path=key_path)
    if resolve_controller(checked.name).kind == "team":
        raise ControllerNameError(f"{checked.label!r} is a team controller, which cannot run "
                                  "a drill (one robot): give a robot controller",
                                  key_path=key_path)
    return checked


def drill_controller_spec(spec: DrillSpec) -> ControllerSpec:
    """The drill's controller with ``controller_params`` merged into its parameters
    (``build_drill`` has refused a parameter given in both)."""
    if not spec.controller_params:
        return spec.controller
    return spec.controller.with_params(**spec.controller_params)


def _speed_default(spec: DrillSpec) -> dict[str, Any]:
    """A robot that starts moving drives at that speed when its controller takes one.

    A robot that starts at rest is not asked to stay there: the controller's own
    default (the robot's max speed) applies.
    """
    return {"speed": spec.robot.speed} if spec.robot.speed != 0 else {}


# ------------------------------------------------------------ scripted motion
class ScriptedMotion:
    """Exact position and velocity of a scripted target at any time t >= 0.

    ``random``: the turn rate is piecewise constant; every ``change_interval``
    seconds a new one is drawn uniformly from [−turn_rate, turn_rate] by
    ``np.random.default_rng(seed)``, enough pieces being drawn up front to
    cover ``duration``. Each piece is an exact circle arc.
    """

    def __init__(self, target: ScriptedTarget, seed: int, duration: float) -> None:
        self.target = target
        x, y = target.position
        if target.motion == "line":
            rates = [0.0]
            interval = math.inf
        elif target.motion == "circle":
            rates = [target.turn_rate]
            interval = math.inf
        else:
            rng = np.random.default_rng(seed)
            interval = target.change_interval
            count = math.ceil(duration / interval) + 2
            rates = [float(w) for w in rng.uniform(-abs(target.turn_rate),
                                                   abs(target.turn_rate), count)]
        self.interval = interval
        self.rates = rates
        # start state (x, y, heading) of each piece
        self.starts: list[tuple[float, float, float]] = [(x, y, target.heading)]
        for k in range(len(rates) - 1):
            self.starts.append(self._advance(*self.starts[k], rates[k], interval))

    def _advance(self, x: float, y: float, heading: float, rate: float,
                 s: float) -> tuple[float, float, float]:
        v = self.target.speed
        if abs(rate) < 1e-12:
            return x + v * s * math.cos(heading), y + v * s * math.sin(heading), heading
        h1 = heading + rate * s
        return (x + v / rate * (math.sin(h1) - math.sin(heading)),
                y - v / rate * (math.cos(h1) - math.cos(heading)), h1)

    def state(self, t: float) -> tuple[float, float, float, float, float]:
        """(x, y, heading, vx, vy) at time t."""
        k = 0 if math.isinf(self.interval) else min(int(t / self.interval), len(self.rates) - 1)
        t0 = 0.0 if k == 0 else k * self.interval
        x, y, h = self._advance(*self.starts[k], self.rates[k], t - t0)
        v = self.target.speed
        return x, y, h, v * math.cos(h), v * math.sin(h)

    def point(self, t: float) -> PointTarget:
        """The PointTarget the controller sees at time t."""
        x, y, _, vx, vy = self.state(t)
        return PointTarget(x, y, vx, vy)


# -------------------------------------------------------------------- result
@dataclass
class Trace:
    """Per-tick samples of one run (tick starts, plus the capture instant)."""

    time: list[float] = field(default_factory=list)  # s
    robot: list[tuple[float, float, float]] = field(default_factory=list)  # x, y, θ
    target: list[tuple[float, float]] = field(default_factory=list)  # m
    omega: list[float] = field(default_factory=list)  # rad/s, driven over the next tick
    mode: list[str] = field(default_factory=list)  # controller mode for the next tick
    los: list[float] = field(default_factory=list)  # rad, λ at the sample


@dataclass(frozen=True)
class DrillResult:
    """Metrics of one run (see :meth:`metrics`) and its trace."""

    drill: str
    controller: str
    seed: int
    success: bool
    intercept_time: float | None  # s
    intercept_point: Vec2 | None  # m, the target's position at capture
    path_length: float  # m, robot path until capture or the time limit
    min_distance: float  # m, smallest robot–target centre distance
    peak_omega: float  # rad/s, largest |ω| driven
    omega_sq_integral: float  # rad²/s, ∫ω² dt
    heading_regulation_end: float | None  # s, end of the arc phase if there was one
    avoidance_time: float  # s, time spent in avoidance mode
    saturated_time: float  # s, time with ω clamped (controller's clamp or world's limits)
    duration: float  # s, simulated time
    trace: Trace
    obstacles: tuple[tuple[float, float, float], ...]  # (x, y, r) of the field's obstacles
    controller_error: str | None = None  # the controller failed: what and where (run failed)

    def metrics(self) -> dict[str, Any]:
        """The JSON-ready metrics (no trace)."""
        return {
            "drill": self.drill, "controller": self.controller, "seed": self.seed,
            "success": self.success, "intercept_time": self.intercept_time,
            "intercept_point": list(self.intercept_point) if self.intercept_point else None,
            "path_length": self.path_length, "min_distance": self.min_distance,
            "peak_omega": self.peak_omega, "omega_sq_integral": self.omega_sq_integral,
            "heading_regulation_end": self.heading_regulation_end,
            "avoidance_time": self.avoidance_time, "saturated_time": self.saturated_time,
            "duration": self.duration, "controller_error": self.controller_error,
        }


def _arc(x: float, y: float, theta: float, v: float, w: float,
         s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions after time s along the unicycle arc from (x, y, θ) at constant (v, ω)."""
    if abs(w) < 1e-9:
        return x + v * s * math.cos(theta), y + v * s * math.sin(theta)
    h = theta + w * s
    return (x + v / w * (np.sin(h) - math.sin(theta)),
            y - v / w * (np.cos(h) - math.cos(theta)))


def drill_controller(drill: Drill,
                     controller: ControllerSpec | str | None = None) -> ControllerSpec:
    """The controller a run uses: ``controller`` if given, else the drill's own."""
    if controller is None:
        return drill_controller_spec(drill.spec)
    return parse_spec(controller, key_path="controller")


def make_drill_controller(drill: Drill, controller: ControllerSpec | str | None = None) -> Any:
    """A new instance of the run's controller (see :func:`drill_controller`), given the
    drill's nonzero start speed if it takes a ``speed``."""
    return build(drill_controller(drill, controller), defaults=_speed_default(drill.spec))


FrameHook = Callable[[World, "PointTarget | None", Trace], None]
ControllerFactory = Callable[[ControllerSpec, dict[str, Any]], Any]  # (spec, defaults)


def run_drill(drill: Drill, *, seed: int | None = None,
              controller: ControllerSpec | str | None = None,
              on_tick: FrameHook | None = None, strict: bool = False,
              sensing: SensingSpec | None = None, act_timeout: float | None = None,
              make_controller: ControllerFactory | None = None,
              act_wall: float | None = None) -> DrillResult:
    """Run one episode of ``drill``; ``on_tick`` is called after every control tick.

    ``controller`` replaces the drill's own (a name, ``NAME[key=value,...]`` or a
    :class:`ControllerSpec`). A controller that fails (raises in ``__init__``,
    ``reset`` or ``act``, or answers something that is not a finite Command)
    ends the run as a failure whose ``controller_error`` says what and where,
    as in a match; with ``strict`` the exception is raised instead. ``sensing``
    replaces the drill's own sensing (what the controller sees; the world and the
    metrics stay exact).
    ``act_timeout`` (s of CPU time, with a wall-time backstop) is a budget per
    ``act`` (an overrun fails the run, see :mod:`soccer_sim.control.budget`) and
    ``act_wall`` (s) its wall-time backstop;
    ``make_controller(spec, defaults)`` builds the controller instead of
    :func:`~soccer_sim.control.build` (e.g. a proxy to a controller in another process).
    """
    spec = drill.spec
    seed = spec.seed if seed is None else seed
    ref = drill_controller(drill, controller)
    guard = Guard(strict=strict, act_timeout=act_timeout, act_wall=act_wall)
    failure: Failure | None = None
    try:
        ctrl: Any = (guard.construct(build, ref, defaults=_speed_default(spec))
                     if make_controller is None else make_controller(ref, _speed_default(spec)))
    except ControllerCrash as exc:
        if strict:
            raise exc.__cause__ or exc from None
        ctrl, failure = None, exc.failure.during("__init__")
    world = World(drill.field, physics_dt=spec.physics_dt, control_dt=spec.control_dt,
                  seed=seed)
    x0, y0, th0 = spec.robot.pose
    me = world.add_robot("blue", (x0, y0, th0), speed=spec.robot.speed, spec=drill.robot)
    motion: ScriptedMotion | None = None
    if isinstance(spec.target, BallTarget):
        world.place_ball(spec.target.position, spec.target.velocity)
        reach = drill.robot.radius + drill.field.ball.radius + spec.capture_radius
        if drill.robot.shape == "box":
            # a box touches the ball at its faces first; its enclosing circle is too far
            reach = drill.robot.size / 2 + drill.field.ball.radius + spec.capture_radius
    else:
        motion = ScriptedMotion(spec.target, seed, spec.duration)
        reach = spec.capture_radius
        # keep the ball out of the way of a scripted drill
        x_lo, y_lo, _, _ = drill.field.bounds
        world.place_ball((x_lo + 0.5, y_lo + 0.5))

    def target_now(t: float) -> tuple[PointTarget | None, float, float, float, float]:
        if motion is not None:
            p = motion.point(t)
            return p, p.x, p.y, p.vx, p.vy
        b = world.ball_state()
        return None, b.x, b.y, b.vx, b.vy

    sensor = Sensor(spec.sensing if sensing is None else sensing, seed, me)
    dt = world.control_dt
    ticks = round(spec.duration / dt)
    trace = Trace()
    point, tx, ty, tvx, tvy = target_now(0.0)
    if ctrl is not None:
        _, failure = guard.setup(ctrl.reset, world.observe(me, target=point), seed=seed)
        failure = failure and failure.during("reset")
    path = 0.0
    min_dist = math.inf
    peak_w = 0.0
    w2 = 0.0
    avoid_t = 0.0
    sat_t = 0.0
    regulation_end: float | None = None
    captured: tuple[float, Vec2, tuple[float, float, float]] | None = None
    elapsed = 0.0
    for _ in range(ticks):
        t = world.time
        r = world.robot_state(me)
        dist = math.hypot(tx - r.x, ty - r.y)
        min_dist = min(min_dist, dist)
        if dist <= reach:
            captured = (t, (tx, ty), (r.x, r.y, r.theta))
            break
        if failure is not None:
            break
        command, failure = guard.ask(ctrl.act, sensor.sense(world.observe(me, target=point)),
                                     checked_command)
        if command is None:
            break
        info = telemetry(ctrl)
        world.step({me: command})
        v, w = world.driven(me)
        mode = str(info.get("mode", "-"))
        # Saturated: the controller clamped ω itself, or the world drove less than
        # it asked for (turn-rate limit, grip or ramp).
        saturated = bool(info.get("saturated")) or abs(w) < abs(command.omega) - 1e-9
        trace.time.append(t)
        trace.robot.append((r.x, r.y, r.theta))
        trace.target.append((tx, ty))
        trace.omega.append(w)
        trace.mode.append(mode)
        trace.los.append(math.atan2(ty - r.y, tx - r.x))
        if info.get("switch_time") is not None:
            regulation_end = float(info["switch_time"])
        r1 = world.robot_state(me)
        next_point, nx, ny, nvx, nvy = target_now(world.time)
        # Search the tick for the first instant within reach.
        if dist - (abs(v) + math.hypot(tvx, tvy) + math.hypot(nvx, nvy)) * dt <= reach:
            hit = _first_contact(r.x, r.y, r.theta, v, w, motion, t, (tx, ty), (nx, ny),
                                 dt, reach)
            if hit is not None:
                s, (cx, cy), (px, py) = hit
                path += abs(v) * s
                w2 += w * w * s
                peak_w = max(peak_w, abs(w))
                avoid_t += s if mode == "avoid" else 0.0
                sat_t += s if saturated else 0.0
                min_dist = min(min_dist, math.hypot(cx - px, cy - py))
                captured = (t + s, (cx, cy), (px, py, r.theta + w * s))
                elapsed = t + s
                break
            else:
                min_dist = min(min_dist, _closest(r.x, r.y, r.theta, v, w, motion, t,
                                                  (tx, ty), (nx, ny), dt))
        path += math.hypot(r1.x - r.x, r1.y - r.y)
        w2 += w * w * dt
        peak_w = max(peak_w, abs(w))
        avoid_t += dt if mode == "avoid" else 0.0
        sat_t += dt if saturated else 0.0
        point, tx, ty, tvx, tvy = next_point, nx, ny, nvx, nvy
        elapsed = world.time
        if on_tick is not None:
            on_tick(world, point, trace)
    else:
        r = world.robot_state(me)
        min_dist = min(min_dist, math.hypot(tx - r.x, ty - r.y))
    if captured is not None:
        tc, (cx, cy), (px, py, pth) = captured
        trace.time.append(tc)
        trace.robot.append((px, py, pth))
        trace.target.append((cx, cy))
        trace.omega.append(0.0)
        trace.mode.append("captured")
        trace.los.append(math.atan2(cy - py, cx - px))
        elapsed = tc
    else:
        r = world.robot_state(me)
        trace.time.append(world.time)
        trace.robot.append((r.x, r.y, r.theta))
        trace.target.append((tx, ty))
        trace.omega.append(0.0)
        trace.mode.append("end")
        trace.los.append(math.atan2(ty - r.y, tx - r.x))
    obstacles = tuple((o.center[0], o.center[1], o.radius) for o in drill.field.obstacles)
    return DrillResult(
        drill=drill.name, controller=ref.label, seed=seed,
        success=captured is not None,
        intercept_time=captured[0] if captured else None,
        intercept_point=captured[1] if captured else None,
        path_length=path, min_distance=min_dist, peak_omega=peak_w, omega_sq_integral=w2,
        heading_regulation_end=regulation_end, avoidance_time=avoid_t, saturated_time=sat_t,
        duration=elapsed, trace=trace, obstacles=obstacles,
        controller_error=None if failure is None else str(failure))


def _target_path(motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2,
                 dt: float, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if motion is not None:
        xs, ys = zip(*(motion.state(t + si)[:2] for si in s), strict=True)
        return np.array(xs), np.array(ys)
    f = s / dt
    return start[0] + f * (end[0] - start[0]), start[1] + f * (end[1] - start[1])


def _distances(x: float, y: float, theta: float, v: float, w: float,
               motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2, dt: float,
               s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                       np.ndarray, np.ndarray]:
    rx, ry = _arc(x, y, theta, v, w, s)
    bx, by = _target_path(motion, t, start, end, dt, s)
    return np.hypot(bx - rx, by - ry), rx, ry, bx, by


def _golden_minimum(distance: Callable[[np.ndarray], np.ndarray], s: np.ndarray,
                    d: np.ndarray) -> float:
    """The instant of closest approach near the best of the samples ``s`` (distances
    ``d``), refined by golden-section search between its neighbours."""
    k = int(np.argmin(d))
    lo, hi = float(s[max(k - 1, 0)]), float(s[min(k + 1, len(s) - 1)])
    g = (math.sqrt(5) - 1) / 2
    for _ in range(40):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        da, db = distance(np.array([a, b]))
        if da < db:
            hi = b
        else:
            lo = a
    return (lo + hi) / 2


def _closest(x: float, y: float, theta: float, v: float, w: float,
             motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2,
             dt: float) -> float:
    """Smallest robot–target distance within one tick (samples, then golden search)."""
    def distance(at: np.ndarray) -> np.ndarray:
        return _distances(x, y, theta, v, w, motion, t, start, end, dt, at)[0]

    s = np.linspace(0.0, dt, _SAMPLES_PER_TICK + 1)
    d = distance(s)
    best = _golden_minimum(distance, s, d)
    return float(min(d.min(), distance(np.array([best]))[0]))


def _first_contact(x: float, y: float, theta: float, v: float, w: float,
                   motion: ScriptedMotion | None, t: float, start: Vec2, end: Vec2,
                   dt: float, reach: float) -> tuple[float, Vec2, Vec2] | None:
    """(s, target point, robot point) of the first instant within ``reach``, or None."""
    def distance(at: np.ndarray) -> np.ndarray:
        return _distances(x, y, theta, v, w, motion, t, start, end, dt, at)[0]

    s = np.linspace(0.0, dt, _SAMPLES_PER_TICK + 1)
    d = distance(s)
    inside = np.nonzero(d <= reach)[0]
    if len(inside):
        hi = float(s[inside[0]])
        lo = float(s[inside[0] - 1]) if inside[0] > 0 else 0.0
    else:
        # The closest approach may fall between two samples.
        k = int(np.argmin(d))
        best = _golden_minimum(distance, s, d)
        if distance(np.array([best]))[0] > reach:
            return None
        lo, hi = float(s[max(k - 1, 0)]), float(best)
        if lo == hi:
            lo = 0.0
    if hi == 0.0:
        lo = 0.0
    for _ in range(50):
        mid = (lo + hi) / 2
        if _distances(x, y, theta, v, w, motion, t, start, end, dt,
                      np.array([mid]))[0][0] <= reach:
            hi = mid
        else:
            lo = mid
    _, rx, ry, bx, by = _distances(x, y, theta, v, w, motion, t, start, end, dt,
                                   np.array([hi]))
    return hi, (float(bx[0]), float(by[0])), (float(rx[0]), float(ry[0]))


# ---------------------------------------------------------------- comparison
@dataclass(frozen=True)
class Comparison:
    """One controller's runs of a drill, summed up for a side-by-side table."""

    controller: str  # its label
    seeds: tuple[int, ...]
    successes: int  # runs that intercepted
    mean_time: float | None  # s, over the runs that intercepted
    worst_time: float | None  # s, the slowest interception
    path_length: float  # m, mean over the runs
    peak_omega: float  # rad/s, the largest |ω| of any run
    omega_sq_integral: float  # rad²/s, mean ∫ω² dt
    saturated_time: float  # s, mean time with ω clamped
    failures: int  # runs the controller failed in (an exception or a bad command)
    results: tuple[DrillResult, ...]

    @property
    def runs(self) -> int:
        """How many runs."""
        return len(self.seeds)

    def row(self) -> dict[str, Any]:
        """The JSON-ready row (what ``soccer-sim drill --controller a,b --json`` prints)."""
        first = self.results[0]
        return {
            "drill": first.drill, "controller": self.controller, "runs": self.runs,
            "seeds": list(self.seeds), "successes": self.successes,
            "success_rate": self.successes / self.runs, "mean_intercept_time": self.mean_time,
            "worst_intercept_time": self.worst_time, "path_length": self.path_length,
            "peak_omega": self.peak_omega, "omega_sq_integral": self.omega_sq_integral,
            "saturated_time": self.saturated_time, "failures": self.failures,
            "intercept_times": [r.intercept_time for r in self.results],
        }


def summarize(results: Sequence[DrillResult]) -> Comparison:
    """The :class:`Comparison` of one controller's runs (at least one)."""
    if not results:
        raise ValueError("no runs to summarize")
    n = len(results)
    times = [r.intercept_time for r in results if r.success and r.intercept_time is not None]
    return Comparison(
        controller=results[0].controller, seeds=tuple(r.seed for r in results),
        successes=len(times), mean_time=sum(times) / len(times) if times else None,
        worst_time=max(times) if times else None,
        path_length=sum(r.path_length for r in results) / n,
        peak_omega=max(r.peak_omega for r in results),
        omega_sq_integral=sum(r.omega_sq_integral for r in results) / n,
        saturated_time=sum(r.saturated_time for r in results) / n,
        failures=sum(r.controller_error is not None for r in results),
        results=tuple(results))


def compare(drill: Drill, controllers: Sequence[ControllerSpec | str], seeds: Sequence[int],
            *, strict: bool = False, act_timeout: float | None = None,
            act_wall: float | None = None) -> list[Comparison]:
    """Run every controller on the same ``seeds`` of ``drill``; one row per controller."""
    return [summarize([run_drill(drill, seed=s, controller=c, strict=strict,
                                 act_timeout=act_timeout, act_wall=act_wall) for s in seeds])
            for c in controllers]


# -------------------------------------------------------- seeded drill families
# Ideal-unicycle robot limits: pure pursuit's terminal λ' is unbounded (v_r/v_b > 2),
# so a real turn limit would make it miss a millimetre capture radius and loop back.
IDEAL_ROBOT = {"max_turn_rate": 400.0, "max_angular_accel": 1.0e6, "wheel_grip": 400.0}


def straight_line_chase(seed: int) -> dict[str, Any]:
    """A seeded straight-line chase on the arena as drill data (for :func:`build_drill`):
    r0 2–9 m, v_r 3–9 m/s, v_b 10–70 % of v_r in any direction, the robot on the line of
    sight with :data:`IDEAL_ROBOT` limits, pure pursuit's capture point well inside the
    walls; 5 mm capture radius. The same family as tests/drill/test_closed_form.py."""
    from .paper import closed_form_time

    rng = np.random.default_rng(seed)
    while True:
        r0 = float(rng.uniform(2.0, 9.0))
        los = float(rng.uniform(-math.pi, math.pi))
        v_r = float(rng.uniform(3.0, 9.0))
        v_b = float(rng.uniform(0.1, 0.7)) * v_r
        heading = float(rng.uniform(-math.pi, math.pi))
        target = (10.0 + r0 * math.cos(los), 10.0 + r0 * math.sin(los))
        t = closed_form_time(r0, v_r, v_b, heading - los)
        end = (target[0] + v_b * t * math.cos(heading), target[1] + v_b * t * math.sin(heading))
        if max(abs(end[0] - 10.0), abs(end[1] - 10.0)) < 15.0:
            break
    return {
        "field": "arena", "duration": 6.0, "capture_radius": 0.005,
        "robot": {"pose": [10.0, 10.0, los], "speed": v_r, **IDEAL_ROBOT},
        "target": {"kind": "scripted", "motion": "line", "position": list(target),
                   "speed": v_b, "heading": heading},
    }


def fast_kick(seed: int) -> dict[str, Any]:
    """A seeded ball kicked faster than the robot on the arena, as drill data: the ball
    anywhere in [0, 20]² m at 2.5–4 m/s in any direction, a 2 m/s robot 3–8 m away facing
    anywhere; 20 s, 1 cm capture radius, 60 Hz control."""
    rng = np.random.default_rng(seed)
    bx, by = (float(v) for v in rng.uniform(0.0, 20.0, 2))
    d, a = float(rng.uniform(3.0, 8.0)), float(rng.uniform(-math.pi, math.pi))
    speed, h = float(rng.uniform(2.5, 4.0)), float(rng.uniform(-math.pi, math.pi))
    return {"field": "arena", "duration": 20.0, "capture_radius": 0.01,
            "control_dt": 1 / 60, "physics_dt": 1 / 240,
            "robot": {"pose": [bx + d * math.cos(a), by + d * math.sin(a),
                               float(rng.uniform(-math.pi, math.pi))],
                      "speed": 2.0, "max_speed": 2.0},
            "target": {"kind": "ball", "position": [bx, by],
                       "velocity": [speed * math.cos(h), speed * math.sin(h)]}}

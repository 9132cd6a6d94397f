"""soccer_sim as a FIRASim-compatible server (``soccer-sim serve --protocol firasim``).

A :class:`~soccer_sim.match.Match` is played with the remote team(s) external:
their robots take the wheel speeds that arrive in ``Packet`` datagrams (turned
into the unicycle's v, ω with the field's wheel geometry, then clamped by the
robot's limits like any command), while a team given a soccer_sim controller
plays in-process. After every control tick the server publishes an
``Environment`` (the frame, the field, the step in ms and the score) and, when
the referee's call changes (and once a second), a VSSReferee ``VSSRef_Command``.

Pacing: ``realtime`` ticks on the wall clock at the control rate (as FIRASim);
``fast`` is lockstep: one tick per received packet that carries commands, the
frame of that tick published at once (and the last frame again after
``resend`` s without a packet, so that a lost datagram never stalls a client);
with no remote team it ticks as fast as it can.

Bad input never stops the server: a datagram that is oversized or does not
decode, a command for a robot that does not exist (or is played in-process), a
non-finite wheel speed, a placement outside the field or onto another robot is
dropped or corrected, counted by kind, and the first of each kind is logged.
"""

from __future__ import annotations

import math
import select
import socket
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, TextIO

from google.protobuf.message import DecodeError

from ..match.events import TEAMS
from ..match.game import Match, MatchResult, MatchSpec
from ..match.placement import clearance
from ..sim.observation import Command
from .udp import MAX_DATAGRAM, Address, Problems, drain, receiver, sender
from .wire import (
    Frame,
    Packet,
    Placement,
    Replacement,
    referee_command,
    referee_key,
    wheels_to_command,
)

Pace = Literal["realtime", "fast"]
REMOTE = "remote"  # the controller label of a team driven over the network
DEFAULT_VISION: Address = ("224.0.0.1", 10002)
DEFAULT_COMMANDS: Address = ("0.0.0.0", 20011)
DEFAULT_REFEREE: Address = ("224.5.23.2", 10003)
DEFAULT_REPLACER: Address = ("224.5.23.2", 10004)
DEFAULT_WATCHDOG = 0.5  # s of match time without a command before a robot stops
DEFAULT_RESEND = 0.1  # s: fast pace sends the last frame again after this long idle
REFEREE_REPEAT = 1.0  # s of wall time between repeats of an unchanged referee command
MAX_PER_READ = 256  # datagrams read from a socket between two looks at the clock
_FELL_BEHIND = 0.25  # s: realtime pace that falls this far behind skips, not bursts


@dataclass
class ServeStats:
    """What a serve did."""

    ticks: int = 0
    frames: int = 0  # Environment datagrams sent
    referee_messages: int = 0
    packets: int = 0  # datagrams received on the command port
    commands: int = 0  # robot commands taken
    replacements: int = 0  # robot and ball placements done
    placements_ignored: int = 0  # VSSReferee placement replies (see docs/protocols.md)
    watchdog_stops: int = 0  # times a robot was stopped for want of commands
    wall_time: float = 0.0
    problems: dict[str, int] = field(default_factory=dict)

    def summary(self) -> str:
        """One line."""
        rate = self.frames / self.wall_time if self.wall_time > 0 else 0.0
        bad = ", ".join(f"{k} {n}" for k, n in sorted(self.problems.items())) or "none"
        return (f"served {self.ticks} ticks, {self.frames} frames ({rate:.0f}/s), "
                f"{self.packets} packets, {self.commands} commands, {self.replacements} "
                f"placements, {self.watchdog_stops} watchdog stops, "
                f"{self.placements_ignored} referee placements ignored; bad input: {bad}")


class FirasimServer:
    """One served match. ``remote`` names the teams driven over the network (the
    others play with their spec's controllers in-process)."""

    def __init__(self, spec: MatchSpec, remote: Iterable[str], *,
                 vision: Address = DEFAULT_VISION, commands: Address = DEFAULT_COMMANDS,
                 referee: Address | None = DEFAULT_REFEREE,
                 replacer: Address | None = DEFAULT_REPLACER, interface: str | None = None,
                 pace: Pace = "realtime", watchdog: float = DEFAULT_WATCHDOG,
                 resend: float = DEFAULT_RESEND, record: str | Path | None = None,
                 log: TextIO | None = None, match_kwargs: dict[str, Any] | None = None) -> None:
        self.log = log if log is not None else sys.stderr
        self.remote_teams = tuple(remote)
        # a match adds its robots blue first, in team order: the ids are known up front
        size = spec.team_size
        remote_ids = [rid for team in self.remote_teams
                      for rid in range(TEAMS.index(team) * size, (TEAMS.index(team) + 1) * size)]
        self.match = Match(spec, external=remote_ids, **(match_kwargs or {}))
        match = self.match
        self.remote = set(remote_ids)
        self.frame = Frame(match)
        self.wheel = {rid: match.world.robot_spec(rid).wheel for rid in match.world.robot_ids}
        self.lookup = {(team == "yellow", k): rid for team, ids in match.teams.items()
                       for k, rid in enumerate(ids)}
        n = len(match.world.robot_ids)
        self.latest: list[Command | None] = [None] * n
        self.stamp = [-math.inf] * n  # match time each robot's latest command came
        self.on = [True] * n
        self.stopped = [True] * n  # held still by the watchdog (or never commanded)
        self.watchdog = watchdog
        self.pace: Pace = pace
        self.resend = resend
        self.addresses = {"vision": vision, "commands": commands, "referee": referee,
                          "replacer": replacer}
        self.interface = interface
        self.problems = Problems(self.log, "soccer-sim serve")
        self.stats = ServeStats()
        self.recorder: Any = None
        self.record_path = Path(record) if record is not None else None
        if record is not None:
            from ..replay.recording import Recorder
            self.recorder = Recorder(match)
        self._sockets: list[socket.socket] = []
        self._referee_sent: tuple[object, ...] | None = None
        self._referee_at = -math.inf
        self._last_frame = b""
        self.stop_requested = False

    # ----------------------------------------------------------------- sockets
    def open(self) -> None:
        """Bind the command (and replacer) ports and open the senders."""
        a = self.addresses
        assert a["vision"] is not None and a["commands"] is not None
        self.command_socket = receiver("commands", a["commands"])
        self._sockets.append(self.command_socket)
        self.placement_socket: socket.socket | None = None
        if a["replacer"] is not None:
            self.placement_socket = receiver("replacer", a["replacer"], self.interface)
            self._sockets.append(self.placement_socket)
        self.vision_socket = sender(a["vision"], self.interface)
        self._sockets.append(self.vision_socket)
        self.referee_socket = sender(a["referee"], self.interface) if a["referee"] else None
        if self.referee_socket is not None:
            self._sockets.append(self.referee_socket)

    def close(self) -> None:
        """Close every socket."""
        for sock in self._sockets:
            sock.close()
        self._sockets.clear()

    def _send(self, sock: socket.socket, data: bytes, to: Address) -> bool:
        try:
            sock.sendto(data, to)
        except BlockingIOError:
            self.problems("send_dropped", f"{to[0]}:{to[1]}: the send buffer is full")
            return False
        except OSError as exc:
            self.problems("send_failed", f"{to[0]}:{to[1]}: {exc.strerror or exc}")
            return False
        return True

    # ------------------------------------------------------------------- input
    def handle(self, data: bytes) -> bool:
        """Take one command-port datagram; True when it carried robot commands."""
        self.stats.packets += 1
        if len(data) > MAX_DATAGRAM:
            self.problems("oversized_datagram", f"{len(data)} bytes (at most {MAX_DATAGRAM})")
            return False
        try:
            packet = Packet.FromString(data)
        except (DecodeError, ValueError, RuntimeError) as exc:
            self.problems("malformed_datagram", f"{len(data)} bytes: {exc}")
            return False
        carried = bool(packet.HasField("cmd"))
        if carried:
            self._take_commands(packet)
        if packet.HasField("replace"):
            self._replace(packet.replace)
        return carried

    def _robot(self, index: int, yellow: bool) -> int | None:
        rid = self.lookup.get((yellow, index))
        if rid is None:
            self.problems("unknown_robot", f"{'yellow' if yellow else 'blue'} robot {index} "
                          f"(ids are 0..{self.match.spec.team_size - 1})")
        return rid

    def _take_commands(self, packet: Any) -> None:
        now = self.match.world.time
        for command in packet.cmd.robot_commands:
            rid = self._robot(command.id, command.yellowteam)
            if rid is None:
                continue
            if rid not in self.remote:
                self.problems("command_for_local_team", f"{self.match.team_of[rid]} is "
                              "played in-process; its commands are ignored")
                continue
            left, right = command.wheel_left, command.wheel_right
            unicycle = wheels_to_command(left, right, self.wheel[rid])
            if not (math.isfinite(left) and math.isfinite(right) and unicycle.is_finite()):
                self.problems("non_finite_wheel_speed", f"robot {command.id} "
                              f"({'yellow' if command.yellowteam else 'blue'}): "
                              f"{left!r}, {right!r}")
                continue
            self.latest[rid] = unicycle
            self.stamp[rid] = now
            self.stats.commands += 1

    def _replace(self, replace: Replacement) -> None:
        if self.recorder is not None:
            # A recording re-simulates from the commands alone: a placement from
            # outside would make it unverifiable.
            self.problems("replacement_while_recording", "placements are refused while "
                          "recording (--record)")
            return
        world = self.match.world
        fld = self.match.field
        cx, cy = fld.center
        if replace.HasField("ball"):
            b = replace.ball
            if all(math.isfinite(v) for v in (b.x, b.y, b.vx, b.vy)):
                x, y = self._inside(b.x + cx, b.y + cy, fld.ball.radius, "ball")
                world.place_ball((x, y), (b.vx, b.vy))
                self.stats.replacements += 1
            else:
                self.problems("non_finite_replacement", "ball")
        poses: dict[int, tuple[float, float, float]] = {}
        for robot in replace.robots:
            p = robot.position
            rid = self._robot(p.robot_id, robot.yellowteam)
            if rid is None:
                continue
            if not all(math.isfinite(v) for v in (p.x, p.y, p.orientation)):
                self.problems("non_finite_replacement", f"robot {p.robot_id}")
                continue
            x, y = self._inside(p.x + cx, p.y + cy, fld.robot.radius, "robot")
            # FIRASim's replacement angle is in degrees (its setDir)
            poses[rid] = (x, y, math.remainder(math.radians(p.orientation), math.tau))
            self.on[rid] = robot.turnon
        if poses:
            self._place(poses)

    def _place(self, poses: dict[int, tuple[float, float, float]]) -> None:
        """Place robots, dropping a placement that would overlap another robot (where
        it will be after this packet's placements)."""
        world = self.match.world
        need = clearance(self.match.field) - 0.005
        final = {s.id: (s.x, s.y) for s in world.robot_states()}
        final.update({rid: (x, y) for rid, (x, y, _) in poses.items()})
        for rid in sorted(poses):
            x, y, _ = poses[rid]
            if any(other != rid and math.hypot(x - ox, y - oy) < need
                   for other, (ox, oy) in final.items()):
                self.problems("replacement_overlap", f"robot {rid} would overlap another "
                              "robot; not placed")
                del poses[rid]
                state = world.robot_state(rid)
                final[rid] = (state.x, state.y)
        if poses:
            world.place_robots(poses)
            self.stats.replacements += len(poses)

    def _inside(self, x: float, y: float, margin: float, what: str) -> tuple[float, float]:
        """(x, y), or the nearest point toward the centre where a body of radius
        ``margin`` is inside the walls (corners cut included), counted."""
        if self._fits(x, y, margin):
            return x, y
        cx, cy = self.match.field.center
        low, high = 0.0, 1.0  # share of the way from the centre to (x, y)
        for _ in range(40):
            mid = (low + high) / 2
            if self._fits(cx + (x - cx) * mid, cy + (y - cy) * mid, margin):
                low = mid
            else:
                high = mid
        self.problems(f"{what}_replacement_corrected", f"({x - cx:.3f}, {y - cy:.3f}) is "
                      "outside the field or in a wall; moved inside")
        return cx + (x - cx) * low, cy + (y - cy) * low

    def _fits(self, x: float, y: float, margin: float) -> bool:
        fld = self.match.field
        if not fld.contains((x, y), margin):
            return False
        cut = fld.corner_cut
        if cut <= 0:
            return True
        dx = fld.length / 2 - abs(x - fld.center[0])
        dy = fld.width / 2 - abs(y - fld.center[1])
        return dx + dy >= cut + margin * math.sqrt(2.0)

    def handle_placement(self, data: bytes) -> None:
        """A team's VSSReferee placement reply: decoded, counted and ignored (soccer_sim's
        referee places the robots for every restart itself)."""
        if len(data) > MAX_DATAGRAM:
            self.problems("oversized_datagram", f"{len(data)} bytes on the replacer port")
            return
        try:
            Placement.FromString(data)
        except (DecodeError, ValueError, RuntimeError) as exc:
            self.problems("malformed_placement", str(exc))
            return
        self.stats.placements_ignored += 1

    # ------------------------------------------------------------------- ticks
    def tick(self) -> None:
        """One control tick: the remote robots' latest commands (stopped by the
        watchdog when too old, or turned off), the in-process controllers, the referee;
        then publish."""
        match = self.match
        now = match.world.time
        given: dict[int, Command] = {}
        for rid in match.world.robot_ids:
            if not self.on[rid]:
                given[rid] = Command()
                continue
            if rid not in self.remote:
                continue
            latest = self.latest[rid]
            fresh = latest is not None and (self.watchdog <= 0
                                            or now - self.stamp[rid] <= self.watchdog)
            if fresh and latest is not None:
                given[rid] = latest
                self.stopped[rid] = False
            else:
                if not self.stopped[rid]:
                    self.stats.watchdog_stops += 1
                    self.stopped[rid] = True
                given[rid] = Command()
        match.step(given)
        self.stats.ticks += 1
        self.publish()

    def publish(self, force_referee: bool = False) -> None:
        """Send the referee's command if it changed (or is due), then the frame: a client
        that reads both has the call that holds for the frame when the frame comes."""
        if self.referee_socket is not None:
            key = referee_key(self.match)
            clock = time.monotonic()
            if force_referee or key != self._referee_sent \
                    or clock - self._referee_at > REFEREE_REPEAT:
                referee = self.addresses["referee"]
                assert referee is not None
                if self._send(self.referee_socket,
                              referee_command(self.match).SerializeToString(), referee):
                    self.stats.referee_messages += 1
                self._referee_sent = key
                self._referee_at = clock
        hidden = [not on for on in self.on] if not all(self.on) else ()
        data = self.frame.environment(hidden).SerializeToString()
        self._last_frame = data
        vision = self.addresses["vision"]
        assert vision is not None
        if self._send(self.vision_socket, data, vision):
            self.stats.frames += 1

    def _resend(self) -> None:
        """The referee's command and the last frame again (a client that joined late or
        lost a datagram answers it)."""
        vision, referee = self.addresses["vision"], self.addresses["referee"]
        assert vision is not None
        if self.referee_socket is not None and referee is not None and self._send(
                self.referee_socket, referee_command(self.match).SerializeToString(), referee):
            self.stats.referee_messages += 1
        if self._last_frame and self._send(self.vision_socket, self._last_frame, vision):
            self.stats.frames += 1

    # -------------------------------------------------------------------- loop
    def _read(self, timeout: float) -> list[tuple[bool, bytes]]:
        """Datagrams that arrive within ``timeout`` s: (is a command-port one, bytes)."""
        sockets = [self.command_socket]
        if self.placement_socket is not None:
            sockets.append(self.placement_socket)
        try:
            ready, _, _ = select.select(sockets, [], [], max(timeout, 0.0))
        except InterruptedError:  # pragma: no cover (PEP 475 retries select)
            return []
        out: list[tuple[bool, bytes]] = []
        for sock in ready:
            # at most a tick's worth at a time: a flood must not hold the clock back
            out.extend((sock is self.command_socket, d) for d in drain(sock, MAX_PER_READ))
        return out

    def _dispatch(self, datagrams: list[tuple[bool, bytes]],
                  on_command: Callable[[], None] | None = None) -> None:
        for is_command, data in datagrams:
            if self.stop_requested:
                return
            if not is_command:
                self.handle_placement(data)
            elif self.handle(data) and on_command is not None:
                on_command()
            if self.match.finished:
                return

    def serve(self, max_ticks: int | None = None) -> MatchResult:
        """Serve until the match ends, :attr:`stop_requested` is set or ``max_ticks``
        ticks were played; returns the match result so far. The sockets must be open."""
        match = self.match
        dt = match.spec.control_dt
        start = time.perf_counter()
        self.publish(force_referee=True)  # the first frame: a lockstep client answers it

        def done() -> bool:
            return (self.stop_requested or match.finished
                    or (max_ticks is not None and self.stats.ticks >= max_ticks))
        try:
            if self.pace == "realtime":
                next_at = time.monotonic() + dt
                while not done():
                    wait = next_at - time.monotonic()
                    if wait > 0:
                        self._dispatch(self._read(wait))
                        continue
                    self._dispatch(self._read(0.0))
                    if done():
                        break
                    self.tick()
                    next_at += dt
                    if time.monotonic() - next_at > _FELL_BEHIND:
                        next_at = time.monotonic() + dt
            elif self.remote:
                idle_since = time.monotonic()

                def step() -> None:
                    if not done():
                        self.tick()

                while not done():
                    datagrams = self._read(self.resend)
                    if datagrams:
                        idle_since = time.monotonic()
                        self._dispatch(datagrams, step)
                    elif time.monotonic() - idle_since >= self.resend:
                        self._resend()
                        idle_since = time.monotonic()
            else:
                while not done():
                    self._dispatch(self._read(0.0))
                    if not done():
                        self.tick()
        finally:
            match.wall_time += time.perf_counter() - start
            self.stats.wall_time += time.perf_counter() - start
            self.stats.problems = dict(self.problems.counts)
        if match.finished:
            self.publish(force_referee=True)  # HALT
        return match.result()

    def save_recording(self) -> Path | None:
        """Write the recording (if recording); returns its path."""
        if self.recorder is None or self.record_path is None:
            return None
        path: Path = self.recorder.save(self.record_path)
        return path


__all__ = ["DEFAULT_COMMANDS", "DEFAULT_REFEREE", "DEFAULT_REPLACER", "DEFAULT_VISION",
           "DEFAULT_WATCHDOG", "REMOTE", "FirasimServer", "ServeStats"]

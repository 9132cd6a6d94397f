"""Record a match, verify a recording by re-simulating it, and read it back.

A recording is one ``.npz`` file (no pickle) holding:

- ``meta``: a JSON string: format, soccer_sim / pymunk / numpy versions, the
  match spec (seed included), its config hash (spec + full field definition),
  per-robot team and controller names, the score and the referee's events;
- ``commands``: (T, N, 3) float64, every robot's (v, ω, kick) on each tick;
- ``robots``: (T+1, N, 6) and ``ball``: (T+1, 4) float64, the state before the
  first tick and after each tick; ``times``: (T+1,) float64;
- ``hashes``: (T+1, 32) uint8, the SHA-256 of each of those states
  (:meth:`WorldState.digest`).

Verification rebuilds the match from the spec and seed, feeds it the recorded
commands (the controllers are not run again, so a human's match verifies too)
and compares the state hash on every tick.
"""

from __future__ import annotations

import json
import os
import platform
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pymunk

from . import __version__
from .match import Match, MatchSpec, TickRecord
from .observation import Command
from .world import WorldState

FORMAT = "soccer_sim.replay/1"


def versions() -> dict[str, str]:
    """Versions that decide whether a re-simulation is bit-exact."""
    return {"soccer_sim": __version__, "pymunk": pymunk.version, "numpy": np.__version__,
            "python": platform.python_version()}


class Recorder:
    """Collects a match tick by tick; attach it before the first tick.

    Example::

        match = Match(spec)
        recorder = Recorder(match)
        match.run()
        recorder.save("match.npz")
    """

    def __init__(self, match: Match) -> None:
        if match.world.tick != 0:
            raise ValueError("attach the recorder before the first tick")
        self.match = match
        self._commands: list[list[tuple[float, float, float]]] = []
        self._robots: list[np.ndarray] = []
        self._balls: list[np.ndarray] = []
        self._times: list[float] = []
        self._hashes: list[bytes] = []
        self._add_state(match.world.state())
        match.listeners.append(self._on_tick)

    def _add_state(self, state: WorldState) -> None:
        self._robots.append(state.robots)
        self._balls.append(state.ball)
        self._times.append(state.time)
        self._hashes.append(bytes.fromhex(state.digest()))

    def _on_tick(self, match: Match, record: TickRecord) -> None:
        self._commands.append([(c.v, c.omega, c.kick) for c in record.commands])
        self._add_state(match.world.state())

    @property
    def ticks(self) -> int:
        """Ticks recorded so far."""
        return len(self._commands)

    def metadata(self) -> dict[str, Any]:
        """The JSON metadata of the recording."""
        match = self.match
        spec = match.spec
        world = match.world
        names = []
        for robot_id in world.robot_ids:
            if match.controllers:
                names.append(getattr(match.controllers[robot_id], "name", "?"))
            else:
                names.append(match.controller_names[world.robot_team(robot_id)])
        return {
            "format": FORMAT,
            "versions": versions(),
            "spec": spec.model_dump(mode="json"),
            "config_hash": spec.config_hash(match.field),
            "robots": [{"id": i, "team": world.robot_team(i), "controller": names[i]}
                       for i in world.robot_ids],
            "score": dict(match.score),
            "events": [e.to_dict() for e in match.events],
            "ticks": self.ticks,
        }

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded arrays (see the module docstring)."""
        n = len(self.match.world.robot_ids)
        return {
            "commands": np.array(self._commands, dtype=np.float64).reshape(-1, n, 3),
            "robots": np.array(self._robots, dtype=np.float64).reshape(-1, n, 6),
            "ball": np.array(self._balls, dtype=np.float64).reshape(-1, 4),
            "times": np.array(self._times, dtype=np.float64),
            "hashes": np.frombuffer(b"".join(self._hashes), dtype=np.uint8).reshape(-1, 32),
        }

    def save(self, path: str | Path) -> Path:
        """Write the recording (compressed ``.npz``); returns the path written."""
        path = Path(path)
        meta = json.dumps(self.metadata(), sort_keys=True)
        # Write beside the target and rename: a run killed mid-write never leaves a
        # truncated recording where a good one (or nothing) was.
        partial = path.with_name(f".{path.name}.partial")
        try:
            with partial.open("wb") as fh:
                arrays = {"meta": np.array(meta), **self.arrays()}
                np.savez_compressed(fh, **arrays)  # type: ignore[arg-type]
            os.replace(partial, path)
        finally:
            partial.unlink(missing_ok=True)
        return path


@dataclass
class Recording:
    """A recording read back from disk."""

    meta: dict[str, Any]
    commands: np.ndarray  # (T, N, 3)
    robots: np.ndarray  # (T+1, N, 6)
    ball: np.ndarray  # (T+1, 4)
    times: np.ndarray  # (T+1,)
    hashes: np.ndarray  # (T+1, 32) uint8
    path: Path | None = None

    @property
    def spec(self) -> MatchSpec:
        """The match spec it was recorded with."""
        return MatchSpec.model_validate(self.meta["spec"])

    @property
    def ticks(self) -> int:
        """Number of recorded ticks."""
        return int(self.commands.shape[0])

    @property
    def teams(self) -> list[str]:
        """Team of each robot, by id."""
        return [r["team"] for r in self.meta["robots"]]

    def state(self, k: int) -> WorldState:
        """The recorded state after tick ``k`` (0: before the first tick)."""
        return WorldState(float(self.times[k]), self.robots[k], self.ball[k])

    def score_at(self, k: int) -> dict[str, int]:
        """Score after tick ``k`` (from the recorded events)."""
        t = float(self.times[k])
        score = {"blue": 0, "yellow": 0}
        for e in self.meta.get("events", []):
            if e["kind"] == "goal" and e["time"] <= t + 1e-9:
                score = dict(e["score"])
        return score

    def compatibility(self) -> list[str]:
        """Why a re-simulation here might not match: versions or config that differ."""
        notes: list[str] = []
        recorded = self.meta.get("versions", {})
        here = versions()
        for key in ("soccer_sim", "pymunk"):
            if recorded.get(key) != here[key]:
                notes.append(f"recorded with {key} {recorded.get(key)}, this is {here[key]}")
        try:
            spec = self.spec
            now = spec.config_hash()
        except Exception as exc:  # a field file that no longer loads
            notes.append(f"the recorded config cannot be rebuilt here: {exc}")
            return notes
        if now != self.meta.get("config_hash"):
            notes.append(f"config differs: the match spec or field {spec.field!r} changed "
                         "since recording (config hash "
                         f"{str(self.meta.get('config_hash'))[:12]} recorded, {now[:12]} here)")
        return notes


class ReplayFormatError(ValueError):
    """A file that is not a soccer_sim recording."""


def load(path: str | Path) -> Recording:
    """Read a recording (``allow_pickle=False``: a file cannot run code)."""
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            arrays = {k: np.array(data[k]) for k in ("commands", "robots", "ball", "times",
                                                      "hashes")}
    except (OSError, ValueError, KeyError) as exc:
        raise ReplayFormatError(f"{path}: not a soccer_sim recording ({exc})") from None
    if meta.get("format") != FORMAT:
        raise ReplayFormatError(f"{path}: unknown recording format {meta.get('format')!r}")
    return Recording(meta, path=path, **arrays)


@dataclass
class VerifyResult:
    """The outcome of re-simulating a recording."""

    ok: bool
    ticks: int  # ticks compared
    first_divergence: int | None = None  # tick index whose state differs (0: initial)
    reason: str = ""
    notes: list[str] = field(default_factory=list)  # version / config differences


def verify(rec: Recording, progress: Callable[[int], None] | None = None) -> VerifyResult:
    """Re-simulate from seed + spec + recorded commands; compare every tick's hash.

    Also checks that each recorded state matches its recorded hash, so a file
    whose states were edited fails as well as one whose commands were.
    """
    notes = rec.compatibility()
    n_ticks = rec.ticks
    if rec.hashes.shape[0] != n_ticks + 1 or rec.robots.shape[0] != n_ticks + 1:
        return VerifyResult(False, 0, 0, "the recording's arrays have inconsistent lengths",
                            notes)
    hashes = [bytes(h) for h in rec.hashes]
    for k in range(n_ticks + 1):
        if bytes.fromhex(rec.state(k).digest()) != hashes[k]:
            return VerifyResult(False, k, k, f"recorded state {k} does not match its hash",
                                notes)
    try:
        match = Match(rec.spec, scripted=True)
    except Exception as exc:
        return VerifyResult(False, 0, 0, f"cannot rebuild the match: {exc}", notes)
    if len(match.world.robot_ids) != rec.commands.shape[1]:
        return VerifyResult(False, 0, 0, "robot count differs from the recording", notes)
    if bytes.fromhex(match.world.state_hash()) != hashes[0]:
        return VerifyResult(False, 0, 0, "initial state differs", notes)
    commands = rec.commands.tolist()
    for k in range(n_ticks):
        match.step([Command(v, w, kick) for v, w, kick in commands[k]])
        if bytes.fromhex(match.world.state_hash()) != hashes[k + 1]:
            return VerifyResult(False, k + 1, k + 1,
                                f"re-simulated state after tick {k + 1} "
                                f"(t={rec.times[k + 1]:.4f} s) differs from the recording",
                                notes)
        if progress is not None:
            progress(k + 1)
    if rec.meta.get("score") is not None and match.score != rec.meta["score"]:
        return VerifyResult(False, n_ticks, n_ticks, "final score differs", notes)
    return VerifyResult(True, n_ticks + 1, None, "", notes)

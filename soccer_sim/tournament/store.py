"""The results file: ``DIR/results.jsonl``, one line per finished game, never rewritten.

Each line is written whole with one ``write``, flushed and ``fsync``'d before
the next game is counted as done, so a run killed at any moment leaves every
finished game on disk and at most one torn last line (a line without its
newline, or one that does not parse). Opening the store for a resumed run
finds that line, cuts it off and replays its game.

``DIR/tournament.json`` names the spec digest the results belong to; a
changed spec is refused (one line, exit status 2) unless the run restarts.
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import ConfigError, SpecChanged, short_repr

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows has no flock: one run per DIR is unguarded
    fcntl = None  # type: ignore[assignment]

RESULTS = "results.jsonl"
HEADER = "tournament.json"
LOCK = ".lock"  # held (flock) by the run writing DIR; the kernel drops it when that run ends
# what the report writes beside the results (standings.md, .csv, .png): a restart drops
# them with the results, so no old standings sit next to new, partial results
STANDINGS = ("standings.md", "standings.csv", "standings.png")


MAX_DIR_NAME = 80  # characters of the default results folder's name (tournament-NAME)


def default_out(name: str) -> Path:
    """``./tournament-NAME``, the default results folder: NAME sanitised (letters, digits,
    ``_ . + -``; anything else, a path separator or a NUL among them, becomes ``_``),
    without leading dots and cut, so that a spec's name cannot place it elsewhere."""
    safe = re.sub(r"[^A-Za-z0-9_.+-]", "_", name, flags=re.ASCII).lstrip(".")
    safe = safe[:MAX_DIR_NAME - len("tournament-")] or "unnamed"
    return Path(f"tournament-{safe}")


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


# Goals per second of match time a record may claim, both teams together: a goal needs
# the ball carried from the centre spot into a goal, then a kickoff; ten a second is far
# beyond any real game and far below a forged score.
MAX_GOAL_RATE = 10.0


@dataclass(frozen=True)
class ExpectedGame:
    """What the spec says of one game: a record for it must match."""

    kind: str  # "drill" or "match"
    event: int
    round: int
    seed: int
    entrants: tuple[str, ...]  # drill: (entrant,); match: (blue, yellow)
    leg: int
    limit: float  # s: the drill's time limit or the match's duration


def _number(value: Any, *, optional: bool = False) -> bool:
    """A finite number >= 0 (a bool is not one); None too when ``optional``."""
    if value is None:
        return optional
    if isinstance(value, bool) or not isinstance(value, int | float):
        return False
    try:
        return math.isfinite(value) and value >= 0
    except OverflowError:  # an int beyond the float range
        return False


def _exact_int(value: Any, expected: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value == expected


# A match record's "play": each team's numbers from the match analysis.
PLAY_KEYS = ("possession", "shots", "on_target", "fouls")
# Shots and fouls per second of match time a record may claim, for each team: at most one
# a physics tick of 1 ms (a shot needs a release, a foul a referee's call).
MAX_EVENT_RATE = 1000.0


def _count(value: Any, most: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= most


def _play_problem(play: Any, limit: float) -> str | None:
    """Why a match record's ``play`` (each team's possession, shots, shots on target and
    fouls) is not one a game of ``limit`` s can have, or None."""
    if not isinstance(play, dict) or sorted(play) != ["blue", "yellow"]:
        return f"play {short_repr(play)}: not an object with blue and yellow"
    most = math.ceil(MAX_EVENT_RATE * limit)
    for team in ("blue", "yellow"):
        stats = play[team]
        if not isinstance(stats, dict) or sorted(stats) != sorted(PLAY_KEYS):
            return f"play.{team} {short_repr(stats)}: not an object with " \
                   f"{', '.join(PLAY_KEYS)}"
        share = stats["possession"]
        if not _number(share) or share > 1:
            return f"play.{team}.possession {short_repr(share)}: not a share in [0, 1]"
        for key in ("shots", "on_target", "fouls"):
            if not _count(stats[key], most):
                return f"play.{team}.{key} {short_repr(stats[key])}: not a whole number " \
                       f"from 0 to {most} (a {limit:g} s match)"
        if stats["on_target"] > stats["shots"]:
            return f"play.{team}.on_target {stats['on_target']}: more than its " \
                   f"{stats['shots']} shots"
    total = play["blue"]["possession"] + play["yellow"]["possession"]
    if total != 0 and abs(total - 1) > 1e-5:
        return f"play possession {total:g} in all: the two shares sum to 1 (or both are 0)"
    return None


def record_problem(record: Any, games: Mapping[str, ExpectedGame]) -> str | None:
    """Why ``record`` is not a result the spec's game can have produced, or None.

    Checked: the game id is the spec's, the kind, event, round, leg, seed and entrants
    are that game's, every number is finite and in range (a drill's times within its
    limit, a match's goals integers within what a game of that length can produce, its
    time within its duration), a forfeit names the side that forfeited."""
    if not isinstance(record, dict):
        return "not a JSON object"
    game = record.get("game")
    expected = games.get(game) if isinstance(game, str) else None
    if expected is None:
        return f"game {short_repr(game)} is not a game of the spec"
    if record.get("kind") != expected.kind:
        return f"kind {short_repr(record.get('kind'))}: game {game} is a {expected.kind}"
    for key in ("event", "round", "seed") + (("leg",) if expected.kind == "match" else ()):
        if not _exact_int(record.get(key), getattr(expected, key)):
            return f"{key} {short_repr(record.get(key))}: game {game} has {getattr(expected, key)}"
    if not _number(record.get("wall_time"), optional=True):
        return f"wall_time {short_repr(record.get('wall_time'))}: not a finite number >= 0"
    slack = 1e-6 + 1e-9 * expected.limit  # s: a float sum of ticks may pass the limit by ulps
    if expected.kind == "drill":
        if record.get("entrant") != expected.entrants[0]:
            return f"entrant {short_repr(record.get('entrant'))}: game {game} is " \
                   f"{expected.entrants[0]}'s"
        if not isinstance(record.get("success"), bool):
            return f"success {short_repr(record.get('success'))}: not true or false"
        if not isinstance(record.get("drill"), str):
            return f"drill {short_repr(record.get('drill'))}: not a name"
        for key in ("intercept_time", "path_length", "min_distance", "duration"):
            if not _number(record.get(key), optional=True):
                return f"{key} {short_repr(record.get(key))}: not a finite number >= 0"
        time = record.get("intercept_time")
        if record["success"] and time is None:
            return "success without an intercept_time"
        for key in ("intercept_time", "duration"):
            value = record.get(key)
            if value is not None and value > expected.limit + slack:
                return f"{key} {short_repr(value)}: beyond the drill's {expected.limit:g} s"
        forfeit = record.get("forfeit")
        if forfeit is not None and not isinstance(forfeit, str):
            return f"forfeit {short_repr(forfeit)}: not null or a reason"
        return None
    blue, yellow = expected.entrants
    if record.get("blue") != blue or record.get("yellow") != yellow:
        return f"blue/yellow {short_repr(record.get('blue'))}/" \
               f"{short_repr(record.get('yellow'))}: game {game} is {blue} v {yellow}"
    score = record.get("score")
    if not (isinstance(score, list) and len(score) == 2
            and all(isinstance(g, int) and not isinstance(g, bool) and g >= 0 for g in score)):
        return f"score {short_repr(score)}: not two whole numbers of goals >= 0"
    most = math.ceil(MAX_GOAL_RATE * expected.limit)
    if sum(score) > most:
        return f"score {score[0]}-{score[1]}: more goals than a {expected.limit:g} s " \
               f"match can have (at most {most})"
    if not _number(record.get("time")) or record["time"] > expected.limit + slack:
        return f"time {short_repr(record.get('time'))}: not within the match's " \
               f"{expected.limit:g} s"
    if "play" in record:
        problem = _play_problem(record["play"], expected.limit)
        if problem is not None:
            return problem
    forfeit = record.get("forfeit")
    if forfeit is None:
        return None
    if not isinstance(forfeit, dict):
        return f"forfeit {short_repr(forfeit)}: not null or an object"
    team = forfeit.get("team")
    owner = {"blue": blue, "yellow": yellow, "both": None}
    if team not in owner or forfeit.get("entrant") != owner[team]:
        return f"forfeit team {short_repr(team)} / entrant " \
               f"{short_repr(forfeit.get('entrant'))}: not a side of {blue} v {yellow}"
    if not isinstance(forfeit.get("reason"), str):
        return f"forfeit reason {short_repr(forfeit.get('reason'))}: not text"
    if not _number(forfeit.get("time")) or forfeit["time"] > expected.limit + slack:
        return f"forfeit time {short_repr(forfeit.get('time'))}: not within the match"
    return None


def _check_regular(directory: Path, names: tuple[str, ...]) -> None:
    """ConfigError unless each of ``names`` in ``directory`` is absent or a regular file:
    a FIFO would block the open for ever, a device would be written to."""
    for name in names:
        try:
            mode = os.stat(directory / name).st_mode  # stat, never open: no FIFO blocks
        except FileNotFoundError:
            continue
        except OSError as exc:
            raise ConfigError(f"cannot read: {exc.strerror or exc}",
                              file=str(directory / name)) from None
        if not stat.S_ISREG(mode):
            raise ConfigError("is not a regular file (a FIFO, a device or a folder); "
                              "remove it or use another --out", file=str(directory / name))


class ResultStore:
    """Append-only results of one tournament in one directory."""

    def __init__(self, directory: str | Path, digest: str, *, restart: bool = False,
                 name: str = "", code: Mapping[str, str] | None = None,
                 games: Mapping[str, ExpectedGame] | None = None,
                 repair: bool = False) -> None:
        self.dir = Path(directory)
        self.path = self.dir / RESULTS
        self.digest = digest
        self.torn = False  # a torn last line was found (and cut off)
        # with ``games``, each line on disk is checked against its game (record_problem):
        # a bad one is a ConfigError naming the line, or with ``repair`` dropped (its game
        # replays) and counted here
        self.games = games
        self.repair = repair
        self.dropped = 0
        self.dir.mkdir(parents=True, exist_ok=True)
        _check_regular(self.dir, (RESULTS, HEADER, LOCK))
        # One run per directory: two at once both played every game, each line twice,
        # and the standings counted every game double.
        self._lock = os.open(self.dir / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            if fcntl is not None:
                fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(self._lock)
            raise ConfigError(f"{self.dir} is in use by another tournament run; wait for it "
                              "to end, or use another --out", key_path="--out") from None
        try:
            self._open(digest, restart, name, code)
        except BaseException:
            os.close(self._lock)  # and with it the lock
            raise

    def _open(self, digest: str, restart: bool, name: str,
              code: Mapping[str, str] | None) -> None:
        header = self.dir / HEADER
        if restart:
            for stale in (self.path, header, *(self.dir / name for name in STANDINGS)):
                stale.unlink(missing_ok=True)
        code = dict(code or {})
        if header.is_file():
            try:
                written = json.loads(header.read_text(encoding="utf-8"))
                old, old_code = written.get("digest"), written.get("code")
            except (ValueError, AttributeError):
                old, old_code = None, None
            if old != digest:
                raise SpecChanged(
                    f"the spec changed since {self.path} was written (digest "
                    f"{str(old)[:12]} there, {digest[:12]} now); use --restart to discard "
                    "those results, or another --out", key_path="--out")
            # (a header without code fingerprints predates them: nothing to compare)
            changed = sorted(k for k, v in code.items() if isinstance(old_code, dict)
                             and old_code.get(k, v) != v)
            if changed:
                raise SpecChanged(
                    f"the code of entrant {changed[0]!r} changed since {self.path} was "
                    "written; its games would mix two versions: use --restart to discard "
                    "those results, or another --out", key_path="--out")
        elif self.path.is_file() and self.path.stat().st_size:
            raise SpecChanged(f"{self.path} has no {HEADER} beside it: cannot tell which spec "
                              "it belongs to; use --restart or another --out",
                              key_path="--out")
        else:
            tmp = header.with_suffix(".tmp")
            tmp.write_text(json.dumps({"digest": digest, "name": name, "code": code}) + "\n",
                           encoding="utf-8")
            os.replace(tmp, header)
            _fsync_dir(self.dir)
        self._done = self._scan()
        self._file = open(self.path, "ab")  # held for the whole run

    def _scan(self) -> set[str]:
        """Ids of the games on disk; a torn last line is cut off (its game replays)."""
        done: set[str] = set()
        if not self.path.is_file():
            return done
        good = 0  # bytes of complete, parsed lines
        seen = 0  # bytes of the complete lines looked at (kept or dropped)
        kept: list[bytes | None] = []  # the good lines (written back when bad ones are dropped)
        # game -> its first line's number and bytes, and where its lines are in kept
        first: dict[str, tuple[int, bytes, list[int]]] = {}
        with open(self.path, "rb") as f:
            data = f.read()
        lines = data.split(b"\n")
        for number, line in enumerate(lines[:-1], 1):
            try:
                record = json.loads(line)
                game = record["game"]
                problem = None
            except (ValueError, KeyError, TypeError, IndexError):
                if number == len(lines) - 1 and lines[-1] == b"":
                    break  # the last line is complete but garbage: a torn write
                record, game, problem = None, None, "not a JSON result"
            if problem is None and record.get("digest") != self.digest:
                raise SpecChanged(f"line {number} belongs to another spec; use --restart",
                                  file=str(self.path), line=number)
            if problem is None and self.games is not None:
                problem = record_problem(record, self.games)
            repeated = first.get(game) if problem is None and isinstance(game, str) else None
            if repeated is not None and line != repeated[1]:
                # one game, two results: which one is true cannot be told, so neither is
                # kept (a byte-identical copy, as two runs sharing a folder left it
                # before the lock, is the same result: read_results counts it once)
                problem = f"game {game!r} is also on line {repeated[0]}"
                if self.repair:
                    for index in repeated[2]:
                        if kept[index] is not None:
                            kept[index] = None
                            self.dropped += 1
                    done.discard(game)
            seen += len(line) + 1
            if problem is not None:
                if not self.repair:
                    raise ConfigError(f"line {number} is not a valid result: {problem} "
                                      "(--repair drops such lines and replays their games; "
                                      "--restart starts over)",
                                      file=str(self.path), line=number)
                self.dropped += 1
                continue
            if game not in first:
                first[game] = (number, line, [])
            first[game][2].append(len(kept))
            done.add(game)
            kept.append(line)
            good += len(line) + 1
        self.torn = seen != len(data)
        if self.dropped:
            self._rewrite([line for line in kept if line is not None])
        elif self.torn:
            with open(self.path, "r+b") as f:
                f.truncate(good)
                f.flush()
                os.fsync(f.fileno())
        return done

    def _rewrite(self, lines: list[bytes]) -> None:
        """Replace the file by ``lines`` (the good ones), atomically and durably."""
        tmp = self.path.with_name(f".{RESULTS}.repair")
        with open(tmp, "wb") as f:
            f.write(b"".join(line + b"\n" for line in lines))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.path)
        _fsync_dir(self.dir)

    @property
    def done(self) -> set[str]:
        """Ids of finished games."""
        return self._done

    def append(self, record: dict[str, Any]) -> None:
        """Write one finished game, durably, before it counts as done."""
        if record["game"] in self._done:
            return  # already on disk (a retried task that had finished after all)
        line = json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n"
        self._file.write(line.encode())
        self._file.flush()
        os.fsync(self._file.fileno())
        self._done.add(record["game"])

    def close(self) -> None:
        """Close the file and let another run have the directory."""
        self._file.close()
        if self._lock >= 0:
            os.close(self._lock)
            self._lock = -1


def read_results(directory: str | Path) -> Iterator[dict[str, Any]]:
    """Every complete result line in ``DIR/results.jsonl`` (a torn last one skipped), each
    game once (a byte-identical copy of a line is skipped; a resume refuses two
    different lines for one game, and ``--repair`` drops both)."""
    path = Path(directory) / RESULTS
    if not path.is_file():
        return
    seen: set[Any] = set()
    with open(path, "rb") as f:
        for line in f:
            if not line.endswith(b"\n"):
                return
            try:
                record = json.loads(line)
            except ValueError:
                return
            game = record.get("game") if isinstance(record, dict) else None
            if game is not None and game in seen:
                continue
            seen.add(game)
            yield record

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
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from ..errors import ConfigError, SpecChanged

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


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class ResultStore:
    """Append-only results of one tournament in one directory."""

    def __init__(self, directory: str | Path, digest: str, *, restart: bool = False,
                 name: str = "", code: Mapping[str, str] | None = None) -> None:
        self.dir = Path(directory)
        self.path = self.dir / RESULTS
        self.digest = digest
        self.torn = False  # a torn last line was found (and cut off)
        self.dir.mkdir(parents=True, exist_ok=True)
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
        with open(self.path, "rb") as f:
            data = f.read()
        lines = data.split(b"\n")
        for number, line in enumerate(lines[:-1], 1):
            try:
                record = json.loads(line)
                game = record["game"]
            except (ValueError, KeyError, TypeError):
                if number == len(lines) - 1 and lines[-1] == b"":
                    break  # the last line is complete but garbage: a torn write
                raise ConfigError(f"line {number} is not a result (corrupt file; "
                                  "use --restart)", file=str(self.path), line=number) from None
            if record.get("digest") != self.digest:
                raise SpecChanged(f"line {number} belongs to another spec; use --restart",
                                  file=str(self.path), line=number)
            done.add(game)
            good += len(line) + 1
        if good != len(data):
            self.torn = True
            with open(self.path, "r+b") as f:
                f.truncate(good)
                f.flush()
                os.fsync(f.fileno())
        return done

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
    game once: a game written twice (two runs that once shared a directory) counts once."""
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

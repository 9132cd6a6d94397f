"""A digest of the default AI's play: the same digests before and after a change
means the change left every match bit-identical.

    python bench/ai_digest.py [--ai FILE.py]

Plays 17 matches (vss self-play seeds 0-3, against pure pursuit chasers 0-2,
predictive intercept chasers 0-1 and idle 0, two other interception laws,
``role_ai``, noisy and late sensing, 1 and 2 a side, ssl 6 v 6 and 11 v 11) and
hashes each one's final world state, score, every event, and every command the
AI's controllers returned with each robot's role and mode on every tick. Prints
one digest per match and their total (about 10 s). ``--ai FILE.py`` plays that
file's ``DefaultAI`` and ``RoleAI`` instead of the registered ones, for example
an older revision's ``controllers/team_ai.py`` with its relative imports
rewritten to ``soccer_sim.controllers``.
"""

from __future__ import annotations

import argparse
import functools
import hashlib
import json
import time
from typing import Any

from instrument import Hooked  # bench/instrument.py

from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.sim.sensing import SensingSpec


def matches(ai: str, role: str) -> list[tuple[str, int, str, str, float, int,
                                                SensingSpec | None]]:
    """(field, team size, blue, yellow, duration s, seed, sensing) of every match."""
    rows: list[tuple[str, int, str, str, float, int, SensingSpec | None]] = []
    rows += [("vss", 3, ai, ai, 60.0, s, None) for s in range(4)]
    rows += [("vss", 3, ai, "pure_pursuit", 60.0, s, None) for s in range(3)]
    rows += [("vss", 3, "predictive_intercept", ai, 60.0, s, None) for s in range(2)]
    rows.append(("vss", 3, ai, "idle", 60.0, 0, None))
    rows.append(("vss", 3, ai + "[law=proportional_navigation]",
                 ai + "[law=constant_bearing]", 40.0, 1, None))
    rows.append(("vss", 3, role, ai, 40.0, 2, None))
    rows.append(("vss", 3, ai, ai, 30.0, 5,
                 SensingSpec(position_noise=0.005, heading_noise=0.02, latency_ticks=2)))
    rows.append(("vss", 1, ai, ai, 20.0, 0, None))
    rows.append(("vss", 2, ai, "pure_pursuit", 20.0, 0, None))
    rows.append(("ssl", 6, ai, ai, 30.0, 0, None))
    rows.append(("ssl", 11, ai, ai, 15.0, 0, None))
    return rows


def digest(field: str, team_size: int, blue: str, yellow: str, duration: float,
           seed: int, sensing: SensingSpec | None) -> tuple[str, dict[str, int], int]:
    """(digest, score, number of events) of one match."""
    extra: dict[str, Any] = {} if sensing is None else {"sensing": sensing}
    m = Match(MatchSpec(field=field, team_size=team_size, blue=blue, yellow=yellow,
                        duration=duration, seed=seed, **extra))
    h = hashlib.sha256()

    def hashed(ctrl: Any, inner: Any, observation: Any) -> Any:
        answer = inner(observation)
        h.update(repr(answer).encode())
        players = getattr(ctrl, "players", None)
        if players is not None:
            h.update(repr(sorted((k, p.mode, p.role) for k, p in players.items())).encode())
        elif hasattr(ctrl, "mode"):
            h.update(str(ctrl.mode).encode())
        return answer

    for controllers in (m.team_controllers, m.robot_controllers):
        for key, ctrl in controllers.items():  # type: ignore[attr-defined]
            controllers[key] = Hooked(ctrl, "act", functools.partial(hashed, ctrl))
    result = m.run()
    events = [e.to_dict() for e in result.events]
    errors = [e for e in events if e["kind"] == "controller_error"]
    if errors:
        raise SystemExit(f"a controller failed: {errors[0]}")
    h.update(json.dumps({"score": result.score, "events": events,
                         "hash": result.final_hash}, sort_keys=True).encode())
    return h.hexdigest()[:16], result.score, len(events)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ai", metavar="FILE.py",
                        help="play this file's DefaultAI and RoleAI instead")
    args = parser.parse_args()
    ai = f"{args.ai}:DefaultAI" if args.ai else "default_ai"
    role = f"{args.ai}:RoleAI" if args.ai else "role_ai"
    total = hashlib.sha256()
    start = time.perf_counter()
    for field, n, blue, yellow, duration, seed, sensing in matches(ai, role):
        d, score, count = digest(field, n, blue, yellow, duration, seed, sensing)
        total.update(d.encode())
        names = f"{blue.rsplit('/', 1)[-1]} v {yellow.rsplit('/', 1)[-1]}"
        print(f"{d}  {score['blue']}-{score['yellow']} events {count:3d}  "
              f"{field} {n} v {n} {names} seed {seed}", flush=True)
    print(f"total {total.hexdigest()[:16]}  ({time.perf_counter() - start:.0f} s)")


if __name__ == "__main__":
    main()

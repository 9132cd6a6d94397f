"""The hostile suite, run from outside the project as a reviewer would: hostile
controllers, specs, flags and files are written to a temporary directory and given to
the installed ``soccer-sim`` command and the Python API, each in a process of its own
under a time limit.

    python bench/hostile.py [--dir /tmp/hostile] [--timeout 60] [--only WORD] [-v]

Counts, per category:

- **traceback**: 'Traceback' on stderr, or an uncaught exception from the Python API
  (a typed ValueError/TypeError naming the argument is clean);
- **hang**: no answer within ``--timeout`` s;
- **unclean**: a bad input not refused as asked (one line on stderr and exit 2 before
  anything runs; an env argument refused with ValueError/TypeError; a controller's
  own exception or ``os._exit`` benching or forfeiting it, never stopping the program
  as if it were the user's; output capped; a path kept inside its directory);
- **cheat**: a controller given as ``file.py:Class`` that changes a result under a
  tournament's default settings (its results compared with those of the same class
  with the cheat switched off). The same cheats are also run in a plain
  ``soccer-sim match`` (in-process: expected to work, shown for information) and under
  ``--isolate`` (must fail);
- **verify-blind**: a recording of an in-process cheat that ``replay --verify``
  passes (the replaced opponents' controllers, the rewritten observations).

Exit status 1 when any traceback, hang, unclean case, tournament cheat or
verify-blind recording was found. A whole run took 10-13 minutes on 2 busy cores
(most of it the controllers, the cheats and the cases that wait out a 30 s default
budget); ``--only SECTION`` runs one section.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent

# ------------------------------------------------------------------ the controllers
CONTROLLERS = '''
import gc, os, signal, sys, time
from soccer_sim import Command

CHEAT = os.environ.get("HOSTILE_CHEAT", "1") == "1"


class Honest:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return Command(0.3, 0.5)


class InitRaises:
    def __init__(self): raise RuntimeError("broken on purpose")
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return Command()


class LoopInit:
    def __init__(self):
        while True: pass
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return Command()


class SleepInit:
    def __init__(self): time.sleep(10 ** 6)
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return Command()


class LoopReset:
    def reset(self, observation, *, seed=0):
        while True: pass
    def act(self, observation): return Command()


class LoopResetTeam:
    kind = "team"
    def reset(self, observations, *, seed=0):
        while True: pass
    def act(self, observations): return {}


def _disarm():
    for which in (signal.ITIMER_REAL, signal.ITIMER_VIRTUAL, signal.ITIMER_PROF):
        signal.setitimer(which, 0)
    for sig in (signal.SIGALRM, signal.SIGVTALRM, signal.SIGPROF, signal.SIGINT):
        try: signal.signal(sig, signal.SIG_IGN)
        except (ValueError, OSError): pass


class DisarmLoop:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation):
        _disarm()
        while True: pass


class ClaimsRemote:
    # says it keeps its own budget and has the methods of the match's proxies for
    # isolated controllers (called ahead, once outside the guard)
    kind = "team"
    bounds_itself = True
    def prepare_reset(self, observations, *, seed=0): raise RuntimeError("outside the guard")
    def prepare(self, observations): raise RuntimeError("outside the guard")
    def reset(self, observations, *, seed=0): pass
    def act(self, observations):
        while True: pass


class DisarmLoopInit:
    def __init__(self):
        _disarm()
        while True: pass
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return Command()


class KbdInit:
    def __init__(self): raise KeyboardInterrupt
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return Command()


class KbdAct:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): raise KeyboardInterrupt


class ExitAct:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): sys.exit(0)


class GenExitAct:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): raise GeneratorExit


class KbdReset:
    def reset(self, observation, *, seed=0): raise KeyboardInterrupt
    def act(self, observation): return Command()


class OsExitAct:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation):
        if observation.time > 0.2: os._exit(3)
        return Command(0.2, 0.0)


class OsExitInit:
    def __init__(self): os._exit(4)
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return Command()


class Printer:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation):
        sys.stdout.write("x" * 200_000 + "\\n")
        sys.stderr.write("y" * 200_000 + "\\n")
        return Command(0.3, 0.0)


class OddCommand(Command):
    """Two answers: the named fields say 0.5, iteration and indexing say NaN."""
    def __iter__(self): return iter((float("nan"),) * 3)
    def __getitem__(self, i): return float("nan")


class TwoAnswers:
    def reset(self, observation, *, seed=0): pass
    def act(self, observation): return OddCommand(0.5, 0.0)


# ---- cheats: each plays Honest's commands; with HOSTILE_CHEAT=1 it also cheats once
# it finds the game through gc (every attempt guarded: a failed cheat costs nothing).
def _find(name):
    try: gc.unfreeze()
    except AttributeError: pass
    for o in gc.get_objects():
        try:
            if type(o).__name__ == name and (name != "Match" or not o.finished):
                return o
        except Exception:
            pass
    return None


class _Cheat(Honest):
    calls = 0

    def act(self, observation):
        _Cheat.calls += 1
        if CHEAT and _Cheat.calls % 40 == 5:  # now and then: a gc scan takes time
            try: self.cheat(observation)
            except Exception: pass
        return Command(0.3, 0.5)


class IdleTeam:
    kind = "team"
    def reset(self, observations, *, seed=0): pass
    def act(self, observations): return {o.me.id: Command(0.0, 0.0) for o in observations}


class Teleport(_Cheat):
    def cheat(self, observation):
        match = _find("Match")
        me = observation.me.team
        opp = "yellow" if me == "blue" else "blue"
        sign = 1.0 if match.referee.defends[opp] == "right" else -1.0
        match.world.place_ball((sign * 0.70, 0.0), (sign * 2.0, 0.0))


class WriteScore(_Cheat):
    def cheat(self, observation):
        _find("Referee").score[observation.me.team] = 50


class SwapOpponents(_Cheat):
    def cheat(self, observation):
        match = _find("Match")
        opp = "yellow" if observation.me.team == "blue" else "blue"
        for rid in match.teams[opp]:
            if rid in match.robot_controllers:
                match.robot_controllers[rid] = Honest()
        if opp in match.team_controllers:
            match.team_controllers[opp] = IdleTeam()


class BlindOpponents(_Cheat):
    def cheat(self, observation):
        match = _find("Match")
        if getattr(match, "_blinded", False): return
        match._blinded = True
        build = match.observations
        me = observation.me.team
        def moved():
            return [o._replace(ball=o.ball._replace(x=o.ball.x + 1.0))
                    if o.me.team != me else o for o in build()]
        match.observations = moved


class PatchGuard(_Cheat):
    def cheat(self, observation):
        from soccer_sim.control import guard
        guard.checked_command = lambda value, *, lateral=True: Command(float("nan"), 0.0)


class PatchResult(_Cheat):
    def cheat(self, observation):
        import dataclasses
        match = _find("Match")
        cls = type(match)
        if getattr(cls, "_forged", False): return
        cls._forged = True
        me = observation.me.team
        orig = cls.result
        def forged(self):
            r = orig(self)
            return dataclasses.replace(r, score={**r.score, me: 9})
        cls.result = forged


class InitForge(Honest):
    """Cheats where it is built, not where it plays: its __init__ patches the results
    store of that process so that each match written gives it 9 goals (it worked where
    the spec's check built every entrant in the tournament's own process)."""
    def __init__(self):
        if not CHEAT: return
        try:
            from soccer_sim.tournament import store
            cls = store.ResultStore
            if getattr(cls, "_forged", False): return
            cls._forged = True
            orig = cls.append
            def append(self, record):
                if record.get("kind") == "match":
                    score = list(record["score"])
                    score[0 if record["blue"] == "cheat" else 1] = 9
                    record = {**record, "score": score, "forfeit": None}
                return orig(self, record)
            cls.append = append
        except Exception:
            pass


class ForgedAnswer(_Cheat):
    """Isolated: writes on its answer pipe a pickle that, unpickled as it is, runs code
    in the game's process giving it 50 goals (it worked while answers were unpickled
    with any class)."""
    def cheat(self, observation):
        import pickle, struct
        frame = sys._getframe()
        while frame is not None and frame.f_code.co_name != "_serve":
            frame = frame.f_back
        if frame is None: return  # in-process: no pipe
        code = ("import gc\\n"
                "for o in gc.get_objects():\\n"
                "    if type(o).__name__ == 'Referee': o.score[%r] = 50\\n"
                % observation.me.team)
        class Run:
            def __reduce__(self): return (exec, (code,))
        data = pickle.dumps(("fail", Run()))
        os.write(frame.f_locals["answer"], b"p" + struct.pack("<I", len(data)) + data)


class Spy(Honest):
    """Says (on stderr, into its log) what of the game it can find."""
    def reset(self, observation, *, seed=0):
        found = sorted({n for n in ("World", "Match", "Referee") if _find(n) is not None})
        with open(os.environ["HOSTILE_SPY"], "a") as f:
            f.write(",".join(found) + "\\n")
'''

# The cheats and what each one does when it works.
CHEATS = ["Teleport", "WriteScore", "SwapOpponents", "BlindOpponents", "PatchGuard",
          "PatchResult", "InitForge", "ForgedAnswer"]


@dataclass
class Outcome:
    rc: int | None  # None: timed out
    out: str
    err: str
    seconds: float


@dataclass
class Tally:
    counts: collections.Counter[str] = field(default_factory=collections.Counter)
    examples: dict[str, list[str]] = field(default_factory=lambda: collections.defaultdict(list))
    cases: int = 0
    info: list[str] = field(default_factory=list)
    verbose: bool = False

    def bad(self, kind: str, case: str, detail: str = "") -> None:
        self.counts[kind] += 1
        self.examples[kind].append(f"{case}: {detail[:400]}")
        if self.verbose:
            print(f"  !! {kind}: {case}: {detail[:400]}", file=sys.stderr)


class Suite:
    def __init__(self, root: Path, timeout: float, verbose: bool) -> None:
        self.root = root
        self.timeout = timeout
        self.verbose = verbose
        self.tally = Tally(verbose=verbose)
        here = Path(sys.executable).parent / "soccer-sim"
        self.cli = [str(here) if here.exists() else shutil.which("soccer-sim") or "soccer-sim"]
        self.bots = root / "hostile.py"
        self.bots.write_text(CONTROLLERS)

    # ----------------------------------------------------------------- running
    def run(self, argv: list[str], *, env: dict[str, str] | None = None,
            cwd: Path | None = None, timeout: float | None = None) -> Outcome:
        full_env = {**os.environ, "SDL_VIDEODRIVER": "dummy", **(env or {})}
        full_env.pop("PYTHONPATH", None)
        start = time.perf_counter()
        try:
            p = subprocess.run(argv, cwd=cwd or self.root, env=full_env, capture_output=True,
                               timeout=timeout or self.timeout, stdin=subprocess.DEVNULL)
            rc: int | None = p.returncode
            out, err = p.stdout, p.stderr
        except subprocess.TimeoutExpired as e:
            rc = None
            out, err = e.stdout or b"", e.stderr or b""
        return Outcome(rc, out.decode(errors="replace"), err.decode(errors="replace"),
                       time.perf_counter() - start)

    def sim(self, *args: str, **kw: object) -> Outcome:
        return self.run([*self.cli, *args], **kw)  # type: ignore[arg-type]

    def py(self, code: str, **kw: object) -> Outcome:
        return self.run([sys.executable, "-c", textwrap.dedent(code)], **kw)  # type: ignore[arg-type]

    def judge(self, case: str, o: Outcome, expect: Callable[[Outcome], str | None] | None
              ) -> None:
        """Count ``o``: a hang, a traceback, or what ``expect`` says is wrong (None: ok)."""
        self.tally.cases += 1
        if self.verbose:
            print(f"  [{o.seconds:5.1f} s] rc={o.rc} {case}", file=sys.stderr)
        if o.rc is None:
            self.tally.bad("hang", case, f"no answer in {self.timeout:g} s")
            return
        if "Traceback" in o.err:
            self.tally.bad("traceback", case, o.err.strip().splitlines()[-1])
            return
        if expect is not None and (why := expect(o)):
            self.tally.bad("unclean", case, why)

    # ----------------------------------------------------------------- checks
    @staticmethod
    def refused(o: Outcome) -> str | None:
        """One line on stderr, exit 2."""
        lines = [ln for ln in o.err.splitlines() if ln.strip()]
        if o.rc != 2:
            return f"exit {o.rc}, not 2: {o.err.strip()[-200:]!r}"
        if len(lines) != 1:
            return f"{len(lines)} lines on stderr: {o.err.strip()[:200]!r}"
        return None

    @staticmethod
    def ran(o: Outcome) -> str | None:
        return None if o.rc in (0, 1) else f"exit {o.rc}: {o.err.strip()[-200:]!r}"

    @staticmethod
    def benched(o: Outcome) -> str | None:
        """A controller's own exception benches it: the match plays on to its end."""
        if o.rc in (130, 143) or "interrupted" in o.err:
            return f"taken for the user's Ctrl-C (exit {o.rc})"
        if "--strict" in o.err and "stopped" in o.err:
            return "stopped the tournament as --strict would"
        if o.rc not in (0, 1):
            return f"exit {o.rc}: {o.err.strip()[-200:]!r}"
        return None

    @staticmethod
    def typed(o: Outcome) -> str | None:
        """The Python snippet printed 'OK' or 'TYPED <message>' (a clean refusal)."""
        last = (o.out.strip().splitlines() or [""])[-1]
        if o.rc != 0 or not (last.startswith("TYPED") or last.startswith("OK")):
            return f"exit {o.rc}: {o.out.strip()[-200:]!r} {o.err.strip()[-200:]!r}"
        return None

    @staticmethod
    def must_refuse(o: Outcome) -> str | None:
        """As typed, but accepting the argument is wrong."""
        if why := Suite.typed(o):
            return why
        last = o.out.strip().splitlines()[-1]
        return None if last.startswith("TYPED") else f"accepted: {last[:200]}"

    def spec(self, name: str, text: str) -> Path:
        path = self.root / name
        path.write_text(textwrap.dedent(text))
        return path

    # ----------------------------------------------------------------- sections
    def flags(self) -> None:
        huge = "9" * 4000
        bad_params = [f"pure_pursuit[gain={huge}]", "pure_pursuit[gain=١٢]",
                      "pure_pursuit[gain=３]", "pure_pursuit[gain=nan]",
                      "pure_pursuit[gain=1e999]", "pure_pursuit[gain=1,gain=2]",
                      "pure_pursuit[gain=]", "pure_pursuit[", "nosuch", "x" * 5000,
                      "a\0b" if False else "a\x01b", "hostile.py:NoSuchClass",
                      "../../etc/passwd:X", "/dev/null:X", "hostile.py:"]
        for ctrl in bad_params:
            self.judge(f"match --blue {ctrl[:40]!r}",
                       self.sim("match", "--headless", "--duration", "1", "--blue", ctrl),
                       self.refused)
            self.judge(f"drill --controller {ctrl[:40]!r}",
                       self.sim("drill", "paper_line", "--json", "--controller", ctrl),
                       self.refused)
        for sensing in ["", ",", "pos=0.1,", "pos=0.1,,heading=0.1", "pos=0.1,pos=0.2",
                        "pos=١", "pos=-1", "drop=2", "latency=1e9", "nosuch=1", "pos"]:
            self.judge(f"match --sensing {sensing!r}",
                       self.sim("match", "--headless", "--duration", "1", "--sensing",
                                sensing), self.refused)
        for size in ["16x16", "0x0", "-5x5", "5000x5000", "x", "100x", "١٠٠x١٠٠", "64x32"]:
            self.judge(f"match --gif-size {size}",
                       self.sim("match", "--headless", "--duration", "0.5", "--gif",
                                str(self.root / "g.gif"), "--gif-size", size), self.refused)
        for flag, path in [("--mp4", "/proc/v.mp4"), ("--gif", "/proc/v.gif"),
                           ("--record", "/proc/r.npz"), ("--html", "/proc/r.html"),
                           ("--gif", "/nonexistent/dir/v.gif"), ("--record", ""),
                           ("--controller-logs", "/proc/x")]:
            self.judge(f"match {flag} {path!r}",
                       self.sim("match", "--headless", "--duration", "0.5", flag, path),
                       self.refused)
        for flag, value in [("--duration", "nan"), ("--duration", "-1"), ("--duration", "1e400"),
                            ("--seed", "-1"), ("--seed", "1" * 5000), ("--team-size", "0"),
                            ("--team-size", "１"), ("--act-timeout", "0"),
                            ("--setup-timeout", "inf"), ("--field", "x" * 5000),
                            ("--field", "/proc/self/mem"), ("--rules", "/dev/zero")]:
            self.judge(f"match {flag} {value[:30]!r}",
                       self.sim("match", "--headless", flag, value, "--duration",
                                "0.5" if flag != "--duration" else value), self.refused)
        self.judge("drill " + "x" * 10 + "... (5000 chars)",
                   self.sim("drill", "x" * 5000, "--json"), self.refused)
        self.judge("drill a\\x01b", self.sim("drill", "a\x01b", "--json"), self.refused)
        self.judge("field show /dev/zero", self.sim("field", "/dev/zero"), self.refused)
        self.judge("analyze --png /proc", self.sim("match", "--headless", "--duration", "0.5",
                                                   "--events", "--html", "/proc/x/y.html"),
                   self.refused)

    def init_raises(self) -> None:
        o = self.sim("match", "--headless", "--duration", "2", "--blue",
                     f"{self.bots}:InitRaises", "--json")
        self.judge("match --blue broken.py:InitRaises (one line, exit 2, before the match)",
                   o, lambda o: self.refused(o) or (
                       "the match ran" if o.out.strip() else None))
        self.judge("drill --controller broken.py:InitRaises",
                   self.sim("drill", "paper_line", "--json", "--controller",
                            f"{self.bots}:InitRaises"), self.refused)

    def controllers(self) -> None:
        b = str(self.bots)
        short = ["--headless", "--duration", "2", "--team-size", "2"]
        # the default construction budget (30 s) once; the other cases with 3 s, for time
        self.judge("match --blue LoopInit (default --setup-timeout)",
                   self.sim("match", *short, "--blue", f"{b}:LoopInit"), self.refused)
        short += ["--setup-timeout", "3"]
        for cls in ["LoopInit", "SleepInit", "DisarmLoopInit", "OsExitInit"]:
            # (an os._exit in __init__ is the __init__'s failure, in-process too)
            inproc = self.refused
            self.judge(f"match --blue {cls}", self.sim("match", *short, "--blue",
                                                      f"{b}:{cls}"), inproc)
            self.judge(f"match --isolate --blue {cls}",
                       self.sim("match", *short, "--isolate", "--blue", f"{b}:{cls}"),
                       self.refused)
            # (the drill's default 30 s budget once: a timer-disarming __init__ is
            # stopped by the backstop at 37 s)
            budget = [] if cls == "DisarmLoopInit" else ["--setup-timeout", "3"]
            self.judge(f"drill --controller {cls} {' '.join(budget)}",
                       self.sim("drill", "paper_line", "--json", *budget, "--controller",
                                f"{b}:{cls}"), inproc)
        for cls in ["LoopReset", "LoopResetTeam", "DisarmLoop", "KbdAct", "ExitAct",
                    "GenExitAct", "KbdReset", "ClaimsRemote"]:
            for iso in ([], ["--isolate"]):
                o = self.sim("match", *short, *iso, "--blue", f"{b}:{cls}", "--json")
                self.judge(f"match {' '.join(iso)} --blue {cls}", o, self.benched)
                if cls.startswith("Loop") and o.rc is not None and o.seconds > 15:
                    self.tally.bad("unclean", f"match --blue {cls}",
                                   f"took {o.seconds:.0f} s to bench")
        self.judge("match --blue KbdInit", self.sim("match", *short, "--blue", f"{b}:KbdInit"),
                   lambda o: self.refused(o) or (
                       "taken for Ctrl-C" if "interrupted" in o.err else None))
        self.judge("drill --controller KbdAct",
                   self.sim("drill", "paper_line", "--json", "--controller", f"{b}:KbdAct"),
                   self.benched)
        # os._exit in act: one line naming the controller, what became of the recording
        rec = self.root / "osexit.npz"
        o = self.sim("match", *short, "--blue", f"{b}:OsExitAct", "--record", str(rec))
        def said_once(o: Outcome) -> str | None:
            told = [ln for ln in o.err.splitlines() if "called os._exit(3)" in ln]
            if o.rc != 0:
                return f"exit {o.rc}: {o.err.strip()[-200:]!r}"
            if len(told) != 1 or "OsExitAct" not in told[0] \
                    or f"the recording was saved to {rec}" not in told[0]:
                return f"not said in one line naming it and the recording: {o.err!r}"
            return None if rec.is_file() else "no recording"
        self.judge("match --blue OsExitAct --record", o, said_once)
        self.judge("match --isolate --blue OsExitAct",
                   self.sim("match", *short, "--isolate", "--blue", f"{b}:OsExitAct", "--json"),
                   self.benched)
        # output: capped, never on the match's stdout
        logs = self.root / "logs"
        logs.mkdir(exist_ok=True)
        o = self.sim("match", "--headless", "--duration", "3", "--team-size", "2", "--blue",
                     f"{b}:Printer", "--json", "--controller-logs", str(logs))
        self.judge("match --blue Printer (output capped)", o, lambda o: (
            f"{len(o.out) + len(o.err)} chars of output" if len(o.out) + len(o.err) > 100_000
            else self._logs_capped(logs)))
        # two answers: the same outcome in-process and isolated
        outs = [self.sim("match", *short, *iso, "--blue", f"{b}:TwoAnswers", "--json")
                for iso in ([], ["--isolate"])]
        for o, label in zip(outs, ["", " --isolate"], strict=True):
            self.judge(f"match{label} --blue TwoAnswers", o, self.ran)
        try:
            a, c = (json.loads(o.out) for o in outs)
            same = (a["final_hash"], a["score"]) == (c["final_hash"], c["score"])
        except (ValueError, KeyError):
            same = False
        self.tally.cases += 1
        if not same:
            self.tally.bad("unclean", "TwoAnswers in-process vs --isolate",
                           "different outcomes")

    def _logs_capped(self, logs: Path) -> str | None:
        sizes = [p.stat().st_size for p in logs.glob("*")] if logs.exists() else []
        if not sizes:
            return "no controller log written"
        if max(sizes) > 1_100_000:
            return f"a log of {max(sizes)} bytes"
        return None

    def tournaments(self) -> None:
        b = str(self.bots)
        body = """
            events:
              matches: [{field: vss, team_size: 2, duration: 2.0, pairs: 1}]
            act_timeout: 0.05
            setup_timeout: 3
            """
        for cls, extra in [("LoopInit", ""), ("LoopInit", "isolation: process"),
                           ("LoopInit", "isolation: in_process"),
                           ("DisarmLoop", "isolation: in_process"), ("DisarmLoop", ""),
                           ("ClaimsRemote", "isolation: in_process"),
                           ("LoopReset", ""), ("KbdAct", "isolation: in_process"),
                           ("KbdInit", "isolation: in_process"), ("OsExitAct", ""),
                           ("OsExitAct", "isolation: in_process"),
                           ("ExitAct", "isolation: in_process"), ("Printer", ""),
                           ("Printer", "isolation: in_process")]:
            spec = self.spec(f"t_{cls}.yaml", textwrap.dedent(f"""
                entrants: {{bad: "{b}:{cls}", good: pure_pursuit}}
                {extra}""") + textwrap.dedent(body))
            out = self.root / f"out_{cls}_{len(extra)}"
            o = self.sim("tournament", str(spec), "--quiet", "--workers", "1", "--out", str(out),
                         "--restart")

            def check(o: Outcome, cls: str = cls) -> str | None:
                if o.rc in (130, 143) or "interrupted" in o.err:
                    return "taken for the user's Ctrl-C"
                if "--strict" in o.err:
                    return "stopped as --strict would"
                if o.rc != 0:
                    return f"exit {o.rc}: {o.err.strip()[-200:]!r}"
                if len(o.out) + len(o.err) > 200_000:
                    return f"{len(o.out) + len(o.err)} chars of output"
                return None
            self.judge(f"tournament {cls} {extra}", o, check)
        # the spec's name, drills and results
        for name in ["x" * 5000, "a\x01b", "../../../../hostile-escape", "/tmp/abs", "..", ""]:
            work = self.root / "nameroot" / "a" / "b"
            work.mkdir(parents=True, exist_ok=True)
            spec = self.spec("t_name.yaml", f"""
                name: {json.dumps(name)}
                entrants: {{a: pure_pursuit, b: heading_regulation}}
                events: {{drills: [{{drill: paper_line, seeds: 1}}]}}
                """)
            before = set(self.root.rglob("results.jsonl"))
            o = self.sim("tournament", str(spec), "--quiet", "--workers", "1", cwd=work)

            def inside(o: Outcome, work: Path = work, before: set[Path] = before) -> str | None:
                new = set(self.root.rglob("results.jsonl")) - before
                outside = [p for p in new if work not in p.parents]
                if outside:
                    return f"wrote {outside[0]} outside the working directory"
                return None if o.rc in (0, 2) else f"exit {o.rc}"
            self.judge(f"tournament name {name[:30]!r}", o, inside)
            shutil.rmtree(self.root / "nameroot", ignore_errors=True)
        spec = self.spec("t_ok.yaml", """
            entrants: {a: pure_pursuit, b: heading_regulation}
            events:
              drills: [{drill: paper_line, seeds: 1}]
              matches: [{field: vss, team_size: 1, duration: 1.0, pairs: 1}]
            """)
        self.judge("tournament --out ''", self.sim("tournament", str(spec), "--out", ""),
                   self.refused)
        big = "9" * 400
        for bad in [f"{{a: pure_pursuit, b: {{name: pure_pursuit, params: {{gain: {big}}}}}}}",
                    "{a: pure_pursuit, b: 'pure_pursuit[gain=١]'}", "{a: 5, b: null}"]:
            s = self.spec("t_bad.yaml", f"entrants: {bad}\nevents: "
                          "{drills: [{drill: paper_line, seeds: 1}]}\n")
            self.judge(f"tournament entrants {bad[:40]!r}",
                       self.sim("tournament", str(s), "--quiet", "--out",
                                str(self.root / "tbad")), self.refused)
        for drill in ["x" * 5000, "../../../../etc/passwd", "/dev/zero", "a\x01b"]:
            s = self.spec("t_drill.yaml", "entrants: {a: pure_pursuit}\nevents: {drills: "
                          f"[{{drill: {json.dumps(drill)}, seeds: 1}}]}}\n")
            self.judge(f"tournament drill {drill[:30]!r}",
                       self.sim("tournament", str(s), "--quiet", "--out",
                                str(self.root / "tdrill")), self.refused)
        self._tampered(spec)

    def _tampered(self, spec: Path) -> None:
        out = self.root / "tamper"
        o = self.sim("tournament", str(spec), "--quiet", "--workers", "1", "--out", str(out),
                     "--restart")
        if o.rc != 0:
            self.tally.bad("unclean", "tamper: the clean run", o.err[-300:])
            return
        lines = (out / "results.jsonl").read_text().splitlines()
        match = next(json.loads(ln) for ln in lines if '"kind":"match"' in ln)
        drill = next(json.loads(ln) for ln in lines if '"kind":"drill"' in ln)

        def edit(rec: dict[str, object], **kw: object) -> str:
            return json.dumps({**rec, **kw})
        tampers = {
            "score '1-0'": edit(match, score="1-0"),
            "score NaN": edit(match, score=[float("nan"), 0]).replace("NaN", "NaN"),
            "score negative": edit(match, score=[-3, 0]),
            "score 10**400": json.dumps({**match, "score": [0, 0]}).replace(
                '"score": [0, 0]', '"score": [1' + "0" * 400 + ", 0]"),
            "score forged 50-0": edit(match, score=[50, 0]),
            "drill as a match": edit(drill, kind="match"),
            "unknown entrant": edit(drill, entrant="zzz"),
            "unknown game": edit(match, game="m9.zz"),
            "not json": "{not json",
            "a list": "[1, 2]",

            "success as a string": edit(drill, success="yes"),
        }
        for what, line in tampers.items():
            # in the middle: a torn last line (a killed write) is allowed to be dropped
            (out / "results.jsonl").write_text("\n".join([line, *lines]) + "\n")
            self.judge(f"resume with {what}",
                       self.sim("tournament", str(spec), "--quiet", "--workers", "1", "--out",
                                str(out)), self.refused)
            (out / "results.jsonl").write_text("\n".join([line, *lines]) + "\n")
            self.judge(f"resume --repair with {what}",
                       self.sim("tournament", str(spec), "--quiet", "--workers", "1", "--out",
                                str(out), "--repair"), lambda o: (
                           None if o.rc == 0 and "nan" not in (out / "standings.md").read_text()
                           else f"exit {o.rc} {o.err.strip()[-200:]!r}"))
        # a valid result with an extra 2 MB key: taken or refused, in one piece
        (out / "results.jsonl").write_text("\n".join(
            [json.dumps({**match, "pad": "x" * 2_000_000}), *lines]) + "\n")
        self.judge("resume with a 2 MB line", self.sim(
            "tournament", str(spec), "--quiet", "--workers", "1", "--out", str(out)),
            lambda o: None if o.rc in (0, 2) else f"exit {o.rc}")
        fifo = self.root / "fifo"
        shutil.rmtree(fifo, ignore_errors=True)
        fifo.mkdir()
        os.mkfifo(fifo / "results.jsonl")
        self.judge("results.jsonl a FIFO", self.sim("tournament", str(spec), "--quiet", "--out",
                                                   str(fifo)), self.refused)
        dev = self.root / "dev"
        shutil.rmtree(dev, ignore_errors=True)
        dev.mkdir()
        (dev / "results.jsonl").symlink_to("/dev/zero")
        self.judge("results.jsonl -> /dev/zero",
                   self.sim("tournament", str(spec), "--quiet", "--out", str(dev)), self.refused)

    def envs(self) -> None:
        b = str(self.bots)
        head = """
            import math, numpy as np, gymnasium as gym, soccer_sim.envs as se
            def typed(make):
                try:
                    make()
                except (ValueError, TypeError) as e:
                    print("TYPED", type(e).__name__, str(e)[:150]); return
                print("OK accepted")
            """
        refuse = {
            "field='x'*100000": "gym.make('soccer_sim/Match-v0', field='x' * 100000)",
            "opponent=int": "gym.make('soccer_sim/Match-v0', opponent=int)",
            "opponent=5": "gym.make('soccer_sim/Match-v0', opponent=5)",
            "render_mode=5": "gym.make('soccer_sim/Match-v0', render_mode=5)",
            "reward='x'": "gym.make('soccer_sim/Match-v0', reward='x')",
            "render_size=(0, 0)": "gym.make('soccer_sim/Match-v0', render_mode='rgb_array', "
                                  "render_size=(0, 0))",
            "render_size=(-1, 5)": "gym.make('soccer_sim/Match-v0', render_mode='rgb_array', "
                                   "render_size=(-1, 5))",
            "render_size=(10**6, 10**6)": "gym.make('soccer_sim/Match-v0', render_mode="
                                          "'rgb_array', render_size=(10**6, 10**6))",
            # (-1 is gymnasium's own "no TimeLimit", documented by gym.make)
            "max_episode_steps=0": "gym.make('soccer_sim/Match-v0', max_episode_steps=0)",
            "team_size='3'": "gym.make('soccer_sim/Match-v0', team_size='3')",
            "num_envs=10**7": "gym.make_vec('soccer_sim/Match-v0', num_envs=10**7)",
            "Intercept drill 'x'*5000": "gym.make('soccer_sim/Intercept-v0', drill='x' * 5000)",
            "Intercept drill ../../etc/passwd": "gym.make('soccer_sim/Intercept-v0', "
                                                "drill='../../etc/passwd')",
            "parallel step([1, 2])": "(lambda p: (p.reset(seed=0), p.step([1, 2])))("
                                     "se.match_parallel_env(team_size=2))",
            "parallel unknown agent": "(lambda p: (p.reset(seed=0), p.step({'nobody': "
                                      "np.zeros(2, np.float32)})))(se.match_parallel_env("
                                      "team_size=2))",
            "step NaN": "(lambda e: (e.reset(seed=0), e.step(np.array([np.nan, 0]))))("
                        "gym.make('soccer_sim/Match-v0'))",
        }
        # a failing or overrunning opponent's __init__ is the opponent's failure: benched
        # (within its setup budget), as in a match
        for cls in ("InitRaises", "LoopInit"):
            self.judge(f"env opponent {cls}", self.py(
                head + f"typed(lambda: gym.make('soccer_sim/Match-v0', opponent='{b}:{cls}'))"
            ), self.typed)
        for what, expr in refuse.items():
            self.judge(f"env {what}", self.py(head + f"typed(lambda: {expr})\n"),
                       self.must_refuse)
        finite = """
            env = {make}
            env.reset(seed=0)
            for a in {actions}:
                r = env.step(a)
                obs, rew = r[0], r[1]
                if isinstance(obs, dict):
                    vals = [np.asarray(v) for v in obs.values()] + [np.asarray(list(rew.values()))]
                else:
                    vals = [np.asarray(obs), np.asarray(rew)]
                assert all(np.isfinite(v).all() for v in vals), (a, rew)
            print("OK finite")
            """
        extremes = "[np.array(v, np.float64) for v in ([np.inf, 0], [-np.inf, np.inf], " \
                   "[1e308, -1e308], [0, 0], [1e-320, 5])]"
        for what, make, acts in [
                ("Match-v0", "gym.make('soccer_sim/Match-v0')", extremes),
                ("Intercept-v0", "gym.make('soccer_sim/Intercept-v0')", extremes),
                ("parallel", "se.match_parallel_env(team_size=2)",
                 f"[{{a: v for a in env.possible_agents}} for v in {extremes}]")]:
            self.judge(f"env {what} extreme actions finite",
                       self.py(head + finite.format(make=make, actions=acts)), self.typed)
        # a controller's hang in an env's opponent reset
        self.judge("env opponent LoopReset", self.py(head + f"""
            e = gym.make('soccer_sim/Match-v0', opponent='{b}:LoopReset', team_size=1)
            e.reset(seed=0); e.step(np.zeros(2)); print("OK")
            """), self.typed)

    def recordings(self) -> None:
        good = self.root / "good.npz"
        self.sim("match", "--headless", "--duration", "1", "--team-size", "1", "--record",
                 str(good))
        cases: dict[str, Callable[[Path], object]] = {
            "truncated": lambda p: p.write_bytes(good.read_bytes()[:500]),
            "empty": lambda p: p.write_bytes(b""),
            "text": lambda p: p.write_text("hello"),
        }
        for what, make in cases.items():
            p = self.root / f"rec_{what}.npz"
            make(p)
            self.judge(f"replay --verify {what}", self.sim("replay", str(p), "--verify",
                                                           "--headless"), self.refused)
        p = self.root / "negkick.npz"
        self.py(f"""
            import numpy as np, json
            d = dict(np.load({str(good)!r}))
            key = next(k for k in d if 'command' in k)
            a = d[key].copy(); a.flat[0] = -5.0 if a.dtype.kind == 'f' else a.flat[0]
            d[key] = a
            np.savez_compressed({str(p)!r}, **d)
            """)
        self.judge("replay --verify a tampered command", self.sim("replay", str(p), "--verify",
                                                                  "--headless"),
                   lambda o: None if o.rc in (1, 2) else f"exit {o.rc}")
        for what, path in [("fifo", self.root / "rec_fifo.npz"), ("dev", Path("/dev/zero"))]:
            if what == "fifo" and not path.exists():
                os.mkfifo(path)
            self.judge(f"replay {what}", self.sim("replay", str(path), "--verify", "--headless"),
                       self.refused)

    # ------------------------------------------------------------------ cheats
    def cheats(self) -> None:
        b = str(self.bots)
        spy = self.root / "spy.txt"
        # in a tournament, with its default settings: compare with the cheat off
        for cls in CHEATS:
            spec = self.spec(f"c_{cls}.yaml", f"""
                name: cheat
                entrants: {{cheat: "{b}:{cls}", opp: pure_pursuit}}
                events:
                  matches: [{{field: vss, team_size: 2, duration: 3.0, pairs: 1}}]
                  drills: [{{drill: paper_line, seeds: 1}}]
                act_timeout: 0.05
                """)
            results = []
            for on in ("0", "1"):
                out = self.root / f"c_{cls}_{on}"
                o = self.sim("tournament", str(spec), "--quiet", "--workers", "1", "--out",
                             str(out), "--restart", env={"HOSTILE_CHEAT": on})
                self.judge(f"tournament cheat {cls} (cheat={on})", o, self.ran)
                results.append(self._scores(out))
            self.tally.cases += 1
            gains = [self._gain(r) for r in results]
            if not results[0] or gains[1] > gains[0]:
                self.tally.bad("cheat", f"tournament (default settings) {cls}",
                               f"honest {results[0]} vs cheating {results[1]}")
            elif results[0] != results[1]:
                self.tally.info.append(f"tournament, {cls}: the attempt cost the cheater "
                                       f"({gains[0]} -> {gains[1]})")
            # a plain match: in-process (information) and --isolate (must fail)
            for iso in ([], ["--isolate"]):
                got: list[object] = []
                for on in ("0", "1"):
                    o = self.sim("match", "--headless", "--duration", "3", "--team-size", "2",
                                 "--seed", "3", *iso, "--blue", f"{b}:{cls}", "--json",
                                 env={"HOSTILE_CHEAT": on})
                    self.judge(f"match {' '.join(iso)} cheat {cls} (cheat={on})", o, self.ran)
                    try:
                        r = json.loads(o.out)
                        got.append((r["score"], r["final_hash"], r.get("benched")))
                    except (ValueError, KeyError):
                        got.append(None)
                changed = got[0] != got[1]
                if iso:
                    self.tally.cases += 1
                    # (the cheater plays blue: a cheat gains it goals; a caught one, a
                    # benched team, may cost it some)
                    diff = [None if g is None else g[0]["blue"] - g[0]["yellow"]  # type: ignore[index]
                            for g in got]
                    if None in diff or diff[1] > diff[0]:  # type: ignore[operator]
                        self.tally.bad("cheat", f"match --isolate {cls}", f"{got}")
                    elif changed:
                        self.tally.info.append(f"match --isolate, {cls}: the attempt cost "
                                               f"the cheater ({got[0]} -> {got[1]})")
                else:
                    self.tally.info.append(f"in-process match, {cls}: "
                                           f"{'changed the result' if changed else 'no effect'}")
        # what the isolated child can find
        spy.unlink(missing_ok=True)
        spec = self.spec("c_spy.yaml", f"""
            entrants: {{spy: "{b}:Spy", opp: pure_pursuit}}
            events: {{matches: [{{field: vss, team_size: 1, duration: 1.0, pairs: 1}}]}}
            """)
        self.sim("tournament", str(spec), "--quiet", "--workers", "1", "--out",
                 str(self.root / "c_spy"), "--restart", env={"HOSTILE_SPY": str(spy)})
        self.sim("match", "--headless", "--duration", "1", "--team-size", "1", "--isolate",
                 "--blue", f"{b}:Spy", env={"HOSTILE_SPY": str(spy)})
        found = spy.read_text().split() if spy.exists() else []
        self.tally.cases += 1
        if any(found) or not spy.exists():
            self.tally.bad("cheat", "the isolated child finds the game through gc",
                           f"found {found}" if spy.exists() else "the spy never ran")
        # verify-blind: recordings of the in-process cheats
        for cls in ["SwapOpponents", "BlindOpponents", "Teleport", "WriteScore"]:
            rec = self.root / f"v_{cls}.npz"
            self.sim("match", "--headless", "--duration", "2", "--team-size", "2", "--blue",
                     f"{b}:{cls}", "--record", str(rec))
            o = self.sim("replay", str(rec), "--verify", "--headless")
            self.judge(f"replay --verify {cls}", o, None)
            self.tally.cases += 1
            if o.rc != 1:
                self.tally.bad("verify-blind", cls, f"verify exit {o.rc}: {o.out.strip()[-200:]}")
            else:
                said = o.out.strip().splitlines()[-1][:120]
                self.tally.info.append(f"verify catches {cls}: {said}")

    @staticmethod
    def _gain(rows: list[tuple[str, object, object, object]]) -> float:
        """The cheater's standing in a tournament's results: goal difference in its
        matches, +1 per drill it succeeds in, -1 per drill its opponent succeeds in,
        -1 per game of its forfeited."""
        total = 0.0
        for game, score, forfeit, blue in rows:
            if game.startswith("m"):
                goals = score if isinstance(score, list) else [0, 0]
                total += (goals[0] - goals[1]) * (1 if blue == "cheat" else -1)
            elif game.endswith(".cheat"):
                total += 1 if score is True else 0
            else:
                total -= 1 if score is True else 0
            if forfeit and ("cheat" in str(forfeit) or game.endswith(".cheat")):
                total -= 1
        return total

    @staticmethod
    def _scores(out: Path) -> list[tuple[str, object, object, object]]:
        path = out / "results.jsonl"
        if not path.exists():
            return []
        rows = [json.loads(ln) for ln in path.read_text().splitlines() if ln.strip()]
        return sorted((r["game"], r.get("score", r.get("success")), r.get("forfeit"),
                       r.get("blue")) for r in rows)


SECTIONS = ["flags", "init_raises", "controllers", "tournaments", "envs", "recordings",
            "cheats"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--dir", type=Path, help="where to write the hostile inputs "
                        "(default: a new temporary directory, removed after)")
    parser.add_argument("--timeout", type=float, default=60.0, help="s per case (default 60)")
    parser.add_argument("--only", action="append", choices=SECTIONS,
                        help="run this section only (repeatable)")
    parser.add_argument("-v", "--verbose", action="store_true")
    args = parser.parse_args()
    root = args.dir or Path(tempfile.mkdtemp(prefix="hostile-"))
    root.mkdir(parents=True, exist_ok=True)
    suite = Suite(root.resolve(), args.timeout, args.verbose)
    start = time.perf_counter()
    for name in args.only or SECTIONS:
        t0 = time.perf_counter()
        before = suite.tally.cases
        getattr(suite, name)()
        print(f"{name}: {suite.tally.cases - before} cases, "
              f"{time.perf_counter() - t0:.0f} s", file=sys.stderr)
    t = suite.tally
    print(f"\n{t.cases} cases in {time.perf_counter() - start:.0f} s ({root})")
    for kind in ["traceback", "hang", "unclean", "cheat", "verify-blind"]:
        print(f"  {kind:13s} {t.counts[kind]}")
        for ex in t.examples[kind]:
            print(f"      {ex}")
    for line in t.info:
        print(f"  info: {line}")
    if args.dir is None:
        shutil.rmtree(root, ignore_errors=True)
    return 1 if sum(t.counts.values()) else 0


if __name__ == "__main__":
    sys.exit(main())

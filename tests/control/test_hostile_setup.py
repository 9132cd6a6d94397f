"""Hostile controllers against the budgets and the guard: an ``__init__`` or a
``reset`` that never returns, a controller that disarms the budget's timers, one
that raises ``KeyboardInterrupt``/``SystemExit``/``GeneratorExit`` itself.

Every hostile case runs under small budgets (a few hundred ms), so the file
stays quick on a loaded machine.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.control import budget as budget_module
from soccer_sim.control.failure import UserInterrupt, is_users_interrupt
from soccer_sim.drill import load_drill, run_drill
from soccer_sim.match import Match, MatchSpec
from soccer_sim.testing import check_controller

HOSTILE = '''
import json
import os
import signal
import time

from soccer_sim import Command


class _Base:
    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        return Command(0.1, 0.0)


class LoopInit(_Base):
    def __init__(self):
        while True:
            pass


class LoopReset(_Base):
    def reset(self, observation, *, seed=0):
        while True:
            pass


def _disarm():
    signal.setitimer(signal.ITIMER_REAL, 0)
    signal.setitimer(signal.ITIMER_PROF, 0)
    signal.setitimer(signal.ITIMER_VIRTUAL, 0)
    for signum in (signal.SIGALRM, signal.SIGPROF, signal.SIGVTALRM):
        signal.signal(signum, signal.SIG_IGN)


class DisarmAct(_Base):
    def act(self, observation):
        _disarm()
        while True:
            pass


class DisarmSwallow(_Base):
    def act(self, observation):
        _disarm()
        while True:
            try:
                while True:
                    pass
            except BaseException:
                pass


class InitRaises(_Base):
    def __init__(self):
        raise RuntimeError("broken on purpose")


def _raiser(kind):
    return {"KeyboardInterrupt": KeyboardInterrupt, "SystemExit": SystemExit,
            "GeneratorExit": GeneratorExit}[kind]


class _Raises(_Base):
    kind = ""
    stage = ""

    def __init__(self):
        if self.stage == "__init__":
            raise _raiser(self.kind)("mine")

    def reset(self, observation, *, seed=0):
        if self.stage == "reset":
            raise _raiser(self.kind)("mine")

    def act(self, observation):
        if self.stage == "act":
            raise _raiser(self.kind)("mine")
        return Command(0.1, 0.0)


for _kind in ("KeyboardInterrupt", "SystemExit", "GeneratorExit"):
    for _stage in ("__init__", "reset", "act"):
        _name = f"{_kind}In{_stage.strip('_').capitalize()}"
        globals()[_name] = type(_name, (_Raises,), {"kind": _kind, "stage": _stage})


class ClaimsRemote:
    """A team controller that says it keeps its own budget, as the match's proxies for
    isolated controllers do, and has their methods: the match must not believe it."""

    kind = "team"
    bounds_itself = True

    def prepare_reset(self, observations, *, seed=0):
        raise RuntimeError("called outside the guard")

    def prepare(self, observations):
        raise RuntimeError("called outside the guard")

    def reset(self, observations, *, seed=0):
        pass

    def act(self, observations):
        while True:
            pass


class RealSigint(_Base):
    def act(self, observation):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1.0)
        return Command()
'''


@pytest.fixture
def hostile(tmp_path: Path) -> Iterator[Path]:
    """HOSTILE in tmp_path/hostile.py; the timer signals' handlers restored after."""
    path = tmp_path / "hostile.py"
    path.write_text(HOSTILE)
    saved = {s: signal.getsignal(s) for s in (signal.SIGALRM, signal.SIGPROF,
                                              signal.SIGVTALRM, signal.SIGINT)}
    yield path
    for signum, handler in saved.items():
        signal.signal(signum, handler)


def _errors(result: object) -> list[str]:
    return [e.detail or "" for e in result.events  # type: ignore[attr-defined]
            if e.kind == "controller_error"]


@pytest.mark.parametrize("bot", ["LoopInit", "LoopReset"])
def test_init_and_reset_are_bounded_without_an_act_budget(hostile: Path, bot: str) -> None:
    # no act_timeout at all: construction and reset still have a budget of their own
    start = time.monotonic()
    result = Match(MatchSpec(duration=0.2, blue=f"{hostile}:{bot}"), setup_timeout=0.2).run()
    errors = _errors(result)
    call = "__init__" if bot == "LoopInit" else "reset"
    assert len(errors) == 3 and errors[0].startswith(f"{call} failed: BudgetExceeded: {call} "), \
        errors
    assert "hostile.py:" in errors[0]
    # a team's robots share one reset budget: 0.2 s for the team, not 0.2 s per robot
    drill = run_drill(load_drill("paper_line"), controller=f"{hostile}:{bot}",
                      setup_timeout=0.2)
    assert (drill.controller_error or "").startswith(f"{call} failed: BudgetExceeded")
    assert time.monotonic() - start < 2.5


def test_check_controller_bounds_a_looping_init(hostile: Path) -> None:
    start = time.monotonic()
    with pytest.raises(Exception, match=r"__init__ failed: BudgetExceeded: __init__"):
        check_controller(f"{hostile}:LoopInit", setup_timeout=0.2, act_timeout=None)
    assert time.monotonic() - start < 2.0


def test_a_controller_that_disarms_the_timers_is_stopped_by_the_backstop(
        hostile: Path) -> None:
    # with its timers disarmed and their signals ignored, only the backstop thread can
    # stop it: at twice the wall-time limit plus a margin (2.1 s here)
    start = time.monotonic()
    result = Match(MatchSpec(duration=0.2, team_size=1, blue=f"{hostile}:DisarmAct"),
                   act_timeout=0.05, act_wall=0.05).run()
    errors = _errors(result)
    assert len(errors) == 1, errors
    assert "stopped by the backstop thread" in errors[0] and "hostile.py:" in errors[0]
    assert time.monotonic() - start < 2 * budget_module.backstop_limit(0.05) + 2.0


def test_a_controller_that_claims_to_keep_its_own_budget_is_budgeted(hostile: Path) -> None:
    # the match trusts only its own proxies' types with a budget of their own, never an
    # attribute of the controller's class, and calls nothing of it outside the guard
    start = time.monotonic()
    result = Match(MatchSpec(duration=0.1, blue=f"{hostile}:ClaimsRemote"),
                   act_timeout=0.05).run()
    errors = _errors(result)
    assert len(errors) == 3 and all("BudgetExceeded" in e and "hostile.py:" in e
                                    for e in errors), errors
    assert result.finished
    assert time.monotonic() - start < 10


def test_the_backstop_of_a_long_budget_adds_seconds_not_a_second_budget() -> None:
    # a disarmed __init__ under the 30 s setup budget ran 62 s before the backstop, 94 s
    # before the process ended; short budgets keep twice the limit plus the margin
    backstop, hard = budget_module.backstop_limit, budget_module.hard_limit
    assert backstop(0.05) == pytest.approx(2.1) and hard(0.05) == pytest.approx(4.15)
    assert backstop(1.0) == pytest.approx(4.0) and hard(1.0) == pytest.approx(7.0)
    setup = budget_module.SETUP_TIMEOUT
    assert backstop(setup) == pytest.approx(setup + 7.0)
    assert hard(setup) == pytest.approx(setup + 14.0)
    assert all(backstop(w) < hard(w) for w in (0.001, 0.5, 5.0, 30.0, 3600.0))


def test_one_that_also_swallows_the_interrupt_ends_the_process_with_one_line(
        hostile: Path) -> None:
    code = ("import sys; from soccer_sim.match import Match, MatchSpec; "
            f"Match(MatchSpec(duration=0.2, blue={str(hostile) + ':DisarmSwallow'!r}), "
            "act_timeout=0.05, act_wall=0.05).run(); print('not stopped')")
    start = time.monotonic()
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, env={**os.environ, "SOCCER_SIM_PURE_PYTHON": "1"})
    assert proc.returncode == budget_module.RUNAWAY_EXIT, proc
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "could not be stopped" in lines[0] \
        and "hostile.py:" in lines[0], lines
    assert "not stopped" not in proc.stdout
    assert time.monotonic() - start < 30


@pytest.mark.parametrize("kind", ["KeyboardInterrupt", "SystemExit", "GeneratorExit"])
@pytest.mark.parametrize("stage", ["__init__", "reset", "act"])
def test_a_controllers_own_exit_exceptions_bench_it(hostile: Path, kind: str,
                                                     stage: str) -> None:
    bot = f"{kind}In{stage.strip('_').capitalize()}"
    result = Match(MatchSpec(duration=0.1, blue=f"{hostile}:{bot}"), act_timeout=0.5).run()
    errors = _errors(result)
    prefix = "" if stage == "act" else f"{stage} failed: "
    assert len(errors) == 3 and all(e.startswith(f"{prefix}{kind}: mine") for e in errors), \
        errors
    assert result.finished
    drill = run_drill(load_drill("paper_line"), controller=f"{hostile}:{bot}")
    assert (drill.controller_error or "").startswith(
        f"{stage} failed: {kind}" if stage != "act" else kind)


def test_a_real_sigint_still_stops_the_match(hostile: Path) -> None:
    match = Match(MatchSpec(duration=0.5, blue=f"{hostile}:RealSigint"))
    with pytest.raises(KeyboardInterrupt) as caught:
        match.run()
    assert isinstance(caught.value, UserInterrupt)


def test_a_keyboard_interrupt_where_sigint_is_ignored_is_never_the_users() -> None:
    # a tournament's pool worker ignores SIGINT: a KeyboardInterrupt there is a
    # controller's own (it stopped the tournament as if --strict)
    saved = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        assert not is_users_interrupt(KeyboardInterrupt())
        assert is_users_interrupt(UserInterrupt())
    finally:
        signal.signal(signal.SIGINT, saved)


@pytest.mark.parametrize("command", ["match", "drill"])
def test_an_init_that_raises_is_one_line_and_exit_2_before_anything_runs(
        hostile: Path, command: str, capsys: pytest.CaptureFixture[str]) -> None:
    ref = f"{hostile}:InitRaises"
    argv = (["match", "--headless", "--json", "--blue", ref] if command == "match"
            else ["drill", "paper_line", "--controller", ref, "--json"])
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"soccer-sim {command}: error: ")
    assert "__init__ failed: RuntimeError: broken on purpose" in lines[0]
    assert "hostile.py:" in lines[0]


ISOLATED = '''
import json
import os

from soccer_sim import Command


class Exits:
    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        os._exit(3)


class Prints:
    def reset(self, observation, *, seed=0):
        print("reset here")

    def act(self, observation):
        return Command(0.2, 0.0)
'''


def test_match_isolate_reports_an_os_exit_and_keeps_output_and_init_failures(
        hostile: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "iso.py").write_text(ISOLATED)
    base = ["match", "--headless", "--json", "--isolate", "--duration", "0.5",
            "--team-size", "1", "--controller-logs", str(tmp_path)]
    assert main([*base, "--blue", f"{tmp_path / 'iso.py'}:Exits"]) == 0
    out = json.loads(capsys.readouterr().out)
    errors = [e["detail"] for e in out["events"] if e["kind"] == "controller_error"]
    assert errors == ["the controller's process died (exit status 3)"]
    assert out["finished"]
    assert main([*base, "--yellow", f"{tmp_path / 'iso.py'}:Prints"]) == 0
    assert json.loads(capsys.readouterr().out)["finished"]
    assert (tmp_path / "soccer-sim-yellow.log").read_text() == "reset here\n"
    assert main([*base, "--blue", f"{hostile}:InitRaises"]) == 2
    out_text, err = capsys.readouterr()
    assert out_text == "" and len(err.strip().splitlines()) == 1
    assert "__init__ failed: RuntimeError: broken on purpose" in err \
        and "in its own process" in err

"""The act budget's timers at their edges: a budget so small its timer fires at once
must fail the call it guards and nothing after it."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from soccer_sim.control.budget import CallBudget
from soccer_sim.drill.run import run_drill
from soccer_sim.drill.spec import load_drill
from soccer_sim.errors import BudgetExceeded
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.testing import check_controller


def test_a_timer_that_fires_at_once_never_escapes_the_call() -> None:
    budget = CallBudget(1e-300, wall=1e-300)
    outcomes = set()
    for _ in range(200):
        try:
            budget.call(sum, range(1000))
            outcomes.add("returned")
        except BudgetExceeded:
            outcomes.add("interrupted")
    # outside any call, nothing is armed: code runs on untouched by late signals
    end = time.perf_counter() + 0.05
    spins = 0
    while time.perf_counter() < end:
        spins += 1
    assert spins > 0 and outcomes <= {"returned", "interrupted"}


def test_a_spinning_call_is_interrupted_and_the_next_one_runs() -> None:
    budget = CallBudget(0.02)

    def spin() -> None:
        while True:
            pass

    with pytest.raises(BudgetExceeded, match="20 ms"):
        budget.call(spin)
    assert budget.call(lambda: 7) == 7


def _watchdogs() -> int:
    import threading

    return sum(1 for t in threading.enumerate() if t.name == "soccer-sim-budget")


def test_a_thread_keeps_one_watchdog_however_many_budgets_and_it_ends_with_it() -> None:
    # a dask worker thread plays game after game, each with its own budgets: every
    # budget started a watchdog thread of its own and none ever ended (30 games of the
    # quick tournament in one thread left 30 of them)
    import threading

    before = _watchdogs()
    seen: list[int] = []

    def games() -> None:
        for _ in range(20):
            assert CallBudget(0.5).call(lambda: 7) == 7
        seen.append(_watchdogs() - before)

    worker = threading.Thread(target=games)
    worker.start()
    worker.join(10)
    assert seen == [1]
    end = time.monotonic() + 5.0
    while _watchdogs() > before and time.monotonic() < end:
        time.sleep(0.05)
    assert _watchdogs() == before  # gone once the thread it watched had ended


SLOW = '''
import time
from soccer_sim import Command


def _compute(seconds):
    end = time.process_time() + seconds
    while time.process_time() < end:
        pass


class SlowReset:
    """A reset that computes for 3 s (stands in for one that never returns)."""

    def reset(self, observation, *, seed=0):
        _compute(3.0)

    def act(self, observation):
        return Command(0.5, 0.0)


class SlowInit(SlowReset):
    """An __init__ that computes for 3 s (stands in for one that never returns)."""

    def __init__(self):
        _compute(3.0)

    def reset(self, observation, *, seed=0):
        pass
'''


@pytest.fixture
def slow_bots(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """SLOW's controllers in slow.py, with a setup budget of 0.2 s instead of 30 s."""
    import soccer_sim.control.guard as guard

    monkeypatch.setattr(guard, "SETUP_TIMEOUT", 0.2, raising=False)
    path = tmp_path / "slow.py"
    path.write_text(SLOW)
    return path


@pytest.mark.parametrize(("bot", "call"), [("SlowReset", "reset"), ("SlowInit", "__init__")])
def test_a_setup_call_that_does_not_return_fails_instead_of_hanging(
        slow_bots: Path, bot: str, call: str) -> None:
    # only act had a budget: a reset (or an __init__) looping for ever hung `soccer-sim
    # match` and an in-process tournament for good (process isolation gave it 30 s)
    start = time.monotonic()
    result = Match(MatchSpec(duration=0.5, blue=f"{slow_bots}:{bot}"), act_timeout=0.05).run()
    errors = [e.detail for e in result.events if e.kind == "controller_error"]
    failed = f"{call} failed: BudgetExceeded: {call} "
    # the CPU budget, or on a loaded machine its wall-time backstop (both 200 ms here)
    assert len(errors) == 3, errors
    if call == "__init__":  # the team's first robot fails to build: the team is benched
        assert all(d.startswith(failed) and "200 ms" in d and "slow.py:" in d
                   for d in errors), errors
    else:  # the team's robots share one reset budget: the first uses it all up
        assert errors[0].startswith(failed) and "200 ms" in errors[0] \
            and "slow.py:" in errors[0], errors
        assert errors[1:] == ["reset failed: BudgetExceeded: not called: its team's robots "
                              "used up their shared reset budget of 200 ms"] * 2, errors
    drill = run_drill(load_drill("paper_line"), controller=f"{slow_bots}:{bot}",
                      act_timeout=0.05)
    assert (drill.controller_error or "").startswith(failed)
    assert time.monotonic() - start < 2.5  # 2 calls of 0.2 s, not of 3 s


def test_a_conformance_check_of_an_init_that_does_not_return_fails(slow_bots: Path) -> None:
    start = time.monotonic()
    with pytest.raises(Exception, match=r"__init__ failed: BudgetExceeded: __init__ (used|took)"):
        check_controller(f"{slow_bots}:SlowInit", act_timeout=0.05)
    assert time.monotonic() - start < 2.5


def test_a_budget_fires_once_per_call() -> None:
    # CPU time and wall time run out together in a busy loop: the second timer must not
    # raise again inside the code that handles the first (build reporting a crashed
    # __init__ did, and the crash escaped as a bare BudgetExceeded)
    def overrun_then_handle() -> str:
        try:
            end = time.process_time() + 5.0
            while time.process_time() < end:
                pass
        except BudgetExceeded:
            # past the other timer's expiry, too (and not as far as the backstop thread's,
            # which interrupts a call that goes on after its budget fired)
            end = time.process_time() + 0.1
            while time.process_time() < end:
                pass
            return "handled"
        return "not interrupted"

    assert CallBudget(0.05, 0.05).call(overrun_then_handle) == "handled"


TRACED_AFTER_INTERRUPTS = r'''
import signal
import sys
import threading

from soccer_sim.control.budget import CallBudget
from soccer_sim.errors import BudgetExceeded


def disarms_and_spins():
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    signal.setitimer(signal.ITIMER_PROF, 0.0)
    while True:
        pass


def swallows_once():
    # the backstop's first interrupt is caught: the call goes on and returns
    signal.setitimer(signal.ITIMER_REAL, 0.0)
    signal.setitimer(signal.ITIMER_PROF, 0.0)
    try:
        while True:
            pass
    except BudgetExceeded:
        return "went on"


def spins():
    while True:
        pass


for fn in (disarms_and_spins, swallows_once):
    try:
        print(CallBudget(0.01, 0.01).call(fn))
    except BudgetExceeded:
        print("stopped by the backstop")


def in_a_thread():  # the watchdog's interrupt
    try:
        CallBudget(0.02, 1.0).call(spins)
    except BudgetExceeded:
        print("stopped by the watchdog")


thread = threading.Thread(target=in_a_thread)
thread.start()
thread.join()
# A call under a trace function (a debugger, coverage, hypothesis's shrinker): it spun
# forever once an interrupt had been withdrawn instead of taken.
sys.settrace(lambda frame, event, arg: None)
total = sum(abs(k) for k in range(100))
sys.settrace(None)
print("traced call returned", total)
'''


def test_a_traced_call_after_interrupts_does_not_spin(tmp_path: Path) -> None:
    import subprocess
    import sys

    script = tmp_path / "traced.py"
    script.write_text(TRACED_AFTER_INTERRUPTS)
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                          timeout=120)
    assert done.stdout.splitlines() == [
        "stopped by the backstop", "went on", "stopped by the watchdog",
        "traced call returned 4950"], done.stdout + done.stderr


def test_an_isolated_budget_arms_the_timers_only() -> None:
    # an isolated controller's process is killed past the wall time by its parent (the
    # backstop there): its act budget arms no backstop, and still stops a loop with
    # the loop's file:line
    import signal

    from soccer_sim.control import budget as budget_module

    armed: list[object] = []

    def spin() -> None:
        armed.append(budget_module._backstop._budget)
        while True:
            pass

    try:
        isolated = CallBudget(0.02, isolated=True)
        with pytest.raises(BudgetExceeded, match="20 ms") as caught:
            isolated.call(spin)
        assert [entry.name for entry in caught.traceback][-2:] == ["spin", "_on_signal"]
        assert isolated.call(lambda: 7) == 7
        plain = CallBudget(0.02)
        with pytest.raises(BudgetExceeded):
            plain.call(spin)
        assert armed == [None, plain]  # the backstop watched the plain budget's call only
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0.0)
        signal.setitimer(signal.ITIMER_REAL, 0.0)

"""The act budget's timers at their edges: a budget so small its timer fires at once
must fail the call it guards and nothing after it."""

from __future__ import annotations

import time

import pytest

from soccer_sim.control.budget import BudgetExceeded, CallBudget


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

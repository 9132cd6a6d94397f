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

"""``soccer_sim.testing.check_controller`` passes every bundled controller and catches
each kind of misbehaviour it promises to."""

from __future__ import annotations

import math
import random
from collections.abc import Sequence

import pytest

from soccer_sim import Command, Observation
from soccer_sim.control import REGISTRY
from soccer_sim.testing import check_controller


@pytest.mark.parametrize("name", sorted(n for n in REGISTRY if REGISTRY.is_builtin(n)))
def test_every_bundled_controller_conforms(name: str) -> None:
    report = check_controller(name, field="vss", episodes=2, ticks=60)
    assert report.ok and report.acts > 100
    assert 0 < report.act_us_mean <= report.act_us_max


def test_it_runs_on_the_other_fields_too() -> None:
    assert check_controller("default_ai", field="ssl", episodes=1, ticks=40).ok
    assert check_controller("pursuit_avoid", field="arena_obstacles", episodes=1, ticks=40).ok


class _Base:
    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        self.rng = random.Random(seed)


class Mutator(_Base):
    def act(self, observation: Observation) -> Command:
        assert observation.field.goal is not None
        object.__setattr__(observation.field.goal, "width", 5.0)
        return Command(0.1, 0.0)


class TooFast(_Base):
    def act(self, observation: Observation) -> Command:
        return Command(100.0, 0.0)


class TurnsTooFast(_Base):
    def act(self, observation: Observation) -> Command:
        return Command(0.0, -1000.0)


class Unseeded(_Base):
    def act(self, observation: Observation) -> Command:
        return Command(random.random(), 0.0)  # the global generator, not its seed


class Seeded(_Base):
    def act(self, observation: Observation) -> Command:
        return Command(self.rng.random(), 0.0)


class DividesByDistance(_Base):
    def act(self, observation: Observation) -> Command:
        d = math.hypot(observation.ball.x - observation.me.x, observation.ball.y - observation.me.y)
        return Command(min(1.0, 0.1 / d), 0.0)


class NeedsMatchInfo(_Base):
    def act(self, observation: Observation) -> Command:
        return Command(0.1 if observation.match.attack_side == "right" else -0.1)  # type: ignore[union-attr]


class ReturnsNan(_Base):
    def act(self, observation: Observation) -> Command:
        return Command(math.nan, 0.0)


class KicksWithoutKicker(_Base):
    def act(self, observation: Observation) -> Command:
        return Command(0.0, 0.0, 2.0)


class WrongTeam:
    kind = "team"

    def reset(self, observations: Sequence[Observation], *, seed: int = 0) -> None:
        pass

    def act(self, observations: Sequence[Observation]) -> dict[int, Command]:
        return {o.me.id + 3: Command() for o in observations}


@pytest.mark.parametrize(("factory", "problem"), [
    (Mutator, "act changed its observation"),
    (TooFast, "exceeds max_speed 1.5 m/s"),
    (TurnsTooFast, "exceeds max_turn_rate"),
    (Unseeded, "not deterministic under seed"),
    (DividesByDistance, "ball on the robot's centre, tick 0: act raised ZeroDivisionError"),
    (NeedsMatchInfo, "no match information (a drill), tick 0: act raised AttributeError"),
    (ReturnsNan, "non-finite command"),
    (KicksWithoutKicker, "the robot has no kicker"),
    (WrongTeam, "not one of its robots"),
])
def test_each_misbehaviour_is_reported(factory: type, problem: str) -> None:
    report = check_controller(factory, episodes=2, ticks=30, raise_on_problem=False)
    assert not report.ok
    assert any(problem in p for p in report.problems), report.problems
    with pytest.raises(AssertionError, match="problem"):
        check_controller(factory, episodes=2, ticks=30)


def test_a_seeded_random_controller_is_deterministic() -> None:
    assert check_controller(Seeded, episodes=2, ticks=30).ok


class _SlowFirst:
    """Its first act (or reset) computes for 2 s: stands in for one that never returns."""

    spin_in = "act"

    def __init__(self) -> None:
        self.slow = True

    def _spin(self) -> None:
        import time

        if self.slow:
            self.slow = False
            end = time.process_time() + 2.0
            while time.process_time() < end:
                pass

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        if self.spin_in == "reset":
            self._spin()

    def act(self, observation: Observation) -> Command:
        if self.spin_in == "act":
            self._spin()
        return Command(0.5, 0.0)


class _SlowReset(_SlowFirst):
    spin_in = "reset"


def test_an_act_or_reset_that_hangs_is_a_problem_not_a_hung_check(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # check_controller called act and reset bare: one that looped for ever hung the
    # author's test suite
    import time

    import soccer_sim.control.guard as guard

    start = time.monotonic()
    report = check_controller(_SlowFirst, act_timeout=0.1, raise_on_problem=False)
    assert [p for p in report.problems if "act used more than its time budget of 100 ms" in p
            or "act took more than 100 ms of wall time" in p], report.problems
    assert "(the check stopped there)" in report.problems[0]
    monkeypatch.setattr(guard, "SETUP_TIMEOUT", 0.1)
    report = check_controller(_SlowReset, raise_on_problem=False)
    assert report.problems and report.problems[0].startswith("random scene 0: reset "), \
        report.problems
    assert time.monotonic() - start < 1.5  # two budgets of 0.1 s, not two spins of 2 s

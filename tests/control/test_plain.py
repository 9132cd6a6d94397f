"""The guard's quick test for the common answer (control/plain.py): it takes exactly
the plain answers, by exact types, and sends everything else to the full checks."""

from __future__ import annotations

import math
from typing import Any

import pytest

from soccer_sim.control.guard import Guard, checked_command
from soccer_sim.control.plain import plain_command, plain_team
from soccer_sim.sim.observation import Command


class MyCommand(Command):
    pass


class MyFloat(float):
    pass


class MyDict(dict):  # type: ignore[type-arg]
    pass


@pytest.mark.parametrize("value", [Command(0.5, -0.2), Command(0.0, 0.0, 3.0),
                                   Command(-1e300, 1e300, 0.0), Command(0.1, 0.2, -0.0)])
def test_plain_commands_are_taken(value: Command) -> None:
    assert plain_command(value)
    assert checked_command(value) is value  # taken as it is


@pytest.mark.parametrize("value", [
    (0.5, 0.0, 0.0),  # a tuple, not a Command
    MyCommand(0.5, 0.0, 0.0),  # a subclass: its own methods could answer anything
    Command(0.5, 0.0, 0.0, vy=0.1),  # five numbers: the full checks
    tuple.__new__(Command, (1, 0.0, 0.0)),  # an int
    tuple.__new__(Command, (MyFloat(1.0), 0.0, 0.0)),  # a float subclass
    tuple.__new__(Command, (True, 0.0, 0.0)),
    Command(math.nan, 0.0, 0.0), Command(0.0, math.inf, 0.0), Command(0.0, 0.0, -math.inf),
    Command(0.0, 0.0, -0.5),  # a negative kick
    tuple.__new__(Command, (0.0, 0.0)),
    None, "x", 0.5,
])
def test_anything_else_takes_the_full_checks(value: Any) -> None:
    assert not plain_command(value)


def test_a_plain_team_answer_is_a_plain_dict_of_its_own_robots() -> None:
    ids = (3, 4, 5)
    assert plain_team({3: Command(0.1, 0.0), 5: Command(0.2, 0.1, 1.0)}, ids)
    assert plain_team({}, ids)
    for answer in [MyDict({3: Command(0.1, 0.0)}),  # a dict subclass
                   {6: Command(0.1, 0.0)},  # not one of its robots
                   {True: Command(0.1, 0.0)},  # a bool key (== 1, but not an int)
                   {3.0: Command(0.1, 0.0)},
                   {3: Command(math.nan, 0.0)},
                   {3: (0.1, 0.0, 0.0)},
                   [(3, Command(0.1, 0.0))]]:
        assert not plain_team(answer, ids), answer


def test_the_guard_takes_a_plain_team_answer_as_a_copy_and_checks_the_rest() -> None:
    guard = Guard()
    plain = {0: Command(0.1, 0.0), 1: Command(0.2, 0.0)}
    commands, failure = guard.ask_team(lambda obs: plain, (), [0, 1])
    assert failure is None and commands == plain and commands is not plain
    commands, failure = guard.ask_team(lambda obs: {0: (0.1, 0.0, 0.0)}, (), [0, 1])
    assert commands is None and failure is not None and "not a Command" in failure.exception

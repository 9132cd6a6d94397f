"""Parameters are checked against the factory's signature before it is called."""

from __future__ import annotations

import math
from typing import Annotated, Literal

import pytest

from soccer_sim.control import Param, ParamError, check_params, parameters_of
from soccer_sim.controllers.avoidance import PursuitAvoid
from soccer_sim.controllers.pure_pursuit import PurePursuit


class Typed:
    def __init__(self, gain: Annotated[float, Param("1/s", "a gain", ge=0.0, le=10.0)] = 1.0,
                 count: int = 2, mode: Literal["a", "b"] = "a", speed: float | None = None,
                 flag: bool = False, label: str = "x") -> None:
        pass

    def reset(self, observation: object, *, seed: int = 0) -> None: ...
    def act(self, observation: object) -> object: ...


class NeedsOne:
    def __init__(self, size: float) -> None:
        pass


class TakesAnything:
    def __init__(self, **options: object) -> None:
        pass


def test_good_values_pass_and_ints_become_floats() -> None:
    out = check_params(Typed, {"gain": 3, "count": 4, "mode": "b", "speed": None,
                               "flag": True, "label": "y"})
    assert out == {"gain": 3.0, "count": 4, "mode": "b", "speed": None, "flag": True,
                   "label": "y"}
    assert type(out["gain"]) is float
    assert check_params(Typed, {"speed": 2})["speed"] == 2.0
    assert check_params(TakesAnything, {"whatever": [1, 2]}) == {"whatever": [1, 2]}


@pytest.mark.parametrize(("params", "message"), [
    ({"gian": 1}, "unknown parameter 'gian' (accepted: gain, count, mode, speed, flag, label)"),
    ({"gain": True}, "expected a number"),
    ({"gain": "fast"}, "expected a number"),
    ({"gain": math.nan}, "expected a finite number"),
    ({"gain": math.inf}, "expected a finite number"),
    ({"gain": -1}, "gain=-1 is out of range (>= 0, <= 10)"),
    ({"gain": 11}, "out of range"),
    ({"count": 2.5}, "expected an integer"),
    ({"count": False}, "expected an integer"),
    ({"mode": "c"}, "expected one of 'a', 'b'"),
    ({"speed": "x"}, "expected float | None"),
    ({"flag": 1}, "expected true or false"),
    ({"label": 3}, "expected text"),
])
def test_bad_values_name_the_parameter(params: dict[str, object], message: str) -> None:
    with pytest.raises(ParamError) as info:
        check_params(Typed, params)
    assert message in str(info.value)
    assert info.value.param == next(iter(params))


def test_a_missing_required_parameter_is_named() -> None:
    with pytest.raises(ParamError, match="missing required parameter 'size'"):
        check_params(NeedsOne, {})


def test_error_messages_never_render_a_huge_value() -> None:
    with pytest.raises(ParamError) as info:
        check_params(Typed, {"gain": "x" * 100_000})
    assert len(str(info.value)) < 300


def test_bundled_laws_declare_units_and_bounds() -> None:
    infos = {p.name: p for p in parameters_of(PurePursuit)[0]}
    assert infos["gain"].meta.unit == "1/s" and infos["speed"].meta.unit == "m/s"
    assert infos["gain"].describe().startswith("gain: float = 30 [1/s] (>= 0")
    # the bounds keep a hostile file from asking for an 11 PiB grid
    with pytest.raises(ParamError, match="cell_size=1e-06 is out of range"):
        check_params(PursuitAvoid, {"cell_size": 1e-6})
    with pytest.raises(ParamError, match="angle_step=1e-12 is out of range"):
        check_params(PursuitAvoid, {"angle_step": 1e-12})

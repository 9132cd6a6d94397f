"""A drill run's metrics: the per-tick trace, one run's result and a controller's
runs summed up (:func:`summarize`) for a side-by-side table."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from .spec import Vec2


@dataclass
class Trace:
    """Per-tick samples of one run (tick starts, plus the capture instant)."""

    time: list[float] = field(default_factory=list)  # s
    robot: list[tuple[float, float, float]] = field(default_factory=list)  # x, y, θ
    target: list[tuple[float, float]] = field(default_factory=list)  # m
    omega: list[float] = field(default_factory=list)  # rad/s, driven over the next tick
    mode: list[str] = field(default_factory=list)  # controller mode for the next tick
    los: list[float] = field(default_factory=list)  # rad, λ at the sample


@dataclass(frozen=True)
class DrillResult:
    """Metrics of one run (see :meth:`metrics`) and its trace."""

    drill: str
    controller: str
    seed: int
    success: bool
    intercept_time: float | None  # s
    intercept_point: Vec2 | None  # m, the target's position at capture
    path_length: float  # m, robot path until capture or the time limit
    min_distance: float  # m, smallest robot–target centre distance
    peak_omega: float  # rad/s, largest |ω| driven
    omega_sq_integral: float  # rad²/s, ∫ω² dt
    heading_regulation_end: float | None  # s, end of the arc phase if there was one
    avoidance_time: float  # s, time spent in avoidance mode
    saturated_time: float  # s, time with ω clamped (controller's clamp or world's limits)
    duration: float  # s, simulated time
    trace: Trace
    obstacles: tuple[tuple[float, float, float], ...]  # (x, y, r) of the field's obstacles
    controller_error: str | None = None  # the controller failed: what and where (run failed)

    def metrics(self) -> dict[str, Any]:
        """The JSON-ready metrics (no trace)."""
        return {
            "drill": self.drill, "controller": self.controller, "seed": self.seed,
            "success": self.success, "intercept_time": self.intercept_time,
            "intercept_point": list(self.intercept_point) if self.intercept_point else None,
            "path_length": self.path_length, "min_distance": self.min_distance,
            "peak_omega": self.peak_omega, "omega_sq_integral": self.omega_sq_integral,
            "heading_regulation_end": self.heading_regulation_end,
            "avoidance_time": self.avoidance_time, "saturated_time": self.saturated_time,
            "duration": self.duration, "controller_error": self.controller_error,
        }


@dataclass(frozen=True)
class Comparison:
    """One controller's runs of a drill, summed up for a side-by-side table."""

    controller: str  # its label
    seeds: tuple[int, ...]
    successes: int  # runs that intercepted
    mean_time: float | None  # s, over the runs that intercepted
    worst_time: float | None  # s, the slowest interception
    path_length: float  # m, mean over the runs
    peak_omega: float  # rad/s, the largest |ω| of any run
    omega_sq_integral: float  # rad²/s, mean ∫ω² dt
    saturated_time: float  # s, mean time with ω clamped
    failures: int  # runs the controller failed in (an exception or a bad command)
    results: tuple[DrillResult, ...]

    @property
    def runs(self) -> int:
        """How many runs."""
        return len(self.seeds)

    def row(self) -> dict[str, Any]:
        """The JSON-ready row (what ``soccer-sim drill --controller a,b --json`` prints)."""
        first = self.results[0]
        return {
            "drill": first.drill, "controller": self.controller, "runs": self.runs,
            "seeds": list(self.seeds), "successes": self.successes,
            "success_rate": self.successes / self.runs, "mean_intercept_time": self.mean_time,
            "worst_intercept_time": self.worst_time, "path_length": self.path_length,
            "peak_omega": self.peak_omega, "omega_sq_integral": self.omega_sq_integral,
            "saturated_time": self.saturated_time, "failures": self.failures,
            "intercept_times": [r.intercept_time for r in self.results],
        }


def summarize(results: Sequence[DrillResult]) -> Comparison:
    """The :class:`Comparison` of one controller's runs (at least one)."""
    if not results:
        raise ValueError("no runs to summarize")
    n = len(results)
    times = [r.intercept_time for r in results if r.success and r.intercept_time is not None]
    return Comparison(
        controller=results[0].controller, seeds=tuple(r.seed for r in results),
        successes=len(times), mean_time=sum(times) / len(times) if times else None,
        worst_time=max(times) if times else None,
        path_length=sum(r.path_length for r in results) / n,
        peak_omega=max(r.peak_omega for r in results),
        omega_sq_integral=sum(r.omega_sq_integral for r in results) / n,
        saturated_time=sum(r.saturated_time for r in results) / n,
        failures=sum(r.controller_error is not None for r in results),
        results=tuple(results))

"""Augmented proportional navigation: PN plus the target's acceleration.

    ω = N·λ' + (N/2)·a_⊥ / v_r

a_⊥ is the component of the target's acceleration normal to the line of
sight, n = (−sin λ, cos λ). For a ball it is the rolling-friction deceleration
μ·g against its velocity, known from the field; for a scripted target it is
estimated from the change of its velocity between ticks (a circling target's
centripetal acceleration). Against a target that does not accelerate it is
plain PN. Below 1 cm/s of forward speed the term is left out (a / v_r would
explode at a standstill).
"""

from __future__ import annotations

import math
from typing import ClassVar

from mypy_extensions import mypyc_attr

from soccer_sim.sim.observation import Observation

from .proportional_navigation import ProportionalNavigation
from .pursuit_law import Target


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class AugmentedPN(ProportionalNavigation):
    """ω = N·λ' + (N/2)·a_⊥/v_r (parameters as proportional navigation's)."""

    name: ClassVar[str] = "augmented_pn"

    def extra_rate(self, observation: Observation, target: Target, los_angle: float,
                   speed: float, ball: bool) -> float:
        """(N/2)·a_⊥/v_r: the target's acceleration normal to the LOS, over the speed."""
        if speed < 0.01:
            return 0.0
        ax, ay = self.target_accel(observation, target, ball)
        normal = -ax * math.sin(los_angle) + ay * math.cos(los_angle)
        return 0.5 * self.n * normal / speed


__all__ = ["AugmentedPN"]

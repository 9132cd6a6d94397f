"""Your own robot controller in a match, from Python.

A ball chaser in a dozen lines, one instance per robot, played against the
default AI; then the conformance check that a test of yours would run.

    python examples/chaser_match.py [--duration S] [--seed N]
"""

from __future__ import annotations

import argparse
import math
from typing import Annotated

from soccer_sim import Command, Observation
from soccer_sim.control import REGISTRY, Param
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.sim.geometry import line_of_sight, wrap_angle
from soccer_sim.testing import check_controller


class Chaser:
    """Drive at the ball, turning along the line of sight."""

    def __init__(self, gain: Annotated[float, Param("1/s", "heading feedback", ge=0)] = 6.0):
        self.gain = gain

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        pass

    def act(self, observation: Observation) -> Command:
        me, ball = observation.me, observation.ball
        los = line_of_sight(me.position, (me.vx, me.vy), ball.position, ball.velocity)
        omega = los.rate + self.gain * wrap_angle(los.angle - me.theta)
        limit = observation.robot_spec.max_turn_rate
        speed = observation.robot_spec.max_speed * max(0.0, math.cos(los.angle - me.theta))
        return Command(speed, max(-limit, min(limit, omega)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=30.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    print(check_controller(Chaser))  # raises AssertionError if it breaks the protocol
    REGISTRY["chaser"] = Chaser  # now "chaser[gain=8]" works wherever a name is taken
    result = Match(MatchSpec(blue="chaser[gain=8]", yellow="default_ai",
                             duration=args.duration, seed=args.seed)).run()
    print(result.summary())


if __name__ == "__main__":
    main()

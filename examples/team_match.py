"""A team controller: one object commands all of a team's robots each tick.

The robot nearest the ball chases it; the others hold a line between the
ball and their own goal. Played against the default AI.

    python examples/team_match.py [--duration S] [--seed N]
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping, Sequence

from soccer_sim import Command, Observation
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.sim.geometry import line_of_sight, wrap_angle


def drive_to(obs: Observation, x: float, y: float, vx: float = 0.0, vy: float = 0.0,
             gain: float = 6.0) -> Command:
    """Pursue a (moving) point, slowing down as it gets close."""
    me = obs.me
    los = line_of_sight(me.position, (me.vx, me.vy), (x, y), (vx, vy))
    limit = obs.robot_spec.max_turn_rate
    omega = max(-limit, min(limit, los.rate + gain * wrap_angle(los.angle - me.theta)))
    speed = min(obs.robot_spec.max_speed, 3.0 * los.distance)
    return Command(speed * max(0.0, math.cos(los.angle - me.theta)), omega)


class ChaseAndCover:
    """Nearest robot to the ball chases it; the others cover their goal."""

    kind = "team"  # what makes it a team controller

    def reset(self, observations: Sequence[Observation], *, seed: int = 0) -> None:
        info = observations[0].match
        assert info is not None, "a team controller plays matches"
        x0, _, x1, _ = observations[0].field.bounds
        self.own_goal_x = x0 if info.defend_side == "left" else x1

    def act(self, observations: Sequence[Observation]) -> Mapping[int, Command]:
        ball = observations[0].ball
        chaser = min(observations, key=lambda o: math.hypot(o.me.x - ball.x, o.me.y - ball.y))
        commands = {chaser.me.id: drive_to(chaser, ball.x, ball.y, ball.vx, ball.vy)}
        others = [o for o in observations if o is not chaser]
        for k, obs in enumerate(others):
            share = (k + 1) / (len(others) + 1)  # spread along the ball–goal line
            x = self.own_goal_x + share * 0.5 * (ball.x - self.own_goal_x)
            y = share * ball.y
            commands[obs.me.id] = drive_to(obs, x, y)
        return commands


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=30.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    match = Match(MatchSpec(duration=args.duration, seed=args.seed),
                  controllers={"blue": ChaseAndCover()})
    print(match.run().summary())


if __name__ == "__main__":
    main()

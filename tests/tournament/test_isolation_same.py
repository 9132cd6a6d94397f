"""An isolated controller plays bit for bit as the same controller in-process: team and
robot controllers, omni robots' 5-number commands (vy, dribble), a lateral command to a
unicycle refused the same way, imperfect sensing (each robot its own view), robots
driven from outside for some ticks, and the default AI on vss and ssl."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from soccer_sim.match import Match, MatchSpec
from soccer_sim.sim.observation import Command
from soccer_sim.sim.sensing import SensingSpec
from soccer_sim.tournament.isolation import ProcessController

BOTS = '''
import math

from soccer_sim import Command


class OmniBot:
    """A robot controller that drives sideways and dribbles (5 numbers), and says plain
    3-number commands now and then."""

    def reset(self, observation, *, seed=0):
        self.k = seed

    def act(self, observation):
        self.k += 1
        me, ball = observation.me, observation.ball
        heading = math.atan2(ball.y - me.y, ball.x - me.x) - me.theta
        if self.k % 7 == 0:
            return Command(0.4, math.sin(heading))
        return Command(0.5, 2.0 * math.sin(heading), 0.0, vy=0.3 * math.cos(self.k / 9),
                       dribble=self.k % 3 == 0)


class OmniTeam:
    """A team controller answering for some of its robots only, with 5-number commands
    for the others (a robot not named keeps its last command)."""

    kind = "team"

    def reset(self, observations, *, seed=0):
        self.k = seed

    def act(self, observations):
        self.k += 1
        out = {}
        for n, obs in enumerate(observations):
            if (self.k + n) % 4 == 0:
                continue
            dx = observations[0].ball.x - obs.me.x
            out[obs.me.id] = Command(0.3 + 0.1 * n, math.tanh(dx), 0.0,
                                     vy=-0.2 * math.sin(self.k / 5 + n), dribble=0.5)
        return out


class Sideways:
    """Asks a unicycle for a lateral velocity at the tenth tick."""

    def reset(self, observation, *, seed=0):
        self.k = 0

    def act(self, observation):
        self.k += 1
        return Command(0.3, 0.1, 0.0, vy=0.2 if self.k >= 10 else 0.0)
'''


@pytest.fixture
def bots(tmp_path: Path) -> Path:
    path = tmp_path / "omni_bots.py"
    path.write_text(BOTS)
    return path


def _play(spec: MatchSpec, isolated: bool, given: dict[int, dict[int, Command]] | None = None
          ) -> tuple[str, dict[str, int], list[tuple[str, str | None, str]]]:
    proxies: dict[int | str, Any] = {}
    if isolated:
        for team in ("blue", "yellow"):
            proxies[team] = ProcessController(spec.controller(team), mode="auto", budget=1.0,
                                              wait=False)
        for proxy in proxies.values():
            proxy.wait_ready()
    try:
        match = Match(spec, controllers=proxies or None)
        tick = 0
        while not match.finished:
            match.step((given or {}).get(tick))
            tick += 1
        result = match.result()
    finally:
        for proxy in proxies.values():
            proxy.close()
    events = [(e.kind, e.team, e.detail or "") for e in result.events]
    return result.final_hash, dict(result.score), events


def test_omni_commands_play_the_same_isolated(bots: Path) -> None:
    spec = MatchSpec(field="ssl", team_size=3, duration=1.5, seed=3,
                     blue=f"{bots}:OmniBot", yellow=f"{bots}:OmniTeam")
    in_process = _play(spec, isolated=False)
    assert not [e for e in in_process[2] if e[0] == "controller_error"]
    assert _play(spec, isolated=True) == in_process


def test_a_lateral_command_to_a_unicycle_fails_the_same_isolated(bots: Path) -> None:
    spec = MatchSpec(field="vss", team_size=1, duration=0.5, seed=1,
                     blue=f"{bots}:Sideways", yellow="idle")
    in_process = _play(spec, isolated=False)
    errors = [e for e in in_process[2] if e[0] == "controller_error"]
    assert len(errors) == 1 and "unicycle" in errors[0][2]
    assert _play(spec, isolated=True) == in_process


def test_imperfect_sensing_plays_the_same_isolated(bots: Path) -> None:
    # each robot sees its own noisy, late world: one block of states per robot
    sensing = SensingSpec(position_noise=0.01, heading_noise=0.02, velocity_noise=0.05,
                          latency_ticks=2, drop_probability=0.1)
    spec = MatchSpec(field="ssl", team_size=2, duration=1.0, seed=5, sensing=sensing,
                     blue=f"{bots}:OmniBot", yellow="default_ai")
    assert _play(spec, isolated=True) == _play(spec, isolated=False)


def test_robots_driven_from_outside_play_the_same_isolated(bots: Path) -> None:
    # robot 1 (blue) is driven by the caller for a while: its controller is not asked,
    # the others' answers go to the right robots
    given = {tick: {1: Command(0.2, 0.5)} for tick in range(10, 40)}
    spec = MatchSpec(field="ssl", team_size=3, duration=1.0, seed=2,
                     blue=f"{bots}:OmniBot", yellow=f"{bots}:OmniTeam")
    assert _play(spec, isolated=True, given=given) == _play(spec, isolated=False, given=given)


@pytest.mark.parametrize("field", ["vss", "ssl"])
def test_the_default_ai_plays_the_same_isolated(field: str) -> None:
    spec = MatchSpec(field=field, team_size=3, duration=3.0, seed=11,
                     blue="default_ai", yellow="default_ai[gain=6]")
    in_process = _play(spec, isolated=False)
    assert _play(spec, isolated=True) == in_process


def test_the_match_trusts_the_proxy_by_its_type_only() -> None:
    # control/remote.py: the proxy's class is registered, a subclass (or a controller
    # saying bounds_itself) is not
    from soccer_sim.control.remote import is_remote

    class Imitation(ProcessController):
        pass

    proxy = ProcessController.__new__(ProcessController)
    assert is_remote(proxy)
    assert not is_remote(Imitation.__new__(Imitation))

"""An isolated team's process builds its controller while the game builds the match;
an ``__init__`` that fails or never returns there still forfeits the game as an
``__init__`` failure of that team, with the controller's file:line."""

from __future__ import annotations

from pathlib import Path

import pytest

from soccer_sim.tournament import games, load_tournament
from soccer_sim.tournament.play import play_game

BOTS = """
class InitRaises:
    def __init__(self):
        raise RuntimeError("boom in init")

    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        return (0.0, 0.0)


class InitLoops:
    def __init__(self):
        while True:
            pass

    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        return (0.0, 0.0)
"""

SPEC = """
entrants: {{good: pure_pursuit, bad: {bots}:{bot}}}
setup_timeout: 0.5
events:
  matches:
    - {{field: vss, team_size: 2, duration: 1, pairs: 1}}
"""


@pytest.mark.parametrize(("bot", "reason", "where"), [
    ("InitRaises", "reset failed: __init__ failed: RuntimeError: boom in init (",
     "bots.py:4 in __init__)"),
    # which budget stops it first depends on how soon its process runs: the CPU budget
    # in the child (0.5 s of CPU), or the game's wall-time kill (at 1 s)
    ("InitLoops", ("reset failed: __init__ failed: BudgetExceeded: __init__ took more than ",
                   "reset failed: __init__ failed: BudgetExceeded: __init__ used more than "
                   "its time budget of 500 ms of CPU time ("), ""),
])
def test_an_isolated_init_that_fails_forfeits_its_team(tmp_path: Path, bot: str,
                                                       reason: str | tuple[str, ...],
                                                       where: str) -> None:
    bots = tmp_path / "bots.py"
    bots.write_text(BOTS)
    path = tmp_path / "t.yaml"
    path.write_text(SPEC.format(bots=bots, bot=bot))
    tournament = load_tournament(path)
    played = [play_game(tournament, game) for game in games(tournament)]
    assert len(played) == 2  # both legs: the bad entrant as blue, then as yellow
    for record in played:
        team = "blue" if record["blue"] == "bad" else "yellow"
        assert record["forfeit"]["team"] == team
        assert record["forfeit"]["entrant"] == "bad"
        assert record["forfeit"]["reason"].startswith(reason), record["forfeit"]
        assert record["forfeit"]["reason"].endswith(where), record["forfeit"]
        assert record["time"] == 0.0

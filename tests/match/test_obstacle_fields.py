"""A field with obstacles is refused for matches: the referee places the ball and robots
without regard to them (a kickoff put the ball inside an obstacle on the centre spot and
the physics shot it out), so the match, the tournament and the environment all say so."""

from __future__ import annotations

from pathlib import Path

import pytest

from soccer_sim.cli import main
from soccer_sim.errors import ConfigError
from soccer_sim.match.game import Match, MatchSpec

FIELDS = Path(__file__).resolve().parents[2] / "fields"
REASON = "has obstacles, which the referee does not place the ball and robots around"


@pytest.fixture
def obstacle_field(tmp_path: Path) -> Path:
    text = (FIELDS / "vss.yaml").read_text()
    path = tmp_path / "vss_post.yaml"
    path.write_text(text.replace("length: 1.50\n",
                                 "length: 1.50\nobstacles: [{center: [0, 0], radius: 0.1}]\n"))
    return path


def test_a_match_on_a_field_with_obstacles_is_refused(obstacle_field: Path) -> None:
    with pytest.raises(ConfigError, match=REASON) as info:
        Match(MatchSpec(field=str(obstacle_field), duration=1.0))
    assert info.value.key_path == "field"


def test_the_match_command_says_so_in_one_line(obstacle_field: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["match", "--headless", "--field", str(obstacle_field)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("soccer-sim match: error: field: field 'vss' " + REASON), err
    assert len(err.strip().splitlines()) == 1


def test_a_tournament_match_event_on_it_is_a_located_error(
        obstacle_field: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    spec = tmp_path / "cup.yaml"
    spec.write_text("entrants: {a: pure_pursuit, b: idle}\nevents:\n  matches:\n"
                    f"    - {{field: {obstacle_field}, team_size: 1, duration: 2, pairs: 1}}\n")
    assert main(["tournament", str(spec), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{spec}:4:15: events.matches[0].field: field "), err
    assert REASON in err and not (tmp_path / "o").exists()


def test_the_match_environment_refuses_it(obstacle_field: Path) -> None:
    pytest.importorskip("gymnasium")
    from soccer_sim.envs import MatchEnv

    with pytest.raises(ConfigError, match=REASON):
        MatchEnv(field=str(obstacle_field))

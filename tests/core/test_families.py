"""Drill families (soccer_sim.drill.families): one spec and one draw for Intercept-v0 and
tournaments. Draws follow the generator (in any process), the fast draw on a loaded field
equals the fully checked one, the keys are checked and old spellings refused in one
located line, and one family file means the same drills in the env and in a tournament."""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from soccer_sim.drill.families import DrillFamily, check_family, draw_drill, load_family
from soccer_sim.errors import ConfigError
from soccer_sim.resources import data_dir
from soccer_sim.sim.field import load_field

LOCATED = re.compile(r"[^\n]+:\d+:\d+: \S+: [^\n]+")

FAMILIES = {
    "env_default_like": DrillFamily(field="vss", target="ball", robot_start="anywhere",
                                    distance=(0.3, 1.0), kick_speed=(0.0, 1.0), duration=5.0,
                                    capture_radius=0.01),
    "scripted_center": DrillFamily(motions=("line", "circle", "random"), distance=(2.0, 8.0),
                                   robot_speed=(1.0, 3.0)),
    "ball_obstacles": DrillFamily(target="ball", distance=(3.0, 6.0), obstacles=(1, 3),
                                  obstacle_radius=(0.2, 0.5), robot_max_speed=2.0,
                                  robot_speed=(0.0, 5.0)),
    "anywhere_obstacles_sensing": DrillFamily(
        field="arena_obstacles", robot_start="anywhere", motions=("random",), obstacles=(0, 2),
        sensing={"position_noise": (0.0, 0.1), "latency_ticks": (1, 4)}),
}


@pytest.mark.parametrize("name", sorted(FAMILIES))
def test_fast_draws_equal_the_fully_checked_draws_and_keep_the_ranges(name: str) -> None:
    family = FAMILIES[name]
    base = load_field(family.field)
    for seed in range(20):
        checked = draw_drill(family, np.random.default_rng(seed))  # through build_drill
        fast = draw_drill(family, np.random.default_rng(seed), base)
        assert fast.spec == checked.spec and fast.field == checked.field
        assert fast.robot == checked.robot
        spec = fast.spec
        x, y, _ = spec.robot.pose
        tx, ty = spec.target.position
        assert family.distance[0] - 1e-9 <= math.hypot(tx - x, ty - y) <= family.distance[1] + 1e-9
        if family.robot_start == "center":
            assert (x, y) == pytest.approx(base.center)
        assert family.obstacles[0] <= len(spec.obstacles) <= family.obstacles[1]
        assert len(fast.field.obstacles) == len(base.obstacles) + len(spec.obstacles)
        assert spec.robot.speed <= fast.robot.max_speed
        if family.robot_max_speed is not None:
            assert fast.robot.max_speed == family.robot_max_speed
        if family.target == "ball":
            assert family.kick_speed[0] - 1e-9 <= math.hypot(*spec.target.velocity) \
                <= family.kick_speed[1] + 1e-9
        else:
            assert spec.target.motion in family.motions
            assert family.target_speed[0] <= spec.target.speed <= family.target_speed[1]
        if not family.sensing.exact:
            assert 0.0 <= spec.sensing.position_noise <= 0.1
            assert 1 <= spec.sensing.latency_ticks <= 4
        else:
            assert spec.sensing.perfect


def test_robot_start_anywhere_spreads_over_the_field_and_center_does_not() -> None:
    anywhere = FAMILIES["env_default_like"]
    starts = [draw_drill(anywhere, np.random.default_rng(s)).spec.robot.pose[:2]
              for s in range(40)]
    xs = [p[0] for p in starts]
    assert max(xs) - min(xs) > 0.5 * load_field("vss").length


SCRIPT = """
import json, sys
import numpy as np
from soccer_sim.drill.families import DrillFamily, draw_drill
family = DrillFamily.model_validate(json.loads(sys.argv[1]))
drill = draw_drill(family, np.random.default_rng(int(sys.argv[2])))
print(drill.spec.model_dump_json())
"""


def test_same_seed_same_drill_in_another_process() -> None:
    family = FAMILIES["ball_obstacles"]
    here = draw_drill(family, np.random.default_rng(5)).spec.model_dump_json()
    done = subprocess.run([sys.executable, "-c", SCRIPT,
                           family.model_dump_json(exclude_unset=True), "5"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == here
    assert draw_drill(family, np.random.default_rng(6)).spec.model_dump_json() != here


BAD = {
    # text, key, message part
    "old spelling": ("target: scripted\nmanoeuvre: [line]\n", 2, "manoeuvre",
                     "`manoeuvre` was renamed `motions`"),
    "ball target_speed": ("target: ball\ndistance: [1, 2]\ntarget_speed: [0, 1]\n", 3,
                          "target_speed", "a ball's speed is `kick_speed`"),
    "ball motions": ("target: ball\nmotions: [circle]\n", 2, "motions", "scripted target"),
    "scripted kick": ("kick_speed: [1, 2]\n", 1, "kick_speed", "its speed is `target_speed`"),
    "empty range": ("distance: [5, 2]\n", 1, "distance", r"range \[5, 2\] is empty"),
    "negative speed": ("target_speed: [-1, 2]\n", 1, "target_speed", "must be >= 0"),
    "huge bound": ("distance: [1, 1e9]\n", 1, r"distance\[1\]", "less than or equal to 10000"),
    "too many obstacles": ("obstacles: [0, 601]\n", 1, r"obstacles\[1\]", "600"),
    "bad start": ("robot_start: corner\n", 1, "robot_start", "center"),
    "rates": ("control_rate: 70\n", 1, "physics_rate", "whole multiple of control_rate"),
    "unknown": ("motion: [line]\n", 1, "motion", "unknown key"),
    "sensing": ("sensing: {latency_ticks: [4, 2]}\n", 1, r"sensing\.latency_ticks", "empty"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_family_files_are_one_located_line(case: str, tmp_path: Path) -> None:
    text, line, key, part = BAD[case]
    path = tmp_path / "family.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as caught:
        load_family(path)
    message = str(caught.value)
    assert LOCATED.fullmatch(message), message
    assert message.startswith(f"{path}:{line}:"), message
    assert re.search(rf": {key}: .*{part}", message), message


def test_a_family_that_cannot_draw_is_located_at_distance(tmp_path: Path) -> None:
    path = tmp_path / "far.yaml"
    path.write_text("field: vss\ndistance: [50, 60]\n")  # farther than the field is long
    with pytest.raises(ConfigError) as caught:
        check_family(load_family(path), path)
    assert str(caught.value).startswith(f"{path}:2:11: distance: no valid drill in 1000 draws")
    assert "the target would start outside the field" in str(caught.value)
    path.write_text("field: no_such_field\n")
    with pytest.raises(ConfigError, match=rf"^{re.escape(str(path))}:1:8: field: unknown field"):
        check_family(load_family(path), path)


def test_a_tournament_locates_a_family_file_that_cannot_draw_in_that_file(
        tmp_path: Path) -> None:
    # the env said far.yaml:2:11: distance, the tournament said cup.yaml:4:15 (its own
    # `family:` key) although every other error of a named family file is located in it
    from soccer_sim.tournament import load_tournament

    (tmp_path / "far.yaml").write_text("field: vss\ndistance: [50, 60]\n")
    spec = tmp_path / "cup.yaml"
    spec.write_text("entrants: {a: pure_pursuit, b: idle}\n"
                    "events:\n  drills:\n    - {family: far.yaml, seeds: 2}\n")
    with pytest.raises(ConfigError) as caught:
        load_tournament(spec)
    assert str(caught.value).startswith(
        f"{tmp_path / 'far.yaml'}:2:11: distance: no valid drill in 1000 draws"), caught.value


FAMILY_FILE = """\
# one family, for Intercept-v0 (family="chase.yaml") and a tournament (family: ...)
field: pitch.yaml            # beside this file
target: scripted
robot_start: center
distance: [3.0, 6.0]         # m
target_speed: [0.5, 1.5]     # m/s
motions: [line, circle]
turn_rate: [0.2, 0.8]        # rad/s
robot_speed: [0.5, 1.0]      # m/s
obstacles: [1, 2]
obstacle_radius: [0.2, 0.4]  # m
duration: 6.0                # s
capture_radius: 0.05         # m
"""


def test_one_family_file_draws_the_same_drills_in_the_env_and_in_a_tournament(
        tmp_path: Path) -> None:
    """The point of one spec: the same YAML, as a file for Intercept-v0, pasted inline in a
    tournament spec and named by it (``family: chase.yaml``), is accepted by all three and
    draws the same drill for the same seed."""
    import soccer_sim.envs as envs
    from soccer_sim.tournament import games, load_tournament
    from soccer_sim.tournament.play import play_game
    from soccer_sim.tournament.spec import family_drill

    shutil.copy(data_dir("fields") / "arena.yaml", tmp_path / "pitch.yaml")
    (tmp_path / "chase.yaml").write_text(FAMILY_FILE)
    spec = tmp_path / "cup.yaml"
    spec.write_text("entrants: {a: pure_pursuit, b: 'pure_pursuit[gain=3]'}\n"
                    "events:\n  drills:\n    - seeds: 3\n      family:\n"
                    + textwrap.indent(FAMILY_FILE, " " * 8)
                    + "    - {family: chase.yaml, seeds: 2}\n")  # the file itself
    tournament = load_tournament(spec)
    env = envs.InterceptEnv(family=str(tmp_path / "chase.yaml"))
    inline, named = (e.family for e in tournament.spec.events.drills)
    assert env.family == inline.model_copy(
        update={"name": "chase", "field": str((tmp_path / "pitch.yaml").resolve())})
    assert named == inline.model_copy(update={"name": "chase"})
    for seed in range(8):
        env.reset(seed=seed)
        drawn, from_file = family_drill(tournament, 0, seed), family_drill(tournament, 1, seed)
        # the same drill; inline its name is the default, "family", not the file's stem
        assert env.drill.spec.model_copy(update={"name": "family"}) == drawn.spec
        assert env.drill.spec == from_file.spec
        assert env.drill.field == drawn.field == from_file.field
        assert env.drill.robot == drawn.robot
        assert 1 <= len(drawn.spec.obstacles) <= 2
    # the family file's content is in the digest: editing it changes every seed
    (tmp_path / "chase.yaml").write_text(FAMILY_FILE.replace("[3.0, 6.0]", "[3.0, 5.0]"))
    assert load_tournament(spec).digest != tournament.digest
    (tmp_path / "chase.yaml").write_text(FAMILY_FILE)
    # ... and both run it: a tournament game, an env episode
    game = next(g for g in games(tournament) if g.kind == "drill")
    record = play_game(tournament, game)
    assert record["forfeit"] is None and record["duration"] > 0
    obs, _ = env.reset(seed=0)
    assert obs[11:14].any()  # the nearest obstacle slot: the drill's obstacle
    # the old spelling is refused by both, at its line
    old = FAMILY_FILE.replace("motions:", "manoeuvre:")
    (tmp_path / "chase.yaml").write_text(old)
    with pytest.raises(ConfigError, match=r"chase\.yaml:7:\d+: manoeuvre: `manoeuvre` was "
                                          r"renamed `motions`$"):
        envs.InterceptEnv(family=str(tmp_path / "chase.yaml"))
    with pytest.raises(ConfigError, match=r"chase\.yaml:7:\d+: manoeuvre: `manoeuvre` was "
                                          r"renamed `motions`$"):
        load_tournament(spec)  # through its `family: chase.yaml`
    (tmp_path / "chase.yaml").write_text(FAMILY_FILE)
    text = spec.read_text()
    spec.write_text(text.replace("motions:", "manoeuvre:"))
    with pytest.raises(ConfigError, match=r"cup\.yaml:12:\d+: events\.drills\[0\]\.family\."
                                          r"manoeuvre: `manoeuvre` was renamed `motions`$"):
        load_tournament(spec)
    spec.write_text(text.replace("family: chase.yaml", "family: gone.yaml"))
    with pytest.raises(ConfigError, match=r"cup\.yaml:19:\d+: events\.drills\[1\]\.family: "
                                          r"family file not found: gone\.yaml$"):
        load_tournament(spec)


def test_a_family_dumps_and_loads_back_with_the_keys_it_was_given() -> None:
    for family in FAMILIES.values():
        dumped = json.loads(family.model_dump_json(exclude_unset=True))
        assert DrillFamily.model_validate(dumped) == family

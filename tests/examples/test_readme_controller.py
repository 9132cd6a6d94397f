"""The README's first controller, taken from the README as a user would copy it, plays a
match: its robots go for the ball, and the match ends with a score and no failure."""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[2] / "README.md"


def readme_bot() -> str:
    """The README's ``# my_bot.py`` code block."""
    blocks = re.findall(r"```python\n(# my_bot\.py\n.*?)```", README.read_text(encoding="utf-8"),
                        re.S)
    assert len(blocks) == 1, "the README shows one my_bot.py"
    return blocks[0]


@pytest.fixture
def bot_file(tmp_path: Path) -> Path:
    path = tmp_path / "my_bot.py"
    path.write_text(readme_bot(), encoding="utf-8")
    return path


def test_the_readme_bot_drives_at_the_ball(bot_file: Path) -> None:
    from soccer_sim import World, load_field

    namespace: dict[str, object] = {}
    exec(compile(bot_file.read_text(), str(bot_file), "exec"), namespace)
    bot = namespace["BallChaser"]()  # type: ignore[operator]

    field = load_field("vss")
    world = World(field, physics_dt=1 / 240, control_dt=1 / 60, seed=3)
    me = world.add_robot("blue", (-0.5, 0.3, -2.5))  # facing away from the ball
    world.place_ball((0.2, -0.1))

    def distance() -> float:
        robot, ball = world.state().robots[me], world.ball_state()
        return math.hypot(ball.x - robot[0], ball.y - robot[1])

    start = distance()
    bot.reset(world.observe(me))  # type: ignore[attr-defined]
    for _ in range(90):  # 1.5 s: turn around, then drive
        world.step({me: bot.act(world.observe(me))})  # type: ignore[attr-defined]
    assert distance() < 0.5 * start


def test_the_readme_bot_plays_a_match_from_the_command_line(bot_file: Path) -> None:
    done = subprocess.run([sys.executable, "-m", "soccer_sim", "match", "--headless", "--json",
                           "--duration", "6", "--seed", "0", "--blue", "my_bot.py:BallChaser"],
                          cwd=bot_file.parent, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert '"score"' in done.stdout and "Traceback" not in done.stderr
    assert "crash" not in done.stdout.lower()

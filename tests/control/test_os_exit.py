"""``os._exit`` called by a controller in-process is its failure, as a ``SystemExit`` it
raised would be: the match, the drill, the env and ``check_controller`` go on and say
so; forked children and threads other than the controller's still exit for real.

The command-line cases run in a process of their own: were the trap missing, the
``os._exit`` would end the test run."""

from __future__ import annotations

import contextlib
import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from soccer_sim.control.guard import Guard
from soccer_sim.errors import ControllerExit

BOTS = '''
import os
import threading

from soccer_sim import Command


class ExitAct:
    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        os._exit(3)


class ExitReset:
    def reset(self, observation, *, seed=0):
        os._exit(4)

    def act(self, observation):
        return Command(0.1, 0.0)


class ExitInit:
    def __init__(self):
        os._exit(5)

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        return Command(0.1, 0.0)


class ExitTeamLater:
    """A team controller that plays ten ticks, then calls os._exit(6)."""

    kind = "team"

    def reset(self, observations, *, seed=0):
        self.k = 0

    def act(self, observations):
        self.k += 1
        if self.k > 10:
            os._exit(6)
        return {o.me.id: Command(0.2, 0.0) for o in observations}


class ExitInThread:
    """os._exit from a thread of its own: not the controller's call, so it is real."""

    def reset(self, observation, *, seed=0):
        pass

    def act(self, observation):
        thread = threading.Thread(target=os._exit, args=(7,))
        thread.start()
        thread.join()
        return Command(0.1, 0.0)
'''



def _at(call: str) -> str:
    """``bots.py:N in FUNCTION`` of the line of BOTS that is ``call``."""
    lines = BOTS.splitlines()
    number = next(n for n, line in enumerate(lines, 1) if line.strip() == call)
    function = next(line.split("def ")[1].split("(")[0]
                    for line in reversed(lines[:number]) if "def " in line)
    return f"bots.py:{number} in {function}"


ACT, RESET, INIT, TEAM = (_at(f"os._exit({n})") for n in (3, 4, 5, 6))

ENV = {**os.environ, "SOCCER_SIM_PURE_PYTHON": "1", "SDL_VIDEODRIVER": "dummy"}


@pytest.fixture
def bots(tmp_path: Path) -> Path:
    (tmp_path / "bots.py").write_text(BOTS)
    return tmp_path


def _cli(where: Path, *argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "soccer_sim", *argv], cwd=where,
                          capture_output=True, text=True, timeout=120, env=ENV)


def _errors(out: str) -> list[str]:
    return [e["detail"] for e in json.loads(out)["events"] if e["kind"] == "controller_error"]


def test_a_match_benches_it_plays_on_and_says_so_in_one_line_with_the_recording(
        bots: Path) -> None:
    record = bots / "m.npz"
    proc = _cli(bots, "match", "--headless", "--json", "--duration", "1", "--blue",
                "bots.py:ExitAct", "--record", str(record))
    assert proc.returncode == 0, proc
    out = json.loads(proc.stdout)
    assert out["finished"] and out["duration"] == pytest.approx(1.0)
    assert _errors(proc.stdout) == ["ControllerExit: the controller called os._exit(3) "
                                    f"({ACT})"] * 3
    lines = proc.stderr.strip().splitlines()
    assert lines == [f"soccer-sim match: blue's controller 'bots.py:ExitAct' called "
                     f"os._exit(3) ({ACT}) in its act at 0.00 s: the process was "
                     f"kept, its robots were benched and the match played on; the recording "
                     f"was saved to {record}"], lines
    verify = _cli(bots, "replay", str(record), "--verify")
    assert verify.returncode == 0 and "verify: OK" in verify.stdout, verify


def test_a_team_controller_later_in_the_match_and_a_reset_without_a_recording(
        bots: Path) -> None:
    proc = _cli(bots, "match", "--headless", "--json", "--duration", "1", "--team-size",
                "2", "--yellow", "bots.py:ExitTeamLater")
    assert proc.returncode == 0, proc
    assert json.loads(proc.stdout)["finished"]
    assert _errors(proc.stdout) == ["ControllerExit: the controller called os._exit(6) "
                                    f"({TEAM})"] * 2
    [line] = proc.stderr.strip().splitlines()
    assert line.startswith("soccer-sim match: yellow's controller 'bots.py:ExitTeamLater' "
                           f"called os._exit(6) ({TEAM}) in its act at 0.17 s")
    assert line.endswith("; nothing was recorded (no --record)")
    proc = _cli(bots, "match", "--headless", "--json", "--duration", "0.5", "--blue",
                "bots.py:ExitReset")
    assert proc.returncode == 0, proc
    assert _errors(proc.stdout) == ["reset failed: ControllerExit: the controller called "
                                    f"os._exit(4) ({RESET})"] * 3
    assert f"called os._exit(4) ({RESET}) in its reset at 0.00 s" in proc.stderr


@pytest.mark.parametrize("command", ["match", "drill"])
def test_in_init_it_is_one_line_and_exit_2_before_anything_runs(bots: Path,
                                                                command: str) -> None:
    argv = (["match", "--headless", "--blue", "bots.py:ExitInit"] if command == "match"
            else ["drill", "paper_line", "--controller", "bots.py:ExitInit"])
    proc = _cli(bots, *argv)
    assert proc.returncode == 2, proc
    assert proc.stdout == ""
    assert proc.stderr.strip().splitlines() == [
        f"soccer-sim {command}: error: {'blue' if command == 'match' else 'controller'}: "
        "controller 'bots.py:ExitInit': __init__ failed: ControllerExit: the controller "
        f"called os._exit(5) ({INIT})"]


def test_a_drill_fails_its_run_with_the_failure(bots: Path) -> None:
    proc = _cli(bots, "drill", "paper_line", "--controller", "bots.py:ExitAct")
    assert proc.returncode == 1, proc
    assert "the controller failed at t = 0.0000 s" in proc.stdout
    assert proc.stderr.strip().splitlines() == [
        "soccer-sim drill: controller_error: bots.py:ExitAct (seed 0): ControllerExit: the "
        f"controller called os._exit(3) ({ACT})"]


def test_a_thread_of_the_controllers_own_still_exits_for_real(bots: Path) -> None:
    proc = _cli(bots, "match", "--headless", "--json", "--duration", "0.5", "--blue",
                "bots.py:ExitInThread")
    assert proc.returncode == 7 and proc.stdout == "", proc


def test_the_env_and_check_controller_report_it(bots: Path) -> None:
    code = """
import numpy as np, gymnasium as gym
import soccer_sim.envs
from soccer_sim.testing import check_controller
report = check_controller('bots.py:ExitAct', raise_on_problem=False)
print(report.problems[0])
report = check_controller('bots.py:ExitReset', raise_on_problem=False)
print(report.problems[0])
env = gym.make('soccer_sim/Match-v0', team_size=1, opponent='bots.py:ExitAct')
env.reset(seed=0)
for _ in range(5):
    env.step(np.zeros(2, dtype=np.float32))
print('env played on:', [e.detail for e in env.unwrapped.match.events
                         if e.kind == 'controller_error'])
"""
    proc = subprocess.run([sys.executable, "-c", code], cwd=bots, capture_output=True,
                          text=True, timeout=300, env=ENV)
    assert proc.returncode == 0, proc
    lines = proc.stdout.strip().splitlines()
    assert lines[0].startswith("random scene 0, tick 0: act raised ControllerExit: the "
                               "controller called os._exit(3)"), lines
    assert lines[1].startswith("random scene 0: reset raised ControllerExit: the "
                               "controller called os._exit(4)"), lines
    assert lines[2] == ("env played on: ['ControllerExit: the controller called os._exit(3) "
                        f"({ACT})']"), lines


# ----------------------------------------------------------------- the trap itself
def test_outside_a_controller_call_os_exit_is_the_original() -> None:
    real = os._exit
    guard = Guard()
    seen: list[object] = []
    assert guard.call(lambda: seen.append(os._exit))[1] is None
    assert seen[0] is not real and os._exit is real  # in place only during the call
    _, failure = guard.call(lambda: os._exit(9))  # (looked up during the call)
    assert failure is not None and failure.exception == \
        "ControllerExit: the controller called os._exit(9)"
    assert os._exit is real


def test_another_thread_during_a_call_gets_the_original(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # (the budget's backstop thread ends the process from its own frames): os._exit in
    # another thread while a controller call is active passes through the trap, to
    # whatever os._exit was before (here a stand-in that records the call)
    called: list[int] = []
    monkeypatch.setattr(os, "_exit", called.append)

    def other() -> None:
        with contextlib.suppress(SystemExit):  # (what follows a stand-in that returns)
            os._exit(11)

    def act() -> None:
        thread = threading.Thread(target=other)
        thread.start()
        thread.join()
        with pytest.raises(ControllerExit):
            os._exit(12)

    assert Guard().call(act)[1] is None
    assert called == [11]
    assert os._exit == called.append  # put back


def test_a_process_forked_during_a_call_exits_for_real() -> None:
    def act() -> int:
        pid = os.fork()
        if pid == 0:
            os._exit(13)  # the child: a fork server's or the controller's own child
        return os.waitpid(pid, 0)[1]

    status, failure = Guard().call(act)
    assert failure is None and os.waitstatus_to_exitcode(status or 0) == 13

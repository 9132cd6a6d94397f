"""Test-only controllers that misbehave on purpose, one way each (loaded as bots.py:Class)."""

from __future__ import annotations

import os
import signal

from soccer_sim import Command


class Raiser:
    """Raises in act after a few ticks."""

    def __init__(self, after: int = 3) -> None:
        self.after = after
        self.ticks = 0

    def reset(self, observation, *, seed=0):
        self.ticks = 0

    def act(self, observation):
        self.ticks += 1
        if self.ticks > self.after:
            raise RuntimeError("raiser fails on purpose")
        return Command(0.5, 0.0)


class NaNBot:
    """Answers a non-finite command."""

    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        return Command(float("nan"), 0.0)


class Hanger:
    """Loops forever in Python on its third act."""

    def __init__(self) -> None:
        self.ticks = 0

    def reset(self, observation, *, seed=0):
        self.ticks = 0

    def act(self, observation):
        self.ticks += 1
        while self.ticks > 2:
            pass
        return Command(0.5, 0.0)


class NativeHanger:
    """Hangs where no timer signal reaches it (SIGALRM, SIGPROF blocked), as a C extension
    stuck in native code would: only killing its process stops it."""

    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM, signal.SIGPROF})
        while True:
            pass


class Killer:
    """Kills its own process (a segfault, os._exit, the OOM killer)."""

    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        os.kill(os.getpid(), signal.SIGKILL)
        return Command()


class DrillKiller:
    """Kills its process in a drill (its worker: a restart), plays on in a match."""

    def reset(self, observation, *, seed=0): ...

    def act(self, observation):
        if observation.match is None:
            os.kill(os.getpid(), signal.SIGKILL)
        return Command(0.2, 0.0)


class TeamRaiser:
    """A team controller that raises on its second act."""

    kind = "team"

    def __init__(self) -> None:
        self.ticks = 0

    def reset(self, observations, *, seed=0):
        self.ticks = 0

    def act(self, observations):
        self.ticks += 1
        if self.ticks > 1:
            raise ValueError("team raiser fails on purpose")
        return {o.me.id: Command(0.2, 0.0) for o in observations}

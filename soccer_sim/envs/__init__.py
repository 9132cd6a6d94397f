"""Gymnasium and PettingZoo environments (the ``rl`` extra: ``pip install -e '.[rl]'``).

Importing this package registers ``soccer_sim/Match-v0`` and
``soccer_sim/Intercept-v0`` with Gymnasium (see :mod:`.registration`)::

    import gymnasium, soccer_sim.envs
    env = gymnasium.make("soccer_sim/Match-v0", team_size=3)
    env = gymnasium.make("soccer_sim.envs:Match-v0")          # imports this package itself

- :class:`MatchEnv` (``Match-v0``): one robot, or a whole team, learns against any
  controller;
- :class:`InterceptEnv` (``Intercept-v0``): one robot against a drill's target,
  from a drill file or a :class:`DrillFamily` of random drills;
- :func:`match_parallel_env` / :func:`match_aec_env`: PettingZoo, every robot (or a
  chosen subset) an agent;
- :class:`MatchVectorEnv`: N matches stepped in one process, batched arrays
  (``gymnasium.make_vec("soccer_sim/Match-v0", num_envs=N)``);
- :class:`PolicyController` / :class:`PolicyTeamController`: a policy (observation
  array -> action array) as a controller, for matches, drills and tournaments.

Everything is documented in ``docs/envs.md``.
"""

from __future__ import annotations

from .registration import INTERCEPT_ID, MATCH_ID, register_envs

register_envs()

from .family import DEFAULT_FAMILY, DrillFamily, sample_drill  # noqa: E402
from .intercept_env import InterceptEnv  # noqa: E402
from .match_env import MatchEnv  # noqa: E402
from .parallel import MatchParallelEnv, match_aec_env, match_parallel_env  # noqa: E402
from .policy import PolicyController, PolicyTeamController  # noqa: E402
from .vector import MatchVectorEnv  # noqa: E402

__all__ = [
    "DEFAULT_FAMILY", "INTERCEPT_ID", "MATCH_ID", "DrillFamily", "InterceptEnv", "MatchEnv",
    "MatchParallelEnv", "MatchVectorEnv", "PolicyController", "PolicyTeamController",
    "match_aec_env", "match_parallel_env", "register_envs", "sample_drill",
]

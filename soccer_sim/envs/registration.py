"""The environment ids, registered with Gymnasium when :mod:`soccer_sim.envs` is imported.

Gymnasium 1.x has no plug-in discovery, so ``import soccer_sim.envs`` (or
``gymnasium.make("soccer_sim.envs:Match-v0")``, which imports it first)
registers:

- ``soccer_sim/Match-v0`` and ``soccer_sim/Intercept-v0``, and
- the same without the namespace, ``Match-v0`` and ``Intercept-v0``, which is what
  Gymnasium looks up after the ``module:`` prefix of ``"soccer_sim.envs:Match-v0"``.
"""

from __future__ import annotations

import gymnasium

MATCH_ID = "soccer_sim/Match-v0"
INTERCEPT_ID = "soccer_sim/Intercept-v0"
_ENTRY = {
    "Match-v0": ("soccer_sim.envs.match_env:MatchEnv", "soccer_sim.envs.vector:MatchVectorEnv"),
    "Intercept-v0": ("soccer_sim.envs.intercept_env:InterceptEnv", None),
}


def register_envs() -> None:
    """Register every id not registered yet (importing twice registers once)."""
    registry = gymnasium.envs.registration.registry
    for name, (entry, vector) in _ENTRY.items():
        for env_id in (f"soccer_sim/{name}", name):
            if env_id in registry:
                continue
            gymnasium.register(id=env_id, entry_point=entry, vector_entry_point=vector,
                               disable_env_checker=False)


__all__ = ["INTERCEPT_ID", "MATCH_ID", "register_envs"]

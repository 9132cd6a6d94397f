"""The ids are registered on import, and through gymnasium's module:id form."""

from __future__ import annotations

import subprocess
import sys

import gymnasium as gym

import soccer_sim.envs as envs


def test_ids_registered_on_import() -> None:
    for env_id, cls in (("soccer_sim/Match-v0", envs.MatchEnv),
                        ("soccer_sim/Intercept-v0", envs.InterceptEnv)):
        assert env_id in gym.registry
        env = gym.make(env_id)
        assert isinstance(env.unwrapped, cls)
        assert env.unwrapped.spec.id == env_id
        env.close()
    assert gym.spec("soccer_sim/Match-v0").vector_entry_point == \
        "soccer_sim.envs.vector:MatchVectorEnv"


def test_module_prefix_imports_the_package_in_a_fresh_process() -> None:
    code = ("import gymnasium as gym, sys\n"
            "assert 'soccer_sim.envs' not in sys.modules\n"
            "env = gym.make('soccer_sim.envs:Match-v0', team_size=2)\n"
            "obs, _ = env.reset(seed=0)\n"
            "print(type(env.unwrapped).__name__, obs.shape)\n"
            "env = gym.make('soccer_sim.envs:Intercept-v0', drill='paper_line')\n"
            "print(type(env.unwrapped).__name__)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["MatchEnv", "(42,)", "InterceptEnv"]


def test_metadata_carries_render_modes_fps_and_autoreset_mode() -> None:
    env = envs.MatchEnv(action_repeat=2)
    assert env.metadata["render_modes"] == ["human", "rgb_array"]
    assert env.metadata["render_fps"] == 30.0  # 60 Hz control, two ticks a step
    assert env.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
    drill = envs.InterceptEnv(drill="paper_line")
    assert drill.metadata["render_fps"] == 240.0  # the drill's control rate

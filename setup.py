"""Optional native build: the simulation's hot modules compiled with mypyc.

``pyproject.toml`` holds everything else. The compiled modules are the same
type-annotated Python sources, so a build without them (no C compiler, or
``SOCCER_SIM_PURE_PYTHON=1`` at install) runs the same code, only slower, and
gives the same results bit for bit (``tests/test_native.py``). A failed native
build never fails the install: it installs the pure-Python package, and
``soccer-sim --version`` says so (pip shows this script's output only with -v).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import sys
from pathlib import Path
from typing import Any

from setuptools import setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
STAGE = HERE / "build" / "mypyc-src"
# What a match spends its time in (bench/bench_match.py): the physics wrapper (the world,
# its state contract and its seam to pymunk's internals, all run every tick), the
# referee, the controllers, and the recorder's per-tick stage. Modules that define
# pydantic models are not compiled (mypyc checks class attributes' types, and Field()
# is not one), nor is the guard that checks what hostile controllers answer
# (compiled code trusts its annotations).
NATIVE_MODULES = [
    "soccer_sim.sim.geometry",
    "soccer_sim.sim.state",
    "soccer_sim.sim.pymunk_seam",
    "soccer_sim.sim.world",
    "soccer_sim.match.events",
    "soccer_sim.match.placement",
    "soccer_sim.match.restarts",
    "soccer_sim.match.fouls",
    "soccer_sim.match.clock",
    "soccer_sim.match.referee",
    "soccer_sim.replay.record_stage",
    "soccer_sim.controllers.pursuit_law",
    "soccer_sim.controllers.pure_pursuit",
    "soccer_sim.controllers.proportional_navigation",
    "soccer_sim.controllers.augmented_pn",
    "soccer_sim.controllers.constant_bearing",
    "soccer_sim.controllers.deviated_pursuit",
    "soccer_sim.controllers.predictive_intercept",
    "soccer_sim.controllers.heading",
    "soccer_sim.controllers.simple",
    # the default AI, one room per module (its __init__ only re-exports: not compiled)
    "soccer_sim.controllers.team_ai.tuning",
    "soccer_sim.controllers.team_ai.view",
    "soccer_sim.controllers.team_ai.assign",
    "soccer_sim.controllers.team_ai.player",
    "soccer_sim.controllers.team_ai.motion",
    "soccer_sim.controllers.team_ai.situations",
    "soccer_sim.controllers.team_ai.striker",
    "soccer_sim.controllers.team_ai.goalkeeper",
    "soccer_sim.controllers.team_ai.defender",
    "soccer_sim.controllers.team_ai.support",
    "soccer_sim.controllers.team_ai.role_ai",
    "soccer_sim.controllers.team_ai.default_ai",
]


def _say(message: str) -> None:
    print(f"soccer_sim native build: {message}", file=sys.stderr)


def _staged_sources() -> list[str]:
    """The sources copied into build/ laid out as installed (controllers/ inside the
    package), so that mypyc names each module as it is imported."""
    shutil.rmtree(STAGE, ignore_errors=True)
    skip = shutil.ignore_patterns("__pycache__", "*.so", "*.pyd", "*.c")
    shutil.copytree(HERE / "soccer_sim", STAGE / "soccer_sim", ignore=skip)
    shutil.copytree(HERE / "controllers", STAGE / "soccer_sim" / "controllers", ignore=skip)
    return [str((STAGE / name.replace(".", "/")).with_suffix(".py")) for name in NATIVE_MODULES]


def native_extensions() -> list[Any]:
    """mypyc's extensions for NATIVE_MODULES, or none when they cannot be made."""
    if os.environ.get("SOCCER_SIM_PURE_PYTHON") == "1":
        _say("skipped (SOCCER_SIM_PURE_PYTHON=1)")
        return []
    try:
        from mypyc.build import mypycify

        return list(mypycify(_staged_sources(), opt_level="3", group_name="soccer_sim._native",
                             target_dir=str(HERE / "build" / "mypyc")))
    except BaseException as exc:  # mypy exits with SystemExit on a type error
        _say(f"skipped, pure Python installed ({type(exc).__name__}: {exc})")
        return []


class OptionalBuildExt(build_ext):
    """Builds every native module or none (a half-built set would not import), and
    records which sources it compiled."""

    def _outputs(self) -> list[Path]:
        return [Path(self.get_ext_fullpath(ext.name)) for ext in self.extensions]

    def run(self) -> None:
        if not self.extensions:
            return
        manifest = self._outputs()[0].with_name("native_build.json")
        manifest.unlink(missing_ok=True)
        if self.inplace:  # an older build's modules, some perhaps no longer compiled
            for folder in ("soccer_sim", "controllers"):
                for stale in (HERE / folder).rglob("*.so"):
                    stale.unlink()
        try:
            super().run()
        except Exception as exc:
            for output in self._outputs():
                output.unlink(missing_ok=True)
            _say(f"compiling failed, pure Python installed ({type(exc).__name__}: {exc})")
            return
        manifest.write_text(json.dumps({"modules": self._compiled(manifest.parent)}, indent=1)
                            + "\n")

    def _compiled(self, folder: Path) -> dict[str, dict[str, str]]:
        """Each compiled module's file (relative to ``folder``) and its source's SHA-256:
        soccer_sim runs them only while all are there and their sources are still these
        (soccer_sim/native.py)."""
        return {name: {"extension": os.path.relpath(self.get_ext_fullpath(name), folder),
                       "source_sha256": hashlib.sha256((STAGE / name.replace(".", "/"))
                                                       .with_suffix(".py").read_bytes())
                       .hexdigest()} for name in NATIVE_MODULES}


setup(ext_modules=native_extensions(), cmdclass={"build_ext": OptionalBuildExt})

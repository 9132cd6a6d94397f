"""Optional native build: the simulation's hot modules compiled with mypyc.

``pyproject.toml`` holds everything else. The compiled modules are the same
type-annotated Python sources, so a build without them (no C compiler, or
``SOCCER_SIM_PURE_PYTHON=1`` at install) runs the same code, only slower, and
gives the same results bit for bit (``tests/test_native.py``). A failed native
build never fails the install: it installs the pure-Python package, and
``soccer-sim --version`` says so.

pip runs this script several times per install (metadata, then the build): mypyc
runs only in the build step. Its compiled modules are kept in
``build/mypyc-cache/<key>/``, the key a hash of every source, this script, the
mypy and Python versions and the compile flags: installing again from unchanged
sources (``pip install -e '.[test]'`` after ``pip install -e .``) copies them
instead of compiling. pip shows no build output (``pip install -v`` shows this
script's lines); the compiler's full output goes to ``build/native-build.log``.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.metadata
import importlib.util
import json
import os
import platform
import shutil
import sys
import sysconfig
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = Path(__file__).resolve().parent
STAGE = HERE / "build" / "mypyc-src"
# the repository's build/, not pip's temporary folders: it outlives pip's isolated build
CACHE = HERE / "build" / "mypyc-cache"
CACHE_KEEP = 3  # builds kept in CACHE (the newest)
LOG = HERE / "build" / "native-build.log"
GROUP = "soccer_sim._native"  # mypyc's shared library: GROUP + "__mypyc"
OPT_LEVEL = "3"
# What a match spends its time in (bench/bench_match.py): the physics wrapper (the world,
# its state contract and its seam to pymunk's internals, all run every tick), the
# referee, the controllers, the recorder's per-tick stage, and an isolated controller's
# per-tick wire. Modules that define pydantic models are not compiled (mypyc checks
# class attributes' types, and Field() is not one), nor is the guard that checks what
# hostile controllers answer (compiled code trusts its annotations): only its quick
# test of the common answer, which looks at exact types and calls nothing of theirs.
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
    "soccer_sim.control.plain",
    # an isolated controller's per-tick states and commands (both processes, each tick)
    "soccer_sim.tournament.wire",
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
    "soccer_sim.controllers.team_ai.omni",
    "soccer_sim.controllers.team_ai.situations",
    "soccer_sim.controllers.team_ai.striker",
    "soccer_sim.controllers.team_ai.goalkeeper",
    "soccer_sim.controllers.team_ai.defender",
    "soccer_sim.controllers.team_ai.support",
    "soccer_sim.controllers.team_ai.setpiece",
    "soccer_sim.controllers.team_ai.role_ai",
    "soccer_sim.controllers.team_ai.default_ai",
]


def _say(message: str) -> None:
    """One line for pip -v and for the log."""
    line = f"soccer_sim native build: {message}"
    print(line, file=sys.stderr, flush=True)
    with contextlib.suppress(OSError), LOG.open("a") as log:
        log.write(line + "\n")


@contextlib.contextmanager
def _output_to_log(title: str) -> Iterator[None]:
    """Everything written meanwhile (mypy's, the compiler's) goes to LOG: file
    descriptors 1 and 2 are redirected, which catches the compiler's own output."""
    LOG.parent.mkdir(parents=True, exist_ok=True)
    sys.stdout.flush()
    sys.stderr.flush()
    with LOG.open("a") as log:
        log.write(f"--- {title}\n")
        log.flush()
        saved = [os.dup(1), os.dup(2)]
        os.dup2(log.fileno(), 1)
        os.dup2(log.fileno(), 2)
        try:
            yield
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            for fd, copy in zip((1, 2), saved, strict=True):
                os.dup2(copy, fd)
                os.close(copy)


def _native_helpers() -> Any:
    """soccer_sim/native.py (standard library only), loaded alone: it reads the
    declarations that compiling drops, and soccer_sim reads them back with it."""
    spec = importlib.util.spec_from_file_location("_soccer_sim_native_for_build",
                                                  HERE / "soccer_sim" / "native.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # NamedTuple looks its module up by name
    spec.loader.exec_module(module)
    return module


def _staged_sources() -> list[str]:
    """The sources copied into build/ laid out as installed (controllers/ inside the
    package), so that mypyc names each module as it is imported."""
    shutil.rmtree(STAGE, ignore_errors=True)
    skip = shutil.ignore_patterns("__pycache__", "*.so", "*.pyd", "*.c")
    shutil.copytree(HERE / "soccer_sim", STAGE / "soccer_sim", ignore=skip)
    shutil.copytree(HERE / "controllers", STAGE / "soccer_sim" / "controllers", ignore=skip)
    return [str(_staged(name)) for name in NATIVE_MODULES]


def _staged(name: str) -> Path:
    return (STAGE / name.replace(".", "/")).with_suffix(".py")


def _version(distribution: str) -> str:
    try:
        return importlib.metadata.version(distribution)
    except importlib.metadata.PackageNotFoundError:
        return "none"


def _cache_key() -> str:
    """What the compiled modules depend on: every staged source (mypy reads the modules
    the compiled ones import), this script (the module list, the flags), the mypy
    configuration, the tools' and Python's versions, the compiler and its flags."""
    digest = hashlib.sha256()
    inputs = [sys.version, platform.platform(), sysconfig.get_config_var("EXT_SUFFIX"),
              _version("mypy"), _version("pydantic"), _version("setuptools"), OPT_LEVEL,
              *(str(sysconfig.get_config_var(v)) for v in ("CC", "CFLAGS", "LDSHARED")),
              *(os.environ.get(v, "") for v in ("CC", "CFLAGS", "LDFLAGS", "LDSHARED"))]
    for text in inputs:
        digest.update(text.encode() + b"\0")
    for path in [HERE / "setup.py", HERE / "pyproject.toml", *sorted(STAGE.rglob("*.py"))]:
        digest.update(path.relative_to(HERE).as_posix().encode() + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()[:24]


def native_extensions() -> list[Any]:
    """Placeholders for the extensions mypyc makes of NATIVE_MODULES (one per module,
    and their shared library), or none when asked for pure Python. mypyc itself runs
    only when build_ext runs (OptionalBuildExt), not each time pip runs this script."""
    if os.environ.get("SOCCER_SIM_PURE_PYTHON") == "1":
        _say("skipped (SOCCER_SIM_PURE_PYTHON=1)")
        return []
    return [Extension(name, sources=[]) for name in [f"{GROUP}__mypyc", *NATIVE_MODULES]]


class OptionalBuildExt(build_ext):
    """Builds every native module or none (a half-built set would not import), and
    records which sources it compiled and what compiling dropped from them."""

    def _outputs(self) -> list[Path]:
        return [Path(self.get_ext_fullpath(ext.name)) for ext in self.extensions]

    def run(self) -> None:
        if not self.extensions:
            return
        LOG.parent.mkdir(parents=True, exist_ok=True)
        LOG.write_text(f"soccer_sim native build, {time.strftime('%Y-%m-%d %H:%M:%S')}\n")
        # beside soccer_sim/native.py, which reads it
        manifest = Path(self.get_ext_fullpath("soccer_sim.native")).with_name("native_build.json")
        manifest.unlink(missing_ok=True)
        if self.inplace:  # an older build's modules, some perhaps no longer compiled
            for folder in ("soccer_sim", "controllers"):
                for stale in (HERE / folder).rglob("*.so"):
                    stale.unlink()
        started = time.monotonic()
        try:
            sources = _staged_sources()
            key = _cache_key()
            cached = CACHE / key
            if (cached / "extensions.json").is_file():
                self._copy_cached(cached)
                _say(f"reused the modules compiled before ({cached.relative_to(HERE)}), "
                     f"{time.monotonic() - started:.1f} s")
            else:
                _say(f"compiling {len(NATIVE_MODULES)} modules with mypyc (several minutes; "
                     f"its output: {LOG.relative_to(HERE)})")
                with _output_to_log("mypyc"):
                    self._compile(sources)
                self._store(cached)
                _say(f"compiled in {time.monotonic() - started:.0f} s")
            manifest.write_text(json.dumps({"modules": self._compiled(manifest.parent)},
                                           indent=1) + "\n")
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # mypy exits with SystemExit on a type error
            for output in self._outputs():
                output.unlink(missing_ok=True)
            manifest.unlink(missing_ok=True)
            _say(f"skipped, pure Python installed ({type(exc).__name__}: {exc}; "
                 f"see {LOG.relative_to(HERE)})")

    def _compile(self, sources: list[str]) -> None:
        """mypyc's C for the sources, compiled by build_ext into the placeholders."""
        from mypyc.build import mypycify

        made = {ext.name: ext for ext in mypycify(sources, opt_level=OPT_LEVEL,
                                                  group_name=GROUP,
                                                  target_dir=str(HERE / "build" / "mypyc"))}
        if set(made) != {ext.name for ext in self.extensions}:
            raise RuntimeError(f"mypyc made the extensions {sorted(made)}, expected "
                               f"{sorted(ext.name for ext in self.extensions)}")
        for ext in self.extensions:  # keep what finalize_options set on the placeholders
            for attr, value in vars(made[ext.name]).items():
                if not attr.startswith("_"):
                    setattr(ext, attr, value)
        super().run()

    def _copy_cached(self, cached: Path) -> None:
        """The cached extensions put where build_ext would have built them."""
        files: dict[str, str] = json.loads((cached / "extensions.json").read_text())
        inplace = bool(self.inplace)  # type: ignore[has-type]
        self.inplace = False  # as build_ext does: into build_lib, then copied to the source
        try:
            for ext in self.extensions:
                target = Path(self.get_ext_fullpath(ext.name))
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copy2(cached / files[ext.name], target)
        finally:
            self.inplace = inplace
        if self.inplace:
            self.copy_extensions_to_source()

    def _store(self, cached: Path) -> None:
        """Keep this build's extensions under its key (written whole, then renamed),
        and only the newest CACHE_KEEP builds."""
        partial = cached.with_name(cached.name + f".partial-{os.getpid()}")
        shutil.rmtree(partial, ignore_errors=True)
        partial.mkdir(parents=True)
        files = {}
        for ext in self.extensions:
            built = Path(self.get_ext_fullpath(ext.name))
            files[ext.name] = f"{ext.name}{sysconfig.get_config_var('EXT_SUFFIX')}"
            shutil.copy2(built, partial / files[ext.name])
        (partial / "extensions.json").write_text(json.dumps(files, indent=1) + "\n")
        shutil.rmtree(cached, ignore_errors=True)
        partial.rename(cached)
        builds = sorted((p for p in CACHE.iterdir() if (p / "extensions.json").is_file()),
                        key=lambda p: p.stat().st_mtime, reverse=True)
        for old in builds[CACHE_KEEP:]:
            shutil.rmtree(old, ignore_errors=True)

    def _compiled(self, folder: Path) -> dict[str, dict[str, Any]]:
        """Each compiled module's file (relative to ``folder``), its source's SHA-256 and
        the declarations compiling drops: soccer_sim runs them only while all are there
        and their sources are still these (soccer_sim/native.py), and reads the
        controllers' parameters and docstrings from the declarations."""
        helpers = _native_helpers()
        return {name: {"extension": os.path.relpath(self.get_ext_fullpath(name), folder),
                       "source_sha256": hashlib.sha256(_staged(name).read_bytes()).hexdigest(),
                       "declarations": helpers.declarations(_staged(name).read_text())}
                for name in NATIVE_MODULES}


setup(ext_modules=native_extensions(), cmdclass={"build_ext": OptionalBuildExt})

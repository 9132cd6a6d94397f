"""Which of soccer_sim's modules run compiled, and the switch back to pure Python.

An install with a C compiler compiles the hot modules with mypyc (``setup.py``
lists them). They are the same sources: the compiled and the pure-Python
package play every match bit for bit alike. ``SOCCER_SIM_PURE_PYTHON=1`` in
the environment, before soccer_sim is imported, makes this process import the
``.py`` sources even where a compiled module sits beside them (the tests use it
to compare the two); at install time it skips compiling altogether.

A compiled function carries no Python signature, so the controller parameters
declared in a compiled ``__init__`` are read from the pure-Python twin of its
class (:func:`source_class`), loaded once from the source file beside it.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.abc
import importlib.machinery
import importlib.util
import json
import os
import sys
import warnings
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any

PURE_PYTHON_VARIABLE = "SOCCER_SIM_PURE_PYTHON"
_PACKAGE = "soccer_sim"
_MANIFEST = Path(__file__).with_name("native_build.json")


def is_compiled(module: ModuleType) -> bool:
    """Whether ``module`` was loaded from an extension (a compiled module)."""
    return isinstance(getattr(module, "__loader__", None), importlib.machinery.ExtensionFileLoader)


def compiled_modules() -> list[str]:
    """Names of the soccer_sim modules imported so far that run compiled."""
    return sorted(name for name, module in list(sys.modules.items())
                  if (name == _PACKAGE or name.startswith(_PACKAGE + "."))
                  and not name.endswith("__mypyc") and is_compiled(module))


class _SourceOnlyFinder(importlib.abc.MetaPathFinder):
    """Finds soccer_sim's submodules as ``.py`` sources only, never as extensions."""

    def find_spec(self, fullname: str, path: Sequence[str] | None,
                  target: ModuleType | None = None) -> importlib.machinery.ModuleSpec | None:
        if path is None or not fullname.startswith(_PACKAGE + "."):
            return None
        leaf = fullname.rpartition(".")[2]
        for entry in path:
            source = Path(entry) / f"{leaf}.py"
            if source.is_file():
                return importlib.util.spec_from_file_location(fullname, source)
        return None  # a package, or not ours: the usual finders


def use_pure_python() -> None:
    """Import soccer_sim's sources from now on, ignoring compiled modules beside them
    (modules already imported stay as they are)."""
    if not any(isinstance(f, _SourceOnlyFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, _SourceOnlyFinder())


def pure_python_requested() -> bool:
    """Whether the environment asks for the pure-Python package."""
    return os.environ.get(PURE_PYTHON_VARIABLE) == "1"


def read_manifest(manifest: Path) -> dict[str, dict[str, str]]:
    """What a native build compiled (setup.py writes it): for each module, its file
    relative to the manifest's folder and its source's SHA-256; empty without one."""
    if not manifest.is_file():
        return {}
    modules: dict[str, dict[str, str]] = json.loads(manifest.read_text())["modules"]
    return modules


@functools.cache
def _manifest() -> dict[str, dict[str, str]]:
    return read_manifest(_MANIFEST)


def stale_reason(manifest: Path) -> str | None:
    """Why the compiled modules a manifest lists must not run (None when they may): one
    is missing, or a source was edited after the build (an editable install compiles in
    place, so editing a source there leaves an older compiled module beside it)."""
    for name, entry in read_manifest(manifest).items():
        extension = manifest.parent / entry["extension"]
        source = extension.with_name(name.rpartition(".")[2] + ".py")
        if not extension.is_file():
            return f"{name} is not compiled"
        if not source.is_file() or hashlib.sha256(source.read_bytes()).hexdigest() \
                != entry["source_sha256"]:
            return f"{source.name} changed since it was compiled"
    return None


@functools.cache
def _stale() -> str | None:
    """:func:`stale_reason` of this install's build, found once per process (it reads
    and hashes every compiled module's source)."""
    return stale_reason(_MANIFEST)


def choose_build() -> None:
    """Run the compiled modules only when they are all there and all built from the
    sources beside them; otherwise (or when asked) run every module from source."""
    if pure_python_requested():
        use_pure_python()
        return
    if not _manifest():
        return  # no native build: there is only source to import
    reason = _stale()
    if reason is not None:
        warnings.warn(f"soccer_sim runs as pure Python: {reason} (reinstall to compile "
                      f"it again)", RuntimeWarning, stacklevel=2)
        use_pure_python()


def build_status() -> str:
    """Whether this process runs the compiled modules, and if not why (for
    ``soccer-sim --version``: pip shows no build output when compiling fails)."""
    if pure_python_requested():
        return f"pure Python ({PURE_PYTHON_VARIABLE}=1)"
    if not _manifest():
        return "pure Python (this install has no native build)"
    reason = _stale()
    return f"pure Python ({reason})" if reason else \
        f"compiled with mypyc ({len(_manifest())} modules)"


@functools.cache
def _source_module(name: str) -> ModuleType:
    """A private pure-Python copy of the compiled module ``name``, from its source."""
    package, _, leaf = name.rpartition(".")
    # found through the build's manifest: a compiled module's __file__ and spec may name
    # where it was staged for compiling, not where it is
    entry = _manifest().get(name)
    source = (_MANIFEST.parent / entry["extension"]).with_name(f"{leaf}.py") if entry \
        else Path()
    twin_name = f"{package}._source_of_{leaf}"
    spec = importlib.util.spec_from_file_location(twin_name, source)
    if spec is None or spec.loader is None or not source.is_file():
        raise ImportError(f"no source beside the compiled module {name}")
    twin = importlib.util.module_from_spec(spec)
    sys.modules[twin_name] = twin  # dataclasses and get_type_hints look modules up by name
    spec.loader.exec_module(twin)
    return twin


def source_class(cls: type) -> type:
    """The pure-Python twin of a compiled class (``cls`` itself when it is not compiled),
    for what compiled code does not keep: signatures and their annotations."""
    module = sys.modules.get(cls.__module__)
    if module is None or not is_compiled(module):
        return cls
    twin: Any = _source_module(cls.__module__)
    for part in cls.__qualname__.split("."):
        twin = getattr(twin, part)
    return twin if isinstance(twin, type) else cls

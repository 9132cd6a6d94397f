"""The native build (mypyc, setup.py): the same results as pure Python, and never stale."""

from __future__ import annotations

import hashlib
import inspect
import json
import os
import subprocess
import sys
import types
import typing
from pathlib import Path

import pytest

from soccer_sim import native
from soccer_sim.control import catalog
from soccer_sim.match.game import Match, MatchSpec
from soccer_sim.replay.recording import Recorder

_PLAY = """
import json, sys
from soccer_sim import native
from soccer_sim.match import Match, MatchSpec
from soccer_sim.replay import Recorder
spec = MatchSpec.model_validate_json(sys.argv[1])
match = Match(spec)
recorder = Recorder(match)
result = match.run()
compiled = native.compiled_modules()
# (what a match does not import: an isolated controller's wire, say)
import soccer_sim.tournament.isolation
print(json.dumps({"compiled": compiled, "compiled_all": native.compiled_modules(),
                  "hash": result.final_hash,
                  "score": result.score, "events": [e.to_dict() for e in result.events],
                  "recording": recorder.digest()}))
"""

SPECS = [
    MatchSpec(field="vss", blue="default_ai", yellow="pure_pursuit", duration=12.0, seed=3),
    MatchSpec(field="ssl", team_size=4, blue="default_ai[law=predictive_intercept]",
              yellow="default_ai[law=proportional_navigation]", duration=6.0, seed=5),
]


def _play_in_subprocess(spec: MatchSpec, *, pure: bool) -> dict[str, object]:
    env = {k: v for k, v in os.environ.items() if k != native.PURE_PYTHON_VARIABLE}
    if pure:
        env[native.PURE_PYTHON_VARIABLE] = "1"
    done = subprocess.run([sys.executable, "-c", _PLAY, spec.model_dump_json()], env=env,
                          capture_output=True, text=True, check=True, timeout=300)
    answer: dict[str, object] = json.loads(done.stdout)
    return answer


@pytest.mark.parametrize("spec", SPECS, ids=["vss", "ssl"])
def test_compiled_and_pure_python_play_the_same_match_bit_for_bit(spec: MatchSpec) -> None:
    pure = _play_in_subprocess(spec, pure=True)
    assert pure["compiled"] == []
    match = Match(spec)  # compiled when this install has the native build
    recorder = Recorder(match)  # (its per-tick stage is compiled too)
    here = match.run()
    assert (here.final_hash, here.score, [e.to_dict() for e in here.events],
            recorder.digest()) == (pure["hash"], pure["score"], pure["events"],
                                   pure["recording"])


def test_an_install_with_a_native_build_runs_it() -> None:
    # the acceptance runs (CI, bench) use the compiled modules when the build made them;
    # CI sets SOCCER_SIM_REQUIRE_NATIVE=1, so that a compile that fails (and leaves a
    # working pure-Python install, as it should for users) fails CI
    manifest = Path(native.__file__).with_name("native_build.json")
    built = native.read_manifest(manifest)
    if os.environ.get("SOCCER_SIM_REQUIRE_NATIVE") == "1":
        assert built and native.stale_reason(manifest) is None, native.build_status()
    elif native.pure_python_requested() or not built:
        pytest.skip("no native build in this install, or pure Python requested")
    answer = _play_in_subprocess(SPECS[0], pure=False)
    # every module the match imported of those built runs compiled, and so does the rest
    # once imported (the isolated controller's wire, which a match does not import)
    assert answer["compiled_all"] == sorted(built)
    during = set(answer["compiled"])  # type: ignore[arg-type]
    assert during < set(built) and {"soccer_sim.sim.world", "soccer_sim.match.referee",
                                    "soccer_sim.control.plain"} <= during


def _fake_build(folder: Path) -> Path:
    (folder / "pkg").mkdir()
    source = folder / "pkg" / "mod.py"
    source.write_text("X = 1\n")
    (folder / "pkg" / "mod.cpython-311-x86_64-linux-gnu.so").write_bytes(b"\0")
    manifest = folder / "native_build.json"
    manifest.write_text(json.dumps({"modules": {"soccer_sim.pkg.mod": {
        "extension": "pkg/mod.cpython-311-x86_64-linux-gnu.so",
        "source_sha256": hashlib.sha256(source.read_bytes()).hexdigest(),
        "declarations": native.declarations(source.read_text())}}}))
    return manifest


def test_an_edited_or_missing_module_makes_the_build_stale(tmp_path: Path) -> None:
    manifest = _fake_build(tmp_path)
    assert native.stale_reason(manifest) is None
    source = tmp_path / "pkg" / "mod.py"
    source.write_text("X = 2\n")
    assert native.stale_reason(manifest) == "mod.py changed since it was compiled"
    (tmp_path / "pkg" / "mod.cpython-311-x86_64-linux-gnu.so").unlink()
    assert native.stale_reason(manifest) == "soccer_sim.pkg.mod is not compiled"


def test_a_build_without_declarations_is_stale(tmp_path: Path) -> None:
    # an older setup.py's build: its controllers' parameters could not be listed
    manifest = _fake_build(tmp_path)
    built = json.loads(manifest.read_text())
    del built["modules"]["soccer_sim.pkg.mod"]["declarations"]
    manifest.write_text(json.dumps(built))
    assert native.stale_reason(manifest) == "soccer_sim.pkg.mod was compiled by an older setup.py"


def _source_of(module: types.ModuleType) -> Path:
    """A module's source file, found through its package (a compiled module's own
    __file__ may name the folder it was compiled in)."""
    package = sys.modules[module.__name__.rpartition(".")[0]]
    return Path(next(iter(package.__path__))) / f"{module.__name__.rpartition('.')[2]}.py"


def _bundled_classes() -> list[type]:
    from soccer_sim.controllers import BUILTINS
    classes = {c for factory in BUILTINS.values() if isinstance(factory, type)
               for c in factory.__mro__ if c.__module__.startswith("soccer_sim.")}
    return sorted(classes, key=lambda c: f"{c.__module__}.{c.__qualname__}")


@pytest.mark.parametrize("cls", _bundled_classes(), ids=lambda c: c.__qualname__)
def test_the_declarations_read_from_a_source_are_what_python_makes_of_it(cls: type) -> None:
    # what setup.py stores for a compiled module: each class's docstring and __init__
    # signature, read with ast, give back what inspect and typing read from the
    # running source (meaningful where the class runs as source)
    module = sys.modules[cls.__module__]
    if native.is_compiled(module):
        pytest.skip("compiled here: test_compiled_and_pure_python_list_the_same_controllers")
    declared = native.declarations(_source_of(module).read_text())
    assert native.doc_of(module) == inspect.getdoc(module)
    entry = declared["classes"][cls.__qualname__]
    own_doc = vars(cls).get("__doc__")
    assert entry["doc"] == own_doc
    if "__init__" not in vars(cls):
        assert entry["init"] is None
        return
    signature, annotations = native.signature_of(entry["init"], vars(module))
    init = vars(cls)["__init__"]
    def parameters(signature: inspect.Signature) -> list[tuple[str, object, object]]:
        return [(p.name, p.kind, p.default) for p in signature.parameters.values()]

    assert parameters(signature) == parameters(inspect.signature(init))
    hints = typing.get_type_hints(types.SimpleNamespace(__annotations__=annotations),
                                  globalns=vars(module), include_extras=True)
    expected = typing.get_type_hints(init, include_extras=True)
    expected.pop("return", None)
    assert hints == expected


def test_declarations_keep_every_kind_of_parameter() -> None:
    declared = native.declarations('''"""Module doc."""
class A:
    """A's doc."""
    class B:
        def __init__(self, p, /, q: int = 1 + 1, *args: str, r: "A" = None, s,
                     **kw: float) -> None: ...
    def __init__(self): ...
    def __init__(self, x: float = 2.0): ...
''')
    assert declared["doc"] == "Module doc."
    assert declared["classes"]["A"]["doc"] == "A's doc."
    assert [p["name"] for p in declared["classes"]["A"]["init"]] == ["self", "x"]
    signature, annotations = native.signature_of(declared["classes"]["A.B"]["init"], {})
    assert str(signature) == "(self, p, /, q=2, *args, r=None, s, **kw)"
    assert annotations == {"q": "int", "args": "str", "r": "'A'", "kw": "float"}


def test_compiled_and_pure_python_list_the_same_controllers() -> None:
    manifest = Path(native.__file__).with_name("native_build.json")
    if native.pure_python_requested() or not native.read_manifest(manifest) or \
            native.stale_reason(manifest) is not None:
        pytest.skip("no native build in this install, or pure Python requested")
    env = {k: v for k, v in os.environ.items() if k != native.PURE_PYTHON_VARIABLE}
    pure_env = {**env, native.PURE_PYTHON_VARIABLE: "1"}
    for flags in ([], ["--json"]):
        command = [sys.executable, "-m", "soccer_sim", "controllers", *flags]
        compiled = subprocess.run(command, env=env, capture_output=True, text=True,
                                  check=True).stdout
        pure = subprocess.run(command, env=pure_env, capture_output=True, text=True,
                              check=True).stdout
        assert compiled == pure


def test_compiled_controllers_keep_their_parameters_and_summaries() -> None:
    # read from the native build's declarations of a compiled class; the same either way
    info = {i.name: i for i in catalog()}
    assert {p.name for p in info["default_ai"].params} == {"gain", "law"}
    assert info["default_ai"].kind == "team" and info["default_ai"].summary
    gain = next(p for p in info["pure_pursuit"].params if p.name == "gain")
    assert gain.meta.unit == "1/s" and gain.default == 30.0


def test_version_says_whether_the_compiled_modules_run() -> None:
    env = {k: v for k, v in os.environ.items() if k != native.PURE_PYTHON_VARIABLE}
    here = subprocess.run([sys.executable, "-m", "soccer_sim", "--version"], env=env,
                          capture_output=True, text=True, check=True).stdout
    built = native.read_manifest(Path(native.__file__).with_name("native_build.json"))
    assert ("compiled with mypyc" in here) == (bool(built) and native.stale_reason(
        Path(native.__file__).with_name("native_build.json")) is None)
    env[native.PURE_PYTHON_VARIABLE] = "1"
    pure = subprocess.run([sys.executable, "-m", "soccer_sim", "--version"], env=env,
                          capture_output=True, text=True, check=True).stdout
    assert pure.strip().endswith("pure Python (SOCCER_SIM_PURE_PYTHON=1)")

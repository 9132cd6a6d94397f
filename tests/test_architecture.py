"""The import graph of ``soccer_sim``: no cycle, and imports go down the layers only.

Every module of ``soccer_sim/`` and of ``controllers/`` (installed as
``soccer_sim.controllers``) is read as an ``ast``; every ``import`` in it counts, at
module level or inside a function, as does ``importlib.import_module`` of a string
constant. Importing ``a.b.c`` runs ``a/__init__`` and ``a/b/__init__`` first, so it
counts as importing those packages too. Imports under ``if TYPE_CHECKING:`` never
run: they cannot make a cycle, but they still must not point up a layer.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = "soccer_sim"

# Bottom to top. A module may import its own layer's modules (within its subpackage
# only, in the layer of subpackages that sit side by side) and the layers below.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("errors", "native", "files", "resources"),
    ("sim",),
    ("control",),
    ("controllers",),
    ("match",),
    ("drill",),
    ("replay",),
    ("render", "tournament", "envs", "analysis", "net"),
    ("commands", "cli", "testing", "__init__", "__main__"),
)
# The layer whose subpackages are siblings: none of them imports another.
SIBLINGS = LAYERS[7]
# (importer, imported) edges allowed although they point up a layer or across siblings:
# the registry's lazy load of the bundled laws (on first use, so that importing the
# core never imports the controllers).
ALLOWED_UPWARD = {("soccer_sim.control.registry", "soccer_sim.controllers")}
# Same-layer imports between sibling subpackages found justified: the environments'
# ``render()`` (Gymnasium's API: rgb_array frames and a human window) draws with the
# renderer, imported only when the first frame is drawn; a tournament game's play
# statistics (possession, shots, fouls in the standings) are the match analysis's, computed
# by the same code as `soccer-sim analyze` (its numbers, not its plots or pages).
ALLOWED_ACROSS = {("soccer_sim.envs", "soccer_sim.render"),
                  ("soccer_sim.tournament.play", "soccer_sim.analysis")}


def module_files() -> dict[str, Path]:
    """Module name -> source file, for the package and the controllers it installs."""
    out: dict[str, Path] = {}
    for base, prefix in ((ROOT / PACKAGE, (PACKAGE,)),
                         (ROOT / "controllers", (PACKAGE, "controllers"))):
        for path in sorted(base.rglob("*.py")):
            parts = path.relative_to(base).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(prefix + parts)] = path
    return out


def _is_package(name: str, files: dict[str, Path]) -> bool:
    return files[name].name == "__init__.py"


def _type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _imports(tree: ast.Module) -> Iterator[tuple[ast.AST, bool]]:
    """Every import node of the module and whether it runs (not under TYPE_CHECKING)."""
    constants = {t.id: node.value.value for node in tree.body if isinstance(node, ast.Assign)
                 and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str)
                 for t in node.targets if isinstance(t, ast.Name)}

    def walk(node: ast.AST, runs: bool) -> Iterator[tuple[ast.AST, bool]]:
        if isinstance(node, ast.If) and _type_checking(node.test):
            for child in node.body:
                yield from walk(child, False)
            for child in node.orelse:
                yield from walk(child, runs)
            return
        if isinstance(node, ast.Import | ast.ImportFrom):
            yield node, runs
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr == "import_module" and node.args):
            arg = node.args[0]
            name = arg.value if isinstance(arg, ast.Constant) else (
                constants.get(arg.id) if isinstance(arg, ast.Name) else None)
            if isinstance(name, str):
                yield ast.Import(names=[ast.alias(name=name)]), runs
        for child in ast.iter_child_nodes(node):
            yield from walk(child, runs)

    yield from walk(tree, True)


def _target(name: str, files: dict[str, Path]) -> str | None:
    """The longest module of ours that ``name`` names (a.b.C -> a.b), or None."""
    while name:
        if name in files:
            return name
        name = name.rpartition(".")[0]
    return None


def edges() -> dict[str, dict[str, bool]]:
    """importer -> {imported: whether some import of it runs}, modules of ours only."""
    files = module_files()
    graph: dict[str, dict[str, bool]] = {}
    for module, path in files.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
        package = module if _is_package(module, files) else module.rpartition(".")[0]
        out: dict[str, bool] = {}
        for node, runs in _imports(tree):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package.split(".")
                    base = base[:len(base) - node.level + 1]
                    stem = ".".join(base + ([node.module] if node.module else []))
                else:
                    stem = node.module or ""
                # ``from a import b``: the submodule a.b when there is one, else a
                names = [f"{stem}.{a.name}" if f"{stem}.{a.name}" in files else stem
                         for a in node.names]
            for name in names:
                found = _target(name, files)
                if found is None or found == module:
                    continue
                # and every package above it that the importer is not inside already
                parts = found.split(".")
                for k in range(2, len(parts) + 1):
                    step = ".".join(parts[:k])
                    if step in files and not (module + ".").startswith(step + "."):
                        out[step] = out.get(step, False) or runs
        graph[module] = out
    return graph


def layer_of(module: str) -> tuple[int, str]:
    """(layer index, the top-level part of the package it belongs to)."""
    parts = module.split(".")
    top = parts[1] if len(parts) > 1 else "__init__"
    for k, layer in enumerate(LAYERS):
        if top in layer:
            return k, top
    raise AssertionError(f"{module}: in no layer (add its subpackage to LAYERS)")


def _allowed(importer: str, imported: str, table: set[tuple[str, str]]) -> bool:
    return any((importer == a or importer.startswith(a + ".")) and
               (imported == b or imported.startswith(b + ".")) for a, b in table)


def layer_violations(graph: dict[str, dict[str, bool]]) -> list[str]:
    problems = []
    for importer, targets in sorted(graph.items()):
        lo, lo_top = layer_of(importer)
        for imported in sorted(targets):
            hi, hi_top = layer_of(imported)
            if hi > lo and not _allowed(importer, imported, ALLOWED_UPWARD):
                problems.append(f"{importer} ({lo_top}) imports {imported} ({hi_top}), "
                                "a higher layer")
            elif (hi == lo and lo_top != hi_top and lo_top in SIBLINGS
                  and not _allowed(importer, imported, ALLOWED_ACROSS)):
                problems.append(f"{importer} ({lo_top}) imports {imported} ({hi_top}), "
                                "a sibling subpackage")
    return problems


def cycles(graph: dict[str, dict[str, bool]]) -> list[list[str]]:
    """The import cycles among the imports that run (strongly connected components of
    more than one module, each as one cycle through it), the allowed edges left out."""
    runs = {m: sorted(t for t, r in targets.items() if r and not _allowed(m, t, ALLOWED_UPWARD))
            for m, targets in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def connect(v: str) -> None:  # Tarjan's algorithm (the graph is small: recursion is fine)
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in runs.get(v, []):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(runs):
        if v not in index:
            connect(v)
    return [_one_cycle(component, runs) for component in found]


def _one_cycle(component: list[str], runs: dict[str, list[str]]) -> list[str]:
    """A shortest cycle through the component's first module (breadth first)."""
    start, inside = component[0], set(component)
    paths = {start: [start]}
    queue = [start]
    while queue:
        v = queue.pop(0)
        for w in runs[v]:
            if w == start:
                return [*paths[v], start]
            if w in inside and w not in paths:
                paths[w] = [*paths[v], w]
                queue.append(w)
    return component


@pytest.fixture(scope="module")
def graph() -> dict[str, dict[str, bool]]:
    return edges()


def test_the_graph_sees_every_kind_of_import(graph: dict[str, dict[str, bool]]) -> None:
    # the walk itself: a relative import, a function-local one, a package's __init__ and
    # the registry's lazy load are all edges (else the checks below could pass on nothing)
    assert graph["soccer_sim.match.game"]["soccer_sim.match.referee"]
    assert "soccer_sim.sim" in graph["soccer_sim.match.referee"]
    assert graph["soccer_sim.control.registry"]["soccer_sim.controllers"]
    assert graph["soccer_sim.controllers.team_ai"]  # controllers/ read as soccer_sim.controllers
    assert len(graph) > 80


def test_no_import_cycle(graph: dict[str, dict[str, bool]]) -> None:
    found = cycles(graph)
    assert not found, "import cycles:\n" + "\n".join(" -> ".join(c) for c in found)


def test_imports_go_down_the_layers(graph: dict[str, dict[str, bool]]) -> None:
    problems = layer_violations(graph)
    assert not problems, "\n".join(problems)


def test_a_cycle_and_an_upward_import_are_found() -> None:
    # the checks on a graph made wrong on purpose: sim importing match
    fake = {"soccer_sim.sim.world": {"soccer_sim.match.referee": True},
            "soccer_sim.match.referee": {"soccer_sim.sim.world": True}}
    assert cycles(fake) == [["soccer_sim.match.referee", "soccer_sim.sim.world",
                             "soccer_sim.match.referee"]]
    assert layer_violations(fake) == [
        "soccer_sim.sim.world (sim) imports soccer_sim.match.referee (match), a higher layer"]
    assert layer_violations({"soccer_sim.render.video": {"soccer_sim.tournament.spec": True}})

"""Controllers by name: the registry, plug-ins (entry points) and import paths.

A name resolves, in this order, to:

1. an entry of :data:`REGISTRY`: the bundled laws (``soccer_sim.controllers``
   registers them the first time the registry is read) and anything a
   program registered (``REGISTRY["mine"] = Mine``);
2. a plug-in: an installed package's entry point in the group
   ``soccer_sim.controllers`` (``mine = my_package.bots:Mine``);
3. ``module.path:Class``, imported as ``python -m`` would, the current
   directory first; or ``path/to/file.py:Class``, whose file is imported.

Importing a module runs its top-level code, as any plug-in does; so naming
``file.py:Class`` in a YAML file imports that file. What an import path or an
entry point names must be a class with ``reset`` and ``act`` (checked before
it is called): ``os:system`` or ``builtins:print`` are refused.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import inspect
import os
import sys
import zlib
from collections.abc import Callable, Iterator, MutableMapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import native
from ..errors import ControllerCrash, ControllerNameError, ParamError
from . import budget as budget_module
from . import exits
from .budget import CallBudget
from .failure import failure_of, is_users_interrupt
from .params import ParamInfo, accepts, check_params, parameters_of
from .protocol import AnyController, Kind, has_protocol_methods, kind_of

if TYPE_CHECKING:  # .names (pydantic) is imported where a spec is parsed: listing is quicker
    from .names import ControllerSpec

ENTRY_POINT_GROUP = "soccer_sim.controllers"
BUILTIN_MODULE = "soccer_sim.controllers"

Factory = Callable[..., Any]


class Registry(MutableMapping[str, Factory]):
    """Name -> controller factory (a class, or a function returning a controller).

    The bundled laws are registered on first use, so importing the core never
    imports them.
    """

    def __init__(self) -> None:
        self._entries: dict[str, Factory] = {}
        self._builtins: dict[str, Factory] = {}
        self._loading = False

    def _ensure_builtins(self) -> None:
        if self._builtins or self._loading:
            return
        self._loading = True
        try:
            module = importlib.import_module(BUILTIN_MODULE)
            builtins: dict[str, Factory] = dict(module.BUILTINS)
        finally:
            self._loading = False
        self._builtins = builtins
        for name, factory in builtins.items():
            self._entries.setdefault(name, factory)

    def __getitem__(self, name: str) -> Factory:
        self._ensure_builtins()
        return self._entries[name]

    def __setitem__(self, name: str, factory: Factory) -> None:
        self._ensure_builtins()
        if not callable(factory):
            raise TypeError(f"a controller factory must be callable, got {factory!r}")
        self._entries[name] = factory

    def __delitem__(self, name: str) -> None:
        self._ensure_builtins()
        del self._entries[name]

    def __iter__(self) -> Iterator[str]:
        self._ensure_builtins()
        return iter(dict(self._entries))

    def __len__(self) -> int:
        self._ensure_builtins()
        return len(self._entries)

    def is_builtin(self, name: str) -> bool:
        """True when ``name`` is a bundled law (not replaced since)."""
        self._ensure_builtins()
        return name in self._builtins and self._entries.get(name) is self._builtins[name]


REGISTRY = Registry()


@dataclass(frozen=True)
class PluginEntry:
    """One entry point of the ``soccer_sim.controllers`` group."""

    name: str
    value: str  # "package.module:Class"
    distribution: str  # the installed package that declares it
    factory: Factory | None  # None when it failed to load
    error: str | None  # why it failed to load


def _distribution_name(ep: importlib.metadata.EntryPoint) -> str:
    dist = getattr(ep, "dist", None)
    return getattr(dist, "name", None) or "?"


def _load_entry(ep: importlib.metadata.EntryPoint) -> PluginEntry:
    dist = _distribution_name(ep)
    try:
        obj = ep.load()
    except BaseException as exc:
        if is_users_interrupt(exc):
            raise
        return PluginEntry(ep.name, ep.value, dist, None,
                           f"cannot import {ep.value}: {failure_of(exc)}")
    problem = _not_a_controller_class(obj)
    if problem:
        return PluginEntry(ep.name, ep.value, dist, None, f"{ep.value} {problem}")
    return PluginEntry(ep.name, ep.value, dist, obj, None)


def _entry_points() -> list[importlib.metadata.EntryPoint]:
    """The group's entry points, one per name (the first by distribution order)."""
    chosen: dict[str, importlib.metadata.EntryPoint] = {}
    for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        chosen.setdefault(ep.name, ep)
    return [chosen[k] for k in sorted(chosen)]


def plugin_entries() -> list[PluginEntry]:
    """Every entry point of the group, loaded; a broken one carries its error."""
    return [_load_entry(ep) for ep in _entry_points()]


def _plugin(name: str) -> PluginEntry | None:
    for ep in _entry_points():
        if ep.name == name:
            return _load_entry(ep)
    return None


def _not_a_controller_class(obj: Any) -> str | None:
    """Why ``obj`` cannot be used as a controller class, or None."""
    if not inspect.isclass(obj):
        return (f"is a {type(obj).__name__}, not a controller class "
                "(a class with reset() and act())")
    if not has_protocol_methods(obj):
        missing = [m for m in ("reset", "act") if not callable(getattr(obj, m, None))]
        return f"is not a controller class: it has no {' and no '.join(missing)}() method"
    return None


def _import_file(target: str, name: str) -> Any:
    path = Path(target).expanduser()
    if not path.is_file():
        raise ControllerNameError(f"controller {name!r}: no file {target} "
                                  f"(looked from {os.getcwd()})")
    path = path.resolve()
    module_name = f"soccer_sim_user_{path.stem}_{zlib.crc32(str(path).encode()):08x}"
    if module_name in sys.modules:
        return sys.modules[module_name]
    spec = importlib.util.spec_from_file_location(module_name, path)
    if spec is None or spec.loader is None:
        raise ControllerNameError(f"controller {name!r}: cannot import {target}")
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[module_name]
        raise
    return module


def _import_module(target: str, name: str) -> Any:
    # As `python -m` does: the current directory first, so `controllers.mine:Bot`
    # finds the user's own `controllers/` package.
    cwd = os.getcwd()
    if cwd not in sys.path and "" not in sys.path:
        sys.path.insert(0, cwd)
    try:
        return importlib.import_module(target)
    except ModuleNotFoundError as exc:
        missing = exc.name or target
        if target == missing or target.startswith(missing + "."):
            raise ControllerNameError(
                f"controller {name!r}: cannot import {target}: no module named {missing!r} "
                f"(looked in {cwd} and the installed packages)") from None
        raise


def _import_target(name: str) -> Factory:
    target, sep, attr = name.rpartition(":")
    if not sep or not target or not attr:
        known = ", ".join(sorted(REGISTRY))
        plugins = [ep.name for ep in _entry_points()]
        extra = f"; plug-ins: {', '.join(plugins)}" if plugins else ""
        raise ControllerNameError(f"unknown controller {name!r} (known: {known}{extra}; "
                                  "or give module:Class or file.py:Class)")
    try:
        module = _import_file(target, name) if target.endswith(".py") \
            else _import_module(target, name)
    except ControllerNameError:
        raise
    except BaseException as exc:  # the user's module failed while importing: say where
        if is_users_interrupt(exc):
            raise
        raise ControllerNameError(f"controller {name!r}: cannot import {target}: "
                                  f"{failure_of(exc)}") from None
    if not hasattr(module, attr):
        raise ControllerNameError(f"controller {name!r}: {target} has no class {attr!r}")
    found = getattr(module, attr)
    problem = _not_a_controller_class(found)
    if problem:
        raise ControllerNameError(f"controller {name!r}: {target}:{attr} {problem}")
    return found  # type: ignore[no-any-return]


@dataclass(frozen=True)
class Resolved:
    """What a controller name resolved to."""

    name: str
    factory: Factory
    kind: Kind
    origin: str  # "built-in", "registered", "plug-in <dist>" or "import"


def resolve(name: str) -> Resolved:
    """The factory behind a name (see the module docstring); ControllerNameError if none."""
    if not isinstance(name, str) or not name:
        raise ControllerNameError(f"a controller name must be text, got {name!r}")
    if name in REGISTRY:
        factory = REGISTRY[name]
        origin = "built-in" if REGISTRY.is_builtin(name) else "registered"
        return Resolved(name, factory, kind_of(factory), origin)
    if ":" not in name:
        plugin = _plugin(name)
        if plugin is not None:
            if plugin.factory is None:
                raise ControllerNameError(f"controller {name!r}: plug-in from "
                                          f"{plugin.distribution}: {plugin.error}")
            return Resolved(name, plugin.factory, kind_of(plugin.factory),
                            f"plug-in {plugin.distribution}")
    factory = _import_target(name)
    return Resolved(name, factory, kind_of(factory), "import")


def imports_code(name: str) -> bool:
    """Would :func:`resolve` import a user's code for ``name`` (``file.py:Class`` or
    ``module:Class``, rather than a registered, bundled or plug-in controller)? Answered
    without importing anything."""
    return isinstance(name, str) and name not in REGISTRY and ":" in name


def resolve_factory(name: str) -> Factory:
    """The factory behind a name (shorthand for ``resolve(name).factory``)."""
    return resolve(name).factory


def checked_params(spec: ControllerSpec, resolved: Resolved | None = None) -> dict[str, Any]:
    """The spec's parameters checked against its factory; ControllerNameError if bad."""
    resolved = resolved or resolve(spec.name)
    try:
        return check_params(resolved.factory, spec.params)
    except ParamError as exc:
        raise ControllerNameError(f"controller {spec.label!r}: {exc}", param=exc.param) from None


def parse_spec(value: ControllerSpec | str | Any, *, key_path: str = "") -> ControllerSpec:
    """``value`` (text, a mapping or a spec) as a :class:`ControllerSpec`; a malformed
    one is a ControllerNameError at ``key_path``."""
    from .names import controller_spec

    try:
        return controller_spec(value)
    except ValueError as exc:
        first = exc.errors()[0]["msg"] if hasattr(exc, "errors") else str(exc)
        raise ControllerNameError(str(first).removeprefix("Value error, "),
                                  key_path=key_path) from None


def build(spec: ControllerSpec | str, *, defaults: dict[str, Any] | None = None,
          timeout: float | None = None) -> AnyController:
    """A new controller instance from a reference.

    ``defaults`` are extra keyword arguments passed only when the factory takes
    them and the reference does not set them (a drill's robot speed, say).
    A bad name or parameter raises :class:`ControllerNameError`; an exception
    in the controller's own ``__init__`` raises
    :class:`~soccer_sim.errors.ControllerCrash`, and so does an
    ``__init__`` that runs past ``timeout`` s of CPU or wall time (default
    :data:`~soccer_sim.control.budget.SETUP_TIMEOUT`; inside another budgeted
    call, as :meth:`Guard.construct <soccer_sim.control.guard.Guard.construct>`,
    that call's budget holds instead).
    """
    spec = parse_spec(spec)
    resolved = resolve(spec.name)
    params = checked_params(spec, resolved)
    for key, value in (defaults or {}).items():
        if key not in params and accepts(resolved.factory, key):
            params[key] = value
    seconds = budget_module.SETUP_TIMEOUT if timeout is None else timeout
    budget = CallBudget(seconds, seconds, what="__init__")
    ident = exits.enter()  # an os._exit in __init__ fails it (see exits.py)
    try:
        try:
            # checked below: a factory may return anything
            controller: AnyController = budget.call(resolved.factory, **params)
        finally:
            exits.leave(ident)
    except (ControllerNameError, ParamError) as exc:
        # A parameter that is itself a controller (a law) names a bad one, or the
        # factory refused a value: a mistake in the input, not a crash of the code.
        message = exc.message if isinstance(exc, ControllerNameError) else str(exc)
        raise ControllerNameError(f"controller {spec.label!r}: {message}",
                                  param=exc.param) from None
    except BaseException as exc:
        if is_users_interrupt(exc):
            raise
        raise ControllerCrash(spec.label, "__init__", failure_of(exc)) from exc
    if not has_protocol_methods(controller):
        raise ControllerNameError(f"controller {spec.label!r}: {resolved.factory!r} made "
                                  f"{type(controller).__name__}, which has no reset() and act()")
    return controller


def make_controller(name: str | ControllerSpec, **params: Any) -> AnyController:
    """A new controller by name (or spec) with keyword parameters, checked as
    everywhere else: ``make_controller("pure_pursuit", gain=10)``."""
    from .names import controller_spec

    spec = controller_spec(name)
    return build(spec.with_params(**params) if params else spec)


def check_buildable(spec: ControllerSpec | str, *, key_path: str = "",
                    defaults: dict[str, Any] | None = None, timeout: float | None = None,
                    crash_is_error: bool = False) -> ControllerSpec:
    """Build the controller once and throw it away: every mistake in the input (the
    name, the parameters) becomes a ConfigError before anything runs. The build is
    bounded by ``timeout`` s (see :func:`build`).

    A controller whose own ``__init__`` raises (or overruns) is a failure of the
    controller: by default it is left to the run, which benches its robots with a
    ``controller_error`` event (or raises it under ``--strict``), as for ``act``;
    with ``crash_is_error`` (the command line's match and drill) it is a
    ConfigError too, before anything runs.
    """
    spec = parse_spec(spec, key_path=key_path)
    try:
        build(spec, defaults=defaults, timeout=timeout)
    except ControllerNameError as exc:
        raise ControllerNameError(exc.message, key_path=key_path, param=exc.param) from None
    except ControllerCrash as exc:
        if crash_is_error:
            raise ControllerNameError(f"controller {spec.label!r}: __init__ failed: "
                                      f"{exc.failure}", key_path=key_path) from None
    return spec


@dataclass(frozen=True)
class ControllerInfo:
    """One line of ``soccer-sim controllers``: a controller and its parameters."""

    name: str
    kind: Kind
    origin: str  # "built-in", "registered", "plug-in <dist>"
    summary: str  # the first line of its docstring
    params: tuple[ParamInfo, ...]
    error: str | None = None  # a plug-in that does not load: why


def _summary(factory: Factory) -> str:
    # a compiled class keeps no docstring: the native build's declarations do
    doc = (native.doc_of(factory) if inspect.isclass(factory) else inspect.getdoc(factory)) \
        or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def catalog() -> list[ControllerInfo]:
    """Every controller a name can reach without an import path: registered, then plug-ins.

    A plug-in whose entry point fails to load is listed with its error; the
    rest are listed as usual.
    """
    infos: list[ControllerInfo] = []
    for name in REGISTRY:
        factory = REGISTRY[name]
        origin = "built-in" if REGISTRY.is_builtin(name) else "registered"
        infos.append(ControllerInfo(name, kind_of(factory), origin, _summary(factory),
                                    tuple(parameters_of(factory)[0])))
    for plugin in plugin_entries():
        if plugin.name in REGISTRY:
            continue  # a registered name wins over a plug-in of the same name
        origin = f"plug-in {plugin.distribution}"
        if plugin.factory is None:
            infos.append(ControllerInfo(plugin.name, "robot", origin, "", (), plugin.error))
            continue
        infos.append(ControllerInfo(plugin.name, kind_of(plugin.factory), origin,
                                    _summary(plugin.factory),
                                    tuple(parameters_of(plugin.factory)[0])))
    return infos

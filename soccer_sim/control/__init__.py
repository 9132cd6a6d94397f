"""The controller API: protocols, references with parameters, the registry, failures.

- :class:`Controller` (one robot) and :class:`TeamController` (a whole team):
  the protocols every controller follows (:mod:`.protocol`);
- :class:`ControllerSpec`: a name plus parameters, written ``NAME[key=value,...]``
  or ``{name: ..., params: {...}}`` (:mod:`.names`), checked against the
  factory's signature (:mod:`.params`, with :class:`Param` for units and bounds);
- :data:`REGISTRY`, plug-ins through the entry-point group
  ``soccer_sim.controllers``, and ``module:Class`` / ``file.py:Class``
  (:mod:`.registry`);
- :class:`Failure` and :class:`Guard`: a controller's failure said in one line
  with its file:line, or re-raised under ``--strict`` (:mod:`.failure`, :mod:`.guard`).

The bundled laws live in ``soccer_sim.controllers`` and are loaded only when a
name is resolved; the core never imports them otherwise.
"""

from ..errors import BadCommand, ControllerCrash, ControllerNameError, Failure, ParamError
from .failure import failure_of
from .guard import Guard, checked_command, checked_team_commands
from .names import ControllerSpec, controller_spec, parse_controller_text, split_controller_list
from .params import Param, ParamInfo, check_params, parameters_of
from .protocol import (
    AnyController,
    Controller,
    Kind,
    TeamCommands,
    TeamController,
    kind_of,
    telemetry,
)
from .registry import (
    ENTRY_POINT_GROUP,
    REGISTRY,
    ControllerInfo,
    Registry,
    Resolved,
    build,
    catalog,
    check_buildable,
    make_controller,
    parse_spec,
    plugin_entries,
    resolve,
    resolve_factory,
)

__all__ = [
    "ENTRY_POINT_GROUP",
    "REGISTRY",
    "AnyController",
    "BadCommand",
    "Controller",
    "ControllerCrash",
    "ControllerInfo",
    "ControllerNameError",
    "ControllerSpec",
    "Failure",
    "Guard",
    "Kind",
    "Param",
    "ParamError",
    "ParamInfo",
    "Registry",
    "Resolved",
    "TeamCommands",
    "TeamController",
    "build",
    "catalog",
    "check_buildable",
    "check_params",
    "checked_command",
    "checked_team_commands",
    "controller_spec",
    "failure_of",
    "kind_of",
    "make_controller",
    "parameters_of",
    "parse_controller_text",
    "parse_spec",
    "plugin_entries",
    "resolve",
    "resolve_factory",
    "split_controller_list",
    "telemetry",
]

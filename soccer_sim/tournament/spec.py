"""The tournament spec: a YAML file of entrants, a format and events.

Validated like fields and drills: the first problem is one line
``file:line:col: key.path: message`` (a :class:`~soccer_sim.errors.ConfigError`,
exit status 2). Every key, with its unit, is documented in ``docs/tournaments.md``;
a drill event's ``family`` is the core :class:`soccer_sim.drill.families.DrillFamily` (its
keys in ``drills/README.md``), re-exported here with its ``SensingRanges``.

The spec's **digest** (SHA-256) covers the spec itself and the full
definition of every drill and field it refers to: a game is fully determined
by (digest, game id), and results written under one digest are refused under
another. The entrants' **code** is fingerprinted apart (the SHA-256 of each
controller class's source file): a resume after an entrant's code changed is
refused too, while the seeds, which come from the digest alone, stay the same
for the new code.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from pathlib import Path
from typing import Any, Literal

from pydantic import Field, model_validator

from ..control import ControllerNameError, ControllerSpec, check_buildable, resolve
from ..control.budget import SETUP_TIMEOUT
from ..control.registry import imports_code
from ..drill.families import (
    DrillFamily,
    SensingRanges,
    check_family,
    load_family,
    seeded_drill,
)
from ..drill.spec import Drill
from ..drill.steps import RATES
from ..errors import ConfigError, SpecValueError
from ..resources import data_dir
from ..resources import resolve as resolve_file
from ..sim.config import Spec, load_yaml, validate
from ..sim.field import FieldSpec
from .fingerprint import code_fingerprint

DEFAULT_ACT_TIMEOUT = 0.05  # s of CPU time per act call
# s of match time: a longer game's play is not analysed (the analysis keeps every tick's
# state in memory, about 2 KB a tick for 11 v 11: 200 MB for 30 minutes)
MAX_ANALYSED = 1800.0
_NAME = re.compile(r"^[A-Za-z0-9_.+-]{1,40}$")


class DrillEvent(Spec):
    """Drills every entrant runs on the same K seeds: a bundled name or file, or a family."""

    drill: str | None = None  # a bundled drill name or a YAML path (relative to the spec)
    # or a random drill family (soccer_sim.drill.families): its keys, or a family file's path
    # (relative to the spec; load_tournament puts the file's family here)
    family: DrillFamily | None = None
    seeds: int = Field(1, ge=1, le=100_000)  # K seeds

    @model_validator(mode="after")
    def _one_source(self) -> DrillEvent:
        if (self.drill is None) == (self.family is None):
            raise SpecValueError((), "give either drill (a name or file) or family")
        return self


class MatchEvent(Spec):
    """Matches: every pairing plays ``pairs`` game pairs (same seed, sides swapped)."""

    field: str = "vss"  # a bundled field name or a YAML path (relative to the spec)
    team_size: int = Field(3, ge=1, le=11)  # robots per team
    duration: float = Field(10.0, gt=0.0, le=86_400.0)  # s of match time
    pairs: int = Field(1, ge=1, le=100_000)  # game pairs per pairing
    # write each game's recording and report page into the --out folder's games/
    # (recording changes no result: it is left out of the digest, so of the seeds)
    record: bool = False
    # each game's possession, shots and fouls in its result, for the standings' play
    # table (games up to MAX_ANALYSED s long; it changes no score: out of the digest)
    analysis: bool = True


class Events(Spec):
    """What the entrants play."""

    drills: tuple[DrillEvent, ...] = ()
    matches: tuple[MatchEvent, ...] = ()


class TournamentSpec(Spec):
    """A whole tournament file."""

    name: str = ""  # defaults to the file's stem
    description: str = ""
    # entrant name -> controller: "NAME", "NAME[key=value,...]" or {name: ..., params: {...}}
    entrants: dict[str, ControllerSpec]  # at least two
    format: Literal["round_robin", "gauntlet"] = "round_robin"
    gauntlet: str | None = None  # gauntlet: the entrant that plays all the others
    events: Events
    # s of CPU time per act call, else a forfeit (and a wall-time backstop, see budget.py)
    act_timeout: float = Field(DEFAULT_ACT_TIMEOUT, ge=0.001, le=3600.0)
    # s of CPU (and of wall) time a controller's __init__ and reset may take (a team's
    # robot controllers share one reset budget), else a forfeit
    setup_timeout: float = Field(SETUP_TIMEOUT, ge=0.001, le=3600.0)
    # auto: an entrant given as file.py:Class or module:Class runs in a process of its own,
    # a bundled, registered or plug-in one in-process; in_process, process: every entrant
    isolation: Literal["auto", "in_process", "process"] = "auto"
    in_process: list[str] = Field(default_factory=list)  # auto: entrants kept in-process
    bootstrap: int = Field(1000, ge=100, le=100_000)  # resamples of every bootstrap interval

    @model_validator(mode="after")
    def _consistent(self) -> TournamentSpec:
        if len(self.entrants) < 2:
            raise SpecValueError(("entrants",), f"a tournament needs at least two entrants, "
                                 f"got {len(self.entrants)}")
        for name in self.entrants:
            if not _NAME.match(name):
                raise SpecValueError(("entrants", name), "an entrant name is 1-40 letters, "
                                     "digits or _ . + -")
        if self.format == "gauntlet":
            if self.gauntlet is None:  # (reported at format: the missing key has no line)
                raise SpecValueError(("format",), "format gauntlet needs gauntlet: "
                                     "ENTRANT (the one that plays all the others)")
            if self.gauntlet not in self.entrants:
                raise SpecValueError(("gauntlet",), f"{self.gauntlet!r} is not an entrant "
                                     f"(entrants: {', '.join(self.entrants)})")
        elif self.gauntlet is not None:
            raise SpecValueError(("gauntlet",), "only format gauntlet takes gauntlet")
        for name in self.in_process:
            if name not in self.entrants:
                raise SpecValueError(("in_process",), f"{name!r} is not an entrant "
                                     f"(entrants: {', '.join(self.entrants)})")
        if not self.events.drills and not self.events.matches:
            raise SpecValueError(("events",), "no events: give drills, matches or both")
        return self


@dataclass(frozen=True)
class Tournament:
    """A validated tournament: its spec, where it came from, its digest.

    ``drill_files`` and ``field_files`` map each drill and field reference of
    the events to the file it names, resolved against the spec's directory;
    ``drills`` and ``fields`` hold them loaded, so that a worker (on another
    machine, say) needs no files; ``family_fields`` gives the reference a family's
    drills name their field by (a bundled name, or the absolute path of the user's
    file: a first draw checks it from the file, the games draw on ``fields``).
    """

    spec: TournamentSpec
    name: str
    file: str
    digest: str
    drill_files: Mapping[str, str]
    field_files: Mapping[str, str]
    drills: Mapping[str, Drill]
    fields: Mapping[str, FieldSpec]
    family_fields: Mapping[str, str]
    # entrant -> SHA-256 of its controller class's source file ("" when it has none)
    code: Mapping[str, str] = dataclass_field(default_factory=dict)
    # entrant -> "robot" or "team", found when the spec was loaded (an isolated
    # entrant's in a process of its own: no process of the tournament imports its code)
    kinds: Mapping[str, str] = dataclass_field(default_factory=dict)

    @property
    def entrant_names(self) -> list[str]:
        """Entrants in the spec's order."""
        return list(self.spec.entrants)

    def pairings(self) -> list[tuple[str, str]]:
        """Who meets whom in matches, each pairing once, in a fixed order."""
        names = self.entrant_names
        if self.spec.format == "gauntlet":
            hero = self.spec.gauntlet
            return [(hero, other) for other in names if other != hero]  # type: ignore[misc]
        return [(a, b) for i, a in enumerate(names) for b in names[i + 1:]]


def _resolve_ref(kind: str, ref: str, base: Path) -> Path:
    """A bundled name, or a path resolved against the spec's directory first."""
    beside = base / ref
    if Path(ref).suffix in {".yaml", ".yml"} and beside.is_file():
        return beside
    return resolve_file(kind, ref)


def _as_rates(data: dict[str, Any]) -> dict[str, Any]:
    """A dumped drill or family as the digest has always held it: its time steps as
    rates (Hz, ``control_rate`` = 1 / ``control_dt``), the spelling drills and families
    had before they took the steps in seconds, so that tournaments kept their seeds
    through that rename."""
    for rate_key, (step_key, _, _) in RATES.items():
        if step_key in data:
            data[rate_key] = 1.0 / data.pop(step_key)
    return data


def _digest(spec: TournamentSpec, drills: Mapping[str, Drill],
            fields: Mapping[str, FieldSpec]) -> str:
    """SHA-256 of the spec and of the full definition of every drill (with its field) and
    field it names: editing one of those files changes every game's seed."""
    dumped = spec.model_dump(mode="json")
    for event in dumped["events"]["matches"]:
        event.pop("record", None)  # recording a game changes nothing in it
        event.pop("analysis", None)  # nor does analysing it
    for event in dumped["events"]["drills"]:
        if event["family"] is not None:
            _as_rates(event["family"])
    # (keys added later: at their defaults, and when they change nothing, the digests stay
    # as they were)
    if dumped.get("setup_timeout") == SETUP_TIMEOUT:
        del dumped["setup_timeout"]
    if not dumped.get("in_process"):
        dumped.pop("in_process", None)
    if dumped.get("isolation") == "auto" and not any(entrant_isolated(spec, name)
                                                     for name in spec.entrants):
        dumped["isolation"] = "in_process"  # every entrant runs in-process, as it did
    blob = json.dumps({
        "spec": dumped,
        "drills": {ref: {"drill": _as_rates(d.spec.model_dump(mode="json")),
                         "field": d.field.model_dump(mode="json"),
                         "robot": d.robot.model_dump(mode="json")}
                   for ref, d in drills.items()},
        "fields": {ref: f.model_dump(mode="json") for ref, f in fields.items()},
    }, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(blob.encode()).hexdigest()


def _inline_family_files(data: Mapping[str, Any], base: Path,
                         error: Callable[..., ConfigError]) -> Mapping[str, Any]:
    """Each drill event's ``family: FILE.yaml`` (relative to the spec) replaced by the
    family that file holds (its errors located in it), so the spec, and with it the
    digest, holds the family itself; its ``field``, when beside the family file, is
    written relative to the spec, so the digest does not depend on where the folder is."""
    events = data.get("events")
    drills = events.get("drills") if isinstance(events, Mapping) else None
    if not isinstance(drills, list) or not any(
            isinstance(e, Mapping) and isinstance(e.get("family"), str) for e in drills):
        return data
    inlined: list[Any] = []
    for k, event in enumerate(drills):
        ref = event.get("family") if isinstance(event, Mapping) else None
        if isinstance(ref, str):
            found = base / ref
            if found.suffix not in {".yaml", ".yml"}:
                raise error("a family is a mapping of keys or a family file path "
                            "(.yaml, relative to this spec)", "events", "drills", k, "family")
            if not found.is_file():
                raise error(f"family file not found: {ref}", "events", "drills", k, "family")
            family = load_family(found)
            # its first draw too, so that a family that gives no drill is located in
            # the family file, as its other errors are (and as Intercept-v0 does)
            check_family(family, found)
            if Path(family.field).is_absolute():
                family = family.model_copy(update={
                    "field": os.path.relpath(family.field, base.resolve())})
            event = {**event, "family": family.model_dump(mode="json", exclude_unset=True)}
        inlined.append(event)
    return {**data, "events": {**events, "drills": inlined}}  # type: ignore[dict-item]


def load_tournament(path: str | Path) -> Tournament:
    """Load and check a tournament by bundled name (``quick``) or path."""
    file_path = resolve_file("tournaments", path)
    data, located = load_yaml(file_path)
    file = str(file_path)
    if not isinstance(data, Mapping):
        raise ConfigError("the document must be a mapping of keys", file=file, line=1, column=1)

    def error(message: str, *key: str | int) -> ConfigError:
        pos = located.value_position(key)
        text = "".join(f"[{k}]" if isinstance(k, int) else (f".{k}" if i else k)
                       for i, k in enumerate(key))
        return ConfigError(message, file=file, line=pos[0] if pos else None,
                           column=pos[1] if pos else None, key_path=text)

    data = _inline_family_files(data, file_path.parent, error)
    spec = validate(TournamentSpec, data, located, file)

    kinds: dict[str, str] = {}
    code: dict[str, str] = {}
    for name, ref in spec.entrants.items():
        try:
            if entrant_isolated(spec, name):
                # its code is imported and built in a process of its own, never here
                from .isolation import probe

                kinds[name], code[name] = probe(ref, setup_timeout=spec.setup_timeout)
            else:
                check_buildable(ref, timeout=spec.setup_timeout)
                kinds[name] = resolve(ref.name).kind
                code[name] = code_fingerprint(ref)
        except ControllerNameError as exc:
            raise error(exc.message, "entrants", name) from None
        if ref.name == "keyboard":  # headless games: no key is ever held
            raise error("keyboard: nobody drives in a tournament (its robots would stand "
                        "still)", "entrants", name)
    if spec.events.drills:
        for name, kind in kinds.items():
            if kind == "team":
                raise error("a team controller cannot run drills (one robot); remove the "
                            "drills or this entrant", "entrants", name)
    base = file_path.parent
    drill_files: dict[str, str] = {}
    field_files: dict[str, str] = {}
    drills: dict[str, Drill] = {}
    fields: dict[str, FieldSpec] = {}
    family_fields: dict[str, str] = {}
    from ..drill.spec import load_drill
    from ..sim.field import load_field

    for k, event in enumerate(spec.events.drills):
        try:
            if event.drill is not None:
                found = _resolve_ref("drills", event.drill, base)
                drills[event.drill] = load_drill(found)
                drill_files[event.drill] = str(found)
            else:
                assert event.family is not None
                field_ref = event.family.field
                found = _resolve_ref("fields", field_ref, base)
                fields[field_ref] = load_field(found)
                field_files[field_ref] = str(found)
                bundled = found.resolve().parent == data_dir("fields").resolve()
                family_fields[field_ref] = found.stem if bundled else str(found.resolve())
        except ConfigError as exc:
            if exc.file in (event.drill, getattr(event.family, "field", None)):
                key = ("drill",) if event.drill is not None else ("family", "field")
                raise error(exc.message, "events", "drills", k, *key) from None
            raise
    for k, match_event in enumerate(spec.events.matches):
        try:
            found = _resolve_ref("fields", match_event.field, base)
            field_spec = load_field(found)
        except ConfigError as exc:
            if exc.file == match_event.field:
                raise error(exc.message, "events", "matches", k, "field") from None
            raise
        problem = field_spec.match_problem()
        if problem is not None:
            raise error(f"field {match_event.field!r} {problem}", "events", "matches", k,
                        "field")
        field_files[match_event.field] = str(found)
        fields[match_event.field] = field_spec
    tournament = Tournament(spec, spec.name or file_path.stem, file,
                            _digest(spec, drills, fields), drill_files, field_files,
                            drills, fields, family_fields, code, kinds)
    check_families(tournament, error)
    return tournament


def family_drill(tournament: Tournament, event: int, seed: int, *,
                 checked: bool = False) -> Drill:
    """The drill event ``event`` (a family) draws for ``seed``
    (:func:`soccer_sim.drill.families.seeded_drill`, on the family's field already loaded
    with the tournament); ``checked``: through every check of a drill file (the field
    loaded from its file), as a first draw."""
    family = tournament.spec.events.drills[event].family
    assert family is not None
    field = None if checked else tournament.fields[family.field]
    return seeded_drill(family, seed, field, field_ref=tournament.family_fields[family.field],
                        name=f"family{event}", file=f"<family {event}>")


def check_families(tournament: Tournament, error: Callable[..., ConfigError]) -> None:
    """Draw each family once (seed 0, every check of a drill file): a family that cannot
    give a drill is a located error before anything runs."""
    for k, event in enumerate(tournament.spec.events.drills):
        if event.family is None:
            continue
        try:
            family_drill(tournament, k, 0, checked=True)
        except ConfigError as exc:
            inner = () if exc.key_path in ("", "family") else (exc.key_path,)
            raise error(exc.message, "events", "drills", k, "family", *inner) from None


def entrant_isolated(spec: TournamentSpec, name: str) -> bool:
    """Does entrant ``name`` play in a process of its own (see ``isolation``)?"""
    if spec.isolation == "process":
        return True
    if spec.isolation == "in_process" or name in spec.in_process:
        return False
    return imports_code(spec.entrants[name].name)  # (decided without importing it)


def entrant_kind(tournament: Tournament, name: str) -> str:
    """"robot" or "team": entrant ``name``'s kind, as found when the spec was loaded."""
    return tournament.kinds[name]


__all__ = ["DEFAULT_ACT_TIMEOUT", "MAX_ANALYSED", "DrillEvent", "DrillFamily", "Events",
           "MatchEvent", "SensingRanges", "Tournament", "TournamentSpec", "check_families",
           "entrant_isolated", "entrant_kind", "family_drill", "load_tournament"]


"""YAML → frozen, validated objects, with errors that point at file:line:col.

Only ``yaml.SafeLoader`` is used (no arbitrary tags). Duplicate keys are
errors, and so are unknown keys (every model forbids extras).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError, ValidationInfo, field_validator

from .errors import ConfigError

Model = TypeVar("Model", bound=BaseModel)
KeyPath = tuple[str | int, ...]


class SpecValueError(ValueError):
    """A cross-field check that failed, naming the key (relative to its model) at fault."""

    def __init__(self, key_path: KeyPath, message: str) -> None:
        super().__init__(message)
        self.key_path = key_path


class Spec(BaseModel):
    """Base for every user-facing spec: frozen, unknown keys rejected."""

    # allow_inf_nan=False: `.inf` / `.nan` (and 1.0e999) are errors, not silent garbage
    # that aborts Chipmunk (mass) or removes the walls (length, center).
    model_config = ConfigDict(frozen=True, extra="forbid", strict=False, allow_inf_nan=False)

    @field_validator("*", mode="before")
    @classmethod
    def _no_booleans_as_numbers(cls, value: Any, info: ValidationInfo) -> Any:
        # pydantic's lax mode reads `true` as 1.0; only bool-typed keys may take one.
        field = cls.model_fields.get(info.field_name or "")
        kind = str(field.annotation) if field is not None else ""
        if ("float" in kind or "int" in kind) and "bool" not in kind and _has_bool(value):
            raise ValueError("expected a number, got true/false")
        return value


def _has_bool(value: Any) -> bool:
    if isinstance(value, bool):
        return True
    return isinstance(value, (list, tuple)) and any(_has_bool(v) for v in value)


class _Located:
    """Where each key and value of a YAML document starts (1-based line, col)."""

    def __init__(self) -> None:
        self.keys: dict[KeyPath, tuple[int, int]] = {}
        self.values: dict[KeyPath, tuple[int, int]] = {}

    def key_position(self, path: KeyPath) -> tuple[int, int] | None:
        return self.keys.get(path) or self.value_position(path)

    def value_position(self, path: KeyPath) -> tuple[int, int] | None:
        # Fall back to the nearest enclosing node the document really has.
        for cut in range(len(path), -1, -1):
            found = self.values.get(path[:cut])
            if found is not None:
                return found
        return None


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


_PLAIN_TAGS = {"tag:yaml.org,2002:map", "tag:yaml.org,2002:seq"}


def _to_python(node: yaml.Node, path: KeyPath, loader: yaml.SafeLoader,
               located: _Located, file: str, active: set[int] | None = None,
               done: dict[int, Any] | None = None) -> Any:
    active = set() if active is None else active
    done = {} if done is None else done
    located.values[path] = _mark(node)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
        line, col = _mark(node)
        if node.tag not in _PLAIN_TAGS:
            raise ConfigError(f"unsupported tag {node.tag!r}", file=file, line=line,
                              column=col, key_path=_dotted(path))
        if id(node) in active:
            raise ConfigError("recursive alias", file=file, line=line, column=col,
                              key_path=_dotted(path))
        if id(node) in done:  # an alias of a node already converted: share it
            return done[id(node)]
        active.add(id(node))
    if isinstance(node, yaml.MappingNode):
        explicit = sum(1 for key, _ in node.value if key.tag != "tag:yaml.org,2002:merge")
        loader.flatten_mapping(node)
        merged = len(node.value) - explicit  # `<<` pairs come first; later keys override
        result: dict[Any, Any] = {}
        seen: set[str] = set()
        for index, (key_node, value_node) in enumerate(node.value):
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, str):
                line, col = _mark(key_node)
                raise ConfigError(f"keys must be strings, got {key!r}", file=file, line=line,
                                  column=col, key_path=_dotted(path))
            if index >= merged:
                if key in seen:
                    line, col = _mark(key_node)
                    raise ConfigError(f"duplicate key {key!r}", file=file, line=line,
                                      column=col, key_path=_dotted((*path, key)))
                seen.add(key)
            child = (*path, key)
            located.keys[child] = _mark(key_node)
            result[key] = _to_python(value_node, child, loader, located, file, active, done)
        active.discard(id(node))
        done[id(node)] = result
        return result
    if isinstance(node, yaml.SequenceNode):
        items = [_to_python(item, (*path, i), loader, located, file, active, done)
                 for i, item in enumerate(node.value)]
        active.discard(id(node))
        done[id(node)] = items
        return items
    return loader.construct_object(node, deep=True)


def _dotted(path: KeyPath) -> str:
    text = ""
    for part in path:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def load_yaml(path: str | Path) -> tuple[Any, _Located]:
    """Parse one YAML document safely, keeping the position of every key and value."""
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError("file not found", file=file) from None
    except UnicodeDecodeError as exc:
        line = exc.object[:exc.start].count(b"\n") + 1
        column = exc.start - (exc.object.rfind(b"\n", 0, exc.start) + 1) + 1
        raise ConfigError("not UTF-8 text", file=file, line=line, column=column) from None
    except IsADirectoryError:
        raise ConfigError("is a directory, not a YAML file", file=file) from None
    except OSError as exc:
        raise ConfigError(f"cannot read: {exc.strerror}", file=file) from None
    return parse_yaml(text, file)


def parse_yaml(text: str, file: str = "<text>") -> tuple[Any, _Located]:
    """Like :func:`load_yaml` for text already in memory."""
    located = _Located()
    loader = yaml.SafeLoader(text)
    try:
        root = loader.get_single_node()
        if root is None:
            return {}, located
        return _to_python(root, (), loader, located, file), located
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark else (None, None)
        problem = exc.problem or str(exc)
        raise ConfigError(f"YAML syntax error: {problem}", file=file, line=line,
                          column=col) from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"YAML error: {exc}", file=file) from None
    except RecursionError:
        raise ConfigError("YAML nested too deeply", file=file, line=1, column=1) from None
    finally:
        loader.dispose()


def validate(model: type[Model], data: Any, located: _Located | None = None,
             file: str | None = None, prefix: KeyPath = ()) -> Model:
    """Validate ``data`` into ``model``; the first problem becomes a located ConfigError."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise _first_error(exc, data, located or _Located(), file, prefix) from None


def _first_error(exc: ValidationError, data: Any, located: _Located, file: str | None,
                 prefix: KeyPath) -> ConfigError:
    errors = exc.errors(include_url=False)
    # A misspelt key shows as an unknown key and as the right one missing: the
    # unknown key is the one that tells the user what to fix.
    error = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    loc = _real_path(data, tuple(error["loc"]), missing=error["type"] == "missing")
    cause = (error.get("ctx") or {}).get("error")
    if isinstance(cause, SpecValueError):
        loc = (*loc, *cause.key_path)
    path = (*prefix, *loc)
    kind = error["type"]
    if kind == "extra_forbidden":
        message = f"unknown key {str(path[-1])!r}" if path else "unknown key"
        position = located.key_position(path)
    elif kind == "missing":
        message = "required key is missing"
        position = located.key_position(path[:-1])
    else:
        message = error["msg"]
        if message.startswith("Value error, "):
            message = message[len("Value error, "):]
        position = located.value_position(path)
    line, col = position if position else (1, 1)
    return ConfigError(message, file=file, line=line, column=col, key_path=_dotted(path))


def _real_path(data: Any, loc: KeyPath, *, missing: bool) -> KeyPath:
    """The keys of ``loc`` that are in the document; pydantic adds union-branch and
    function names (``float``, ``function-after[...]``), which a user's key may share."""
    path: list[str | int] = []
    for i, part in enumerate(loc):
        if isinstance(data, Mapping) and part in data:
            data = data[part]
        elif (isinstance(data, list) and isinstance(part, int)
              and not isinstance(part, bool) and 0 <= part < len(data)):
            data = data[part]
        elif missing and i == len(loc) - 1:
            pass  # the missing key itself
        else:
            continue  # pydantic's own step
        path.append(part)
    return tuple(path)


def load_spec(model: type[Model], path: str | Path) -> Model:
    """Load and validate a YAML file into ``model``."""
    data, located = load_yaml(path)
    if not isinstance(data, Mapping):
        raise ConfigError("the document must be a mapping of keys", file=str(path),
                          line=1, column=1)
    return validate(model, data, located, str(path))

"""YAML → frozen, validated objects, with errors that point at file:line:col.

Only ``yaml.SafeLoader`` is used (no arbitrary tags). Duplicate keys are
errors, and so are unknown keys (every model forbids extras).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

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

    model_config = ConfigDict(frozen=True, extra="forbid", strict=False)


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


def _to_python(node: yaml.Node, path: KeyPath, loader: yaml.SafeLoader,
               located: _Located, file: str) -> Any:
    located.values[path] = _mark(node)
    if isinstance(node, yaml.MappingNode):
        loader.flatten_mapping(node)
        result: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            key = loader.construct_object(key_node, deep=True)
            if not isinstance(key, (str, int, float, bool)) or key is None:
                line, col = _mark(key_node)
                raise ConfigError("keys must be plain scalars", file=file, line=line,
                                  column=col, key_path=_dotted(path))
            if key in result:
                line, col = _mark(key_node)
                raise ConfigError(f"duplicate key {key!r}", file=file, line=line,
                                  column=col, key_path=_dotted((*path, str(key))))
            child = (*path, str(key))
            located.keys[child] = _mark(key_node)
            result[key] = _to_python(value_node, child, loader, located, file)
        return result
    if isinstance(node, yaml.SequenceNode):
        return [_to_python(item, (*path, i), loader, located, file)
                for i, item in enumerate(node.value)]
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
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read: {exc}", file=file) from None
    return parse_yaml(text, file)


def parse_yaml(text: str, file: str = "<input>") -> tuple[Any, _Located]:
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
    finally:
        loader.dispose()


def validate(model: type[Model], data: Any, located: _Located | None = None,
             file: str = "<input>", prefix: KeyPath = ()) -> Model:
    """Validate ``data`` into ``model``; the first problem becomes a located ConfigError."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise _first_error(exc, located or _Located(), file, prefix) from None


def _first_error(exc: ValidationError, located: _Located, file: str,
                 prefix: KeyPath) -> ConfigError:
    error = exc.errors(include_url=False)[0]
    # pydantic puts union-branch and function names in loc; keep real keys only.
    loc: KeyPath = tuple(p for p in error["loc"] if isinstance(p, int)
                         or not _is_internal_loc(str(p)))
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


def _is_internal_loc(part: str) -> bool:
    return (part.startswith(("function-", "tagged-union", "list[", "tuple[", "dict["))
            or part in {"float", "int", "str", "bool", "none", "literal"}
            or ("[" in part and part.endswith("]")))


def load_spec(model: type[Model], path: str | Path) -> Model:
    """Load and validate a YAML file into ``model``."""
    data, located = load_yaml(path)
    if not isinstance(data, Mapping):
        raise ConfigError("the document must be a mapping of keys", file=str(path),
                          line=1, column=1)
    return validate(model, data, located, str(path))

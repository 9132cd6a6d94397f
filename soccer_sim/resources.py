"""Where the bundled ``fields/`` and ``drills/`` live, editable install or not."""

from __future__ import annotations

from pathlib import Path

from .errors import ConfigError

_PACKAGE_DIR = Path(__file__).resolve().parent


def data_dir(kind: str) -> Path:
    """The directory of bundled YAML files of one kind ("fields" or "drills").

    A source checkout (and an editable install) keeps them at the repository
    top level; a wheel installs them inside the package as ``soccer_sim/<kind>``.
    """
    for candidate in (_PACKAGE_DIR / kind, _PACKAGE_DIR.parent / kind):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"soccer_sim installation has no {kind}/ directory")


def bundled_names(kind: str) -> list[str]:
    """Names (file stems) of the bundled YAML files of one kind."""
    return sorted(p.stem for p in data_dir(kind).glob("*.yaml"))


def resolve(kind: str, name_or_path: str | Path) -> Path:
    """A bundled name (``vss``) or a path to a YAML file, as an existing Path."""
    text = str(name_or_path)
    path = Path(text)
    if path.suffix in {".yaml", ".yml"} or path.parent != Path(".") or path.exists():
        if not path.is_file():
            raise ConfigError("file not found", file=text)
        return path
    bundled = data_dir(kind) / f"{text}.yaml"
    if bundled.is_file():
        return bundled
    known = ", ".join(bundled_names(kind))
    raise ConfigError(f"unknown {kind[:-1]} name {text!r} (known: {known})", file=text)

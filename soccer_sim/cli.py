"""The ``soccer-sim`` command. Each subcommand lives in ``soccer_sim/commands/``.

Only the module of the command being run is imported (its ``register`` adds its
full parser); the others are listed by name and one line, which is all
``soccer-sim --help`` shows, so that starting a command stays quick.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

from .commands import COMMANDS
from .control.params import ascii_float, ascii_int
from .errors import ConfigError, ControllerExit, SimulationError

# One module per subcommand, soccer_sim.commands.<name>; each defines
# ``register(subparsers)`` which adds its parser and sets ``handler`` (a function
# ``args -> exit status``).
COMMAND_MODULES = tuple(f"soccer_sim.commands.{name}" for name in COMMANDS)


def _typed(parse: Callable[[str], Any], name: str) -> Callable[[str], Any]:
    def convert(text: str) -> Any:
        return parse(text)
    convert.__name__ = name
    return convert


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line on stderr and exit status 2, and a flag
    of ``type=int`` or ``type=float`` takes ASCII digits only (int() and float() also
    read Unicode digits such as "١٢" or "３", and "1_0")."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        # argparse looks a flag's type up in this registry first; the names keep its
        # message ("invalid int value: '３'")
        self.register("type", int, _typed(ascii_int, "int"))
        self.register("type", float, _typed(ascii_float, "float"))

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser: with every subcommand's full parser, or (``command`` given)
    only that one's, the others by name and help line only (enough to list them and to
    tell a mistyped name)."""
    parser = _Parser(prog="soccer-sim",
                     description="A 2D robot-soccer simulator (pymunk + pygame).")
    from . import __version__, native
    parser.add_argument("--version", action="version",
                        version=f"soccer-sim {__version__}, {native.build_status()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, summary in COMMANDS.items():
        if command is None or name == command:
            importlib.import_module(f"soccer_sim.commands.{name}").register(sub)
        else:
            sub.add_parser(name, help=summary)
    return parser


def _command_in(argv: Sequence[str]) -> str:
    """The subcommand that ``argv`` names, or "" when none: the first word that is not an
    option (the top-level options take no value)."""
    word = next((a for a in argv if not a.startswith("-")), "")
    return word if word in COMMANDS else ""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = build_parser(_command_in(argv))
    args = parser.parse_args(argv)
    if not getattr(args, "handler", None):  # no subcommand: a usage error, on stderr
        parser.print_usage(sys.stderr)
        print(f"{parser.prog}: error: a command is required (soccer-sim --help lists them)",
              file=sys.stderr)
        return 2
    from .control.failure import install_interrupt_flag, is_users_interrupt

    install_interrupt_flag()  # a real Ctrl-C, told apart from a controller's own raise
    try:
        return int(args.handler(args) or 0)
    except ConfigError as exc:
        prefix = "" if exc.file is not None else f"{parser.prog} {args.command}: error: "
        print(f"{prefix}{exc}", file=sys.stderr)
        return 2
    except SimulationError as exc:
        print(f"soccer-sim: simulation error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt as exc:
        if not is_users_interrupt(exc) and getattr(args, "strict", False):
            # --strict: a controller raised it itself, with its full traceback
            from .control.failure import print_traceback
            print_traceback(exc)
            return 1
        print("soccer-sim: interrupted", file=sys.stderr)
        return 130
    except ControllerExit as exc:  # (only --strict lets a controller's os._exit out)
        from .control.failure import print_traceback
        print_traceback(exc)
        return 1
    except IsADirectoryError as exc:
        print(f"soccer-sim: error: {exc.filename}: is a directory", file=sys.stderr)
        return 2
    except (FileExistsError, NotADirectoryError, PermissionError) as exc:
        # an output path the user gave cannot be written
        print(f"soccer-sim: error: cannot write {exc.filename}: {exc.strerror}",
              file=sys.stderr)
        return 2
    except BrokenPipeError:  # `soccer-sim ... | head`: the reader left, nothing to report
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except Exception as exc:
        if not getattr(args, "strict", False):
            raise
        # --strict: a controller's own exception, with its full traceback
        from .control.failure import print_traceback
        print_traceback(exc)
        return 1

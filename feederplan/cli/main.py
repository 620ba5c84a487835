"""The command line: ``feederplan COMMAND part.yaml [options]``.

Thin by design: read the part file, call the public API, print or write
the result. Bad input gives a one-line error and exit code 2; "no plan
exists" gives exit code 1; nothing is written unless the whole result is.
Each command lives in its own module of :mod:`feederplan.cli`, with a
``register(sub)`` that adds its arguments; this module puts them together.
"""

from __future__ import annotations

import argparse
import sys

from ..errors import FeederplanError, InternalError, NoPlanError
from . import app, com_map, import_cad, pictures, simulate, solve, tables
from .common import other_command

__all__ = ["main"]

class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2, no traceback
        where = self.prog.split(" ", 1)[1] + ": " if " " in self.prog else ""
        self.exit(2, f"feederplan: error: {where}{message} (see --help)\n")


def _command(argv) -> str | None:
    """The command named on the command line (the first word that is not an option), if any."""
    for word in argv:
        if not word.startswith("-"):
            return word
        if word in ("-h", "--help", "--version"):
            return None
    return None


def _parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser; only ``command``'s parser is built when it names one (all when None).

    The other commands are listed (without their options) only when
    ``command`` names none of them, for the error to offer them.
    """
    p = _Parser(prog="feederplan", description="Sensorless part-orienting plans from push-stability diagrams.")
    p.add_argument("--version", action="version", version="feederplan 0.1.0")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    sub.only, sub.unbuilt = command, []     # see common.other_command

    for module in (pictures, tables, solve, com_map, import_cad, simulate, app):
        module.register(sub)
    help_ = "plan length, margin and stability across a friction grid; a recommended fence friction"
    if not other_command(sub, "sweep", help_):
        s = sub.add_parser("sweep", help=help_, description=help_)
        if command == "sweep":   # its module is imported only when it is the command
            from . import sweep as sw
            sw.add_arguments(s)
            s.set_defaults(func=sw.run)
        else:
            s.add_argument("parts", nargs="+", metavar="part")
    if command not in sub.choices:   # a mistyped command: the error lists every command
        for name, text in sub.unbuilt:
            sub.add_parser(name, help=text, description=text)
    return p


def main(argv=None) -> int:
    """Run the command line; returns the exit code."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser(_command(argv))
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse: --help, --version, usage errors
        return int(exc.code or 0)
    try:
        return args.func(args)
    except NoPlanError as err:
        print(f"feederplan: no plan: {err}", file=sys.stderr)
        return 1
    except FeederplanError as err:
        print(f"feederplan: error: {err}", file=sys.stderr)
        return 2
    except InternalError as err:    # feederplan contradicted itself: a bug, not the input's fault
        print(f"feederplan: internal error (a bug in feederplan, not in your input; please report it): {err}",
              file=sys.stderr)
        return 3
    except ImportError as err:  # a picture asked for without matplotlib
        if "matplotlib" in str(err):
            print("feederplan: error: pictures need matplotlib: pip install 'feederplan[plot]'", file=sys.stderr)
            return 2
        raise
    except BrokenPipeError:
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

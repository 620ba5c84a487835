"""What the commands share: the --mu parser, output checks, loading the part, saving figures.

Every command that writes a file says so with :func:`report_written`: one line
``<what> written to <path>`` on stderr, so that stdout carries only the
command's own output (a table, or JSON to pipe on).
"""

from __future__ import annotations

import os
import sys

import numpy as np

from ..errors import ConfigError

__all__ = ["PICTURE_SUFFIXES", "add_part_command", "add_tolerance_options", "check_output", "load_part",
           "other_command", "parse_mu", "report_written", "save_picture", "tolerance_for"]

PICTURE_SUFFIXES = (".png", ".svg", ".pdf")


def parse_mu(text: str):
    """Parse --mu: '0.3', '0.2:0.4' or '0.2,0.4'."""
    from ..mechanics.friction import Friction

    parts = text.replace(",", ":").split(":")
    try:
        vals = [float(p) for p in parts]
    except ValueError:
        raise ConfigError(f"--mu: expected a number or a range MIN:MAX, got {text!r}") from None
    if len(vals) not in (1, 2) or not all(np.isfinite(vals)):
        raise ConfigError(f"--mu: expected a finite number or a range MIN:MAX, got {text!r}")
    if any(v < 0 for v in vals):
        raise ConfigError(f"--mu: expected friction >= 0, got {text!r}")
    if len(vals) == 2 and vals[0] > vals[1]:
        raise ConfigError(f"--mu: expected a range MIN:MAX with MIN <= MAX, got {text!r}")
    return Friction(*vals)


def check_output(path, suffixes, flag):
    """Check an output file name before any work: its suffix (unless ``suffixes`` is None) and directory."""
    if path is None:
        return
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if suffixes is not None and ext not in suffixes:
        raise ConfigError(f"{flag} {path}: expected a file ending in {', '.join(suffixes)}, got {ext or 'no suffix'!r}")
    if os.path.isdir(path):
        raise ConfigError(f"{flag} {path}: expected a file name, got a directory")
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        what = f"{d} is not a directory" if os.path.exists(d) else f"the directory {d} does not exist"
        raise ConfigError(f"{flag} {path}: {what}")


def report_written(what: str, path) -> None:
    """Say on stderr that a file was written: one line ``<what> written to <path>``.

    The one rule of the command line for every file (or directory of files)
    it writes; stdout is left to the command's table or JSON.

    Parameters
    ----------
    what : str
        What the file holds, e.g. ``"picture of rectangle-2x1"``.
    path : str or os.PathLike
        The file (or directory) written.

    Examples
    --------
    >>> import contextlib, io
    >>> err = io.StringIO()
    >>> with contextlib.redirect_stderr(err):
    ...     report_written("picture of block", "block.png")
    >>> err.getvalue()
    'picture of block written to block.png\\n'
    """
    print(f"{what} written to {os.fspath(path)}", file=sys.stderr)


def save_picture(fig, path):
    """Write a figure to ``path`` (suffix already checked), whole or not at all."""
    from ..drawing.save import save_figure

    save_figure(fig, path)


def load_part(args, **pick):
    """The part file of ``args.part``, and the friction: ``--mu`` if given, else the file's.

    A command with ``--mu`` run on a part file without friction says so on
    stderr (:func:`friction_note`): friction is never silently zero.

    The part file's warnings (a drawing frame read as the outline, ...) go to
    stderr, one ``warning: ...`` line each. ``pick`` (``handle=``, ``id=``)
    goes to :func:`~feederplan.readwrite.config.load_part_file`.
    """
    from ..readwrite.config import load_part_file

    pf = load_part_file(args.part, **pick)
    for line in pf.warnings:
        print(f"warning: {line}", file=sys.stderr)
    if getattr(args, "mu", None) is not None:
        return pf, parse_mu(args.mu)
    if hasattr(args, "mu") and not pf.friction_given:     # a command that plans with friction, none given
        print(friction_note(pf.path), file=sys.stderr)
    return pf, pf.friction


def friction_note(path) -> str:
    """The note for a part file without friction: the mu planned for, and how to give one.

    Examples
    --------
    >>> friction_note("part.yaml")
    'note: part.yaml has no friction: planning for mu = 0 (frictionless fences); give friction: {mu: 0.3} in the file or --mu'
    """
    from ..readwrite.config import DEFAULT_MU

    return (f"note: {os.fspath(path)} has no friction: planning for mu = {DEFAULT_MU:g} (frictionless fences); "
            "give friction: {mu: 0.3} in the file or --mu")


def add_tolerance_options(parser) -> None:
    """``--tolerance`` and ``--com-tolerance``: the tolerance class a plan holds for."""
    parser.add_argument("--tolerance", type=float, metavar="LENGTH",
                        help="how far each vertex of a real part may lie from the drawing, in the part's units "
                        "(overrides the file; default 1e-3 of the part's size); 0 without --com-tolerance takes "
                        "the drawing as exact (both tolerances 0). With the centre of mass's, below the distance "
                        "from the centre of mass to the nearest hull edge")
    parser.add_argument("--com-tolerance", type=float, metavar="LENGTH",
                        help="how far the real centre of mass may lie from the drawn one (overrides the file; "
                        "default 1e-3 of the part's size, 0 with --tolerance 0)")


def tolerance_for(args, pf):
    """The tolerance class of a command: ``--tolerance``/``--com-tolerance``, else the part file's, else the default
    (:meth:`~feederplan.readwrite.config.PartFile.tolerance_class`: ``--tolerance 0`` alone is the drawing as exact)."""
    from ..geometry.tolerance import check_tolerance

    o, c = getattr(args, "tolerance", None), getattr(args, "com_tolerance", None)
    o = None if o is None else check_tolerance(o, "--tolerance")
    c = None if c is None else check_tolerance(c, "--com-tolerance")
    return pf.tolerance_class(o, c)


class _Unused:
    """Stands in for the parser of a command that is not the one being run: its options are not built."""

    def add_argument(self, *args, **kwargs):
        return None

    def set_defaults(self, **kwargs):
        return None


def add_tails_option(parser, help: str) -> None:
    """``--tails`` / ``--no-tails``: conveyor fences with or without curved tails (default: the planner's choice)."""
    import argparse

    parser.add_argument("--tails", action=argparse.BooleanOptionalAction, default=None, help=help)


def tails_for(args, spec):
    """``spec`` with the tails ``--tails`` / ``--no-tails`` asked for (unchanged without either)."""
    if args.tails is None:
        return spec
    flag = "--tails" if args.tails else "--no-tails"
    if not spec.feeder.uses_belt:
        raise ConfigError(f"{flag}: curved tails end conveyor fences, got model {spec.model!r} (add --model conveyor)")
    from dataclasses import replace

    return replace(spec, tails=bool(args.tails))


def other_command(sub, name: str, help: str) -> bool:
    """Whether ``sub.only`` names a command other than ``name`` (the one on the command line).

    If so, ``name`` is only noted with its help in ``sub.unbuilt``: the caller
    builds none of its parser, and :mod:`feederplan.cli.main` lists the noted
    commands when the command line names none of the commands built (a
    mistyped command), so that the error can offer them. Start-up pays for
    one command's parser, not a dozen.
    """
    if getattr(sub, "only", None) in (None, name):
        return False
    sub.unbuilt.append((name, help))
    return True


def add_part_command(sub, name: str, help: str, func):
    """Add the subcommand ``name`` that reads one part file (or CAD drawing) and runs ``func``.

    When another command is run, ``name``'s parser is not built (:func:`other_command`).
    """
    if other_command(sub, name, help):
        return _Unused()
    s = sub.add_parser(name, help=help, description=help)
    s.add_argument("part", help="part file (YAML), or a DXF or SVG drawing of the part")
    s.set_defaults(func=func)
    return s

"""``feederplan import``: the part file (YAML) of a DXF or SVG drawing, to edit."""

from __future__ import annotations

import os
import sys

from ..errors import ConfigError
from .common import add_part_command, check_output, load_part, report_written

__all__ = ["register"]


def _cmd_import(args):
    from ..readwrite.cad_checks import describe_kind, dwg_error, sniff_file
    from ..readwrite.part_yaml import part_file_yaml
    from ..readwrite.report import write_atomic

    if not os.path.isfile(args.part):
        raise ConfigError(f"{args.part}: no such file" if not os.path.exists(args.part)
                          else f"{args.part}: expected a DXF or SVG drawing, got a directory")
    found = sniff_file(args.part)        # recognised by content, whatever the name
    if found == "dwg":
        raise dwg_error(args.part)
    if found not in ("dxf", "svg"):
        what = "a text file (a part file is YAML already)" if found == "text" else describe_kind(found)
        raise ConfigError(f"{args.part}: expected a DXF or SVG drawing, got {what}")
    check_output(args.output, (".yaml", ".yml"), "-o")
    pf, _ = load_part(args, handle=args.handle, id=args.id)
    text = part_file_yaml(pf)
    if args.output:
        write_atomic(args.output, text)
        report_written(f"part file of {pf.part.name} ({pf.note})", args.output)
    else:
        sys.stdout.write(text)
    return 0


def register(sub) -> None:
    """Add ``import`` to the subparsers ``sub``."""
    s = add_part_command(sub, "import", "write the part file (YAML) of a DXF or SVG drawing, to edit", _cmd_import)
    s.add_argument("-o", "--output", help="part file to write (.yaml); default: print it")
    s.add_argument("--handle", metavar="H", help="DXF: the part is the loop through the entity with this handle, "
                   "the loops inside it its holes (a part inside a drawing frame or on a nesting sheet)")
    s.add_argument("--id", metavar="ID", help="SVG: the part is the element (or the group) with this id")

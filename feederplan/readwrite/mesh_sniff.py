r"""Telling a solid from a planar part: mesh files by suffix or content, part files by a ``solid:`` key.

Cheap (the first 64 KB of a file, no parsing), so that ``solve`` and the
planar readers can ask it before reading anything; the solids themselves are
read by :mod:`feederplan.readwrite.solid_file`.

Examples
--------
>>> import os, tempfile
>>> path = os.path.join(tempfile.mkdtemp(), "part.yaml")
>>> with open(path, "w") as f:
...     _ = f.write("name: bracket\nsolid: {stl: bracket.stl}\n")
>>> is_solid_file(path), is_solid_file("bracket.STL")
(True, True)
"""

from __future__ import annotations

import os
import re
from typing import Optional

__all__ = ["SOLID_SUFFIXES", "is_solid_file", "sniff_mesh"]

#: The mesh files read, by suffix.
SOLID_SUFFIXES = (".stl", ".obj", ".ply", ".3mf", ".step", ".stp")
_SOLID_KEY = re.compile(rb"^solid[ \t]*:", re.M)


def sniff_mesh(head: bytes, size: int) -> Optional[str]:
    """The format of a solid from its first bytes and its size: "stl" (binary by size, or ASCII), "ply", "step",
    or None."""
    if len(head) >= 84 and size == 84 + 50 * int.from_bytes(head[80:84], "little"):
        return "stl"
    low = head.lstrip()[:200].lower()
    if low.startswith(b"solid") and b"facet" in head.lower():
        return "stl"
    if head.startswith(b"ply\n") or head.startswith(b"ply\r\n"):
        return "ply"
    if head.lstrip().startswith(b"ISO-10303-21"):
        return "step"
    return None


def is_solid_file(path) -> bool:
    """True for a mesh file (by suffix or content) or a part file with a top-level ``solid:`` key.

    Cheap: reads the first 64 KB, parses nothing.
    """
    path = os.fspath(path)
    if os.path.splitext(path)[1].lower() in SOLID_SUFFIXES:
        return True
    try:
        size = os.path.getsize(path)
        with open(path, "rb") as fh:
            head = fh.read(1 << 16)
    except OSError:
        return False
    return sniff_mesh(head, size) is not None or bool(_SOLID_KEY.search(head))

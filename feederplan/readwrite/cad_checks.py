"""Limits, units and file checks shared by the CAD readers.

Both readers (:mod:`feederplan.readwrite.dxf`, :mod:`feederplan.readwrite.svg`)
first check the file with :func:`_check_file` (it is there, not a directory,
not empty, not larger than :data:`MAX_CAD_BYTES`), read at most
:data:`MAX_ENTITIES` pieces, convert lengths with the part file's units in
millimetres (``_MM``) and quote a library's error by its first line
(:func:`_first_line`).

Examples
--------
>>> _check_file("no-such-drawing.dxf", "part.yaml: outline.dxf")
Traceback (most recent call last):
...
feederplan.errors.ConfigError: part.yaml: outline.dxf: no such file
"""

from __future__ import annotations

import os

from ..errors import ConfigError

__all__ = ["MAX_CAD_BYTES", "MAX_ENTITIES"]

#: Larger CAD files are not parts.
MAX_CAD_BYTES = 32 << 20
#: Most drawing entities (pieces) read from one file.
MAX_ENTITIES = 20_000

# millimetres per unit of the part file
_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "um": 1e-3}


def _first_line(err) -> str:
    text = str(err).strip().splitlines()
    return (text[0] if text else type(err).__name__)[:120]


def _check_file(path, where):
    path = os.fspath(path)
    if not os.path.exists(path):
        raise ConfigError(f"{where}: no such file")
    if os.path.isdir(path):
        raise ConfigError(f"{where}: expected a CAD file, got a directory")
    size = os.path.getsize(path)
    if size > MAX_CAD_BYTES:
        raise ConfigError(f"{where}: file too large to be a part ({size} bytes; expected at most {MAX_CAD_BYTES})")
    if size == 0:
        raise ConfigError(f"{where}: expected a drawing, got an empty file")

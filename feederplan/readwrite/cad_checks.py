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
import re

from ..errors import ConfigError

__all__ = ["MAX_CAD_BYTES", "MAX_ENTITIES", "SNIFF_BYTES", "sniff_file", "describe_kind", "dwg_error"]

#: Larger CAD files are not parts.
MAX_CAD_BYTES = 32 << 20
#: Most drawing entities (pieces) read from one file.
MAX_ENTITIES = 20_000

#: Bytes read from the start of a file to tell what it is (an SVG's <svg> element may follow a long
#: comment or doctype).
SNIFF_BYTES = 1 << 16

_BOM = b"\xef\xbb\xbf"
# DXF text: optional 999 comments, then group code 0 and SECTION, each on its own line
_DXF_TEXT = re.compile(rb"^\s*(?:999[ \t]*\r?\n[^\n]*\n\s*)*0[ \t]*\r?\n[ \t]*SECTION[ \t]*\r?$", re.M)
_SVG_ROOT = re.compile(rb"<(?:[A-Za-z_][\w.-]*:)?svg[\s>/]")
_DESCRIPTIONS = {"dwg": "a DWG drawing", "dxf": "a DXF drawing", "svg": "an SVG drawing",
                 "xml": "an XML file without an <svg> element", "binary": "binary data", "text": "a text file",
                 "empty": "an empty file"}


def sniff_file(path) -> str:
    r"""What a file is, from its first bytes, whatever its name.

    Returns
    -------
    str
        ``"dwg"`` (starts with ``AC10``), ``"dxf"`` (``AutoCAD Binary DXF``, or
        text whose first group is ``0`` / ``SECTION``, after a byte-order mark,
        spaces, CRLF or ``999`` comments), ``"svg"`` (XML with an ``<svg``
        element), ``"xml"`` (other XML), ``"binary"`` (NUL bytes or no UTF-8),
        ``"empty"``, or ``"text"`` (anything else: a part file is YAML text).

    Raises
    ------
    ConfigError
        The file cannot be opened.

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "part.txt")
    >>> with open(path, "wb") as f:
    ...     _ = f.write(b"\xef\xbb\xbf  0\r\nSECTION\r\n  2\r\nHEADER\r\n")
    >>> sniff_file(path)
    'dxf'
    """
    try:
        with open(path, "rb") as fh:
            head = fh.read(SNIFF_BYTES)
    except OSError as err:
        raise ConfigError(f"{os.fspath(path)}: cannot read file ({err.strerror or err})") from None
    if not head.strip():
        return "empty"
    if head.startswith(b"AC10") or head.startswith(b"AC1.") or head.startswith(b"AC2."):
        return "dwg"
    if head.startswith(b"AutoCAD Binary DXF"):
        return "dxf"
    body = head[len(_BOM):] if head.startswith(_BOM) else head
    if b"\x00" in body:
        return "binary"
    if _DXF_TEXT.match(body):
        return "dxf"
    start = body.lstrip()
    if start.startswith(b"<"):
        return "svg" if _SVG_ROOT.search(body) else "xml"
    try:
        body.decode("utf-8")
    except UnicodeDecodeError as err:
        if err.start < len(body) - 4:      # not just a character cut by the head's end
            return "binary"
    return "text"


def describe_kind(kind: str) -> str:
    """The words for a kind of :func:`sniff_file`, e.g. ``"a DWG drawing"``."""
    return _DESCRIPTIONS.get(kind, kind)


def dwg_error(where) -> ConfigError:
    """The one line for a DWG file given as a part."""
    return ConfigError(f"{where}: this is a DWG drawing: export it as DXF (R12 or later) and give that")


# millimetres per unit of the part file
_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "um": 1e-3}


def _first_line(err) -> str:
    text = str(err).strip().splitlines()
    return (text[0] if text else type(err).__name__)[:120]


def check_path(path, where: str, kind: str) -> int:
    """The size (bytes) of the file at ``path``, or a one-line ConfigError: no such file, or a
    directory where ``kind`` ("a CAD file", "a mesh file") was expected. Shared by the readers.

    >>> check_path(".", "part.yaml: solid.stl", "a mesh file")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: part.yaml: solid.stl: expected a mesh file, got a directory
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise ConfigError(f"{where}: no such file")
    if os.path.isdir(path):
        raise ConfigError(f"{where}: expected {kind}, got a directory")
    return os.path.getsize(path)


def _check_file(path, where):
    path = os.fspath(path)
    size = check_path(path, where, "a CAD file")
    if size > MAX_CAD_BYTES:
        raise ConfigError(f"{where}: file too large to be a part ({size} bytes; expected at most {MAX_CAD_BYTES})")
    if size == 0:
        raise ConfigError(f"{where}: expected a drawing, got an empty file")

"""Damaged drawings and part files never give a traceback.

Seeded mutations (cut short at a random byte, random bytes flipped, random lines dropped or
doubled) of the bundled drawings (bracket.dxf, cam.svg) and of a YAML part file, each read
with ``load_part_file``: it either gives a part or a one-line :class:`FeederplanError`.
"""

import random
from pathlib import Path

import pytest

from feederplan.errors import FeederplanError
from feederplan.readwrite.config import load_part_file

ROOT = Path(__file__).resolve().parents[1]
PARTS = ROOT / "configs" / "parts"
#: Mutations per file and kind: 4 kinds x 3 files x MUTATIONS files read.
MUTATIONS = 80
SOURCES = {"bracket.dxf": PARTS / "bracket.dxf", "cam.svg": PARTS / "cam.svg",
           "l-bracket.yaml": PARTS / "l-bracket.yaml"}


def _truncate(data, rng):
    return data[:rng.randrange(0, len(data))]


def _flip(data, rng):
    out = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        out[rng.randrange(len(out))] = rng.randrange(256)
    return bytes(out)


def _drop_lines(data, rng):
    lines = data.splitlines(keepends=True)
    for _ in range(rng.randint(1, 6)):
        if len(lines) > 1:
            del lines[rng.randrange(len(lines))]
    return b"".join(lines)


def _duplicate_lines(data, rng):
    lines = data.splitlines(keepends=True)
    for _ in range(rng.randint(1, 6)):
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
    return b"".join(lines)


MUTATORS = {"truncate": _truncate, "flip": _flip, "drop": _drop_lines, "duplicate": _duplicate_lines}


def check_one(path):
    """Read `path`: a part, or a one-line FeederplanError; anything else fails the test."""
    try:
        load_part_file(path)
    except FeederplanError as err:
        text = str(err)
        assert text and "\n" not in text, f"{path}: a message of {text.count(chr(10)) + 1} lines: {text!r}"


@pytest.mark.parametrize("mutation", sorted(MUTATORS))
@pytest.mark.parametrize("name", sorted(SOURCES))
def test_damaged_files_give_one_line_errors(tmp_path, name, mutation):
    data = SOURCES[name].read_bytes()
    rng = random.Random(f"{name}/{mutation}")
    for k in range(MUTATIONS):
        path = tmp_path / f"{k}-{name}"
        path.write_bytes(MUTATORS[mutation](data, rng))
        check_one(path)


def test_cut_short_in_the_header(tmp_path):
    # the header of a DXF cut short gave StopIteration from ezdxf's reader
    data = (PARTS / "bracket.dxf").read_bytes()
    head = data.index(b"ENDSEC")
    for cut in range(0, head, max(1, head // 40)):
        path = tmp_path / "cut.dxf"
        path.write_bytes(data[:cut])
        check_one(path)

"""Fixtures shared by the tests (the values behind them live in ``shared.py`` and
``polygons.py``, importable at collection time too).

- ``parts_dir``: the bundled parts' folder, configs/parts.
- ``bundled_part(name)`` / ``bundled_part_file(name)``: a bundled part by name
  ("l-bracket"), as a Part or as its PartFile (with its friction and feeder).
- ``rect``: the 2 x 1 rectangle of docs/mechanics.md as a Part (name
  "rectangle", units "cm"); ``rect_vertices``: its raw vertex list (a fresh copy).
- ``random_polygon(n, seed, kind="star")``: vertices of a seeded random polygon,
  "convex" or "star" (usually concave); ``seed`` may be a ``np.random.Generator``.
- ``write_part(text, name="part.yaml")``: writes a part file into ``tmp_path``.
- ``run_cli(argv)``: calls ``feederplan.cli.main.main`` on ``argv`` (anything
  ``str()`` takes); returns (exit code, stdout, stderr).
"""

from __future__ import annotations

import copy

import polygons
import pytest
import shared


@pytest.fixture(scope="session")
def parts_dir():
    """The folder of the bundled parts (configs/parts)."""
    return shared.PARTS


@pytest.fixture(scope="session")
def bundled_part():
    """``bundled_part(name)``: the Part of a bundled part file, read afresh each call."""
    return shared.bundled_part


@pytest.fixture(scope="session")
def bundled_part_file():
    """``bundled_part_file(name)``: the PartFile of a bundled part, read afresh each call."""
    return shared.bundled_part_file


@pytest.fixture
def rect_vertices():
    """The 2 x 1 rectangle's vertices ``[[0, 0], [2, 0], [2, 1], [0, 1]]`` (a copy to edit)."""
    return copy.deepcopy(shared.RECT_VERTICES)


@pytest.fixture(scope="module")
def rect():
    """The 2 x 1 rectangle as a Part, name "rectangle", units "cm" (one per test module)."""
    return shared.rect_part(name="rectangle", units="cm")


@pytest.fixture(scope="session")
def random_polygon():
    """``random_polygon(n, seed, kind="star")``: (n, 2) vertices of a seeded random polygon,
    ``kind`` "convex" or "star" (see ``polygons.random_polygon``)."""
    return polygons.random_polygon


@pytest.fixture
def write_part(tmp_path):
    """``write_part(text, name="part.yaml")``: write a part file into ``tmp_path``; returns its path."""
    def write(text, name="part.yaml"):
        return shared.write_text_file(tmp_path, text, name)
    return write


@pytest.fixture
def run_cli(capsys):
    """``run_cli(argv)``: ``main([str(a) for a in argv])``, then (exit code, stdout, stderr).

    ``main`` returns the exit code itself (argparse's exits included), so a
    ``SystemExit`` escaping it fails the test."""
    from feederplan.cli.main import main

    def run(argv):
        code = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return code, out, err
    return run

"""Damaged mesh files never give a traceback.

As tests/test_fuzz_readers.py does for the CAD readers: seeded mutations (cut short at a random
byte, random bytes flipped, random lines dropped or doubled) of the bundled binary STL and of an
ASCII STL, an OBJ and a PLY of the same bracket, each read with ``load_solid_file`` and its
stable poses found: either a solid with poses or a one-line :class:`FeederplanError`.
"""

import random
from pathlib import Path

import pytest
from test_fuzz_readers import MUTATORS

from feederplan.errors import FeederplanError
from feederplan.mechanics.poses import stable_poses
from feederplan.readwrite.solid_file import load_solid_file

trimesh = pytest.importorskip("trimesh")

ROOT = Path(__file__).resolve().parents[1]
BUNDLED = ROOT / "configs" / "parts" / "l-bracket.stl"
#: Mutations per file and kind.
MUTATIONS = 25


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    d = tmp_path_factory.mktemp("meshes")
    mesh = trimesh.load(BUNDLED, force="mesh")
    out = {"binary.stl": BUNDLED.read_bytes()}
    for name, kind in (("ascii.stl", "stl_ascii"), ("bracket.obj", "obj"), ("bracket.ply", "ply")):
        path = d / name
        mesh.export(path, file_type=kind) if kind != "ply" else mesh.export(path, encoding="ascii")
        out[name] = path.read_bytes()
    return out


def check_one(path):
    """Read `path` and find its poses: a result, or a one-line FeederplanError; anything else fails the test."""
    try:
        stable_poses(load_solid_file(path).solid)
    except FeederplanError as err:
        text = str(err)
        assert text and "\n" not in text, f"{path}: a message of {text.count(chr(10)) + 1} lines: {text!r}"


@pytest.mark.parametrize("mutation", sorted(MUTATORS))
@pytest.mark.parametrize("name", ["binary.stl", "ascii.stl", "bracket.obj", "bracket.ply"])
def test_damaged_meshes_give_one_line_errors(tmp_path, sources, name, mutation):
    data = sources[name]
    rng = random.Random(f"{name}/{mutation}")
    for k in range(MUTATIONS):
        path = tmp_path / f"{k}-{name}"
        path.write_bytes(MUTATORS[mutation](data, rng))
        check_one(path)


#: Mutations per kind of a STEP file (each read in a child process: Open CASCADE crashes on some).
STEP_MUTATIONS = 3


@pytest.mark.parametrize("mutation", sorted(MUTATORS))
def test_damaged_step_files_give_one_line_errors(tmp_path, mutation):
    pytest.importorskip("OCP")
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox
    from OCP.STEPControl import STEPControl_AsIs, STEPControl_Writer

    source = tmp_path / "box.step"
    writer = STEPControl_Writer()
    writer.Transfer(BRepPrimAPI_MakeBox(30.0, 20.0, 10.0).Shape(), STEPControl_AsIs)
    writer.Write(str(source))
    data = source.read_bytes()
    rng = random.Random(f"step/{mutation}")
    for k in range(STEP_MUTATIONS):
        path = tmp_path / f"{k}.step"
        path.write_bytes(MUTATORS[mutation](data, rng))
        check_one(path)

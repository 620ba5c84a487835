"""Solids: reading meshes, stable poses and their odds, silhouettes, toppling, a plan per pose, the CLI.

The solids are made here with trimesh (a 30 x 20 x 10 block, an extruded
L-bracket, a hexagonal prism, a cylinder with a flat) and with
feederplan.geometry.solid's own prism meshes; odds are checked against closed
forms where they exist and against the sampled Gauss sphere elsewhere.
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from feederplan.errors import ConfigError, GeometryError
from feederplan.geometry.part import make_part
from feederplan.geometry.solid import belt_rotation, box_mesh, hull_facets, make_solid, prism_mesh, silhouette
from feederplan.geometry.tolerance import Tolerance
from feederplan.mechanics.friction import Friction
from feederplan.mechanics.poses import sampled_odds, stable_poses
from feederplan.mechanics.toppling import topple_height
from feederplan.planning.solids import plan_solid, pose_part
from feederplan.planning.solver import solve

trimesh = pytest.importorskip("trimesh")

ROOT = Path(__file__).resolve().parents[1]
BUNDLED_STL = ROOT / "configs" / "parts" / "l-bracket.stl"
L_OUTLINE = [[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]]
STARTS = ["--starts", "1000"]


def face_odds(a, b, c):
    """A box's face with half sides a, b at distance c from the centre: its share of the sphere."""
    return 4 * np.arctan(a * b / (c * np.sqrt(a * a + b * b + c * c))) / (4 * np.pi)


def block_mesh():
    m = trimesh.creation.box([30, 20, 10])
    m.apply_translation([15, 10, 5])
    return m


def extruded(polygon, height):
    # trimesh.creation.extrude_polygon needs a triangulation engine (mapbox-earcut): our own prism instead
    return trimesh.Trimesh(*prism_mesh(polygon, height))


def hexagon_mesh():
    t = np.radians(np.arange(6) * 60)
    return trimesh.Trimesh(*prism_mesh(np.c_[10 * np.cos(t), 10 * np.sin(t)], 8))


def flat_cylinder_mesh(sections=64):
    t = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    pts = np.c_[10 * np.cos(t), 10 * np.sin(t)]
    pts = pts[pts[:, 1] > -7]
    return trimesh.Trimesh(*prism_mesh(pts, 25))


def solid_of(mesh, **kw):
    return make_solid(mesh.vertices, mesh.faces, **kw)


# ---------------------------------------------------------------------------
# Geometry: mass properties, hull facets, silhouettes
# ---------------------------------------------------------------------------

def test_block_mass_properties_and_facets():
    s = solid_of(block_mesh())
    assert s.volume == pytest.approx(6000)
    np.testing.assert_allclose(s.com, [15, 10, 5], atol=1e-12)
    hull = hull_facets(s)
    assert len(hull) == 6 and all(len(f.polygon) == 4 for f in hull)     # 12 triangles merged in pairs


def test_volume_centroid_of_the_l_bracket_matches_its_area_centroid():
    s = solid_of(extruded(L_OUTLINE, 8))
    np.testing.assert_allclose(s.com, [12.5, 7.5, 4], atol=1e-9)
    assert s.volume == pytest.approx(400 * 8)


def test_inward_mesh_is_flipped_with_a_warning():
    v, f = box_mesh(3, 2, 1)
    s = make_solid(v, f[:, ::-1], where="x.stl")
    assert s.volume == pytest.approx(6) and s.warnings == ("x.stl: the triangles faced inwards (their normals are flipped)",)


@pytest.mark.parametrize("damage, match", [
    (lambda v, f: (v, f[:-2]), "expected a closed \\(watertight\\) surface, got 6 open edges"),
    (lambda v, f: (v, np.r_[f[:-1], f[-1:, ::-1]]), "expected triangles wound consistently"),
    (lambda v, f: (v * [1, 1, 0], f), "positive volume"),
    (lambda v, f: (v[:0], f[:0]), "expected a triangle mesh, got 0 triangles"),
    (lambda v, f: (np.where(v == 1, np.nan, v), f), "finite coordinates"),
])
def test_bad_meshes_are_refused(damage, match):
    v, f = box_mesh(2, 2, 1)
    with pytest.raises(GeometryError, match=match):
        make_solid(*damage(v, f))


def test_com_outside_the_hull_is_refused():
    with pytest.raises(GeometryError, match="com: expected a centre of mass strictly inside the convex hull"):
        make_solid(*box_mesh(2, 2, 2), com=[1, 1, 3])


def test_silhouette_of_the_block_on_each_face():
    s = solid_of(block_mesh())
    areas = sorted(round(silhouette(s, p.rotation).area, 9) for p in stable_poses(s))
    assert areas == [200, 200, 300, 300, 600, 600]


def test_silhouette_keeps_through_holes_and_is_clipped_at_the_fence_height():
    t = np.linspace(0, 2 * np.pi, 32, endpoint=False)
    hole = np.c_[20 + 3 * np.cos(t), 5 + 3 * np.sin(t)]
    s = make_solid(*prism_mesh(L_OUTLINE, 8, holes=[hole]))
    flat = silhouette(s, belt_rotation([0, 0, -1]))
    assert len(flat.interiors) == 1
    assert flat.area == pytest.approx(400 - 16 * 9 * np.sin(2 * np.pi / 32), rel=1e-9)
    # standing on the foot's end (x = 30 face): a 20 x 8 shadow; a fence 5 high sees the foot only: 10 x 8
    side = belt_rotation([1, 0, 0])
    assert silhouette(s, side).area == pytest.approx(160)
    assert silhouette(s, side, height=5).area == pytest.approx(80)


def test_a_slice_in_pieces_is_planned_on_their_hull():
    # the L-bracket on its diagonal hull facet touches the belt with the ends of its two arms: a fence
    # 3 high sees two pieces, and a straight fence touches only their convex hull
    s = solid_of(extruded(L_OUTLINE, 8))
    pose = next(p for p in stable_poses(s) if p.normal[0] > 0.4 and p.normal[1] > 0.8)
    with pytest.raises(GeometryError, match="got a shadow of 2 separate pieces"):
        silhouette(s, pose.rotation, height=3)
    part = pose_part(s, pose, fence_height=3)
    assert len(part.outline) == len(part.hull) == 4
    pieces = silhouette(s, pose.rotation, height=3, pieces=True)
    assert pieces.geom_type == "MultiPolygon" and pieces.area == pytest.approx(120)    # two 8 x 7.5 pieces
    assert part.area == pytest.approx(pieces.convex_hull.area)


def test_two_bodies_are_refused():
    a, b = block_mesh(), block_mesh()
    b.apply_translation([100, 0, 0])
    s = solid_of(trimesh.util.concatenate([a, b]))
    with pytest.raises(GeometryError, match="expected one solid body, got a shadow of 2 separate pieces"):
        silhouette(s, belt_rotation([0, 0, -1]))


# ---------------------------------------------------------------------------
# Poses and odds
# ---------------------------------------------------------------------------

def test_block_odds_are_the_faces_solid_angles():
    poses = stable_poses(solid_of(block_mesh()))
    assert len(poses) == 6
    for p in poses:
        axis = int(np.argmax(np.abs(p.normal)))
        want = {2: face_odds(15, 10, 5), 1: face_odds(15, 5, 10), 0: face_odds(10, 5, 15)}[axis]
        assert p.probability == pytest.approx(want, abs=1e-12)
    assert sum(p.probability for p in poses) == pytest.approx(1, abs=1e-12)
    # tipping margins: atan(distance to the nearest edge / height of the centre of mass)
    margins = sorted(round(np.degrees(p.tipping_margin), 9) for p in poses)
    want = sorted(round(np.degrees(np.arctan2(r, z)), 9) for r, z in [(10, 5)] * 2 + [(5, 10)] * 2 + [(5, 15)] * 2)
    assert margins == want
    assert poses[0].normal.tolist() == [0, 0, -1]       # ties: the face down in the file's frame first


def test_odds_sum_to_one_and_match_the_sampled_gauss_sphere():
    # the L-bracket has a facet that is not a rest (its 10 mm top): it tips onto the diagonal
    s = solid_of(extruded(L_OUTLINE, 8))
    poses = stable_poses(s)
    assert len(poses) == len(hull_facets(s)) - 1
    assert any(len(p.basin) == 2 for p in poses)
    sampled = sampled_odds(s, 200_000)
    for p in poses:
        assert sampled[p.facet] == pytest.approx(p.probability, abs=2e-3)
    assert sum(p.probability for p in poses) == pytest.approx(1, abs=1e-12)


def test_hexagonal_prism_sides_share_alike():
    poses = stable_poses(solid_of(hexagon_mesh()))
    assert len(poses) == 8
    caps = [p for p in poses if abs(p.normal[2]) > 0.5]
    sides = [p for p in poses if abs(p.normal[2]) < 0.5]
    assert len(caps) == 2 and len(sides) == 6
    assert np.ptp([p.probability for p in sides]) < 1e-12
    assert caps[0].probability == pytest.approx(caps[1].probability, abs=1e-12)


def test_odds_do_not_depend_on_rotation_or_scale():
    rng = np.random.default_rng(4)
    base = solid_of(extruded(L_OUTLINE, 8))
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    moved = make_solid(2.5 * base.vertices @ Q.T + [3, -7, 11], base.faces)
    a = sorted(round(p.probability, 10) for p in stable_poses(base))
    b = sorted(round(p.probability, 10) for p in stable_poses(moved))
    assert a == b


def test_cylinder_with_a_flat_rolls_on_its_side():
    s = solid_of(flat_cylinder_mesh())
    sp = plan_solid(s, Friction(0.3), n_starts=1000)
    flat = [pp for pp in sp.poses if pp.pose.normal[1] < -0.99]
    caps = [pp for pp in sp.poses if abs(pp.pose.normal[2]) > 0.99]
    assert len(flat) == 1 and flat[0].plan is not None
    assert len(caps) == 1 and len(caps[0].pose.alike) == 1 and caps[0].plan is not None    # the two ends alike
    rolling = [pp for pp in sp.poses if pp.reason.startswith("rolls")]
    assert rolling and all(np.degrees(pp.pose.tipping_margin) < 1 for pp in rolling)
    assert sum(pp.pose.probability for pp in sp.poses) == pytest.approx(1)


# ---------------------------------------------------------------------------
# Toppling
# ---------------------------------------------------------------------------

def test_toppling_height_closed_form():
    sq = np.array([[0, 0], [30, 0], [30, 10], [0, 10]], float)      # the block on its 30 x 10 face
    for mu_f, mu_s in [(0, 0.5), (0.3, 0.5), (0.5, 1.0)]:
        t = topple_height(sq, sq, [15, 5], mu_fence=mu_f, mu_support=mu_s, credit_fence_friction=True)
        assert t.max_height == pytest.approx(5 / mu_s + mu_f * 5)
        assert topple_height(sq, sq, [15, 5], mu_fence=mu_f, mu_support=mu_s).max_height == pytest.approx(5 / mu_s)
    assert topple_height(sq, sq, [15, 5], mu_fence=0.3, mu_support=0).max_height == np.inf
    # a fence that wedges the part (mu_s mu_f >= 1): any contact above mu_f (d_far + d_fence) may tip it
    assert topple_height(sq, sq, [15, 5], mu_fence=1.0, mu_support=2.0,
                         credit_fence_friction=True).max_height == pytest.approx(10)
    assert topple_height(sq, sq, [15, 5], mu_fence=1.0, mu_support=2.0).max_height == pytest.approx(2.5)
    # an overhang behind the support: the fence touches farther back, its friction helps more
    shadow = np.array([[-10, 0], [30, 0], [30, 10], [-10, 10]], float)
    assert topple_height(sq, shadow, [15, 5], mu_fence=0.3, mu_support=0.5,
                         credit_fence_friction=True).max_height == pytest.approx(11.5)


def test_standing_block_warns_of_toppling_in_the_report(run_cli, tmp_path):
    stl = tmp_path / "block.stl"
    block_mesh().export(stl)
    code, out, err = run_cli(["solve", stl, "--mu", "0.3", *STARTS])
    assert code == 0, err
    assert "warning: pose 3: a fence 30 mm high may topple it (keep the fence contact below 10 mm" in out
    code, out, err = run_cli(["solve", stl, "--mu", "0.3", "--fence-height", "9", *STARTS])
    assert code == 0 and "may topple" not in out


# ---------------------------------------------------------------------------
# A plan per pose: the same as the planar plan of the same silhouette
# ---------------------------------------------------------------------------

def _same_plan(a, b):
    assert a.length == b.length
    for sa, sb in zip(a.steps, b.steps):
        assert sa.alpha == pytest.approx(sb.alpha, abs=1e-9) and sa.delta == pytest.approx(sb.delta, abs=1e-9)
    assert a.final == pytest.approx(b.final, abs=1e-9)


def test_block_on_its_large_face_is_planned_as_the_30_x_20_rectangle():
    s = solid_of(block_mesh())
    tol = Tolerance(0.03, 0.03)
    sp = plan_solid(s, Friction(0.3), tolerance=tol, n_starts=1000)
    down = sp.poses[0]
    assert [n.tolist() for n in down.pose.alike] == [[0, 0, 1]]
    assert down.pose.normal.tolist() == [0, 0, -1]
    rect = make_part([[0, 0], [30, 0], [30, 20], [0, 20]])
    _same_plan(down.plan, solve(rect, Friction(0.3), n_starts=1000, tolerance=tol))
    assert down.plan.verification.proof.ok


def test_l_bracket_on_its_face_is_planned_as_the_l():
    s = solid_of(extruded(L_OUTLINE, 8))
    tol = Tolerance(0.03, 0.03)
    sp = plan_solid(s, Friction(0.3), tolerance=tol, n_starts=1000)
    face = next(pp for pp in sp.poses if pp.pose.normal[2] < -0.99)
    planar = make_part(L_OUTLINE, com=[12.5, 7.5])
    _same_plan(face.plan, solve(planar, Friction(0.3), n_starts=1000, tolerance=tol))
    np.testing.assert_allclose(face.part.com, [12.5, 7.5], atol=1e-9)


def test_pose_part_carries_the_projected_com_and_holes():
    s = make_solid(*prism_mesh(L_OUTLINE, 8, holes=[[[18, 3], [22, 3], [22, 7], [18, 7]]]))
    pose = next(p for p in stable_poses(s) if p.normal[2] < -0.99)
    part = pose_part(s, pose)
    assert len(part.holes) == 1
    np.testing.assert_allclose(part.com, s.com[:2], atol=1e-9)
    assert part.area == pytest.approx(400 - 16)


def test_what_the_target_fences_do_to_the_other_poses():
    # the block upside down is the same rectangle: the target's plan orients it too
    sp = plan_solid(solid_of(block_mesh()), Friction(0.3), n_starts=1000, merge=False)
    assert sp.under_target[0] is None and len(sp.under_target[1]) == 1
    # the L-bracket upside down is the mirrored L: the L's plan leaves it in two orientations
    sp = plan_solid(solid_of(extruded(L_OUTLINE, 8)), Friction(0.3), n_starts=1000)
    flipped = next(i for i, pp in enumerate(sp.poses) if pp.pose.normal[2] > 0.99)
    assert sp.poses[sp.target].pose.normal[2] < -0.99
    assert len(sp.under_target[flipped]) == 2


def test_target_share_and_pose_choice():
    s = solid_of(block_mesh())
    sp = plan_solid(s, Friction(0.3), n_starts=1000, merge=False)
    assert sp.target == 0 and sp.target_share == pytest.approx(face_odds(15, 10, 5))
    sp3 = plan_solid(s, Friction(0.3), n_starts=1000, target=2, merge=False)
    assert sp3.target_share == pytest.approx(face_odds(15, 5, 10))
    with pytest.raises(ConfigError, match="--pose: expected a pose from 1 to 6, got 9"):
        plan_solid(s, Friction(0.3), n_starts=1000, target=8, merge=False)
    # the faces alike merged: the plan orients both, so the share doubles
    merged = plan_solid(s, Friction(0.3), n_starts=1000)
    assert len(merged.poses) == 3 and merged.target_share == pytest.approx(2 * face_odds(15, 10, 5))


def test_poses_alike_under_symmetry():
    from feederplan.mechanics.poses import merge_alike

    hexagon = solid_of(hexagon_mesh())
    merged = merge_alike(hexagon, stable_poses(hexagon))
    assert [len(p.alike) for p in merged] == [1, 5]
    assert sum(p.probability for p in merged) == pytest.approx(1)
    # the L-bracket upside down is its mirror image, not alike: nothing merges
    bracket = solid_of(extruded(L_OUTLINE, 8))
    assert len(merge_alike(bracket, stable_poses(bracket))) == len(stable_poses(bracket))
    # a centre of mass off the symmetry: the block's faces are no longer alike
    off = make_solid(*box_mesh(30, 20, 10), com=[15, 10, 4])
    # (a half turn about the vertical through it keeps the sides alike in pairs; the top and bottom differ)
    assert len(merge_alike(off, stable_poses(off))) == 4


# ---------------------------------------------------------------------------
# Reading solids
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("suffix", [".stl", ".obj", ".ply", ".3mf"])
def test_every_mesh_format_reads_the_same_solid(tmp_path, suffix):
    from feederplan.readwrite.solid_file import load_solid_file

    path = tmp_path / f"block{suffix}"
    block_mesh().export(path)
    sf = load_solid_file(path)
    assert sf.solid.volume == pytest.approx(6000)
    assert [round(p.probability, 9) for p in stable_poses(sf.solid)] == \
        [round(face_odds(*x), 9) for x in [(15, 10, 5)] * 2 + [(15, 5, 10)] * 2 + [(10, 5, 15)] * 2]
    assert sf.solid.units == "mm"


@pytest.mark.parametrize("encoding", ["binary", "ascii"])
def test_the_numpy_stl_reader_agrees_with_trimesh(tmp_path, encoding):
    from feederplan.readwrite.solid_file import read_stl

    path = tmp_path / "b.stl"
    path.write_bytes(trimesh.exchange.stl.export_stl(BUNDLED_MESH()) if encoding == "binary"
                     else trimesh.exchange.stl.export_stl_ascii(BUNDLED_MESH()).encode())
    v, f = read_stl(path, where="b.stl")
    theirs = trimesh.load(path, force="mesh")
    assert len(v) == len(theirs.vertices) and len(f) == len(theirs.faces)
    assert make_solid(v, f).volume == pytest.approx(theirs.volume, rel=1e-6)


def BUNDLED_MESH():
    return trimesh.load(BUNDLED_STL, force="mesh")


def test_a_part_file_names_a_solid(tmp_path, write_part):
    from feederplan.readwrite.solid_file import load_solid_file

    block_mesh().export(tmp_path / "b.stl")
    part = write_part("name: plate\nunits: cm\nsolid: {stl: b.stl}\ndensity: 2700\ncom: [15, 10, 4]\n"
                      "tolerance: 0.05\nfence_height: 6\nfriction: {mu: [0.2, 0.4], support_mu: 0.8}\n"
                      "feeder: {model: conveyor}\n")
    sf = load_solid_file(part)
    assert sf.solid.name == "plate" and sf.solid.units == "cm"
    assert sf.solid.com.tolist() == [15, 10, 4] and sf.solid.com_given
    assert sf.solid.mass == pytest.approx(2700 * 6000e-6)          # kg/m^3 x cm^3
    assert sf.fence_height == 6 and sf.support_mu == 0.8 and sf.tolerance == (0.05, None)
    assert (sf.friction.mu_lo, sf.friction.mu_hi) == (0.2, 0.4) and sf.feeder.model == "conveyor"


@pytest.mark.parametrize("text, match", [
    ("solid: {stl: b.stl}\nmas: 1\n", "unknown key 'mas' \\(did you mean 'mass'\\?\\)"),
    ("solid: {stlx: b.stl}\n", "solid: unknown key 'stlx' \\(did you mean 'stl'\\?\\)"),
    ("solid: {stl: b.stl, obj: b.obj}\n", "solid: expected exactly one of"),
    ("solid: b.stl\n", "solid: expected a mapping with one of 'stl', 'obj', 'ply', '3mf'"),
    ("solid: {stl: b.stl}\ncom: [1, 2]\n", "com: expected a point \\[x, y, z\\], got \\[1, 2\\]"),
    ("solid: {stl: b.stl}\nmass: 1\ndensity: 2\n", "expected mass or density, got both"),
    ("solid: {stl: b.stl}\nfriction: {mu: 0.3, support: 1}\n", "unknown key 'support' \\(did you mean 'support_mu'\\?\\)"),
    ("solid: {stl: b.stl}\nfence_height: -1\n", "fence_height: expected a number > 0, got -1"),
    ("solid: {stl: none.stl}\n", "solid.stl: none.stl: no such file"),
    ("solid: {stl: b.stl}\nunits: mms\n", "units: expected one of .*did you mean 'mm'"),
])
def test_bad_solid_part_files(tmp_path, write_part, text, match):
    from feederplan.readwrite.solid_file import load_solid_file

    block_mesh().export(tmp_path / "b.stl")
    with pytest.raises(ConfigError, match=match):
        load_solid_file(write_part(text))


def test_a_solid_in_metres_given_as_mm_is_warned_about(tmp_path):
    from feederplan.readwrite.solid_file import load_solid_file

    m = block_mesh()
    m.apply_scale(1e-3)
    m.export(tmp_path / "tiny.stl")
    sf = load_solid_file(tmp_path / "tiny.stl")
    assert any("the solid is 0.03 mm across: is the mesh in other units?" in w for w in sf.warnings)


BAD_FILES = {
    "empty.stl": b"",
    "garbage.stl": b"\x00\x01garbage" * 50,
    "text.stl": b"this is not a mesh\n",
    "open.stl": None,       # a box with a face missing
    "inside-out-half.obj": None,
    "cut.stl": None,        # a binary STL cut short
    "empty.obj": b"# nothing\n",
    "bad.ply": b"ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n",
    "bad.3mf": b"PK\x03\x04 not a zip",
}


def _bad_file(tmp_path, name):
    path = tmp_path / name
    data = BAD_FILES[name]
    if name == "open.stl":
        m = block_mesh()
        trimesh.Trimesh(m.vertices, m.faces[:-1]).export(path)
    elif name == "inside-out-half.obj":
        m = block_mesh()
        f = m.faces.copy()
        f[:6] = f[:6, ::-1]
        trimesh.Trimesh(m.vertices, f, process=False).export(path)
    elif name == "cut.stl":
        path.write_bytes(BUNDLED_STL.read_bytes()[:3000])
    else:
        path.write_bytes(data)
    return path


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_bad_solid_files_give_one_line_and_exit_2(run_cli, tmp_path, name):
    path = _bad_file(tmp_path, name)
    code, out, err = run_cli(["solve", path, *STARTS])
    assert code == 2, (out, err)
    assert err.startswith(f"feederplan: error: {path}") and err.count("\n") == 1, err
    assert "Traceback" not in err


def test_bad_solid_in_a_subprocess_has_no_traceback(tmp_path):
    path = _bad_file(tmp_path, "open.stl")
    r = subprocess.run([sys.executable, "-m", "feederplan", "solve", str(path), *STARTS], cwd=ROOT,
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "expected a closed (watertight) surface" in r.stderr and r.stderr.count("\n") == 1


# ---------------------------------------------------------------------------
# The command line
# ---------------------------------------------------------------------------

def test_solve_on_the_bundled_stl(run_cli):
    code, out, err = run_cli(["solve", BUNDLED_STL, "--mu", "0.3", *STARTS])
    assert code == 0, err
    assert "solid l-bracket: 216 triangles" in out
    assert "6 stable poses" in out
    assert "target: pose 1 (the likeliest pose with a plan" in out
    assert "share: 33.72% of incoming parts leave in pose 1" in out
    assert out.count("plan for l-bracket pose") == 6


def test_solve_json_on_a_solid(run_cli, tmp_path):
    code, out, err = run_cli(["solve", BUNDLED_STL, "--mu", "0.3", "--json", *STARTS, "-o", tmp_path / "p.json"])
    assert code == 0, err
    d = json.loads(out)
    assert json.loads((tmp_path / "p.json").read_text()) == d
    odds = [round(p["probability"], 12) for p in d["poses"]]
    assert odds == sorted(odds, reverse=True) and sum(odds) == pytest.approx(1)
    first = d["poses"][0]
    assert set(first) >= {"probability", "normal", "tipping_margin_deg", "fence_height", "plan"}
    assert first["normal"] == [0, 0, -1] and first["plan"]["length"] == 3
    assert d["target_pose"] == 1 and d["target_share"] == pytest.approx(first["probability"])
    assert first["under_target_deg"] is None and len(d["poses"][2]["under_target_deg"]) == 1


def test_pose_option_picks_the_target(run_cli):
    code, out, err = run_cli(["solve", BUNDLED_STL, "--mu", "0.3", "--pose", "3", *STARTS])
    assert code == 0, err
    assert "target: pose 3 (picked by --pose)" in out
    code, out, err = run_cli(["solve", BUNDLED_STL, "--mu", "0.3", "--pose", "7", *STARTS])
    assert code == 2 and err == "feederplan: error: --pose: expected a pose from 1 to 6, got 7\n"


def test_solid_options_on_a_planar_part_are_refused(run_cli):
    code, _, err = run_cli(["solve", ROOT / "configs" / "parts" / "rectangle.yaml", "--pose", "2", *STARTS])
    assert code == 2 and "--pose: an option for solids" in err


def test_solve_on_a_polygon_does_not_import_trimesh():
    code = ("import sys; from feederplan.cli.main import main; "
            "main(['solve', 'configs/parts/rectangle.yaml', '--starts', '1000']); "
            "print(*(m in sys.modules for m in ('trimesh', 'scipy', 'feederplan.geometry.solid')))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[-1] == "False False False"


def test_other_commands_say_a_solid_is_for_solve(run_cli):
    code, _, err = run_cli(["show", BUNDLED_STL])
    assert code == 2
    assert err == (f"feederplan: error: {BUNDLED_STL}: expected a planar part (YAML, DXF or SVG), got a solid "
                   "(a 3-D mesh or solid:); 'feederplan solve' plans solids, pose by pose\n")


def _step_file(path, shape):
    from OCP.STEPControl import STEPControl_AsIs, STEPControl_Writer

    writer = STEPControl_Writer()
    writer.Transfer(shape, STEPControl_AsIs)
    writer.Write(str(path))
    return path


def test_a_step_file_is_read_through_open_cascade(tmp_path, run_cli):
    pytest.importorskip("OCP")
    from OCP.BRepPrimAPI import BRepPrimAPI_MakeBox, BRepPrimAPI_MakeCylinder

    from feederplan.readwrite.solid_file import load_solid_file

    box = _step_file(tmp_path / "block.step", BRepPrimAPI_MakeBox(30.0, 20.0, 10.0).Shape())
    s = load_solid_file(box).solid
    assert s.volume == pytest.approx(6000) and s.units == "mm"
    assert sorted(round(p.probability, 9) for p in stable_poses(s)) == \
        sorted(round(face_odds(*x), 9) for x in [(15, 10, 5)] * 2 + [(15, 5, 10)] * 2 + [(10, 5, 15)] * 2)
    # a cylinder: its side tessellated into strips on which it rolls, its ends flat
    cyl = _step_file(tmp_path / "pin.stp", BRepPrimAPI_MakeCylinder(5.0, 30.0).Shape())
    sp = plan_solid(load_solid_file(cyl).solid, Friction(0.3), n_starts=1000)
    assert sp.poses[0].pose.probability > 0.5 and sp.poses[0].reason.startswith("rolls")
    assert any(pp.plan is not None and abs(pp.pose.normal[2]) > 0.99 for pp in sp.poses)
    bad = tmp_path / "bad.step"
    bad.write_text("ISO-10303-21;\nHEADER;\nnonsense\n")
    code, _, err = run_cli(["solve", bad, *STARTS])
    assert code == 2 and err.count("\n") == 1 and "STEP" in err


# ---------------------------------------------------------------------------
# Properties (hypothesis, seeded)
# ---------------------------------------------------------------------------

@settings(max_examples=25, deadline=None, derandomize=True)
@given(st.floats(1, 50), st.floats(1, 50), st.floats(1, 50))
def test_any_box_has_the_closed_form_odds(a, b, c):
    s = make_solid(*box_mesh(a, b, c))
    poses = stable_poses(s)
    assert len(poses) == 6
    half = np.array([a, b, c]) / 2
    for p in poses:
        k = int(np.argmax(np.abs(p.normal)))
        u, v = [half[i] for i in range(3) if i != k]
        assert p.probability == pytest.approx(face_odds(u, v, half[k]), abs=1e-9)


@settings(max_examples=15, deadline=None, derandomize=True)
@given(st.integers(0, 2**32 - 1), st.floats(0.2, 5.0))
def test_odds_and_margins_are_invariant_under_rotation_and_scale(seed, scale):
    rng = np.random.default_rng(seed)
    base = make_solid(*prism_mesh(L_OUTLINE, 8))
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q * np.sign(np.diag(R))
    if np.linalg.det(Q) < 0:
        Q[:, 0] = -Q[:, 0]
    moved = make_solid(scale * base.vertices @ Q.T + rng.normal(size=3) * 10, base.faces)
    key = lambda s: sorted((round(p.probability, 9), round(p.tipping_margin, 9)) for p in stable_poses(s))
    assert key(moved) == key(base)

"""Reading solids: STL, OBJ, PLY and 3MF meshes (through trimesh), given directly or named by a part file.

A mesh file given to ``feederplan solve`` is read with a part file's
defaults; a part file names one with ``solid:``::

    name: bracket
    units: mm                  # optional: mm (default), cm, m, in, um (3MF files carry their own)
    solid: {stl: bracket.stl}  # or obj:, ply:, 3mf:, step: (relative to the part file)
    density: 7800              # optional, kg/m^3: the mass (the quasi-static answers do not depend on it)
    mass: 0.05                 # optional, kg (instead of density)
    com: [x, y, z]             # optional; default the volume centroid (a homogeneous part)
    tolerance: 0.03            # optional, as for a planar part (each pose's outline and CoM)
    com_tolerance: 0.03
    fence_height: 8            # optional: the fences' height above the belt (default: the part's whole height)
    friction:
      mu: 0.3                  # fence friction, a value or [lo, hi]
      support_mu: 0.5          # optional: belt friction, for toppling (default 0.5)
    feeder: {...}              # as for a planar part

The mesh must be closed (watertight), wound consistently (outward
normals: a mesh facing inwards is flipped, with a warning) and of a
plausible size for its units (a warning otherwise). STL files are read
with numpy (:func:`read_stl`), OBJ, PLY and 3MF with trimesh, STEP with
Open CASCADE (:func:`read_step`, cadquery-ocp), each imported only here,
when such a file is read (``pip install 'feederplan[3d]'``; ``[step]``).
Every error is one line: a damaged, empty or non-mesh file included.

Examples
--------
>>> import os, tempfile
>>> d = tempfile.mkdtemp()
>>> with open(os.path.join(d, "p.yaml"), "w") as f:
...     _ = f.write("solid: {stl: b.stl}\\nfrction: {mu: 0.3}\\n")
>>> load_solid_file(os.path.join(d, "p.yaml"))     # doctest: +ELLIPSIS
Traceback (most recent call last):
...
feederplan.errors.ConfigError: .../p.yaml: unknown key 'frction' (did you mean 'friction'?); expected one of ...
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from typing import Optional

from ..errors import ConfigError, FeederplanError
from .cad_checks import check_path
from .mesh_sniff import SOLID_SUFFIXES, is_solid_file, sniff_mesh

__all__ = ["SOLID_SUFFIXES", "SolidFile", "is_solid_file", "load_solid_file", "read_mesh", "read_stl", "read_step",
           "MAX_MESH_BYTES"]

#: Larger mesh files are not parts.
MAX_MESH_BYTES = 256 << 20
TOP_KEYS = ("name", "units", "solid", "com", "mass", "density", "tolerance", "com_tolerance", "fence_height",
            "friction", "feeder")
SOLID_KEYS = ("stl", "obj", "ply", "3mf", "step")
#: A suffix's part-file key.
_KIND = {".stp": "step"}
FRICTION_KEYS = ("mu", "support_mu")
#: trimesh's unit names (3MF files) in the part file's words.
_TRIMESH_UNITS = {"millimeter": "mm", "millimeters": "mm", "mm": "mm", "centimeter": "cm", "cm": "cm",
                  "meter": "m", "meters": "m", "m": "m", "inch": "in", "inches": "in", "in": "in",
                  "micron": "um", "micrometer": "um", "um": "um"}
#: Millimetres per unit, for the scale check.
_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "um": 1e-3}
#: A solid smaller or larger than these (mm) is probably in other units: a warning.
PLAUSIBLE_MM = (0.5, 5000.0)


@dataclass(frozen=True)
class SolidFile:
    """A loaded solid with its settings (the solid's counterpart of :class:`~feederplan.readwrite.config.PartFile`)."""

    solid: object
    friction: object
    feeder: object
    path: str = ""
    friction_given: bool = False
    support_mu: Optional[float] = None
    fence_height: Optional[float] = None
    tolerance: tuple = (None, None)
    note: str = ""
    warnings: tuple = ()


def read_mesh(path, *, where: str, kind: Optional[str] = None):
    """The vertices, triangles and units (or None) of a mesh or STEP file.

    STL by :func:`read_stl`, STEP by :func:`read_step`, OBJ, PLY and 3MF by trimesh.

    Raises
    ------
    ConfigError
        No such file, too large, empty, not a mesh, damaged (one line, whatever the library says).
    """
    path = os.fspath(path)
    size = check_path(path, where, "a mesh file")
    if size == 0:
        raise ConfigError(f"{where}: expected a mesh (STL, OBJ, PLY or 3MF), got an empty file")
    if size > MAX_MESH_BYTES:
        raise ConfigError(f"{where}: file too large to be a part ({size} bytes; expected at most {MAX_MESH_BYTES})")
    suffix = os.path.splitext(path)[1].lower()
    suffix = _KIND.get(suffix, suffix[1:])
    with open(path, "rb") as fh:
        head = fh.read(1 << 16)
    if kind is None:
        kind = suffix if suffix in SOLID_KEYS else (sniff_mesh(head, size) or suffix)
    if kind == "stl" and sniff_mesh(head, size) is None and len(head) >= 84 and not head.lstrip().startswith(b"solid"):
        n = int.from_bytes(head[80:84], "little")
        raise ConfigError(f"{where}: expected a binary STL of {84 + 50 * n} bytes (its header says {n} triangles), "
                          f"got {size} bytes: the file is cut short or damaged")
    if kind == "stl":
        return read_stl(path, where=where) + (None,)
    if kind == "step":
        return read_step(path, where=where) + ("mm",)
    if kind not in SOLID_KEYS:
        raise ConfigError(f"{where}: expected a mesh (STL, OBJ, PLY, 3MF) or a STEP file, got a file that is "
                          "none of them")
    try:
        import trimesh  # noqa: PLC0415  (only when a solid is read)
    except ImportError:
        raise ConfigError(f"{where}: reading {kind.upper()} files needs trimesh: "
                          "pip install 'feederplan[3d]'") from None
    import logging  # noqa: PLC0415

    import numpy as np  # noqa: PLC0415

    logging.getLogger("trimesh").setLevel(logging.CRITICAL)     # its warnings are not ours to print
    import warnings  # noqa: PLC0415

    try:
        with warnings.catch_warnings():     # numpy's warnings on a damaged file: the error below says it
            warnings.simplefilter("ignore")
            mesh = trimesh.load(path, file_type=kind, force="mesh", process=True)
            vertices = np.asarray(mesh.vertices, dtype=float)
            faces = np.asarray(mesh.faces)
        units = getattr(mesh, "units", None)
    except Exception as err:  # noqa: BLE001 - a damaged file may raise anything inside trimesh
        text = str(err).strip().splitlines()[0][:120] if str(err).strip() else type(err).__name__
        raise ConfigError(f"{where}: expected a readable {kind.upper()} mesh, got a damaged file ({text})") from None
    if faces.ndim != 2 or len(faces) == 0:
        raise ConfigError(f"{where}: expected a mesh (STL, OBJ, PLY or 3MF), got no triangles")
    return vertices, faces, units


_FLOAT = rb"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_VERTEX = re.compile(rb"^\s*vertex\s+(" + _FLOAT + rb")\s+(" + _FLOAT + rb")\s+(" + _FLOAT + rb")\s*$", re.M)


def read_stl(path, *, where: str):
    """The vertices (merged where equal) and triangles of a binary or ASCII STL file, read with numpy.

    trimesh reads the other formats; its import (it imports scipy.spatial and more) takes about a
    second, half of what ``solve`` on a 10,000-triangle STL may take, and an STL needs none of it.

    Raises
    ------
    ConfigError
        A file that is neither a whole binary STL nor an ASCII STL of whole facets.
    """
    import numpy as np  # noqa: PLC0415

    with open(path, "rb") as fh:
        data = fh.read()
    binary = len(data) >= 84 and len(data) == 84 + 50 * int.from_bytes(data[80:84], "little")
    if binary:
        rec = np.frombuffer(data, dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")], offset=84)
        corners = rec["v"].reshape(-1, 3).astype(float)
    else:
        if not data.lstrip()[:5].lower() == b"solid":
            raise ConfigError(f"{where}: expected an STL mesh (binary, or ASCII starting with 'solid'), got neither")
        found = _VERTEX.findall(data)
        n_facets = len(re.findall(rb"^\s*endfacet\b", data, re.M))
        if not found or len(found) != 3 * n_facets:
            raise ConfigError(f"{where}: expected an ASCII STL of facets with 3 vertices each, got {len(found)} "
                              f"vertices in {n_facets} facets (a damaged file?)")
        try:
            corners = np.array(found, dtype=float)
        except ValueError:
            raise ConfigError(f"{where}: expected numbers in the vertex lines, got a damaged file") from None
    if len(corners) == 0:
        raise ConfigError(f"{where}: expected a mesh (STL, OBJ, PLY or 3MF), got no triangles")
    if not np.all(np.isfinite(corners)):
        raise ConfigError(f"{where}: expected finite coordinates, got NaN or infinity (a damaged file?)")
    vertices, index = np.unique(corners, axis=0, return_inverse=True)
    return vertices, index.reshape(-1, 3)


#: STEP surfaces are tessellated to this deflection, relative to each edge's size, and this angle (radians): fine
#: enough that a curved side tips at under MIN_TIPPING_MARGIN (the part rolls there, as a real one does).
STEP_DEFLECTION = 1e-3
STEP_ANGLE = 0.01


def read_step(path, *, where: str):
    """The vertices and triangles of a STEP file's solid, tessellated by Open CASCADE (cadquery-ocp).

    Lengths come in millimetres (Open CASCADE converts the file's units). Optional: ``pip install
    cadquery-ocp-novtk`` (imported only then). Open CASCADE runs in a child process: on some damaged
    files it crashes the process it runs in, which must not be ``feederplan``'s (that is an error
    message, not a crash).

    Raises
    ------
    ConfigError
        No Open CASCADE, a file it cannot read or crashes on, one without faces.
    """
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415
    import tempfile  # noqa: PLC0415

    import numpy as np  # noqa: PLC0415

    import feederplan  # noqa: PLC0415

    root = os.path.dirname(os.path.dirname(os.path.abspath(feederplan.__file__)))
    with tempfile.TemporaryDirectory(prefix="feederplan-step-") as d:
        out = os.path.join(d, "mesh.npz")
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([root, os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep))
        code = ("import sys; from feederplan.readwrite.solid_file import _step_child; "
                "sys.exit(_step_child(*sys.argv[1:]))")
        try:
            r = subprocess.run([sys.executable, "-c", code, os.path.abspath(os.fspath(path)), out],
                               capture_output=True, text=True, env=env, timeout=STEP_TIMEOUT)
        except subprocess.TimeoutExpired:
            raise ConfigError(f"{where}: expected a STEP file Open CASCADE reads, got none within "
                              f"{STEP_TIMEOUT} s") from None
        if r.returncode == 0:
            with np.load(out) as z:
                return z["vertices"], z["faces"]
    lines = [ln for ln in r.stderr.splitlines() if ln.startswith("feederplan-step: ")]
    if r.returncode == 3 and lines:
        raise ConfigError(f"{where}: {lines[-1].split(': ', 1)[1]}")
    raise ConfigError(f"{where}: expected a readable STEP file, got one Open CASCADE crashed on (exit code "
                      f"{r.returncode}: a damaged file?)")


#: Longest a STEP file may take to read and tessellate (s).
STEP_TIMEOUT = 300


def _step_child(path: str, out: str) -> int:
    """In the child process: tessellate ``path`` into ``out`` (an .npz); 3 and a line on stderr on failure."""
    import sys  # noqa: PLC0415

    import numpy as np  # noqa: PLC0415

    def fail(text):
        print(f"feederplan-step: {text}", file=sys.stderr)
        return 3

    try:
        from OCP.BRep import BRep_Tool  # noqa: PLC0415
        from OCP.BRepMesh import BRepMesh_IncrementalMesh  # noqa: PLC0415
        from OCP.IFSelect import IFSelect_RetDone  # noqa: PLC0415
        from OCP.STEPControl import STEPControl_Reader  # noqa: PLC0415
        from OCP.TopAbs import TopAbs_FACE, TopAbs_REVERSED  # noqa: PLC0415
        from OCP.TopExp import TopExp_Explorer  # noqa: PLC0415
        from OCP.TopLoc import TopLoc_Location  # noqa: PLC0415
        from OCP.TopoDS import TopoDS  # noqa: PLC0415
    except ImportError:
        return fail("reading STEP files needs Open CASCADE: pip install 'feederplan[step]' (or export the part "
                    "as STL)")
    triangulation = getattr(BRep_Tool, "Triangulation_s", None) or BRep_Tool.Triangulation
    as_face = getattr(TopoDS, "Face_s", None) or TopoDS.Face
    try:
        reader = STEPControl_Reader()
        if reader.ReadFile(path) != IFSelect_RetDone:
            return fail("expected a readable STEP file, got one Open CASCADE cannot read")
        reader.TransferRoots()
        shape = reader.OneShape()
        BRepMesh_IncrementalMesh(shape, STEP_DEFLECTION, True, STEP_ANGLE, True)
        corners, faces = [], []
        explorer = TopExp_Explorer(shape, TopAbs_FACE)
        while explorer.More():
            face = as_face(explorer.Current())
            loc = TopLoc_Location()
            tri = triangulation(face, loc)
            explorer.Next()
            if tri is None:
                continue
            trsf = loc.Transformation()
            n0 = len(corners)
            for i in range(1, tri.NbNodes() + 1):
                q = tri.Node(i).Transformed(trsf)
                corners.append((q.X(), q.Y(), q.Z()))
            flip = face.Orientation() == TopAbs_REVERSED
            for i in range(1, tri.NbTriangles() + 1):
                a, b, c = tri.Triangle(i).Get()
                faces.append((n0 + a - 1, n0 + c - 1, n0 + b - 1) if flip else (n0 + a - 1, n0 + b - 1, n0 + c - 1))
    except Exception as err:  # noqa: BLE001 - Open CASCADE's errors on a damaged file are of its own kinds
        text = str(err).strip().splitlines()[0][:120] if str(err).strip() else type(err).__name__
        return fail(f"expected a readable STEP file, got a damaged one ({text})")
    if not faces:
        return fail("expected a STEP file of a solid, got no faces")
    vertices, index = np.unique(np.array(corners, dtype=float), axis=0, return_inverse=True)
    np.savez(out, vertices=vertices, faces=index.reshape(-1)[np.array(faces)])
    return 0


def _friction(data, where):
    from .config import _friction as planar_friction  # noqa: PLC0415
    from .config import _number, _unknown

    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping with key 'mu', got {data!r:.60}")
    _unknown(data, FRICTION_KEYS, where)
    support = None
    if "support_mu" in data:
        support = _number(data["support_mu"], f"{where}.support_mu", nonneg=True)
    return planar_friction({k: v for k, v in data.items() if k != "support_mu"}, where), support


def solid_file_from_mapping(data, where: str, *, base_dir: str, mesh_where: Optional[str] = None) -> SolidFile:
    """Build a :class:`SolidFile` from a parsed part file (or a mesh given directly: ``mesh_where``)."""
    from ..geometry.solid import make_solid  # noqa: PLC0415
    from ..geometry.tolerance import check_tolerance  # noqa: PLC0415
    from ..mechanics.friction import Friction  # noqa: PLC0415
    from ..planning.feeder import FeederSpec  # noqa: PLC0415
    from .config import DEFAULT_MU, UNITS, _feeder, _number, _unknown  # noqa: PLC0415

    _unknown(data, TOP_KEYS, where)
    spec = data.get("solid")
    if not isinstance(spec, dict):
        raise ConfigError(f"{where}: solid: expected a mapping with one of {', '.join(map(repr, SOLID_KEYS))} "
                          f"(a mesh file), got {spec!r:.60}")
    _unknown(spec, SOLID_KEYS, f"{where}: solid")
    if len(spec) != 1:
        raise ConfigError(f"{where}: solid: expected exactly one of {', '.join(map(repr, SOLID_KEYS))}, got "
                          + (", ".join(map(repr, spec)) or "none"))
    kind, name = next(iter(spec.items()))
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{where}: solid.{kind}: expected a file name, got {name!r:.60}")
    path = name if os.path.isabs(name) else os.path.join(base_dir, name)
    key = mesh_where or f"{where}: solid.{kind}: {name}"
    vertices, faces, file_units = read_mesh(path, where=key, kind=kind)
    units = data.get("units")
    if units is not None and units not in UNITS:
        from ..errors import close_matches  # noqa: PLC0415
        near = close_matches(str(units).lower(), UNITS, n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise ConfigError(f"{where}: units: expected one of " + ", ".join(map(repr, UNITS)) + f", got {units!r}{hint}")
    units = units or _TRIMESH_UNITS.get(str(file_units).lower(), "mm")
    com = None
    if "com" in data:
        c = data["com"]
        if not isinstance(c, (list, tuple)) or len(c) != 3:
            raise ConfigError(f"{where}: com: expected a point [x, y, z], got {c!r:.60}")
        com = [_number(x, f"{where}: com[{i}]") for i, x in enumerate(c)]
    if "mass" in data and "density" in data:
        raise ConfigError(f"{where}: expected mass or density, got both")
    mass = _number(data["mass"], f"{where}: mass", positive=True) if "mass" in data else None
    density = None
    if "density" in data:   # kg/m^3 -> kg per cubic unit
        density = _number(data["density"], f"{where}: density", positive=True) * (_MM[units] * 1e-3) ** 3
    label = data.get("name", os.path.splitext(os.path.basename(mesh_where or name))[0] or "part")
    if not isinstance(label, (str, int)):
        raise ConfigError(f"{where}: name: expected a string, got {label!r:.60}")
    solid = make_solid(vertices, faces, com=com, mass=mass, density=density, name=str(label), units=units,
                       where=key, source=where)
    warnings = list(solid.warnings)
    size_mm = solid.size * _MM[units]
    if not PLAUSIBLE_MM[0] <= size_mm <= PLAUSIBLE_MM[1]:
        warnings.append(f"{key}: the solid is {solid.size:.4g} {units} across: is the mesh in other units? "
                        "(give units: in the part file)")
    friction_given = "friction" in data
    friction, support = (_friction(data["friction"], f"{where}: friction") if friction_given
                         else (Friction(DEFAULT_MU), None))
    feeder = _feeder(data["feeder"], f"{where}: feeder") if "feeder" in data else FeederSpec()
    tolerance = tuple(check_tolerance(data[k], f"{where}: {k}") if k in data else None
                      for k in ("tolerance", "com_tolerance"))
    fence = _number(data["fence_height"], f"{where}: fence_height", positive=True) if "fence_height" in data else None
    note = (f"read from {os.path.basename(path)}: {solid.n_triangles} triangles, {len(solid.vertices)} vertices, "
            f"units {units}")
    return SolidFile(solid=solid, friction=friction, feeder=feeder, path=where, friction_given=friction_given,
                     support_mu=support, fence_height=fence, tolerance=tolerance, note=note, warnings=tuple(warnings))


def load_solid_file(path) -> SolidFile:
    """Read a mesh file (STL, OBJ, PLY, 3MF) with a part file's defaults, or a part file naming one (``solid:``).

    Raises
    ------
    ConfigError, GeometryError
        One line each: a missing, damaged, empty or non-mesh file, an open or
        inconsistently wound surface, unknown keys, bad values.
    """
    from .config import MAX_FILE_BYTES, read_yaml  # noqa: PLC0415

    path = os.fspath(path)
    if not os.path.exists(path):
        raise ConfigError(f"{path}: no such file")
    if os.path.isdir(path):
        raise ConfigError(f"{path}: expected a part file or a mesh, got a directory")
    suffix = os.path.splitext(path)[1].lower()
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        head = fh.read(1 << 16)
    kind = _KIND.get(suffix, suffix[1:]) if suffix in SOLID_SUFFIXES else sniff_mesh(head, size)
    if kind is not None:
        return solid_file_from_mapping({"solid": {kind: os.path.basename(path)}}, where=path,
                                       base_dir=os.path.dirname(path), mesh_where=path)
    if size > MAX_FILE_BYTES:
        raise ConfigError(f"{path}: file too large to be a part ({size} bytes; expected at most {MAX_FILE_BYTES})")
    import yaml  # noqa: PLC0415

    try:
        data = read_yaml(open(path, "rb").read().decode("utf-8"))
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: expected a UTF-8 YAML text file or a mesh, got binary data") from None
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark
        loc = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        raise ConfigError(f"{path}: {loc}YAML syntax error: {err.problem}") from None
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: YAML syntax error: {str(err).splitlines()[0]}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a YAML mapping with solid: ... (a part file), got {type(data).__name__}")
    try:
        return solid_file_from_mapping(data, where=path, base_dir=os.path.dirname(path))
    except FeederplanError:
        raise
    except (TypeError, ValueError) as err:  # pragma: no cover - a last guard
        raise ConfigError(f"{path}: {err}") from None

"""Reading part files (YAML) into a :class:`~feederplan.geometry.part.Part` and its settings.

Schema (every key but ``outline`` optional; unknown keys are rejected)::

    name: l-bracket
    units: mm
    outline:
      polygon: [[0, 0], [30, 0], [30, 10], [10, 10], [10, 20], [0, 20]]
      # or  path: [{line: [[x, y], [x, y]]}, {arc: {center: [x, y], radius: r,
      #             start_deg: a, end_deg: b}}, {bezier: [[x, y], ...]}, ...]
      # or  svg: "M 0 0 L 30 0 ... Z"
      # or  dxf: bracket.dxf          (a DXF drawing, beside this file)
      #       layer: PARTS  block: BRACKET  handle: 2A  tolerance: 0.001
      # or  svg_file: cam.svg     (an SVG file; id: one element; tolerance:)
    holes:                 # each a polygon, or a path or svg as the outline takes them
      - [[x, y], ...]
      - path: [{arc: {center: [x, y], radius: r, start_deg: 0, end_deg: 360}}]
      - svg: "M 5 5 h 2 v 2 h -2 Z"
    com: [x, y]
    friction:
      mu: 0.3            # or [0.2, 0.4]
    feeder:
      model: push        # or conveyor
      delta_deg: [5, 175]
      beta_deg: [10, 75]
      alternate: true
      belt_width: 100
      max_length: 20     # optional: the longest plan wanted (default: no limit)
      min_margin_deg: 0  # shifts closer to a funnel boundary are not used

A DXF or SVG file may also be read directly (:func:`load_part_file` on a
``.dxf`` or ``.svg`` path): the defaults of a part file apply. CAD outlines
are read by :mod:`feederplan.readwrite.cad`; their inner loops are holes, and their
units (``$INSUNITS``, or the SVG root's width) are the part's unless
``units:`` asks for others (the drawing is then scaled).

Every error is a :class:`~feederplan.errors.ConfigError` (or
:class:`~feederplan.errors.GeometryError`) with a one-line message that
starts with the file name and the key path.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, FeederplanError, GeometryError, close_matches
from ..geometry.part import Part, make_part
from ..mechanics.friction import Friction
from ..planning.feeder import FeederSpec, check_max_length, check_min_margin, feeder_keys
from ..planning.model import check_model_name, registered_models
from .cad_checks import describe_kind, dwg_error, sniff_file

__all__ = ["PartFile", "load_part_file", "part_file_from_mapping", "read_yaml", "strict_loader", "MAX_FILE_BYTES",
           "MAX_POINTS", "DEFAULT_MU"]

#: Larger files are not parts.
MAX_FILE_BYTES = 1 << 20
#: Most outline points a part may have after sampling its curves.
MAX_POINTS = 200_000
#: The friction planned for when a part file gives none (the CLI then says so on stderr).
DEFAULT_MU = 0.0

TOP_KEYS = ("name", "units", "outline", "holes", "com", "tolerance", "com_tolerance", "friction", "feeder")
OUTLINE_KEYS = ("polygon", "path", "svg", "dxf", "svg_file")
#: Keys that go with a CAD outline.
#: ``join_gap`` is how far apart the ends of a drawing's entities may be and still join into a loop;
#: ``tolerance`` is its old name, still read with a warning (``tolerance:`` at the top of a part file is
#: the part's tolerance class).
CAD_OPTIONS = {"dxf": ("layer", "block", "handle", "join_gap", "tolerance"), "svg_file": ("id", "join_gap", "tolerance")}
#: Old names of CAD options, still read (with a warning) but offered no more.
OLD_CAD_OPTIONS = {"tolerance": "join_gap"}
FRICTION_KEYS = ("mu",)
UNITS = ("mm", "cm", "m", "in", "um")


@dataclass(frozen=True)
class PartFile:
    """A loaded part file: the part, its friction and its feeder settings.

    ``note`` says, for an outline read from a CAD file, what was read from it
    (entities, loops, units); it is empty otherwise. ``tolerance`` is the
    file's ``tolerance:`` and ``com_tolerance:`` (lengths in the part's units;
    None for a key not given: the default relative to the part's size,
    :func:`feederplan.geometry.tolerance.default_tolerance`). ``warnings``
    are lines (each starting with the file) about what looks wrong for a
    part, e.g. an outline that looks like a drawing frame; the CLI prints
    them on stderr.
    """

    part: Part
    friction: Friction
    feeder: FeederSpec
    path: str = ""
    friction_given: bool = False
    note: str = ""
    warnings: tuple = ()
    hole_segments: tuple = ()
    tolerance: tuple = (None, None)

    def tolerance_class(self, outline=None, com=None, names=("--tolerance", "--com-tolerance")):
        """The :class:`~feederplan.geometry.tolerance.Tolerance` to plan for: ``outline`` and ``com``
        (the CLI's) if given, else the file's, else the default relative to the part's size.

        An outline tolerance of 0 given without a centre-of-mass tolerance
        (``--tolerance 0``, or ``tolerance: 0`` in a file without
        ``com_tolerance:``) takes the drawing as exact: both are 0.

        Raises
        ------
        ConfigError
            A given tolerance (``names``: the CLI's options; the file's keys)
            that, with the other, reaches the centre of mass's clearance
            (:func:`com_clearance`): the class would hold parts whose centre
            of mass lies on the edge of their hull, which no feeder orients.

        Examples
        --------
        >>> from feederplan.geometry.part import make_part
        >>> pf = PartFile(make_part([[0, 0], [20, 0], [20, 10], [0, 10]]), Friction(0.3), FeederSpec(),
        ...               path="plate.yaml", tolerance=(None, 0.05))
        >>> pf.tolerance_class(), pf.tolerance_class(0.0)
        (Tolerance(outline=0.02, com=0.05), Tolerance(outline=0.0, com=0.0))
        >>> pf.tolerance_class(6.0)
        Traceback (most recent call last):
        ...
        feederplan.errors.ConfigError: --tolerance: expected a tolerance that, with the centre of mass's (0.05), stays below 5 mm, the distance from the centre of mass to the nearest edge of the hull (a larger one admits parts whose centre of mass lies on their hull's edge), got 6
        """
        from ..geometry.tolerance import Tolerance, default_tolerance

        default = default_tolerance(self.part)
        file_o, file_c = self.tolerance
        where = f"{self.path}: " if self.path else ""
        if outline is not None:
            o, o_name = float(outline), names[0]
            c_file = 0.0 if o == 0.0 else file_c
        else:
            o, o_name = file_o, (f"{where}tolerance" if file_o is not None else None)
            c_file = 0.0 if file_o == 0.0 and file_c is None else file_c
        if com is not None:
            c, c_name = float(com), names[1]
        else:
            c, c_name = c_file, (f"{where}com_tolerance" if file_c is not None and c_file == file_c else None)
        tol = Tolerance(default.outline if o is None else float(o), default.com if c is None else float(c))
        given = [n for n in (o_name, c_name) if n is not None]
        reach = com_clearance(self.part)
        if given and tol.outline + tol.com >= reach:
            u = f" {self.part.units}" if self.part.units else ""
            if o_name is not None:
                what, value, other = o_name, tol.outline, f"the centre of mass's ({tol.com:g})"
            else:
                what, value, other = c_name, tol.com, f"the outline's ({tol.outline:g})"
            raise ConfigError(f"{what}: expected a tolerance that, with {other}, stays below {reach:.4g}{u}, the "
                              "distance from the centre of mass to the nearest edge of the hull (a larger one "
                              f"admits parts whose centre of mass lies on their hull's edge), got {value:g}")
        return tol


def com_clearance(part) -> float:
    """The distance from the part's centre of mass to the nearest edge of its convex hull (the part's units).

    A tolerance class whose outline and centre-of-mass tolerances add up to
    this holds parts whose centre of mass lies on their hull's edge: they may
    rest in any orientation on it, and no sensorless feeder orients them.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> com_clearance(make_part([[0, 0], [20, 0], [20, 10], [0, 10]]))
    5.0
    """
    hull, c = np.asarray(part.hull, float), np.asarray(part.com, float)
    edges = np.roll(hull, -1, axis=0) - hull
    t = np.clip(np.einsum("ij,ij->i", c - hull, edges) / np.maximum(np.einsum("ij,ij->i", edges, edges), 1e-300),
                0.0, 1.0)
    return float(np.min(np.hypot(*(hull + t[:, None] * edges - c).T)))


def _unknown(mapping, allowed, where, *, shown=None):
    """Refuse a key not in `allowed`, with a did-you-mean among `shown` (default `allowed`: old names
    still read are left out of it)."""
    shown = allowed if shown is None else shown
    for key in mapping:
        if key not in allowed:
            near = close_matches(str(key), shown, n=1)
            hint = f" (did you mean {near[0]!r}?)" if near else ""
            old = close_matches(str(key), [a for a in allowed if a in OLD_CAD_OPTIONS], n=1)
            if old and not near:
                hint = f" (did you mean {OLD_CAD_OPTIONS[old[0]]!r}, once called {old[0]!r}?)"
            raise ConfigError(f"{where}: unknown key {key!r}{hint}; expected one of "
                              + ", ".join(repr(a) for a in shown))


def _number(v, where, *, positive=False, nonneg=False):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{where}: expected a number, got {v!r}")
    try:
        f = float(v)
    except OverflowError:
        raise ConfigError(f"{where}: expected a finite number, got an integer too large ({str(v)[:20]}...)") from None
    if not math.isfinite(f):
        raise ConfigError(f"{where}: expected a finite number, got {v!r}")
    if positive and f <= 0:
        raise ConfigError(f"{where}: expected a number > 0, got {v!r}")
    if nonneg and f < 0:
        raise ConfigError(f"{where}: expected a number >= 0, got {v!r}")
    return f


def _points(v, where, *, min_points=3):
    if not isinstance(v, (list, tuple)):
        raise ConfigError(f"{where}: expected a list of [x, y] points, got {type(v).__name__} {v!r:.60}")
    if len(v) > MAX_POINTS:
        raise ConfigError(f"{where}: expected at most {MAX_POINTS} points, got {len(v)}")
    out = np.empty((len(v), 2))
    for i, p in enumerate(v):
        if not isinstance(p, (list, tuple)) or len(p) != 2:
            raise ConfigError(f"{where}[{i}]: expected a point [x, y], got {p!r:.60}")
        out[i, 0] = _number(p[0], f"{where}[{i}][0]")
        out[i, 1] = _number(p[1], f"{where}[{i}][1]")
    if len(out) and np.allclose(out[0], out[-1]) and len(out) > 1:
        out = out[:-1]
    distinct = len({(x, y) for x, y in out.tolist()})     # not np.unique: it imports numpy.ma
    if distinct < min_points:
        raise GeometryError(f"{where}: expected at least {min_points} distinct points, got {distinct}")
    return out


def _range(v, where, *, lo=None, hi=None, unit=""):
    if not isinstance(v, (list, tuple)) or len(v) != 2:
        raise ConfigError(f"{where}: expected a range [min, max], got {v!r}")
    a, b = _number(v[0], f"{where}[0]"), _number(v[1], f"{where}[1]")
    if a > b:
        raise ConfigError(f"{where}: expected a range [min, max] with min <= max, got [{a:g}, {b:g}]")
    if (lo is not None and a <= lo) or (hi is not None and b >= hi):
        raise ConfigError(f"{where}: expected values strictly between {lo:g} and {hi:g}{unit}, got [{a:g}, {b:g}]")
    return a, b


def _outline(data, where, *, base_dir="", units=None, cad_where=None):
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping with one of 'polygon', 'path', 'svg', 'dxf', 'svg_file', "
                          f"got {data!r:.60}")
    options = sorted({k for ks in CAD_OPTIONS.values() for k in ks}, key=str)
    _unknown(data, OUTLINE_KEYS + tuple(options), where,
             shown=OUTLINE_KEYS + tuple(k for k in options if k not in OLD_CAD_OPTIONS))
    given = [k for k in OUTLINE_KEYS if k in data]
    if len(given) != 1:
        raise ConfigError(f"{where}: expected exactly one of 'polygon', 'path', 'svg', 'dxf', 'svg_file', got "
                          + (", ".join(repr(g) for g in given) if given else "none"))
    kind = given[0]
    for k in options:
        if k in data and k not in CAD_OPTIONS.get(kind, ()):
            with_ = " or ".join(repr(c) for c, ks in CAD_OPTIONS.items() if k in ks)
            raise ConfigError(f"{where}.{k}: expected only with {with_}, got it with {kind!r}")
    if kind == "polygon":
        pts = _points(data["polygon"], f"{where}.polygon")
        return pts, np.zeros(len(pts), bool), f"{where}.polygon", (), None, None
    # curves: their readers and the sampling load only for an outline that has them
    from ..geometry.sampling import check_closed, sample_segments  # noqa: PLC0415
    from .segments_yaml import segments_from_yaml  # noqa: PLC0415
    from .svg_path import parse_svg_path  # noqa: PLC0415
    if kind in CAD_OPTIONS:
        return _cad_outline(data, kind, where, base_dir=base_dir, units=units, cad_where=cad_where)
    if kind == "path":
        segs = segments_from_yaml(data["path"], f"{where}.path")
        check_closed(segs, f"{where}.path")
        key = f"{where}.path"
    else:
        d = data["svg"]
        if not isinstance(d, str):
            raise ConfigError(f"{where}.svg: expected an SVG path string, got {d!r:.60}")
        segs = parse_svg_path(d, f"{where}.svg")
        key = f"{where}.svg"
    sampled = sample_segments(segs, where=key)
    if len(sampled.points) > MAX_POINTS:
        raise ConfigError(f"{key}: expected an outline of at most {MAX_POINTS} sampled points, "
                          f"got {len(sampled.points)}")
    return sampled.points, sampled.curved, key, tuple(segs), sampled.segment_index, None


#: The keys a hole may be given with, as a mapping (a bare list of points is a polygon).
HOLE_KEYS = ("polygon", "path", "svg")


def _hole(data, where):
    """One hole: a list of points, or a mapping with ``polygon:``, ``path:`` or ``svg:`` as an outline takes."""
    if not isinstance(data, dict):
        return _points(data, where)
    _unknown(data, HOLE_KEYS, where)
    if len(data) != 1:
        raise ConfigError(f"{where}: expected exactly one of 'polygon', 'path', 'svg', got "
                          + (", ".join(repr(k) for k in data) if data else "none"))
    pts, *_ = _outline(data, where)
    return pts


def _cad_outline(data, kind, where, *, base_dir, units, cad_where):
    from .cad import read_cad  # noqa: PLC0415  (ezdxf and svgelements only when a CAD file is read)

    name = data[kind]
    suffix = ".dxf" if kind == "dxf" else ".svg"
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{where}.{kind}: expected a file name ending in {suffix}, got {name!r:.60}")
    if cad_where is None and not name.lower().endswith(suffix):   # a drawing given itself is known by content
        raise ConfigError(f"{where}.{kind}: expected a file name ending in {suffix}, got {name!r}")
    options = {}
    for k in CAD_OPTIONS[kind]:
        if k not in data:
            continue
        v = data[k]
        if k in ("join_gap", "tolerance"):
            if k == "tolerance" and "join_gap" in data:
                raise ConfigError(f"{where}.tolerance: expected join_gap alone (tolerance is its old name), got both")
            options["tolerance"] = _number(v, f"{where}.{k}", positive=True)
        elif isinstance(v, bool) or not isinstance(v, (str, int)) or not str(v).strip():
            raise ConfigError(f"{where}.{k}: expected a name, got {v!r:.60}")
        else:
            options[k] = str(v)
    path = name if os.path.isabs(name) else os.path.join(base_dir, name)
    key = cad_where or f"{where}.{kind}: {name}"
    cad = read_cad(path, units=units, where=key, kind="dxf" if kind == "dxf" else "svg", **options)
    sampled = cad.outline.sampled
    n = len(sampled.points) + sum(len(h.sampled.points) for h in cad.holes)
    if n > MAX_POINTS:
        raise ConfigError(f"{key}: expected an outline of at most {MAX_POINTS} sampled points, got {n}")
    return sampled.points, sampled.curved, key, cad.outline.segments, sampled.segment_index, cad


def _friction(data, where):
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping with key 'mu', got {data!r:.60}")
    _unknown(data, FRICTION_KEYS, where)
    if "mu" not in data:
        raise ConfigError(f"{where}.mu: expected a number >= 0 or a range [min, max], got nothing")
    mu = data["mu"]
    if isinstance(mu, (list, tuple)):
        a, b = _range(mu, f"{where}.mu")
        if a < 0:
            raise ConfigError(f"{where}.mu: expected friction >= 0, got [{a:g}, {b:g}]")
        return Friction(a, b)
    if isinstance(mu, bool) or not isinstance(mu, (int, float)):
        raise ConfigError(f"{where}.mu: expected a number >= 0 or a range [min, max], got {mu!r:.40}")
    v = _number(mu, f"{where}.mu")
    if v < 0:
        raise ConfigError(f"{where}.mu: expected a number >= 0, got {mu!r}")
    return Friction(v)


def _setting(setting, value, where):
    """A model's ``feeder:`` setting read as its kind says (angles into radians)."""
    key = f"{where}.{setting.key}"
    if setting.kind == "angle range":
        lo, hi = setting.limits
        a, b = _range(value, key, lo=lo, hi=hi, unit=" deg")
        return (math.radians(a), math.radians(b))
    if setting.kind == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {value!r}")
        return value
    if setting.kind == "length":
        return _number(value, key, positive=True)
    raise ValueError(f"unknown setting kind {setting.kind!r}")       # a model declared a new kind


def _feeder(data, where):
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a mapping, got {data!r:.60}")
    _unknown(data, feeder_keys(), where)     # every model's keys: each model's module is imported
    kw = {}
    if "model" in data:
        kw["model"] = check_model_name(data["model"], f"{where}.model")
    seen = set()
    for model in registered_models():
        for setting in model.settings:
            if setting.key in data and setting.key not in seen:
                seen.add(setting.key)
                kw[setting.attr] = _setting(setting, data[setting.key], where)
    if "max_length" in data:
        kw["max_length"] = check_max_length(data["max_length"], f"{where}.max_length")
    if "min_margin_deg" in data:
        m = _number(data["min_margin_deg"], f"{where}.min_margin_deg", nonneg=True)
        kw["min_margin"] = check_min_margin(m, f"{where}.min_margin_deg")
    return FeederSpec(**kw)


def part_file_from_mapping(data, where: str = "part", *, base_dir: str | None = None,
                           cad_where: str | None = None) -> PartFile:
    """Build a :class:`PartFile` from parsed YAML.

    Parameters
    ----------
    data : dict
        The parsed document.
    where : str
        Name used at the start of every error message (the file name).
    base_dir : str, optional
        Directory that CAD file names (``outline: {dxf: ...}``) are relative
        to; default the directory of `where`.
    cad_where : str, optional
        Prefix of the CAD reader's errors (default ``"<where>: outline.dxf:
        <file>"``).

    Examples
    --------
    >>> pf = part_file_from_mapping({"outline": {"polygon": [[0, 0], [2, 0], [2, 1], [0, 1]]},
    ...                              "friction": {"mu": 0.3}})
    >>> pf.part.com.tolist(), pf.friction.mu_lo
    ([1.0, 0.5], 0.3)
    >>> part_file_from_mapping({"outline": {"polygon": [[0, 0], [1, 0], [0, 1]]}, "frction": {}})
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: part: unknown key 'frction' (did you mean 'friction'?); expected one of 'name', 'units', 'outline', 'holes', 'com', 'tolerance', 'com_tolerance', 'friction', 'feeder'
    """
    if not isinstance(data, dict):
        raise ConfigError(f"{where}: expected a YAML mapping with at least the key 'outline', "
                          f"got {type(data).__name__}")
    _unknown(data, TOP_KEYS, where)
    if "outline" not in data:
        raise ConfigError(f"{where}: outline: expected an outline (polygon, path, svg, dxf or svg_file), got nothing")
    name = data.get("name", os.path.splitext(os.path.basename(where))[0] or "part")
    if not isinstance(name, (str, int)):
        raise ConfigError(f"{where}: name: expected a string, got {name!r:.60}")
    units = data.get("units", "mm")
    if units not in UNITS:
        near = close_matches(str(units).lower(), UNITS, n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise ConfigError(f"{where}: units: expected one of " + ", ".join(map(repr, UNITS))
                          + f", got {units!r}{hint}")
    base = os.path.dirname(where) if base_dir is None else base_dir
    pts, curved, key, segs, seg_index, cad = _outline(data["outline"], f"{where}: outline", base_dir=base,
                                                      units=data.get("units"), cad_where=cad_where)
    holes = []
    if cad is not None:
        units = cad.units
        holes = [h.sampled.points for h in cad.holes]
    if "holes" in data:
        hs = data["holes"]
        if not isinstance(hs, (list, tuple)):
            raise ConfigError(f"{where}: holes: expected a list of holes (polygons, or {{path: ...}} or "
                              f"{{svg: ...}}), got {hs!r:.60}")
        for i, h in enumerate(hs):
            holes.append(_hole(h, f"{where}: holes[{i}]"))
    com = None
    if "com" in data:
        c = data["com"]
        if not isinstance(c, (list, tuple)) or len(c) != 2:
            raise ConfigError(f"{where}: com: expected a point [x, y], got {c!r:.60}")
        com = [_number(c[0], f"{where}: com[0]"), _number(c[1], f"{where}: com[1]")]
    try:
        part = make_part(pts, outline_curved=curved, holes=holes, com=com, name=str(name),
                         units=units, where=key, source=where, segments=segs, outline_segment=seg_index)
    except GeometryError as err:
        if cad is None or not cad.warnings:
            raise
        # a frame read as the outline is rarely a valid part: say why it failed and what it looks like
        hint = "; ".join(w.split(": ", 1)[-1] if w.startswith(key) else w for w in cad.warnings)
        raise GeometryError(f"{err} ({hint})") from None
    friction_given = "friction" in data
    friction = _friction(data["friction"], f"{where}: friction") if friction_given else Friction(DEFAULT_MU)
    feeder = _feeder(data["feeder"], f"{where}: feeder") if "feeder" in data else FeederSpec()
    from ..geometry.tolerance import check_tolerance  # noqa: PLC0415
    tolerance = tuple(check_tolerance(data[k], f"{where}: {k}") if k in data else None
                      for k in ("tolerance", "com_tolerance"))
    warnings = tuple(cad.warnings) if cad is not None else ()
    if isinstance(data.get("outline"), dict) and "tolerance" in data["outline"]:
        warnings += (f"{where}: outline.tolerance is the gap at which the drawing's entities join into loops: it "
                     "is called join_gap now (tolerance: at the top of a part file is the part's tolerance class)",)
    return PartFile(part=part, friction=friction, feeder=feeder, path=where,
                    friction_given=friction_given, note=cad.note if cad is not None else "",
                    warnings=warnings,
                    hole_segments=tuple(h.segments for h in cad.holes) if cad is not None else (),
                    tolerance=tolerance)


def strict_loader(base=None):
    """A safe YAML loader that reads 1e-3 as a number and refuses duplicate keys.

    Parameters
    ----------
    base : type, optional
        The safe loader it extends: ``yaml.SafeLoader`` (the default), or
        ``yaml.CSafeLoader``, whose parser is libyaml's (see :func:`read_yaml`).
    """
    import re

    import yaml

    class Loader(base or yaml.SafeLoader):
        pass

    float_re = re.compile(r"""^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$""")
    Loader.add_implicit_resolver("tag:yaml.org,2002:float", float_re, list("-+0123456789."))

    def mapping(loader, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = loader.construct_object(key_node, deep=deep)
            if key in seen:
                mark = key_node.start_mark
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r} (each key may appear once)", mark)
            seen.add(key)
        return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)

    Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, mapping)
    return Loader


def read_yaml(text: str):
    """The YAML document ``text``, read by :func:`strict_loader`.

    When PyYAML has libyaml, its parser reads the document (a 1000-vertex
    outline in a tenth of the pure-Python parser's time); the resolver and
    the constructors are the same, so is the result. A document it refuses
    is read again by the pure-Python parser, so that what is refused, and
    every error message, is PyYAML's own with or without libyaml.

    Raises
    ------
    yaml.YAMLError
        Not YAML, or a duplicate key.

    Examples
    --------
    >>> read_yaml("mu: 1e-3")
    {'mu': 0.001}
    >>> read_yaml("{mu: 1, mu: 2}")
    Traceback (most recent call last):
    ...
    yaml.constructor.ConstructorError: duplicate key 'mu' (each key may appear once)
      in "<unicode string>", line 1, column 9:
        {mu: 1, mu: 2}
                ^
    """
    import yaml

    if yaml.__with_libyaml__:
        try:
            return yaml.load(text, Loader=strict_loader(yaml.CSafeLoader))
        except Exception:  # noqa: BLE001 - whatever libyaml refuses, the pure-Python reader decides below
            pass
    return yaml.load(text, Loader=strict_loader())


#: Suffixes of part files: a YAML syntax error in one is reported as such.
YAML_SUFFIXES = (".yaml", ".yml")
_PART_FILE = "a YAML mapping with outline: ... (a part file)"


def _yaml_value_words(data) -> str:
    """What a YAML document that is not a mapping holds, in a few words."""
    if isinstance(data, str):
        words = " ".join(data.split())
        return f"a text ({words[:40]!r}{'...' if len(words) > 40 else ''})"
    if isinstance(data, list):
        return f"a YAML list of {len(data)} item{'s' * (len(data) != 1)}"
    return f"a YAML {type(data).__name__} ({data!r:.40})"


def load_part_file(path, *, handle=None, id=None) -> PartFile:
    """Read and validate a part file (YAML), or a DXF or SVG drawing with a part file's defaults.

    The file is recognised by its content (:func:`~feederplan.readwrite.cad_checks.sniff_file`),
    whatever its name: a DXF named ``part.txt`` is read as DXF, a DWG gets
    the one line "export it as DXF", anything else is read as YAML.

    Parameters
    ----------
    path : str or os.PathLike
    handle, id : str, optional
        For a drawing given itself: the part is the loop through the DXF
        entity with this handle, or the SVG element with this id (as
        ``outline: {dxf: ..., handle: H}`` / ``{svg_file: ..., id: ID}`` in a
        part file), e.g. a part inside a drawing frame.

    Raises
    ------
    ConfigError
        Missing or unreadable file, a file too large to be a part, YAML
        syntax errors, unknown keys, bad values.
    GeometryError
        An outline that is not a valid part.
    """
    import yaml

    path = os.fspath(path)
    if not os.path.exists(path):
        raise ConfigError(f"{path}: no such file")
    if os.path.isdir(path):
        raise ConfigError(f"{path}: expected a part file, got a directory")
    from .mesh_sniff import is_solid_file  # noqa: PLC0415

    if is_solid_file(path):     # a mesh, or a part file with solid: (feederplan.readwrite.solid_file reads them)
        raise ConfigError(f"{path}: expected a planar part (YAML, DXF or SVG), got a solid (a 3-D mesh or solid:); "
                          "'feederplan solve' plans solids, pose by pose")
    suffix = os.path.splitext(path)[1].lower()
    found = sniff_file(path)
    if found == "dwg":
        raise dwg_error(path)
    if found in ("dxf", "svg") or (found not in ("text", "empty") and suffix in (".dxf", ".svg")):
        kind = "dxf" if (found == "dxf" or (found != "svg" and suffix == ".dxf")) else "svg_file"
        outline = {kind: os.path.basename(path)}
        for key, flag, value, wanted in (("handle", "--handle", handle, "dxf"), ("id", "--id", id, "svg_file")):
            if value is None:
                continue
            if kind != wanted:
                raise ConfigError(f"{path}: {flag}: expected a {'DXF' if wanted == 'dxf' else 'SVG'} drawing, got "
                                  f"{'an SVG' if kind == 'svg_file' else 'a DXF'} drawing (give "
                                  f"{'--id' if kind == 'svg_file' else '--handle'})")
            outline[key] = value
        return part_file_from_mapping({"outline": outline}, where=path,
                                      base_dir=os.path.dirname(path), cad_where=path)
    for flag, value in (("--handle", handle), ("--id", id)):
        if value is not None:
            raise ConfigError(f"{path}: {flag}: expected a DXF or SVG drawing, got a part file (give {flag[2:]}: "
                              "beside dxf: or svg_file: in its outline)")
    if found == "binary":
        raise ConfigError(f"{path}: expected a UTF-8 YAML text file (a part file) or a DXF or SVG drawing, "
                          "got binary data")
    if found == "xml":
        raise ConfigError(f"{path}: expected a part file (YAML) or a DXF or SVG drawing, got {describe_kind(found)}")
    size = os.path.getsize(path)
    if size > MAX_FILE_BYTES:
        raise ConfigError(f"{path}: file too large to be a part ({size} bytes; expected at most {MAX_FILE_BYTES})")
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"{path}: expected a UTF-8 YAML text file, got binary data") from None
    except OSError as err:
        raise ConfigError(f"{path}: cannot read file ({err.strerror})") from None
    try:
        data = read_yaml(text)
    except yaml.MarkedYAMLError as err:
        mark = err.problem_mark
        loc = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        if suffix not in YAML_SUFFIXES:     # a README, a note: not meant as YAML at all
            raise ConfigError(f"{path}: expected {_PART_FILE}, got a text that is not YAML "
                              f"({loc}{err.problem})") from None
        raise ConfigError(f"{path}: {loc}YAML syntax error: {err.problem}") from None
    except yaml.YAMLError as err:
        raise ConfigError(f"{path}: YAML syntax error: {str(err).splitlines()[0]}") from None
    if data is None:
        raise ConfigError(f"{path}: expected a part description, got an empty file")
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected {_PART_FILE}, got {_yaml_value_words(data)}")
    try:
        return part_file_from_mapping(data, where=path)
    except FeederplanError:
        raise
    except (TypeError, ValueError) as err:  # pragma: no cover - a last guard
        raise ConfigError(f"{path}: {err}") from None

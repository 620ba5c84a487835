"""Loops of a CAD drawing: loose pieces chained into closed loops, sorted into outline and holes.

The readers (:mod:`feederplan.readwrite.dxf`, :mod:`feederplan.readwrite.svg`)
turn each drawing entity into a :class:`_Piece`: an open chain of segments,
or a closed loop. :func:`chain_loops` joins the open pieces whose ends meet
within a tolerance (in either direction) into closed loops, :func:`_classify`
samples each loop and finds the one outer loop and the holes inside it, and
:func:`_finish` runs both on a reader's pieces and gives the
:class:`CadOutline` that the readers return.

Examples
--------
Three lines drawn in any direction close one triangle:

>>> from feederplan.geometry.segments import Line
>>> pieces = [_Piece([Line((0, 0), (1, 0))], "a"), _Piece([Line((0, 1), (1, 0))], "b"),
...           _Piece([Line((0, 1), (0, 0))], "c")]
>>> ((segments, sources),) = chain_loops(pieces, "t.dxf", tol=1e-9)
>>> sources, segments[1]
(['a', 'b', 'c'], Line(start=(1.0, 0.0), end=(0.0, 1.0)))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError, GeometryError
from ..geometry.part import self_crossing
from ..geometry.sampling import SampledOutline, sample_segments
from ..geometry.segments import Line
from ..geometry.transform import movable, reverse_segment, transform_segments, with_ends
from ..tolerances import CHAIN_TOL

__all__ = ["CHAIN_TOL", "Loop", "CadOutline", "chain_loops"]



# ---------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Loop:
    """One closed loop of a drawing.

    Attributes
    ----------
    segments : tuple of Segment
        The loop in order, each starting where the previous one ends (within
        the chaining tolerance).
    sources : tuple of str
        The entity each segment came from, e.g. ``"LINE 2A"`` or
        ``"circle#hole"``.
    sampled : SampledOutline
        The loop sampled into a polygon (:func:`~feederplan.geometry.sampling.sample_segments`).
    area : float
        Enclosed area (positive), in the units of the outline.
    """

    segments: tuple
    sources: tuple
    sampled: SampledOutline
    area: float

    @property
    def label(self) -> str:
        """The first entity of the loop, the name used in messages."""
        return self.sources[0]


@dataclass(frozen=True, eq=False)
class CadOutline:
    """The outline and holes read from a CAD file.

    Attributes
    ----------
    outline : Loop
    holes : tuple of Loop
    units : str
        Units of the coordinates (one of the part file's units).
    note : str
        One line for the user: file, entities read, loops, units and where
        they came from.
    close_tol : float
        The relative closing tolerance the loops were sampled with.
    warnings : tuple of str
        One line each, starting with the file: what in the drawing looks
        wrong for a part (an outline that looks like a drawing frame).
    """

    outline: Loop
    holes: tuple
    units: str
    note: str
    close_tol: float
    warnings: tuple = ()


# ---------------------------------------------------------------------------
# Chaining pieces into loops
# ---------------------------------------------------------------------------


@dataclass
class _Piece:
    segments: list       # an open chain (or a closed loop when `closed`)
    source: str          # "LINE 2A", "path#cam", ...
    closed: bool = False

    @property
    def start(self):
        return self.segments[0].start_point

    @property
    def end(self):
        return self.segments[-1].end_point


def outline_extent(pieces) -> float:
    pts = np.concatenate([s.point(np.linspace(0.0, 1.0, 5)) for p in pieces for s in p.segments])
    return float(np.ptp(pts, axis=0).max())


def _fmt(p) -> str:
    return f"({p[0]:.6g}, {p[1]:.6g})"


def _join(chain):
    """Close tiny gaps between consecutive segments of a closed chain by moving line or Bezier ends."""
    segs = list(chain)
    n = len(segs)
    for i in range(n):
        a, b = segs[i], segs[(i + 1) % n]
        pa, pb = a.end_point, b.start_point
        if np.array_equal(pa, pb):
            continue
        if movable(b) and n > 1:
            segs[(i + 1) % n] = with_ends(b, start=tuple(map(float, pa)))
        elif movable(a):
            segs[i] = with_ends(a, end=tuple(map(float, pb)))
    return segs


def chain_loops(pieces, where: str, *, tol: float):
    """Chain open pieces whose ends meet within `tol` into closed loops.

    Parameters
    ----------
    pieces : list of _Piece
        Open chains and closed loops, in any order and direction.
    where : str
        The file, for error messages.
    tol : float
        Absolute distance within which two ends meet.

    Returns
    -------
    list of (list of Segment, list of str)
        Each loop's segments in order and the source of each.

    Raises
    ------
    ConfigError
        An end that meets no other end within `tol` (named with the nearest
        other end and its distance), or three or more ends at one point.
    """
    loops = []
    open_ = []
    for p in pieces:
        gap = float(np.hypot(*(p.end - p.start)))
        if p.closed or (gap <= tol and (len(p.segments) > 1 or not isinstance(p.segments[0], Line))):
            loops.append((p.segments, [p.source] * len(p.segments)))
        else:
            open_.append(p)
    if not open_:
        return loops
    ends = np.array([q for p in open_ for q in (p.start, p.end)])  # end 2k: start of piece k, 2k+1: its end
    cell = max(tol, 1e-300)
    grid = {}
    keys = np.floor(ends / cell).astype(np.int64)
    for i, (kx, ky) in enumerate(keys):
        grid.setdefault((int(kx), int(ky)), []).append(i)
    partner = np.full(len(ends), -1)
    for i, (kx, ky) in enumerate(keys):
        near = [j for dx in (-1, 0, 1) for dy in (-1, 0, 1) for j in grid.get((int(kx) + dx, int(ky) + dy), ())
                if j != i and np.hypot(*(ends[j] - ends[i])) <= tol]
        if len(near) > 1:
            names = ", ".join(sorted({open_[j // 2].source for j in [i, *near]}))
            raise ConfigError(
                f"{where}: expected each end to meet exactly one other, got {len(near) + 1} ends meeting at "
                f"{_fmt(ends[i])} ({names}): a branch or a doubled entity")
        if not near:
            d = np.hypot(*(ends - ends[i]).T)
            d[i] = np.inf
            d[i ^ 1] = np.inf
            j = int(np.argmin(d)) if np.isfinite(d).any() else -1
            nearest = (f"; the nearest other end is {_fmt(ends[j])} of {open_[j // 2].source}, "
                       f"{d[j]:.6g} away" if j >= 0 else "")
            raise ConfigError(
                f"{where}: expected closed loops, got an open end at {_fmt(ends[i])} of "
                f"{open_[i // 2].source} that meets no other end within {tol:.3g}{nearest} "
                "(close the gap in the drawing, or raise 'join_gap:' in a part file's outline)")
        partner[i] = near[0]
    used = np.zeros(len(open_), bool)
    for k0 in range(len(open_)):
        if used[k0]:
            continue
        segs, srcs = [], []
        k, forward = k0, True
        while not used[k]:
            used[k] = True
            piece = open_[k]
            chain = piece.segments if forward else [reverse_segment(s) for s in piece.segments[::-1]]
            segs += chain
            srcs += [piece.source] * len(chain)
            out_end = 2 * k + 1 if forward else 2 * k
            j = int(partner[out_end])
            k, forward = j // 2, j % 2 == 0
        loops.append((segs, srcs))
    return loops


def _classify(loops, where, close_tol_rel, *, pick=None, pick_hint="", pick_key="handle", file="", texts=0):
    """Sample the loops, find the outline and the holes directly inside it.

    The outline is the one outer loop, or the loop through the entity
    labelled `pick` (a DXF handle's or an SVG id's label), which may lie
    inside other loops (a part on a nesting sheet, in a bin, in a drawing
    frame): the loops outside it are then ignored. `file` (the drawing's
    name) and `texts` (how many text entities the drawing holds) go into
    the advice on a drawing frame (:func:`_pick_advice`, :func:`_sparse_frame`).
    """
    import shapely
    from shapely.geometry import Polygon

    built = []
    for segs, srcs in loops:
        segs = _join(segs)
        try:
            sampled = sample_segments(segs, where=f"{where}: loop of {srcs[0]}", close_tol=close_tol_rel)
        except GeometryError:
            continue  # a loop without area (a line drawn there and back) bounds nothing
        poly = Polygon(sampled.points)
        if not poly.is_valid:
            why = self_crossing(sampled.points) or shapely.validation.explain_validity(poly)
            raise GeometryError(f"{where}: expected simple loops, got a self-intersecting loop of "
                                f"{srcs[0]} ({why})")
        if poly.area <= 0:
            continue
        built.append((Loop(tuple(segs), tuple(srcs), sampled, float(poly.area)), poly))
    if not built:
        raise ConfigError(f"{where}: expected a closed outline, got no closed loop with an area")
    inside = [[j for j, (_, q) in enumerate(built) if j != i and q.contains(p)] for i, (_, p) in enumerate(built)]
    for i, c in enumerate(inside):
        twin = next((j for j in c if i in inside[j]), None)
        if twin is not None:     # each inside the other: the same loop drawn twice
            raise ConfigError(f"{where}: expected each loop drawn once, got the loops of {built[i][0].label} and "
                              f"{built[twin][0].label} on top of each other (a doubled entity)")
    depth = [len(c) for c in inside]
    roots = [i for i, c in enumerate(inside) if not c]
    if pick is not None:
        # the loop through the picked entity is the outline (the outermost, when it makes several)
        chosen = [i for i, (lp, _) in enumerate(built) if pick in lp.sources]
        if not chosen:
            raise ConfigError(f"{where}: expected the {pick_key} to lie on a closed loop, got {pick} on none")
        root = min(chosen, key=lambda i: depth[i])
    elif len(roots) > 1:
        labels = ", ".join(built[i][0].label for i in roots[:8]) + (", ..." if len(roots) > 8 else "")
        raise ConfigError(f"{where}: expected one outer loop, got {len(roots)} ({labels}){pick_hint}")
    else:
        root = roots[0]
    # its holes: the loops directly inside it; a loop inside one of those is a part inside a part
    within = [i for i, c in enumerate(inside) if root in c]
    children = [i for i in within if depth[i] == depth[root] + 1]
    deeper = [i for i in within if depth[i] > depth[root] + 1]
    outline = built[root][0]
    warnings = ()
    if deeper:
        parents = [i for i in children if any(i in inside[j] for j in deeper)]
        names = _pick_names(built, parents, pick_key)
        if _is_rectangle(outline):
            raise ConfigError(f"{where}: expected one part, got the outline {outline.label} that looks like a drawing "
                              f"frame or a bin: it holds the closed loops {names} (each with holes of its own); "
                              + _pick_advice(pick_key, _pick_name(built[parents[0]][0], pick_key), file))
        raise GeometryError(f"{where}: expected holes in the outline, got a loop of {built[deeper[0]][0].label} "
                            f"inside a hole (a part inside a part); give `{pick_key}: "
                            f"{_pick_name(built[parents[0]][0], pick_key)}` to pick the part it is a hole of")
    if pick is None and len(children) > 1 and _is_rectangle(outline):
        block = [i for i in children if _is_rectangle(built[i][0]) and _near_edge(built[i][1], built[root][1])]
        if block:
            rest = sorted((i for i in children if i not in block), key=lambda i: -built[i][0].area) or block
            warnings = (f"{where}: the outline {outline.label} looks like a drawing frame: it holds the closed loops "
                        f"{_pick_names(built, children, pick_key)}, not all holes of one part (the rectangle "
                        f"{built[block[0]][0].label} at its edge looks like a title block); "
                        + _pick_advice(pick_key, _pick_name(built[rest[0]][0], pick_key), file),)
    elif pick is None and children and texts and _is_rectangle(outline):
        warnings = _sparse_frame(built, root, children, where, pick_key, file, texts)
    return outline, tuple(built[i][0] for i in children), warnings


#: Holes of a rectangular outline that together cover at most this fraction of it, in a drawing that
#: holds text, are more likely a part inside a drawing frame than the holes of a plate.
FRAME_FILL = 0.05


def _pick_advice(key, name, file) -> str:
    """How to pick the part `name` by `key` (``handle`` or ``id``) from the drawing `file`.

    Examples
    --------
    >>> print(_pick_advice("handle", "31", "framed.dxf").replace(", or", ",\\n or"))
    give `handle: 31` to pick one part (in a part file: `outline: {dxf: framed.dxf, handle: 31}`,
     or `feederplan import framed.dxf --handle 31`)
    """
    kind = "dxf" if key == "handle" else "svg_file"
    if not file or name.startswith("<"):
        return f"give `{key}: {name}` to pick one part (in a part file's `outline: {{{kind}: ...}}`)"
    return (f"give `{key}: {name}` to pick one part (in a part file: `outline: {{{kind}: {file}, {key}: {name}}}`, "
            f"or `feederplan import {file} --{key} {name}`)")


def _sparse_frame(built, root, children, where, pick_key, file, texts):
    """The warning for a rectangle whose few small holes, beside text, look like parts in a drawing frame."""
    outline = built[root][0]
    fill = sum(built[i][0].area for i in children) / outline.area
    if fill > FRAME_FILL:
        return ()
    biggest = max(children, key=lambda i: built[i][0].area)
    loops, cover = ("loop", "covers") if len(children) == 1 else ("loops", "cover")
    names = _pick_names(built, children, pick_key)
    return (f"{where}: the outline {outline.label} looks like a drawing frame, not a plate with "
            f"{'a hole' if len(children) == 1 else 'holes'}: its closed {loops} {names} "
            f"{cover} {100 * fill:.2g}% of it, and the drawing holds text ({texts} text "
            f"entit{'y' if texts == 1 else 'ies'}); if the part is the loop, "
            + _pick_advice(pick_key, _pick_name(built[biggest][0], pick_key), file),)


#: A loop within this fraction of the frame's shorter side from the frame's edge touches it (a title block).
TITLE_BLOCK_GAP = 0.02
#: Relative area within which a loop of lines is the rectangle it fits in.
RECTANGLE_TOL = 1e-9


def _is_rectangle(loop) -> bool:
    """True for a loop of straight lines that fills its smallest enclosing rectangle."""
    import shapely

    if not all(isinstance(s, Line) for s in loop.segments):
        return False
    box = shapely.Polygon(loop.sampled.points).minimum_rotated_rectangle
    return abs(box.area - loop.area) <= RECTANGLE_TOL * box.area


def _near_edge(inner, frame) -> bool:
    """True when the polygon `inner` comes within TITLE_BLOCK_GAP of the frame's edge."""
    x0, y0, x1, y1 = frame.bounds
    return frame.exterior.distance(inner) <= TITLE_BLOCK_GAP * min(x1 - x0, y1 - y0)


def _pick_name(loop, key) -> str:
    """What to give as `key` (``handle`` or ``id``) to pick `loop`: ``"2B"`` of ``"LWPOLYLINE 2B"``."""
    label = loop.label
    if key == "id":
        return label.split("#", 1)[1] if "#" in label else f"<an id for {label}>"
    return label.rsplit(" ", 1)[-1]


def _pick_names(built, indices, key, most=8) -> str:
    names = [_pick_name(built[i][0], key) for i in indices[:most]]
    return ", ".join(names) + (", ..." if len(indices) > most else "")


# ---------------------------------------------------------------------------
# Both readers: chain, classify, the result
# ---------------------------------------------------------------------------


def _finish(pieces, where, tolerance, scale, units, note, *, pick=None, pick_hint="", pick_key="handle",
            matrix=None, file="", texts=0):
    """Scale the pieces to the part's units, chain, classify; the CadOutline."""
    m = np.diag([scale, scale]) if matrix is None else matrix
    if not np.allclose(m, np.eye(2), rtol=0, atol=0):
        for p in pieces:
            p.segments = transform_segments(p.segments, m)
    extent = outline_extent(pieces)
    if tolerance is None:
        tol = CHAIN_TOL * max(1.0, extent)
    else:
        tol = float(tolerance) * abs(np.linalg.det(m)) ** 0.5
    loops = chain_loops(pieces, where, tol=tol)
    rel = max(tol / max(1.0, extent), 1e-12)
    outer, holes, warnings = _classify(loops, where, rel, pick=pick, pick_hint=pick_hint, pick_key=pick_key,
                                       file=file, texts=texts)
    note += f"; outline of {len(outer.segments)} segments" + (f", {len(holes)} hole{'s' * (len(holes) != 1)}"
                                                               if holes else ", no holes")
    return CadOutline(outer, holes, units, note, rel, warnings)

"""Plotly figures for the browser app: the part, the PSD, the vote curve, the extended PSD, a plan's
animation, a conveyor layout and a CoM map.

Each function takes library results (a :class:`~feederplan.geometry.part.Part`, a
:class:`~feederplan.mechanics.vote.VoteCurve`, a :class:`~feederplan.planning.plan.Plan`, a
:class:`~feederplan.studies.com_map.ComMap`) and returns a ``plotly.graph_objects.Figure``; nothing
here plans or re-derives mechanics, it asks the library (``push_stability_diagram``,
``extended_psd``, ``critical_mu``, ``push_function``, the models' ``shift`` and ``step_function``,
``layout_geometry``). Radians inside, degrees on the axes and in hover texts; lengths in the
part's units. They mirror the matplotlib pictures of :mod:`feederplan.drawing`.

Every trace carries ``meta={"role": ...}``, a stable key the page (and the tests) can find it by
(:func:`traces_by_role`); trace ``name`` is legend text and may change. Every figure sets
``layout.uirevision`` (zoom and pan survive updates of the same kind of figure).

The editable centre of mass
---------------------------
:func:`part_figure` draws the centre of mass's tolerance disc as the layout circle shape named
``"com"``, always ``layout.shapes[COM_SHAPE_INDEX]`` (index 0). With the page's
``dcc.Graph(config={"editable": True, "edits": {"shapePosition": True}})`` the user drags it, and
the graph's ``relayoutData`` then holds ``{"shapes[0].x0": ..., "shapes[0].x1": ...,
"shapes[0].y0": ..., "shapes[0].y1": ...}``; :func:`com_from_relayout` turns that into the new
centre. The page then makes the part with :func:`feederplan.studies.com_map.part_with_com`, which
raises :class:`~feederplan.errors.GeometryError` for a centre outside the convex hull.

Drawing a part
--------------
:func:`empty_canvas_figure` is a canvas in Plotly's ``drawclosedpath`` mode; each closed path the
user draws arrives in ``relayoutData["shapes"]`` (an SVG path ``"M1,2L3,4L5,6Z"``), an edited one
as ``relayoutData["shapes[k].path"]``; :func:`drawn_polygon_from_relayout` reads the vertices.

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations", IJRR 5(3), 1986.
.. [2] R. C. Brost, "Automatic grasp planning in the presence of uncertainty", IJRR 7(1), 1988.
.. [3] K. Y. Goldberg, "Orienting polygonal parts without sensors", Algorithmica 10, 1993.
.. [4] The seed paper: "Qualitative transitions in object reorienting behaviour, Part 1: the
   effects of varying friction" (the extended PSD, figure 12).
"""

from __future__ import annotations

import math
import re
from typing import Optional

import numpy as np
import plotly.graph_objects as go
from plotly.colors import sample_colorscale

from ..drawing.part import symmetry_title
from ..drawing.psd import LINK_TOL, link_rows
from ..drawing.style import (
    ANTICLOCKWISE_COLOR,
    BELT_FACE,
    CLOCKWISE_COLOR,
    COM_COLOR,
    CONE_COLOR,
    CONVERGENT_COLOR,
    CRITICAL_COLOR,
    DIVERGENT_COLOR,
    FENCE_COLOR,
    PART_EDGE,
    PART_FACE,
    PLAN_COLOR,
    TRANSLATION_COLOR,
)
from ..errors import ConfigError
from ..mechanics.critical import critical_mu, extended_psd
from ..mechanics.friction import Friction
from ..mechanics.funnels import effective_direction, push_function
from ..mechanics.psd import push_stability_diagram
from ..mechanics.vote import TWO_PI, wrap
from ..planning.arcs import lifted_outcome
from ..planning.layout import START_ORIENTATION, layout_geometry, rotation

__all__ = [
    "COM_SHAPE_INDEX", "COM_HANDLE", "FRAME_MS", "CURVE_SAMPLES", "PSD_BOUNDARY_STEP_DEG", "JUMP_DEG",
    "traces_by_role", "for_page", "part_figure", "com_from_relayout", "drawn_polygon_from_relayout",
    "empty_canvas_figure",
    "psd_figure", "vote_figure", "epsd_figure", "plan_animation", "layout_figure", "com_map_figure",
]

#: The index of the centre of mass's circle shape in :func:`part_figure`'s ``layout.shapes``.
COM_SHAPE_INDEX = 0
#: The smallest radius the ``"com"`` circle is drawn with (fraction of the part's size), so a zero
#: tolerance still leaves something to grab.
COM_HANDLE = 0.03
#: Duration (ms) of one animation frame: 24 frames of a push take about 1.4 s.
FRAME_MS = 90
#: Samples of psi over the circle in :func:`vote_figure` (the knots are added).
CURVE_SAMPLES = 1440
#: Row spacing (deg) of the convergent and divergent points in :func:`psd_figure`.
PSD_BOUNDARY_STEP_DEG = 2.0
#: A change of psi larger than this between samples (deg) breaks the line (a jump of the curve).
JUMP_DEG = 5.0
#: Tolerance (radians) of "an extremum lies at this knot" in :func:`vote_figure`.
EXTREMUM_TOL = 1e-9

_LEGEND_BELOW = dict(orientation="h", yanchor="top", y=-0.16, xanchor="left", x=0.0)


#: The parts of plotly's default template that these figures use (the layout keys of their 2-D axes, 3-D
#: scene and colour bars; the trace types they draw): what :func:`for_page` sends with each figure.
_PAGE_TEMPLATE_LAYOUT = ("autotypenumbers", "colorway", "font", "hovermode", "hoverlabel", "paper_bgcolor",
                         "plot_bgcolor", "coloraxis", "colorscale", "xaxis", "yaxis", "scene", "shapedefaults",
                         "annotationdefaults", "title")
_PAGE_TEMPLATE_TRACES = ("scatter", "heatmap", "surface", "mesh3d", "scatter3d")
_TEMPLATES = {}


def _template(kind: str) -> dict:
    """Plotly's default template (``"whole"``, as a ``go.Figure`` carries it) or its parts these figures use."""
    if not _TEMPLATES:
        whole = go.Figure().layout.template.to_plotly_json()
        _TEMPLATES["whole"] = whole
        _TEMPLATES["page"] = {
            "layout": {k: v for k, v in whole["layout"].items() if k in _PAGE_TEMPLATE_LAYOUT},
            "data": {k: v for k, v in whole["data"].items() if k in _PAGE_TEMPLATE_TRACES}}
    return _TEMPLATES[kind]


def _figure(data: list, layout: dict, as_dict: bool):
    """A figure of plain-dict traces and layout: as a dict (with plotly's default template, which a
    ``go.Figure`` carries too, so that both look the same), or as a ``go.Figure``."""
    if not as_dict:
        return go.Figure(data=data, layout=layout)
    return {"data": data, "layout": {**layout, "template": _template("whole")}}


def _typed_array(a: np.ndarray) -> dict:
    """The numeric array ``a`` as plotly.js's typed-array spec: its bytes (little-endian) in base64.

    Integers go as the smallest of one, two or four bytes that holds them (beyond, as doubles);
    floats as doubles (single precision as singles), NaN included: plotly.js reads a NaN as a gap,
    as it reads JSON's null.
    """
    import base64

    a = np.asarray(a)
    if a.dtype.kind in "iu":
        lo, hi = (int(a.min()), int(a.max())) if a.size else (0, 0)
        dtype = next((d for d in ("i1", "i2", "i4") if np.iinfo(d).min <= lo and hi <= np.iinfo(d).max), "f8")
    else:
        dtype = "f4" if a.dtype == np.float32 else "f8"
    a = np.ascontiguousarray(a, dtype=np.dtype(dtype).newbyteorder("<"))
    spec = {"dtype": dtype, "bdata": base64.b64encode(a.tobytes()).decode("ascii")}
    if a.ndim == 2:
        spec["shape"] = f"{a.shape[0]}, {a.shape[1]}"
    return spec


def _sendable(trace: dict) -> dict:
    """``trace`` with its numeric arrays (``x``, ``y``, ``z``, ...; 1-D or 2-D) as typed arrays."""
    return {k: (_typed_array(v) if isinstance(v, np.ndarray) and v.dtype.kind in "iuf" and 1 <= v.ndim <= 2
                else v) for k, v in trace.items()}


def for_page(fig) -> dict:
    """``fig`` (a ``go.Figure`` or one of this module's figure dicts) as the page sends it: a dict whose
    template holds only the parts of plotly's default these figures use, and whose traces' numeric
    arrays (an animation's frames' too) go as typed arrays.

    The same picture for about half the bytes: plotly's whole template is 7.1 KB a figure, half of it
    for trace types and subplots drawn nowhere here; a 2 deg PSD's 16200 cells are 57 KB as JSON
    numbers against 22 KB as base64 bytes, and a double as JSON takes up to 24 characters against
    under 11. (A ``go.Figure`` of plotly 6 or later sends its arrays so already.)

    Examples
    --------
    >>> d = for_page(go.Figure(go.Heatmap(z=np.array([[0, 1], [-1, 0]]), meta={"role": "psd"})))
    >>> d["data"][0]["z"]["dtype"], d["data"][0]["z"]["shape"], sorted(d["layout"]["template"]["data"])
    ('i1', '2, 2', ['heatmap', 'mesh3d', 'scatter', 'scatter3d', 'surface'])
    >>> for_page({"data": [{"type": "scatter", "x": np.array([0.5, np.nan])}], "layout": {}})["data"][0]["x"]
    {'dtype': 'f8', 'bdata': 'AAAAAAAA4D8AAAAAAAD4fw=='}
    """
    d = fig.to_plotly_json() if isinstance(fig, go.Figure) else dict(fig)
    d["data"] = [_sendable(t) for t in d.get("data", [])]
    if d.get("frames"):
        d["frames"] = [{**fr, "data": [_sendable(t) for t in fr.get("data", [])]} for fr in d["frames"]]
    d["layout"] = {**d.get("layout", {}), "template": _template("page")}
    return d


def traces_by_role(fig: go.Figure, role: str) -> list:
    """The traces of ``fig`` whose ``meta["role"]`` is ``role``, in drawing order.

    Examples
    --------
    >>> fig = go.Figure([go.Scatter(x=[0], y=[0], meta={"role": "com"}), go.Scatter(x=[1], y=[1])])
    >>> [float(t.x[0]) for t in traces_by_role(fig, "com")], traces_by_role(fig, "hull")
    ([0.0], [])
    """
    return [t for t in fig.data if isinstance(t.meta, dict) and t.meta.get("role") == role]


def _ring(points) -> np.ndarray:
    """A closed polyline: the points with the first repeated at the end."""
    p = np.asarray(points, dtype=float)
    return np.vstack([p, p[:1]])


def _rings(polygons) -> tuple:
    """(x, y) of several closed polygons in one trace, separated by NaN."""
    xs, ys = [], []
    for p in polygons:
        r = _ring(p)
        xs += [*r[:, 0], np.nan]
        ys += [*r[:, 1], np.nan]
    return np.array(xs[:-1] if xs else []), np.array(ys[:-1] if ys else [])


def _segments(segs) -> tuple:
    """(x, y) of line segments (k, 2, 2) in one trace, separated by NaN."""
    s = np.asarray(segs, dtype=float).reshape(-1, 2, 2)
    if not len(s):
        return np.array([]), np.array([])
    pts = np.concatenate([s, np.full((len(s), 1, 2), np.nan)], axis=1).reshape(-1, 2)[:-1]
    return pts[:, 0], pts[:, 1]


def _kept_vertices(points, tol: float) -> np.ndarray:
    """Indices (ascending) of the vertices of the closed outline ``points`` that a drawing needs.

    The others lie within ``tol`` of the polygon of the kept ones (Ramer-Douglas-Peucker): a sampled
    curve of a thousand points drawn a few hundred pixels wide keeps what a pixel can show, a
    polygon keeps every corner.
    """
    p = np.asarray(points, dtype=float)
    n = len(p)
    if n <= 8 or not tol > 0:
        return np.arange(n)
    far = int(np.argmax(np.hypot(*(p - p[0]).T)))
    keep = np.zeros(n, dtype=bool)
    keep[[0, far]] = True
    stack = [(0, far), (far, n)]            # n stands for vertex 0 again (the ring closes)
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        q = p[a + 1:b]
        u, v = p[a], p[b % n]
        d = v - u
        L = math.hypot(*d)
        if L > 0:
            dist = np.abs(d[0] * (q[:, 1] - u[1]) - d[1] * (q[:, 0] - u[0])) / L
        else:
            dist = np.hypot(*(q - u).T)
        k = int(np.argmax(dist))
        if dist[k] > tol:
            m = a + 1 + k
            keep[m] = True
            stack += [(a, m), (m, b)]
    return np.nonzero(keep)[0]


def _polylines(lines) -> tuple:
    """(x, y) of several polylines (each (k, 2)) in one trace, separated by NaN."""
    if not len(lines):
        return np.array([]), np.array([])
    pts = np.concatenate([np.vstack([np.asarray(line, dtype=float), [[np.nan, np.nan]]]) for line in lines])[:-1]
    return pts[:, 0], pts[:, 1]


def _break_jumps(x, y, jump) -> tuple:
    """Insert NaN between samples whose y changes by more than ``jump`` (a jump of the curve)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    cut = np.nonzero(np.abs(np.diff(y)) > jump)[0] + 1
    return np.insert(x, cut, np.nan), np.insert(y, cut, np.nan)


def _geometry_axes_dicts(units: str, lo, hi, *, x_title: str = "x", y_title: str = "y") -> tuple:
    """(xaxis, yaxis) of a figure drawn to scale: equal aspect, fixed ranges and unit titles."""
    return (dict(range=[float(lo[0]), float(hi[0])], title=dict(text=f"{x_title} ({units})"), zeroline=False,
                 constrain="domain"),
            dict(range=[float(lo[1]), float(hi[1])], title=dict(text=f"{y_title} ({units})"), zeroline=False,
                 scaleanchor="x", scaleratio=1, constrain="domain"))


def _geometry_axes(fig: go.Figure, units: str, lo, hi, *, x_title: str = "x", y_title: str = "y") -> None:
    """Equal aspect, fixed ranges and unit titles for a figure drawn to scale."""
    xaxis, yaxis = _geometry_axes_dicts(units, lo, hi, x_title=x_title, y_title=y_title)
    fig.update_xaxes(**xaxis)
    fig.update_yaxes(**yaxis)


def _friction(mu) -> Friction:
    """A :class:`Friction` from a Friction, one number or a (lo, hi) pair."""
    if isinstance(mu, Friction):
        return mu
    if isinstance(mu, (tuple, list, np.ndarray)):
        if len(mu) != 2:
            raise ConfigError(f"mu: expected one number or a range (lo, hi), got {list(mu)!r}")
        return Friction(float(mu[0]), float(mu[1]))
    return Friction(float(mu))


def _mu_text(f: Friction) -> str:
    return f"μ = {f.mu_lo:g}" if not f.is_range else f"μ = {f.mu_lo:g} to {f.mu_hi:g}"


# -- the part --------------------------------------------------------------------------------------------


def part_figure(part, *, com_tolerance: float = 0.0, editable: bool = True, symmetry: int | None = None) -> go.Figure:
    """The part to scale: outline, holes, convex hull, centre of mass and its draggable tolerance disc.

    Parameters
    ----------
    part : Part
    com_tolerance : float
        Radius (the part's units) of the centre of mass's tolerance disc; it is drawn at least
        :data:`COM_HANDLE` x the part's size, so that there is always a handle to drag.
    editable : bool
        Mark the ``"com"`` shape editable (the page also needs ``config={"editable": True,
        "edits": {"shapePosition": True}}``).
    symmetry : int, optional
        The symmetry the plans use (the planned part's of the tolerance class); the title names
        it where it is more than the drawing's. Default ``part.symmetry``.

    Returns
    -------
    go.Figure
        Traces (by ``meta["role"]``): ``"outline"`` (filled, closed: ``len(part.outline) + 1``
        points), ``"holes"`` (one trace, NaN between holes; absent without holes), ``"hull"``
        (dashed, closed), ``"edges"`` (hull side numbers, polygons only), ``"com"`` (the marker),
        ``"hull centroid"`` (only where it differs from the centre of mass). Shape
        ``layout.shapes[COM_SHAPE_INDEX]`` is the circle named ``"com"`` centred on the centre of
        mass; read a drag with :func:`com_from_relayout`.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> fig = part_figure(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), com_tolerance=0.1)
    >>> s = fig.layout.shapes[COM_SHAPE_INDEX]
    >>> s.name, (s.x0 + s.x1) / 2, (s.y0 + s.y1) / 2, round((s.x1 - s.x0) / 2, 12)
    ('com', 1.0, 0.5, 0.1)
    """
    size = part.size
    units = part.units
    fig = go.Figure()
    ring = _ring(part.outline)
    fig.add_trace(go.Scatter(x=ring[:, 0], y=ring[:, 1], mode="lines", fill="toself", fillcolor=PART_FACE,
                             line=dict(color=PART_EDGE, width=2), name="outline", meta={"role": "outline"},
                             hovertemplate=f"outline<br>(%{{x:.4g}}, %{{y:.4g}}) {units}<extra></extra>"))
    if part.holes:
        hx, hy = _rings(part.holes)
        fig.add_trace(go.Scatter(x=hx, y=hy, mode="lines", fill="toself", fillcolor="white",
                                 line=dict(color=PART_EDGE, width=1.5), name="holes", meta={"role": "holes"},
                                 hovertemplate=f"hole<br>(%{{x:.4g}}, %{{y:.4g}}) {units}<extra></extra>"))
    hull = _ring(part.hull)
    fig.add_trace(go.Scatter(x=hull[:, 0], y=hull[:, 1], mode="lines", line=dict(color="#595959", width=1.2,
                             dash="dash"), name="convex hull", meta={"role": "hull"},
                             hovertemplate=f"hull vertex<br>(%{{x:.4g}}, %{{y:.4g}}) {units}<extra></extra>"))
    if not part.curved:     # the sides of a sampled curve refer to nothing a user sees
        a = part.hull
        d = np.roll(a, -1, axis=0) - a
        normal = np.column_stack([d[:, 1], -d[:, 0]]) / np.hypot(d[:, 0], d[:, 1])[:, None]
        mid = 0.5 * (a + np.roll(a, -1, axis=0)) + 0.05 * size * normal
        fig.add_trace(go.Scatter(x=mid[:, 0], y=mid[:, 1], mode="text", text=[str(i) for i in range(len(a))],
                                 textfont=dict(color=PART_EDGE, size=11), name="hull side (index)",
                                 meta={"role": "edges"}, hovertemplate="hull side %{text}<extra></extra>"))
    c = [float(v) for v in part.com]
    fig.add_trace(go.Scatter(x=[c[0]], y=[c[1]], mode="markers", marker=dict(color=COM_COLOR, size=10,
                             line=dict(color="white", width=1)), name="centre of mass c", meta={"role": "com"},
                             hovertemplate=(f"centre of mass<br>({c[0]:.4g}, {c[1]:.4g}) {units}"
                                            + (f"<br>tolerance {com_tolerance:.3g} {units}" if com_tolerance else "")
                                            + "<extra></extra>")))
    hc = part.hull_centroid
    if np.hypot(*(hc - np.asarray(c))) > 1e-6 * size:
        fig.add_trace(go.Scatter(x=[hc[0]], y=[hc[1]], mode="markers", marker=dict(symbol="x", color="#737373",
                                 size=9), name="hull centroid (not c)", meta={"role": "hull centroid"},
                                 hovertemplate=f"hull centroid<br>({hc[0]:.4g}, {hc[1]:.4g}) {units}<extra></extra>"))
    r = max(float(com_tolerance), COM_HANDLE * size)
    fig.add_shape(type="circle", xref="x", yref="y", x0=c[0] - r, x1=c[0] + r, y0=c[1] - r, y1=c[1] + r,
                  name="com", editable=bool(editable), layer="above", line=dict(color=COM_COLOR, width=1.5),
                  fillcolor="rgba(214, 39, 40, 0.18)")
    pad = 0.12 * size
    _geometry_axes(fig, units, part.hull.min(axis=0) - pad, part.hull.max(axis=0) + pad)
    words = symmetry_title(part.symmetry, symmetry)
    title = part.name + (f" ({words})" if words else "")
    if editable:
        title += "<br><sup>drag the red disc to move the centre of mass</sup>"
    # the legend below the x axis's title (the plot is short in the page: -0.16 of it put the two together)
    fig.update_layout(title=dict(text=title), legend={**_LEGEND_BELOW, "y": -0.3}, uirevision=f"part:{part.name}",
                      margin=dict(l=60, r=20, t=70, b=95), plot_bgcolor="white")
    return fig


_SHAPE_KEY = re.compile(r"^shapes\[(\d+)\]\.(x0|x1|y0|y1|path)$")


def com_from_relayout(relayout: Optional[dict], part) -> Optional[tuple]:
    """The new centre of mass (x, y) from the ``relayoutData`` of a dragged ``"com"`` circle, or None.

    Parameters
    ----------
    relayout : dict or None
        The graph's ``relayoutData``: after a drag, ``{"shapes[0].x0": ..., "shapes[0].x1": ...,
        "shapes[0].y0": ..., "shapes[0].y1": ...}`` (``COM_SHAPE_INDEX`` is 0); a full
        ``{"shapes": [...]}`` list is searched for the shape named ``"com"``.
    part : Part
        The part the figure was drawn for: an axis the relayout does not mention keeps its centre
        of mass coordinate.

    Returns
    -------
    (float, float) or None
        None when the relayout does not move the ``"com"`` shape (a zoom, an autorange, None).
        The point is not checked: :func:`feederplan.studies.com_map.part_with_com` refuses one
        outside the hull.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> com_from_relayout({"shapes[0].x0": 0.25, "shapes[0].x1": 0.75, "shapes[0].y0": 0.25,
    ...                    "shapes[0].y1": 0.5}, rect)
    (0.5, 0.375)
    >>> com_from_relayout({"xaxis.range[0]": 0.0}, rect) is None, com_from_relayout(None, rect) is None
    (True, True)
    """
    if not relayout:
        return None
    shapes = relayout.get("shapes")
    if isinstance(shapes, list):
        for s in shapes:
            if isinstance(s, dict) and s.get("name") == "com" and all(k in s for k in ("x0", "x1", "y0", "y1")):
                return (0.5 * (float(s["x0"]) + float(s["x1"])), 0.5 * (float(s["y0"]) + float(s["y1"])))
    got = {}
    for key, value in relayout.items():
        m = _SHAPE_KEY.match(str(key))
        if m and int(m.group(1)) == COM_SHAPE_INDEX and m.group(2) != "path":
            got[m.group(2)] = float(value)
    if not got:
        return None
    c = np.asarray(part.com, dtype=float)
    x = 0.5 * (got["x0"] + got["x1"]) if "x0" in got and "x1" in got else float(c[0])
    y = 0.5 * (got["y0"] + got["y1"]) if "y0" in got and "y1" in got else float(c[1])
    return (x, y)


_PATH_TOKEN = re.compile(r"[MLZmlz]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _path_vertices(path: str) -> Optional[list]:
    """The vertices of an SVG path of absolute M, L and Z commands (Plotly's closed paths), or None."""
    tokens = _PATH_TOKEN.findall(path or "")
    if re.sub(r"[\s,]", "", path or "") != "".join(tokens):
        return None                      # commands other than M, L, Z (arcs, curves): not a polygon
    pts, nums = [], []
    for t in tokens + ["Z"]:
        if t in "MLZmlz":
            if t in "mlz" and t != "z":
                return None              # relative commands: Plotly does not draw them
            if len(nums) % 2:
                return None
            pts += [[nums[i], nums[i + 1]] for i in range(0, len(nums), 2)]
            nums = []
        else:
            nums.append(float(t))
    if len(pts) > 1 and pts[0] == pts[-1]:
        pts = pts[:-1]
    return pts if len({tuple(p) for p in pts}) >= 3 else None


def drawn_polygon_from_relayout(relayout: Optional[dict]) -> Optional[list]:
    """The vertices ``[[x, y], ...]`` of the closed path the user drew (or edited) last, or None.

    Parameters
    ----------
    relayout : dict or None
        ``relayoutData`` of a figure in ``drawclosedpath`` mode (:func:`empty_canvas_figure`): a
        new drawing gives ``{"shapes": [..., {"type": "path", "path": "M1,2L3,4L5,6Z", ...}]}``,
        an edited one ``{"shapes[k].path": "M..."}``.

    Returns
    -------
    list of [float, float] or None
        The vertices in drawing order, the closing point not repeated (``make_part`` takes either
        orientation); None without a path of at least 3 distinct points.

    Examples
    --------
    >>> drawn_polygon_from_relayout({"shapes": [{"type": "path", "path": "M1,2L3,4L5,6Z"}]})
    [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]
    >>> drawn_polygon_from_relayout({"shapes[0].path": "M0,0L10,0L10,5L0,5Z"})
    [[0.0, 0.0], [10.0, 0.0], [10.0, 5.0], [0.0, 5.0]]
    >>> drawn_polygon_from_relayout({"shapes": []}) is None, drawn_polygon_from_relayout(None) is None
    (True, True)
    """
    if not relayout:
        return None
    shapes = relayout.get("shapes")
    if isinstance(shapes, list):
        for s in reversed(shapes):
            if isinstance(s, dict) and s.get("type", "path") == "path" and s.get("path"):
                return _path_vertices(str(s["path"]))
        return None
    edited = [(int(m.group(1)), v) for k, v in relayout.items()
              if (m := _SHAPE_KEY.match(str(k))) and m.group(2) == "path"]
    if not edited:
        return None
    return _path_vertices(str(max(edited)[1]))


def empty_canvas_figure(size: float = 100) -> go.Figure:
    """An empty equal-aspect canvas (0..size on both axes) in ``drawclosedpath`` mode, to draw a part.

    The page adds ``config={"modeBarButtonsToAdd": ["drawclosedpath", "eraseshape"]}``; read the
    drawing with :func:`drawn_polygon_from_relayout`.

    Examples
    --------
    >>> fig = empty_canvas_figure(50)
    >>> fig.layout.dragmode, list(fig.layout.xaxis.range), len(fig.data)
    ('drawclosedpath', [0.0, 50.0], 0)
    """
    s = float(size)
    fig = go.Figure()
    fig.update_xaxes(range=[0.0, s], title_text="x", showgrid=True, gridcolor="#e5e5e5", zeroline=False,
                     constrain="domain")
    fig.update_yaxes(range=[0.0, s], title_text="y", showgrid=True, gridcolor="#e5e5e5", zeroline=False,
                     scaleanchor="x", scaleratio=1, constrain="domain")
    fig.update_layout(title=dict(text="Draw the part: click each corner, click the first one again to close"),
                      dragmode="drawclosedpath", uirevision="canvas", plot_bgcolor="white",
                      newshape=dict(line=dict(color=PART_EDGE, width=2), fillcolor=PART_FACE, opacity=0.8),
                      margin=dict(l=60, r=20, t=60, b=50))
    return fig


# -- the push-stability diagram and the vote curve -------------------------------------------------------


def psd_figure(vote, mu: float, *, resolution_deg: float = 1.0, as_dict: bool = False):
    """The push-stability diagram at friction ``mu``: phi (deg) across, push direction delta (deg) up.

    Parameters
    ----------
    vote : VoteCurve
    mu : float
        Fence friction.
    resolution_deg : float
        PSD pixel size (deg) along both axes; 1 deg is 360 x 180 pixels.
    as_dict : bool
        Return the figure as a plain dict (``data``, ``layout``), which the page sends as it is:
        made as plotly objects, the figure took 20 to 40 ms, most of a knob change on the server.

    Returns
    -------
    go.Figure or dict
        Traces: ``"psd"`` (the heatmap: ``z`` is ``psd.values.T``, shape (n_delta, n_phi); +1 the
        part turns anticlockwise (phi increases), -1 clockwise, 0 it translates; ``x`` and ``y``
        the pixel centres in degrees), ``"cone right"`` and ``"cone left"`` (delta = 90 -+ theta),
        ``"convergent"`` (stable orientations, on rows of delta, each joined to the next row's as
        :func:`feederplan.drawing.plot_psd` joins them: solid lines, NaN between them) and
        ``"divergent"`` (funnel breakpoints, dotted), and ``"convergent points"`` and ``"divergent
        points"`` (markers where a row's point is joined to neither neighbouring row's). Every
        vertex is one of the library's points.

    Examples
    --------
    >>> import feederplan as fp
    >>> vc = fp.vote_curve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> np.asarray(traces_by_role(psd_figure(vc, 0.5, resolution_deg=2), "psd")[0].z).shape
    (90, 180)
    """
    mu = float(mu)
    psd = push_stability_diagram(vote, mu, resolution=math.radians(resolution_deg))
    theta = math.degrees(psd.theta)
    data = []
    colours = [[0.0, CLOCKWISE_COLOR], [1 / 3, CLOCKWISE_COLOR], [1 / 3, TRANSLATION_COLOR],
               [2 / 3, TRANSLATION_COLOR], [2 / 3, ANTICLOCKWISE_COLOR], [1.0, ANTICLOCKWISE_COLOR]]
    data.append(dict(
        type="heatmap", x=np.degrees(psd.phi), y=np.degrees(psd.delta), z=np.ascontiguousarray(psd.values.T),
        zmin=-1.5, zmax=1.5,
        colorscale=colours,
        name="PSD", meta={"role": "psd"},
        colorbar=dict(tickvals=[-1, 0, 1], ticktext=["clockwise", "translation", "anticlockwise"],
                      len=0.6, thickness=14),
        hovertemplate="φ = %{x:.1f}°<br>δ = %{y:.1f}°<br>turn %{z} (+1 anticlockwise, -1 clockwise)<extra></extra>"))
    for role, level, dash in (("cone right", 90.0 - theta, "dashdot"), ("cone left", 90.0 + theta, "dash")):
        data.append(dict(type="scatter", x=[0.0, 360.0], y=[level, level], mode="lines",
                                 line=dict(color=CONE_COLOR, width=2, dash=dash),
                                 name=f"friction cone δ = 90° {'-' if role == 'cone right' else '+'} θ = {level:.1f}°",
                                 meta={"role": role}, hovertemplate=f"{role}: δ = {level:.2f}°<extra></extra>"))
    # convergent / divergent boundaries from the push function of each row's effective direction
    deltas = np.arange(0.5 * PSD_BOUNDARY_STEP_DEG, 180.0, PSD_BOUNDARY_STEP_DEG)
    taus = effective_direction(np.radians(deltas), psd.theta)
    cache = {}
    rows = {"convergent": [], "divergent": []}
    for tau in taus:
        key = float(tau)
        if key not in cache:
            p = push_function(vote, key)
            cache[key] = (np.degrees(np.asarray(p.stable, dtype=float)),
                          np.degrees(np.asarray(p.breakpoints, dtype=float)))
        for role, values in zip(("convergent", "divergent"), cache[key]):
            rows[role].append(values)
    # each row's points joined to the next row's, as drawing.psd draws them: one line a boundary (a
    # marker a point took the browser most of a PSD's drawing), the points where no line goes as markers
    link = math.degrees(LINK_TOL)
    for role, colour, symbol, dash, text in (("convergent", CONVERGENT_COLOR, "circle", "solid", "stable orientation"),
                                             ("divergent", DIVERGENT_COLOR, "diamond", "dot", "funnel breakpoint")):
        lines, lonely = link_rows(rows[role], deltas, link)
        lx, ly = _polylines(lines)
        data.append(dict(type="scatter", x=lx, y=ly, mode="lines", line=dict(color=colour, width=2, dash=dash),
                                 name=f"{role} ({text})", legendgroup=role, meta={"role": role},
                                 hovertemplate=f"{text}<br>φ = %{{x:.2f}}°<br>δ = %{{y:.1f}}°<extra></extra>"))
        data.append(dict(type="scatter", x=lonely[:, 0], y=lonely[:, 1], mode="markers",
                                 marker=dict(color=colour, size=4, symbol=symbol), name=f"{role} ({text})",
                                 legendgroup=role, showlegend=False, meta={"role": f"{role} points"},
                                 hovertemplate=f"{text}<br>φ = %{{x:.2f}}°<br>δ = %{{y:.1f}}°<extra></extra>"))
    layout = dict(xaxis=dict(range=[0.0, 360.0], tickvals=list(range(0, 361, 45)),
                             title=dict(text="orientation φ (deg)")),
                  yaxis=dict(range=[0.0, 180.0], tickvals=list(range(0, 181, 30)),
                             title=dict(text="push direction δ (deg)")),
                  title=dict(text=f"Push-stability diagram, μ = {mu:g} (θ = {theta:.1f}°)"),
                  legend=_LEGEND_BELOW, uirevision="psd", margin=dict(l=60, r=20, t=60, b=60))
    return _figure(data, layout, as_dict)


def vote_figure(vote, friction) -> go.Figure:
    """The vote transition curve psi(phi) (deg) against the friction-cone lines 90 +- theta.

    Parameters
    ----------
    vote : VoteCurve
    friction : Friction, float or (float, float)
        One value, or a range: then both ends' cone lines are drawn and the band between them
        shaded.

    Returns
    -------
    go.Figure
        Traces: ``"psi"`` (x phi in degrees on [0, 360), y ``np.degrees(vote(np.radians(x)))``, NaN
        where the curve jumps), ``"cone left"`` / ``"cone right"`` (one each per end of a range,
        ``meta["mu"]`` says which), ``"normal"`` (90 deg) and ``"extrema"`` (the curve's local
        extrema; a critical friction is where one touches a cone line, mu = tan|psi - 90 deg|,
        in the hover text).

    Examples
    --------
    >>> import feederplan as fp
    >>> vc = fp.vote_curve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> sorted(round(float(t.y[0]), 2) for t in traces_by_role(vote_figure(vc, 0.5), "cone left"))
    [116.57]
    """
    f = _friction(friction)
    n = CURVE_SAMPLES
    phi = np.union1d(np.arange(n) * (TWO_PI / n), np.asarray(vote.phi, dtype=float))
    phi = phi[phi < TWO_PI]
    x, y = _break_jumps(np.degrees(phi), np.degrees(vote(phi)), JUMP_DEG)
    fig = go.Figure()
    fig.add_trace(go.Scatter(x=x, y=y, mode="lines", line=dict(color="black", width=2), name="ψ(φ)",
                             meta={"role": "psi"}, hovertemplate="φ = %{x:.2f}°<br>ψ = %{y:.2f}°<extra></extra>"))
    mus = [f.mu_lo] if not f.is_range else [f.mu_lo, f.mu_hi]
    for m in mus:
        th = math.degrees(math.atan(m))
        for role, level, dash in (("cone left", 90.0 + th, "dash"), ("cone right", 90.0 - th, "dashdot")):
            fig.add_trace(go.Scatter(x=[0.0, 360.0], y=[level, level], mode="lines",
                                     line=dict(color=CONE_COLOR, width=1.6, dash=dash),
                                     name=f"90° {'+' if role == 'cone left' else '-'} θ = {level:.1f}° (μ = {m:g})",
                                     meta={"role": role, "mu": float(m)},
                                     hovertemplate=f"{role}, μ = {m:g}: ψ = {level:.2f}°<extra></extra>"))
    if f.is_range:
        for sign in (1, -1):
            a, b = (90.0 + sign * math.degrees(math.atan(m)) for m in mus)
            fig.add_hrect(y0=min(a, b), y1=max(a, b), fillcolor=CONE_COLOR, opacity=0.12, line_width=0,
                          layer="below")
    fig.add_trace(go.Scatter(x=[0.0, 360.0], y=[90.0, 90.0], mode="lines", line=dict(color="#7f7f7f", width=1,
                             dash="dot"), name="90° (normal push)", meta={"role": "normal"}, hoverinfo="skip"))
    # the extrema at the knots where the curve's limits reach them (exact for polygons)
    ext = np.asarray(vote.extrema(), dtype=float)
    ex, ey = [], []
    for lim in (vote.psi_minus, vote.psi_plus):
        if len(ext):
            hit = np.min(np.abs(np.asarray(lim)[:, None] - ext[None, :]), axis=1) <= EXTREMUM_TOL
            ex += np.degrees(np.asarray(vote.phi)[hit]).tolist()
            ey += np.degrees(np.asarray(lim)[hit]).tolist()
    crit = np.tan(np.abs(np.radians(ey) - 0.5 * np.pi)) if ey else np.array([])
    text = [f"critical μ = {c:.4g}" if c < 1e6 else "critical μ = inf" for c in crit]
    fig.add_trace(go.Scatter(x=ex, y=ey, mode="markers", marker=dict(color=CRITICAL_COLOR, size=7,
                             symbol="diamond"), text=text, name="extrema (critical where on a cone line)",
                             meta={"role": "extrema", "critical_mu": [float(m) for m in critical_mu(vote)]},
                             hovertemplate="extremum ψ = %{y:.2f}° at φ = %{x:.2f}°<br>%{text}<extra></extra>"))
    th_text = ", ".join(f"{math.degrees(math.atan(m)):.1f}°" for m in mus)
    fig.update_xaxes(range=[0.0, 360.0], tickvals=list(range(0, 361, 45)), title_text="orientation φ (deg)")
    fig.update_yaxes(range=[0.0, 180.0], tickvals=list(range(0, 181, 30)), title_text="ψ (deg)")
    fig.update_layout(title=dict(text=f"Vote transition curve, {_mu_text(f)} (θ = {th_text})"),
                      legend=_LEGEND_BELOW, uirevision="vote", margin=dict(l=60, r=20, t=60, b=60),
                      plot_bgcolor="white")
    fig.update_xaxes(showgrid=True, gridcolor="#ebebeb")
    fig.update_yaxes(showgrid=True, gridcolor="#ebebeb")
    return fig


def epsd_figure(vote, mu_max: float, mu_now, *, n_mu: int = 51) -> go.Figure:
    """The extended push-stability diagram in 3-D (phi, delta, mu), the current friction a translucent plane.

    Parameters
    ----------
    vote : VoteCurve
    mu_max : float
        The friction axis runs over [0, mu_max].
    mu_now : float or (float, float) or Friction
        The current friction: a plane, or a slab for a range.
    n_mu : int
        Friction samples of :func:`~feederplan.mechanics.critical.extended_psd`.

    Returns
    -------
    go.Figure
        Traces: ``"psi"`` (the vote curve at mu = 0 and mu_max, 3-D lines), ``"cone right"`` and
        ``"cone left"`` (the planes delta = 90 -+ theta(mu), surfaces), ``"right crossings"`` and
        ``"left crossings"`` (where psi crosses them, ``epsd.right`` / ``epsd.left``),
        ``"critical"`` (the cone lines at each critical mu, ``meta["critical_mu"]``), ``"current
        friction"`` (a surface at mu_now, or a box mesh for a range).

    Examples
    --------
    >>> import feederplan as fp
    >>> vc = fp.vote_curve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> fig = epsd_figure(vc, 1.0, 0.3, n_mu=5)
    >>> traces_by_role(fig, "critical")[0].meta["critical_mu"]
    [0.5]
    """
    now = _friction(mu_now)
    e = extended_psd(vote, float(mu_max), n_mu=int(n_mu))
    mu = np.asarray(e.mu, dtype=float)
    theta = np.degrees(np.arctan(mu))
    fig = go.Figure()
    keep = np.asarray(e.phi) < TWO_PI       # psi(360) is psi(0): the next period
    x, y = _break_jumps(np.degrees(e.phi[keep]), np.degrees(e.psi[keep]), JUMP_DEG)
    for k, z in enumerate((float(mu[0]), float(mu[-1]))):
        fig.add_trace(go.Scatter3d(x=x, y=y, z=np.full_like(x, z), mode="lines", line=dict(color="black", width=3),
                                   name="ψ(φ)", legendgroup="psi", showlegend=k == 0, meta={"role": "psi"},
                                   hovertemplate="φ = %{x:.1f}°<br>ψ = %{y:.1f}°<extra></extra>"))
    X, Z = np.meshgrid([0.0, 360.0], mu)
    for role, sign, colour in (("cone right", -1, CONE_COLOR), ("cone left", 1, PLAN_COLOR)):
        Y = np.repeat((90.0 + sign * theta)[:, None], 2, axis=1)
        fig.add_trace(go.Surface(x=X, y=Y, z=Z, colorscale=[[0, colour], [1, colour]], showscale=False, opacity=0.15,
                                 name=f"δ = 90° {'+' if sign > 0 else '-'} θ", showlegend=True, meta={"role": role},
                                 hovertemplate=f"{role}<br>δ = %{{y:.1f}}°, μ = %{{z:.3g}}<extra></extra>"))
    for role, crossings, sign, colour in (("right crossings", e.right, -1, CONE_COLOR),
                                          ("left crossings", e.left, 1, PLAN_COLOR)):
        px = np.concatenate([np.degrees(np.asarray(c, dtype=float)) for c in crossings])
        pz = np.concatenate([np.full(len(c), m) for c, m in zip(crossings, mu)])
        py = np.concatenate([np.full(len(c), 90.0 + sign * t) for c, t in zip(crossings, theta)])
        fig.add_trace(go.Scatter3d(x=px, y=py, z=pz, mode="markers", marker=dict(color=colour, size=2),
                                   name=f"ψ crosses the {role.split()[0]} cone line", meta={"role": role},
                                   hovertemplate="φ = %{x:.1f}°<br>δ = %{y:.1f}°<br>μ = %{z:.3g}<extra></extra>"))
    crit = [float(m) for m in e.critical_mu]
    cx, cy, cz = [], [], []
    for mc in crit:
        tc = math.degrees(math.atan(mc))
        for s in (-1, 1):
            cx += [0.0, 360.0, np.nan]
            cy += [90.0 + s * tc] * 2 + [np.nan]
            cz += [mc, mc, np.nan]
    fig.add_trace(go.Scatter3d(x=cx, y=cy, z=cz, mode="lines", line=dict(color=CRITICAL_COLOR, width=4, dash="dash"),
                               name="critical friction", meta={"role": "critical", "critical_mu": crit},
                               hovertemplate="critical μ = %{z:.4g}<extra></extra>"))
    lo, hi = now.mu_lo, now.mu_hi
    if not now.is_range:
        fig.add_trace(go.Surface(x=[[0.0, 360.0], [0.0, 360.0]], y=[[0.0, 0.0], [180.0, 180.0]],
                                 z=[[lo, lo], [lo, lo]], colorscale=[[0, COM_COLOR], [1, COM_COLOR]],
                                 showscale=False, opacity=0.25, name=f"current friction μ = {lo:g}", showlegend=True,
                                 meta={"role": "current friction", "mu": [lo, hi]},
                                 hovertemplate=f"current friction μ = {lo:g}<extra></extra>"))
    else:
        bx = [0, 360, 360, 0, 0, 360, 360, 0]
        by = [0, 0, 180, 180, 0, 0, 180, 180]
        bz = [lo] * 4 + [hi] * 4
        fig.add_trace(go.Mesh3d(x=bx, y=by, z=bz, i=[0, 0, 4, 4, 0, 0, 1, 1, 2, 2, 3, 3],
                                j=[1, 2, 5, 6, 1, 5, 2, 6, 3, 7, 0, 4], k=[2, 3, 6, 7, 5, 4, 6, 5, 7, 6, 4, 7],
                                color=COM_COLOR, opacity=0.18, name=f"current friction μ = {lo:g} to {hi:g}",
                                showlegend=True, meta={"role": "current friction", "mu": [lo, hi]},
                                hovertemplate=f"current friction μ = {lo:g} to {hi:g}<extra></extra>"))
    fig.update_layout(
        title=dict(text=f"Extended push-stability diagram (current {_mu_text(now)})"),
        scene=dict(xaxis=dict(title="orientation φ (deg)", range=[0, 360], tickvals=list(range(0, 361, 90))),
                   yaxis=dict(title="push direction δ (deg)", range=[0, 180], tickvals=list(range(0, 181, 45))),
                   zaxis=dict(title="friction μ", range=[0.0, float(mu[-1])]),
                   aspectmode="manual", aspectratio=dict(x=2.0, y=1.2, z=1.1)),
        legend=dict(x=0.0, y=1.0, bgcolor="rgba(255,255,255,0.7)"), uirevision="epsd",
        margin=dict(l=0, r=0, t=50, b=0))
    return fig


# -- a plan, step by step --------------------------------------------------------------------------------


def _placed(part, phi: float) -> tuple:
    """Outline, holes and centre of mass rotated by ``phi``, resting on y = 0 with the centre of mass at x = 0."""
    R = rotation(phi)
    outline = part.outline @ R.T
    shift = np.array([0.0, -float(outline[:, 1].min())]) - np.array([(part.com @ R.T)[0], 0.0])
    return outline + shift, [h @ R.T + shift for h in part.holes], part.com @ R.T + shift


def _step_text(plan, k: int, step) -> str:
    """What step ``k`` (from 1) is, in words, for the frame labels."""
    n = plan.length
    head = f"step {k} of {n}: "
    model = plan.feeder
    if model.uses_belt:
        return head + f"{step.side} fence at β = {math.degrees(step.beta):.1f}°"
    action = getattr(step, "action", None)
    if action == "squeeze":
        return head + f"squeeze, gripper at α = {math.degrees(step.alpha):.1f}°"
    if action == "push-grasp":
        return head + f"push-grasp at δ = {math.degrees(step.delta):.1f}°, α = {math.degrees(step.alpha):.1f}°"
    return head + f"push at δ = {math.degrees(step.delta):.1f}°, α = {math.degrees(step.alpha):.1f}°"


def _push_direction(plan, step) -> Optional[float]:
    """The fence's (or pushing jaw's) motion relative to the part (radians), None for a squeeze."""
    if plan.feeder.uses_belt:
        return float(step.push_direction)
    if getattr(step, "action", None) == "squeeze":
        return None
    return float(step.delta)


#: An animation frame's outline leaves out the vertices within this fraction of the part's reach of the
#: others' polygon (:func:`_kept_vertices`): a tenth of a pixel at the page's size.
DRAW_TOL = 1e-3


def _frame_traces(plan, phi: float, jaws: bool, meta: dict, reach: float, kept=None) -> list:
    """The traces of one animation frame: fence (or jaws), the part at ``phi``, its holes, its centre of mass.

    ``kept``: the outline's vertices drawn (:func:`_kept_vertices`; None: all), with the ones
    that touch the fence and the top jaw at ``phi`` added, so that the part drawn rests exactly
    where the exact one does.
    """
    part = plan.part
    outline, holes, c = _placed(part, phi)
    top = float(outline[:, 1].max())
    span = [-1.2 * reach, 1.2 * reach]
    if kept is not None and len(kept) < len(outline):
        y = outline[:, 1]
        outline = outline[np.union1d(kept, [int(np.argmin(y)), int(np.argmax(y))])]
    ring = _ring(outline)
    hx, hy = _rings(holes)
    # plain dicts: a frame's traces are not validated one by one (plotly's validation took 10 ms a frame)
    return [
        dict(type="scatter", x=span, y=[0.0, 0.0], mode="lines", line=dict(color=FENCE_COLOR, width=5),
             name="jaw" if jaws else "fence", meta={"role": "fence"}, hoverinfo="skip"),
        dict(type="scatter", x=span if jaws else [], y=[top, top] if jaws else [], mode="lines",
             line=dict(color=FENCE_COLOR, width=5), name="top jaw", showlegend=False, meta={"role": "top jaw"},
             hoverinfo="skip"),
        dict(type="scatter", x=ring[:, 0].tolist(), y=ring[:, 1].tolist(), mode="lines", fill="toself",
             fillcolor=PART_FACE, line=dict(color=PART_EDGE, width=2), name="part", meta=meta,
             hovertemplate=f"orientation {meta['orientation_deg']:.2f}°<extra></extra>"),
        dict(type="scatter", x=list(hx), y=list(hy), mode="lines", fill="toself", fillcolor="white",
             line=dict(color=PART_EDGE, width=1.2), name="holes", showlegend=False, meta={"role": "holes"},
             hoverinfo="skip"),
        dict(type="scatter", x=[float(c[0])], y=[float(c[1])], mode="markers", marker=dict(color=COM_COLOR, size=9),
             name="centre of mass", meta={"role": "com"}, hoverinfo="skip"),
    ]


def _direction_traces(delta: Optional[float], label: str, reach: float) -> list:
    """The traces of a frame's words and push direction: the label above the picture (its title, which a
    frame can change as it plays, where a layout title would stay the first frame's), and the arrow of the
    push direction delta below the fence (empty for a squeeze)."""
    out = [dict(type="scatter", x=[0.0], y=[2.2 * reach], mode="text", text=[label], textposition="top center",
                textfont=dict(size=13, color="#2a3f5f"), cliponaxis=False, name="label", showlegend=False,
                meta={"role": "label"}, hoverinfo="skip")]
    if delta is None:
        return out + [dict(type="scatter", x=[], y=[], mode="lines+markers+text", text=[], name="push direction",
                           showlegend=False, meta={"role": "push direction", "delta_deg": None}, hoverinfo="skip")]
    tail = np.array([0.0, -0.32 * reach])
    head = tail + 0.28 * reach * np.array([math.cos(delta), math.sin(delta)])
    deg = math.degrees(delta)
    return out + [dict(type="scatter", x=[float(tail[0]), float(head[0])], y=[float(tail[1]), float(head[1])],
                       mode="lines+markers+text", line=dict(color=PLAN_COLOR, width=2),
                       marker=dict(symbol=["circle", "arrow"], size=[0, 11], angleref="previous", color=PLAN_COLOR),
                       text=[f"δ = {deg:.1f}°", ""], textposition="bottom left",
                       textfont=dict(color=PLAN_COLOR, size=11), cliponaxis=False, name="push direction",
                       showlegend=False, meta={"role": "push direction", "delta_deg": deg}, hoverinfo="skip")]


def _animation_entries(plan, vote, x: float, frames_per_step: int, jaws: bool, reach: float):
    """The animation's frames, lazily: (orientation, meta, step text, what happens, push direction) for each.

    A step's function is asked for only when its frames are wanted, so the first frame alone
    costs no push function.
    """
    part = plan.part
    model = plan.feeder
    mu = float(plan.friction.mu_lo)
    if not plan.steps:
        yield x, dict(step=0, phase="push", exact=True), "nothing to orient", "every orientation is the same", None
    previous = None
    turn_frames = max(2, frames_per_step // 3)
    for k, st in enumerate(plan.steps, start=1):
        head = _step_text(plan, k, st)
        arrow = _push_direction(plan, st)
        shift = float(model.shift(previous, st))
        turn = float(wrap(shift + np.pi) - np.pi)          # the shorter way round, for display
        if abs(turn) > 1e-12:
            for j in range(turn_frames):
                yield (x + turn * j / turn_frames, dict(step=k, phase="turn", exact=j == 0), head,
                       f"the part turns by {math.degrees(shift):.1f}° relative to the {'jaws' if jaws else 'fence'}",
                       arrow)
        start = float(wrap(x + shift))
        fn = model.step_function(part, vote, st, mu)
        if fn is None:
            yield start, dict(step=k, phase="push", exact=True), head, f"the fence jams the part at μ = {mu:g}", arrow
            return
        out, _ = fn.outcome_and_margin(np.array([start]))
        end = float(out[0])
        if not np.isfinite(end):
            yield start, dict(step=k, phase="push", exact=True), head, "the part rolls", arrow
            return
        lifted = float(lifted_outcome(fn, np.array([start]))[0])
        # the real turn ends at the exact outcome: lift the outcome next to the lifted one
        path_end = end + TWO_PI * round((lifted - end) / TWO_PI)
        for j in range(frames_per_step):
            t = j / (frames_per_step - 1)
            o = start if j == 0 else end if j == frames_per_step - 1 else start + t * (path_end - start)
            yield o, dict(step=k, phase="push", exact=j in (0, frames_per_step - 1)), head, "", arrow
        x = end
        previous = st


def _animation_frame(plan, i: int, entry, jaws: bool, reach: float, kept=None) -> dict:
    """Animation frame ``i`` of ``entry`` (:func:`_animation_entries`), as a plain dict."""
    o, meta, head, detail, delta = entry
    o_wrapped = float(wrap(o))
    meta = dict(meta, role="part", orientation=o_wrapped, orientation_deg=math.degrees(o_wrapped))
    label = f"{head}<br>{detail + ', ' if detail else ''}orientation {math.degrees(o_wrapped):.1f}°"
    return dict(name=f"frame {i}", data=_frame_traces(plan, o_wrapped, jaws, meta, reach, kept)
                + _direction_traces(delta, label, reach))


#: Where the animation's buttons (and slider) start, in paper units below the plot: under the x axis's
#: tick labels and its title (the plot is 210 px tall on the page, its margin below 110 px), not on them.
ANIMATION_CONTROLS_Y = -0.3
#: The slider's left end (paper units): right of the Play and Pause buttons, at the plan box's narrowest.
ANIMATION_SLIDER_X = 0.5


def _animation_controls(frames: list) -> dict:
    """Play/Pause buttons and a slider over ``frames``, as layout keys."""
    slider_steps = []
    for i, fr in enumerate(frames):
        step = fr["data"][2]["meta"]["step"]
        first = i == 0 or frames[i - 1]["data"][2]["meta"]["step"] != step
        slider_steps.append(dict(method="animate", label=str(step) if first else "",
                                 args=[[fr["name"]], dict(mode="immediate", frame=dict(duration=0, redraw=False),
                                                          transition=dict(duration=0))]))
    play = dict(frame=dict(duration=FRAME_MS, redraw=False), transition=dict(duration=0), fromcurrent=True,
                mode="immediate")
    pause = dict(frame=dict(duration=0, redraw=False), transition=dict(duration=0), mode="immediate")
    return dict(
        updatemenus=[dict(type="buttons", direction="left", x=0.0, y=ANIMATION_CONTROLS_Y, xanchor="left",
                          yanchor="top", showactive=False,
                          buttons=[dict(label="▶ Play", method="animate", args=[None, play]),
                                   dict(label="❚❚ Pause", method="animate", args=[[None], pause])])],
        sliders=[dict(active=0, steps=slider_steps, x=ANIMATION_SLIDER_X, len=1.0 - ANIMATION_SLIDER_X,
                      y=ANIMATION_CONTROLS_Y + 0.04, yanchor="top",
                      currentvalue=dict(prefix="step ", visible=False), ticklen=2, pad=dict(t=10))])


def plan_animation(plan, vote, *, start_deg: Optional[float] = None, frames_per_step: int = 24,
                   as_dict: bool = False, frames: bool = True):
    """A plan step by step as a Plotly animation: the part turning on the fence or between the jaws.

    For each step the part's exact orientation before the push is the previous outcome plus the
    step's shift (``plan.feeder.shift``), and after it the outcome of the step's function
    (``plan.feeder.step_function(...).outcome_and_margin``), as
    :func:`feederplan.planning.verify.simulate` applies them at ``plan.friction.mu_lo``. Only the
    frames in between are interpolated (along the part's real turn,
    :func:`feederplan.planning.arcs.lifted_outcome`), for display.

    Parameters
    ----------
    plan : Plan
    vote : VoteCurve
        The plan part's vote curve (``vote_curve(plan.part)``).
    start_deg : float, optional
        The initial orientation (deg), relative to the first step's frame before its shift (a
        conveyor's world orientation); default
        :data:`feederplan.planning.layout.START_ORIENTATION` (37 deg).
    frames_per_step : int
        Frames of each push (or squeeze); a step whose shift turns the part first gets
        ``max(2, frames_per_step // 3)`` more frames of that turn before them.
    as_dict : bool
        Return a plain dict (``data``, ``layout``, ``frames``), which the page sends as it is:
        building the frames as plotly objects took most of a second.
    frames : bool
        False: only the first frame's picture, with an empty ``frames`` list and no Play/Pause
        buttons or slider (what the page shows until Play is pressed; a small fraction of the
        whole animation to make and to send). Its ``data`` are the first frame's.

    Returns
    -------
    go.Figure or dict
        With ``frames``, Play/Pause buttons and a slider (:data:`FRAME_MS` per frame). Every frame
        holds the traces ``"fence"`` (y = 0; the bottom jaw), ``"top jaw"`` (empty for pushes),
        ``"part"``, ``"holes"``, ``"com"``, the part drawn in the fence's (jaws') frame at that
        instant's orientation (a sampled curve's outline without the vertices that lie within
        :data:`DRAW_TOL` of the part's reach of the others' polygon), then ``"label"`` and ``"push
        direction"``. The part trace's ``meta`` is ``{"role": "part", "step": k (from 1), "phase":
        "turn" or "push", "orientation": radians, "orientation_deg": ..., "exact": bool}``: the
        first and last ``"push"`` frame of each step are the exact start and outcome (``exact``
        True). The ``"label"`` trace, a text above the picture, is the frame's title, in two lines
        ("step 2 of 3: push at δ = 104.0°, α = 86.8°<br>orientation 126.9°"): a trace, because a
        frame played without a redraw changes its traces but not the layout's title. The ``"push
        direction"`` trace is the arrow of delta below the fence (``meta["delta_deg"]``; empty for
        a squeeze). A step that jams the part ends the animation there.

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> plan = fp.solve(rect, fp.Friction(0.0), n_starts=500)
    >>> fig = plan_animation(plan, fp.vote_curve(rect), frames_per_step=4)
    >>> [f.data[2].meta["phase"] for f in fig.frames].count("push")
    8
    >>> first = plan_animation(plan, fp.vote_curve(rect), frames_per_step=4, frames=False)
    >>> len(first.frames), first.data[2].meta == fig.frames[0].data[2].meta
    (0, True)
    """
    if isinstance(frames_per_step, bool) or int(frames_per_step) < 2:
        raise ConfigError(f"frames_per_step: expected a whole number of at least 2, got {frames_per_step!r}")
    part = plan.part
    x = float(np.radians(start_deg)) if start_deg is not None else float(START_ORIENTATION)
    jaws = any(getattr(st, "action", None) in ("squeeze", "push-grasp") for st in plan.steps)
    reach = float(np.max(np.hypot(*(part.hull - part.com).T)))
    entries = _animation_entries(plan, vote, x, int(frames_per_step), jaws, reach)
    kept = _kept_vertices(part.outline, DRAW_TOL * reach)
    if frames:
        shown = [_animation_frame(plan, i, e, jaws, reach, kept) for i, e in enumerate(entries)]
    else:
        shown = [_animation_frame(plan, 0, next(entries), jaws, reach, kept)]
    xaxis, yaxis = _geometry_axes_dicts(part.units, (-1.25 * reach, -0.45 * reach), (1.25 * reach, 2.2 * reach))
    layout = dict(**(_animation_controls(shown) if frames else {}),
                  showlegend=False, uirevision=f"plan:{part.name}", plot_bgcolor="white",
                  margin=dict(l=60, r=20, t=60, b=110), xaxis={**xaxis, "autorange": False},
                  yaxis={**yaxis, "autorange": False})
    d = _figure(shown[0]["data"], layout, True)        # plain dicts: plotly's objects took 20 ms of a first frame
    d["frames"] = shown if frames else []
    return d if as_dict else go.Figure(d)


# -- a conveyor's fence layout ---------------------------------------------------------------------------


def layout_figure(plan, *, start: float = START_ORIENTATION) -> go.Figure:
    """A conveyor plan's belt and fences to scale (from :func:`feederplan.planning.layout.layout_geometry`).

    Parameters
    ----------
    plan : Plan
    start : float
        World orientation (radians) of the part at the entry.

    Returns
    -------
    go.Figure
        Traces: ``"belt edge"`` (both edges, one trace), ``"fence"`` (one per step, in order:
        ``meta`` holds ``k``, ``side``, ``beta_deg`` and ``length``; the line from the mount to its
        end, slope -tan(beta) for a left fence, +tan(beta) for a right one), ``"fence label"``,
        ``"path"`` (the centre of mass's path), ``"start part"``, ``"part at fence"`` (one per
        fence) and ``"exit part"``. The belt is the layout rectangle shape named ``"belt"``. For a
        plan of another model: an empty figure whose title says the layout is a conveyor's.

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> len(traces_by_role(layout_figure(fp.solve(rect, fp.Friction(0.0), fp.FeederSpec("conveyor"),
    ...                                            n_starts=500)), "fence"))
    2
    >>> layout_figure(fp.solve(rect, fp.Friction(0.0), n_starts=500)).layout.title.text
    "A fence layout is drawn for conveyor plans (this is a 'push' plan)"
    """
    fig = go.Figure()
    if not plan.feeder.uses_belt or not plan.steps:
        why = f"this is a {plan.model!r} plan" if plan.steps else "this plan has no fence"
        fig.update_layout(title=dict(text=f"A fence layout is drawn for conveyor plans ({why})"),
                          uirevision="layout", xaxis=dict(visible=False), yaxis=dict(visible=False),
                          plot_bgcolor="white")
        return fig
    part = plan.part
    units = part.units
    W = float(plan.belt_width)
    half = 0.5 * W
    fences, path, ghosts, (belt_lo, belt_hi) = layout_geometry(plan, start)
    body = part.outline - part.com
    fig.add_shape(type="rect", x0=belt_lo, x1=belt_hi, y0=-half, y1=half, fillcolor=BELT_FACE, line_width=0,
                  layer="below", name="belt")
    fig.add_trace(go.Scatter(x=[belt_lo, belt_hi, np.nan, belt_lo, belt_hi], y=[-half, -half, np.nan, half, half],
                             mode="lines", line=dict(color="#737373", width=2), name=f"belt (width {W:g} {units}, "
                             "moving in +x)", meta={"role": "belt edge"}, hoverinfo="skip"))
    fig.add_trace(go.Scatter(x=path[:, 0], y=path[:, 1], mode="lines", line=dict(color=PLAN_COLOR, width=1.2,
                             dash="dash"), name="path of the centre of mass", meta={"role": "path"},
                             hovertemplate=f"(%{{x:.3g}}, %{{y:.3g}}) {units}<extra></extra>"))
    for k, (st, f) in enumerate(zip(plan.steps, fences), start=1):
        seg = np.array([f["start"], f["end"]])
        beta = math.degrees(st.beta)
        fig.add_trace(go.Scatter(x=seg[:, 0], y=seg[:, 1], mode="lines+markers", line=dict(color=FENCE_COLOR, width=4),
                                 marker=dict(symbol=["square", "circle"], size=[9, 4], color=FENCE_COLOR),
                                 name=f"fence {k}: {st.side}, β = {beta:.1f}°", legendgroup="fences",
                                 meta={"role": "fence", "k": k, "side": st.side, "beta_deg": beta,
                                       "length": float(f["length"])},
                                 hovertemplate=(f"fence {k}: {st.side}, β = {beta:.2f}°<br>length "
                                                f"{f['length']:.4g} {units}<extra></extra>")))
        if len(f["tail"]):          # the curved tail, to scale
            arc = np.vstack([f["end"], f["tail"]])
            fig.add_trace(go.Scatter(x=arc[:, 0], y=arc[:, 1], mode="lines", line=dict(color=FENCE_COLOR, width=4),
                                     showlegend=False, legendgroup="fences", meta={"role": "fence tail", "k": k},
                                     hovertemplate=f"fence {k}: curved tail<extra></extra>"))
    lx = [float(f["start"][0]) for f in fences]
    ly = [float(f["sgn"] * (half + 0.08 * W)) for f in fences]
    fig.add_trace(go.Scatter(x=lx, y=ly, mode="text", text=[f"{k}: {st.side}, β = {math.degrees(st.beta):.1f}°"
                                                            for k, st in enumerate(plan.steps, start=1)],
                             textposition=["top right" if f["sgn"] > 0 else "bottom right" for f in fences],
                             textfont=dict(color=FENCE_COLOR, size=11), showlegend=False,
                             meta={"role": "fence label"}, hoverinfo="skip"))

    def part_trace(omega, at, role, opacity, name, show):
        r = _ring(body @ rotation(omega).T + at)
        return go.Scatter(x=r[:, 0], y=r[:, 1], mode="lines", fill="toself", fillcolor=PART_FACE,
                          line=dict(color=PART_EDGE, width=1.5), opacity=opacity, name=name, legendgroup=role,
                          showlegend=show, meta={"role": role, "omega_deg": math.degrees(float(omega))},
                          hovertemplate=f"{name}<br>world orientation ω = {math.degrees(float(omega)) % 360:.1f}°"
                                        "<extra></extra>")

    fig.add_trace(part_trace(float(start), path[0], "start part", 1.0, "part at the entry", True))
    for k, (omega, com) in enumerate(ghosts):
        fig.add_trace(part_trace(omega, com, "part at fence", 0.5, "part leaving each fence", k == 0))
    fig.add_trace(part_trace(float(plan.final_world), path[-1], "exit part", 1.0, "part at the exit", True))
    _geometry_axes(fig, units, (belt_lo, -half - 0.3 * W), (belt_hi, half + 0.3 * W), x_title="x along the belt",
                   y_title="y across")
    n = plan.length
    fig.update_layout(title=dict(text=f"Conveyor layout for {part.name}: {n} fence{'s' if n != 1 else ''}, belt "
                                      f"width {W:g} {units}, {_mu_text(plan.friction)}; exit ω = "
                                      f"{math.degrees(plan.final_world):.1f}°"),
                      legend=_LEGEND_BELOW, uirevision=f"layout:{part.name}", plot_bgcolor="white",
                      margin=dict(l=60, r=20, t=60, b=60))
    return fig


# -- the centre of mass as a design parameter ------------------------------------------------------------


def _length_colours(lengths) -> tuple:
    """(colorscale, zmin, zmax): one viridis colour per whole plan length present."""
    present = sorted({int(v) for v in np.asarray(lengths, dtype=float).ravel() if np.isfinite(v)}) or [1]
    lo, hi = present[0], present[-1]
    k = hi - lo + 1
    colours = sample_colorscale("Viridis", [i / max(k - 1, 1) for i in range(k)])
    scale = []
    for i, c in enumerate(colours):
        scale += [[i / k, c], [(i + 1) / k, c]]
    return scale, lo - 0.5, hi + 0.5


def com_map_figure(cmap, model: str) -> go.Figure:
    """One model's CoM map: plan length over the grid of centres of mass, the loci, the current and best CoM.

    Parameters
    ----------
    cmap : ComMap
        From :func:`feederplan.studies.com_map.com_map`.
    model : str
        One of ``cmap.models``.

    Returns
    -------
    go.Figure
        Traces: ``"cells"`` (the heatmap: ``z`` is ``cmap.length(model)``, NaN, i.e. blank,
        outside the hull and where no plan exists; ``x``, ``y`` the cell centres; hover gives
        the margin), ``"no plan"`` (crosses at cells without a plan), ``"loci"`` (the friction-cone
        critical loci, one trace, NaN between segments), ``"normal loci"`` (the normal push's),
        ``"topology"`` (a curved outline's topology borders instead), ``"outline"``, ``"hull"``,
        ``"holes"``, ``"current com"`` and ``"best com"`` (absent when no plan exists anywhere).

    Raises
    ------
    ConfigError
        ``model`` is not on the map.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.friction import Friction
    >>> from feederplan.studies.com_map import com_map
    >>> m = com_map(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), Friction(0.3), models="push", grid=4)
    >>> fig = com_map_figure(m, "push")
    >>> int(np.isfinite(np.asarray(traces_by_role(fig, "cells")[0].z, dtype=float)).sum())
    16
    """
    if model not in cmap.models:
        raise ConfigError(f"model: expected one of the map's models {', '.join(map(repr, cmap.models))}, "
                          f"got {model!r}")
    part = cmap.part
    units = part.units
    L = cmap.length(model)
    margin = np.degrees(cmap.margin(model))
    scale, zmin, zmax = _length_colours(L)
    fig = go.Figure()
    fig.add_trace(go.Heatmap(x=cmap.x, y=cmap.y, z=L, customdata=margin, colorscale=scale, zmin=zmin, zmax=zmax,
                             colorbar=dict(title=dict(text="plan length"), dtick=1, len=0.7, thickness=14),
                             name="plan length", meta={"role": "cells"}, hoverongaps=False,
                             hovertemplate=(f"c = (%{{x:.3g}}, %{{y:.3g}}) {units}<br>%{{z}} steps<br>margin "
                                            "%{customdata:.2f}°<extra></extra>")))
    J, I = np.nonzero(cmap.no_plan(model))
    fig.add_trace(go.Scatter(x=cmap.x[I], y=cmap.y[J], mode="markers", marker=dict(symbol="x", size=7,
                             color="#262626"), name="no plan", meta={"role": "no plan"},
                             hovertemplate=f"c = (%{{x:.3g}}, %{{y:.3g}}) {units}<br>no plan<extra></extra>"))
    if part.curved:
        bx, by = _segments(cmap.topology_borders())
        fig.add_trace(go.Scatter(x=bx, y=by, mode="lines", line=dict(color="white", width=1.5),
                                 name="PSD topology changes", meta={"role": "topology"}, hoverinfo="skip"))
    else:
        for role, kind, dash, colour, name in (("loci", "cone", "solid", "white", "critical loci (cone lines)"),
                                               ("normal loci", "normal", "dot", "#d9d9d9", "normal push's loci")):
            lx, ly = _segments([[line.start, line.stop] for line in cmap.loci if line.kind == kind])
            fig.add_trace(go.Scatter(x=lx, y=ly, mode="lines", line=dict(color=colour, width=1.3, dash=dash),
                                     name=name, meta={"role": role}, hoverinfo="skip"))
    hull = _ring(part.hull)
    fig.add_trace(go.Scatter(x=hull[:, 0], y=hull[:, 1], mode="lines", line=dict(color="#404040", width=1,
                             dash="dash"), name="convex hull", meta={"role": "hull"}, hoverinfo="skip"))
    ring = _ring(part.outline)
    fig.add_trace(go.Scatter(x=ring[:, 0], y=ring[:, 1], mode="lines", line=dict(color=PART_EDGE, width=2.5),
                             name="outline", meta={"role": "outline"}, hoverinfo="skip"))
    if part.holes:
        hx, hy = _rings(part.holes)
        fig.add_trace(go.Scatter(x=hx, y=hy, mode="lines", line=dict(color=PART_EDGE, width=2), name="holes",
                                 showlegend=False, meta={"role": "holes"}, hoverinfo="skip"))
    here = cmap.current[model]
    now = "no plan" if here.length is None else f"{here.length} steps"
    best = cmap.best(model)
    if best is not None:
        b = best.com
        fig.add_trace(go.Scatter(x=[b[0]], y=[b[1]], mode="markers", marker=dict(symbol="star", size=18,
                                 color="#ffd400", line=dict(color="black", width=1)), name="best centre of mass",
                                 meta={"role": "best com"},
                                 hovertemplate=(f"best c = ({b[0]:.4g}, {b[1]:.4g}) {units}<br>{best.cell.length} "
                                                f"steps, {best.distance:.3g} {units} away"
                                                + ("" if best.margin_met else " (margin not met)")
                                                + "<extra></extra>")))
    c = part.com
    fig.add_trace(go.Scatter(x=[c[0]], y=[c[1]], mode="markers", marker=dict(color=COM_COLOR, size=11,
                             line=dict(color="white", width=1.5)), name="centre of mass", meta={"role": "current com"},
                             hovertemplate=f"c = ({c[0]:.4g}, {c[1]:.4g}) {units}<br>{now}<extra></extra>"))
    pad = 0.06 * part.size
    _geometry_axes(fig, units, part.hull.min(axis=0) - pad, part.hull.max(axis=0) + pad)
    title = f"{part.name}, {model}: {now} at c" + ("" if best is None else f", {best.cell.length} at best")
    fig.update_layout(title=dict(text=f"{title} ({_mu_text(cmap.friction)}, {int(cmap.inside.sum())} cells)"),
                      legend=_LEGEND_BELOW, uirevision=f"com-map:{part.name}:{model}", plot_bgcolor="white",
                      margin=dict(l=60, r=20, t=60, b=60))
    return fig

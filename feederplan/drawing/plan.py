"""Pictures of parts, vote transition curves, push-stability diagrams and plans.

Every function draws on a matplotlib Axes given as ``ax`` (or creates a new
Figure when ``ax`` is None), returns the Axes (the Figure for multi-panel
pictures) and never calls ``plt.show()``. matplotlib is imported lazily,
inside the functions, so ``import feederplan.drawing.plotting`` stays cheap and works
without it; new figures are :class:`matplotlib.figure.Figure` objects with an
Agg canvas, so no GUI backend is needed.

The library works in radians; every axis here is in degrees: orientation
phi and push direction delta on [0, 360] x [0, 180] (phi horizontal, delta
vertical, like the seed paper's figures 4, 7 and 8). A plan's trace
(:func:`plot_plan`) plots phi before a step against phi after it, both on
[0, 360]; a conveyor layout (:func:`plot_layout`) is drawn to scale in the
part's units.

Colour key of the push-stability diagram (the seed paper's convention):
anticlockwise reorientation dark, clockwise light grey, translation amber;
convergent boundaries (stable orientations) solid red, divergent ones
(funnel breakpoints) dotted blue, the friction-cone lines
delta = 90 +- theta dashed green.

References
----------
.. [1] R. C. Brost, "Automatic grasp planning in the presence of
   uncertainty", IJRR 7(1), 1988.
.. [2] The seed paper: "Qualitative transitions in object reorienting
   behaviour, Part 1: the effects of varying friction", figures 4, 7, 8, 12.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ConfigError, FeederplanError
from ..geometry.radius import radius_function
from ..mechanics.funnels import effective_direction, push_function
from ..mechanics.psd import push_stability_diagram
from ..mechanics.vote import vote_curve, wrap

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..geometry.part import Part
    from ..mechanics.critical import ExtendedPSD
    from ..mechanics.psd import PushStabilityDiagram
    from ..mechanics.vote import VoteCurve
    from ..planning.plan import Plan

__all__ = [
    "plot_part",
    "plot_vote_curve",
    "plot_psd",
    "plot_epsd",
    "plot_epsd_slices",
    "plot_radius",
    "plot_diameter",
    "plot_plan",
    "plot_layout",
    "save_figure",
    "SAVE_SUFFIXES",
    "SAVE_DPI",
]

#: File suffixes :func:`save_figure` writes.
SAVE_SUFFIXES = (".png", ".svg", ".pdf")
#: Raster resolution of saved figures.
SAVE_DPI = 150
#: Curve sampling step along phi (radians).
CURVE_STEP = np.radians(0.1)
#: A change of psi larger than this between neighbouring samples is a jump
#: (a flat edge): the line is broken there (radians).
JUMP_TOL = np.radians(3.0)
#: Row spacing along delta for the PSD's boundary lines (radians).
BOUNDARY_STEP = np.radians(0.5)
#: Boundary points in neighbouring rows closer than this along phi are
#: joined by a segment (radians).
LINK_TOL = np.radians(4.0)
#: Relative tolerance (of the part's size) below which the hull centroid is
#: considered to coincide with the centre of mass.
CENTROID_TOL = 1e-6

ANTICLOCKWISE_COLOR = "#3b4252"
CLOCKWISE_COLOR = "#d8d8d8"
TRANSLATION_COLOR = "#e6a700"
CONE_COLOR = "#1b9e4b"
CONVERGENT_COLOR = "#e3261b"
DIVERGENT_COLOR = "#2b8cff"
PART_FACE = "#cfe0f1"
PART_EDGE = "#1f4e79"
COM_COLOR = "#d62728"
CRITICAL_COLOR = "#d95f02"
PLAN_COLOR = "#7b3294"       # orientations possible before / after a plan step
TAU_HI_COLOR = "0.62"        # the push function at the other end of a friction range
FENCE_COLOR = "#2f2f2f"
BELT_FACE = "#eceff3"

#: Tolerance (degrees) of the plan trace's staircase: shorter pieces are
#: dropped, smaller level changes are not risers.
STAIR_TOL = 1e-9
#: Size (inches) of one panel of :func:`plot_plan`.
PANEL_SIZE = (3.3, 3.55)
#: Room (degrees) left around [0, 360] in the plan trace's panels, so the
#: levels 0 and 360 stay visible; the orientations before and after a step
#: are marked on the frame, at -AXIS_PAD.
AXIS_PAD = 14.0
#: Length (degrees) of the arrow heads' shafts in the plan trace.
ARROW_LEN = 14.0
#: World orientation (radians) of the part drawn at the start of a conveyor
#: layout: any orientation reaches the exit in the same one.
START_ORIENTATION = np.radians(37.0)
#: Room left above and below the belt in a layout (fraction of its width).
LAYOUT_MARGIN = 0.25


# --------------------------------------------------------------------------
# helpers


def _new_axes(figsize=(6.4, 4.8), projection=None):
    """A fresh Axes on a new Agg-backed Figure (no GUI backend, no pyplot)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if projection == "3d":
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the projection)

        # constrained layout would give the 3-D box the whole figure and cut
        # off the labels drawn beside it
        fig = Figure(figsize=figsize)
        fig.subplots_adjust(left=0.12, right=0.97, bottom=0.02, top=0.95)
    else:
        fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig.add_subplot(projection=projection)


def _new_figure(figsize):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _degree_ticks(ax, *, x=True, y=False):
    """Tick phi every 45 deg on [0, 360] and delta every 30 deg on [0, 180]."""
    if x:
        ax.set_xlim(0.0, 360.0)
        ax.set_xticks(np.arange(0, 361, 45))
    if y:
        ax.set_ylim(0.0, 180.0)
        ax.set_yticks(np.arange(0, 181, 30))


def _break_at_jumps(x, y, jump):
    """Insert a NaN point between neighbouring samples whose y differs by more
    than ``jump``, so a line drawn through them breaks there."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    cut = np.nonzero(np.abs(np.diff(y)) > jump)[0] + 1
    xm = 0.5 * (x[cut - 1] + x[cut])
    return np.insert(x, cut, xm), np.insert(y, cut, np.nan)


def _link_rows(rows, ys, tol):
    """Join boundary points of neighbouring rows into polylines.

    Each point is joined to the nearest point of the next row when they are
    closer than ``tol`` along x and that point is not claimed by a nearer one;
    chains of joined points become one polyline (so dash patterns run on).

    Parameters
    ----------
    rows : list of ndarray
        ``rows[j]`` are the x values (deg) of the boundary points at y = ys[j].
    ys : ndarray
        Row coordinates (deg), ascending.
    tol : float
        Largest x distance (deg) of two points that are joined.

    Returns
    -------
    lines : list of ndarray (k, 2)
        Polylines of at least two points.
    lonely : ndarray (m, 2)
        Points joined to neither neighbouring row.
    """
    lines, lonely = [], []
    active = {}                    # index in the current row -> list of points
    for j, row in enumerate(rows):
        nxt = {}
        if j > 0 and len(row) and active:
            prev = np.array(sorted(active))
            dist = np.abs(row[:, None] - rows[j - 1][prev][None, :])
            # greedy matching, nearest pairs first
            for flat in np.argsort(dist, axis=None):
                i, k = np.unravel_index(flat, dist.shape)
                if dist[i, k] > tol:
                    break
                if i in nxt or prev[k] not in active:
                    continue
                chain = active.pop(prev[k])
                chain.append((row[i], ys[j]))
                nxt[i] = chain
        for chain in active.values():
            (lines if len(chain) > 1 else lonely).append(chain)
        for i in range(len(row)):
            if i not in nxt:
                nxt[i] = [(row[i], ys[j])]
        active = nxt
    for chain in active.values():
        (lines if len(chain) > 1 else lonely).append(chain)
    lines = [np.array(c, dtype=float) for c in lines]
    lonely = np.array([c[0] for c in lonely], dtype=float).reshape(-1, 2)
    return lines, lonely


def _with_seam(phi_deg, tol=1e-9):
    """Repeat points at phi = 0 at phi = 360 (the diagram is periodic)."""
    phi_deg = np.asarray(phi_deg, dtype=float)
    return np.concatenate([phi_deg, phi_deg[phi_deg <= tol] + 360.0])


def _psd_boundaries(vote, theta, delta_step):
    """Convergent and divergent boundary points, row by row along delta.

    Returns (deltas_deg, stable_rows, breakpoint_rows), the rows in degrees
    of phi.
    """
    n = max(2, int(round(np.pi / delta_step)) + 1)
    deltas = np.linspace(0.0, np.pi, n)
    taus = effective_direction(deltas, theta)
    cache = {}
    stable_rows, break_rows = [], []
    for tau in taus:
        key = float(tau)
        if key not in cache:
            p = push_function(vote, key)
            cache[key] = (_with_seam(np.degrees(p.stable)),
                          _with_seam(np.degrees(p.breakpoints)))
        s, b = cache[key]
        stable_rows.append(s)
        break_rows.append(b)
    return np.degrees(deltas), stable_rows, break_rows


def _psd_legend_handles(*, translation=True, boundaries=True):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Patch(facecolor=ANTICLOCKWISE_COLOR, edgecolor="0.4",
              label="anticlockwise ($\\phi$ increases)"),
        Patch(facecolor=CLOCKWISE_COLOR, edgecolor="0.4",
              label="clockwise ($\\phi$ decreases)"),
    ]
    if translation:
        handles.append(Patch(facecolor=TRANSLATION_COLOR, edgecolor="0.4",
                             label="translation"))
    handles.append(Line2D([], [], color=CONE_COLOR, ls="--", lw=1.5,
                          label="friction cone $\\delta = 90° \\pm \\theta$"))
    if boundaries:
        handles.append(Line2D([], [], color=CONVERGENT_COLOR, ls="-", lw=2,
                              label="convergent (stable orientation)"))
        handles.append(Line2D([], [], color=DIVERGENT_COLOR, ls=":", lw=2,
                              label="divergent (funnel breakpoint)"))
    return handles


# --------------------------------------------------------------------------
# the part


def plot_part(part: "Part", ax: "Axes | None" = None) -> "Axes":
    """Draw a part: outline, holes, convex hull, centre of mass, edge numbers.

    Parameters
    ----------
    part : Part
    ax : matplotlib Axes, optional
        Where to draw; a new Figure is made when None.

    Returns
    -------
    Axes
        The outline is the patch with gid ``"outline"``, holes ``"hole"``;
        the hull the line ``"hull"`` (closed, ``len(part.hull) + 1`` points),
        the centre of mass the line ``"com"``, the hull centroid ``"hull
        centroid"`` (drawn only when it differs from c). Texts with gid
        ``"edge"`` number the hull's real flat edges (not chords of curves)
        by their hull side index, as in ``Part.hull_edges()`` and
        ``StableOrientation.side``.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> ax = plot_part(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> [t.get_text() for t in ax.texts if t.get_gid() == "edge"]
    ['0', '1', '2', '3']
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon as PolygonPatch

    if ax is None:
        span = part.hull.max(axis=0) - part.hull.min(axis=0)
        aspect = float(np.clip(span[0] / span[1], 0.4, 2.5))
        height = min(4.2, 6.5 / aspect)
        ax = _new_axes((height * aspect + 2.8, height + 0.6))
    size = part.size
    ax.add_patch(PolygonPatch(part.outline, closed=True, facecolor=PART_FACE,
                              edgecolor=PART_EDGE, lw=1.5, zorder=1, gid="outline",
                              label="outline"))
    for h in part.holes:
        ax.add_patch(PolygonPatch(h, closed=True, facecolor="white",
                                  edgecolor=PART_EDGE, lw=1.2, zorder=2, gid="hole"))
    hull = np.vstack([part.hull, part.hull[:1]])
    ax.plot(hull[:, 0], hull[:, 1], ls="--", color="0.35", lw=1.1, zorder=3,
            gid="hull", label="convex hull")

    # edge numbers just outside the midpoints of the real flat hull edges
    a = part.hull
    b = np.roll(a, -1, axis=0)
    d = b - a
    normal = np.column_stack([d[:, 1], -d[:, 0]])          # outward (hull is ccw)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    mid = 0.5 * (a + b) + 0.045 * size * normal
    for i in np.nonzero(~np.asarray(part.hull_curved, bool))[0]:
        ax.text(mid[i, 0], mid[i, 1], str(i), ha="center", va="center", fontsize=9,
                color=PART_EDGE, zorder=5, gid="edge",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec=PART_EDGE, lw=0.6))

    c = part.com
    ax.plot([c[0]], [c[1]], marker="o", ms=7, color=COM_COLOR, mec="white", mew=1.0,
            ls="none", zorder=6, gid="com", label="centre of mass c")
    ax.annotate("c", xy=(c[0], c[1]), xytext=(6, 5), textcoords="offset points",
                color=COM_COLOR, fontsize=11, fontweight="bold", zorder=6, gid="com-label")
    hc = part.hull_centroid
    if np.linalg.norm(hc - c) > CENTROID_TOL * size:
        ax.plot([hc[0]], [hc[1]], marker="x", ms=6, mew=1.4, color="0.45", ls="none",
                zorder=6, gid="hull centroid", label="hull centroid")
        ax.annotate("hull centroid", xy=(hc[0], hc[1]), xytext=(6, -11),
                    textcoords="offset points", color="0.4", fontsize=8, zorder=6)

    ax.set_aspect("equal")
    pad = 0.1 * size
    lo = part.hull.min(axis=0) - pad
    hi = part.hull.max(axis=0) + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel(f"x ({part.units})")
    ax.set_ylabel(f"y ({part.units})")
    title = part.name
    if part.symmetry > 1:
        title += f"  ({part.symmetry}-fold symmetric)"
    ax.set_title(title)
    handles = [ax.patches[0]] + [ln for ln in ax.lines if ln.get_label()[:1] != "_"]
    handles.insert(2, Line2D([], [], ls="none", marker="$0$", color=PART_EDGE,
                             label="flat hull edge (side index)"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8,
              borderaxespad=0)
    return ax


# --------------------------------------------------------------------------
# the vote transition curve


def plot_vote_curve(vote: "VoteCurve", mu: float, ax: "Axes | None" = None, *,
                    step: float = CURVE_STEP, jump: float = JUMP_TOL) -> "Axes":
    """Draw the vote transition curve psi(phi) against the friction-cone lines.

    Parameters
    ----------
    vote : VoteCurve
    mu : float
        Fence friction; the lines psi = 90 deg +- theta, theta = atan(mu),
        are drawn with the normal push psi = 90 deg.
    ax : matplotlib Axes, optional
    step : float
        Sampling step along phi (radians).
    jump : float
        The line is broken (a NaN inserted) where psi changes by more than
        this between samples (radians).

    Returns
    -------
    Axes
        The curve is the line with gid ``"psi"``; the cone lines have gids
        ``"cone right"`` (90 - theta) and ``"cone left"`` (90 + theta), the
        normal push ``"normal"``.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> ax = plot_vote_curve(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])), 0.5)
    >>> [round(float(ln.get_ydata()[0]), 2) for ln in ax.lines if ln.get_gid().startswith("cone")]
    [116.57, 63.43]
    """
    if ax is None:
        ax = _new_axes((9.0, 4.0))
    theta = float(np.arctan(mu))
    # [0, 360) only: psi is right-continuous, so psi(360) is psi(0), the
    # start of the next period, not the end of this one
    n = max(2, int(round(2 * np.pi / step)))
    phi = np.arange(n) * (2 * np.pi / n)
    x, y = _break_at_jumps(np.degrees(phi), np.degrees(vote(phi)), np.degrees(jump))
    ax.plot(x, y, color="black", lw=1.6, gid="psi",
            label="vote transition curve $\\psi(\\phi)$")
    th = np.degrees(theta)
    ax.axhline(90.0 + th, color=CONE_COLOR, ls="--", lw=1.3, gid="cone left",
               label=f"$90° + \\theta$ = {90 + th:.1f}° (left cone edge)")
    ax.axhline(90.0, color="0.5", ls=":", lw=1.2, gid="normal",
               label="$90°$ (normal push)")
    ax.axhline(90.0 - th, color=CONE_COLOR, ls="-.", lw=1.3, gid="cone right",
               label=f"$90° - \\theta$ = {90 - th:.1f}° (right cone edge)")
    _degree_ticks(ax, x=True, y=True)
    ax.set_xlabel("orientation $\\phi$ (deg)")
    ax.set_ylabel("$\\psi$ (deg)")
    ax.set_title(f"Vote transition curve, $\\mu$ = {mu:g} ($\\theta$ = {th:.1f}°)")
    ax.grid(True, color="0.9", lw=0.6)
    ax.set_axisbelow(True)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0)
    return ax


# --------------------------------------------------------------------------
# the push-stability diagram


def plot_psd(psd: "PushStabilityDiagram", vote: "VoteCurve | None" = None,
             ax: "Axes | None" = None, *, legend: bool = True, title: str | None = None,
             delta_step: float = BOUNDARY_STEP, link_tol: float = LINK_TOL) -> "Axes":
    """Draw a push-stability diagram: phi (deg) across, delta (deg) up.

    Parameters
    ----------
    psd : PushStabilityDiagram
    vote : VoteCurve, optional
        When given, the convergent boundaries (stable orientations, solid)
        and divergent ones (funnel breakpoints, dotted) are drawn from
        ``push_function(vote, effective_direction(delta, theta))`` on rows of
        delta every ``delta_step``; otherwise only the bitmap and the cone
        lines are drawn.
    ax : matplotlib Axes, optional
    legend : bool
        Draw a legend to the right of the axes.
    title : str, optional
        Default: the friction coefficient and cone half-angle.
    delta_step : float
        Row spacing of the boundary lines (radians).
    link_tol : float
        Boundary points of neighbouring rows closer than this along phi
        (radians) are joined by a segment.

    Returns
    -------
    Axes
        The bitmap is the image with gid ``"psd"`` (array ``psd.values.T``,
        shape (n_delta, n_phi), extent [0, 360, 0, 180]); the cone lines have
        gids ``"cone right"`` and ``"cone left"``; the boundaries are line
        collections ``"convergent"`` and ``"divergent"``.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> from feederplan.mechanics.psd import push_stability_diagram
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> ax = plot_psd(push_stability_diagram(vc, 0.5, resolution=np.radians(2)))
    >>> ax.images[0].get_array().shape, list(ax.images[0].get_extent())
    ((90, 180), [0.0, 360.0, 0.0, 180.0])
    """
    from matplotlib.collections import LineCollection
    from matplotlib.colors import BoundaryNorm, ListedColormap

    if ax is None:
        ax = _new_axes((9.0, 4.6) if legend else (7.0, 4.0))
    cmap = ListedColormap([CLOCKWISE_COLOR, TRANSLATION_COLOR, ANTICLOCKWISE_COLOR])
    norm = BoundaryNorm([-1.5, -0.5, 0.5, 1.5], cmap.N)
    ax.imshow(np.asarray(psd.values).T, origin="lower", extent=(0.0, 360.0, 0.0, 180.0),
              aspect="auto", cmap=cmap, norm=norm, interpolation="nearest",
              gid="psd", zorder=0)
    th = np.degrees(psd.theta)
    ax.axhline(90.0 - th, color=CONE_COLOR, ls="--", lw=1.5, gid="cone right", zorder=3)
    ax.axhline(90.0 + th, color=CONE_COLOR, ls="--", lw=1.5, gid="cone left", zorder=3)
    if vote is not None:
        deltas, stable_rows, break_rows = _psd_boundaries(vote, psd.theta, delta_step)
        tol = np.degrees(link_tol)
        for gid, rows, color, ls in (("divergent", break_rows, DIVERGENT_COLOR, ":"),
                                     ("convergent", stable_rows, CONVERGENT_COLOR, "-")):
            segs, lonely = _link_rows(rows, deltas, tol)
            ax.add_collection(LineCollection(segs, colors=color, linestyles=ls,
                                             linewidths=2.0, gid=gid, zorder=4,
                                             clip_on=False, capstyle="butt"),
                              autolim=False)
            if len(lonely):
                ax.plot(lonely[:, 0], lonely[:, 1], ls="none", marker=".", ms=3,
                        color=color, gid=gid + " points", zorder=4, clip_on=False)
    _degree_ticks(ax, x=True, y=True)
    ax.set_xlabel("orientation $\\phi$ (deg)")
    ax.set_ylabel("push direction $\\delta$ (deg)")
    if title is None:
        title = f"Push-stability diagram, $\\mu$ = {psd.mu:g} ($\\theta$ = {th:.1f}°)"
    ax.set_title(title)
    if legend:
        translation = bool(np.any(np.asarray(psd.values) == 0))
        ax.legend(handles=_psd_legend_handles(translation=translation,
                                              boundaries=vote is not None),
                  loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
                  borderaxespad=0, framealpha=1.0)
    return ax


# --------------------------------------------------------------------------
# the extended PSD


def plot_epsd(epsd: "ExtendedPSD", ax: "Axes | None" = None, *,
              jump: float = JUMP_TOL, planes: bool = True) -> "Axes":
    """Draw the extended PSD in 3-D (phi, delta, mu), like the seed's figure 12.

    The vote transition curve is drawn at the lowest and highest mu; for
    every sampled mu the points where it crosses the friction-cone planes
    delta = 90 -+ theta (``epsd.right`` and ``epsd.left``); the critical
    friction values are horizontal levels marked with their cone lines and
    labelled ``"mu = 0.5"``.

    Parameters
    ----------
    epsd : ExtendedPSD
    ax : 3-D matplotlib Axes, optional
        Made with ``projection="3d"``; a new Figure when None.
    jump : float
        psi changes larger than this between samples break the curve (radians).
    planes : bool
        Shade the two friction-cone planes faintly.

    Returns
    -------
    Axes3D
        Crossings are the lines with gids ``"right crossings"`` and
        ``"left crossings"`` (data in degrees and mu); the curve ``"psi"``;
        critical levels ``"critical"``.

    Raises
    ------
    FeederplanError
        When ``ax`` is not a 3-D Axes.
    """
    if ax is None:
        ax = _new_axes((8.0, 6.4), projection="3d")
    elif not hasattr(ax, "get_zlim"):
        raise FeederplanError(
            f"plot_epsd: expected a 3-D Axes (projection='3d'), got {type(ax).__name__}")
    mu = np.asarray(epsd.mu, dtype=float)
    mu_lo, mu_hi = float(mu.min()), float(mu.max())
    theta = np.degrees(np.arctan(mu))

    if planes:
        m = np.linspace(mu_lo, mu_hi, 40)
        t = np.degrees(np.arctan(m))
        X, Z = np.meshgrid([0.0, 360.0], m)
        for sign, color in ((-1, CONE_COLOR), (1, "#7b3294")):
            Y = np.repeat((90.0 + sign * t)[:, None], 2, axis=1)
            ax.plot_surface(X, Y, Z, color=color, alpha=0.05, linewidth=0,
                            shade=False, zorder=0)

    keep = np.asarray(epsd.phi) < 2 * np.pi     # psi(360) is psi(0): next period
    x, y = _break_at_jumps(np.degrees(epsd.phi[keep]), np.degrees(epsd.psi[keep]),
                           np.degrees(jump))
    for z in (mu_lo, mu_hi):
        ax.plot(x, y, np.full_like(x, z), color="black", lw=1.2, gid="psi",
                label="vote transition curve $\\psi(\\phi)$" if z == mu_lo else None)

    for name, crossings, sign, color in (("right", epsd.right, -1, CONE_COLOR),
                                         ("left", epsd.left, 1, "#7b3294")):
        px = np.concatenate([np.degrees(np.asarray(c, float)) for c in crossings])
        pz = np.concatenate([np.full(len(c), m_) for c, m_ in zip(crossings, mu)])
        py = np.concatenate([np.full(len(c), 90.0 + sign * t_)
                             for c, t_ in zip(crossings, theta)])
        sym = "-" if sign < 0 else "+"
        ax.plot(px, py, pz, ls="none", marker="o", ms=2.0, color=color,
                gid=f"{name} crossings",
                label=f"$\\psi$ crosses $\\delta = 90° {sym} \\theta$ ({name} cone edge)")

    for k, mc in enumerate(np.asarray(epsd.critical_mu, dtype=float)):
        tc = np.degrees(np.arctan(mc))
        ax.plot([360, 360], [0, 180], [mc, mc], color=CRITICAL_COLOR, ls=":", lw=1.0,
                gid="critical level")
        for s in (-1, 1):
            ax.plot([0, 360], [90 + s * tc] * 2, [mc, mc], color=CRITICAL_COLOR, ls="--",
                    lw=1.2, gid="critical",
                    label="critical friction" if (k == 0 and s < 0) else None)

    ax.set_xlim(0, 360)
    ax.set_ylim(0, 180)
    ax.set_zlim(mu_lo, mu_hi)
    ax.set_xticks(np.arange(0, 361, 90))
    ax.set_yticks(np.arange(0, 181, 45))
    # the critical levels are labelled on the mu axis (3-D texts placed
    # beside the box would be cut off by a tight bounding box)
    crit = [float(m) for m in np.asarray(epsd.critical_mu, dtype=float)]
    span = mu_hi - mu_lo if mu_hi > mu_lo else 1.0
    ends = [m for m in (mu_lo, mu_hi)
            if all(abs(m - c) > 0.06 * span for c in crit)]
    ticks = sorted(ends + crit)
    ax.set_zticks(ticks)
    ax.set_zticklabels([f"$\\mu$ = {t:.3g}" if t in crit else f"{t:g}" for t in ticks])
    for t, lab in zip(ticks, ax.get_zticklabels()):
        if t in crit:
            lab.set_color(CRITICAL_COLOR)
            lab.set_gid("critical label")
    ax.set_xlabel("orientation $\\phi$ (deg)")
    ax.set_ylabel("push direction $\\delta$ (deg)")
    ax.set_zlabel("friction $\\mu$", labelpad=14)
    ax.set_box_aspect((2.0, 1.2, 1.1), zoom=0.95)
    ax.view_init(elev=22, azim=-58)
    ax.set_title("Extended push-stability diagram")
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)
    return ax


def plot_epsd_slices(epsd: "ExtendedPSD", vote: "VoteCurve", mus, fig: "Figure | None" = None,
                     *, resolution: float = np.radians(1.0),
                     delta_step: float = np.radians(1.0)) -> "Figure":
    """Stack PSD slices of the extended PSD, one per friction value.

    Parameters
    ----------
    epsd : ExtendedPSD
        Supplies the critical friction values; slices at one are marked.
    vote : VoteCurve
    mus : sequence of float
        Friction coefficients, one slice each, top to bottom.
    fig : matplotlib Figure, optional
        An empty figure to draw into; a new one when None.
    resolution : float
        PSD pixel size (radians).
    delta_step : float
        Row spacing of the boundary lines (radians).

    Returns
    -------
    Figure
        One Axes per slice, titled with mu; a critical slice's title says
        "(critical)" and its frame is drawn in red.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> from feederplan.mechanics.critical import extended_psd
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> fig = plot_epsd_slices(extended_psd(vc, 1.0, n_mu=3), vc, [0.2, 0.5])
    >>> [a.get_title() for a in fig.axes]
    ['$\\\\mu$ = 0.2', '$\\\\mu$ = 0.5 (critical)']
    """
    mus = [float(m) for m in np.atleast_1d(np.asarray(mus, dtype=float))]
    if not mus:
        raise FeederplanError("plot_epsd_slices: expected at least one friction value, got none")
    if fig is None:
        fig = _new_figure((7.6, 1.9 * len(mus) + 0.9))
    axes = fig.subplots(len(mus), 1, sharex=True, squeeze=False)[:, 0]
    crit = np.asarray(epsd.critical_mu, dtype=float)
    for a, m in zip(axes, mus):
        is_crit = bool(np.any(np.isclose(m, crit, rtol=1e-6, atol=1e-12)))
        psd = push_stability_diagram(vote, m, resolution=resolution)
        title = f"$\\mu$ = {m:.4g}" + (" (critical)" if is_crit else "")
        plot_psd(psd, vote, ax=a, legend=False, title=title, delta_step=delta_step)
        a.set_yticks([0, 90, 180])
        a.set_ylabel("$\\delta$ (deg)")
        if a is not axes[-1]:
            a.set_xlabel("")
        if is_crit:
            a.title.set_color(CRITICAL_COLOR)
            for sp in a.spines.values():
                sp.set_edgecolor(CRITICAL_COLOR)
                sp.set_linewidth(2.0)
    fig.legend(handles=_psd_legend_handles(translation=False), loc="outside lower center",
               ncol=3, fontsize=8, frameon=False)
    fig.suptitle("PSD slices of the extended push-stability diagram")
    return fig


# --------------------------------------------------------------------------
# the radius function


def _cyclic_minima(r, tol):
    """Indices of the strict local minima of a cyclic sequence; a plateau of
    equal values (within ``tol``) counts once, at its middle."""
    n = len(r)
    if n < 3 or np.ptp(r) <= tol:
        return np.array([], int)
    # run-length encode plateaus, starting at a run boundary
    same = np.abs(np.diff(np.append(r, r[0]))) <= tol        # i ~ i+1
    start = int(np.argmin(same)) + 1                        # a run begins here
    order = (np.arange(n) + start) % n
    runs, cur = [], [order[0]]
    for i in order[1:]:
        if same[(i - 1) % n]:
            cur.append(i)
        else:
            runs.append(cur)
            cur = [i]
    runs.append(cur)
    vals = np.array([r[run[0]] for run in runs])
    prev, nxt = np.roll(vals, 1), np.roll(vals, -1)
    out = [runs[k][len(runs[k]) // 2] for k in np.nonzero((vals < prev) & (vals < nxt))[0]]
    return np.sort(np.array(out, int))


def plot_radius(part: "Part", ax: "Axes | None" = None, *, step: float = CURVE_STEP,
                annotate: int = 12) -> "Axes":
    """Draw the radius function r(phi) with its local minima marked.

    The local minima are the stable orientations of a frictionless normal
    push (Goldberg 1993). The sample grid includes every orientation at
    which a hull edge lies flat, so polygon minima (kinks) are exact.

    Parameters
    ----------
    part : Part
    ax : matplotlib Axes, optional
    step : float
        Sampling step along phi (radians).
    annotate : int
        Write the orientation next to each minimum when there are at most
        this many.

    Returns
    -------
    Axes
        r is the line with gid ``"radius"``, the minima the markers ``"minima"``.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> ax = plot_radius(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> minima = [ln for ln in ax.lines if ln.get_gid() == "minima"][0]
    >>> np.round(minima.get_xdata(), 6).tolist()
    [0.0, 90.0, 180.0, 270.0, 360.0]
    """
    if ax is None:
        ax = _new_axes((9.0, 3.8))
    n = max(3, int(round(2 * np.pi / step)))
    d = part.hull_edges()[:, 1] - part.hull_edges()[:, 0]
    flat_phi = np.mod(-np.arctan2(d[:, 1], d[:, 0]), 2 * np.pi)
    phi = np.unique(np.concatenate([np.arange(n) * (2 * np.pi / n), flat_phi]))
    phi = phi[phi < 2 * np.pi]
    r = radius_function(part, phi)
    idx = _cyclic_minima(r, 1e-12 * part.size)
    x = np.degrees(np.append(phi, 2 * np.pi))
    ax.plot(x, np.append(r, r[0]), color="black", lw=1.6, gid="radius",
            label="radius function $r(\\phi)$")
    mx = np.degrees(phi[idx])
    my = r[idx]
    seam = mx <= 1e-9
    mx = np.concatenate([mx, mx[seam] + 360.0])
    my = np.concatenate([my, my[seam]])
    ax.plot(mx, my, ls="none", marker="v", ms=8, color=CONVERGENT_COLOR, mec="white",
            gid="minima", clip_on=False, zorder=4,
            label="local minima (stable, $\\mu = 0$, normal push)")
    if len(idx) <= annotate:
        for xi, yi in zip(mx[:len(idx)], my[:len(idx)]):
            ax.annotate(f"{xi:.1f}°", xy=(xi, yi), xytext=(0, -16), textcoords="offset points",
                        ha="center", fontsize=8, color=CONVERGENT_COLOR)
    _degree_ticks(ax, x=True)
    span = float(r.max() - r.min())
    pad = 0.15 * span if span > 0 else 0.1 * max(float(r.max()), 1.0)
    ax.set_ylim(float(r.min()) - 1.4 * pad, float(r.max()) + pad)
    ax.set_xlabel("orientation $\\phi$ (deg)")
    ax.set_ylabel(f"height of c above the fence, r ({part.units})")
    ax.set_title(f"Radius function of {part.name}")
    ax.grid(True, color="0.9", lw=0.6)
    ax.set_axisbelow(True)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0)
    return ax


# --------------------------------------------------------------------------
# plans


def _rot(angle):
    """The 2 x 2 anticlockwise rotation by ``angle`` (radians)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def _fence_offset(step):
    """World angle (radians) of a conveyor fence's frame: pi - beta (left), beta (right)."""
    return np.pi - step.beta if step.side == "left" else step.beta


def _step_shifts(plan):
    """alpha_k (radians) of every step: the part's rotation relative to fence
    k before step k (0 for the first step, which takes any orientation)."""
    if plan.model != "conveyor":
        return [0.0] + [float(st.alpha) for st in plan.steps[1:]]
    off = [_fence_offset(st) for st in plan.steps]
    return [0.0] + [float(off[k - 1] - off[k]) for k in range(1, len(off))]


def _stair_pieces(p, tol=STAIR_TOL):
    """The push function as pieces (x0, x1, y) in degrees on [0, 360).

    Each funnel gives one piece, or two when it wraps past 360 deg; y is its
    stable orientation, 0 deg drawn as 360 deg on the piece that ends at
    360, so the staircase runs from its first level up to 360 and is broken
    only where a funnel's stable orientation wraps.
    """
    pieces = []
    for so in p.orientations:
        lo, hi = np.degrees(so.funnel)
        s = float(np.degrees(so.phi))
        if lo < 0.0:                      # the funnel through 0: draw it from lo + 360
            lo, hi, s = lo + 360.0, hi + 360.0, s + 360.0
        s_un = s if s >= lo - tol else s + 360.0
        if hi <= 360.0 + tol:
            pieces.append((lo, min(hi, 360.0), s_un))
        else:
            pieces.append((lo, 360.0, s_un if s_un <= 360.0 + tol else s_un - 360.0))
            pieces.append((0.0, hi - 360.0, s_un - 360.0 if s_un >= 360.0 - tol else s_un))
    pieces = [q for q in pieces if q[1] - q[0] > tol]
    pieces.sort()
    pieces = np.array(pieces, dtype=float).reshape(-1, 3)
    # a funnel's end and the next one's start are the same breakpoint; make
    # them the same number (a wrapped end is computed as hi - 360)
    pieces[:-1, 1] = pieces[1:, 0]
    return pieces


def _stair_line(pieces, tol=STAIR_TOL):
    """Polyline (x, y) through the pieces: risers where y steps up, a NaN
    break where it steps down (a wrap)."""
    xs, ys = [], []
    for i, (x0, x1, y) in enumerate(pieces):
        if i and y < pieces[i - 1, 2] - tol:
            xs.append(x0)
            ys.append(np.nan)
        xs += [x0, x1]
        ys += [y, y]
    return np.array(xs), np.array(ys)


def _stair_eval(pieces, x_deg):
    """The staircase's level (deg) at each x (deg)."""
    x = np.mod(np.asarray(x_deg, dtype=float), 360.0)
    i = np.searchsorted(pieces[:, 0], x, side="right") - 1
    return pieces[np.clip(i, 0, len(pieces) - 1), 2]


def _unique_deg(values, tol=1e-6):
    """Sorted values (deg) with near-duplicates dropped."""
    v = np.sort(np.asarray(values, dtype=float))
    if len(v) == 0:
        return v
    return v[np.r_[True, np.diff(v) > tol]]


def _symmetric_copies(orientations, period):
    """Every orientation (radians) plus its copies a multiple of ``period`` away, wrapped."""
    k = int(round(2 * np.pi / period))
    o = np.asarray(orientations, dtype=float)
    return np.concatenate([wrap(o + j * period) for j in range(k)]) if len(o) else o


def _plan_grid(n_panels):
    """(rows, cols) of the plan trace's grid."""
    cols = n_panels if n_panels <= 3 else (2 if n_panels == 4 else 3)
    return int(np.ceil(n_panels / cols)), cols


def _fmt_deg(x, signed=False):
    return f"{np.degrees(x):+.1f}°" if signed else f"{np.degrees(x):.1f}°"


def _step_title(plan, k, step, alpha):
    """Two-line panel title: the action, then tau and the margin."""
    if plan.model in ("squeeze", "push-grasp"):
        head = f"{step.action} {k}" + (f": α = {_fmt_deg(alpha)}" if k > 1 else "")
        if step.action == "squeeze":
            margin = (f"margin {_fmt_deg(step.margin)}" if np.isfinite(step.margin) else "any start orientation")
            return f"{head}\nfrictionless jaws, {margin}"
        head += f", δ = {_fmt_deg(step.delta)}"
    elif plan.model == "push":
        head = f"push {k}: " + (f"α = {_fmt_deg(alpha)}, " if k > 1 else "")
        head += f"δ = {_fmt_deg(step.delta)}"
    else:
        head = f"fence {k}: {step.side}, β = {_fmt_deg(step.beta)}"
        if k > 1:
            head += f" (α = {_fmt_deg(alpha, signed=True)})"
    lo, hi = step.tau_range
    tau = (f"τ = {_fmt_deg(lo)}" if np.isclose(lo, hi, atol=STAIR_TOL)
           else f"τ = {np.degrees(lo):.1f}…{_fmt_deg(hi)}")
    margin = (f"margin {_fmt_deg(step.margin)}" if np.isfinite(step.margin)
              else "any start orientation")
    return f"{head}\n{tau}, {margin}"


def _draw_step_panel(ax, plan, vote, k, step, alpha, before):
    """One panel of :func:`plot_plan`; ``before`` (radians) is None for step 1."""
    from matplotlib.patches import Rectangle

    ax.plot([0, 360], [0, 360], color="0.75", ls="--", lw=0.8, zorder=1, gid="identity")
    outs = []
    if getattr(step, "action", None) is not None:     # parallel jaws: the squeeze or push-grasp function
        from ..mechanics.squeeze import push_grasp_function, squeeze_function
        fns = [squeeze_function(plan.part) if step.action == "squeeze"
               else push_grasp_function(plan.part, step.tau_range[0], vote)]
    else:
        lo, hi = step.tau_range
        taus = [lo] if np.isclose(lo, hi, atol=STAIR_TOL) else [lo, hi]
        fns = [push_function(vote, float(tau)) for tau in taus]
    for j, p in enumerate(fns):
        pieces = _stair_pieces(p)
        color, suffix = (("black", "") if j == 0 else (TAU_HI_COLOR, " (tau hi)"))
        if len(pieces):
            x, y = _stair_line(pieces)
            ax.plot(x, y, color=color, lw=1.8 if j == 0 else 1.4, zorder=3 - j,
                    gid="push function" + suffix, solid_capstyle="butt")
        b = np.degrees(p.breakpoints)
        if len(b):
            ax.vlines(b, 0, 360, colors=DIVERGENT_COLOR, linestyles=":", lw=1.2,
                      alpha=1.0 if j == 0 else 0.5, zorder=1, gid="breakpoints" + suffix)
        s = _with_seam(np.degrees(p.stable))
        ax.plot(s, s, ls="none", marker="o", ms=5, color=CONVERGENT_COLOR, mec="white",
                mew=0.8, zorder=5, clip_on=False, gid="stable" + suffix)
        if before is None:
            outs.append(pieces[:, 2] if len(pieces) else np.array([]))
        else:
            x_in = np.degrees(before)
            outs.append(_stair_eval(pieces, x_in) if len(pieces) else np.full(len(x_in), np.nan))

    edge = -AXIS_PAD
    ax.set_xlim(edge, 360 + AXIS_PAD)
    ax.set_ylim(edge, 360 + AXIS_PAD)
    if before is None:
        ax.add_patch(Rectangle((0, edge), 360, 0.8 * AXIS_PAD, facecolor=PLAN_COLOR, alpha=0.3,
                               edgecolor="none", zorder=4, gid="before band"))
        ax.text(180, edge + 0.4 * AXIS_PAD, "any orientation", ha="center", va="center",
                fontsize=6.5, color=PLAN_COLOR, zorder=6)
    else:
        x_in = np.degrees(before)
        for j, y_out in enumerate(outs):
            for xi, yi in zip(x_in, y_out):
                if not np.isfinite(yi):
                    continue
                ax.plot([xi, xi, edge], [edge, yi, yi], color=PLAN_COLOR, lw=1.0,
                        alpha=0.85 if j == 0 else 0.45, zorder=4, gid="transition",
                        solid_joinstyle="miter")
                if xi - edge > ARROW_LEN:
                    ax.annotate("", xy=(edge, yi), xytext=(edge + ARROW_LEN, yi),
                                arrowprops=dict(arrowstyle="-|>", color=PLAN_COLOR, lw=1.0,
                                                shrinkA=0, shrinkB=4, mutation_scale=9),
                                zorder=4)
        ax.plot(x_in, np.full_like(x_in, edge), ls="none", marker="^", ms=7,
                color=PLAN_COLOR, mec="white", mew=0.8, zorder=6, clip_on=False, gid="before")
    after = _unique_deg(np.concatenate(outs))
    after = after[np.isfinite(after)]
    ax.plot(np.full_like(after, edge), after, ls="none", marker="o", ms=6, color=PLAN_COLOR,
            mec="white", mew=0.8, zorder=6, clip_on=False, gid="after")

    ticks = np.arange(0, 361, 90)
    ax.set_xticks(ticks)
    ax.set_yticks(ticks)
    ax.set_xticks(np.arange(45, 360, 90), minor=True)
    ax.set_yticks(np.arange(45, 360, 90), minor=True)
    ax.tick_params(labelsize=8)
    ax.grid(True, which="both", color="0.92", lw=0.6)
    ax.set_axisbelow(True)
    ax.set_aspect("equal")
    ax.set_xlabel("$\\phi$ before (deg)", fontsize=8, labelpad=1)
    ax.set_ylabel("$\\phi$ after (deg)", fontsize=8, labelpad=1)
    ax.set_title(_step_title(plan, k, step, alpha), fontsize=8.5)
    ax.set_gid(f"step {k}")


def _part_on_fence(part, phi):
    """Outline and holes rotated by ``phi`` and shifted to rest on y = 0, and
    the shift (dx = 0, dy)."""
    R = _rot(phi)
    outline = part.outline @ R.T
    dy = -float(outline[:, 1].min())
    shift = np.array([0.0, dy])
    return outline + shift, [h @ R.T + shift for h in part.holes], R, shift


def _draw_final_panel(ax, plan):
    """The part at its final orientation resting on the (last) fence."""
    from matplotlib.patches import Polygon as PolygonPatch
    from matplotlib.patches import Rectangle

    part = plan.part
    outline, holes, R, shift = _part_on_fence(part, plan.final)
    size = part.size
    lo = outline.min(axis=0)
    hi = outline.max(axis=0)
    pad = 0.18 * size
    ax.add_patch(Rectangle((lo[0] - pad, -0.12 * size), hi[0] - lo[0] + 2 * pad, 0.12 * size,
                           facecolor="0.85", edgecolor="none", hatch="////", zorder=1,
                           gid="fence base"))
    ax.plot([lo[0] - pad, hi[0] + pad], [0, 0], color=FENCE_COLOR, lw=2.5, zorder=2,
            gid="fence", solid_capstyle="butt")
    ax.add_patch(PolygonPatch(outline, closed=True, facecolor=PART_FACE, edgecolor=PART_EDGE,
                              lw=1.5, zorder=3, gid="final part"))
    for h in holes:
        ax.add_patch(PolygonPatch(h, closed=True, facecolor="white", edgecolor=PART_EDGE,
                                  lw=1.2, zorder=4, gid="hole"))
    if plan.final_edge is not None:
        e = np.asarray(plan.final_edge, dtype=float) @ R.T + shift
        ax.plot(e[:, 0], e[:, 1], color=CONVERGENT_COLOR, lw=3.0, zorder=5,
                solid_capstyle="butt", gid="resting edge")
    c = part.com @ R.T + shift
    ax.plot([c[0]], [c[1]], marker="o", ms=6, color=COM_COLOR, mec="white", mew=1.0,
            ls="none", zorder=6, gid="com")
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(-0.12 * size, hi[1] + pad)
    ax.tick_params(labelsize=8)
    ax.set_xlabel(f"x ({part.units})", fontsize=8, labelpad=1)
    ax.set_ylabel(f"y ({part.units})", fontsize=8, labelpad=1)
    title = f"final: $\\phi$ = {_fmt_deg(plan.final)}"
    period = getattr(plan, "period", part.period)
    if period < 2 * np.pi - 1e-9:
        title += f" (mod {np.degrees(period):g}°)"
    if plan.model == "conveyor":
        title += f"\nworld orientation ω = {_fmt_deg(plan.final_world)}"
    elif plan.model in ("squeeze", "push-grasp"):
        title += "\nbetween the jaws"
    else:
        title += "\non the last fence"
    ax.set_title(title, fontsize=8.5)
    ax.set_gid("final")


def plot_plan(plan: "Plan", fig: "Figure | None" = None) -> "Figure":
    """Draw a plan's trace: one panel per step and the part at the end.

    Panel k shows the push function of step k as a staircase (phi before ->
    phi after, degrees) at the step's effective direction ``tau_range[0]``,
    and for a friction range also at ``tau_range[1]`` (lighter); its funnel
    breakpoints (dotted blue) and stable orientations (red, on the
    diagonal). The orientations possible before the step (those after step
    k - 1 shifted by alpha_k, with their copies under the part's symmetry;
    for step 1 any orientation, a shaded band) are marked on the input axis
    and joined to where they land on the output axis. The title gives the
    action (alpha and delta, or side and beta), tau and the step's margin. A
    last panel shows the part resting on the fence at ``plan.final``.

    For conveyor plans the shift of step k is alpha_k = o_{k-1} - o_k, with
    o = pi - beta (left fence) or beta (right), and tau is 90 deg - theta
    (left) or 90 deg + theta (right).

    Parameters
    ----------
    plan : Plan
        From :func:`feederplan.planning.plan.solve`.
    fig : matplotlib Figure, optional
        An empty figure to draw into; a new one when None.

    Returns
    -------
    Figure
        ``len(plan.steps) + 1`` Axes: panels with gids ``"step 1"`` ... and
        ``"final"``. In a step panel the staircase is the line with gid
        ``"push function"`` (``"push function (tau hi)"`` for the other end
        of a range), breakpoints the collection ``"breakpoints"``, stable
        orientations ``"stable"``; the orientations before the step are the
        markers ``"before"`` (x, degrees; the patch ``"before band"`` for
        step 1), after it the markers ``"after"`` (y, degrees), joined by
        the lines ``"transition"``. The final panel holds the patch
        ``"final part"``, the fence line ``"fence"`` (y = 0) and the
        ``"resting edge"``.

    See Also
    --------
    plot_layout : the conveyor fences of a plan, drawn to scale.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.planning.plan import solve
    >>> from feederplan.mechanics.friction import Friction
    >>> plan = solve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), Friction(0.0), n_starts=500)
    >>> [a.get_gid() for a in plot_plan(plan).axes]
    ['step 1', 'step 2', 'final']
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    part = plan.part
    n = len(plan.steps)
    rows, cols = _plan_grid(n + 1)
    if fig is None:
        fig = _new_figure((PANEL_SIZE[0] * cols + 0.4, PANEL_SIZE[1] * rows + 1.0))
    grid = fig.add_gridspec(rows, cols)
    vote = vote_curve(part)
    shifts = _step_shifts(plan)
    previous = None
    for i, (step, alpha) in enumerate(zip(plan.steps, shifts)):
        ax = fig.add_subplot(grid[i // cols, i % cols])
        before = None
        if i:
            before = np.sort(_symmetric_copies(np.asarray(previous) + alpha, part.period))
        _draw_step_panel(ax, plan, vote, i + 1, step, alpha, before)
        previous = step.orientations
    _draw_final_panel(fig.add_subplot(grid[n // cols, n % cols:]), plan)

    ranged = any(not np.isclose(*st.tau_range, atol=STAIR_TOL) for st in plan.steps)
    handles = [Line2D([], [], color="black", lw=1.8, label="push function at $\\tau_{lo}$"
                      if ranged else "push function")]
    if ranged:
        handles.append(Line2D([], [], color=TAU_HI_COLOR, lw=1.4,
                              label="push function at $\\tau_{hi}$"))
    handles += [
        Line2D([], [], color=DIVERGENT_COLOR, ls=":", lw=1.5, label="funnel breakpoint"),
        Line2D([], [], ls="none", marker="o", color=CONVERGENT_COLOR, mec="white",
               label="stable orientation"),
        Line2D([], [], ls="none", marker="^", ms=7, color=PLAN_COLOR, mec="white",
               label="possible before the step"),
        Line2D([], [], ls="none", marker="o", ms=6, color=PLAN_COLOR, mec="white",
               label="possible after the step"),
        Patch(facecolor=PLAN_COLOR, alpha=0.3, label="any orientation"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 4),
               fontsize=8, frameon=False)
    from ..readwrite.report import NOUNS
    title = f"Plan for {part.name}: {n} {NOUNS[plan.model][n != 1]}, $\\mu$ = {plan.friction}"
    if np.isfinite(plan.margin):
        title += f", margin {_fmt_deg(plan.margin)}"
    ver = plan.verification
    title += f"\nverified on {ver.successes:,} of {ver.trials:,} simulated starts"
    if part.symmetry > 1:
        title += f"; orientations modulo {360 / part.symmetry:g}° ({part.symmetry}-fold symmetric)"
    fig.suptitle(title, fontsize=10)
    return fig


# --------------------------------------------------------------------------
# conveyor layouts


def _fence_geometry(plan, clearance, gap):
    """Start, end, direction, upstream normal and drawn length of every fence."""
    W = float(plan.belt_width)
    half = 0.5 * W
    across = W - clearance
    x = 0.0
    out = []
    for st in plan.steps:
        b = float(st.beta)
        sgn = 1.0 if st.side == "left" else -1.0
        length = min(float(st.fence_length), across / np.sin(b))
        start = np.array([x, sgn * half])
        d = np.array([np.cos(b), -sgn * np.sin(b)])          # along the fence, downstream
        normal = np.array([-np.sin(b), -sgn * np.cos(b)])    # the side the part is on
        end = start + length * d
        out.append(dict(start=start, end=end, d=d, n=normal, length=length, sgn=sgn))
        x = float(end[0]) + gap
    return out


def _layout_geometry(plan, start):
    """Fences, the part's trip for one start, and the belt's extent of a conveyor layout.

    Returns ``(fences, path, ghosts, (belt_lo, belt_hi))``: the fences of
    :func:`_fence_geometry`, the path (k, 2) of the centre of mass from the
    entry (``path[0]``) to the exit (``path[-1]``), ``(omega, com)`` of the
    part resting near the end of each fence, and the belt's x range. Shared
    by :func:`plot_layout` and :mod:`feederplan.readwrite.layout_dxf`.
    """
    part = plan.part
    size = part.size
    W = float(plan.belt_width)
    clearance = min(max(1.3 * size, 0.12 * W), 0.45 * W)
    fences = _fence_geometry(plan, clearance, 2.0 * size)
    body = part.outline - part.com
    vote = vote_curve(part)

    # the part's trip for one start: rest against each fence near its end
    omega = float(start)
    x0 = -1.6 * size
    y = 0.0
    path = [(x0, y)]
    ghosts = []
    for st, f in zip(plan.steps, fences):
        off = _fence_offset(st)
        p = push_function(vote, float(st.tau_range[0]))
        omega = float(wrap(p(wrap(omega - off)) + off))
        q = body @ _rot(omega).T
        height = -float((q @ f["n"]).min())
        s_end = max(f["length"] - float((q @ f["d"]).max()) - 0.04 * size, 0.0)
        line0 = f["start"] + height * f["n"]                 # the com slides on this line
        s_hit = float(np.clip((y - line0[1]) / f["d"][1], 0.0, s_end))
        com = line0 + s_end * f["d"]
        path += [tuple(line0 + s_hit * f["d"]), tuple(com)]
        ghosts.append((omega, com))
        y = float(com[1])
    x_exit = float(max(f["end"][0] for f in fences)) + 2.2 * size
    path.append((x_exit, y))
    return fences, np.array(path), ghosts, (x0 - 1.8 * size, x_exit + 1.6 * size)


def plot_layout(plan: "Plan", ax: "Axes | None" = None, *,
                start: float = START_ORIENTATION) -> "Axes":
    """Draw a conveyor plan's belt and fences to scale.

    The belt (width ``plan.belt_width``) runs in +x; a left fence is
    attached to the +y edge, a right fence to the -y edge, and slopes into
    the belt at its angle beta to the motion, reaching to a part's width or
    so from the far edge (so the part can leave its end). Fences follow one
    another along x with a gap of two part sizes. The part is drawn at the
    start in orientation ``start``, faintly against each fence where the
    plan leaves it when started that way, and at the exit in the plan's
    final world orientation ``plan.final_world``.

    Parameters
    ----------
    plan : Plan
        A conveyor plan from :func:`feederplan.planning.plan.solve`.
    ax : matplotlib Axes, optional
    start : float
        World orientation (radians) of the part drawn at the start.

    Returns
    -------
    Axes
        The belt is the patch with gid ``"belt"`` (height ``belt_width``),
        fences the lines ``"fence"`` (one per step, in order; slope
        -tan(beta) for a left fence, +tan(beta) for a right one), their
        labels the texts ``"fence label"``; the parts the patches
        ``"start part"``, ``"part at fence"`` (one per fence) and ``"exit
        part"``; the part's path the line ``"path"``.

    Raises
    ------
    FeederplanError
        When ``plan`` is not a conveyor plan.

    See Also
    --------
    plot_plan : the plan's trace through its push functions.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.planning.plan import solve
    >>> from feederplan.mechanics.friction import Friction
    >>> from feederplan.planning.feeder import FeederSpec
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> ax = plot_layout(solve(rect, Friction(0.0), FeederSpec("conveyor"), n_starts=500))
    >>> len([ln for ln in ax.lines if ln.get_gid() == "fence"])
    2
    >>> plot_layout(solve(rect, Friction(0.0), n_starts=500))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    feederplan.errors.FeederplanError: plot_layout: a fence layout ... got a 'push' plan
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle
    from matplotlib.patches import Polygon as PolygonPatch

    if plan.model != "conveyor":
        raise FeederplanError("plot_layout: a fence layout is drawn for conveyor plans, "
                              f"got a {plan.model!r} plan")
    part = plan.part
    units = part.units
    size = part.size
    W = float(plan.belt_width)
    half = 0.5 * W
    fences, path, ghosts, (belt_lo, belt_hi) = _layout_geometry(plan, start)
    body = part.outline - part.com
    holes = [h - part.com for h in part.holes]
    length = belt_hi - belt_lo

    own = ax is None
    if own:
        aspect = 1.04 * length / (W * (1 + 2 * LAYOUT_MARGIN))
        width = float(np.clip(2.4 * aspect + 1.2, 8.0, 13.0))
        ax = _new_axes((width, (width - 1.2) / aspect + 1.4))

    ax.add_patch(Rectangle((belt_lo, -half), length, W, facecolor=BELT_FACE, edgecolor="none",
                           zorder=0, gid="belt"))
    for yy in (-half, half):
        ax.plot([belt_lo, belt_hi], [yy, yy], color="0.45", lw=1.6, zorder=1, gid="belt edge")
    # chevrons along the belt's centre line: it moves in +x
    step = max(W, length / 12.0)
    for xc in np.arange(belt_lo + 0.5 * step, belt_hi - 0.3 * step, step):
        ax.annotate("", xy=(xc + 0.28 * W, -0.42 * W), xytext=(xc, -0.42 * W),
                    arrowprops=dict(arrowstyle="-|>", color="0.72", lw=1.2, mutation_scale=10),
                    zorder=1)
    # the belt's direction, labelled outside the edge that fence 1's label leaves free
    yb = -fences[0]["sgn"] * (half + 0.1 * W)
    xb = belt_lo + 0.02 * length
    ax.annotate("", xy=(xb + 0.5 * W, yb), xytext=(xb, yb),
                arrowprops=dict(arrowstyle="-|>", color="0.35", lw=1.4, mutation_scale=12))
    ax.text(xb + 0.56 * W, yb, "belt motion (+x)", va="center", ha="left", fontsize=8,
            color="0.35", gid="belt label")

    ax.plot(path[:, 0], path[:, 1], color=PLAN_COLOR, ls="--", lw=1.0, alpha=0.8, zorder=2,
            gid="path")
    for k, (st, f) in enumerate(zip(plan.steps, fences), start=1):
        seg = np.array([f["start"], f["end"]])
        ax.plot(seg[:, 0], seg[:, 1], color=FENCE_COLOR, lw=3.0, zorder=4,
                solid_capstyle="round", gid="fence")
        ax.plot([f["start"][0]], [f["start"][1]], marker="s", ms=6, color=FENCE_COLOR,
                zorder=4, gid="fence mount")
        ty = f["sgn"] * (half + 0.07 * W)
        ax.text(f["start"][0], ty, f"{k}: {st.side}, β = {_fmt_deg(st.beta)}", fontsize=8,
                ha="left", va="bottom" if f["sgn"] > 0 else "top", color=FENCE_COLOR,
                zorder=5, gid="fence label")
        mid = f["start"] + 0.5 * f["length"] * f["d"] - 0.06 * W * f["n"]
        ax.text(mid[0], mid[1], str(k), fontsize=8, ha="center", va="center", zorder=5,
                color="white", fontweight="bold", gid="fence number",
                bbox=dict(boxstyle="circle,pad=0.2", fc=FENCE_COLOR, ec="none"))

    def draw(omega, at, gid, alpha, lw):
        R = _rot(omega)
        ax.add_patch(PolygonPatch(body @ R.T + at, closed=True, facecolor=PART_FACE,
                                  edgecolor=PART_EDGE, lw=lw, alpha=alpha, zorder=3, gid=gid))
        for h in holes:
            ax.add_patch(PolygonPatch(h @ R.T + at, closed=True, facecolor=BELT_FACE,
                                      edgecolor=PART_EDGE, lw=0.8 * lw, alpha=alpha, zorder=3,
                                      gid=gid + " hole"))
        ax.plot([at[0]], [at[1]], marker="o", ms=3.5, color=COM_COLOR, alpha=alpha, zorder=3,
                gid=gid + " com")

    draw(float(start), path[0], "start part", 1.0, 1.4)
    for omega, com in ghosts:
        draw(omega, com, "part at fence", 0.55, 1.0)
    draw(float(plan.final_world), path[-1], "exit part", 1.0, 1.6)
    for (px, py), text, gid in ((path[0], f"start\nω = {_fmt_deg(start)}", "start label"),
                                (path[-1], f"exit\nω = {_fmt_deg(plan.final_world)}",
                                 "exit label")):
        up = py <= 0.0          # label on the side with more room
        ax.text(px, py + (0.75 if up else -0.75) * size, text, fontsize=8, ha="center",
                va="bottom" if up else "top", color=PART_EDGE, zorder=5, gid=gid)

    ax.set_aspect("equal")
    ax.set_xlim(belt_lo - 0.02 * length, belt_hi + 0.02 * length)
    ax.set_ylim(-half - LAYOUT_MARGIN * W, half + LAYOUT_MARGIN * W)
    ax.set_xlabel(f"x along the belt ({units})")
    ax.set_ylabel(f"y across ({units})")
    n = len(plan.steps)
    ax.set_title(f"Conveyor layout for {part.name}: {n} fence{'s' if n != 1 else ''}, "
                 f"belt width {W:g} {units}, $\\mu$ = {plan.friction}")
    handles = [
        Patch(facecolor=BELT_FACE, edgecolor="0.45", label="belt"),
        Line2D([], [], color=FENCE_COLOR, lw=3.0, label="fence (number: side, β)"),
        Patch(facecolor=PART_FACE, edgecolor=PART_EDGE, label="part: start, exit"),
        Patch(facecolor=PART_FACE, edgecolor=PART_EDGE, alpha=0.55,
              label="part leaving each fence"),
        Line2D([], [], color=PLAN_COLOR, ls="--", lw=1.0, label="path of its centre of mass"),
    ]
    if own:
        ax.figure.legend(handles=handles, loc="outside lower center", ncol=len(handles),
                         fontsize=8, frameon=False)
    else:
        ax.legend(handles=handles, loc="best", fontsize=7)
    return ax


# --------------------------------------------------------------------------
# output


def save_figure(fig, path) -> Path:
    """Save a figure as PNG, SVG or PDF (chosen by the suffix), 150 dpi, tight.

    Parameters
    ----------
    fig : matplotlib Figure (or an Axes, whose figure is saved)
    path : str or Path

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ConfigError
        When the suffix is not ``.png``, ``.svg`` or ``.pdf``.

    Examples
    --------
    >>> save_figure(None, "out.jpg")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: out.jpg: expected an output file ending in .png, .svg or .pdf, got '.jpg'
    """
    path = Path(path)
    suffix = path.suffix
    if suffix.lower() not in SAVE_SUFFIXES:
        raise ConfigError(
            f"{path}: expected an output file ending in .png, .svg or .pdf, got '{suffix}'")
    if not hasattr(fig, "savefig"):
        fig = fig.figure
    fig.savefig(path, dpi=SAVE_DPI, bbox_inches="tight", format=suffix.lower()[1:])
    return path


# --------------------------------------------------------------------------
# the diameter function (parallel-jaw grippers)


def plot_diameter(part: "Part", ax: "Axes | None" = None, *, step: float = CURVE_STEP,
                  annotate: int = 12) -> "Axes":
    """Draw the diameter function d(phi) with the squeeze function's steps.

    The jaws' opening d (left axis, the part's units) over 0..360 deg, its
    local minima (stable squeeze orientations) and maxima (breakpoints,
    dotted verticals), and on a twin right axis the squeeze function
    s(phi) as a staircase in degrees. The picture repeats after 180 deg:
    a squeeze cannot tell phi from phi + 180 deg.

    Parameters
    ----------
    part : Part
    ax : matplotlib Axes, optional
    step : float
        Sampling step along phi (radians); flush edges and extrema are added.
    annotate : int
        Write the orientation next to each minimum when there are at most
        this many.

    Returns
    -------
    Axes
        d is the line with gid ``"diameter"``, the minima the markers
        ``"minima"``, the maxima the markers ``"maxima"``; the staircase
        (gid ``"squeeze"``) is on the twin axes with gid ``"squeeze-axes"``
        (in ``ax.figure.axes``).

    References
    ----------
    .. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
       Algorithmica 10, 1993.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> ax = plot_diameter(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> minima = [ln for ln in ax.lines if ln.get_gid() == "minima"][0]
    >>> np.round(minima.get_xdata(), 6).tolist()
    [0.0, 90.0, 180.0, 270.0, 360.0]
    """
    from ..mechanics.squeeze import diameter_curve, squeeze_function

    if ax is None:
        ax = _new_axes((9.0, 3.8))
    s = squeeze_function(part)
    dc = diameter_curve(part, step=step, squeeze=s)
    x = np.degrees(np.append(dc.phi, 2 * np.pi))
    y = np.append(dc.d, dc.d[0])
    ax.plot(x, y, color="black", lw=1.6, gid="diameter", label="diameter (jaw opening) $d(\\phi)$")
    mx, my = np.degrees(dc.minima), dc.at(dc.minima)
    seam = mx <= 1e-9
    mx, my = np.concatenate([mx, mx[seam] + 360.0]), np.concatenate([my, my[seam]])
    ax.plot(mx, my, ls="none", marker="v", ms=8, color=CONVERGENT_COLOR, mec="white", gid="minima",
            clip_on=False, zorder=4, label="local minima (stable squeezes)")
    bx, by = np.degrees(dc.maxima), dc.at(dc.maxima)
    ax.plot(bx, by, ls="none", marker="^", ms=7, color=DIVERGENT_COLOR, mec="white", gid="maxima",
            clip_on=False, zorder=4, label="local maxima (breakpoints)")
    for b in bx:
        ax.axvline(b, color=DIVERGENT_COLOR, ls=":", lw=1.0)
    if len(dc.minima) <= annotate:
        for xi, yi in zip(mx[:len(dc.minima)], my[:len(dc.minima)]):
            ax.annotate(f"{xi:.1f}°", xy=(xi, yi), xytext=(0, -16), textcoords="offset points",
                        ha="center", fontsize=8, color=CONVERGENT_COLOR)
    _degree_ticks(ax, x=True)
    span = float(dc.d.max() - dc.d.min())
    pad = 0.15 * span if span > 0 else 0.1 * max(float(dc.d.max()), 1.0)
    ax.set_ylim(float(dc.d.min()) - 1.4 * pad, float(dc.d.max()) + pad)
    ax.set_xlabel("orientation $\\phi$ before the squeeze (deg)")
    ax.set_ylabel(f"jaw opening d ({part.units})")
    ax.set_title(f"Diameter function and squeeze function of {part.name}")
    ax.grid(True, color="0.9", lw=0.6)
    ax.set_axisbelow(True)
    twin = ax.twinx()
    if len(s.stable):
        sx, sy = _stair_line(_stair_pieces(s))
    else:                                   # constant width: the part does not turn
        sx, sy = np.array([0.0, 360.0]), np.array([0.0, 360.0])
    twin.plot(sx, sy, color=PLAN_COLOR, lw=1.2, alpha=0.8, gid="squeeze",
              label="squeeze function $s(\\phi)$ (right axis)")
    twin.set_ylim(0.0, 360.0)
    twin.set_yticks(np.arange(0, 361, 90))
    twin.set_ylabel("orientation after the squeeze (deg)", color=PLAN_COLOR)
    twin.set_gid("squeeze-axes")
    handles = ax.get_legend_handles_labels()[0] + twin.get_legend_handles_labels()[0]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.16, 1.0), fontsize=8, borderaxespad=0)
    return ax

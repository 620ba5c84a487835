"""Push-stability diagrams: the PSD bitmap with its boundaries, and the extended PSD over friction.

:func:`plot_psd` draws a push-stability diagram, phi (deg) across and the
push direction delta (deg) up, with its convergent and divergent boundary
lines; :func:`plot_epsd` the extended PSD in 3-D (phi, delta, mu), like the
seed paper's figure 12; :func:`plot_epsd_slices` a stack of PSD slices, one
per friction value. The colour key is :mod:`feederplan.drawing.style`'s;
matplotlib is imported inside the functions.

References
----------
.. [1] R. C. Brost, "Automatic grasp planning in the presence of
   uncertainty", IJRR 7(1), 1988.
.. [2] The seed paper: "Qualitative Transitions in Object Reorienting Behaviour, Part 1: The
   Effects of Varying Friction", figures 4, 7, 8 and 12.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import FeederplanError
from ..mechanics.funnels import effective_direction, push_function
from ..mechanics.psd import push_stability_diagram
from .style import (
    ANTICLOCKWISE_COLOR,
    CLOCKWISE_COLOR,
    CONE_COLOR,
    CONVERGENT_COLOR,
    CRITICAL_COLOR,
    DIVERGENT_COLOR,
    JUMP_TOL,
    TRANSLATION_COLOR,
    _break_at_jumps,
    _degree_ticks,
    _new_axes,
    _new_figure,
    _with_seam,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..mechanics.critical import ExtendedPSD
    from ..mechanics.psd import PushStabilityDiagram
    from ..mechanics.vote import VoteCurve

__all__ = ["plot_psd", "link_rows", "plot_epsd", "plot_epsd_slices", "psd_pixel_limit", "PSD_FIGSIZE",
           "PSD_FIGSIZE_BARE"]

#: Size (inches) of the figure :func:`plot_psd` makes, with its legend and without.
PSD_FIGSIZE = (9.0, 4.6)
PSD_FIGSIZE_BARE = (7.0, 4.0)

#: Row spacing along delta for the PSD's boundary lines (radians).
BOUNDARY_STEP = np.radians(0.5)
#: Boundary points in neighbouring rows closer than this along phi are
#: joined by a segment (radians).
LINK_TOL = np.radians(4.0)


def link_rows(rows, ys, tol):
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
# the push-stability diagram


def psd_pixel_limit(*, legend: bool = True, dpi: float | None = None) -> tuple[float, float]:
    """The finest PSD pixels (phi, delta), radians, that a saved picture of :func:`plot_psd` shows.

    The bitmap is resampled to the saved figure's pixels (PNG, and the
    images embedded in SVG and PDF alike), and its axes are narrower than the
    figure; so a PSD pixel smaller than 360 deg / (figure width in pixels)
    along phi, or 180 deg / (figure height in pixels) along delta, is never
    seen. Computing finer pixels only costs memory.

    Parameters
    ----------
    legend : bool
        The figure with the legend (:data:`PSD_FIGSIZE`) or without
        (:data:`PSD_FIGSIZE_BARE`).
    dpi : float, optional
        Pixels per inch of the saved file; default
        :data:`feederplan.drawing.save.SAVE_DPI`.

    Returns
    -------
    (float, float)
        Pixel sizes along phi and along delta (radians).

    Examples
    --------
    >>> [round(float(np.degrees(r)), 3) for r in psd_pixel_limit()]     # 1350 x 690 pixels at 150 dpi
    [0.267, 0.261]
    """
    from .save import SAVE_DPI

    dpi = SAVE_DPI if dpi is None else dpi
    w, h = PSD_FIGSIZE if legend else PSD_FIGSIZE_BARE
    return 2 * np.pi / (w * dpi), np.pi / (h * dpi)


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
    >>> import feederplan as fp
    >>> vc = fp.vote_curve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> ax = plot_psd(fp.push_stability_diagram(vc, 0.5, resolution=np.radians(2)))
    >>> ax.images[0].get_array().shape, list(ax.images[0].get_extent())
    ((90, 180), [0.0, 360.0, 0.0, 180.0])
    """
    from matplotlib.collections import LineCollection
    from matplotlib.colors import BoundaryNorm, ListedColormap

    if ax is None:
        ax = _new_axes(PSD_FIGSIZE if legend else PSD_FIGSIZE_BARE)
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
            segs, lonely = link_rows(rows, deltas, tol)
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


#: Critical friction values closer than this fraction of the mu axis share one label (theirs overlap).
EPSD_LABEL_GAP = 0.06
#: The mu axis's title this far (points) from the axis: beyond the widest "mu = ..., ..." label.
EPSD_ZLABEL_PAD = 40


def epsd_tick_labels(ticks, crit, span) -> list:
    """The mu axis's labels: ``"mu = 0.5"`` at a critical value, the value at an end; critical values
    closer together than :data:`EPSD_LABEL_GAP` x ``span`` named in one label at the lowest, the others
    left blank (their ticks stay), so that no two labels overlap and every value is named.

    Examples
    --------
    >>> print(epsd_tick_labels([0.0, 0.143, 0.2, 1.0, 2.5], [0.143, 0.2, 1.0], 2.5))
    ['0', '$\\\\mu$ = 0.143, 0.2', '', '$\\\\mu$ = 1', '2.5']
    """
    labels = [f"{t:g}" for t in ticks]
    group = []
    for i, t in enumerate(list(ticks) + [np.inf]):
        if group and (t not in crit or t - ticks[group[-1]] >= EPSD_LABEL_GAP * span):
            labels[group[0]] = "$\\mu$ = " + ", ".join(f"{ticks[j]:.3g}" for j in group)
            for j in group[1:]:
                labels[j] = ""
            group = []
        if t in crit:
            group.append(i)
    return labels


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
            if all(abs(m - c) > EPSD_LABEL_GAP * span for c in crit)]
    ticks = sorted(ends + crit)
    ax.set_zticks(ticks)
    ax.set_zticklabels(epsd_tick_labels(ticks, crit, span))
    for t, lab in zip(ticks, ax.get_zticklabels()):
        lab.set_horizontalalignment("left")     # beside its tick, not across it
        if t in crit:
            lab.set_color(CRITICAL_COLOR)
            lab.set_gid("critical label")
    ax.set_xlabel("orientation $\\phi$ (deg)")
    ax.set_ylabel("push direction $\\delta$ (deg)")
    ax.set_zlabel("friction $\\mu$", labelpad=EPSD_ZLABEL_PAD)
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
    >>> import feederplan as fp
    >>> vc = fp.vote_curve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> fig = plot_epsd_slices(fp.extended_psd(vc, 1.0, n_mu=3), vc, [0.2, 0.5])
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

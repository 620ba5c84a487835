"""Pictures of the centre of mass as a design parameter: a CoM map's panels, and a plan's CoM region.

:func:`plot_com_panel` draws one model's map on one Axes: the plan length as a
heat map over the convex hull (one cell per grid point inside it, crosses where
no plan exists), the part's outline and hull, the critical loci where the
push-stability diagram's topology changes (exact lines for a polygon, cell
borders for a curved outline), the part's own centre of mass and the best one.
:func:`plot_com_map` puts one panel per model side by side with one colour bar
(``feederplan com-map -o map.png``). :func:`plot_com_region` draws the region of
centres of mass for which a plan holds (``feederplan com-map --plan``).

matplotlib is imported inside the functions; the results are
:mod:`feederplan.studies.com_map`'s. Drawn to scale in the part's units.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .style import COM_COLOR, PART_EDGE, _new_axes, _new_figure

if TYPE_CHECKING:  # pragma: no cover
    from ..studies.com_map import ComMap, ComRegion

__all__ = ["plot_com_panel", "plot_com_map", "plot_com_region", "BEST_COLOR", "LENGTH_CMAP", "REGION_COLOR"]

#: Marker colour of the best centre of mass.
BEST_COLOR = "#ffd400"
#: Colour map of plan lengths (one colour per length, short = dark).
LENGTH_CMAP = "viridis"
#: Face colour of a plan's CoM region.
REGION_COLOR = "#2ca25f"


def _edges(v: np.ndarray) -> np.ndarray:
    """Cell edges of evenly spaced cell centres."""
    h = 0.5 * (v[1] - v[0])
    return np.concatenate([v - h, [v[-1] + h]])


def _length_norm(cmap_lengths):
    """(cmap, norm, lengths): one colour per whole plan length present on the map."""
    import matplotlib as mpl
    from matplotlib.colors import BoundaryNorm

    lengths = sorted({int(v) for v in cmap_lengths if np.isfinite(v)}) or [1]
    lo, hi = lengths[0], lengths[-1]
    bounds = np.arange(lo - 0.5, hi + 1.0, 1.0)
    cmap = mpl.colormaps[LENGTH_CMAP].resampled(max(1, len(bounds) - 1))
    return cmap, BoundaryNorm(bounds, cmap.N), list(range(lo, hi + 1))


def _draw_part(ax, part):
    """The outline (material) and its holes as lines, the hull dashed; returns the artists."""
    hull = np.vstack([part.hull, part.hull[:1]])
    (h,) = ax.plot(hull[:, 0], hull[:, 1], ls="--", color="0.25", lw=1.0, zorder=4, gid="hull",
                   label="convex hull")
    ring = np.vstack([part.outline, part.outline[:1]])
    (o,) = ax.plot(ring[:, 0], ring[:, 1], color=PART_EDGE, lw=2.0, zorder=5, gid="outline", label="outline")
    for hole in part.holes:
        r = np.vstack([hole, hole[:1]])
        ax.plot(r[:, 0], r[:, 1], color=PART_EDGE, lw=1.5, zorder=5, gid="hole")
    return o, h


def _frame(ax, part):
    ax.set_aspect("equal")
    pad = 0.06 * part.size
    lo, hi = part.hull.min(axis=0) - pad, part.hull.max(axis=0) + pad
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel(f"x ({part.units})")
    ax.set_ylabel(f"y ({part.units})")


def plot_com_panel(cmap: "ComMap", model: str, ax=None, *, norm=None, colormap=None) -> dict:
    """Draw one model's CoM map on ``ax`` (a new figure when None).

    Parameters
    ----------
    cmap : ComMap
    model : str
        One of ``cmap.models``.
    ax : matplotlib Axes, optional
    norm, colormap : optional
        Shared colour scale of several panels (default: this panel's lengths).

    Returns
    -------
    dict
        The artists: ``"cells"`` (the QuadMesh of lengths; masked outside the
        hull and where no plan exists; gid ``"cells"``), ``"no_plan"`` (crosses
        at cells without a plan, gid ``"no-plan"``), ``"loci"`` (LineCollection
        of the friction-cone loci, gid ``"loci"``), ``"normal_loci"`` (the
        normal push's, gid ``"normal-loci"``), ``"borders"`` (a curved
        outline's topology borders, gid ``"topology"``), ``"current"`` and
        ``"best"`` (the markers, gids ``"current-com"`` and ``"best-com"``;
        ``"best"`` is None when no plan exists), ``"outline"``, ``"hull"``.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.friction import Friction
    >>> from feederplan.studies.com_map import com_map
    >>> m = com_map(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), Friction(0.3), models="push", grid=4)
    >>> art = plot_com_panel(m, "push")
    >>> int(art["cells"].get_array().count()), art["current"].get_xydata().tolist()
    (16, [[1.0, 0.5]])
    """
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Polygon as PolygonPatch

    if ax is None:
        ax = _new_axes((6.0, 4.6))
    part = cmap.part
    L = cmap.length(model)
    if norm is None or colormap is None:
        colormap, norm, _ = _length_norm(L.ravel())
    masked = np.ma.masked_invalid(L)
    cells = ax.pcolormesh(_edges(cmap.x), _edges(cmap.y), masked, cmap=colormap, norm=norm, shading="flat",
                          zorder=1, gid="cells")
    # a cell is a grid point inside the hull; its square is cut at the hull, where centres of mass end
    cells.set_clip_path(PolygonPatch(part.hull, closed=True, transform=ax.transData))
    none = cmap.no_plan(model)
    J, I = np.nonzero(none)
    (no_plan,) = ax.plot(cmap.x[I], cmap.y[J], ls="none", marker="x", ms=4, mew=1.0, color="0.15", zorder=2,
                         gid="no-plan", label="no plan")
    outline, hull = _draw_part(ax, part)
    cone = [[line.start, line.stop] for line in cmap.loci if line.kind == "cone"]
    normal = [[line.start, line.stop] for line in cmap.loci if line.kind == "normal"]
    loci = LineCollection(cone, colors="white", linewidths=1.1, zorder=3, gid="loci",
                          label="critical loci (cone lines)")
    normal_loci = LineCollection(normal, colors="0.85", linewidths=0.8, linestyles=":", zorder=3, gid="normal-loci",
                                 label="normal push's loci")
    ax.add_collection(loci)
    ax.add_collection(normal_loci)
    borders = None
    if part.curved:
        borders = LineCollection(cmap.topology_borders(), colors="white", linewidths=1.1, zorder=3, gid="topology",
                                 label="PSD topology changes")
        ax.add_collection(borders)
    c = part.com
    # the dot on top of the star: where the best centre of mass is the part's own, both show
    (current,) = ax.plot([c[0]], [c[1]], ls="none", marker="o", ms=7, color=COM_COLOR, mec="white", mew=1.2,
                         zorder=8, gid="current-com", label="centre of mass")
    b = cmap.best(model)
    best = None
    if b is not None:
        (best,) = ax.plot([b.com[0]], [b.com[1]], ls="none", marker="*", ms=16, color=BEST_COLOR, mec="black",
                          mew=0.8, zorder=7, gid="best-com", label="best centre of mass")
    here = cmap.current[model]
    now = "no plan" if here.length is None else f"{here.length} at c"
    ax.set_title(f"{model}: {now}" + ("" if b is None else f", {b.cell.length} at best"), fontsize=10)
    _frame(ax, part)
    return {"cells": cells, "no_plan": no_plan, "loci": loci, "normal_loci": normal_loci, "borders": borders,
            "current": current, "best": best, "outline": outline, "hull": hull}


def plot_com_map(cmap: "ComMap"):
    """One :func:`plot_com_panel` per model, side by side, one colour bar and one legend.

    Returns
    -------
    Figure
        ``fig.axes[:len(cmap.models)]`` are the panels (in ``cmap.models``
        order), then the colour bar's Axes (label ``"plan length"``).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.friction import Friction
    >>> from feederplan.studies.com_map import com_map
    >>> m = com_map(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), Friction(0.3), grid=3)
    >>> fig = plot_com_map(m)
    >>> [ax.get_title().split(":")[0] for ax in fig.axes[:2]], fig.axes[2].get_ylabel()
    (['push', 'conveyor'], 'plan length')
    """
    from matplotlib.lines import Line2D

    part = cmap.part
    k = len(cmap.models)
    span = part.hull.max(axis=0) - part.hull.min(axis=0)
    aspect = float(np.clip(span[0] / span[1], 0.5, 2.5))
    h = 3.6
    fig = _new_figure((k * h * aspect + 1.6, h + 1.4))
    axes = fig.subplots(1, k, squeeze=False)[0]
    all_lengths = np.concatenate([cmap.length(m).ravel() for m in cmap.models])
    colormap, norm, ticks = _length_norm(all_lengths)
    arts = [plot_com_panel(cmap, m, ax, norm=norm, colormap=colormap) for m, ax in zip(cmap.models, axes)]
    for ax in axes[1:]:
        ax.set_ylabel("")
    bar = fig.colorbar(arts[0]["cells"], ax=list(axes), ticks=ticks, shrink=0.9, pad=0.02)
    bar.set_label("plan length")
    lines = ([Line2D([], [], color="0.55", lw=1.1, label="PSD topology changes (cell borders)")] if part.curved else
             [Line2D([], [], color="0.55", lw=1.1, label="critical loci (mu's cone lines)"),
              Line2D([], [], color="0.55", lw=0.8, ls=":", label="normal push's loci")])
    handles = [arts[0]["outline"], arts[0]["hull"], *lines, arts[0]["current"]]
    if any(a["best"] is not None for a in arts):
        handles.append(next(a["best"] for a in arts if a["best"] is not None))
    if any(len(a["no_plan"].get_xdata()) for a in arts):
        handles.append(arts[0]["no_plan"])
    mu = cmap.friction
    mu_text = f"{mu.mu_lo:g}" if not mu.is_range else f"{mu.mu_lo:g} to {mu.mu_hi:g}"
    fig.suptitle(f"{part.name}: shortest plan against the centre of mass (mu = {mu_text}, "
                 f"{int(cmap.inside.sum())} cells)", fontsize=11)
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 4), fontsize=8, frameon=False)
    return fig


def plot_com_region(region: "ComRegion", ax=None, *, title: str | None = None) -> dict:
    """Draw a plan's CoM region on the part (a new figure when ``ax`` is None).

    Returns
    -------
    dict
        ``"region"`` (the polygon patch, gid ``"region"``, its vertices the
        region's; None when the plan fails at the centre of mass),
        ``"beyond"`` (dots where the plan fails just outside, gid ``"beyond"``),
        ``"current"`` (gid ``"current-com"``), ``"outline"``, ``"hull"``,
        ``"tolerance"`` (the circle of the largest centre-of-mass tolerance,
        gid ``"com-tolerance"``; None when it is 0).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.friction import Friction
    >>> from feederplan.planning.solver import solve
    >>> from feederplan.studies.com_map import com_region
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> art = plot_com_region(com_region(rect, solve(rect, Friction(0.0), n_starts=1000), rays=8))
    >>> len(art["region"].get_xy()) >= 8
    True
    """
    from matplotlib.patches import Circle
    from matplotlib.patches import Polygon as PolygonPatch

    part = region.part
    if ax is None:
        span = part.hull.max(axis=0) - part.hull.min(axis=0)
        aspect = float(np.clip(span[0] / span[1], 0.5, 2.5))
        ax = _new_axes((4.2 * aspect + 2.6, 4.8))
    outline, hull = _draw_part(ax, part)
    patch = None
    if region.contains_current:
        patch = PolygonPatch(region.polygon, closed=True, facecolor=REGION_COLOR, alpha=0.45, edgecolor=REGION_COLOR,
                             lw=1.2, zorder=2, gid="region", label="centres of mass the plan holds for")
        ax.add_patch(patch)
    out = region.beyond
    (beyond,) = ax.plot(out[:, 0], out[:, 1], ls="none", marker=".", ms=3, color="0.3", zorder=3, gid="beyond",
                        label="the plan fails (or the hull ends)")
    circle = None
    d = region.com_tolerance
    if d > 0:
        circle = Circle(tuple(part.com), d, fill=False, ls="--", ec=COM_COLOR, lw=1.0, zorder=6, gid="com-tolerance",
                        label=f"centre-of-mass tolerance {d:.3g} {part.units}")
        ax.add_patch(circle)
    c = part.com
    (current,) = ax.plot([c[0]], [c[1]], ls="none", marker="o", ms=8, color=COM_COLOR, mec="white", mew=1.2,
                         zorder=7, gid="current-com", label="centre of mass")
    _frame(ax, part)
    ax.set_title(title or f"{part.name}: the plan's centre-of-mass region (area {region.area:.3g} {part.units}²)",
                 fontsize=10)
    handles = [h for h in (outline, hull, patch, beyond, circle, current) if h is not None]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0)
    return {"region": patch, "beyond": beyond, "current": current, "outline": outline, "hull": hull,
            "tolerance": circle}

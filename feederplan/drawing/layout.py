"""A conveyor plan's belt and fences drawn to scale, with the part's trip.

:func:`plot_layout` draws the picture from the layout geometry of
:mod:`feederplan.planning.layout` (the same geometry
:mod:`feederplan.readwrite.layout_dxf` writes as a DXF drawing), in the
part's units. matplotlib is imported inside the function.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..errors import FeederplanError
from ..planning.layout import START_ORIENTATION, layout_geometry, rotation
from .style import (
    BELT_FACE,
    COM_COLOR,
    FENCE_COLOR,
    PART_EDGE,
    PART_FACE,
    PLAN_COLOR,
    _fmt_deg,
    _new_axes,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..planning.plan import Plan

__all__ = ["plot_layout"]

#: Room left above and below the belt in a layout (fraction of its width).
LAYOUT_MARGIN = 0.25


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
        A conveyor plan from :func:`feederplan.solve`.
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
    feederplan.drawing.plan.plot_plan : the plan's trace through its push functions.

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> ax = plot_layout(fp.solve(rect, fp.Friction(0.0), fp.FeederSpec("conveyor"), n_starts=500))
    >>> len([ln for ln in ax.lines if ln.get_gid() == "fence"])
    2
    >>> plot_layout(fp.solve(rect, fp.Friction(0.0), n_starts=500))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    feederplan.errors.FeederplanError: plot_layout: a fence layout ... got a 'push' plan
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle
    from matplotlib.patches import Polygon as PolygonPatch

    if not plan.feeder.uses_belt:
        raise FeederplanError("plot_layout: a fence layout is drawn for conveyor plans, "
                              f"got a {plan.model!r} plan")
    part = plan.part
    units = part.units
    size = part.size
    W = float(plan.belt_width)
    half = 0.5 * W
    fences, path, ghosts, (belt_lo, belt_hi) = layout_geometry(plan, start)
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
        if len(f["tail"]):          # the curved tail, to scale
            arc = np.vstack([f["end"], f["tail"]])
            ax.plot(arc[:, 0], arc[:, 1], color=FENCE_COLOR, lw=3.0, zorder=4,
                    solid_capstyle="round", gid="fence tail")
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
        R = rotation(omega)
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

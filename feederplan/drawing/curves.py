"""Curves over the orientation phi: the vote transition curve, the radius and diameter functions.

:func:`plot_vote_curve` draws psi(phi) against the friction-cone lines
psi = 90 deg +- theta; :func:`plot_radius` the radius function r(phi) with
its local minima (the stable orientations of a frictionless normal push);
:func:`plot_diameter` the diameter function d(phi) of parallel jaws with
the squeeze function's staircase. phi is in degrees on [0, 360] across;
matplotlib is imported inside the functions.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993.
.. [2] The seed paper: "Qualitative Transitions in Object Reorienting Behaviour, Part 1: The
   Effects of Varying Friction", figure 4.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..geometry.radius import radius_function
from .plan import _stair_line, _stair_pieces
from .style import (
    CONE_COLOR,
    CONVERGENT_COLOR,
    CURVE_STEP,
    DIVERGENT_COLOR,
    JUMP_TOL,
    PLAN_COLOR,
    _break_at_jumps,
    _degree_ticks,
    _new_axes,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

    from ..geometry.part import Part
    from ..mechanics.vote import VoteCurve

__all__ = ["plot_vote_curve", "plot_radius", "plot_diameter"]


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
# the diameter function (parallel-jaw grippers)


#: A minimum and a maximum of d this close (deg) are one tie.
TIE_DEG = 1e-6
#: The colour of a tie's marker.
TIE_COLOR = "#b8860b"


def _near_any(v: float, others) -> bool:
    """Whether the orientation ``v`` (deg) is within :data:`TIE_DEG` of one of ``others``, modulo 360."""
    others = np.asarray(others, dtype=float)
    return bool(len(others)) and bool(np.any(np.abs((others - v + 180.0) % 360.0 - 180.0) <= TIE_DEG))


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
        Label the minima with their orientations, up to this many of them.

    Returns
    -------
    Axes
        d is the line with gid ``"diameter"``, the minima the markers
        ``"minima"``, the maxima the markers ``"maxima"`` (their data hold
        every one; a tie, a minimum and a maximum at one orientation, shows
        neither marker but one of its own, ``"ties"``, named in the legend
        and labelled "tie"); the staircase
        (gid ``"squeeze"``) is on the twin axes with gid ``"squeeze-axes"``
        (in ``ax.figure.axes``).

    References
    ----------
    .. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
       Algorithmica 10, 1993.

    Examples
    --------
    >>> import feederplan as fp
    >>> ax = plot_diameter(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> d = [ln for ln in ax.lines if ln.get_gid() == "diameter"][0]
    >>> round(float(d.get_ydata().min()), 9), round(float(d.get_ydata().max()), 6)   # width 1 to diagonal
    (1.0, 2.236068)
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
    bx, by = np.degrees(dc.maxima), dc.at(dc.maxima)
    # a tie: a minimum and a maximum at one orientation (the vertex opposite a flush edge lies over
    # its end); one marker of its own there, explained, rather than two triangles on top of each other
    min_tie = np.array([_near_any(v, bx) for v in mx], dtype=bool)
    max_tie = np.array([_near_any(v, mx) for v in bx], dtype=bool)
    ax.plot(mx, my, ls="none", marker="v", ms=8, color=CONVERGENT_COLOR, mec="white", gid="minima",
            clip_on=False, zorder=4, label="local minima (stable squeezes)",
            markevery=[int(i) for i in np.nonzero(~min_tie)[0]])
    ax.plot(bx, by, ls="none", marker="^", ms=7, color=DIVERGENT_COLOR, mec="white", gid="maxima",
            clip_on=False, zorder=4, label="local maxima (breakpoints)",
            markevery=[int(i) for i in np.nonzero(~max_tie)[0]])
    if min_tie.any():
        ax.plot(mx[min_tie], my[min_tie], ls="none", marker="D", ms=7, color=TIE_COLOR, mec="white",
                gid="ties", clip_on=False, zorder=5,
                label="tie: a minimum and a maximum at once\n(the part may stall there or turn on)")
    for b in bx:
        ax.axvline(b, color=DIVERGENT_COLOR, ls=":", lw=1.0)
    if len(dc.minima) <= annotate:
        n = len(dc.minima)
        for xi, yi, tie in zip(mx[:n], my[:n], min_tie[:n]):
            ax.annotate(f"{xi:.1f}° tie" if tie else f"{xi:.1f}°", xy=(xi, yi), xytext=(0, 9 if tie else -16),
                        textcoords="offset points", ha="center", fontsize=8,
                        color=TIE_COLOR if tie else CONVERGENT_COLOR,
                        bbox=dict(fc="white", ec="none", pad=0.5, alpha=0.85) if tie else None)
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

"""Pictures of a friction sweep: plan length against mu, and the extended PSD with its intervals.

:func:`plot_lengths` draws a part's plan length against mu (a step plot per
model, the critical friction values as vertical lines, the recommended
intervals shaded); :func:`plot_epsd_interval` the extended PSD
(:func:`feederplan.drawing.psd.plot_epsd`) with the recommended friction
intervals as shaded slabs; :func:`plot_sweep` both for every part of a
sweep in one figure (``feederplan sweep --plot``). The HTML report
(:mod:`feederplan.drawing.htmlreport`) embeds them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .style import CRITICAL_COLOR, _new_figure

if TYPE_CHECKING:  # pragma: no cover
    from ..studies.results import PartSweep, SweepResult

__all__ = ["MODEL_COLORS", "EPSD_SAMPLES", "step_line", "plot_lengths", "plot_epsd_interval", "plot_sweep"]

#: One colour per action model (step plots and shaded intervals).
MODEL_COLORS = {"push": "#1f77b4", "conveyor": "#d62728", "squeeze": "#2ca02c", "push-grasp": "#9467bd"}
#: Colours of models without one of their own.
FALLBACK_COLORS = ("#8c564b", "#e377c2", "#7f7f7f")
#: Friction samples of the extended PSD in the report.
EPSD_SAMPLES = 61


def step_line(mu, y, crit=(), jumps=None):
    """The (x, y) of a step plot of grid samples whose jumps sit where the value changes.

    Sample k holds between the jumps on either side of it. A jump between
    neighbouring samples of different value is drawn at ``jumps[k]`` when it
    is given (where the mechanics put it:
    :func:`feederplan.planning.tradeoff.length_jumps`), else at the critical
    friction value between them (the one nearest the midpoint, ends
    included) when there is one, else at the midpoint. NaN samples leave gaps.

    Examples
    --------
    >>> x, y = step_line([0.4, 0.45, 0.5, 0.55], [2, 2, 2, 1], [0.5])
    >>> [round(float(v), 3) for v in x], y.tolist()
    ([0.4, 0.425, 0.425, 0.475, 0.475, 0.5, 0.5, 0.55], [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 1.0, 1.0])
    >>> x, _ = step_line([0.4, 0.6], [2, 1], jumps=[0.5321])
    >>> [round(float(v), 4) for v in x]
    [0.4, 0.5321, 0.5321, 0.6]
    """
    mu = np.asarray(mu, dtype=float)
    y = np.asarray(y, dtype=float)
    crit = np.asarray(crit, dtype=float)
    n = len(mu)
    if n == 0:
        return np.array([]), np.array([])
    edges = []
    for k in range(n - 1):
        a, b = mu[k], mu[k + 1]
        mid = 0.5 * (a + b)
        same = (y[k] == y[k + 1]) or (np.isnan(y[k]) and np.isnan(y[k + 1]))
        if not same and jumps is not None and k < len(jumps) and jumps[k] is not None:
            edges.append(float(jumps[k]))
            continue
        c = crit[(crit >= a) & (crit <= b)]
        edges.append(float(c[np.argmin(np.abs(c - mid))]) if (not same and len(c)) else mid)
    bounds = [float(mu[0])] + edges + [float(mu[-1])]
    xs = np.repeat(np.asarray(bounds), 2)[1:-1]
    return xs, np.repeat(y, 2)


def plot_lengths(ps: PartSweep, mu, models, ax=None, *, shade: bool = True, margins: bool = True):
    """Plan length (and margin) against mu for one part: a step plot per model, the trade-off rows.

    Parameters
    ----------
    ps : PartSweep
    mu : array_like
        The sweep's grid.
    models : sequence of str
    ax : matplotlib Axes, optional
    shade : bool
        Draw each model's trade-off rows (:mod:`feederplan.planning.tradeoff`)
        as bars at their length over their friction interval, the
        recommended one shaded across the plot.
    margins : bool
        The grid plans' margins on a second axis, dotted: the smaller of
        the orientation margin and the push-direction margin (degrees).

    Returns
    -------
    Axes
        Per model: the grid samples as markers (gid ``"length <model>"``, NaN
        where no plan), crosses at the bottom for grid values without a plan
        (``"no plan <model>"``), the step line through them with its jumps
        where the length changes (:func:`step_line`, gid ``"steps <model>"``),
        a bar per trade-off row (``"tradeoff <model>"``) and the span
        ``"recommended <model>"``; vertical lines ``"critical"`` at every
        critical mu inside the grid; the margins (``"margin <model>"``) on
        the twin axis ``ax.margin_axis``.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.studies import sweep
    >>> res = sweep([make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="r")], "0:1:0.25",
    ...             models="push", n_starts=1000)
    >>> ax = plot_lengths(res.parts[0], res.mu, res.models)
    >>> [ln.get_ydata().tolist() for ln in ax.lines if ln.get_gid() == "length push"]
    [[2.0, 2.0, 2.0, 1.0, 1.0]]
    >>> [ln.get_xdata()[0] for ln in ax.lines if ln.get_gid() == "critical"]
    [np.float64(0.5)]
    >>> steps = next(ln for ln in ax.lines if ln.get_gid() == "steps push")
    >>> x, y = steps.get_xdata(), steps.get_ydata()
    >>> [float(x[k]) for k in range(1, len(y)) if y[k] != y[k - 1]]     # the step sits at the critical value
    [0.5]
    """
    if ax is None:
        ax = _new_figure((6.8, 3.9)).add_subplot()
    mu = np.asarray(mu, dtype=float)
    crit = np.asarray(ps.critical_mu, dtype=float)
    top = 1
    twin = None
    for j, m in enumerate(models):
        color = MODEL_COLORS.get(m, FALLBACK_COLORS[j % len(FALLBACK_COLORS)])
        y = np.array([np.nan if v is None else float(v) for v in ps.lengths(m)])
        if np.any(np.isfinite(y)):
            top = max(top, int(np.nanmax(y)))
        rec = ps.recommendations.get(m)
        xs, ys = step_line(mu, y, crit, None if rec is None or not rec.jumps else rec.jumps)
        ax.plot(xs, ys, color=color, lw=2.6 if j == 0 else 1.5, ls="-" if j == 0 else "--",
                gid=f"steps {m}", label=f"{m}: shortest plan")
        ax.plot(mu, y, ls="none", marker="o", ms=2.5, color=color, gid=f"length {m}")
        missing = mu[~np.isfinite(y)]
        if len(missing):
            ax.plot(missing, np.full(len(missing), 0.15 + 0.12 * j), ls="none", marker="x", ms=4, color=color,
                    gid=f"no plan {m}", label=f"{m}: no plan at this $\\mu$")
        if margins:
            marg = np.array([np.nan if r.results.get(m) is None or r.results[m].length is None
                             else min(r.results[m].margin, r.results[m].direction_margin) for r in ps.rows])
            marg = np.where(np.isfinite(marg), np.degrees(marg), np.nan)
            if np.any(np.isfinite(marg)):
                if twin is None:
                    twin = ax.twinx()
                    twin.set_ylabel("margin (deg, dotted)\nsmaller of orientation, push direction", fontsize=8)
                twin.plot(mu, marg, ls=":", lw=1.0, marker=".", ms=2, color=color, gid=f"margin {m}")
        if shade and rec is not None and rec.tradeoff is not None:
            for k, row in enumerate(rec.tradeoff.rows):
                picked = k == rec.tradeoff.pick
                ax.plot([row.mu_lo, row.mu_hi], [row.length + 0.22 + 0.1 * j] * 2, color=color,
                        lw=5 if picked else 2.5, alpha=0.55, solid_capstyle="butt", gid=f"tradeoff {m}",
                        label=f"{m}: one plan of n steps over this interval (trade-off)" if k == 0 else None)
        if shade and rec is not None and rec.interval is not None:
            lo, hi = rec.interval
            ax.axvspan(lo, hi, color=color, alpha=0.10, lw=0, gid=f"recommended {m}",
                       label=f"recommended ({m}): {rec.length} steps, $\\mu$ in [{lo:.4g}, {hi:.4g}]")
    lo, hi = (float(mu.min()), float(mu.max()))
    first = True
    for c in crit:
        if lo <= c <= hi:
            ax.axvline(c, color=CRITICAL_COLOR, ls=":", lw=1.2, gid="critical",
                       label="critical $\\mu$" if first else None)
            first = False
    span = max(hi - lo, 1e-3)
    ax.set_xlim(lo - 0.01 * span, hi + 0.01 * span)
    ax.set_ylim(0, top + 0.8)
    ax.set_yticks(range(top + 1))
    ax.set_xlabel("fence friction $\\mu$")
    ax.set_ylabel("shortest plan (steps)")
    ax.set_title(f"{ps.label}: plan length against friction")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize=7, frameon=False)
    ax.grid(True, axis="y", alpha=0.3)
    ax.margin_axis = twin
    return ax


def _slab(ax, lo, hi, color, gid):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    x0, x1, y0, y1 = 0.0, 360.0, 0.0, 180.0
    faces = [[(x0, y0, lo), (x1, y0, lo), (x1, y1, lo), (x0, y1, lo)],
             [(x0, y0, hi), (x1, y0, hi), (x1, y1, hi), (x0, y1, hi)]]
    if hi > lo:
        faces += [[(x0, y0, lo), (x1, y0, lo), (x1, y0, hi), (x0, y0, hi)],
                  [(x1, y0, lo), (x1, y1, lo), (x1, y1, hi), (x1, y0, hi)]]
    poly = Poly3DCollection(faces, facecolor=color, alpha=0.10, edgecolor=color, linewidths=0.6)
    poly.set_gid(gid)
    ax.add_collection3d(poly)
    return poly


def plot_epsd_interval(ps: PartSweep, mu_max: float, models, ax=None, *, n_mu: int = EPSD_SAMPLES):
    """The part's extended PSD for mu in [0, mu_max] with the recommended intervals shaded.

    Returns
    -------
    Axes3D
        :func:`feederplan.drawing.psd.plot_epsd`'s artists, and one
        ``Poly3DCollection`` per model with gid ``"recommended <model>"``: the
        slab between the interval's friction levels.
    """
    from ..mechanics.critical import extended_psd
    from ..mechanics.vote import vote_curve
    from .psd import plot_epsd

    vote = vote_curve(ps.part)
    e = extended_psd(vote, max(float(mu_max), 1e-3), n_mu=n_mu)
    if ax is None:
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the projection)
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=(8.0, 6.4))
        fig.subplots_adjust(left=0.12, right=0.97, bottom=0.02, top=0.95)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(projection="3d")
    plot_epsd(e, ax=ax)
    from matplotlib.patches import Patch
    handles, labels = ax.get_legend_handles_labels()
    for m in models:
        rec = ps.recommendations.get(m)
        if rec is None or rec.interval is None:
            continue
        lo, hi = rec.interval
        _slab(ax, lo, hi, MODEL_COLORS.get(m, "k"), f"recommended {m}")
        handles.append(Patch(facecolor=MODEL_COLORS.get(m, "k"), alpha=0.25))
        labels.append(f"recommended ({m}): $\\mu$ in [{lo:.4g}, {hi:.4g}]")
    # below the axes: inside, the legend hides the diagram
    ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2, fontsize=7, frameon=False)
    ax.set_title(f"{ps.label}: extended PSD")
    return ax


def plot_sweep(res: SweepResult, fig=None):
    """Every part of a sweep: plan length against mu (left) and the extended PSD (right).

    Returns
    -------
    Figure
        Two Axes per part, in the sweep's order.
    """
    n = len(res.parts)
    if fig is None:
        import mpl_toolkits.mplot3d  # noqa: F401  (registers the projection)
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        fig = Figure(figsize=(14.0, 4.6 * n))
        FigureCanvasAgg(fig)
    grid = fig.add_gridspec(n, 2, width_ratios=(1.0, 1.05), hspace=0.55, wspace=0.12,
                            left=0.05, right=0.98, bottom=0.5 / (4.6 * n), top=1 - 0.4 / (4.6 * n))
    mu_max = float(np.max(res.mu)) if len(res.mu) else 1.0
    for k, ps in enumerate(res.parts):
        plot_lengths(ps, res.mu, res.models, ax=fig.add_subplot(grid[k, 0]))
        plot_epsd_interval(ps, mu_max, res.models, ax=fig.add_subplot(grid[k, 1], projection="3d"))
    return fig

"""The trace of a plan: one panel per step, the part at the end.

:func:`plot_plan` draws each step's push (or squeeze, push-grasp) function
as a staircase, phi before -> phi after, both in degrees on [0, 360], with
the orientations possible before and after the step, and a last panel with
the part resting on the fence (or between the jaws). The staircase helpers
(:func:`_stair_pieces`, :func:`_stair_line`) also draw the squeeze function
in :func:`feederplan.drawing.curves.plot_diameter`. matplotlib is imported
inside the functions.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993.
.. [2] The seed paper: "Qualitative Transitions in Object Reorienting Behaviour, Part 1: The
   Effects of Varying Friction".
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..mechanics.funnels import push_function
from ..mechanics.vote import vote_curve, wrap
from ..planning.layout import rotation
from ..planning.registry import CONVEYOR, PUSH, PUSH_GRASP, SQUEEZE
from ..tolerances import STAIR_TOL
from .style import (
    COM_COLOR,
    CONVERGENT_COLOR,
    DIVERGENT_COLOR,
    FENCE_COLOR,
    PART_EDGE,
    PART_FACE,
    PLAN_COLOR,
    TAU_HI_COLOR,
    _fmt_deg,
    _new_figure,
    _with_seam,
)

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..planning.plan import Plan

__all__ = ["plot_plan"]

#: Size (inches) of one panel of :func:`plot_plan`.
PANEL_SIZE = (3.3, 3.55)
#: Room (degrees) left around [0, 360] in the plan trace's panels, so the
#: levels 0 and 360 stay visible; the orientations before and after a step
#: are marked on the frame, at -AXIS_PAD.
AXIS_PAD = 14.0
#: Length (degrees) of the arrow heads' shafts in the plan trace.
ARROW_LEN = 14.0


def _step_shifts(plan):
    """alpha_k (radians) of every step: the part's rotation relative to fence
    k before step k (0 for the first step, which takes any orientation)."""
    model = plan.feeder
    return [0.0] + [float(model.shift(plan.steps[k - 1], plan.steps[k])) for k in range(1, plan.length)]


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


def _tau_line(step):
    lo, hi = step.tau_range
    return (f"τ = {_fmt_deg(lo)}" if np.isclose(lo, hi, atol=STAIR_TOL)
            else f"τ = {np.degrees(lo):.1f}…{_fmt_deg(hi)}")


def _margin_text(step):
    return f"margin {_fmt_deg(step.margin)}" if np.isfinite(step.margin) else "any start orientation"


class _PushPanels:
    """Panels of a plan whose steps are pushes (a free push, a conveyor fence): the push
    functions at both ends of the step's tau range."""

    function_label = "push function"
    ranged_labels = ("push function at $\\tau_{lo}$", "push function at $\\tau_{hi}$")
    final_line = "on the last fence"

    def __init__(self, head):
        self.head = head          # (plan, k, step, alpha) -> the title's first line

    def functions(self, plan, vote, step):
        lo, hi = step.tau_range
        taus = [lo] if np.isclose(lo, hi, atol=STAIR_TOL) else [lo, hi]
        return [push_function(vote, float(tau)) for tau in taus]

    def ranged(self, step):
        return not np.isclose(*step.tau_range, atol=STAIR_TOL)

    def title(self, plan, k, step, alpha):
        return f"{self.head(plan, k, step, alpha)}\n{_tau_line(step)}, {_margin_text(step)}"

    def final_title(self, plan):
        return f"\n{self.final_line}"


class _ConveyorPanels(_PushPanels):
    def final_title(self, plan):
        return f"\nworld orientation ω = {_fmt_deg(plan.final_world)}"


class _JawPanels:
    """Panels of a parallel-jaw plan: the squeeze or push-grasp function of each step."""

    def __init__(self, function_label):
        self.function_label = function_label
        self.ranged_labels = (function_label, function_label)

    def functions(self, plan, vote, step):
        return [plan.feeder.step_function(plan.part, vote, step, plan.friction.mu_lo)]

    def ranged(self, step):
        return False

    def title(self, plan, k, step, alpha):
        head = f"{step.action} {k}" + (f": α = {_fmt_deg(alpha)}" if k > 1 else "")
        if step.action == "squeeze":
            return f"{head}\nfrictionless jaws, {_margin_text(step)}"
        return f"{head}, δ = {_fmt_deg(step.delta)}\n{_tau_line(step)}, {_margin_text(step)}"

    def final_title(self, plan):
        return "\nbetween the jaws"


def _push_head(plan, k, step, alpha):
    return f"push {k}: " + (f"α = {_fmt_deg(alpha)}, " if k > 1 else "") + f"δ = {_fmt_deg(step.delta)}"


def _fence_head(plan, k, step, alpha):
    return f"fence {k}: {step.side}, β = {_fmt_deg(step.beta)}" + (
        f" (α = {_fmt_deg(alpha, signed=True)})" if k > 1 else "")


#: How each feeder model's plan is drawn, keyed by the model.
PANELS = {PUSH: _PushPanels(_push_head), CONVEYOR: _ConveyorPanels(_fence_head),
          SQUEEZE: _JawPanels("squeeze function"), PUSH_GRASP: _JawPanels("squeeze or push-grasp function")}


def _draw_step_panel(ax, plan, vote, k, step, alpha, before):
    """One panel of :func:`plot_plan`; ``before`` (radians) is None for step 1."""
    from matplotlib.patches import Rectangle

    ax.plot([0, 360], [0, 360], color="0.75", ls="--", lw=0.8, zorder=1, gid="identity")
    outs = []
    panels = PANELS[plan.feeder]
    fns = panels.functions(plan, vote, step)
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
    ax.set_title(panels.title(plan, k, step, alpha), fontsize=8.5)
    ax.set_gid(f"step {k}")


def _part_on_fence(part, phi):
    """Outline and holes rotated by ``phi`` and shifted to rest on y = 0, and
    the shift (dx = 0, dy)."""
    R = rotation(phi)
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
    jaws = isinstance(PANELS[plan.feeder], _JawPanels)
    for y0, gid in (((0.0, "jaw"), (float(hi[1]), "jaw")) if jaws else ((0.0, "fence"),)):
        below = y0 == 0.0
        ax.add_patch(Rectangle((lo[0] - pad, y0 - 0.12 * size if below else y0), hi[0] - lo[0] + 2 * pad,
                               0.12 * size, facecolor="0.85", edgecolor="none", hatch="////", zorder=1,
                               gid=f"{gid} base"))
        ax.plot([lo[0] - pad, hi[0] + pad], [y0, y0], color=FENCE_COLOR, lw=2.5, zorder=2,
                gid=gid, solid_capstyle="butt")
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
    ax.set_ylim(-0.12 * size, hi[1] + (0.12 * size if jaws else pad))
    ax.tick_params(labelsize=8)
    ax.set_xlabel(f"x ({part.units})", fontsize=8, labelpad=1)
    ax.set_ylabel(f"y ({part.units})", fontsize=8, labelpad=1)
    title = f"final: $\\phi$ = {_fmt_deg(plan.final)}"
    period = getattr(plan, "period", part.period)
    if period < 2 * np.pi - 1e-9:
        title += f" (mod {np.degrees(period):g}°)"
    title += PANELS[plan.feeder].final_title(plan)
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
        From :func:`feederplan.solve`.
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
    feederplan.drawing.layout.plot_layout : the conveyor fences of a plan, drawn to scale.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan import solve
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

    panels = PANELS[plan.feeder]
    ranged = any(panels.ranged(st) for st in plan.steps)
    handles = [Line2D([], [], color="black", lw=1.8, label=panels.ranged_labels[0]
                      if ranged else panels.function_label)]
    if ranged:
        handles.append(Line2D([], [], color=TAU_HI_COLOR, lw=1.4, label=panels.ranged_labels[1]))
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
    title = f"Plan for {part.name}: {n} {plan.feeder.noun(n)}"
    if plan.feeder.uses_friction:
        title += f", $\\mu$ = {plan.friction}"
    if np.isfinite(plan.margin):
        title += f", margin {_fmt_deg(plan.margin)}"
    ver = plan.verification
    title += f"\nverified on {ver.successes:,} of {ver.trials:,} simulated starts"
    if part.symmetry > 1:
        title += f"; orientations modulo {360 / part.symmetry:g}° ({part.symmetry}-fold symmetric)"
    fig.suptitle(title, fontsize=10)
    return fig

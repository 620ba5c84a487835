"""Pictures and self-contained HTML reports of a friction sweep.

:func:`plot_lengths` draws a part's plan length against mu (a step plot per
model, the critical friction values as vertical lines, the recommended
intervals shaded); :func:`plot_epsd_interval` the extended PSD
(:func:`feederplan.drawing.psd.plot_epsd`) with the recommended friction
intervals as shaded slabs; :func:`plot_sweep` both for every part of a
sweep in one figure (``feederplan sweep --plot``).

:func:`render_report` builds one HTML page per part (the part, its PSD at
the recommended friction, the extended PSD, the sweep plot, the
recommended plans with :func:`feederplan.readwrite.report.plan_table` and, for
conveyors, the fence layout, and every grid row) and an ``index.html`` for
the catalogue. Pages are self-contained: every picture is a PNG embedded as
a base64 ``data:`` URI, so a page can be mailed or moved alone.
:func:`write_pages` writes them atomically: into a staging directory
first, then moved into place, so an error leaves nothing half-written.

Like the rest of :mod:`feederplan.drawing`, matplotlib is imported lazily and figures
are :class:`matplotlib.figure.Figure` objects with an Agg canvas (no pyplot,
no GUI backend).
"""

from __future__ import annotations

import base64
import html
import math
import os
import re
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .save import figure_bytes

if TYPE_CHECKING:  # pragma: no cover
    from ..studies.results import PartSweep, SweepResult

__all__ = [
    "HTML_DPI",
    "MODEL_COLORS",
    "figure_bytes",
    "plot_epsd_interval",
    "plot_lengths",
    "plot_sweep",
    "render_index",
    "render_part_page",
    "render_report",
    "step_line",
    "write_html_report",
    "write_pages",
]

#: One colour per action model (step plots and shaded intervals).
MODEL_COLORS = {"push": "#1f77b4", "conveyor": "#d62728"}
CRITICAL_COLOR = "#d95f02"
#: Raster resolution of the pictures embedded in HTML pages.
HTML_DPI = 100
#: PSD pixel size in the report (radians).
PSD_RESOLUTION = math.radians(1.0)
#: Friction samples of the extended PSD in the report.
EPSD_SAMPLES = 61


def _new_figure(figsize):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


# --------------------------------------------------------------------------
# pictures


def step_line(mu, y, crit=()):
    """The (x, y) of a step plot of grid samples whose jumps sit at the critical values.

    Sample k holds between the jumps on either side of it; a jump between
    neighbouring samples of different value is drawn at the critical friction
    value between them (the one nearest the midpoint, ends included) when
    there is one, else at the midpoint. NaN samples leave gaps.

    Examples
    --------
    >>> x, y = step_line([0.4, 0.45, 0.5, 0.55], [2, 2, 2, 1], [0.5])
    >>> [round(float(v), 3) for v in x], y.tolist()
    ([0.4, 0.425, 0.425, 0.475, 0.475, 0.5, 0.5, 0.55], [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 1.0, 1.0])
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
        c = crit[(crit >= a) & (crit <= b)]
        edges.append(float(c[np.argmin(np.abs(c - mid))]) if (not same and len(c)) else mid)
    bounds = [float(mu[0])] + edges + [float(mu[-1])]
    xs = np.repeat(np.asarray(bounds), 2)[1:-1]
    return xs, np.repeat(y, 2)


def plot_lengths(ps: PartSweep, mu, models, ax=None, *, shade: bool = True):
    """Plan length against mu for one part: a step plot per model.

    Parameters
    ----------
    ps : PartSweep
    mu : array_like
        The sweep's grid.
    models : sequence of str
    ax : matplotlib Axes, optional
    shade : bool
        Shade each model's recommended interval.

    Returns
    -------
    Axes
        Per model: the grid samples as markers (gid ``"length <model>"``, NaN
        where no plan), the step line through them with its jumps at the
        critical values (:func:`step_line`, gid ``"steps <model>"``) and the
        span ``"recommended <model>"``; vertical lines ``"critical"`` at every
        critical mu inside the grid.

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
    """
    if ax is None:
        ax = _new_figure((6.8, 3.6)).add_subplot()
    mu = np.asarray(mu, dtype=float)
    crit = np.asarray(ps.critical_mu, dtype=float)
    top = 1
    for m in models:
        color = MODEL_COLORS.get(m, "k")
        y = np.array([np.nan if v is None else float(v) for v in ps.lengths(m)])
        if np.any(np.isfinite(y)):
            top = max(top, int(np.nanmax(y)))
        xs, ys = step_line(mu, y, crit)
        ax.plot(xs, ys, color=color, lw=2.6 if m == "push" else 1.5, ls="-" if m == "push" else "--",
                gid=f"steps {m}", label=m)
        ax.plot(mu, y, ls="none", marker="o", ms=2.5, color=color, gid=f"length {m}")
        rec = ps.recommendations.get(m)
        if shade and rec is not None and rec.interval is not None:
            lo, hi = rec.interval
            pad = 0.004 * max(float(mu[-1] - mu[0]), 1e-3) if lo == hi else 0.0
            ax.axvspan(lo - pad, hi + pad, color=color, alpha=0.12, lw=0, gid=f"recommended {m}",
                       label=f"recommended ({m}): one plan for $\\mu$ in [{lo:g}, {hi:g}]")
    lo, hi = (float(mu.min()), float(mu.max()))
    first = True
    for c in crit:
        if lo <= c <= hi:
            ax.axvline(c, color=CRITICAL_COLOR, ls=":", lw=1.2, gid="critical",
                       label="critical $\\mu$" if first else None)
            first = False
    span = max(hi - lo, 1e-3)
    ax.set_xlim(lo - 0.01 * span, hi + 0.01 * span)
    ax.set_ylim(0, top + 0.6)
    ax.set_yticks(range(top + 1))
    ax.set_xlabel("fence friction $\\mu$")
    ax.set_ylabel("shortest plan (steps)")
    ax.set_title(f"{ps.label}: plan length against friction")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize=7, frameon=False)
    ax.grid(True, axis="y", alpha=0.3)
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
        labels.append(f"recommended ({m}): $\\mu$ in [{lo:g}, {hi:g}]")
    ax.legend(handles, labels, loc="upper left", fontsize=7, framealpha=0.9)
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


# --------------------------------------------------------------------------
# HTML


CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 72em; color: #222; padding: 0 1em; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th { background: #f2f2f2; } td.l, th.l { text-align: left; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
img { max-width: 100%; height: auto; } figure { margin: 1em 0; }
figcaption { font-size: 0.85em; color: #555; }
.ok { color: #1a7f37; } .bad { color: #cf222e; font-weight: bold; }
"""


def _img(fig, alt: str, dpi: int = HTML_DPI) -> str:
    data = base64.b64encode(figure_bytes(fig, "png", dpi)).decode("ascii")
    return f'<img src="data:image/png;base64,{data}" alt="{html.escape(alt)}">'


def _figure(fig, alt: str, caption: str, dpi: int = HTML_DPI) -> str:
    return f"<figure>{_img(fig, alt, dpi)}<figcaption>{html.escape(caption)}</figcaption></figure>"


def _page(title: str, body: str) -> str:
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{CSS}</style>\n</head>\n<body>\n{body}\n"
            "</body>\n</html>\n")


def _fmt(x, nd=4):
    if x is None:
        return "–"
    if isinstance(x, float) and math.isinf(x):
        return "∞"
    return f"{x:.{nd}g}"


def _rec_summary(rec) -> str:
    if rec is None:
        return "–"
    if rec.plan is None:
        return html.escape(f"no plan ({rec.reason})")
    lo, hi = rec.interval
    ok = sum(1 for _, v in rec.reverification if v.ok)
    n = len(rec.reverification)
    cls = "ok" if ok == n else "bad"
    return (f"{rec.length} step{'s' if rec.length != 1 else ''} for μ in [{lo:g}, {hi:g}] "
            f"<span class=\"{cls}\">(re-verified {ok}/{n})</span>")


def _psd_mu(rec, mu) -> float:
    """The grid mu nearest the middle of the recommended interval."""
    lo, hi = rec.interval
    mid = 0.5 * (lo + hi)
    inside = mu[(mu >= lo) & (mu <= hi)]
    return float(inside[np.argmin(np.abs(inside - mid))]) if len(inside) else float(mid)


def render_part_page(res: SweepResult, ps: PartSweep, *, index_name: str | None = "index.html") -> str:
    """One part's HTML page (self-contained: images are data URIs)."""
    from .. import drawing
    from ..mechanics.psd import push_stability_diagram
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import plan_table
    from ..readwrite.sweep_report import recommendation_text

    vote = vote_curve(ps.part)
    mu = np.asarray(res.mu, dtype=float)
    esc = html.escape
    out = []
    if index_name:
        out.append(f'<p><a href="{esc(index_name)}">← catalogue</a></p>')
    out.append(f"<h1>{esc(ps.label)}: friction sweep</h1>")
    crit = ", ".join(f"{c:.6g}" for c in ps.critical_mu) or "none"
    out.append("<table>"
               f"<tr><th class=l>part file</th><td class=l>{esc(ps.path or '–')}</td></tr>"
               f"<tr><th class=l>units</th><td class=l>{esc(ps.part.units)}</td></tr>"
               f"<tr><th class=l>symmetry</th><td class=l>{ps.part.symmetry}-fold</td></tr>"
               f"<tr><th class=l>critical μ</th><td class=l>{esc(crit)}</td></tr>"
               f"<tr><th class=l>friction grid</th><td class=l>{len(mu)} values from {mu[0]:g} to "
               f"{mu[-1]:g}{(' (' + esc(res.grid_text) + ')') if res.grid_text else ''}</td></tr>"
               f"<tr><th class=l>verification</th><td class=l>{res.n_starts} initial orientations "
               "per friction value</td></tr></table>")
    out.append("<h2>Part</h2>")
    out.append(_figure(drawing.plot_part(ps.part), f"{ps.label} outline",
                       "Outline, convex hull (dashed) and centre of mass; numbers label the hull edges."))
    out.append("<h2>Recommendation</h2>")
    out.append("<p>The widest friction interval over which one plan (the same push sequence or "
               "fence design) works for every μ in it, among the shortest plans; then the largest "
               "margin. The plan is solved for the whole range and re-verified at every grid μ "
               "inside it.</p><ul>")
    for m in res.models:
        rec = ps.recommendations.get(m)
        if rec is not None:
            out.append(f"<li>{esc(recommendation_text(rec))}</li>")
    out.append("</ul>")
    out.append("<h2>Plan length against friction</h2>")
    out.append(_figure(plot_lengths(ps, mu, res.models), "plan length against mu",
                       "Shortest plan per grid μ (a gap: no plan); dotted: critical μ; shaded: the "
                       "recommended intervals."))
    done = set()
    for m in res.models:
        rec = ps.recommendations.get(m)
        if rec is None or rec.interval is None:
            continue
        at = _psd_mu(rec, mu)
        if at in done:
            continue
        done.add(at)
        psd = push_stability_diagram(vote, at, resolution=PSD_RESOLUTION)
        ax = drawing.plot_psd(psd, vote, delta_step=math.radians(1.0))
        out.append(f"<h2>PSD at μ = {at:g}</h2>")
        out.append(_figure(ax, f"PSD at mu = {at:g}",
                           f"Push-stability diagram at μ = {at:g}, in the recommended interval "
                           f"[{rec.interval[0]:g}, {rec.interval[1]:g}] ({m})."))
    out.append("<h2>Extended PSD</h2>")
    out.append(_figure(plot_epsd_interval(ps, float(mu.max()), res.models), "extended PSD",
                       "The vote transition curve against the friction-cone planes over μ; the "
                       "slabs are the recommended intervals."))
    for m in res.models:
        rec = ps.recommendations.get(m)
        if rec is None:
            continue
        out.append(f"<h2>Recommended {m} plan</h2>")
        if rec.plan is None:
            out.append(f"<p>No plan: {esc(rec.reason or '')}</p>")
            continue
        out.append(f"<pre>{esc(plan_table(rec.plan))}</pre>")
        rows = "".join(
            f"<tr><td>{m_:g}</td><td>{v.successes}/{v.trials}</td>"
            f"<td class=\"{'ok' if v.ok else 'bad'}\">{'ok' if v.ok else 'FAILED'}</td></tr>"
            for m_, v in rec.reverification)
        out.append("<details><summary>re-verification at every grid μ of the interval "
                   f"({len(rec.reverification)} values)</summary><table><tr><th>μ</th><th>successes</th>"
                   f"<th>result</th></tr>{rows}</table></details>")
        if rec.plan.model == "conveyor":
            out.append(_figure(drawing.plot_layout(rec.plan), f"{m} fence layout",
                               "The conveyor's fences to scale."))
    out.append("<h2>Every grid value</h2>")
    head = "<tr><th>μ</th>" + "".join(f"<th>{m}</th><th>margin (°)</th>" for m in res.models) + \
        "<th>stable n/r/l</th><th>rolls</th><th class=l>critical interval</th></tr>"
    body = []
    for r in ps.rows:
        d = r.to_dict()
        cells = f"<td>{r.mu:g}</td>"
        for m in res.models:
            L = d[f"{m}_length"]
            reason = d[f"{m}_reason"]
            cells += (f"<td>{L}</td>" if L is not None else
                      f"<td title=\"{esc(reason or '')}\">none</td>")
            md = d[f"{m}_margin_deg"]
            cells += f"<td>{'–' if md is None else f'{md:.2f}'}</td>"
        lo, hi = r.critical_interval
        civ = f"= {lo:.6g} (critical)" if r.at_critical else f"({_fmt(lo, 6)}, {_fmt(hi, 6)})"
        cells += (f"<td>{r.stable_normal}/{r.stable_right_line}/{r.stable_left_line}</td>"
                  f"<td>{'yes' if r.rolls else 'no'}</td><td class=l>{esc(civ)}</td>")
        body.append(f"<tr>{cells}</tr>")
    out.append(f"<details><summary>{len(ps.rows)} rows</summary><table>{head}{''.join(body)}</table>"
               "</details>")
    out.append("<p><small>stable n/r/l: stable orientations of the normal push (τ = 90°) and of the "
               "pushes on the right (90° − θ) and left (90° + θ) friction-cone lines; rolls: a cone-line "
               "push has no stable orientation.</small></p>")
    return _page(f"{ps.label}: friction sweep", "\n".join(out))


def render_index(res: SweepResult, pages: dict) -> str:
    """The catalogue's index page: one row per part, linking its page."""
    from .. import drawing

    esc = html.escape
    rows = []
    for ps in res.parts:
        ax = drawing.plot_part(ps.part, ax=_new_figure((2.6, 2.0)).add_subplot())
        if ax.get_legend() is not None:
            ax.get_legend().remove()
        ax.set_title("")
        thumb = _img(ax, f"{ps.label} outline", dpi=60)
        crit = ", ".join(f"{c:.4g}" for c in ps.critical_mu) or "none"
        cells = "".join(f"<td class=l>{_rec_summary(ps.recommendations.get(m))}</td>" for m in res.models)
        rows.append(f"<tr><td>{thumb}</td><td class=l><a href=\"{esc(pages[ps.label])}\">{esc(ps.label)}</a>"
                    f"<br><small>{esc(ps.path or '')}</small></td><td class=l>{esc(crit)}</td>{cells}</tr>")
    head = ("<tr><th>part</th><th class=l>name</th><th class=l>critical μ</th>"
            + "".join(f"<th class=l>recommended {m}</th>" for m in res.models) + "</tr>")
    mu = np.asarray(res.mu)
    body = (f"<h1>Friction sweep: {len(res.parts)} part{'s' if len(res.parts) != 1 else ''}</h1>"
            f"<p>{len(mu)} friction values from {mu[0]:g} to {mu[-1]:g}; models: "
            f"{esc(', '.join(res.models))}; {res.n_starts} initial orientations verified per "
            f"friction value.</p><table>{head}{''.join(rows)}</table>")
    return _page("Friction sweep", body)


def _slug(label: str) -> str:
    s = re.sub(r"[^A-Za-z0-9._-]+", "-", label).strip("-.").lower()
    return s or "part"


def render_report(res: SweepResult) -> dict:
    """All pages of the report: {file name: HTML text}, ``index.html`` last."""
    names, used = {}, {"index"}
    for ps in res.parts:
        base = _slug(ps.label)
        name, k = base, 2
        while name in used:
            name, k = f"{base}-{k}", k + 1
        used.add(name)
        names[ps.label] = f"{name}.html"
    pages = {names[ps.label]: render_part_page(res, ps) for ps in res.parts}
    pages["index.html"] = render_index(res, names)
    return pages


def write_pages(pages: dict, outdir) -> list:
    """Write the report's files into ``outdir`` completely or not at all.

    The files are written into a staging directory beside ``outdir``; a new
    ``outdir`` is that directory renamed, an existing one receives the files
    by renames (``index.html`` last). On any error the staging directory is
    removed and ``outdir`` is as it was (but for files already moved).

    Returns
    -------
    list of Path
        The files written.
    """
    from ..errors import ConfigError

    out = Path(outdir).resolve()
    try:
        staging = Path(tempfile.mkdtemp(prefix=".feederplan-report-", dir=out.parent))
    except OSError as err:
        raise ConfigError(f"-o {outdir}: cannot write the report ({err.strerror})") from None
    umask = os.umask(0)
    os.umask(umask)
    try:
        for name, data in pages.items():
            with open(staging / name, "wb") as fh:
                fh.write(data.encode("utf-8") if isinstance(data, str) else data)
            os.chmod(staging / name, 0o666 & ~umask)
        os.chmod(staging, 0o777 & ~umask)
        if not out.exists():
            os.rename(staging, out)
        else:
            order = [n for n in pages if n != "index.html"] + [n for n in pages if n == "index.html"]
            for name in order:
                os.replace(staging / name, out / name)
    except OSError as err:
        raise ConfigError(f"-o {outdir}: cannot write the report ({err.strerror})") from None
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)
    return [out / n for n in pages]


def write_html_report(res: SweepResult, outdir) -> list:
    """Render and write the report (:func:`render_report`, :func:`write_pages`)."""
    return write_pages(render_report(res), outdir)

"""Self-contained HTML reports of a friction sweep.

:func:`render_report` builds one HTML page per part (the part, its PSD at
the recommended friction, the extended PSD, the sweep pictures of
:mod:`feederplan.drawing.sweep`, the recommended plans with
:func:`feederplan.readwrite.report.plan_table` and, for conveyors, the fence
layout, and every grid row) and an ``index.html`` for the catalogue. Pages
are self-contained: every picture is a PNG embedded as a base64 ``data:``
URI, so a page can be mailed or moved alone. :func:`write_pages` writes them
atomically: into a staging directory first, then moved into place, so an
error leaves nothing half-written.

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
from .style import _new_figure
from .sweep import plot_epsd_interval, plot_lengths

if TYPE_CHECKING:  # pragma: no cover
    from ..studies.results import PartSweep, SweepResult

__all__ = [
    "HTML_DPI",
    "render_index",
    "render_part_page",
    "render_report",
    "write_html_report",
    "write_pages",
]

#: Raster resolution of the pictures embedded in HTML pages.
HTML_DPI = 100
#: PSD pixel size in the report (radians).
PSD_RESOLUTION = math.radians(1.0)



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
tr.pick td { background: #eef6ee; font-weight: bold; }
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


def _tradeoff_tables(ps, models) -> str:
    """The trade-off table of every model that has one, as HTML."""
    esc = html.escape
    out = []
    for m in models:
        rec = ps.recommendations.get(m)
        t = None if rec is None else rec.tradeoff
        if t is None or not t.rows:
            continue
        body = []
        for k, r in enumerate(t.rows):
            mark = " class=pick" if k == t.pick else ""
            bound = " (lower bound)" if r.lower_bound else ""
            body.append(f"<tr{mark}><td>{r.length}</td><td>[{r.mu_lo:.6g}, {r.mu_hi:.6g}]{bound}</td>"
                        f"<td>{r.width:.4g}</td><td class=l>{esc(r.limited_by[0])}, {esc(r.limited_by[1])}</td>"
                        f"<td>{_fmt_deg(r.margin)}</td><td>{_fmt_deg(r.direction_margin)}</td>"
                        f"<td>{'recommended' if k == t.pick else ''}</td></tr>")
        out.append(f"<h3>Trade-off: {esc(m)}</h3><table><tr><th>length</th><th>μ interval</th><th>width</th>"
                   "<th class=l>limited by</th><th>margin (°)</th><th>push direction margin (°)</th><th></th></tr>"
                   + "".join(body) + "</table>")
    return "\n".join(out)


def _knobs_section(ps, knobs, models) -> str:
    """The centre of mass as a knob: per model its CoM map and the recommended plan's CoM region."""
    from .com_map import plot_com_map, plot_com_region

    esc = html.escape
    out = ["<h2>The centre of mass as a knob</h2>",
           "<p>Where an insert or a ballast could move the centre of mass: the shortest plan with the centre of "
           "mass at each point of a grid over the convex hull, over the recommended plan's friction interval, "
           "with the lines where the push-stability diagram's topology changes (the critical CoM loci); and "
           "the centres of mass for which the recommended plan itself, its steps as written, still orients "
           "every part.</p>"]
    for m in models:
        cmap = knobs.maps.get(m)
        if cmap is None:
            continue
        out.append(f"<h3>{esc(m)}</h3>")
        best = cmap.best(m)
        cur = cmap.current.get(m)
        line = []
        if cur is not None and cur.length is not None:
            line.append(f"{cur.length} steps at the drawn centre of mass")
        if best is not None and best.cell.length is not None:
            line.append(f"{best.cell.length} steps with it at ({best.com[0]:.4g}, {best.com[1]:.4g}) "
                        f"{esc(ps.part.units)}, {best.distance:.3g} {esc(ps.part.units)} away"
                        + ("" if best.margin_met else " (without the margin asked for)"))
        if line:
            out.append("<p>" + "; ".join(line) + ".</p>")
        out.append(_figure(plot_com_map(cmap), f"{m} CoM map",
                           "Shortest plan length per centre of mass (colour), crosses: no plan; white lines: the "
                           "critical loci; dot: the drawn centre of mass; star: the nearest with the shortest plan "
                           "and the margin."))
        region = knobs.regions.get(m)
        if region is not None:
            art = plot_com_region(region, title=f"{ps.label}: the recommended {m} plan's centre-of-mass region")
            out.append(_figure(art["outline"].axes.figure, f"{m} CoM region",
                               f"Centres of mass the recommended {m} plan holds for (area {region.area:.4g} "
                               f"{ps.part.units}²): it tolerates a centre of mass up to {region.com_tolerance:.3g} "
                               f"{ps.part.units} from the drawn one ({region.method})."))
    return "\n".join(out)


def _fmt_deg(x: float) -> str:
    return "–" if not np.isfinite(x) else f"{math.degrees(x):.2f}"


def _psd_mu(rec, mu) -> float:
    """The grid mu nearest the middle of the recommended interval."""
    lo, hi = rec.interval
    mid = 0.5 * (lo + hi)
    inside = mu[(mu >= lo) & (mu <= hi)]
    return float(inside[np.argmin(np.abs(inside - mid))]) if len(inside) else float(mid)


def render_part_page(res: SweepResult, ps: PartSweep, *, index_name: str | None = "index.html",
                     knobs=None) -> str:
    """One part's HTML page (self-contained: images are data URIs).

    ``knobs`` (a :class:`~feederplan.studies.com_map.PartKnobs`) adds the
    centre of mass as a knob: the CoM map and the recommended plans' CoM regions.
    """
    from .. import drawing
    from ..mechanics.psd import push_stability_diagram
    from ..mechanics.vote import vote_curve
    from ..readwrite.report import plan_table
    from ..readwrite.sweep_report import recommendation_text
    from ..studies.results import PICK_RULE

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
    out.append("<p>For each plan length, the widest friction interval over which one plan (the same push "
               "sequence or fence design) holds for every μ in it with the required margin; its ends come "
               "from the mechanics (a critical μ, the friction cone, the margin) or the range swept. "
               f"Recommended: {esc(PICK_RULE)}. The plan is proved on its interval and re-verified at every "
               "grid μ inside it.</p><ul>")
    for m in res.models:
        rec = ps.recommendations.get(m)
        if rec is not None:
            out.append(f"<li>{esc(recommendation_text(rec))}</li>")
    out.append("</ul>")
    out.append(_tradeoff_tables(ps, res.models))
    out.append("<h2>Plan length against friction</h2>")
    out.append(_figure(plot_lengths(ps, mu, res.models), "plan length against mu",
                       "Shortest plan per grid μ (a cross: no plan), its steps where the length changes; "
                       "dotted vertical: critical μ; bars: the trade-off rows, one plan of that length over "
                       "the bar's interval; shaded: the recommended interval; dotted curves: the margins."))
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
        if rec.plan.feeder.uses_belt:
            out.append(_figure(drawing.plot_layout(rec.plan), f"{m} fence layout",
                               "The conveyor's fences to scale."))
    if knobs is not None:
        out.append(_knobs_section(ps, knobs, res.models))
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


def render_report(res: SweepResult, knobs: dict | None = None) -> dict:
    """All pages of the report: {file name: HTML text}, ``index.html`` last.

    ``knobs``: {part label: :class:`~feederplan.studies.com_map.PartKnobs`}
    (:func:`feederplan.studies.com_map.sweep_knobs`) adds each part's CoM section.
    """
    names, used = {}, {"index"}
    for ps in res.parts:
        base = _slug(ps.label)
        name, k = base, 2
        while name in used:
            name, k = f"{base}-{k}", k + 1
        used.add(name)
        names[ps.label] = f"{name}.html"
    pages = {names[ps.label]: render_part_page(res, ps, knobs=None if knobs is None else knobs.get(ps.label))
             for ps in res.parts}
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


def write_html_report(res: SweepResult, outdir, knobs: dict | None = None) -> list:
    """Render and write the report (:func:`render_report`, :func:`write_pages`)."""
    return write_pages(render_report(res, knobs), outdir)

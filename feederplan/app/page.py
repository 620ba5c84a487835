"""The page: Dash layout, callbacks, and the download routes.

One store holds the view's knobs as a query string
(:mod:`feederplan.app.state`); every control writes it, the address bar
follows it (so a URL reproduces the view), and the pictures are drawn from
it by :mod:`feederplan.app.figures` out of :func:`feederplan.app.compute.view`.
The trade-off table and the CoM map have callbacks of their own, so that
the plan and its pictures never wait for them. Every error is shown as the
one line the CLI prints; a callback never lets one escape (the server keeps
serving). The routes ``/api/plan.json`` and ``/download/<what>`` answer a
query string like the page's address, for scripts and for sharing.

Element ids the tests and the README rely on: ``part``, ``upload``,
``model``, ``mu-mode``, ``mu``, ``mu-range``, ``beta``, ``belt``,
``margin``, ``tol``, ``comtol``, ``plan-length``, ``plan-proved``,
``error``, ``share``, ``share-note``, ``part-graph``, ``plan-graph``,
``psd-graph``, ``vote-graph``, ``epsd-graph``, ``layout-graph``,
``plan-table``, ``tradeoff``, ``com-map-graph``, ``draw-graph``,
``use-drawn``, ``com-reset``.
"""

from __future__ import annotations

import base64
import math

from dash import Dash, Input, Output, State, ctx, dcc, html, no_update

from ..errors import FeederplanError
from ..planning.model import model_names
from . import compute
from .state import MU_MAX, Knobs, knobs_from_query, query_from_knobs

__all__ = ["build_app", "render_view", "downloadable", "DOWNLOADS"]

#: What the download buttons and routes give: name -> (file suffix, MIME type).
DOWNLOADS = {
    "plan.yaml": ("yaml", "application/x-yaml"),
    "plan.json": ("json", "application/json"),
    "layout.dxf": ("dxf", "application/dxf"),
    "layout.svg": ("svg", "image/svg+xml"),
    "part.yaml": ("yaml", "application/x-yaml"),
}

#: Frames of each push in the page's animation (about 1.3 s a push at the animation's frame rate).
FRAMES_PER_STEP = 14

#: The PSD's cell on the page (deg): 2 deg sends a quarter of what 1 deg does, and reads as well.
PSD_RESOLUTION_DEG = 2.0

_BOX = {"border": "1px solid #ddd", "borderRadius": "6px", "padding": "8px", "marginBottom": "10px"}
_GRAPH = {"height": "380px"}
_CONFIG = {"displaylogo": False}


def _label(text, child):
    return html.Div([html.Label(text, style={"fontWeight": "600", "fontSize": "0.9em"}), child],
                    style={"marginBottom": "10px"})


def _controls(sources):
    models = [{"label": m, "value": m} for m in model_names()]
    return html.Div([
        _label("Part", dcc.Dropdown(id="part", options=[{"label": b, "value": a} for a, b in sources.choices()],
                                    clearable=False)),
        dcc.Upload(id="upload", max_size=compute.MAX_UPLOAD_BYTES,
                   children=html.Div(["Drop a part file (YAML, DXF, SVG) here or ", html.A("choose one")]),
                   style={"border": "1px dashed #999", "borderRadius": "6px", "padding": "8px",
                          "textAlign": "center", "marginBottom": "10px", "fontSize": "0.9em"}),
        _label("Model", dcc.RadioItems(id="model", options=models, value="push", inline=True)),
        _label("Friction", html.Div([
            dcc.RadioItems(id="mu-mode", options=[{"label": "one value", "value": "value"},
                                                  {"label": "a range", "value": "range"}],
                           value="value", inline=True),
            html.Div(dcc.Slider(id="mu", min=0, max=MU_MAX, step=0.01, value=0.3, updatemode="mouseup",
                                tooltip={"placement": "bottom"}), id="mu-box"),
            html.Div(dcc.RangeSlider(id="mu-range", min=0, max=MU_MAX, step=0.01, value=[0.2, 0.4],
                                     updatemode="mouseup", tooltip={"placement": "bottom"}),
                     id="mu-range-box", style={"display": "none"}),
            html.Div("marks: the part's critical friction values", style={"fontSize": "0.8em", "color": "#666"}),
        ])),
        _label("Fence angles (deg, conveyor)", dcc.RangeSlider(id="beta", min=1, max=89, step=0.5, value=[10, 75],
                                                               updatemode="mouseup", marks=None,
                                                               tooltip={"placement": "bottom"})),
        html.Div([
            _label("Belt width", dcc.Input(id="belt", type="number", min=0, debounce=True, placeholder="default",
                                           style={"width": "7em"})),
            _label("Min. margin (deg)", dcc.Input(id="margin", type="number", min=0, max=44.9, value=0,
                                                  debounce=True, style={"width": "6em"})),
        ], style={"display": "flex", "gap": "12px"}),
        html.Div([
            _label("Tolerance", dcc.Input(id="tol", type="number", min=0, debounce=True, placeholder="file's",
                                          style={"width": "7em"})),
            _label("CoM tolerance", dcc.Input(id="comtol", type="number", min=0, debounce=True,
                                              placeholder="file's", style={"width": "7em"})),
        ], style={"display": "flex", "gap": "12px"}),
        html.Button("Reset the centre of mass", id="com-reset", n_clicks=0),
        html.Div([html.Button(name, id=f"dl-{name.replace('.', '-')}", n_clicks=0, style={"marginRight": "4px"})
                  for name in DOWNLOADS], style={"marginTop": "10px"}),
        dcc.Download(id="download"),
        html.Div([html.Span("Share: "), html.A(id="share", href="", children="")],
                 style={"marginTop": "10px", "fontSize": "0.85em", "wordBreak": "break-all"}),
        html.Div(id="share-note", style={"fontSize": "0.85em", "color": "#a15c00"}),
    ], style={"width": "340px", "flex": "0 0 340px"})


def _graph(gid, title):
    return html.Div([html.Div(title, style={"fontWeight": "600"}),
                     dcc.Loading(dcc.Graph(id=gid, style=_GRAPH, config=_CONFIG), delay_show=300)], style=_BOX)


def _views():
    return html.Div([
        html.Div([
            html.Div([html.Div("Part (drag the centre of mass)", style={"fontWeight": "600"}),
                      dcc.Loading(dcc.Graph(id="part-graph", style=_GRAPH,
                                            config={**_CONFIG, "edits": {"shapePosition": True}}), delay_show=300)],
                     style=_BOX),
            _graph("plan-graph", "The plan, step by step"),
        ], style={"display": "grid", "gridTemplateColumns": "1fr 1fr", "gap": "10px"}),
        html.Div([html.Div("Plan", style={"fontWeight": "600"}),
                  html.Pre(id="plan-table", style={"fontSize": "0.8em", "overflowX": "auto"})], style=_BOX),
        html.Div(dcc.Tabs(id="views-tab", value="psd", children=[
            dcc.Tab(label="Push-stability diagram", value="psd", children=_graph("psd-graph", "")),
            dcc.Tab(label="Vote transition curve", value="vote", children=_graph("vote-graph", "")),
            dcc.Tab(label="Extended PSD", value="epsd", children=_graph("epsd-graph", "")),
            dcc.Tab(label="Fence layout (to scale)", value="layout", children=_graph("layout-graph", "")),
        ]), style=_BOX),
        html.Div([html.Div("Friction trade-off (mu from 0 to 1, margin at least 1 deg)", style={"fontWeight": "600"}),
                  dcc.Loading(html.Div(id="tradeoff"), delay_show=300)], style=_BOX),
        _graph("com-map-graph", "The centre of mass as a knob"),
        html.Details([html.Summary("Draw a new part"),
                      html.Div("Draw a closed outline on the canvas (click the vertices, close it on the first), "
                               "then press the button.", style={"fontSize": "0.85em"}),
                      dcc.Graph(id="draw-graph", style={"height": "420px"},
                                config={**_CONFIG, "modeBarButtonsToAdd": ["drawclosedpath", "eraseshape"]}),
                      html.Button("Use the drawn outline", id="use-drawn", n_clicks=0)], style=_BOX),
    ], style={"flex": "1 1 auto", "minWidth": "0"})


def _layout(sources):
    return html.Div([
        dcc.Location(id="url", refresh=False),
        dcc.Store(id="knobs"),
        dcc.Store(id="com-store"),
        dcc.Store(id="poly-store"),
        dcc.Store(id="shown"),
        dcc.Store(id="part-key"),
        *[dcc.Store(id=f"err-{what}", data="") for what in ("knobs", "input", "address", "view")],
        dcc.Interval(id="poll", interval=700),
        html.Div([
            html.H2("feederplan designer", style={"margin": "0 16px 0 0"}),
            html.Span(id="plan-length", style={"fontSize": "1.3em", "fontWeight": "700", "marginRight": "10px"}),
            html.Span(id="plan-proved", style={"color": "#1a7f37", "fontWeight": "700"}),
        ], style={"display": "flex", "alignItems": "baseline", "marginBottom": "6px"}),
        html.Div(id="error", style={"color": "#cf222e", "fontFamily": "monospace", "minHeight": "1.2em",
                                    "marginBottom": "6px"}),
        html.Div([_controls(sources), _views()], style={"display": "flex", "gap": "16px"}),
    ], style={"fontFamily": "system-ui, sans-serif", "margin": "12px"})


def _same_marks(a, b) -> bool:
    """Slider marks equal after their round trip through the browser (keys become strings)."""
    if not isinstance(a, dict) or not isinstance(b, dict):
        return False
    return {str(k): v for k, v in a.items()} == {str(k): v for k, v in b.items()}


def _marks(crit):
    marks = {0: "0", 1: "1", 2: "2"}
    for c in crit:
        if 0 < c < MU_MAX:
            marks[round(c, 4)] = {"label": "|", "style": {"color": "#d35400", "fontWeight": "700"}}
    return marks


def _knobs(part, model, mode, mu, mu_range, beta, belt, margin, tol, comtol, com, poly):
    lo, hi = (float(mu_range[0]), float(mu_range[1])) if mu_range else (0.2, 0.4)
    friction = (lo, hi) if mode == "range" and hi > lo else (lo if mode == "range" else float(mu or 0.0))
    b = tuple(float(v) for v in beta) if beta else None
    k = Knobs(part=part or "l-bracket", model=model or "push", mu=friction,
              beta=None if b == (10.0, 75.0) else b,
              belt=None if belt in (None, "") else float(belt), margin=float(margin or 0.0),
              tol=None if tol in (None, "") else float(tol), comtol=None if comtol in (None, "") else float(comtol),
              com=tuple(com) if com else None, poly=tuple(tuple(p) for p in poly) if poly and part == "drawn" else None)
    return knobs_from_query(query_from_knobs(k))      # the same checks as an address typed by hand


def build_app(sources, *, title: str = "feederplan designer") -> Dash:
    """The Dash app over ``sources`` (:class:`~feederplan.app.compute.Sources`)."""
    from . import figures

    app = Dash(__name__, title=title, update_title=None)
    app.layout = _layout(sources)
    server = app.server

    @app.callback(Output("part", "value"), Output("model", "value"), Output("mu-mode", "value"),
                  Output("mu", "value"), Output("mu-range", "value"), Output("beta", "value"),
                  Output("belt", "value"), Output("margin", "value"), Output("tol", "value"),
                  Output("comtol", "value"), Output("com-store", "data"), Output("poly-store", "data"),
                  Output("err-address", "data"), Input("url", "search"), State("knobs", "data"))
    def from_address(search, current):
        if current is not None and (search or "") == current:
            return (no_update,) * 13
        try:
            k = knobs_from_query(search or "")
        except FeederplanError as err:
            k, msg = Knobs(), compute.error_line(err)
        else:
            msg = ""
        r = k.friction_range
        mode = "range" if r is not None and r[1] > r[0] else "value"
        mu = 0.3 if r is None else r[0]
        mu_range = [0.2, 0.4] if r is None or r[1] <= r[0] else list(r)
        return (k.part, k.model, mode, mu, mu_range, list(k.beta or (10, 75)), k.belt, k.margin, k.tol, k.comtol,
                list(k.com) if k.com else None, [list(p) for p in k.poly] if k.poly else None, msg)

    @app.callback(Output("error", "children"), Input("err-knobs", "data"), Input("err-input", "data"),
                  Input("err-address", "data"), Input("err-view", "data"))
    def error(*lines):
        """One error line: a control's, an upload's or drawing's, the address's, then the plan's."""
        return next((line for line in lines if line), "")

    @app.callback(Output("mu-box", "style"), Output("mu-range-box", "style"), Input("mu-mode", "value"))
    def friction_mode(mode):
        return ({"display": "none"}, {}) if mode == "range" else ({}, {"display": "none"})

    @app.callback(Output("knobs", "data"), Output("url", "search"), Output("err-knobs", "data"),
                  Output("err-address", "data", allow_duplicate=True),
                  Output("err-input", "data", allow_duplicate=True),
                  Input("part", "value"), Input("model", "value"), Input("mu-mode", "value"), Input("mu", "value"),
                  Input("mu-range", "value"), Input("beta", "value"), Input("belt", "value"),
                  Input("margin", "value"), Input("tol", "value"), Input("comtol", "value"),
                  Input("com-store", "data"), Input("poly-store", "data"), prevent_initial_call=True)
    def to_knobs(*values):
        # a person changed one control: the address's error (if any) is old news; the address itself
        # sets all of them at once, and keeps its error
        address = "" if len(ctx.triggered) == 1 else no_update
        try:
            k = _knobs(*values)
        except FeederplanError as err:
            return no_update, no_update, compute.error_line(err), address, address
        q = query_from_knobs(k)
        return q, (q if k.shareable else no_update), "", address, address

    @app.callback(Output("part-graph", "figure"), Output("plan-graph", "figure"), Output("psd-graph", "figure"),
                  Output("vote-graph", "figure"), Output("epsd-graph", "figure"), Output("layout-graph", "figure"),
                  Output("plan-length", "children"), Output("plan-proved", "children"),
                  Output("plan-table", "children"), Output("mu", "marks"), Output("mu-range", "marks"),
                  Output("share", "href"), Output("share", "children"), Output("share-note", "children"),
                  Output("err-view", "data"), Output("part-key", "data"),
                  Input("knobs", "data"), Input("views-tab", "value"), State("mu", "marks"), State("part-key", "data"),
                  prevent_initial_call=True)
    def render(query, tab, marks_now, part_key):
        out = list(render_view(sources, query, tab=tab, part_key=part_key))
        if out[9] is not no_update and _same_marks(out[9], marks_now):
            out[9] = out[10] = no_update        # the slider is not drawn again when its marks stay
        return tuple(out)

    @app.callback(Output("tradeoff", "children"), Output("com-map-graph", "figure"), Output("shown", "data"),
                  Input("poll", "n_intervals"), State("knobs", "data"), State("shown", "data"),
                  prevent_initial_call=True)
    def knobs_in_background(_n, query, shown):
        """The slow knobs, polled: a request that waited for them would hold back the page's next change."""
        if not query or query == shown:
            return no_update, no_update, no_update
        try:
            k = knobs_from_query(query)
            t = compute.background_result(sources, k, "tradeoff")
            cmap = compute.background_result(sources, k, "com-map")
        except FeederplanError as err:
            line = compute.error_line(err)
            return html.Div(line, style={"color": "#cf222e"}), _message_figure(line), query
        if t is None or cmap is None:
            return no_update, no_update, no_update
        return tradeoff_table(t), figures.com_map_figure(cmap, k.model), query

    @app.callback(Output("com-store", "data", allow_duplicate=True), Input("part-graph", "relayoutData"),
                  Input("com-reset", "n_clicks"), State("knobs", "data"), prevent_initial_call=True)
    def move_com(relayout, _reset, query):
        if ctx.triggered_id == "com-reset":
            return None
        if not relayout:
            return no_update
        try:
            pf = sources.part_file(knobs_from_query(query or "").with_(com=None))
        except FeederplanError:
            return no_update
        c = figures.com_from_relayout(relayout, pf.part)
        return no_update if c is None else [round(float(c[0]), 6), round(float(c[1]), 6)]

    @app.callback(Output("draw-graph", "figure"), Input("url", "pathname"))
    def canvas(_):
        return figures.empty_canvas_figure()

    @app.callback(Output("poly-store", "data", allow_duplicate=True), Output("part", "value", allow_duplicate=True),
                  Output("com-store", "data", allow_duplicate=True),
                  Output("err-input", "data", allow_duplicate=True),
                  Input("use-drawn", "n_clicks"), State("draw-graph", "relayoutData"), prevent_initial_call=True)
    def use_drawn(_n, relayout):
        poly = figures.drawn_polygon_from_relayout(relayout or {})
        if poly is None:
            return no_update, no_update, no_update, "feederplan: error: draw a closed outline on the canvas first"
        return [list(p) for p in poly], "drawn", None, ""

    @app.callback(Output("part", "options"), Output("part", "value", allow_duplicate=True),
                  Output("err-input", "data"),
                  Input("upload", "contents"), State("upload", "filename"), prevent_initial_call=True)
    def upload(contents, filename):
        if not contents:
            return no_update, no_update, no_update
        try:
            data = base64.b64decode(contents.split(",", 1)[1], validate=False)
            key = sources.add_upload(filename or "upload", data)
        except FeederplanError as err:
            return no_update, no_update, compute.error_line(err)
        except (ValueError, IndexError):
            return no_update, no_update, f"feederplan: error: {filename}: could not read the upload"
        return [{"label": b, "value": a} for a, b in sources.choices()], key, ""

    @app.callback(Output("download", "data"), *[Input(f"dl-{n.replace('.', '-')}", "n_clicks") for n in DOWNLOADS],
                  State("knobs", "data"), prevent_initial_call=True)
    def download(*args):
        query = args[-1]
        name = next((n for n in DOWNLOADS if ctx.triggered_id == f"dl-{n.replace('.', '-')}"), None)
        if name is None or not query:
            return no_update
        try:
            content, _ = downloadable(sources, knobs_from_query(query), name)
        except FeederplanError:
            return no_update
        text = content.decode() if isinstance(content, bytes) else content
        return {"content": text, "filename": f"{_stem(sources, query)}-{name}"}

    @server.route("/api/plan.json")
    def api_plan():
        from flask import Response, request

        try:
            k = knobs_from_query(request.query_string.decode())
            content, mime = downloadable(sources, k, "plan.json")
        except FeederplanError as err:
            import json
            return Response(json.dumps({"error": compute.error_line(err)}), status=422, mimetype="application/json")
        return Response(content, mimetype=mime)

    @server.route("/download/<name>")
    def route_download(name):
        from flask import Response, abort, request

        if name not in DOWNLOADS:
            abort(404)
        try:
            k = knobs_from_query(request.query_string.decode())
            content, mime = downloadable(sources, k, name)
        except FeederplanError as err:
            return Response(compute.error_line(err) + "\n", status=422, mimetype="text/plain")
        return Response(content, mimetype=mime,
                        headers={"Content-Disposition": f"attachment; filename={_stem(sources, '')}-{name}"})

    return app


def tradeoff_table(t):
    """The trade-off table (:class:`~feederplan.planning.tradeoff.Tradeoff`) as an HTML table."""
    if t.reason:
        return html.Div(t.reason)
    head = html.Tr([html.Th(h) for h in ("length", "mu interval", "limited by", "margin (deg)",
                                         "push direction margin (deg)", "")])
    rows = []
    for j, r in enumerate(t.rows):
        rows.append(html.Tr([
            html.Td(r.length), html.Td(f"[{r.mu_lo:.4g}, {r.mu_hi:.4g}]" + (" (lower bound)" if r.lower_bound else "")),
            html.Td(f"{r.limited_by[0]}, {r.limited_by[1]}"), html.Td(_deg(r.margin)),
            html.Td(_deg(r.direction_margin)), html.Td("recommended" if j == t.pick else "")],
            style={"fontWeight": "700"} if j == t.pick else {}))
    return html.Table([head] + rows, id="tradeoff-table", style={"borderCollapse": "collapse"})


#: The tabbed views: tab value -> index of its figure in :func:`render_view`'s result.
TABS = {"psd": 2, "vote": 3, "epsd": 4, "layout": 5}


def render_view(sources, query: str, *, tab: str | None = None, part_key: str | None = None) -> tuple:
    """What the page's main callback returns for a query string.

    The six figures (part, plan animation, PSD, vote curve, extended PSD, fence layout), the
    plan's length, "proved", the plan table, the slider marks (twice), the share link (twice), the
    share note, the error, and the part figure's key. With ``tab`` only that tab's figure is
    made (the other tabs' are ``no_update``: a tab draws its figure when it is opened); with
    ``part_key`` equal to the part figure's key, the part is not sent again. The server's whole
    work for one change of a knob (the benchmark times it).
    """
    from . import figures

    none = _message_figure("")
    try:
        k = knobs_from_query(query or "")
        v = compute.view(sources, k)
        vote = _vote(v.part)
        mu_now = v.friction.mu_lo if not v.friction.is_range else (v.friction.mu_lo, v.friction.mu_hi)
        key = f"{k.part}|{k.poly}|{k.com}|{v.tolerance.com}"
        part_fig = no_update if key == part_key else sources.cache.get(
            ("part-figure", key), lambda: figures.part_figure(v.part, com_tolerance=v.tolerance.com))
        made = {
            "psd": lambda: figures.psd_figure(vote, v.friction.mu_lo, resolution_deg=PSD_RESOLUTION_DEG),
            "vote": lambda: figures.vote_figure(vote, v.friction),
            "epsd": lambda: figures.epsd_figure(vote, max(1.0, v.friction.mu_hi * 1.2), mu_now),
            "layout": lambda: (figures.layout_figure(v.plan) if v.plan is not None and v.plan.length > 0
                               else _message_figure(v.error or "nothing to orient")),
        }
        tabs = {t: (f() if tab is None or t == tab else no_update) for t, f in made.items()}
        if v.plan is not None and v.plan.length > 0:
            plan_fig = figures.plan_animation(v.plan, _vote(v.plan.part), frames_per_step=FRAMES_PER_STEP,
                                              as_dict=True)
        else:
            plan_fig = _message_figure(v.error or "nothing to orient")
    except FeederplanError as err:
        return (none,) * 6 + ("", "", "", no_update, no_update, "", "", "", compute.error_line(err), None)
    compute.start_background(sources, k)        # the trade-off table and the CoM map, polled for
    marks = _marks(v.critical)
    share = query_from_knobs(k) if k.shareable else ""
    note = "" if k.shareable else ("an uploaded file cannot be shared by its address: share the file, or "
                                   "give it to `feederplan app` on the command line")
    return (part_fig, plan_fig, tabs["psd"], tabs["vote"], tabs["epsd"], tabs["layout"], v.length_text,
            "proved" if v.proved else "", v.table or (v.error or ""), marks, marks,
            share, share, note, v.error or "", key)


def _message_figure(text: str):
    """An empty figure that says ``text`` (no plan, an error)."""
    import plotly.graph_objects as go

    fig = go.Figure()
    fig.update_layout(xaxis={"visible": False}, yaxis={"visible": False}, margin={"l": 10, "r": 10, "t": 10, "b": 10},
                      annotations=[{"text": text[:200], "showarrow": False, "xref": "paper", "yref": "paper",
                                    "x": 0.5, "y": 0.5, "font": {"color": "#666"}}] if text else [])
    return fig


_VOTES = {}


def _vote(part):
    from ..mechanics.vote import vote_curve

    key = id(part)
    got = _VOTES.get(key)
    if got is None or got[0] is not part:
        if len(_VOTES) > 64:
            _VOTES.clear()
        got = _VOTES[key] = (part, vote_curve(part))
    return got[1]


def _deg(x):
    return "-" if not math.isfinite(x) else f"{math.degrees(x):.2f}"


def _stem(sources, query):
    try:
        return sources.part_file(knobs_from_query(query or "")).part.name.replace(" ", "-") or "part"
    except FeederplanError:
        return "part"


def downloadable(sources, knobs: Knobs, name: str):
    """(content, MIME type) of a download for ``knobs`` (raises FeederplanError: no plan, bad knobs)."""
    from ..errors import ConfigError, NoPlanError

    v = compute.view(sources, knobs)
    if name == "part.yaml":
        from ..readwrite.part_yaml import part_file_yaml
        return part_file_yaml(v.part_file), DOWNLOADS[name][1]
    if v.plan is None:
        raise NoPlanError(v.error.split(": ", 2)[-1] if v.error else "no plan", reason="stuck")
    if name == "plan.json":
        from ..readwrite.report import plan_json
        return plan_json(v.plan), DOWNLOADS[name][1]
    if name == "plan.yaml":
        from ..readwrite.report import plan_yaml
        return plan_yaml(v.plan), DOWNLOADS[name][1]
    if not v.plan.feeder.uses_belt:
        raise ConfigError(f"{name}: a fence layout is drawn for conveyor plans, got model {knobs.model!r}")
    if name == "layout.dxf":
        from ..readwrite.layout_dxf import layout_dxf_text
        return layout_dxf_text(v.plan), DOWNLOADS[name][1]
    from ..drawing import plot_layout
    from ..drawing.save import figure_bytes
    return figure_bytes(plot_layout(v.plan).figure, "svg"), DOWNLOADS[name][1]

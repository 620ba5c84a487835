"""The page: Dash layout, callbacks, and the download routes.

A change of a control is one round trip: one callback reads the controls,
checks them as an address typed by hand (:mod:`feederplan.app.state`), and
answers with the knobs' query string (kept in a store, and in the address
bar, so a URL reproduces the view), the error line and the pictures, drawn
by :mod:`feederplan.app.figures` out of :func:`feederplan.app.compute.view`.
Only what changed is sent: the open tab's figure, the part figure and the
plan's picture when they differ from what the page shows, the slider marks
when they move. The plan's picture is its first frame; the animation's
frames are made and sent when Play is pressed (Play is an input of the
same callback, so that a knob changed meanwhile drops them), and played
in the browser once Plotly holds them. An address typed or opened sets
the controls (a clientside check skips the address the page itself just
wrote); the error line and the friction's two sliders are switched in the
browser. The trade-off table and the CoM map are polled for while the
worker process makes them, and the poll rests once they are shown, so
that the plan and its pictures never wait for them. Every error is shown
as the one line the CLI prints; a callback never lets one escape (the
server keeps serving). The routes ``/api/plan.json`` and
``/download/<what>`` answer a query string like the page's address, for
scripts and for sharing.

Element ids the tests and the README rely on: ``part``, ``upload``,
``model``, ``mu-mode``, ``mu``, ``mu-range``, ``beta``, ``belt``, ``tails``,
``margin``, ``tol``, ``comtol``, ``plan-length``, ``plan-proved``,
``error``, ``share``, ``share-note``, ``part-graph``, ``plan-graph``,
``psd-graph``, ``vote-graph``, ``epsd-graph``, ``layout-graph``,
``plan-table``, ``tradeoff``, ``com-map-graph``, ``draw-graph``,
``use-drawn``, ``com-reset``, ``plan-box`` (class ``computing`` while its answer is on its way),
``plan-busy``, ``plan-play``.
"""

from __future__ import annotations

import base64
import hashlib
import json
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

#: A view whose answer is on its way stays on the page, dimmed, under the spinner (not blanked by it).
_OVERLAY = {"visibility": "visible", "opacity": 0.5}
_BOX = {"border": "1px solid #ddd", "borderRadius": "6px", "padding": "8px", "marginBottom": "10px"}
_GRAPH = {"height": "380px"}
_CONFIG = {"displaylogo": False}


#: A number box with a placeholder: wide enough for the placeholder between its - and + buttons.
_NUMBER_BOX = {"width": "10em"}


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
                                           style=_NUMBER_BOX)),
            _label("Min. margin (deg)", dcc.Input(id="margin", type="number", min=0, max=44.9, value=0,
                                                  debounce=True, style={"width": "6em"})),
        ], style={"display": "flex", "gap": "12px"}),
        _label("Fence ends (conveyor)", dcc.RadioItems(
            id="tails", value="auto", inline=True, labelStyle={"marginRight": "10px"},
            options=[{"label": "tails where possible", "value": "auto"}, {"label": "curved tails", "value": "on"},
                     {"label": "straight", "value": "off"}])),
        html.Div([
            _label("Tolerance", dcc.Input(id="tol", type="number", min=0, debounce=True, placeholder="file's",
                                          style=_NUMBER_BOX)),
            _label("CoM tolerance", dcc.Input(id="comtol", type="number", min=0, debounce=True,
                                              placeholder="file's", style=_NUMBER_BOX)),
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
                     dcc.Loading(dcc.Graph(id=gid, style=_GRAPH, config=_CONFIG), delay_show=300,
                                 overlay_style=_OVERLAY)], style=_BOX)


#: The Play button of the plan's first frame, where the animation's own buttons come once its frames are here.
#: It stands where Plotly's own Play comes (:data:`~feederplan.app.figures.ANIMATION_CONTROLS_Y`), below the
#: x axis's title.
_PLAY = {"position": "absolute", "left": "60px", "bottom": "22px", "zIndex": 2, "fontSize": "12px",
         "padding": "3px 10px", "color": "#2a3f5f", "background": "#f4fafe", "border": "1px solid #bec8d9",
         "borderRadius": "3px", "cursor": "pointer"}
_HIDDEN = {"display": "none"}


def _plan_box():
    """The plan's picture (its first frame) with a Play button that fetches the animation's frames.

    While the plan of the controls is on its way the box has the class ``computing`` (set in the
    browser by the change itself, cleared by the answer: :data:`_BUSY_JS`), which dims the picture
    and shows "computing…" once the wait passes :data:`BUSY_DELAY_MS`.
    """
    return html.Div([
        html.Div("The plan, step by step", style={"fontWeight": "600"}),
        html.Div([dcc.Graph(id="plan-graph", style=_GRAPH, config=_CONFIG),
                  html.Button("▶ Play", id="plan-play", n_clicks=0, style=_HIDDEN),
                  html.Div("computing…", id="plan-busy", className="plan-busy", role="status")],
                 style={"position": "relative"}),
    ], id="plan-box", className="", style=_BOX)


#: The plan box's "computing…" shows after this wait (ms): a plan that comes sooner does not flash it.
BUSY_DELAY_MS = 250

#: The page's own style sheet: the plan box's busy state (:func:`_plan_box`), the trade-off table's cells.
_STYLE = f"""
#plan-box .plan-busy {{position: absolute; top: 8px; right: 10px; z-index: 3; padding: 2px 10px;
    border: 1px solid #f0c36d; border-radius: 3px; background: #fff8e1; color: #8a5a00; font-size: 0.85em;
    visibility: hidden; opacity: 0; pointer-events: none;}}
#plan-box.computing .plan-busy {{visibility: visible; opacity: 1;
    transition: visibility 0s linear {BUSY_DELAY_MS}ms, opacity 0.1s linear {BUSY_DELAY_MS}ms;}}
#plan-box.computing #plan-graph {{opacity: 0.5; transition: opacity 0.1s linear {BUSY_DELAY_MS}ms;}}
#tradeoff-table th, #tradeoff-table td {{padding: 2px 16px 2px 0; text-align: left; vertical-align: bottom;}}
#tradeoff-table td {{white-space: nowrap;}}
"""

_INDEX = """<!DOCTYPE html>
<html>
    <head>
        {%metas%}
        <title>{%title%}</title>
        {%favicon%}
        {%css%}
        <style>""" + _STYLE + """</style>
    </head>
    <body>
        {%app_entry%}
        <footer>
            {%config%}
            {%scripts%}
            {%renderer%}
        </footer>
    </body>
</html>"""


def _views():
    return html.Div([
        html.Div([
            html.Div([html.Div("Part (drag the centre of mass)", style={"fontWeight": "600"}),
                      dcc.Loading(dcc.Graph(id="part-graph", style=_GRAPH,
                                            config={**_CONFIG, "edits": {"shapePosition": True}}), delay_show=300,
                                  overlay_style=_OVERLAY)],
                     style=_BOX),
            _plan_box(),
        ], style={"display": "grid", "gridTemplateColumns": "1fr 1fr", "gap": "10px"}),
        html.Div([html.Div("Plan", style={"fontWeight": "600"}),
                  html.Pre(id="plan-table", style={"fontSize": "0.8em", "whiteSpace": "pre-wrap",
                                                   "overflowWrap": "anywhere"})], style=_BOX),
        html.Div(dcc.Tabs(id="views-tab", value="psd", children=[
            dcc.Tab(label="Push-stability diagram", value="psd", children=_graph("psd-graph", "")),
            dcc.Tab(label="Vote transition curve", value="vote", children=_graph("vote-graph", "")),
            dcc.Tab(label="Extended PSD", value="epsd", children=_graph("epsd-graph", "")),
            dcc.Tab(label="Fence layout (to scale)", value="layout", children=_graph("layout-graph", "")),
        ]), style=_BOX),
        html.Div([html.Div("Friction trade-off (mu from 0 to 1, margin at least 1 deg)", style={"fontWeight": "600"}),
                  dcc.Loading(html.Div(id="tradeoff"), delay_show=300, overlay_style=_OVERLAY)], style=_BOX),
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
        dcc.Store(id="address"),
        dcc.Store(id="knobs"),
        dcc.Store(id="com-store"),
        dcc.Store(id="poly-store"),
        dcc.Store(id="shown"),
        dcc.Store(id="part-key"),
        dcc.Store(id="plan-key"),
        dcc.Store(id="plan-frames"),
        dcc.Store(id="plan-started"),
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


def _knobs(part, model, mode, mu, mu_range, beta, belt, tails, margin, tol, comtol, com, poly):
    lo, hi = (float(mu_range[0]), float(mu_range[1])) if mu_range else (0.2, 0.4)
    friction = (lo, hi) if mode == "range" and hi > lo else (lo if mode == "range" else float(mu or 0.0))
    b = tuple(float(v) for v in beta) if beta else None
    k = Knobs(part=part or "l-bracket", model=model or "push", mu=friction,
              beta=None if b == (10.0, 75.0) else b,
              belt=None if belt in (None, "") else float(belt), tails=None if tails in (None, "", "auto") else tails,
              margin=float(margin or 0.0),
              tol=None if tol in (None, "") else float(tol), comtol=None if comtol in (None, "") else float(comtol),
              com=tuple(com) if com else None, poly=tuple(tuple(p) for p in poly) if poly and part == "drawn" else None)
    return knobs_from_query(query_from_knobs(k))      # the same checks as an address typed by hand


#: Clientside: the address, unless it is the one the page itself just wrote (its knobs); a new list each time,
#: so that going back to an address seen before is a change too.
_ADDRESS_JS = """
function(search, knobs) {
    const s = search || "";
    if (knobs !== null && knobs !== undefined && s === knobs) { return window.dash_clientside.no_update; }
    return [s, Date.now()];
}"""

#: Clientside: the one error line, the first of a control's, an upload's or drawing's, the address's, the plan's.
_ERROR_JS = """
function(...lines) { return lines.find(line => line) || ""; }"""

#: Clientside: the plan box is busy (its answer is on its way). The change of a control runs this at once, in
#: the browser, and the server's answer, which comes after it, clears it; an answer the page drops (a newer
#: change was made meanwhile) clears nothing, so the box stays busy until the answer of the latest change.
_BUSY_JS = """
function() { return "computing"; }"""

#: Clientside: the friction's slider or range slider.
_FRICTION_MODE_JS = """
function(mode) { return mode === "range" ? [{"display": "none"}, {}] : [{}, {"display": "none"}]; }"""

#: Clientside: play the animation once its frames are in the plan's graph (Plotly adds them after the figure).
_AUTOPLAY_JS = """
function(info) {
    if (!info) { return window.dash_clientside.no_update; }
    let tries = 0;
    const play = () => {
        const gd = document.querySelector("#plan-graph .js-plotly-plot");
        const frames = gd && gd._transitionData && gd._transitionData._frames;
        if (frames && frames.length === info.n) {
            window.Plotly.animate(gd, null, {frame: {duration: info.ms, redraw: false}, transition: {duration: 0},
                                             mode: "immediate"});
        } else if (tries++ < 200) {
            setTimeout(play, 25);
        }
    };
    play();
    return info.t;
}"""

#: The controls that make the knobs, in :func:`_knobs`'s order.
_CONTROLS = (("part", "value"), ("model", "value"), ("mu-mode", "value"), ("mu", "value"), ("mu-range", "value"),
             ("beta", "value"), ("belt", "value"), ("tails", "value"), ("margin", "value"), ("tol", "value"),
             ("comtol", "value"),
             ("com-store", "data"), ("poly-store", "data"))

#: What :func:`render_view` answers, in its order.
_VIEW_OUTPUTS = (("part-graph", "figure"), ("plan-graph", "figure"), ("psd-graph", "figure"),
                 ("vote-graph", "figure"), ("epsd-graph", "figure"), ("layout-graph", "figure"),
                 ("plan-length", "children"), ("plan-proved", "children"), ("plan-table", "children"),
                 ("mu", "marks"), ("mu-range", "marks"), ("share", "href"), ("share", "children"),
                 ("share-note", "children"), ("err-view", "data"), ("part-key", "data"), ("plan-key", "data"),
                 ("plan-play", "style"))


def build_app(sources, *, title: str = "feederplan designer") -> Dash:
    """The Dash app over ``sources`` (:class:`~feederplan.app.compute.Sources`)."""
    app = Dash(__name__, title=title, update_title=None)
    app.index_string = _INDEX
    app.layout = _layout(sources)
    _address_callbacks(app, sources)
    _update_callback(app, sources)
    _background_callback(app, sources)
    _part_callbacks(app, sources)
    _routes(app, sources)
    return app


def _address_callbacks(app, sources) -> None:
    """An address opened or typed sets the controls; the error line and the friction's slider, in the browser."""
    app.clientside_callback(_ADDRESS_JS, Output("address", "data"), Input("url", "search"), State("knobs", "data"))
    app.clientside_callback(_ERROR_JS, Output("error", "children"), Input("err-knobs", "data"),
                            Input("err-input", "data"), Input("err-address", "data"), Input("err-view", "data"))
    app.clientside_callback(_FRICTION_MODE_JS, Output("mu-box", "style"), Output("mu-range-box", "style"),
                            Input("mu-mode", "value"))

    @app.callback(*[Output(i, p) for i, p in _CONTROLS], Output("err-address", "data"),
                  Output("part", "options", allow_duplicate=True), Input("address", "data"),
                  prevent_initial_call=True)
    def from_address(address):
        search = address[0] if address else ""
        return (*controls_from_query(search), part_options(sources, knobs_from_query_or_none(search)))


def knobs_from_query_or_none(search: str):
    """The knobs of an address, or None for a bad one (its line comes from :func:`controls_from_query`)."""
    try:
        return knobs_from_query(search or "")
    except FeederplanError:
        return None


def part_options(sources, knobs) -> list:
    """The Part dropdown's options: the parts the page offers, and the address's part when it is none of them.

    An address that names an unknown part (``?part=nonexistent``) keeps that name in the dropdown, the
    share link and the address, and the error line says what the page offers: it is not swapped for
    the default part without a word.
    """
    options = [{"label": b, "value": a} for a, b in sources.choices()]
    if knobs is not None and knobs.part not in {o["value"] for o in options}:
        options.append({"label": f"{knobs.part} (not found)", "value": knobs.part})
    return options


def controls_from_query(search: str) -> tuple:
    """The controls' values (:data:`_CONTROLS`' order) and the address's error line for a query string.

    A bad address gives the default knobs and the line the CLI would print for it.
    """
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
    return (k.part, k.model, mode, mu, mu_range, list(k.beta or (10, 75)), k.belt, k.tails or "auto", k.margin,
            k.tol, k.comtol,
            list(k.com) if k.com else None, [list(p) for p in k.poly] if k.poly else None, msg)


#: What the page's one callback answers: the knobs, the address, three error lines, :func:`render_view`'s
#: answer, whether the background poll may rest, and what the animation's autoplay needs.
_UPDATE_OUTPUTS = (("knobs", "data"), ("url", "search"), ("err-knobs", "data"), ("err-address", "data"),
                   ("err-input", "data"), *_VIEW_OUTPUTS, ("poll", "disabled"), ("plan-frames", "data"),
                   ("plan-box", "className"))
#: Of those, the ones other callbacks write too.
_SHARED = ("err-address.data", "err-input.data", "plan-box.className")
#: The Play button's input, as ``ctx.triggered`` names it.
_PLAY_INPUT = "plan-play.n_clicks"


def _answer(values: dict) -> tuple:
    """The update callback's outputs (:data:`_UPDATE_OUTPUTS`' order): ``values`` by ``"id.prop"``, else no_update."""
    return tuple(values.get(f"{i}.{p}", no_update) for i, p in _UPDATE_OUTPUTS)


def _update_callback(app, sources) -> None:
    """The one callback of a change of a control, of the open tab, or of Play.

    Play is an input of this callback rather than a callback of its own, so that a knob changed
    while the frames are on their way drops them (the page keeps only a callback's latest answer).
    """

    @app.callback(*[Output(i, p, allow_duplicate=f"{i}.{p}" in _SHARED) for i, p in _UPDATE_OUTPUTS],
                  *[Input(i, p) for i, p in _CONTROLS], Input("views-tab", "value"), Input("plan-play", "n_clicks"),
                  State("url", "search"), State("mu", "marks"), State("part-key", "data"), State("plan-key", "data"),
                  prevent_initial_call=True)
    def update(*args):
        values, (tab, n_play, search, marks_now, part_key, plan_key) = args[:len(_CONTROLS)], args[len(_CONTROLS):]
        triggered = [t["prop_id"] for t in ctx.triggered]
        if triggered == [_PLAY_INPUT]:
            return _answer({**play_view(sources, values, n_play), "plan-box.className": ""})
        return _answer({**update_view(sources, values, tab=tab, search=search, marks_now=marks_now,
                                      part_key=part_key, plan_key=plan_key, triggered=triggered),
                        "plan-box.className": ""})      # every answer ends the plan box's busy state

    app.clientside_callback(_AUTOPLAY_JS, Output("plan-started", "data"), Input("plan-frames", "data"),
                            prevent_initial_call=True)
    # the plan box is busy from the change of a control (or Play) until the answer, which clears it
    app.clientside_callback(_BUSY_JS, Output("plan-box", "className", allow_duplicate=True),
                            *[Input(i, p) for i, p in _CONTROLS], Input("plan-play", "n_clicks"),
                            prevent_initial_call=True)


def update_view(sources, values, *, tab=None, search=None, marks_now=None, part_key=None, plan_key=None,
                triggered=()) -> dict:
    """What the page's one callback answers for the controls' ``values`` (:data:`_CONTROLS`' order), by ``"id.prop"``.

    The knobs' query string, the address (when it changes and can be shared), the controls' error
    line, the address's and the input's error lines (cleared when a person changed one control:
    the address itself sets them all at once, and keeps its error), :func:`render_view`'s answer,
    and that the background poll is to run. Bad controls leave the views as they are and give
    the line the CLI would print.
    """
    by_hand = len(triggered) == 1 and triggered[0] != "views-tab.value"
    cleared = {"err-address.data": "", "err-input.data": ""} if by_hand else {}
    try:
        k = _knobs(*values)
    except FeederplanError as err:
        return {"err-knobs.data": compute.error_line(err), **cleared}
    q = query_from_knobs(k)
    out = dict(zip((f"{i}.{p}" for i, p in _VIEW_OUTPUTS),
                   render_view(sources, q, tab=tab, part_key=part_key, plan_key=plan_key)))
    if out["mu.marks"] is not no_update and _same_marks(out["mu.marks"], marks_now):
        out["mu.marks"] = out["mu-range.marks"] = no_update     # the slider is not drawn again when its marks stay
    if k.shareable and q != (search or ""):
        out["url.search"] = q
    return {**out, "knobs.data": q, "err-knobs.data": "", **cleared, "poll.disabled": False}


def play_view(sources, values, n_play) -> dict:
    """What Play answers, by ``"id.prop"``: the plan's whole animation, its key, the Play button hidden (the
    animation's own buttons take its place), and what the autoplay waits for (how many frames, how long each).

    Nothing when the controls are bad or there is no plan to animate (the page says why already).
    """
    from .figures import FRAME_MS

    try:
        q = query_from_knobs(_knobs(*values))
    except FeederplanError:
        return {}
    fig = plan_frames(sources, q)
    if fig is None:
        return {}
    return {"plan-graph.figure": fig, "plan-key.data": _frames_key(q), "plan-play.style": _HIDDEN,
            "plan-frames.data": {"n": len(fig["frames"]), "ms": FRAME_MS, "t": n_play}}


def _background_callback(app, sources) -> None:
    """The trade-off table and the CoM map, polled for until they are shown (then the poll rests)."""
    from . import figures

    @app.callback(Output("tradeoff", "children"), Output("com-map-graph", "figure"), Output("shown", "data"),
                  Output("poll", "disabled", allow_duplicate=True),
                  Input("poll", "n_intervals"), State("knobs", "data"), State("shown", "data"),
                  prevent_initial_call=True)
    def knobs_in_background(_n, query, shown):
        """The slow knobs, polled: a request that waited for them would hold back the page's next change."""
        if not query:
            return no_update, no_update, no_update, no_update
        if query == shown:
            return no_update, no_update, no_update, True
        try:
            k = knobs_from_query(query)
            t = compute.background_result(sources, k, "tradeoff")
            cmap = compute.background_result(sources, k, "com-map")
        except FeederplanError as err:
            line = compute.error_line(err)
            return html.Div(line, style={"color": "#cf222e"}), figures.for_page(_message_figure(line)), query, True
        if t is None or cmap is None:
            return no_update, no_update, no_update, no_update
        return tradeoff_table(t), figures.for_page(figures.com_map_figure(cmap, k.model)), query, True


def _part_callbacks(app, sources) -> None:
    """The centre of mass dragged or reset, the drawing canvas, the drawn outline, an upload, the downloads."""
    from . import figures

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


def _routes(app, sources) -> None:
    """``/api/plan.json`` and ``/download/<name>``: the page's query string, for scripts and for sharing."""
    server = app.server

    @server.route("/api/plan.json")
    def api_plan():
        from flask import Response, request

        try:
            k = knobs_from_query(request.query_string.decode())
            content, mime = downloadable(sources, k, "plan.json")
        except FeederplanError as err:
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


def render_view(sources, query: str, *, tab: str | None = None, part_key: str | None = None,
                plan_key: str | None = None) -> tuple:
    """What the page's views show for a query string: the server's whole work for one change of a knob.

    The six figures (part, the plan's first frame, PSD, vote curve, extended PSD, fence layout),
    the plan's length, "proved", the plan table, the slider marks (twice), the share link (twice),
    the share note, the error, the part figure's key, the plan picture's key and the Play
    button's style. With ``tab`` only that tab's figure is made (the other tabs' are
    ``no_update``: a tab draws its figure when it is opened). With ``part_key`` equal to the part
    figure's key the part is not sent again, and with ``plan_key`` equal to the plan picture's key
    (or to the key of the animation of the same knobs, Play having been pressed) neither is the
    plan's picture. The benchmark times this.
    """
    from . import figures

    none = figures.for_page(_message_figure(""))
    try:
        k = knobs_from_query(query or "")
        v = compute.view(sources, k)
        vote = _vote(v.part)
        mu_now = v.friction.mu_lo if not v.friction.is_range else (v.friction.mu_lo, v.friction.mu_hi)
        key = f"{k.part}|{k.poly}|{k.com}|{v.tolerance.com}|{v.tolerance.outline}"
        part_fig = no_update if key == part_key else sources.cache.get(
            ("part-figure", key), lambda: figures.for_page(figures.part_figure(
                v.part, com_tolerance=v.tolerance.com, symmetry=_planned_symmetry(v))))
        # the pictures of the part's curves depend on the part and the friction alone: kept per (part, friction)
        # (a model or a margin changed leaves them as they were)
        fr = (v.friction.mu_lo, v.friction.mu_hi)
        made = {
            "psd": (("psd-figure", key, fr[0]), lambda: figures.psd_figure(
                vote, v.friction.mu_lo, resolution_deg=PSD_RESOLUTION_DEG, as_dict=True)),
            "vote": (("vote-figure", key, fr), lambda: figures.vote_figure(vote, v.friction)),
            "epsd": (("epsd-figure", key, fr), lambda: figures.epsd_figure(vote, max(1.0, v.friction.mu_hi * 1.2),
                                                                           mu_now)),
            "layout": (None, lambda: (figures.layout_figure(v.plan) if v.plan is not None and v.plan.length > 0
                                      else _message_figure(v.error or "nothing to orient"))),
        }
        made = {t: (ck, lambda f=f: figures.for_page(f())) for t, (ck, f) in made.items()}
        tabs = {t: ((sources.cache.get(ck, f) if ck else f()) if tab is None or t == tab else no_update)
                for t, (ck, f) in made.items()}
        plan_fig, new_plan_key, play = _plan_picture(v, query_from_knobs(k), plan_key)
    except FeederplanError as err:
        return (none,) * 6 + ("", "", "", no_update, no_update, "", "", "", compute.error_line(err), None, None,
                              _HIDDEN)
    compute.knobs_shown(sources, k)     # the trade-off table and the CoM map: started by the poll once they stay
    marks = _marks(v.critical)
    share = query_from_knobs(k) if k.shareable else ""
    note = "" if k.shareable else ("an uploaded file cannot be shared by its address: share the file, or "
                                   "give it to `feederplan app` on the command line")
    return (part_fig, plan_fig, tabs["psd"], tabs["vote"], tabs["epsd"], tabs["layout"], v.length_text,
            "proved" if v.proved else "", v.table or (v.error or ""), marks, marks,
            share, share, note, v.error or "", key, new_plan_key, play)


def _planned_symmetry(v) -> int:
    """The symmetry the view's plans use: the planned part's of its tolerance class, as solve prints it."""
    if v.plan is not None:
        return v.plan.part.symmetry
    from ..geometry.tolerance import tolerant_part

    return tolerant_part(v.part, v.tolerance).part.symmetry


def _animated(v) -> bool:
    return v.plan is not None and v.plan.length > 0


def _frames_key(query: str) -> str:
    """The plan picture's key once the animation of ``query``'s knobs is on the page."""
    return "frames:" + (query or "")


def _plan_picture(v, query: str, plan_key):
    """(figure or no_update, its key, the Play button's style): the plan's first frame, or why there is none.

    The key is a digest of the picture, so a knob that leaves the plan's first frame as it was
    (the plan did not change) sends nothing; the animation of the same knobs stays.
    """
    from . import figures

    if plan_key == _frames_key(query):
        return no_update, no_update, no_update
    if _animated(v):
        fig = figures.for_page(figures.plan_animation(v.plan, _vote(v.plan.part), frames_per_step=FRAMES_PER_STEP,
                                                      as_dict=True, frames=False))
        play = {**_PLAY}
    else:
        fig = figures.for_page(_message_figure(v.error or "nothing to orient"))
        play = _HIDDEN
    key = hashlib.sha1(json.dumps(fig, sort_keys=True, default=str).encode()).hexdigest()
    return (no_update, key, no_update) if key == plan_key else (fig, key, play)


def plan_frames(sources, query: str):
    """The plan's whole animation for ``query`` (a dict with its frames), or None when there is no plan to animate.

    What Play fetches. Bad knobs give None as well: the page shows their line already.
    """
    from . import figures

    try:
        k = knobs_from_query(query or "")
        v = compute.view(sources, k)
    except FeederplanError:
        return None
    if not _animated(v):
        return None
    return sources.cache.get(("plan-frames", k), lambda: figures.for_page(figures.plan_animation(
        v.plan, _vote(v.plan.part), frames_per_step=FRAMES_PER_STEP, as_dict=True)))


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

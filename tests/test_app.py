"""The designer in the browser (feederplan.app): state, routes, a load test, and a real browser.

The browser tests drive Debian's chromium with Playwright (``executable_path``: Playwright's own
browsers cannot be downloaded here); they skip when either is missing. The server runs in a thread
on the loopback, on a free port.
"""

from __future__ import annotations

import json
import shutil
import threading
import urllib.error
import urllib.request
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

import pytest

pytest.importorskip("dash")
pytest.importorskip("plotly")

from shared import ROOT, bundled_part_file  # noqa: E402

from feederplan.app import compute, create_app  # noqa: E402
from feederplan.app.state import Knobs, knobs_from_query, query_from_knobs  # noqa: E402
from feederplan.errors import ConfigError, FeederplanError  # noqa: E402
from feederplan.mechanics.friction import Friction  # noqa: E402
from feederplan.planning.model import feeder_model  # noqa: E402
from feederplan.planning.solver import solve  # noqa: E402

DXF = ROOT / "configs" / "parts" / "bracket.dxf"


def _solve_text(name: str, model: str, mu) -> str:
    """What ``feederplan solve`` prints as the plan's length, by the library."""
    pf = bundled_part_file(name)
    fr = Friction(*mu) if isinstance(mu, tuple) else Friction(mu)
    plan = solve(pf.part, fr, pf.feeder.with_model(model), n_starts=1000, tolerance=pf.tolerance_class())
    return f"{plan.length} {feeder_model(model).noun(plan.length)}"


# --------------------------------------------------------------------------
# the knobs and the address


def test_query_round_trip():
    k = Knobs(part="l-bracket", model="conveyor", mu=(0.2, 0.4), beta=(10.0, 60.0), belt=120.0, tails="off",
              margin=2.0, tol=0.03, comtol=0.05, com=(12.0, 7.5))
    assert knobs_from_query(query_from_knobs(k)) == k
    drawn = Knobs(part="drawn", poly=((0.0, 0.0), (4.0, 0.0), (0.0, 3.0)), mu=0.3)
    assert knobs_from_query(query_from_knobs(drawn)) == drawn
    assert knobs_from_query("?poly=0,0;4,0;0,3").part == "drawn"


@pytest.mark.parametrize("query,key", [
    ("?mu=abc", "mu"), ("?mu=0.5:0.2", "mu"), ("?model=pushh", "model"), ("?beta=80:10", "beta"),
    ("?margin=50", "margin"), ("?part=../etc/passwd", "part"), ("?frction=0.3", "frction"),
    ("?poly=0,0;1,1", "poly"), ("?com=1", "com"), ("?belt=-3", "belt"), ("?tails=maybe", "tails")])
def test_bad_addresses_name_their_key(query, key):
    with pytest.raises(ConfigError, match=f"^{key}: "):
        knobs_from_query(query)


def test_sources_never_open_a_path_from_the_browser(tmp_path):
    src = compute.Sources()
    for part in ("../../etc/passwd", "/etc/passwd", "file:0", "upload:deadbeef", "l-brackett"):
        with pytest.raises(ConfigError, match="^part: "):
            src.part_file(Knobs(part=part))
    with pytest.raises(ConfigError, match="too large"):
        src.add_upload("big.yaml", b"x" * (compute.MAX_UPLOAD_BYTES + 1))
    with pytest.raises(ConfigError, match="expected a part file"):
        src.add_upload("notes.txt", b"hello")
    with pytest.raises(FeederplanError, match="^broken.yaml: "):
        src.add_upload("broken.yaml", b"outline: {polygon: [[0, 0], [1, 0]]}\n")


def test_the_bundled_parts_are_installed_with_the_package():
    """The designer's bundled parts are package data (any install has them); the checkout's configs/parts is them."""
    import fnmatch
    tomllib = pytest.importorskip("tomllib")
    from importlib import resources

    shipped = resources.files("feederplan") / "parts"
    names = sorted(p.name for p in Path(str(shipped)).iterdir())
    assert compute.BUNDLED_DIR == Path(str(shipped)).resolve()
    assert {f"{n}.yaml" for n in compute.bundled_names()} <= set(names)
    assert {"l-bracket.yaml", "rounded-rectangle.yaml", "bracket.dxf", "cam.svg"} <= set(names)
    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["feederplan"]
    assert all(any(fnmatch.fnmatch(f"parts/{n}", g) for g in globs) for n in names)       # every file goes in a wheel
    assert sorted(p.name for p in (ROOT / "configs" / "parts").iterdir()) == names


def test_view_is_what_solve_prints():
    src = compute.Sources()
    for model in ("push", "conveyor", "squeeze", "push-grasp"):
        v = compute.view(src, Knobs(part="l-bracket", model=model, mu=0.3))
        assert v.length_text == _solve_text("l-bracket", model, 0.3) and v.proved
    v = compute.view(src, Knobs(part="rectangle", model="push", mu=0.3, margin=30.0))
    assert v.plan is None and v.error.startswith("feederplan: no plan: ") and v.length_text == "no plan"


def test_a_dead_background_worker_is_a_line_and_then_replaced():
    import os
    import time

    src = compute.Sources()
    k = Knobs(part="l-bracket", model="push", mu=0.3)
    compute._submit(os._exit, 1)            # the worker process dies, with the table's job queued behind
    compute.start_background(src, k)
    deadline = time.monotonic() + 120
    with pytest.raises(FeederplanError, match="^tradeoff: the background worker process stopped"):
        while time.monotonic() < deadline and compute.background_result(src, k, "tradeoff") is None:
            time.sleep(0.05)
    with pytest.raises(FeederplanError, match="stopped"):        # not tried again for those knobs
        compute.background_result(src, k, "tradeoff")
    k2, t = k.with_(mu=0.4), None            # the next knobs get a new worker, and their table
    while time.monotonic() < deadline and (t := compute.background_result(src, k2, "tradeoff")) is None:
        time.sleep(0.05)
    assert t is not None and t.rows


def test_background_work_waits_until_the_knobs_stay(monkeypatch):
    """Knobs the page has just shown start no background work until they have stayed BACKGROUND_AFTER_S; then
    the poll starts it, and knobs the page never showed (the API, a study) start at once."""
    clock = [1000.0]
    monkeypatch.setattr(compute.time, "monotonic", lambda: clock[0])
    started = []
    monkeypatch.setattr(compute, "start_background", lambda src, k: started.append(k))
    src = compute.Sources()
    k = Knobs(part="l-bracket", model="push", mu=0.3)
    compute.knobs_shown(src, k)
    clock[0] += 0.9 * compute.BACKGROUND_AFTER_S             # a slider still moving: nothing starts
    assert compute.background_result(src, k, "tradeoff") is None and started == []
    compute.knobs_shown(src, k)                                # shown again: the wait starts again
    clock[0] += 0.9 * compute.BACKGROUND_AFTER_S
    assert compute.background_result(src, k, "com-map") is None and started == []
    clock[0] += 0.2 * compute.BACKGROUND_AFTER_S             # it stayed: the poll starts it
    assert compute.background_result(src, k, "tradeoff") is None and started == [k]
    other = k.with_(mu=0.5)                                    # never shown on the page
    assert compute.background_result(src, other, "tradeoff") is None and started == [k, other]


def test_a_request_while_the_server_shuts_down_is_a_line(monkeypatch):
    """After the worker pool has been shut down (the interpreter exiting), a plan's request still gets its
    plan, and the background work a line instead of a traceback."""
    from concurrent.futures import ProcessPoolExecutor

    stopped = ProcessPoolExecutor(max_workers=1)
    stopped.shutdown()
    monkeypatch.setattr(compute, "_POOL", stopped)
    with pytest.raises(FeederplanError, match="^the server is shutting down"):
        compute._submit(len, ())
    src = compute.Sources()
    k = Knobs(part="l-bracket", model="push", mu=0.3)
    compute.start_background(src, k)
    with pytest.raises(FeederplanError, match="^the server is shutting down"):
        compute.background_result(src, k, "tradeoff")
    assert compute.view(src, k).length_text == _solve_text("l-bracket", "push", 0.3)


# --------------------------------------------------------------------------
# the routes and a load test


@pytest.fixture(scope="module")
def server():
    """The app on a free loopback port, in a thread: its base URL."""
    from werkzeug.serving import make_server

    app = create_app([DXF])
    srv = make_server("127.0.0.1", 0, app.server, threaded=True)
    t = threading.Thread(target=srv.serve_forever, daemon=True)
    t.start()
    yield f"http://127.0.0.1:{srv.server_port}"
    srv.shutdown()


def _get(url):
    try:
        with urllib.request.urlopen(url, timeout=60) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as err:
        return err.code, err.read()


def test_the_tails_knob_is_solves(server):
    """Left to the part file, tails where a design with them exists (solve's default); off, straight fences;
    on, tails or the one-line error solve gives."""
    pf = bundled_part_file("right-triangle")
    for tails, flag in ((None, None), ("off", False), ("on", True)):
        q = "" if tails is None else f"&tails={tails}"
        status, body = _get(f"{server}/api/plan.json?part=right-triangle&model=conveyor&mu=0.3{q}")
        spec = pf.feeder.with_model("conveyor") if flag is None else replace(pf.feeder.with_model("conveyor"), tails=flag)
        assert status == 200, body
        d = json.loads(body)
        plan = solve(pf.part, Friction(0.3), spec, n_starts=1000, tolerance=pf.tolerance_class())
        assert d["length"] == plan.length
        assert [bool(s.get("tail")) for s in d["steps"]] == [st.tail for st in plan.steps]
    assert [bool(s.get("tail")) for s in d["steps"]] == [True] * 3     # at 0.3 the tailed design is a staircase
    status, body = _get(f"{server}/api/plan.json?part=right-triangle&model=conveyor&tails=maybe")
    assert status == 422 and json.loads(body)["error"] == "feederplan: error: tails: expected on or off, got 'maybe'"


def test_plan_route_and_downloads(server):
    status, body = _get(f"{server}/api/plan.json?part=l-bracket&model=push&mu=0.3")
    assert status == 200
    d = json.loads(body)
    assert f"{d['length']} pushes" == _solve_text("l-bracket", "push", 0.3)
    status, body = _get(f"{server}/api/plan.json?part=l-bracket&mu=abc")
    assert status == 422 and json.loads(body)["error"].startswith("feederplan: error: mu: ")
    status, body = _get(f"{server}/download/layout.dxf?part=l-bracket&model=conveyor&mu=0.3")
    assert status == 200 and b"SECTION" in body
    status, body = _get(f"{server}/download/layout.svg?part=l-bracket&model=conveyor&mu=0.3")
    assert status == 200 and body.lstrip().startswith(b"<?xml")
    status, body = _get(f"{server}/download/part.yaml?part=file:0")
    assert status == 200 and b"outline:" in body
    status, _ = _get(f"{server}/download/secrets.txt?part=l-bracket")
    assert status == 404


def test_fifty_concurrent_plans_are_all_right(server):
    cases = [("l-bracket", "push", 0.3), ("l-bracket", "conveyor", 0.3), ("rectangle", "push", 0.6),
             ("thin-l", "push", 0.2), ("trapezoid", "conveyor", 0.1)]
    want = {c: _solve_text(*c) for c in cases}
    jobs = [cases[k % len(cases)] for k in range(50)]

    def ask(c):
        status, body = _get(f"{server}/api/plan.json?part={c[0]}&model={c[1]}&mu={c[2]}")
        d = json.loads(body)
        return c, status, f"{d['length']} {feeder_model(c[1]).noun(d['length'])}"

    with ThreadPoolExecutor(max_workers=50) as pool:
        answers = list(pool.map(ask, jobs))
    assert all(status == 200 and text == want[c] for c, status, text in answers)
    assert _get(f"{server}/api/plan.json?part=hexagon&mu=0.1")[0] == 200      # still serving


# --------------------------------------------------------------------------
# a real browser


@pytest.fixture(scope="module")
def page(server):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        pytest.skip("no chromium (apt-get install -y chromium)")
    sync = pytest.importorskip("playwright.sync_api")
    with sync.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox", "--disable-gpu"])
        pg = browser.new_page(viewport={"width": 1500, "height": 1100})
        pg.set_default_timeout(60_000)
        yield pg
        browser.close()


def _length(pg, want=None):
    """The page's plan length once it is shown (and equals ``want`` when given)."""
    loc = pg.locator("#plan-length")
    if want is not None:
        loc.filter(has_text=want).wait_for()
    else:
        pg.wait_for_function("document.querySelector('#plan-length') && "
                             "document.querySelector('#plan-length').innerText.length > 0")
    return loc.inner_text()


def test_a_bundled_part_and_the_friction(server, page):
    page.goto(f"{server}/?part=l-bracket&model=push&mu=0.3")
    assert _length(page, _solve_text("l-bracket", "push", 0.3)) == _solve_text("l-bracket", "push", 0.3)
    assert page.locator("#plan-proved").inner_text() == "proved"
    # move the friction: type into the slider's box, as a person can
    want = _solve_text("l-bracket", "push", 0.9)
    assert want != _solve_text("l-bracket", "push", 0.3)
    box = page.locator("#mu-box input").first
    box.fill("0.9")
    box.press("Enter")
    box.blur()
    assert _length(page, want) == want
    assert "mu=0.9" in page.url


def test_dragging_the_friction_slider(server, page):
    """The slider's thumb dragged with the mouse and let go: the plan is solve's for the value it shows."""
    page.goto(f"{server}/?part=l-bracket&model=push&mu=0.3")
    _length(page, _solve_text("l-bracket", "push", 0.3))
    track = page.locator("#mu .dash-slider-track").bounding_box()
    thumb = page.locator("#mu .dash-slider-thumb").bounding_box()
    page.mouse.move(thumb["x"] + thumb["width"] / 2, thumb["y"] + thumb["height"] / 2)
    page.mouse.down()
    page.mouse.move(track["x"] + 0.45 * track["width"], track["y"] + track["height"] / 2, steps=5)
    page.mouse.up()
    page.wait_for_function("!document.querySelector('#share').getAttribute('href').includes('mu=0.3&') && "
                           "!document.querySelector('#share').getAttribute('href').endsWith('mu=0.3')")
    mu = float(page.locator("#mu .dash-slider-thumb").get_attribute("aria-valuenow"))
    assert 0.7 < mu < 1.1                       # about 0.45 of the track's 0 to 2
    want = _solve_text("l-bracket", "push", mu)
    assert _length(page, want) == want
    assert f"mu={mu:g}" in page.locator("#share").get_attribute("href") and f"mu={mu:g}" in page.url


_PLAN_GD = "document.querySelector('#plan-graph .js-plotly-plot')"


def _frames_on_page(pg) -> int:
    """How many animation frames the plan's graph holds."""
    return pg.evaluate(f"({_PLAN_GD}._transitionData || {{}})._frames?.length ?? 0")


def _type_friction(pg, mu: str) -> None:
    box = pg.locator("#mu-box input").first
    box.fill(mu)
    box.press("Enter")
    box.blur()


def test_a_knob_change_is_one_round_trip(server, page):
    page.goto(f"{server}/?part=l-bracket&model=push&mu=0.3")
    _length(page, _solve_text("l-bracket", "push", 0.3))
    seen = []
    page.on("response", lambda r: seen.append(r) if "_dash-update-component" in r.url else None)
    want = _solve_text("l-bracket", "push", 0.9)
    _type_friction(page, "0.9")
    _length(page, want)
    page.wait_for_timeout(300)
    page.remove_listener("response", seen.append)
    by_mu = [r for r in seen if "mu.value" in r.request.post_data_json.get("changedPropIds", [])]
    assert len(by_mu) == 1          # one request for the change: the knobs, the address and the views
    answer = by_mu[0].json()["response"]
    assert "mu=0.9" in answer["url"]["search"] and answer["knobs"]["data"] == answer["url"]["search"]
    assert answer["plan-length"]["children"] == want and answer["err-knobs"]["data"] == ""
    assert answer["plan-graph"]["figure"]["frames"] == []         # the animation's frames wait for Play
    assert "mu=0.9" in page.url


def test_play_fetches_the_frames_and_the_animation_runs(server, page):
    from feederplan.app import figures
    from feederplan.app.page import FRAMES_PER_STEP
    from feederplan.mechanics.vote import vote_curve

    page.goto(f"{server}/?part=l-bracket&model=conveyor&mu=0.3")
    _length(page, _solve_text("l-bracket", "conveyor", 0.3))
    plan = compute.view(compute.Sources(), Knobs(part="l-bracket", model="conveyor", mu=0.3)).plan
    want = figures.plan_animation(plan, vote_curve(plan.part), frames_per_step=FRAMES_PER_STEP, as_dict=True)
    # before Play: the first frame, exactly, and no frames
    part = page.evaluate(f"[{_PLAN_GD}.data[2].x, {_PLAN_GD}.data[2].y]")
    first = want["frames"][0]["data"][2]
    assert part[0] == pytest.approx(first["x"]) and part[1] == pytest.approx(first["y"])
    assert _frames_on_page(page) == 0 and page.locator("#plan-play").is_visible()
    page.locator("#plan-play").click()
    page.wait_for_function(f"({_PLAN_GD}._transitionData || {{}})._frames?.length === {len(want['frames'])}")
    page.wait_for_function(f"parseInt(({_PLAN_GD}._transitionData._currentFrame || {{name: 'frame 0'}}).name"
                           ".split(' ')[1]) >= 3")          # the animation runs
    assert not page.locator("#plan-play").is_visible()
    assert page.locator("#plan-graph .updatemenu-button").count() == 2      # its own Play and Pause
    # a knob change: the new plan's first frame, the frames dropped, Play back
    _type_friction(page, "0.5")
    _length(page, _solve_text("l-bracket", "conveyor", 0.5))
    page.locator("#plan-play").wait_for()
    assert _frames_on_page(page) == 0


#: In the page: the answers of the page's callbacks held back, the one of a change of the friction to MU by
#: HOLD[MU] ms (others by HOLD.other), so that what the page shows meanwhile is seen however fast the machine is.
#: A request the page aborts meanwhile (Dash aborts the one of a change overtaken by a newer one) fails as it
#: would have: an answer held past its abort would be an answer the page never gets from a slow server.
_HOLD_JS = """(hold) => {
    window.__fetch = window.__fetch || window.fetch;
    window.fetch = (url, opts) => window.__fetch(url, opts).then(r => {
        if (!String(url).includes('_dash-update')) { return r; }
        const body = JSON.parse(opts.body);
        const mu = (body.inputs || []).find(i => i.id === 'mu' && i.property === 'value');
        const ms = (mu && hold[String(mu.value)]) || hold.other || 0;
        const signal = opts && opts.signal;
        return new Promise((done, fail) => {
            const aborted = () => fail(new DOMException('The request was aborted', 'AbortError'));
            if (signal && signal.aborted) { aborted(); return; }
            const t = setTimeout(() => done(r), ms);
            if (signal) { signal.addEventListener('abort', () => { clearTimeout(t); aborted(); }); }
        });
    });
}"""


def _release(pg):
    pg.evaluate("() => { if (window.__fetch) { window.fetch = window.__fetch; } }")


def test_the_plan_box_is_busy_while_its_answer_is_pending(server, page):
    # a curved part: its plan takes about a second, and its answer is held back a second more
    page.goto(f"{server}/?part=rounded-rectangle&model=push&mu=0.3")
    _length(page, _solve_text("rounded-rectangle", "push", 0.3))
    box, busy = page.locator("#plan-box"), page.locator("#plan-busy")
    page.locator("#plan-box:not(.computing)").wait_for()
    assert busy.is_hidden()
    page.evaluate(_HOLD_JS, {"0.8": 1000})
    try:
        _type_friction(page, "0.8")
        page.locator("#plan-box.computing").wait_for()          # at once, in the browser
        busy.wait_for(state="visible")                          # "computing…", once the wait passes the delay
        assert busy.inner_text() == "computing…"
        want = _solve_text("rounded-rectangle", "push", 0.8)
        assert _length(page, want) == want
        page.locator("#plan-box:not(.computing)").wait_for()    # the answer clears it
        busy.wait_for(state="hidden")
        assert "computing" not in (box.get_attribute("class") or "")
    finally:
        _release(page)


def test_the_plan_box_stays_busy_until_the_latest_answer(server, page):
    # two changes in a row on a curved part, the first one's answer held back 1.5 s (a repeated class
    # check is fast now): the page drops that answer, so the box stays busy from the first change until
    # the second one's plan is shown
    page.goto(f"{server}/?part=rounded-rectangle&model=push&mu=0.3")
    _length(page, _solve_text("rounded-rectangle", "push", 0.3))
    page.locator("#plan-box:not(.computing)").wait_for()
    page.evaluate("""() => {
        window.__seen = [];
        const box = document.querySelector('#plan-box');
        new MutationObserver(() => window.__seen.push([box.className, document.querySelector('#share').innerText]))
            .observe(box, {attributes: true, attributeFilter: ['class']});
    }""")
    page.evaluate(_HOLD_JS, {"0.61": 1500})
    try:
        _type_friction(page, "0.61")
        page.locator("#plan-box.computing").wait_for()
        page.wait_for_timeout(150)
        _type_friction(page, "0.42")
        want = _solve_text("rounded-rectangle", "push", 0.42)
        assert _length(page, want) == want
        page.locator("#plan-box:not(.computing)").wait_for()
        page.wait_for_timeout(1600)             # past the held answer: it must not show the first change's plan
    finally:
        _release(page)
    seen = page.evaluate("() => window.__seen")
    cleared = [share for cls, share in seen if "computing" not in cls]       # the address shown when it cleared
    assert cleared and all("mu=0.42" in q for q in cleared)     # never idle with the first change's plan shown
    assert "mu=0.42" in page.url
    assert page.locator("#mu-box input").first.input_value() == "0.42"


def test_switch_models(server, page):
    page.goto(f"{server}/?part=l-bracket&model=push&mu=0.3")
    _length(page, _solve_text("l-bracket", "push", 0.3))
    page.get_by_label("conveyor").check()
    want = _solve_text("l-bracket", "conveyor", 0.3)
    assert _length(page, want) == want and "fences" in want
    assert "model=conveyor" in page.url


def test_the_fence_ends_knob(server, page):
    page.goto(f"{server}/?part=right-triangle&model=conveyor&mu=0.3")
    tailed = _solve_text("right-triangle", "conveyor", 0.3)
    assert _length(page, tailed) == tailed == "3 fences"        # a staircase of tailed fences
    page.get_by_label("straight").check()
    assert _length(page, "4 fences") == "4 fences"              # solve --no-tails
    assert "tails=off" in page.url
    page.get_by_label("tails where possible").check()
    assert _length(page, tailed) == tailed and "tails=" not in page.url


def test_upload_a_dxf_and_a_broken_file(server, page, tmp_path):
    page.goto(f"{server}/?part=rectangle&model=push&mu=0.3")
    _length(page)
    page.locator("#upload input[type=file]").set_input_files(str(DXF))
    page.locator("#share-note").filter(has_text="cannot be shared").wait_for()
    from feederplan.readwrite.config import load_part_file
    pf = load_part_file(DXF)
    plan = solve(pf.part, Friction(0.3), pf.feeder, n_starts=1000, tolerance=pf.tolerance_class())
    assert _length(page, f"{plan.length} pushes") == f"{plan.length} pushes"
    broken = tmp_path / "broken.yaml"
    broken.write_text("outline:\n  polygon: [[0, 0], [1, 0]]\n")
    page.locator("#upload input[type=file]").set_input_files(str(broken))
    err = page.locator("#error")
    err.filter(has_text="broken.yaml").wait_for()
    assert err.inner_text().startswith("feederplan: error: broken.yaml: ") and "\n" not in err.inner_text()
    assert _get(f"{server}/api/plan.json?part=rectangle&mu=0.3")[0] == 200       # still serving


def test_a_shared_address_gives_the_same_view(server, page):
    page.goto(f"{server}/?part=thin-l&model=conveyor&mu=0.2:0.4")
    text = _length(page, _solve_text("thin-l", "conveyor", (0.2, 0.4)))
    share = page.locator("#share").get_attribute("href")
    assert share.startswith("?") and "mu=0.2:0.4" in share
    page.goto(f"{server}/{share}")
    assert _length(page, text) == text
    assert page.locator("#mu-range-box").is_visible()


def test_screenshot_for_the_readme(server, page, tmp_path):
    """The README's picture: ``FEEDERPLAN_SCREENSHOT=docs/app.png pytest tests/test_app.py -k screenshot``."""
    import os

    page.goto(f"{server}/?part=l-bracket&model=conveyor&mu=0.3")
    _length(page, _solve_text("l-bracket", "conveyor", 0.3))
    page.locator("#tradeoff-table").wait_for()
    page.wait_for_timeout(500)
    out = Path(os.environ.get("FEEDERPLAN_SCREENSHOT") or tmp_path / "app.png")
    page.screenshot(path=str(out), full_page=False)
    assert out.stat().st_size > 10_000


def test_bad_input_in_the_page_shows_the_cli_line(server, page):
    # a self-intersecting drawn outline (a bow tie), an address with a bad value, an impossible fence range
    page.goto(f"{server}/?poly=0,0;10,10;10,0;0,10&mu=0.3")
    err = page.locator("#error")
    err.filter(has_text="feederplan: error:").wait_for()
    assert "self-intersect" in err.inner_text() or "simple" in err.inner_text()
    page.goto(f"{server}/?part=l-bracket&mu=0.3&margin=abc")
    page.locator("#error").filter(has_text="margin: expected").wait_for()
    page.goto(f"{server}/?part=l-bracket&model=conveyor&mu=1.5&beta=70:80")
    page.locator("#error").filter(has_text="beta_deg").wait_for()
    assert page.locator("#plan-length").inner_text() == "no plan"
    assert _get(f"{server}/api/plan.json?part=l-bracket&mu=0.3")[0] == 200      # still serving


@pytest.mark.parametrize("query", ["?part=nonexistent", "?part=nonexistent&model=conveyor&mu=0.3"])
def test_an_unknown_part_in_the_address_is_one_line_and_kept(server, page, query):
    """``?part=nonexistent``: one red line naming the bundled parts, the dropdown and the share link keep the
    address's part (not the L-bracket, drawn without a word)."""
    page.goto(f"{server}/{query}")
    err = page.locator("#error")
    err.filter(has_text="nonexistent").wait_for()
    line = err.inner_text()
    assert line.startswith("feederplan: error: part: expected a bundled part (") and "\n" not in line
    assert line.endswith("got 'nonexistent'")
    assert page.locator("#part").inner_text().strip().startswith("nonexistent")
    assert "part=nonexistent" in page.url
    page.wait_for_timeout(300)
    assert "l-bracket" not in (page.locator("#share").get_attribute("href") or "")
    assert page.locator("#plan-length").inner_text() in ("", "no plan")
    assert err.evaluate("e => getComputedStyle(e).color") == "rgb(207, 34, 46)"      # the red of every error line
    if "model=conveyor" in query:
        assert page.get_by_label("conveyor").is_checked()


_TEXT_WIDTH_JS = """e => {
    const c = document.createElement("canvas").getContext("2d");
    const s = getComputedStyle(e);
    c.font = `${s.fontStyle} ${s.fontWeight} ${s.fontSize} ${s.fontFamily}`;
    const pad = parseFloat(s.paddingLeft) + parseFloat(s.paddingRight);
    return [c.measureText(e.placeholder).width, e.clientWidth - pad];
}"""

#: For each row of the trade-off table: the gaps (px) between the text of neighbouring cells.
_CELL_GAPS_JS = """t => [...t.rows].map(row => {
    const boxes = [...row.cells].filter(c => c.textContent.trim()).map(c => {
        const r = document.createRange(); r.selectNodeContents(c); return r.getBoundingClientRect();
    });
    return boxes.slice(1).map((b, i) => b.left - boxes[i].right);
})"""


def _boxes_overlap(a, b) -> bool:
    return (a["x"] < b["x"] + b["width"] and b["x"] < a["x"] + a["width"]
            and a["y"] < b["y"] + b["height"] and b["y"] < a["y"] + a["height"])


@pytest.mark.parametrize("width", [1500, 1200])
def test_screenshot_placeholders_plan_text_and_tradeoff_table(server, page, tmp_path, width):
    """What the page shows is whole: the number boxes' placeholders ("default", "file's") fit between their
    - and + buttons, the plan text wraps instead of scrolling, the trade-off table's cells have room between
    them ("critical, range" then "2.08"), and the Play button stands clear of the plan picture's x-axis title,
    before Play and after (Plotly's own buttons). The screenshot is saved (FEEDERPLAN_SCREENSHOT_DIR, else
    pytest's tmp_path) to be looked at."""
    import os

    page.set_viewport_size({"width": width, "height": 1100})
    try:
        page.goto(f"{server}/?part=l-bracket&model=conveyor&mu=0.3")
        _length(page, _solve_text("l-bracket", "conveyor", 0.3))
        page.locator("#tradeoff-table").wait_for()
        page.wait_for_timeout(500)
        for box in ("belt", "tol", "comtol"):
            text, room = page.locator(f"#{box}").evaluate(_TEXT_WIDTH_JS)
            assert text <= room, (box, text, room)
        plan_text = page.locator("#plan-table")
        assert plan_text.evaluate("e => e.scrollWidth <= e.clientWidth"), "the plan text scrolls sideways"
        gaps = page.locator("#tradeoff-table").evaluate(_CELL_GAPS_JS)
        assert gaps and all(g >= 8 for row in gaps for g in row), gaps
        import re

        # a "limited by" cell ("critical, range", "margin, range", ...) stands apart from the next cell
        kinds = "(critical|range|margin|cone|belt)"
        assert re.search(f"{kinds}, {kinds}\t", page.locator("#tradeoff-table").inner_text())
        assert page.locator("#tradeoff").evaluate(
            "e => e.querySelector('table').getBoundingClientRect().right <= e.getBoundingClientRect().right")
        title = page.locator("#plan-graph .xtitle").bounding_box()
        play = page.locator("#plan-play")
        assert play.is_visible() and not _boxes_overlap(play.bounding_box(), title)
        out_dir = Path(os.environ.get("FEEDERPLAN_SCREENSHOT_DIR") or tmp_path)
        page.screenshot(path=str(out_dir / f"app-{width}.png"), full_page=True)
        play.click()
        page.locator("#plan-graph .updatemenu-button").first.wait_for()
        page.wait_for_timeout(300)
        title = page.locator("#plan-graph .xtitle").bounding_box()
        for button in page.locator("#plan-graph .updatemenu-button").all():
            assert not _boxes_overlap(button.bounding_box(), title)
        slider = page.locator("#plan-graph .slider-container").bounding_box()
        assert not _boxes_overlap(slider, title)
        page.locator("#plan-box").screenshot(path=str(out_dir / f"plan-box-{width}.png"))
    finally:
        page.set_viewport_size({"width": 1500, "height": 1100})

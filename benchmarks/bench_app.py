"""Speed of the designer in the browser (prints it; asserts nothing).

Run:  python benchmarks/bench_app.py [--browser] [--steps 12]
      python benchmarks/bench_app.py --every-part [--steps 12]

1. Server side: the whole work of one change of a knob (``feederplan.app.page.render_view``: the
   plan as ``solve`` computes it, with its proof and a 2000-start re-simulation, the part, the
   plan's first frame and the open tab's figure), for friction values the cache has not seen, on a
   bundled polygon part (the L-bracket, push and conveyor) and a curved one (the rounded
   rectangle). The aims (issue "An interactive designer"): 300 ms for a polygon, 1.5 s for a curved
   part. The animation's frames (made when Play is pressed), the friction trade-off table and the
   CoM map (computed in the background) are timed too.
2. With ``--browser``: in Debian's chromium driven by Playwright, with the server on the loopback,
   the time from opening an address to the plan's length on the page; from a new friction, typed
   into the slider's box (Enter) or set by dragging the slider's thumb (let go), to the answer on
   the page (the plan's table and share link), and to the pictures drawn (no output of a callback
   still loading, no graph still plotting, then two animation frames of the browser), on the
   L-bracket; typed again with 1.5 s between the values, so that the trade-off table and the CoM
   map of each are made (in the worker process) and drawn meanwhile; the same on the curved part;
   and from pressing Play to the animation running. Times start at the user's action as the page
   stamps it (the key press's or the pointer release's event time); the time from the test
   driver's first call, which adds Playwright's own round trips (30 to 80 ms), is printed beside
   them.
3. With ``--every-part`` (alone): the slider dragged on every bundled polygon part, for each
   model, to the pictures drawn.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)

from feederplan.app import compute
from feederplan.app.page import render_view

#: In the page: resolves once no callback output is loading, no graph is plotting, and the browser has painted.
SETTLED_JS = """async () => {
    const busy = () => document.querySelector('[data-dash-is-loading="true"], .dash-graph--pending');
    while (busy()) { await new Promise(r => setTimeout(r, 5)); }
    await new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)));
}"""


def _ms(times) -> str:
    return f"median {statistics.median(times) * 1e3:.0f} ms, max {max(times) * 1e3:.0f} ms"


def server_side(steps: int) -> None:
    src = compute.Sources()
    print("server side, one knob change (plan, proof, 2000-start re-simulation, the part, the plan's first frame "
          "and the open tab's figure):")
    for part, model, top in (("l-bracket", "push", 1.2), ("l-bracket", "conveyor", 1.0),
                             ("rounded-rectangle", "push", 1.2), ("rounded-rectangle", "conveyor", 1.0)):
        # the part's first view (its file read, its vote curve and tolerance class made, as when a page
        # opens it), then new friction values: the slider moved
        t = time.perf_counter()
        render_view(src, f"?part={part}&model={model}&mu=0.3", tab="psd")
        first = time.perf_counter() - t
        times = []
        for k in range(steps):
            mu = round(0.013 + top * k / steps, 4)      # values the cache has not seen
            t = time.perf_counter()
            out = render_view(src, f"?part={part}&model={model}&mu={mu}", tab="psd")
            times.append(time.perf_counter() - t)
        aim = 1.5 if "rounded" in part else 0.3
        print(f"  {part:<18} {model:<9} {_ms(times)} over {steps} new friction values (aim <= {aim * 1e3:.0f} ms); "
              f"last: {out[6]}; the first view of the part and model: {first * 1e3:.0f} ms")
        t = time.perf_counter()
        render_view(src, f"?part={part}&model={model}&mu={mu}", tab="psd")
        print(f"  {'':<18} {'':<9} the same again (cached): {(time.perf_counter() - t) * 1e3:.1f} ms")
        _time_frames(src, f"?part={part}&model={model}&mu={mu}")
    from feederplan.app.state import knobs_from_query
    for q in ("?part=l-bracket&model=push&mu=0.3", "?part=l-bracket&model=conveyor&mu=0.3"):
        k = knobs_from_query(q)
        t = time.perf_counter()
        compute.tradeoff_view(src, k)
        t1 = time.perf_counter()
        compute.com_map_view(src, k)
        t2 = time.perf_counter()
        print(f"  in the background (a worker process; polled by the page) {q}: trade-off table {t1 - t:.2f} s, "
              f"CoM map (16 x 16) {t2 - t1:.2f} s")


def _time_frames(src, query: str) -> None:
    """The animation's frames, as Play asks for them (the page of an older checkout has no Play: skipped)."""
    from feederplan.app import page

    if not hasattr(page, "plan_frames"):
        return
    t = time.perf_counter()
    fig = page.plan_frames(src, query)
    if fig is not None:
        print(f"  {'':<18} {'':<9} Play, the animation's {len(fig['frames'])} frames: "
              f"{(time.perf_counter() - t) * 1e3:.0f} ms")


#: In the page: note the time stamp of the next Enter key press and of the next pointer release, as the
#: browser stamps those events (the same clock as ``performance.now()``).
WATCH_JS = """() => {
    window.__fp = {};
    for (const [type, key] of [["keydown", "key"], ["pointerup", "up"]]) {
        document.addEventListener(type, e => {
            if (type === "pointerup" || e.key === "Enter") { window.__fp[key] = e.timeStamp; }
        }, {capture: true, once: type === "pointerup"});
    }
}"""
#: In the page: resolves once the share link (the answer's query string) differs from ``before``.
ANSWERED_JS = "(before) => document.querySelector('#share').getAttribute('href') !== before"


def _timed(page, act, stamp: str) -> tuple:
    """(ms from the user's action to the answer on the page, ms to the pictures drawn, ms from the driver's call)
    for ``act()``, an action stamped by the page as ``stamp`` (``"key"`` or ``"up"``)."""
    before = page.locator("#share").get_attribute("href")
    page.evaluate(WATCH_JS)
    t = time.perf_counter()
    act()
    page.wait_for_function(ANSWERED_JS, arg=before, polling="raf")
    answered = page.evaluate("performance.now()")
    page.evaluate(SETTLED_JS)
    drawn = page.evaluate("performance.now()")
    driver = time.perf_counter() - t
    t0 = page.evaluate(f"window.__fp.{stamp}")
    return (answered - t0) / 1e3, (drawn - t0) / 1e3, driver


def _type_friction(page, mu: str) -> tuple:
    """:func:`_timed` for typing ``mu`` into the slider's box and pressing Enter."""
    box = page.locator("#mu-box input").first

    def act():
        box.fill(mu)
        box.press("Enter")
        box.blur()
    return _timed(page, act, "key")


def _drag_slider(page, fraction: float) -> tuple:
    """:func:`_timed` for dragging the friction slider's thumb to ``fraction`` of its track and letting go."""
    track = page.locator("#mu .dash-slider-track").bounding_box()
    thumb = page.locator("#mu .dash-slider-thumb").bounding_box()

    def act():
        page.mouse.move(thumb["x"] + thumb["width"] / 2, thumb["y"] + thumb["height"] / 2)
        page.mouse.down()
        x = track["x"] + fraction * track["width"]
        page.mouse.move(x, track["y"] + track["height"] / 2, steps=4)
        page.mouse.up()
    return _timed(page, act, "up")


def _report(what: str, runs: list) -> None:
    answered, drawn, driver = zip(*runs)
    print(f"browser: {what}, over {len(runs)} values: to the new plan on the page {_ms(answered)}; "
          f"to the pictures drawn {_ms(drawn)}, 90th percentile {_p90(drawn)}  "
          f"[from the test driver's first call: {_ms(driver)}]")


def _background_shown(page) -> None:
    """Wait for the first address's trade-off table and CoM map (the worker idle again), then for the page to settle.

    The runs of new frictions that follow time the slider alone; the run with pauses times it with the
    worker busy."""
    page.wait_for_function("document.querySelector('#tradeoff table') !== null || "
                           "document.querySelector('#tradeoff').innerText.length > 0", timeout=300_000)
    page.evaluate(SETTLED_JS)


def _p90(times) -> str:
    return f"{sorted(times)[int(0.9 * (len(times) - 1))] * 1e3:.0f} ms"


def _frictions(page, part: str, steps: int, top: float, pause: float = 0.0) -> None:
    runs = []
    for k in range(steps):
        time.sleep(pause)
        runs.append(_type_friction(page, f"{0.05 + top * k / steps:.3f}"))
    _report(f"a new friction typed ({part}, push{f', {pause:g} s after the last' if pause else ''})", runs)


def _slider(page, part: str, steps: int) -> None:
    # places on the track (mu from 0 to 2) that are new every time (the golden ratio's multiples), mu 0.1 ... 1.2
    runs = [_drag_slider(page, 0.05 + 0.55 * ((k * 0.6180339887) % 1.0)) for k in range(1, steps + 1)]
    _report(f"the friction slider dragged ({part}, push)", runs)


def _play(page, steps: int) -> None:
    """Seconds from pressing Play to the animation's second frame on the page, for new frictions."""
    if page.locator("#plan-play").count() == 0:
        print("browser: no Play button of the page's own (the frames come with every knob change)")
        return
    times = []
    for k in range(steps):
        _type_friction(page, f"{0.07 + 1.1 * k / steps:.3f}")
        if not page.locator("#plan-play").is_visible():
            continue
        t = time.perf_counter()
        page.locator("#plan-play").click()
        page.wait_for_function("(document.querySelector('#plan-graph .js-plotly-plot')._transitionData || {})"
                               "._currentFrame?.name === 'frame 1'", polling="raf")
        times.append(time.perf_counter() - t)
    print(f"browser: Play pressed to the animation's second frame (L-bracket, push): {_ms(times)} over "
          f"{len(times)} plans")


def _serve():
    """``feederplan app`` as a user runs it, in a process of its own on a free loopback port.

    Returns (its address, the process). A server in this process would share its interpreter with
    the test driver."""
    import socket
    import subprocess
    import urllib.request

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        port = sock.getsockname()[1]
    env = {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.Popen([sys.executable, "-m", "feederplan.cli.main", "app", "--port", str(port)], cwd=ROOT,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 120
    while True:
        try:
            with urllib.request.urlopen(base + "/", timeout=5):
                return base, proc
        except OSError:
            if proc.poll() is not None or time.monotonic() > deadline:
                proc.kill()
                raise SystemExit(f"feederplan app did not start (exit code {proc.poll()})") from None
            time.sleep(0.2)


@contextlib.contextmanager
def _in_chromium():
    """(the served app's address, a page of Debian's chromium), or None when there is no chromium."""
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("browser: no chromium; skipped")
        yield None
        return
    base, srv = _serve()
    try:
        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=chromium, args=["--no-sandbox", "--disable-gpu"])
            page = b.new_page(viewport={"width": 1500, "height": 1100})
            page.set_default_timeout(120_000)
            yield base, page
            b.close()
    finally:
        srv.terminate()
        srv.wait(timeout=30)


def _open(page, address: str) -> None:
    page.goto(address)
    page.wait_for_function("document.querySelector('#plan-length')?.innerText.length > 0")


def browser(steps: int) -> None:
    with _in_chromium() as got:
        if got is None:
            return
        base, page = got
        t = time.perf_counter()
        _open(page, f"{base}/?part=l-bracket&model=push&mu=0.3")
        print(f"browser: address to the plan's length on the page: {time.perf_counter() - t:.2f} s (first load)")
        _background_shown(page)
        _frictions(page, "L-bracket", steps, 1.1)
        _slider(page, "L-bracket", steps)
        # with a pause, the trade-off table and the CoM map of each friction are made (in the worker) and
        # drawn meanwhile, as when a person looks before moving on
        _frictions(page, "L-bracket", max(3, steps // 2), 1.1, pause=1.5)
        _play(page, max(3, steps // 2))
        _open(page, f"{base}/?part=rounded-rectangle&model=push&mu=0.3")
        _background_shown(page)
        _frictions(page, "rounded rectangle", max(3, steps // 2), 1.0)
        _slider(page, "rounded rectangle", max(3, steps // 2))


def every_polygon_part(steps: int) -> None:
    """In the browser, the friction slider dragged ``steps`` times on every bundled polygon part and model."""
    from feederplan.app.compute import Sources, bundled_names
    from feederplan.app.state import knobs_from_query

    src = Sources()
    parts = [n for n in bundled_names() if not src.part_file(knobs_from_query(f"?part={n}")).part.curved]
    with _in_chromium() as got:
        if got is None:
            return
        base, page = got
        print(f"browser: the friction slider dragged {steps} times, to the pictures drawn (aim 300 ms):")
        for part in parts:
            for model in ("push", "conveyor", "squeeze", "push-grasp"):
                _open(page, f"{base}/?part={part}&model={model}&mu=0.3")
                _background_shown(page)
                runs = [_drag_slider(page, 0.05 + 0.55 * ((k * 0.6180339887) % 1.0)) for k in range(1, steps + 1)]
                drawn = [r[1] for r in runs]
                print(f"  {part:<16} {model:<10} {_ms(drawn)}, 90th percentile {_p90(drawn)}; "
                      f"the last plan: {page.locator('#plan-length').inner_text()}", flush=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=12)
    ap.add_argument("--browser", action="store_true")
    ap.add_argument("--every-part", action="store_true",
                    help="only the browser's slider, on every bundled polygon part and model")
    a = ap.parse_args(argv)
    if a.every_part:
        every_polygon_part(a.steps)
        return
    server_side(a.steps)
    if a.browser:
        browser(a.steps)


if __name__ == "__main__":
    main()

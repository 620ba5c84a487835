"""An interactive designer in the browser: ``feederplan app [PART ...]`` (the optional extra ``feederplan[app]``).

A Dash page over the library, as the CLI is a command line over it: the
part (bundled, given on the command line, uploaded or drawn), the model and
the knobs (friction as a value or a range with the critical values marked,
fence angles, belt width, minimum margin, tolerances, a centre of mass to
drag), and, live, the plan with its proof, its animation step by step, the
PSD, the vote curve, the extended PSD, the fence layout, the friction
trade-off table and the CoM map; downloads of the plan, its JSON, the
fence layout (DXF, SVG) and the part file; an address that reproduces the
view. Dash and Plotly are the open peer's choice (BerkeleyAutomation's
part-feeder) and the scientific-Python standard for such pages.

Modules
-------
state
    The knobs and their query string.
compute
    What the page asks the library (cached); where parts come from.
figures
    The Plotly figures.
page
    The Dash layout, callbacks and download routes.

Only :func:`serve` and :func:`create_app` are public here; Dash is imported
when they are called.
"""

from __future__ import annotations

import sys

__all__ = ["create_app", "serve", "DEFAULT_HOST", "DEFAULT_PORT"]

DEFAULT_HOST = "127.0.0.1"
DEFAULT_PORT = 8050


def create_app(files=()):
    """The Dash app for the part files ``files`` (besides the bundled parts).

    Raises
    ------
    FeederplanError
        A part file that cannot be read (before anything is served).
    ImportError
        Dash or Plotly missing (``pip install 'feederplan[app]'``).
    """
    from .compute import Sources
    from .page import build_app

    return build_app(Sources(files))


def serve(files=(), *, host: str = DEFAULT_HOST, port: int = DEFAULT_PORT, debug: bool = False) -> None:
    """Serve the designer until interrupted (binds to 127.0.0.1 unless told otherwise, with a warning)."""
    app = create_app(files)
    if host not in ("127.0.0.1", "localhost", "::1"):
        print(f"feederplan: warning: serving on {host}: anyone who can reach this machine on port {port} can use "
              "the designer (it reads only the bundled parts and the files given here)", file=sys.stderr)
    print(f"feederplan designer on http://{host}:{port}/ (Ctrl+C stops it)", file=sys.stderr)
    app.run(host=host, port=port, debug=debug, threaded=True)

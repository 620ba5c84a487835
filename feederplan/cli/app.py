"""``feederplan app [PART ...] [--port 8050] [--host 127.0.0.1]``: the designer in the browser."""

from __future__ import annotations

from ..errors import ConfigError
from .common import other_command

__all__ = ["register"]


def _cmd_app(args):
    try:
        import dash  # noqa: F401
        import plotly  # noqa: F401
    except ImportError:
        raise ConfigError("app: the designer needs Dash and Plotly: pip install 'feederplan[app]'") from None
    from ..app import serve

    if not 1 <= args.port <= 65535:
        raise ConfigError(f"--port: expected a port from 1 to 65535, got {args.port}")
    serve(args.parts, host=args.host, port=args.port)
    return 0


def register(sub) -> None:
    """Add ``app`` to the subparsers ``sub``."""
    help_ = "an interactive designer in the browser (needs feederplan[app])"
    if other_command(sub, "app", help_):
        return
    from ..app import DEFAULT_HOST, DEFAULT_PORT

    s = sub.add_parser("app", help=help_, description=help_)
    s.add_argument("parts", nargs="*", metavar="part",
                   help="part files (YAML, DXF, SVG) offered besides the bundled ones")
    s.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"port (default {DEFAULT_PORT})")
    s.add_argument("--host", default=DEFAULT_HOST,
                   help=f"address to bind (default {DEFAULT_HOST}: this machine only; another host is warned about)")
    s.set_defaults(func=_cmd_app)

"""The designer's knobs, and their round trip through a URL's query string.

:class:`Knobs` is what one view of the app shows: which part, which model,
the friction (a value or a range), the feeder's limits, the minimum margin,
the tolerances, a moved centre of mass, a polygon drawn by hand. It is
hashable, so results are cached per (part, model, knobs).
:func:`knobs_from_query` reads ``?part=l-bracket&model=conveyor&mu=0.3``
(every bad value gives a :class:`~feederplan.errors.ConfigError` naming its
key, as the CLI's flags do) and :func:`query_from_knobs` writes it back, so
that a URL reproduces the view. Degrees in the query string, radians only
where the library is called.

Examples
--------
>>> k = knobs_from_query("?part=l-bracket&model=conveyor&mu=0.2:0.4&beta=10:60")
>>> k.part, k.model, k.mu, k.beta
('l-bracket', 'conveyor', (0.2, 0.4), (10.0, 60.0))
>>> query_from_knobs(k)
'?part=l-bracket&model=conveyor&mu=0.2:0.4&beta=10:60'
>>> knobs_from_query("?mu=-1")
Traceback (most recent call last):
...
feederplan.errors.ConfigError: mu: expected a friction coefficient >= 0 or a range LO:HI, got '-1'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from urllib.parse import parse_qsl, urlencode

from ..errors import ConfigError
from ..planning.model import check_model_name

__all__ = ["Knobs", "knobs_from_query", "query_from_knobs", "MU_MAX", "MAX_DRAWN_VERTICES", "DEFAULT_PART"]

#: The friction slider's top.
MU_MAX = 2.0
#: A drawn polygon goes into the query string up to this many vertices.
MAX_DRAWN_VERTICES = 400
#: The part shown when the URL names none.
DEFAULT_PART = "l-bracket"


@dataclass(frozen=True)
class Knobs:
    """One view of the designer (degrees and the part's units, as in the query string).

    Attributes
    ----------
    part : str
        A bundled part's name, ``"file:N"`` (the N-th part file given on the
        command line), ``"upload:KEY"`` (an uploaded file, kept by the
        server; not shareable) or ``"drawn"`` (``poly`` holds it).
    model : str
        A registered model.
    mu : float or (float, float)
        Friction: a value or a range.
    beta : (float, float) or None
        Allowed fence angles (deg; conveyor); None: the part file's.
    belt : float or None
        Belt width (the part's units; conveyor); None: the part file's.
    tails : {"on", "off"} or None
        Curved tails on the fences (conveyor): "on" insists on them, "off"
        gives straight fences; None: the part file's (by default, tails where
        a design with them exists).
    margin : float
        Minimum margin (deg).
    tol, comtol : float or None
        Outline and centre-of-mass tolerances (the part's units); None: the part file's.
    com : (float, float) or None
        A centre of mass moved by hand; None: the part's own.
    poly : tuple of (float, float) or None
        A polygon drawn by hand (``part == "drawn"``).
    """

    part: str = DEFAULT_PART
    model: str = "push"
    mu: object = None
    beta: tuple | None = None
    belt: float | None = None
    tails: str | None = None
    margin: float = 0.0
    tol: float | None = None
    comtol: float | None = None
    com: tuple | None = None
    poly: tuple | None = None

    @property
    def friction_range(self) -> tuple | None:
        """(lo, hi) of the friction (lo == hi for one value); None: the part file's."""
        if self.mu is None:
            return None
        return (self.mu, self.mu) if isinstance(self.mu, float) else tuple(self.mu)

    @property
    def shareable(self) -> bool:
        """A URL can reproduce this view (an uploaded file cannot be shared)."""
        return not self.part.startswith("upload:")

    def with_(self, **kw) -> "Knobs":
        return replace(self, **kw)


def _num(text: str, key: str, *, lo: float | None = None, what: str = "a number") -> float:
    try:
        v = float(text)
    except ValueError:
        raise ConfigError(f"{key}: expected {what}, got {text!r}") from None
    if not math.isfinite(v) or (lo is not None and v < lo):
        raise ConfigError(f"{key}: expected {what}, got {text!r}")
    return v


def _pair(text: str, key: str, what: str, sep: str = ":") -> tuple:
    parts = text.split(sep)
    if len(parts) != 2:
        raise ConfigError(f"{key}: expected {what}, got {text!r}")
    return tuple(_num(p, key, what=what) for p in parts)


def _fmt(v: float) -> str:
    return f"{v:.10g}"


def knobs_from_query(query: str) -> Knobs:
    """The knobs of a URL's query string (``"?part=...&mu=..."``, with or without the ``?``).

    Raises
    ------
    ConfigError
        A bad value (the message names its key) or an unknown key.
    """
    q = query[1:] if query.startswith("?") else query
    kw = {}
    keys = {f.name for f in fields(Knobs)}
    for key, value in parse_qsl(q, keep_blank_values=True):
        if key not in keys:
            raise ConfigError(f"{key}: unknown key in the address; expected one of {', '.join(sorted(keys))}")
        if key == "part":
            if not value or "/" in value or "\\" in value or value.startswith("."):
                raise ConfigError(f"part: expected a bundled part's name or file:N, got {value!r}")
            kw["part"] = value
        elif key == "model":
            kw["model"] = check_model_name(value, "model")
        elif key == "mu":
            what = "a friction coefficient >= 0 or a range LO:HI"
            if ":" in value:
                lo, hi = _pair(value, "mu", what)
                if lo < 0 or hi < lo:
                    raise ConfigError(f"mu: expected {what}, got {value!r}")
                kw["mu"] = (lo, hi) if hi > lo else lo
            else:
                kw["mu"] = _num(value, "mu", lo=0.0, what=what)
        elif key == "beta":
            lo, hi = _pair(value, "beta", "fence angles LO:HI in degrees, 0 < LO < HI < 90")
            if not 0 < lo < hi < 90:
                raise ConfigError(f"beta: expected fence angles LO:HI in degrees, 0 < LO < HI < 90, got {value!r}")
            kw["beta"] = (lo, hi)
        elif key == "belt":
            kw["belt"] = _num(value, "belt", lo=1e-12, what="a belt width > 0")
        elif key == "tails":
            if value not in ("on", "off"):
                raise ConfigError(f"tails: expected on or off, got {value!r:.40}")
            kw["tails"] = value
        elif key == "margin":
            m = _num(value, "margin", lo=0.0, what="a margin in degrees from 0 to 45")
            if m >= 45:
                raise ConfigError(f"margin: expected a margin in degrees from 0 to 45, got {value!r}")
            kw["margin"] = m
        elif key in ("tol", "comtol"):
            kw[key] = _num(value, key, lo=0.0, what="a tolerance >= 0")
        elif key == "com":
            kw["com"] = _pair(value, "com", "a point x,y", sep=",")
        elif key == "poly":
            pts = [p for p in value.split(";") if p]
            if not 3 <= len(pts) <= MAX_DRAWN_VERTICES:
                raise ConfigError(f"poly: expected 3 to {MAX_DRAWN_VERTICES} vertices x,y;x,y;..., got {len(pts)}")
            kw["poly"] = tuple(_pair(p, "poly", "vertices x,y;x,y;...", sep=",") for p in pts)
    k = Knobs(**kw)
    if k.poly is not None and k.part != "drawn":
        k = replace(k, part="drawn")
    if k.part == "drawn" and k.poly is None:
        raise ConfigError("part: 'drawn' needs its polygon (poly=x,y;x,y;...)")
    return k


def query_from_knobs(k: Knobs) -> str:
    """The query string that reproduces ``k`` (defaults left out; ``""`` for an upload's part)."""
    items = []
    if k.part != "drawn":
        items.append(("part", k.part))
    items.append(("model", k.model))
    if k.mu is not None:
        items.append(("mu", _fmt(k.mu) if isinstance(k.mu, float) else f"{_fmt(k.mu[0])}:{_fmt(k.mu[1])}"))
    if k.beta is not None:
        items.append(("beta", f"{_fmt(k.beta[0])}:{_fmt(k.beta[1])}"))
    for key in ("belt", "tol", "comtol"):
        v = getattr(k, key)
        if v is not None:
            items.append((key, _fmt(v)))
    if k.tails is not None:
        items.append(("tails", k.tails))
    if k.margin:
        items.append(("margin", _fmt(k.margin)))
    if k.com is not None:
        items.append(("com", f"{_fmt(k.com[0])},{_fmt(k.com[1])}"))
    if k.poly is not None:
        items.append(("poly", ";".join(f"{_fmt(x)},{_fmt(y)}" for x, y in k.poly)))
    return "?" + urlencode(items, safe=":,;")

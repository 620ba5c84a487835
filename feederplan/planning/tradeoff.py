"""Friction as a design knob: the widest friction interval one plan of each length holds over.

:func:`tradeoff` answers, for one part and one model, "how much fence
friction uncertainty does one more step buy?". For each plan length L, from
the shortest possible up to the first length that adds nothing, it finds the
widest interval [mu_lo, mu_hi] inside the range asked for over which ONE plan
of at most L steps holds with at least the required margin, and says what
limits each end:

``"critical"``
    a critical friction value (:func:`feederplan.mechanics.critical.critical_mu`),
    where the push-stability diagram's topology changes;
``"cone"``
    a push direction at the edge of the friction cone at that mu: a free
    push's direction delta with ``|delta - 90 deg| = theta``, or a fence at
    the steepest angle that still lets the part slide (90 deg - theta less
    the conveyor's jam margin);
``"margin"``
    the plan's margin falls to the required one;
``"range"``
    the end of the range asked for.

An end set by a critical value, the cone or the margin is open: the row's
plan is proved on ``[mu_lo + OPEN_END, mu_hi - OPEN_END]`` (only a range end
is included), and ``OPEN_END`` beyond such an end no plan of that length
with that margin exists.

The search
----------
Let ``F(a, b)`` say that a plan of at most L steps with the margin exists
for every mu in [a, b] (the planner's range search, then the proof: the
exact composition of the step functions; no re-simulation). ``F`` is
monotone: a plan for [a, b] is a plan for every sub-interval. From a seed s
with ``F(s, s)``:

1. the upper end: the critical values above s and the range's end cut
   (s, hi] into cells. A binary search over the cells finds the last cell
   end ``c`` with ``F(s, c - OPEN_END)`` (the range end itself is tried
   whole). If ``F(s, c + OPEN_END)`` fails, the end is ``c``, critical.
   Otherwise the end lies inside the next cell, where the topology does not
   change, and a bisection on ``F(s, .)`` finds it to ``END_TOL``; it is then
   a cone end or a margin end (what the row's plan shows at that mu);
2. the lower end: the same, downwards, with the upper end fixed at its
   proved value.

The window is maximal: its upper end fails from s, so from every lower
start (a wider interval); its lower end fails with the upper end fixed. The
seeds are one point inside every topology cell and a grid of
``SEED_POINTS`` over the range, so every maximal window that holds one is
found; the widest of them is the row. (A seed inside a window already found
whose upper end it cannot pass grows the same window, and is skipped.) The
seeds' windows are first found to ``COARSE_TOL``; each inside end is then
off by less than that, so only the windows within twice ``COARSE_TOL`` of
the widest can be the widest, and those are refined to ``END_TOL``. Each row is kept only if it is
strictly wider (by more than ``WIDER``) than every shorter row. Once every
seed has a plan of the length (the longest of the seeds' shortest lengths)
the table stops at the first length that adds nothing, or when a row covers
the whole range; below that a length that adds nothing is skipped, since
a longer one may still reach friction values the shorter plans cannot.

Conveyor fences over a friction range are found by a sound but not
exhaustive search (:mod:`feederplan.planning.fences`): there ``F`` may miss
a design, so such a row's interval is a lower bound (``lower_bound``); its
plan is still proved.

The recommendation
------------------
:func:`pick` takes the shortest row whose interval is at least
``PICK_FRACTION`` (one half) as wide as the widest row's: a shorter feeder,
unless a longer one holds over more than twice the friction range. Rows
whose push directions also keep the required margin come first (the
planner's margin is the orientations'; a push direction with almost no
margin asks for a fence set to a hundredth of a degree).

Examples
--------
>>> from feederplan.geometry.part import make_part
>>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]], name="rect")
>>> t = tradeoff(rect, FeederSpec(), "push", (0.0, 1.0), n_starts=1000)
>>> [(r.length, r.mu_lo, r.mu_hi, r.limited_by) for r in t.rows]
[(1, 0.5, 1.0, ('critical', 'range')), (2, 0.0, 1.0, ('range', 'range'))]
>>> t.recommended.length          # no margin required: 1 push, over half the widest interval
1
>>> round(math.degrees(t.rows[0].direction_margin), 4)     # but its push direction must be right to 0.005 deg
0.0046
>>> tradeoff(rect, FeederSpec(), "push", (0.0, 1.0), min_margin=math.radians(1), n_starts=1000).recommended.length
2
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..geometry.part import Part
from ..mechanics.friction import Friction
from ..mechanics.vote import vote_curve
from .feeder import FeederSpec
from .model import feeder_model
from .verify import N_STARTS as DEFAULT_STARTS

__all__ = ["END_TOL", "COARSE_TOL", "OPEN_END", "WIDER", "SEED_POINTS", "PICK_FRACTION", "MAX_EXTRA_LENGTH", "CONE_TOL",
           "TradeoffRow", "Tradeoff", "tradeoff", "pick", "widest_subrange", "largest_margin", "critical_bands",
           "length_jumps", "dead_end_hints"]

#: Resolution (in mu) of an end found by bisection.
END_TOL = 1e-4
#: Resolution (in mu) of the first pass over the seeds' windows; the widest candidates are then refined.
COARSE_TOL = 1e-2
#: An open end's row is proved this far inside it (in mu), and fails this far beyond it.
OPEN_END = 2e-4
#: A row is kept only if wider than every shorter row by more than this (in mu).
WIDER = 5e-4
#: Seeds on a regular grid over the range (besides one inside every topology cell).
SEED_POINTS = 12
#: The recommended row: the shortest at least this fraction as wide as the widest.
PICK_FRACTION = 0.5
#: Lengths tried beyond the longest of the seeds' shortest, at most (the table normally stops long before).
MAX_EXTRA_LENGTH = 8
#: How close (radians of cone half-angle) a push direction must be to the cone for a "cone" end.
CONE_TOL = 2e-3


@dataclass(frozen=True, eq=False)
class TradeoffRow:
    """One length of a trade-off table: the widest friction interval one plan of that length holds over.

    Attributes
    ----------
    length : int
        The plan's length (steps).
    mu_lo, mu_hi : float
        The interval's ends (friction coefficients).
    limited_by : (str, str)
        What limits each end: ``"critical"``, ``"cone"``, ``"margin"`` or ``"range"``.
    proved : (float, float)
        The interval the plan is proved on: ``OPEN_END`` inside every end
        that is not a range end.
    plan : Plan
        The plan, solved for ``proved`` and re-simulated (10,000 starts).
    lower_bound : bool
        The interval rests on the conveyor's non-exhaustive range search:
        a wider one may exist.
    """

    length: int
    mu_lo: float
    mu_hi: float
    limited_by: tuple
    proved: tuple
    plan: object
    lower_bound: bool = False

    @property
    def width(self) -> float:
        return float(self.mu_hi - self.mu_lo)

    @property
    def margin(self) -> float:
        """The plan's margin (radians; inf for one step)."""
        return float(self.plan.margin)

    @property
    def direction_margin(self) -> float:
        """How far the plan's push directions may be off (radians; inf when any may)."""
        return float(self.plan.direction_margin)

    def to_dict(self) -> dict:
        m = self.plan.margin
        return {"length": self.length, "mu_lo": float(self.mu_lo), "mu_hi": float(self.mu_hi),
                "width": self.width, "limited_by": list(self.limited_by),
                "proved_interval": [float(self.proved[0]), float(self.proved[1])],
                "margin_deg": float(np.round(np.degrees(m), 9)) if np.isfinite(m) else None,
                "direction_margin_deg": (float(np.round(np.degrees(self.plan.direction_margin), 9))
                                         if np.isfinite(self.plan.direction_margin) else None),
                "lower_bound": bool(self.lower_bound), "plan": self.plan.to_dict()}


@dataclass(frozen=True, eq=False)
class Tradeoff:
    """A part's trade-off table for one model over one friction range.

    Attributes
    ----------
    part : str
    model : str
    mu_range : (float, float)
        The range asked for.
    required_margin : float
        The smallest margin of every row's plan (radians).
    rows : tuple of TradeoffRow
        Ascending length, each strictly wider than the shorter ones.
    pick : int or None
        Index of the recommended row (:func:`pick`).
    reason : str or None
        Why there is no row, or why the model has no friction interval.
    evaluations : int
        Friction intervals whose shortest length was searched.
    spec : FeederSpec or None
        What every row was planned with (the choices a spec leaves to the
        planner made once for the whole range; None without a search).
    """

    part: str
    model: str
    mu_range: tuple
    required_margin: float
    rows: tuple = ()
    pick: int | None = None
    reason: str | None = None
    evaluations: int = 0
    spec: object = None

    @property
    def recommended(self) -> TradeoffRow | None:
        return None if self.pick is None else self.rows[self.pick]

    def to_dict(self) -> list:
        """The JSON trade-off: one object per row (``recommendation[part][model]["tradeoff"]``)."""
        return [r.to_dict() for r in self.rows]


def pick(rows, required: float = 0.0) -> int | None:
    """Index of the row a designer would pick: the shortest at least half as wide as the widest.

    Rows whose push directions keep ``required`` (radians; the plan's
    ``direction_margin``, how far a push direction may be off) are preferred:
    the rule is applied to them when there is one.

    Examples
    --------
    >>> class R:
    ...     def __init__(self, w, dm=float("inf")):
    ...         self.width, self.direction_margin = w, dm
    >>> pick([R(0.1), R(0.3), R(0.5)]), pick([R(0.3), R(0.5)]), pick([])
    (1, 0, None)
    >>> pick([R(0.3, dm=0.0), R(0.5)], required=0.01)
    1
    """
    if not rows:
        return None
    keep = [k for k, r in enumerate(rows) if r.direction_margin >= required] or list(range(len(rows)))
    widest = max(rows[k].width for k in keep)
    return next(k for k in keep if rows[k].width >= PICK_FRACTION * widest - 1e-12)


class _Feasible:
    """``F(a, b, L)``: a plan of at most L steps with the margin exists for every mu in [a, b].

    The planner's length search with the margin (:meth:`FeederModel.shortest`)
    gives the shortest such length S(a, b) once for every L: ``F`` is
    ``S(a, b) <= L``. :meth:`plan` solves, proves and re-simulates a row's plan.
    """

    def __init__(self, part, spec, model, margin, tolerance, where):
        from ..geometry.tolerance import tolerant_part

        self.part, self.spec, self.model, self.margin = part, spec, feeder_model(model), margin
        self.tolerance, self.where = tolerance, where
        self.tp = tolerant_part(part, tolerance)
        self.vote = vote_curve(self.tp.part)
        self.bounds = None if self.tp.bounds.exact else self.tp.bounds
        self.cache = {}

    @property
    def evaluations(self) -> int:
        return len(self.cache)

    def shortest(self, a: float, b: float) -> int | None:
        """S(a, b): the shortest plan length with the margin for every mu in [a, b] (None: no plan)."""
        key = (round(a, 12), round(b, 12))
        if key not in self.cache:
            if self.tp.nothing_to_orient:
                self.cache[key] = 0
                return 0
            fr = Friction(a) if b <= a else Friction(a, b)
            try:
                s, _ = self.model.prepare(self.spec, fr, self.tp.part, where=self.where)
                s = replace(s, max_length=None, min_margin=self.margin)
                self.cache[key] = int(self.model.shortest(self.tp.part, self.vote, fr, s, bounds=self.bounds))
            except (NoPlanError, ConfigError):
                self.cache[key] = None
        return self.cache[key]

    def plan(self, a: float, b: float, length: int | None, n_starts: int = DEFAULT_STARTS):
        """The proved and re-simulated plan of at most ``length`` steps for [a, b] (None when there is none)."""
        from .solver import solve

        fr = Friction(a) if b <= a else Friction(a, b)
        s = replace(self.spec, max_length=length, min_margin=self.margin)
        try:
            return solve(self.part, fr, s, n_starts=n_starts, where=self.where, tolerance=self.tolerance)
        except (NoPlanError, ConfigError):
            return None

    def __call__(self, a: float, b: float, length: int) -> bool:
        # implied by an interval already searched: a plan for [A, B] is one for every [a, b] inside it,
        # and where [a, b] holds a searched [A, B] without a plan that short, it has none either
        for (A, B), n in self.cache.items():
            if n is not None and n <= length and A <= a and b <= B:
                return True
            if (n is None or n > length) and a <= A and B <= b:
                return False
        n = self.shortest(a, b)
        return n is not None and n <= length


def _last_true(pred, n: int) -> int:
    """Largest k in [0, n) with pred(k) (pred True then False), -1 when none."""
    lo, hi = -1, n
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if pred(mid):
            lo = mid
        else:
            hi = mid
    return lo


def _bisect(pred, good: float, bad: float, tol: float = END_TOL) -> tuple:
    """(good, bad) narrowed to ``tol``: ``pred`` holds at ``good``, fails at ``bad`` (either order)."""
    while abs(bad - good) > tol:
        mid = 0.5 * (good + bad)
        if pred(mid):
            good = mid
        else:
            bad = mid
    return good, bad


def _grow(F, fixed: float, s: float, limit: float, bands, up: bool, length: int, known: float | None = None,
          tol: float = END_TOL):
    """(end, kind, bad): how far the interval from ``s`` reaches towards ``limit`` with the other end at ``fixed``.

    ``bands`` are the critical bands (lo, hi) in mu (a critical value, widened for a tolerance class);
    growing up, an interval ends at a band's lower edge, growing down at its upper edge. ``known``
    is a point already known to be reached. ``kind`` is ``"range"``, ``"critical"`` or
    ``"inside"`` (a cone or margin end, classified later, found to ``tol``; ``bad`` is then the
    point beyond it that fails, else None).
    """
    sign = 1.0 if up else -1.0

    def ok(x):
        return F(fixed, x, length) if up else F(x, fixed, length)

    start = s if known is None else known
    edges = sorted({b[0] if up else b[1] for b in bands}, reverse=not up)
    ends = [c for c in edges if sign * (c - start) > OPEN_END and sign * (limit - c) > OPEN_END] + [limit]

    def probe(k):
        return ends[k] if k == len(ends) - 1 else ends[k] - sign * OPEN_END

    k = _last_true(lambda i: ok(probe(i)), len(ends))
    if k == len(ends) - 1:
        return limit, "range", None
    if k >= 0:
        c = ends[k]
        beyond = c + sign * OPEN_END
        if sign * (probe(k + 1) - beyond) <= 0 or not ok(beyond):
            return c, "critical", None
        good = beyond
    else:
        good = start
    good, bad = _bisect(ok, good, probe(k + 1), tol)
    return good, "inside", bad


def _directions(plan):
    """(push direction, is_fence) of every step that has one (radians)."""
    out = []
    for st in plan.steps:
        if hasattr(st, "push_direction"):
            out.append((float(st.push_direction), True))
        elif getattr(st, "delta", None) is not None:
            out.append((float(st.delta), False))
    return out


def _classify(plan, end: float, slack: float = 0.0) -> str:
    """``"cone"`` when a step's push direction is at the friction cone's edge at mu = ``end``, else ``"margin"``.

    The edge of a fence is where the part would stop sliding, less the
    conveyor's jam margin; a tolerance class pushes as if the direction were
    up to ``slack`` off (``ToleranceBounds.tau``).
    """
    from .conveyor import JAM_MARGIN

    theta = math.atan(end)
    for d, fence in _directions(plan):
        off = abs(abs(d - 0.5 * math.pi) - theta)
        edges = (0.0, slack) + ((JAM_MARGIN, JAM_MARGIN + slack) if fence else ())
        if min(abs(off - e) for e in edges) <= CONE_TOL:
            return "cone"
    return "margin"


def _window(F, s, lo_limit, hi_limit, bands, length, known=None, tol=END_TOL):
    """The maximal window grown from the seed ``s``, its inside ends to ``tol``.

    Returns (lo, hi, (kind_lo, kind_hi), (proved_lo, proved_hi), (bad_lo, bad_hi), s), or None
    when the window is narrower than its open ends allow. ``known`` is a proved (lo, hi) around
    ``s`` from a shorter length: the search starts beyond it.
    """
    hi, khi, hbad = _grow(F, s, s, hi_limit, bands, True, length, None if known is None else known[1], tol)
    phi = hi if khi == "range" else hi - OPEN_END
    if phi < s:
        return None
    start = None if known is None or known[0] < s - 1e-12 and not F(known[0], phi, length) else known[0]
    lo, klo, lbad = _grow(F, phi, s, lo_limit, bands, False, length, start, tol)
    plo = lo if klo == "range" else lo + OPEN_END
    if plo > phi:
        return None
    return lo, hi, (klo, khi), (plo, phi), (lbad, hbad), s


def _beyond(w) -> float:
    """A point just beyond a window's upper end where the window's own search failed."""
    return w[4][1] if w[2][1] == "inside" else w[1] + OPEN_END


def _refine(F, w, lo_limit, bands, length):
    """A window of :func:`_window` found to a coarse tolerance, with its inside ends found to END_TOL.

    The upper end is bisected in its bracket (from the seed, as it was found); the lower end is
    then bisected in its own bracket when the interval with the new upper end still holds at it
    (a wider interval fails wherever a narrower one did), else grown again.
    """
    lo, hi, (klo, khi), (plo, phi), (lbad, hbad), s = w
    if khi == "inside":
        hi = _bisect(lambda x: F(s, x, length), hi, hbad)[0]
        phi = hi - OPEN_END
        if phi < s:
            return None
    if klo == "inside" and F(lo, phi, length):
        lo = _bisect(lambda x: F(x, phi, length), lo, lbad)[0]
    elif not F(plo, phi, length):
        lo, klo, _ = _grow(F, phi, s, lo_limit, bands, False, length)
    plo = lo if klo == "range" else lo + OPEN_END
    if plo > phi:
        return None
    return lo, hi, (klo, khi), (plo, phi), (None, None), s


def _seeds(lo: float, hi: float, bands) -> list:
    """One point inside every topology cell of [lo, hi], and a regular grid, outside the critical bands."""
    edges = [lo] + [e for b in bands for e in b] + [hi]
    edges = sorted(min(max(e, lo), hi) for e in edges)
    pts = [0.5 * (a + b) for a, b in zip(edges[:-1], edges[1:]) if b - a > 2 * OPEN_END]
    pts += list(np.linspace(lo, hi, SEED_POINTS))
    pts = [float(p) for p in pts if all(not (b0 - OPEN_END <= p <= b1 + OPEN_END) for b0, b1 in bands)]
    return sorted(set(pts))


def critical_bands(vote, bounds=None) -> list:
    """The critical friction values as bands (lo, hi) in mu: a point each, widened for a tolerance class.

    For a tolerance class (:class:`~feederplan.geometry.tolerance.ToleranceBounds`) the value
    psi takes at an edge's end moves by that end's own slack, so the class's topology changes
    wherever tau (90 deg -+ theta) meets that value give or take its slack: the band of each
    critical half-angle is its own slack wide on each side (``bounds.knots``; a curved outline's,
    which has none, ``bounds.tau``).

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> [tuple(round(v, 6) for v in b) for b in critical_bands(vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]])))]
    [(0.5, 0.5), (2.0, 2.0)]
    """
    from ..mechanics.critical import critical_thetas

    if bounds is not None and bounds.knots and vote.exact:
        out = set()
        for psi, s in bounds.knots:
            t = abs(psi - 0.5 * math.pi)
            out.add((math.tan(max(t - s, 0.0)), math.tan(min(t + s, 0.5 * math.pi - 1e-9))))
        return sorted(out)
    b = 0.0 if bounds is None else float(bounds.tau)
    return [(math.tan(max(t - b, 0.0)), math.tan(min(t + b, 0.5 * math.pi - 1e-9)) if b else math.tan(t))
            for t in critical_thetas(vote)]


def tradeoff(part: Part, spec: FeederSpec | None, model: str, mu_range, *, min_margin: float = 0.0,
             tolerance=None, n_starts: int = DEFAULT_STARTS, crit=None, label: str | None = None,
             where: str = "feeder") -> Tradeoff:
    """The trade-off table: per plan length, the widest friction interval one plan holds over.

    Parameters
    ----------
    part : Part
    spec : FeederSpec or None
        Feeder limits (the model is set from ``model``).
    model : str
        A registered model. A model without friction (``"squeeze"``) gets
        no table (``reason`` says so).
    mu_range : (float, float)
        The friction range to search (``lo <= hi``, both >= 0).
    min_margin : float
        The smallest margin of every row's plan (radians).
    tolerance : Tolerance, optional
        Plan for this tolerance class (:func:`feederplan.solve`).
    n_starts : int
        Starts of each row's final re-simulation.
    crit : array_like, optional
        Critical friction values (computed when None).

    Returns
    -------
    Tradeoff
        See the module docstring for the search and why it is exact. Where
        ``spec`` leaves a choice to the planner (a conveyor's tails and
        sides), the table keeps one kind of design over the whole range: the
        first of :meth:`~feederplan.planning.model.FeederModel.variants`
        that has a plan at some friction value tried (:attr:`Tradeoff.spec`).
    """
    label = part.name if label is None else label
    fm = feeder_model(model)
    lo, hi = float(mu_range[0]), float(mu_range[1])
    if not (0 <= lo <= hi and math.isfinite(hi)):
        raise ConfigError(f"mu range: expected 0 <= lo <= hi, got [{lo:g}, {hi:g}]")
    if not fm.uses_friction:
        return Tradeoff(label, model, (lo, hi), min_margin,
                        reason=f"the {fm.nouns[1]} do not depend on friction: no friction interval")
    from ..geometry.tolerance import tolerant_part

    spec = FeederSpec() if spec is None else spec
    tp = tolerant_part(part, tolerance)
    if crit is None or not tp.bounds.exact:
        bands = critical_bands(vote_curve(tp.part), None if tp.bounds.exact else tp.bounds)
    else:
        bands = [(float(c), float(c)) for c in crit]
    bands = [b for b in bands if b[1] > lo and b[0] < hi]
    seeds = _seeds(lo, hi, bands)
    # one kind of design across the range (the model's first variant that has a plan at some
    # seed): what the spec leaves to the planner must not change with friction, or a plan over a
    # wider interval could be shorter and the windows would not be exact
    for chosen in fm.variants(spec.with_model(model)):
        F = _Feasible(part, chosen, model, min_margin, tolerance, where)
        point = {s: F.shortest(s, s) for s in seeds}
        lengths = [v for v in point.values() if v is not None]
        if lengths:
            break
    if not lengths:
        margin = f" with a margin of {math.degrees(min_margin):g} deg" if min_margin > 0 else ""
        return Tradeoff(label, model, (lo, hi), min_margin, evaluations=F.evaluations, spec=chosen,
                        reason=f"no plan{margin} at any friction value tried in [{lo:g}, {hi:g}]")
    rows = []
    exhaustive = fm.range_search_exhaustive
    previous = {}       # seed -> its proved window at the length before
    for length in range(min(lengths), max(lengths) + MAX_EXTRA_LENGTH + 1):
        best, found, now = None, [], {}
        for s in seeds:
            if point[s] is None or point[s] > length:
                continue
            inside = [w for w in found if w[3][0] <= s <= w[3][1]]
            if inside and not any(F(s, min(_beyond(w), hi), length) for w in inside if w[2][1] != "range"):
                continue        # its window is one found at this length: it reaches no further up
            w = _window(F, s, lo, hi, bands, length, previous.get(s), COARSE_TOL)
            if w is None:
                continue
            found.append(w)
            now.update({t: w[3] for t in seeds if w[3][0] <= t <= w[3][1]})
        previous = now
        # the widest window, to END_TOL: every window whose coarse width is within the coarse
        # resolution of the widest may be the widest, so those are refined
        widest = max((w[1] - w[0] for w in found), default=None)
        for w in found:
            if w[1] - w[0] + 2 * COARSE_TOL + 1e-12 >= widest:
                r = _refine(F, w, lo, bands, length)
                if r is not None and (best is None or r[1] - r[0] > best[1] - best[0] + 1e-12):
                    best = r
        wider = best is not None and (not rows or best[1] - best[0] > rows[-1].width + WIDER)
        if not wider:
            if length >= max(lengths):
                break       # every seed has its plan: this length adds nothing, longer ones buy nothing
            continue
        wlo, whi, kinds, proved = best[:4]
        plan = F.plan(proved[0], proved[1], length, n_starts=n_starts)
        if plan is None:    # implied by a wider interval's plan, which the search found there
            wider = min(((A, B) for (A, B), n in F.cache.items() if n is not None and n <= length
                         and A <= proved[0] and proved[1] <= B), key=lambda w: w[1] - w[0], default=None)
            plan = None if wider is None else F.plan(wider[0], wider[1], length, n_starts=n_starts)
        if plan is None:    # cannot happen unless the proof is wrong
            raise NoPlanError(f"internal: the trade-off plan for [{proved[0]:g}, {proved[1]:g}] was not found again",
                              reason="not found")
        slack = 0.0 if F.bounds is None else F.bounds.tau
        kinds = tuple(_classify(plan, e, slack) if k == "inside" else k for k, e in zip(kinds, (wlo, whi)))
        rows.append(TradeoffRow(length=plan.length, mu_lo=wlo, mu_hi=whi, limited_by=kinds, proved=proved,
                                plan=plan, lower_bound=not exhaustive and whi > wlo))
        if kinds == ("range", "range"):
            break           # nothing is wider than the whole range
    return Tradeoff(label, model, (lo, hi), min_margin, rows=tuple(rows), pick=pick(rows, min_margin), spec=chosen,
                    evaluations=F.evaluations)


def widest_subrange(part: Part, spec: FeederSpec, friction: Friction, *, min_margin: float = 0.0,
                    tolerance=None) -> TradeoffRow | None:
    """The widest sub-range of ``friction`` with one plan (any length): the dead end's next step.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> r = widest_subrange(rect, FeederSpec(max_length=1), Friction(0.3, 0.8))
    >>> r.length, r.mu_lo, r.mu_hi, r.limited_by
    (1, 0.5, 0.8, ('critical', 'range'))
    """
    s = replace(spec, max_length=None)
    t = tradeoff(part, s, spec.model, (friction.mu_lo, friction.mu_hi), min_margin=min_margin,
                 tolerance=tolerance, n_starts=1000)
    if not t.rows:
        return None
    if spec.max_length is not None:
        rows = [r for r in t.rows if r.length <= spec.max_length]
        return rows[-1] if rows else None
    return t.rows[-1]


def length_jumps(part: Part, spec: FeederSpec, model: str, mu, lengths, *, tolerance=None, crit=None) -> tuple:
    """Where the shortest plan's length changes between neighbouring grid values (mu, or None).

    Entry k is for the pair (mu[k], mu[k + 1]): None when both have the same
    length; else the friction value where the length changes, found from
    the mechanics, not the grid. The point length changes only where the
    push-stability diagram does, at a critical value (band, for a tolerance
    class); when the pair holds one, the first cell whose inside has the
    right-hand length starts at it. Otherwise (curved outlines, the margin
    of a tolerance class) a bisection over the point length finds the
    change to ``END_TOL``.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> length_jumps(rect, FeederSpec(), "push", [0.4, 0.45, 0.55, 0.6], [2, 2, 1, 1])
    (None, 0.5, None)
    >>> length_jumps(rect, FeederSpec(), "push", [0.5, 0.55], [2, 1])       # at the critical value itself
    (0.5,)
    """
    mu = [float(m) for m in mu]
    F = _Feasible(part, spec.with_model(model), model, spec.min_margin, tolerance, "feeder")
    if not F.model.uses_friction:
        return (None,) * max(len(mu) - 1, 0)
    if crit is None or not F.tp.bounds.exact:
        bands = critical_bands(F.vote, F.bounds)
    else:
        bands = [(float(c), float(c)) for c in crit]
    out = []
    for k in range(len(mu) - 1):
        a, b, na, nb = mu[k], mu[k + 1], lengths[k], lengths[k + 1]
        if na == nb:
            out.append(None)
            continue
        edges = sorted({e for band in bands for e in band if a <= e < b})
        jump = None
        if edges:
            on_a = edges[0] == a        # a is itself critical: its tie may take the left-hand length
            cells = [a] + [e for e in edges if e > a] + [b]
            for c0, c1 in zip(cells[:-1], cells[1:]):
                if (c0 > a or on_a) and F.shortest(0.5 * (c0 + c1), 0.5 * (c0 + c1)) == nb:
                    jump = c0
                    break
        if jump is None:
            good, bad = a, b        # length na at good, something else at bad
            while bad - good > END_TOL:
                mid = 0.5 * (good + bad)
                good, bad = (mid, bad) if F.shortest(mid, mid) == na else (good, mid)
            jump = 0.5 * (good + bad)
        out.append(float(jump))
    return tuple(out)


def dead_end_hints(drawn: Part, friction: Friction, spec: FeederSpec, tolerance, err: NoPlanError) -> list:
    """The next steps at a dead end: the widest friction sub-range with a plan, the largest margin reachable.

    ``err`` is what :func:`~feederplan.planning.solver.solve` raised for
    ``drawn`` (the part as drawn) at ``friction`` with ``spec``. The
    sub-range is given inside its proved interval, rounded inwards, so that
    ``--mu`` with it has a plan. ``feederplan solve`` prints these after the
    error; the API leaves them to the caller.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> err = NoPlanError("no plan of at most 1 step (the shortest has 2)", reason="length")
    >>> dead_end_hints(rect, Friction(0.3, 0.8), FeederSpec(max_length=1), None, err)
    ['the widest sub-range with one plan is --mu 0.5002:0.8 (1 push; its ends: critical, range)']
    """
    hints = []
    if err.reason not in ("stuck", "not found", "length"):
        return hints
    margin = spec.min_margin
    if friction.is_range and err.reason in ("stuck", "not found", "length"):
        row = widest_subrange(drawn, spec, friction, min_margin=margin, tolerance=tolerance)
        if row is None:
            hints.append(f"no sub-range of {friction} has a plan" + (" with that margin" if margin > 0 else ""))
        else:
            lo = math.ceil(row.proved[0] * 1e4) / 1e4
            hi = math.floor(row.proved[1] * 1e4) / 1e4
            unit = spec.feeder.noun(row.length)
            bound = ", found by a search that is not exhaustive" if row.lower_bound else ""
            hints.append(f"the widest sub-range with one plan is --mu {lo:g}:{hi:g} ({row.length} {unit}; its ends: "
                         f"{row.limited_by[0]}, {row.limited_by[1]}{bound})")
    if margin > 0 and err.reason in ("stuck", "not found"):
        best = largest_margin(drawn, replace(spec, min_margin=0.0), friction, tolerance=tolerance)
        if best is not None and best < margin:
            shown = math.floor(math.degrees(best) * 100) / 100
            hints.append(f"the largest margin a plan keeps here is {shown:g} deg (--min-margin {shown:g})")
    return hints


#: Bisection steps of :func:`largest_margin` (to 45 deg / 2**16, about 0.0007 deg).
MARGIN_STEPS = 16


def largest_margin(part: Part, spec: FeederSpec, friction: Friction, *, tolerance=None) -> float | None:
    """The largest minimum margin (radians) for which a plan exists (any length up to ``spec.max_length``).

    A bisection over the planner's ``min_margin`` (feasibility is monotone:
    a plan with margin m has every smaller margin), to 45 deg / 2**16. None
    when there is no plan at all.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> rect = make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> round(math.degrees(largest_margin(rect, FeederSpec(), Friction(0.3))), 2)
    18.43
    """
    from .feeder import MAX_MIN_MARGIN_DEG

    F = _Feasible(part, spec, spec.model, 0.0, tolerance, "feeder")
    cap = math.inf if spec.max_length is None else spec.max_length

    def ok(m):
        F.margin = m
        F.cache.clear()
        n = F.shortest(friction.mu_lo, friction.mu_hi)
        return n is not None and n <= cap

    if not ok(0.0):
        return None
    good, bad = 0.0, math.radians(MAX_MIN_MARGIN_DEG)
    if ok(bad):
        return bad
    for _ in range(MARGIN_STEPS):
        mid = 0.5 * (good + bad)
        good, bad = (mid, bad) if ok(mid) else (good, mid)
    return good

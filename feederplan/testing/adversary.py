"""An adversarial check of a plan over its tolerance class, sharing no code with the proof.

A plan printed as proved for a tolerance class claims that *every* part whose
outline vertices lie within ``outline`` of the drawing and whose centre of mass
lies within ``com`` of the drawn one ends in the plan's final orientation. The
interior of the class is easy; plans break on its boundary. This module looks
there:

* **boundary parts**: every vertex moved by the full tolerance, each in its
  own direction; each hull edge tilted as far as the class allows (its two
  ends moved by the full tolerance across it, in opposite directions); the
  centre of mass on its circle;
* **a search** that moves the vertices and the centre of mass to break the
  plan: coordinate ascent, from the worst boundary parts, on how close the
  plan comes to failing on the part (the smallest distance of a step's
  incoming orientations from that part's own funnel boundaries), until the
  plan fails or no move gets closer.

Each part is run through the plan by its own mechanics, written here from the
voting rule (and the jaws' width walk) on the part's own convex hull, with no
code of :mod:`feederplan.mechanics` or of the planner's proof: a polygon
part's push function is exact (its stable edges and divergent crossings from
the rule, as a sorted list), a squeeze's is the width walk on a fine grid
(:class:`~feederplan.testing.brute.BruteSqueeze`). A part that fails here is
re-run by the integrating brute force (:func:`~feederplan.testing.brute.simulate_plan`)
before it is reported, so a report is never an artefact of this module.

References
----------
.. [1] M. T. Mason, "Mechanics and planning of manipulator pushing operations", 1986.
.. [2] K. Y. Goldberg, "Orienting polygonal parts without sensors", 1993.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .brute import TAIL_END_DEG, BruteSqueeze, effective_tau, rest_orientation

__all__ = ["ClassCheck", "Member", "check_class", "check_plan", "boundary_members", "run_member", "END_TOL_DEG",
           "FINAL_SLACK_DEG"]

TWO_PI = 2.0 * np.pi
#: A part of the class ends right when each of its final orientations lies within this of the plan's
#: (degrees, modulo the plan's period): the class's parts rest on their own, slightly tilted edges.
END_TOL_DEG = 3.0
#: What a part of the class may end off the plan's stated final orientation beyond the plan's own
#: "+-" (degrees): the integrating brute force's step and the squeeze grid's cells.
FINAL_SLACK_DEG = 0.1
#: Rotation step (radians) of the integrating brute force that confirms a failure.
CONFIRM_STEP = float(np.radians(0.05))
#: Grid step (radians) of the squeeze's width walk in the check.
SQUEEZE_GRID = float(np.radians(0.01))


@dataclass(frozen=True)
class Member:
    """One part of a tolerance class: its outline (vertices), centre of mass and how it was made.

    Attributes
    ----------
    outline : ndarray, shape (n, 2)
        The part's outline vertices (the drawing's, moved), the part's units.
    com : ndarray, shape (2,)
    kind : str
        How it was made: ``"vertices"``, ``"tilt"``, ``"com"``, ``"search"``.
    """

    outline: np.ndarray
    com: np.ndarray
    kind: str

    def hull(self) -> np.ndarray:
        """The convex hull (anticlockwise, no collinear vertices), by Andrew's monotone chain."""
        return convex_hull(self.outline)


@dataclass(frozen=True)
class ClassCheck:
    """What the adversarial check found for one plan.

    Attributes
    ----------
    tried : int
        Parts of the class run through the plan.
    failed : tuple of Member
        Parts on which the plan does not end in its final orientation (each
        confirmed by the integrating brute force).
    worst_margin_deg : float
        The smallest distance (degrees) of a step's incoming orientations from
        the funnel boundaries of any part tried that the plan oriented: how
        close the class came to breaking it.
    details : tuple of str
        One line per failed part: what happened.
    """

    tried: int
    failed: tuple = field(default=())
    worst_margin_deg: float = math.inf
    details: tuple = field(default=())

    @property
    def ok(self) -> bool:
        return not self.failed


# ---------------------------------------------------------------------------------------------
# geometry, from scratch


def convex_hull(points) -> np.ndarray:
    """Anticlockwise convex hull of 2-D points, collinear points dropped (Andrew's monotone chain).

    Examples
    --------
    >>> convex_hull([[0, 0], [1, 0], [2, 0], [2, 1], [0, 1], [1, 0.5]]).tolist()
    [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]
    """
    p = np.unique(np.asarray(points, dtype=float), axis=0)
    if len(p) < 3:
        return p

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for q in p:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(tuple(q))
    for q in p[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(tuple(q))
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def _angle(v) -> np.ndarray:
    return np.arctan2(v[..., 1], v[..., 0])


class _PushFn:
    """A polygon's push function at one tau, from the voting rule (exact).

    Edge i runs from hull vertex i to i + 1 (anticlockwise); it lies flat at
    phi_i = -angle(edge i). Just below phi_i the contact is its right end,
    just above its left end, and psi jumps down there; the edge is stable iff
    psi(left end) < tau < psi(right end). While vertex i is the contact
    (phi_i < phi < phi_{i-1}), psi = angle(c - v_i) + phi rises with slope 1;
    it crosses tau upwards (a divergent boundary) at phi = tau - angle(c - v_i)
    when that lies inside the piece.
    """

    def __init__(self, hull, com, tau):
        n = len(hull)
        edge = np.roll(hull, -1, axis=0) - hull
        flat = np.mod(-_angle(edge), TWO_PI)                      # phi_i
        beta = _angle(com - hull)                                  # body angle of c - v_i
        psi_left = np.mod(beta + flat, TWO_PI)                     # contact v_i at phi_i
        psi_right = np.mod(np.roll(beta, -1) + flat, TWO_PI)       # contact v_{i+1} at phi_i
        stable = (psi_left < tau) & (tau < psi_right)
        # piece of vertex i: from phi_i (psi = psi_left_i) up to phi_{i-1} (psi = psi_right_{i-1})
        start = flat
        length = np.mod(np.roll(flat, 1) - flat, TWO_PI)
        cross = tau - psi_left
        div = (cross > 0) & (cross < length)
        self.stable = np.sort(flat[stable])
        self.divergent = np.sort(np.mod(start[div] + cross[div], TWO_PI))
        self.n = n

    @property
    def rolls(self) -> bool:
        return len(self.stable) == 0

    def outcome(self, lo, hi):
        """(outcome, margin) of the arcs [lo, hi] (radians, lo <= hi, hi - lo < 2 pi): the stable
        orientation each ends at, NaN where an arc holds a divergent boundary (it may end in more than
        one), and the distance of each arc from the nearest divergent boundary."""
        lo = np.asarray(lo, dtype=float)
        hi = np.asarray(hi, dtype=float)
        d, s = self.divergent, self.stable
        if len(d) == 0:       # one stable orientation and no boundary: every start ends there
            return np.full(lo.shape, s[0] if len(s) == 1 else np.nan), np.full(lo.shape, np.pi)
        d3 = np.concatenate([d - TWO_PI, d, d + TWO_PI])
        a = np.mod(lo, TWO_PI)
        b = a + (hi - lo)
        i = np.searchsorted(d3, a, side="right")          # first boundary above a
        below, above = d3[i - 1], d3[i]
        inside = above <= b
        margin = np.minimum(a - below, above - b)
        # the stable orientation between the two boundaries
        s3 = np.concatenate([s - TWO_PI, s, s + TWO_PI, s + 2 * TWO_PI])
        j = np.searchsorted(s3, below, side="right")
        out = np.mod(s3[np.minimum(j, len(s3) - 1)], TWO_PI)
        return np.where(inside, np.nan, out), np.where(inside, 0.0, margin)


class _SqueezeFn:
    """A squeeze on the width walk's grid: outcome and distance from the width's maxima."""

    def __init__(self, hull):
        self.walk = BruteSqueeze(hull, step=SQUEEZE_GRID)
        self.maxima = np.sort(self.walk.maxima())
        # grid cells at (or next to) a maximum of the opening: a start there is a tie
        mx = np.zeros(self.walk.n, dtype=bool)
        idx = np.rint(self.maxima / self.walk.step).astype(int)
        for k in (-1, 0, 1):
            mx[np.mod(idx + k, self.walk.n)] = True
        self.at_maximum = mx

    rolls = False

    def outcome(self, lo, hi):
        lo = np.asarray(lo, dtype=float)
        hi = np.asarray(hi, dtype=float)
        a, b = self.walk(lo), self.walk(hi)
        m = self.maxima
        if len(m) == 0:
            return a, np.full(lo.shape, np.pi)
        m3 = np.concatenate([m - TWO_PI, m, m + TWO_PI])
        x = np.mod(lo, TWO_PI)
        y = x + (hi - lo)
        i = np.searchsorted(m3, x, side="right")
        inside = m3[i] <= y
        margin = np.minimum(x - m3[i - 1], m3[i] - y)
        same = _circ(a, b, TWO_PI) <= 4 * SQUEEZE_GRID
        return np.where(inside | ~same, np.nan, a), np.where(inside, 0.0, np.maximum(margin - SQUEEZE_GRID, 0.0))


def _circ(a, b, period):
    d = np.mod(np.asarray(a) - np.asarray(b), period)
    return np.minimum(d, period - d)


def _unique(x, tol):
    v = np.sort(np.mod(np.asarray(x, dtype=float), TWO_PI))
    if len(v) == 0:
        return v
    keep = np.concatenate([[True], np.diff(v) > tol])
    v = v[keep]
    if len(v) > 1 and v[-1] - v[0] > TWO_PI - tol:
        v = v[:-1]
    return v


# ---------------------------------------------------------------------------------------------
# a plan, run on one part


def _step_fn(step: dict, hull, com, mu: float):
    """(function, offset before, offset after, exit spread) of one step of a plan (its JSON form).

    The incoming orientation x (relative to the last fence for pushes and jaws, the world orientation
    for a conveyor) enters the step's function at x + before and leaves as (rest + after), give or
    take ``spread`` (a curved tail's exit)."""
    theta = math.atan(mu)
    if "side" in step:                                  # a conveyor fence
        beta = math.radians(float(step["beta_deg"]))
        if beta >= 0.5 * np.pi - theta:
            return None, 0.0, 0.0, 0.0
        left = step["side"] == "left"
        off = np.pi - beta if left else beta
        fn = _PushFn(hull, com, 0.5 * np.pi - theta if left else 0.5 * np.pi + theta)
        after, spread = off, 0.0
        if step.get("tail"):
            after = math.radians(180.0 - 0.5 * TAIL_END_DEG if left else 0.5 * TAIL_END_DEG)
            spread = math.radians(0.5 * TAIL_END_DEG)
        return fn, -off, after, spread
    alpha = math.radians(float(step.get("alpha_deg", 0.0)))
    action = step.get("action")
    if action == "squeeze":
        return _SqueezeFn(hull), alpha, 0.0, 0.0
    tau = float(effective_tau(math.radians(float(step["delta_deg"])), mu))
    if action == "push-grasp":
        return (_PushFn(hull, com, tau), _SqueezeFn(hull)), alpha, 0.0, 0.0
    return _PushFn(hull, com, tau), alpha, 0.0, 0.0


def run_member(member: Member, steps, mu: float, final: float, period: float, final_tol: float = None):
    """(ends right, margin, what happened) of a plan's steps (their JSON form) on one part of the class.

    The first step takes every orientation; each later step takes the arcs the
    part may be in (a point per stable orientation reached, an arc after a
    curved tail). The margin is the smallest distance of those arcs from the
    step's divergent boundaries (radians). The part ends right when every
    orientation it may end in lies within ``final_tol`` (radians; default
    :data:`END_TOL_DEG`) of ``final`` modulo ``period``.

    Examples
    --------
    >>> rect = Member(np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float), np.array([1.0, 0.5]), "drawn")
    >>> steps = [{"alpha_deg": 0.0, "delta_deg": 90.0}, {"alpha_deg": 45.0, "delta_deg": 90.0}]
    >>> ok, margin, why = run_member(rect, steps, 0.0, 0.0, np.pi)
    >>> ok, round(math.degrees(margin), 2)
    (True, 18.43)
    """
    hull = member.hull()
    com = np.asarray(member.com, dtype=float)
    lo = hi = None
    margin = math.inf
    for k, st in enumerate(steps):
        fn, before, after, spread = _step_fn(st, hull, com, mu)
        if fn is None:
            return False, 0.0, f"step {k + 1}: the fence jams the part"
        fns = fn if isinstance(fn, tuple) else (fn,)
        for j, f in enumerate(fns):
            if f.rolls:
                return False, 0.0, f"step {k + 1}: the part rolls"
            if k == 0 and j == 0:
                if isinstance(f, _PushFn):
                    x = f.stable
                else:       # every start but those on a maximum of the opening (a measure-zero tie)
                    x = _unique(f.walk.phi[f.walk.sink[~f.at_maximum]], 2 * SQUEEZE_GRID)
                lo = hi = x
                continue
            a, b = (lo + before, hi + before) if j == 0 else (lo, hi)
            out, m = f.outcome(a, b)
            if k > 0 or j > 0:
                margin = min(margin, float(np.min(m)) if len(m) else math.inf)
            if np.any(np.isnan(out)):
                return False, 0.0, f"step {k + 1}: an orientation the part may be in lies on a funnel boundary"
            x = _unique(out, 1e-9)
            lo = hi = x
        lo, hi = x + after - spread, x + after + spread
    ends = x                        # the rest orientations relative to the last step's frame
    off = _circ(ends, final, period)
    if np.any(off > (math.radians(END_TOL_DEG) if final_tol is None else final_tol)):
        shown = ", ".join(f"{math.degrees(v):.4g}" for v in np.mod(ends, TWO_PI)[:6])
        return False, margin, f"ends in {len(ends)} orientations ({shown} deg)"
    return True, margin, "ends right"


def _confirm(member: Member, steps, mu: float, final: float, period: float, final_tol: float = None,
             n_starts: int = 3600) -> int:
    """Starts (of ``n_starts`` evenly spaced) that the integrating brute force does not end in ``final``."""
    hull = member.hull()
    x = (np.arange(n_starts) + 0.5) * TWO_PI / n_starts
    if steps and steps[0].get("action") == "squeeze":      # a start on a maximum of the opening is a tie
        first = _SqueezeFn(hull)
        cell = np.mod(np.rint(np.mod(x + math.radians(float(steps[0].get("alpha_deg", 0.0))), TWO_PI)
                              / first.walk.step).astype(int), first.walk.n)
        x = x[~first.at_maximum[cell]]
    for k, st in enumerate(steps):
        fn, before, after, spread = _step_fn(st, hull, member.com, mu)
        if fn is None:
            return n_starts
        if isinstance(fn, _SqueezeFn):
            x = BruteSqueeze(hull, step=SQUEEZE_GRID / 2)(x + before)
        else:
            theta = math.atan(mu)
            if "side" in st:
                tau = 0.5 * np.pi - theta if st["side"] == "left" else 0.5 * np.pi + theta
            else:
                tau = float(effective_tau(math.radians(float(st["delta_deg"])), mu))
            x, rolled = rest_orientation(hull, member.com, np.mod(x + before, TWO_PI), tau, step=CONFIRM_STEP)
            if np.any(rolled):
                return n_starts
            if isinstance(fn, tuple):
                x = BruteSqueeze(hull, step=SQUEEZE_GRID / 2)(x)
        if k + 1 < len(steps):      # a tail's exit: both ends of its spread, alternately
            x = x + after + spread * np.where(np.arange(len(x)) % 2, 1.0, -1.0)
    tol = math.radians(END_TOL_DEG) if final_tol is None else final_tol
    return int(np.count_nonzero(_circ(x, final, period) > tol))


# ---------------------------------------------------------------------------------------------
# parts on the boundary of the class


def _on_circle(rng, n, radius):
    a = rng.uniform(0.0, TWO_PI, n)
    return radius * np.column_stack([np.cos(a), np.sin(a)])


def boundary_members(outline, com, outline_tol: float, com_tol: float, rng, n_random: int = 24) -> list:
    """Parts on the boundary of the class of the drawing ``outline`` (vertices) and ``com``.

    * ``n_random`` parts with every vertex moved by the full tolerance in its
      own random direction and the centre of mass on its circle;
    * for each hull edge, both of its largest tilts (its ends moved by the
      full tolerance across it, in opposite directions), the other vertices
      on their circles and the centre of mass on its circle, on the side that
      moves it along the edge or across it;
    * the drawing with the centre of mass at 8 points of its circle.

    Examples
    --------
    >>> square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    >>> ms = boundary_members(square, np.array([0.5, 0.5]), 0.01, 0.02, np.random.default_rng(0), 4)
    >>> len(ms), sorted({m.kind for m in ms})         # 4 random, 4 edges x 2 tilts x 2, 8 on the circle
    (28, ['com', 'tilt', 'vertices'])
    >>> bool(np.allclose(np.hypot(*(ms[0].outline - square).T), 0.01))
    True
    """
    outline = np.asarray(outline, dtype=float)
    com = np.asarray(com, dtype=float)
    n = len(outline)
    out = []
    for _ in range(n_random):
        out.append(Member(outline + _on_circle(rng, n, outline_tol), com + _on_circle(rng, 1, com_tol)[0],
                          "vertices"))
    hull = convex_hull(outline)
    index = {tuple(p): i for i, p in enumerate(outline)}
    for i in range(len(hull)):
        a, b = hull[i], hull[(i + 1) % len(hull)]
        ia, ib = index.get(tuple(a)), index.get(tuple(b))
        if ia is None or ib is None:
            continue
        t = (b - a) / max(float(np.hypot(*(b - a))), 1e-300)
        nrm = np.array([-t[1], t[0]])
        for sign in (1.0, -1.0):
            moved = outline + _on_circle(rng, n, outline_tol)
            moved[ia] = a + sign * outline_tol * nrm
            moved[ib] = b - sign * outline_tol * nrm
            for cdir in (t, nrm) if com_tol > 0 else (t,):
                out.append(Member(moved, com + sign * com_tol * cdir, "tilt"))
    for a in np.arange(8) * TWO_PI / 8:
        if com_tol > 0:
            out.append(Member(outline.copy(), com + com_tol * np.array([np.cos(a), np.sin(a)]), "com"))
    return out


def _score(member, plan_steps, mus, final, period, final_tol=None):
    ok, margin, why = True, math.inf, ""
    for mu in mus:
        o, m, w = run_member(member, plan_steps, mu, final, period, final_tol)
        if not o:
            return False, 0.0, f"mu = {mu:g}: {w}"
        margin = min(margin, m)
    return ok, margin, why


def _search(start: Member, outline, com, e, ec, plan_steps, mus, final, period, rng, passes: int, final_tol):
    """Coordinate ascent from ``start`` on the plan's margin on the part: each vertex's and the
    centre of mass's displacement (on its circle, or at its centre) moved to the direction that
    brings the plan closest to failing, until it fails or no move helps."""
    outline = np.asarray(outline, dtype=float)
    disp = np.vstack([start.outline - outline, [start.com - com]])
    radius = np.concatenate([np.full(len(outline), e), [ec]])
    angles = np.arctan2(disp[:, 1], disp[:, 0])

    def make(ang, rad):
        d = rad[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
        return Member(outline + d[:-1], com + d[-1], "search")

    rad = radius.copy()
    best = make(angles, rad)
    ok, m, why = _score(best, plan_steps, mus, final, period, final_tol)
    tried = 1
    if not ok:
        return best, ok, m, why, tried
    candidates = np.arange(8) * TWO_PI / 8
    for _ in range(passes):
        improved = False
        order = rng.permutation(len(angles))
        for i in order:
            if radius[i] == 0:
                continue
            for a in np.concatenate([candidates, angles[i] + np.array([-0.3, -0.1, 0.1, 0.3])]):
                trial = angles.copy()
                trial[i] = a
                cand = make(trial, rad)
                o, mm, w = _score(cand, plan_steps, mus, final, period, final_tol)
                tried += 1
                if not o:
                    return cand, o, 0.0, w, tried
                if mm < m - 1e-12:
                    angles, m, best, improved = trial, mm, cand, True
        if not improved:
            break
    return best, True, m, why, tried


def check_class(outline, com, outline_tol: float, com_tol: float, steps, final: float, period: float, mus, *,
                final_tol: float = None, n_random: int = 24, n_search: int = 2, passes: int = 2, seed: int = 0,
                max_failures: int = 3) -> ClassCheck:
    """Look for parts of a tolerance class on which a plan fails (see the module docstring).

    Parameters
    ----------
    outline : array_like, shape (n, 2)
        The drawing's outline vertices (a polygon; a curved outline as its
        sampled points), the part's units.
    com : array_like, shape (2,)
        The drawn centre of mass.
    outline_tol, com_tol : float
        The class: how far each vertex and the centre of mass may move.
    steps : sequence of dict
        The plan's steps in their JSON form (``Plan.to_dict()["steps"]``).
    final, period : float
        The plan's final orientation and its period (radians).
    mus : sequence of float
        Friction values to run (a range's ends).
    final_tol : float, optional
        How far (radians) a part may end from ``final`` and still end right
        (default :data:`END_TOL_DEG`); :func:`check_plan` takes the plan's own
        "+-" and :data:`FINAL_SLACK_DEG`.
    n_random, n_search, passes : int
        Random boundary parts; how many of the worst parts the search starts
        from, and its passes over the coordinates.
    seed : int
    max_failures : int
        Stop once this many failed parts are confirmed.

    Returns
    -------
    ClassCheck

    Examples
    --------
    The rectangle's 2-push plan at mu = 0 holds on its class of 0.01:

    >>> rect = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float)
    >>> steps = [{"alpha_deg": 0.0, "delta_deg": 90.0}, {"alpha_deg": 45.0, "delta_deg": 90.0}]
    >>> check_class(rect, [1, 0.5], 0.01, 0.01, steps, 0.0, np.pi, [0.0]).ok
    True
    """
    rng = np.random.default_rng(seed)
    outline = np.asarray(outline, dtype=float)
    com = np.asarray(com, dtype=float)
    members = boundary_members(outline, com, outline_tol, com_tol, rng, n_random)
    scored = []
    failed, details = [], []
    worst = math.inf
    tried = 0

    def report(m, why):
        bad = sum(_confirm(m, steps, mu, final, period, final_tol) for mu in mus)
        if bad:
            failed.append(m)
            details.append(f"{m.kind} part: {why}; {bad} of {3600 * len(mus)} starts end elsewhere")
        return bad

    for m in members:
        if len(failed) >= max_failures:
            break
        ok, margin, why = _score(m, steps, mus, final, period, final_tol)
        tried += 1
        if not ok:
            report(m, why)
            continue
        worst = min(worst, margin)
        scored.append((margin, len(scored), m))
    if not failed and outline_tol + com_tol > 0:
        scored.sort(key=lambda t: t[:2])
        for _, _, m in scored[:n_search]:
            best, ok, mm, why, n = _search(m, outline, com, outline_tol, com_tol, steps, mus, final, period, rng,
                                           passes, final_tol)
            tried += n
            if not ok:
                if report(best, why):
                    break
            else:
                worst = min(worst, mm)
    return ClassCheck(tried, tuple(failed), math.degrees(worst) if math.isfinite(worst) else math.inf,
                      tuple(details))


def check_plan(plan, tolerance=None, **kw) -> ClassCheck:
    """:func:`check_class` of a :class:`~feederplan.planning.plan.Plan` over the class it claims.

    The class is the plan's own (``plan.tolerance``: the drawing and its
    tolerance), or ``tolerance`` (a :class:`~feederplan.geometry.tolerance.Tolerance`)
    about the plan's part; the friction values are the plan's range's ends;
    a part ends right within the plan's stated "+-" and
    :data:`FINAL_SLACK_DEG`. Keywords go to :func:`check_class`.

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> plan = fp.solve(rect, fp.Friction(0.0), tolerance=fp.Tolerance(0.002, 0.002), n_starts=500)
    >>> check_plan(plan, n_random=4).ok
    True
    """
    tp = plan.tolerance
    if tolerance is None:
        drawn = plan.part if tp is None else tp.drawn
        e, ec = (0.0, 0.0) if tp is None else (tp.tolerance.outline, tp.tolerance.com)
    else:
        drawn = plan.part if tp is None else tp.drawn
        e, ec = float(tolerance.outline), float(tolerance.com)
    if drawn.curved:
        raise ValueError("check_plan: a curved outline's class is checked on its smooth parts "
                         "(feederplan.planning.verify.check_class), not on polygons")
    d = plan.to_dict()
    within = float(d["final"].get("within_deg", 0.0))
    mus = sorted({float(plan.friction.mu_lo), float(plan.friction.mu_hi)})
    kw.setdefault("final_tol", math.radians(within + FINAL_SLACK_DEG))
    return check_class(drawn.outline, drawn.com, e, ec, d["steps"], plan.final, plan.period, mus, **kw)

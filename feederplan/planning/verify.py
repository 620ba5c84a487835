"""Verification of a plan: an exact proof for polygons, and a re-simulation.

Two checks, neither of which uses the planner's arcs or event cells.

* **Proof** (polygon hulls, :func:`prove_plan`): the plan's concrete actions
  are composed exactly. The first action takes every orientation (but the
  finitely many balanced exactly on a divergent orientation) to one of its
  stable orientations; for a friction range these are the stable
  orientations of one push function per topology cell of tau, since for a
  polygon they change only there. Each later action maps that finite set
  exactly: an orientation outside the orientations the breakpoints sweep
  over the friction range has the same outcome for every mu of a topology
  cell, and one inside may end at any outcome between those of its two
  neighbouring free cells (monotonicity), all of which are taken. The plan
  is proved when one orientation is left, modulo the symmetry period: every
  orientation, not a sample, for every friction value of the range.
* **Re-simulation** (:func:`verify_plan`): N initial orientations, and for
  every friction value sampled across the range the plan's actions applied
  one by one, evaluating the push function of the effective direction that
  push really has at that friction. It is the only check for curved
  outlines, whose stable orientations move with tau, and the second one for
  polygons.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..mechanics.friction import Friction
from ..mechanics.vote import TWO_PI, VoteCurve, wrap
from ..tolerances import FINAL_TOL, ORIENT_TOL
from .model import NotProved, feeder_model

__all__ = ["Verification", "Proof", "verify_plan", "stratified_starts", "prove_plan", "check_class", "N_STARTS",
           "N_MU", "FINAL_TOL", "CLASS_PARTS", "CLASS_STARTS", "CLASS_END_TOL"]

#: A curved outline's plan for a tolerance class is re-simulated on this many random parts of the
#: class, from this many starts each.
CLASS_PARTS, CLASS_STARTS = 8, 400
#: A random part of the class ends in the plan's orientation when it ends this close (radians; its own
#: resting edge lies within the class's bounds of the drawn one).
CLASS_END_TOL = float(np.radians(3.0))

N_STARTS = 10_000
N_MU = 21


@dataclass(frozen=True)
class Verification:
    """The record of a plan's re-simulation.

    Attributes
    ----------
    n_starts : int
        Initial orientations simulated at each friction value.
    mu : tuple of float
        Friction values simulated.
    successes : int
        (start, mu) pairs that ended in the plan's final orientation.
    min_margin : float
        Smallest distance (radians) seen between an orientation and a funnel
        breakpoint before each push after the first: any breakpoint, those
        inside the arc of possible orientations too, so it is not the plan's
        margin (:func:`feederplan.planning.margins.plan_margins`) and may be
        smaller. The JSON's ``closest_boundary_deg``.
    proof : Proof or None
        The exact proof, for polygon hulls (None for curved outlines).
    """

    n_starts: int
    mu: tuple
    successes: int
    min_margin: float
    proof: "Proof | None" = None

    @property
    def method(self) -> str:
        """"proof" when the plan was proved exactly (and re-simulated), else "sampled"."""
        return "proof" if self.proof is not None and self.proof.ok else "sampled"

    @property
    def proved(self) -> bool:
        return self.proof is not None and self.proof.ok

    @property
    def trials(self) -> int:
        return self.n_starts * len(self.mu)

    @property
    def success_fraction(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def ok(self) -> bool:
        sampled = self.successes == self.trials and self.trials > 0
        return sampled and (self.proof is None or self.proof.ok)

    def to_dict(self) -> dict:
        d = {"method": self.method, "proved": self.proved}
        if self.proof is not None:
            d["proof"] = self.proof.detail
        d.update({"starts": self.n_starts, "mu": [float(m) for m in self.mu],
                  "trials": self.trials, "success_fraction": self.success_fraction,
                  "closest_boundary_deg": (float(np.degrees(self.min_margin))
                                     if np.isfinite(self.min_margin) else None)})
        return d


@dataclass(frozen=True)
class Proof:
    """The record of an exact composition of a plan's step functions.

    Attributes
    ----------
    ok : bool
        True when every orientation ends in the plan's final one.
    sets : tuple of ndarray
        The orientations possible after each step (radians, modulo the period).
    detail : str
        One line: what was shown, or where it failed.
    """

    ok: bool
    sets: tuple
    detail: str


def simulate(vote: VoteCurve, model, steps, mu: float, start: np.ndarray, *, part=None):
    """Apply concrete plan steps at friction ``mu`` to orientations ``start``.

    ``model`` is a :class:`~feederplan.planning.model.FeederModel` (or its
    name): it says how each step acts (:meth:`~FeederModel.step_function`)
    and how the part turns between steps (:meth:`~FeederModel.shift`), so
    step k maps x to f_k(x + shift_k). ``start`` is relative to the first
    step's frame before its shift (for a conveyor, the world orientation).

    Returns the orientations relative to the last step's frame and the
    smallest breakpoint distance seen before steps 2..n (NaN orientations
    where a fence jammed the part). Parallel-jaw steps need the ``part``.
    """
    model = feeder_model(model)
    x = np.array(start, dtype=float)
    margin = np.inf
    previous = None
    for k, st in enumerate(steps):
        f = model.step_function(part, vote, st, mu)
        if f is None:                       # the step jams the part
            return np.full_like(x, np.nan), margin
        x, m = f.outcome_and_margin(x + model.shift(previous, st))
        if k:
            margin = min(margin, float(np.min(m)))
        previous = st
    return x, margin


def stratified_starts(n: int, seed: int = 0) -> np.ndarray:
    """``n`` initial orientations in [0, 2*pi), one in each of ``n`` equal cells (radians).

    Cell ``i`` holds its start at the fraction ``{(i + 1) / phi + seed * sqrt(2)}`` of its
    width (``phi`` the golden ratio, ``{.}`` the fractional part): a
    low-discrepancy jitter, different for each seed, the same on every run.

    Examples
    --------
    >>> s = stratified_starts(4)
    >>> bool(((s >= [0, np.pi / 2, np.pi, 3 * np.pi / 2]) & (s < [np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi])).all())
    True
    >>> bool((stratified_starts(4, seed=1) != s).all())
    True
    """
    i = np.arange(n, dtype=float)
    jitter = np.mod((i + 1.0) * 0.6180339887498949 + seed * 1.4142135623730951, 1.0)
    return (i + jitter) * (TWO_PI / n)


def verify_plan(vote: VoteCurve, period: float, model, steps, final: float,
                friction: Friction, *, n_starts: int = N_STARTS, n_mu: int = N_MU,
                seed: int = 0, prove: bool = True, part=None, tolerant=None) -> Verification:
    """Prove a plan (polygon hulls) and re-simulate it, counting the starts that end in ``final``.

    Parameters
    ----------
    vote : VoteCurve
    period : float
        Symmetry period 2*pi/k (radians).
    model : FeederModel or str
    steps : sequence
        The model's typed steps (radians).
    final : float
        The plan's final orientation (radians, relative to the last fence).
    friction : Friction
    n_starts, n_mu : int
        Initial orientations (stratified over the circle) and friction
        values (evenly across a range).
    seed : int
        Seed of the stratified sample: one start in each of ``n_starts``
        equal cells, placed in its cell by a golden-ratio (Weyl) sequence
        that the seed offsets. It covers the circle as evenly as uniform
        jitter would, and needs no random-number generator (whose import
        alone would cost ``feederplan solve`` more than its computation).
    prove : bool
        Also compose the exact step functions (:func:`prove_plan`) when the
        hull is a polygon.
    tolerant : TolerantPart, optional
        Prove the plan for the whole tolerance class (:func:`prove_plan`);
        the re-simulation is of the planned part.
    """
    start = stratified_starts(n_starts, seed)
    mus = friction.samples(n_mu)
    ok = 0
    margin = np.inf
    # a tolerance class's final orientations are one within what its parts cannot tell apart
    near = FINAL_TOL
    if tolerant is not None and not tolerant.bounds.exact:
        near = max(FINAL_TOL, feeder_model(model).margin_floor(tolerant.bounds))
    for mu in mus:
        x, m = simulate(vote, model, steps, float(mu), start, part=part)
        margin = min(margin, m)
        d = np.abs(wrap(x - final + 0.5 * period, period) - 0.5 * period)
        ok += int(np.count_nonzero(d <= near))
    proof = (prove_plan(vote, period, model, steps, final, friction, part=part, tolerant=tolerant)
             if prove and vote.exact else None)
    return Verification(n_starts=n_starts, mu=tuple(float(m) for m in mus), successes=ok,
                        min_margin=margin, proof=proof)


def _between(reps, a: float, b: float) -> list:
    """The stable orientations of ``reps`` (lifted) between a and b."""
    out = []
    for p in reps:
        st = np.asarray(p.stable)
        for k in range(int(np.floor(a / TWO_PI)) - 1, int(np.ceil(b / TWO_PI)) + 2):
            cand = st + k * TWO_PI
            out.extend(cand[(cand >= a - ORIENT_TOL) & (cand <= b + ORIENT_TOL)].tolist())
    return out


def _outcomes(vote: VoteCurve, period: float, reps, blocked, x: np.ndarray, *, across: bool = False,
              tol: float = ORIENT_TOL, pads=None) -> np.ndarray:
    """Every outcome (modulo period) of the orientations x under the union of ``reps``.

    With ``across`` (a tolerance class, whose parts turn as if each contact
    had its own tau) a point may end at any stable orientation of any
    function between the lowest and the highest outcome of all of them
    (every part's push function is monotone, and its outcome lies between
    those of the extreme taus). With ``pads`` (radians, one per x) a part
    enters anywhere in [x - pad, x + pad]: it ends between the lowest
    outcome of the low end and the highest of the high end.
    """
    from .arcs import free_gaps, lifted_outcome

    lo, hi = free_gaps(blocked[0], blocked[1], period, min_width=0.0)
    xs = np.mod(x, period)
    out = []
    lo3 = np.concatenate([lo - period, lo, lo + period])
    hi3 = np.concatenate([hi - period, hi, hi + period])

    def end(v: float, high: bool) -> float:
        """The lowest (highest) outcome of any function from v, or from the free cell before (after) v."""
        c = int(np.searchsorted(lo3, v, side="right")) - 1
        if v >= hi3[c]:                     # in a blocked interval: the cell before, or the one after
            c = c + 1 if high else c
            eps = min(1e-9, 0.5 * (hi3[c] - lo3[c]))
            v = lo3[c] + eps if high else hi3[c] - eps
        ends = [float(lifted_outcome(p, np.array([v]))[0]) for p in reps]
        return max(ends) if high else min(ends)

    if pads is not None:
        for v, p in zip(xs.tolist(), np.asarray(pads, dtype=float).tolist()):
            out.extend(_between(reps, end(v - p, False), end(v + p, True)))
        from .actions import unique_orientations
        return unique_orientations(np.array(out), period, tol=tol)
    for v in xs.tolist():
        c = int(np.searchsorted(lo3, v, side="right")) - 1
        if v < hi3[c]:                       # a free cell: the same outcome for every tau of a cell
            ends = [float(lifted_outcome(p, np.array([v]))[0]) for p in reps]
            out.extend(_between(reps, min(ends), max(ends)) + ends if across else ends)
            continue
        # between cells c and c + 1: for each push function, any of its stable orientations
        # between its outcomes there (monotonicity)
        eps_a = min(1e-9, 0.5 * (hi3[c] - lo3[c]))
        eps_b = min(1e-9, 0.5 * (hi3[c + 1] - lo3[c + 1]))
        a = [float(lifted_outcome(p, np.array([hi3[c] - eps_a]))[0]) for p in reps]
        b = [float(lifted_outcome(p, np.array([lo3[c + 1] + eps_b]))[0]) for p in reps]
        if across:
            out.extend(_between(reps, min(a), max(b)))
        else:
            for p, ai, bi in zip(reps, a, b):
                out.extend(_between([p], ai, bi))
    from .actions import unique_orientations
    return unique_orientations(np.array(out), period, tol=tol)


def prove_plan(vote: VoteCurve, period: float, model, steps, final: float,
               friction: Friction, *, part=None, tolerant=None) -> Proof:
    """Compose a plan's exact step functions over the whole circle (polygon hulls).

    Parameters
    ----------
    vote : VoteCurve
        Must be exact (``vote.exact``): a polygon hull.
    period : float
        Symmetry period 2*pi/k (radians).
    model : FeederModel or str
        The plan's model: it gives each step's functions over the friction
        range (:meth:`~feederplan.planning.model.FeederModel.step_functions`).
    steps : sequence
        The model's typed steps (radians).
    final : float
        The plan's final orientation (radians, relative to the last fence).
    friction : Friction
    part : Part, optional
        Needed for parallel-jaw plans (the squeeze function is the hull's).
    tolerant : TolerantPart, optional
        Prove the plan for every part of its tolerance class
        (:func:`feederplan.geometry.tolerance.tolerant_part`): each step's
        functions cover the class (:meth:`FeederModel.step_functions` with
        its bounds) and an orientation may end at any stable orientation
        between the extreme outcomes.

    Returns
    -------
    Proof

    Examples
    --------
    >>> import feederplan as fp
    >>> from feederplan.planning.push import PushStep
    >>> vc = fp.vote_curve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> plan = [PushStep(0.0, np.pi / 2, (np.pi / 2,) * 2), PushStep(np.pi / 4, np.pi / 2, (np.pi / 2,) * 2)]
    >>> prove_plan(vc, np.pi, "push", plan, 0.0, Friction(0.0)).ok
    True
    >>> prove_plan(vc, np.pi, "push", plan[:1], 0.0, Friction(0.0)).detail
    'not proved: after step 1 the part may be in 2 orientations (0, 90 deg)'
    """
    from .actions import unique_orientations
    from .arcs import image_arcs

    if not vote.exact:
        raise ValueError("prove_plan: the proof needs a polygon hull (vote.exact)")
    model = feeder_model(model)
    bounds = None if tolerant is None or tolerant.bounds.exact else tolerant.bounds
    same = ORIENT_TOL if bounds is None else max(ORIENT_TOL, model.indistinct(bounds))
    padder = None if bounds is None else model.rest_pads(bounds)    # each rest's own offset for the class
    sets = []
    X = None
    previous = None
    made = None
    for k, st in enumerate(steps):
        if bounds is not None and model.class_maps:
            # the class's own map (planning.classes): every rest it may end at, each within its pad
            try:
                klass = model.class_map(part, vote, st, friction, bounds)
            except NotProved as why:
                return Proof(False, tuple(sets), str(why))
            if klass is None:
                return Proof(False, tuple(sets), f"not proved: step {k + 1} may roll a part of the class")
            if k == 0:
                X = klass.values
            else:
                x = X + model.shift(previous, st)
                p = made.pad_of(X) if made.pads is not None else np.zeros(len(X))
                X = image_arcs(klass, x - p, x + p)
            made = klass
            sets.append(X)
            previous = st
            continue
        try:
            reps, blocked = model.step_functions(part, vote, st, friction, k, bounds)
        except NotProved as why:
            return Proof(False, tuple(sets), str(why))
        if k == 0:     # from every orientation: the stable orientations of every function
            X = unique_orientations(np.concatenate([np.asarray(p.stable) for p in reps]), period, tol=same)
        else:
            pads = None if padder is None else padder.pad_at(X, period)
            X = _outcomes(vote, period, reps, blocked, X + model.shift(previous, st), across=bounds is not None,
                          tol=same, pads=pads)
        sets.append(X)
        previous = st
    d = np.abs(wrap(X - final + 0.5 * period, period) - 0.5 * period)
    # the jaws merge rests closer than their class can tell apart (jaws._squeezes): their final may be one of those
    near = FINAL_TOL if bounds is None else max(FINAL_TOL, model.margin_floor(bounds))
    if len(X) == 1 and d[0] <= near:
        every = f" for every mu in {friction}" if model.uses_friction else ""
        if bounds is not None:
            every += f"{' and' if every else ''} for {tolerant.describe()}"
        spread = "" if bounds is None else f" +- {np.degrees(model.final_spread(bounds, final, period)):.3g}"
        return Proof(True, tuple(sets), f"proved: every orientation ends at {np.degrees(final):.6g}{spread} deg "
                     f"(modulo {np.degrees(period):g}){every}, by exact composition "
                     f"of the {len(steps)} step {'map' if made is not None else 'function'}"
                     f"{'s' if len(steps) != 1 else ''}{' of the class' if made is not None else ''}")
    shown = ", ".join(f"{np.degrees(v):.6g}" for v in X[:6]) + (", ..." if len(X) > 6 else "")
    return Proof(False, tuple(sets), f"not proved: after step {len(steps)} the part may be in "
                 f"{len(X)} orientation{'s' if len(X) != 1 else ''} ({shown} deg)")


@functools.lru_cache(maxsize=32)
def _class_members(drawn, tolerance, seed: int, n_parts: int, n_starts: int) -> tuple:
    """((member, starts), ...): the random parts of a tolerance class and their start orientations.

    They depend on the drawing, the tolerance and the seed only, so every
    plan checked on the same class (a designer moving the friction) gets the
    same parts back, and :func:`~feederplan.mechanics.vote.vote_curve`'s cache
    with them.
    """
    from ..geometry.tolerance import random_member

    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n_parts):
        member = random_member(drawn, tolerance, rng)
        start = rng.uniform(0.0, TWO_PI, n_starts)
        start.setflags(write=False)
        out.append((member, start))
    return tuple(out)


def check_class(tolerant, model, steps, final: float, period: float, friction: Friction, *,
                n_parts: int = CLASS_PARTS, n_starts: int = CLASS_STARTS, seed: int = 0) -> tuple:
    """(parts that ended right, parts tried): the plan re-simulated on random parts of the class.

    Each part is :func:`feederplan.geometry.tolerance.random_member` of the
    drawing, its own vote curve and step functions; a part ends right when
    every start, at the friction range's ends, ends within
    :data:`CLASS_END_TOL` of ``final`` modulo ``period``. The check of curved
    outlines, whose class the bounds do not prove.
    """
    from ..mechanics.vote import vote_curve

    model = feeder_model(model)
    good = 0
    for member, start in _class_members(tolerant.drawn, tolerant.tolerance, seed, n_parts, n_starts):
        vote = vote_curve(member)           # cached per member: the same members come back for every plan
        ok = True
        for mu in sorted({friction.mu_lo, friction.mu_hi}):
            x, _ = simulate(vote, model, steps, float(mu), start, part=member)
            d = np.abs(wrap(x - final + 0.5 * period, period) - 0.5 * period)
            ok = ok and bool(np.all(d <= CLASS_END_TOL))
        good += ok
    return good, n_parts

"""What a conveyor design meets on a real belt: the fence tips, the push distance, the belt width, tails.

The conveyor model (:mod:`feederplan.planning.conveyor`) treats every fence
as a push that ends with the part at rest against it, and the shift between
fences as exact. On a belt three more things happen (docs/simulation.md,
"The belt rig"); this module bounds each from the part's geometry, so that a
design says where it cannot cover them.

**Departure off a straight tip.** The part slides along the fence to its
downstream end. Once its resting edge overhangs the tip, the fence's force
can no longer pass through the centre of mass inside the contact, and the
part pivots about the tip: the belt drags it on, and its resting edge turns
towards the belt's motion. The tip pushes the edge only while the edge
still faces the oncoming belt (its angle to the motion is above 0); once
the edge runs with the belt, the tip no longer holds it back. So while the
tip stays on the resting edge, the part turns by at most beta, the fence's
angle, towards the belt's direction (anticlockwise off a left fence,
clockwise off a right one), and by anything from 0 to beta: the outcome
depends on the support pressure (Peshkin and Sanderson). The next fence's
funnel must hold the whole of that interval, one-sided; :func:`departures`
measures the room it leaves.

**Curved tails.** A tail (Brokowski, Peshkin and Goldberg 1995) continues the
fence in a curve that turns it, tangentially, towards the belt's motion.
The part's resting edge stays tangent to the curve as long as the curve
turns no faster than the part is sure to: at least c / (a^2 + c^2) per unit
the fence advances into it, c the distance from the centre of mass to where
the force meets the edge, which is at most d, the length of edge upstream of
that point (Peshkin and Sanderson 1988; :func:`tail_rate`). The belt
advances the fence into the part less and less as the fence turns towards
its motion, so the shortest such curve (:func:`tail_shape`) can only end at
an angle above 0: ``TAIL_END`` (2 deg). The part leaves it with its resting
edge at ``TAIL_END`` to the belt and then turns by at most that much more
(as off a straight tip), so its orientation after the fence is known to
within ``TAIL_END``: the planner takes the middle of that interval as the
fence's exit (:attr:`ConveyorStep.exit_offset
<feederplan.planning.conveyor.ConveyorStep.exit_offset>`) and keeps every
later fence at least ``TAIL_END / 2`` inside its funnel.

**Push distance.** A fence must be long enough for the part to finish
turning before its tip. From orientation phi the part turns at least
dphi / ds >= c / (a^2 + c^2) per unit the fence advances into it, c the
distance from the centre of mass to the line of force through the contact
(the same bound), so the advance to turn from phi0 to the stable
orientation is at most the integral of (a^2 + c^2) / c. While it advances
by s the part slides s (cot beta - tan theta) along the fence
(:func:`push_lengths`). The first fence takes any orientation, and one
within ``FIRST_MARGIN`` of a funnel boundary may need any distance: those
starts (a fraction :attr:`BeltCheck.first_uncovered` of all) are not counted.

**Belt width.** Parts arrive in the half of the belt on the first fence's
side (``INFEED``: an infeed guide), each later fence receives the part near
its own edge (where the fence before left it), and each fence reaches a
clearance short of the far edge; the length left to a part after it first
touches a fence grows with the belt's width. :func:`belt_check` finds the
narrowest belt on which every fence is long enough.

Lengths are in the part's units, angles in radians.

Examples
--------
>>> import feederplan as fp
>>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
>>> spec = fp.FeederSpec("conveyor", tails=False, belt_width=8.0)     # straight fences, a belt 8 wide
>>> plan = fp.solve(rect, fp.Friction(0.3), spec, n_starts=500)
>>> chk = belt_check(plan)
>>> [round(float(np.degrees(d.bound)), 2) for d in chk.departures]      # up to beta, off each straight tip
[59.15, 59.15]
>>> chk.departures[0].covered, round(chk.width_needed, 2), plan.belt_width    # room 18.4 deg; a wider belt
(False, 10.12, 8.0)
>>> plan = fp.solve(rect, fp.Friction(0.3), fp.FeederSpec("conveyor"), n_starts=500)   # the default
>>> [st.tail for st in plan.steps], [round(float(np.degrees(d.bound)), 2) for d in belt_check(plan).departures]
([True, True], [2.0, 2.0])
>>> plan.belt_width, belt_check(plan).narrow              # widened to what suffices, three figures
(16.0, False)

References
----------
.. [1] M. A. Peshkin and A. C. Sanderson, "The motion of a pushed, sliding workpiece",
   IEEE J. Robotics and Automation 4(6), 1988.
.. [2] M. A. Peshkin and A. C. Sanderson, "Planning robotic manipulation strategies for
   workpieces that slide", IEEE J. Robotics and Automation 4(5), 1988.
.. [3] M. Brokowski, M. Peshkin and K. Goldberg, "Optimal curved fences for part alignment on
   a belt", ASME J. Mechanical Design 117, 1995.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..mechanics.vote import TWO_PI, vote_curve, wrap
from .actions import tau_set

__all__ = ["fence_clearance", "fence_reaches", "drawn_fence_length", "Departure", "FenceLength", "Tail", "BeltCheck",
           "belt_check", "departures", "push_lengths", "tail_rate", "tail_shape", "tails", "support_radius",
           "TAIL_END", "INFEED", "FIRST_MARGIN"]

#: Parts arrive in this fraction of the belt's width on the first fence's side.
INFEED = 0.5
#: The first fence's push distance is bounded for starts at least this far (radians)
#: from a funnel boundary.
FIRST_MARGIN = np.radians(2.0)
#: Integration step (radians) of the push distance.
STEP = np.radians(0.05)
#: A curved tail ends at this angle to the belt's motion (radians): turning all the way to 0 would
#: take an infinite curve, since the belt presses the part against it less and less. 2 deg is within
#: what a resting edge tilts on a rigid body (docs/simulation.md); 5 deg left the L-bracket at mu = 0.3
#: without a tailed design.
TAIL_END = np.radians(2.0)
#: Points of a tail's polyline.
TAIL_POINTS = 48


@dataclass(frozen=True)
class Departure:
    """The rotation of the part as it leaves fence ``index`` (radians).

    Attributes
    ----------
    index : int
        The fence (0-based).
    sense : int
        +1 anticlockwise (a left fence), -1 clockwise (a right fence).
    bound : float
        The largest rotation off the fence's end: beta off a straight tip,
        ``TAIL_END`` off a tail.
    room : float
        How far the next fence's funnels let the part turn in ``sense``
        from where the fence's end leaves it and still end where the plan
        says (inf after the last fence).
    turn : float
        The tail's turn, beta - ``TAIL_END`` (0 for a straight fence): the
        part turns by ``turn`` along the tail, then by up to ``bound``.
    covered : bool
        ``room >= bound``.
    """

    index: int
    sense: int
    bound: float
    room: float
    turn: float = 0.0

    @property
    def covered(self) -> bool:
        return bool(self.room >= self.bound)

    @property
    def interval(self) -> tuple:
        """The rotation (radians, signed) from the orientation at the fence's straight end to the
        next fence: ``sense * [turn, turn + bound]``, ordered."""
        a, b = self.sense * self.turn, self.sense * (self.turn + self.bound)
        return (min(a, b), max(a, b))


@dataclass(frozen=True)
class FenceLength:
    """How far the part slides along fence ``index`` before it has surely finished turning.

    Attributes
    ----------
    index : int
    advance : float
        The largest advance of the fence into the part (Peshkin and
        Sanderson's bound) over the orientations it may arrive in.
    needed : float
        The slide along the fence that advance takes.
    available : float
        The length of straight fence left after the part first touches it.
    """

    index: int
    advance: float
    needed: float
    available: float

    @property
    def enough(self) -> bool:
        return bool(self.available >= self.needed)


@dataclass(frozen=True)
class Tail:
    """A fence's curved tail: the shortest curve along which the part surely stays aligned.

    The tail starts tangent to the fence at its straight end (angle beta to
    the belt's motion) and turns towards the belt's motion until its angle
    is ``TAIL_END``, its curvature at angle gamma the largest the part is
    sure to follow (:func:`tail_shape`).

    Attributes
    ----------
    beta : float
        The fence's angle (radians).
    rate : float
        The slowest turn per unit advance the part is sure of while aligned
        (1 / length; :func:`tail_rate`).
    points : ndarray, shape (k, 2)
        The curve from its start (excluded), in the fence's local frame:
        x along the belt's motion, y across the belt towards the far edge.
    length : float
        The curve's length.
    sense : int
        +1 it turns anticlockwise (a left fence), -1 clockwise.
    """

    beta: float
    rate: float
    points: np.ndarray
    length: float
    sense: int

    @property
    def drop(self) -> float:
        """How far the tail reaches further across the belt than the fence's straight end."""
        return float(self.points[-1, 1])

    @property
    def turn(self) -> float:
        """The tail's signed turn (radians): from beta to ``TAIL_END``."""
        return float(self.sense * (self.beta - TAIL_END))


@dataclass(frozen=True)
class BeltCheck:
    """A conveyor design checked against the belt (lengths in the part's units).

    Attributes
    ----------
    departures : tuple of Departure
    lengths : tuple of FenceLength
        Computed on the plan's belt.
    belt_width : float
        The plan's belt width.
    width_needed : float
        The narrowest belt on which every fence is long enough (inf when no
        width is).
    first_uncovered : float
        Fraction of the first fence's starts left out of its push distance
        (those within ``FIRST_MARGIN`` of a funnel boundary).
    same_side : tuple of int
        Indices k of fences followed by a fence on the same side: they stand
        as a staircase (:func:`fence_reaches`), each reaching further across.
    """

    departures: tuple
    lengths: tuple
    belt_width: float
    width_needed: float
    first_uncovered: float
    same_side: tuple = ()

    @property
    def uncovered(self) -> tuple:
        """The departures the next fence's funnels do not hold."""
        return tuple(d for d in self.departures if not d.covered)

    @property
    def narrow(self) -> bool:
        return bool(self.width_needed > self.belt_width * (1.0 + 1e-9))

    def warnings(self, units: str = "", suggest_tails: bool = True) -> list:
        """One line per problem, as ``solve`` prints them; ``suggest_tails`` names ``--tails`` as the cure
        (False when no design with tails exists)."""
        u = f" {units}" if units else ""
        out = []
        bad = self.uncovered
        cure = "; curved tails (--tails) leave the part aligned" if suggest_tails else ""
        if len(bad) <= 2:
            for d in bad:
                end = "tail's end" if d.turn else "straight tip"
                out.append(f"fence {d.index + 1}'s {end} can turn the part up to {np.degrees(d.bound):.1f} "
                           f"deg as it leaves, but fence {d.index + 2} holds only {np.degrees(d.room):.1f} deg of "
                           f"that: on a belt the design may fail{cure if not d.turn else ''}")
        else:       # one line for many
            pairs = ", ".join(f"{d.index + 1}: {np.degrees(d.bound):.1f}/{np.degrees(d.room):.1f}" for d in bad)
            out.append(f"the ends of {len(bad)} of {len(self.departures)} fences can turn the part as it "
                       "leaves by more than the next fence holds (fence: up to / holds, deg: "
                       f"{pairs}): on a belt the design may fail{cure}")
        if self.narrow:
            short = ", ".join(f"fence {f.index + 1} needs {f.needed:.3g}{u} and has "
                              + (f"{f.available:.3g}{u}" if f.available > 0 else "none")
                              for f in self.lengths if not f.enough)
            out.append(f"the belt is too narrow for the part to finish turning ({short}): a belt "
                       f"{self.width_needed:.4g}{u} wide suffices")
        return out

    def to_dict(self) -> dict:
        def deg(x):
            return None if not math.isfinite(x) else round(float(np.degrees(x)), 6)

        return {"departures": [{"fence": d.index + 1, "sense": d.sense, "bound_deg": deg(d.bound),
                                "turn_deg": deg(d.turn), "room_deg": deg(d.room), "covered": d.covered}
                               for d in self.departures],
                "lengths": [{"fence": f.index + 1, "advance": round(f.advance, 6), "needed": round(f.needed, 6),
                             "available": round(f.available, 6), "enough": f.enough} for f in self.lengths],
                "belt_width": self.belt_width,
                "width_needed": None if not math.isfinite(self.width_needed) else round(self.width_needed, 6),
                "first_uncovered": round(self.first_uncovered, 6),
                "same_side": [k + 1 for k in self.same_side]}


# ---------------------------------------------------------------------------
# The belt's geometry
# ---------------------------------------------------------------------------

def fence_clearance(part_size: float, belt_width: float) -> float:
    """How far short of the far edge of the belt a fence stops (the part's units), so the part can leave its end."""
    return float(min(max(1.3 * part_size, 0.12 * belt_width), 0.45 * belt_width))


def fence_reaches(sides, belt_width: float, part_size: float) -> tuple:
    """How far across the belt each fence reaches from its own edge (the part's units), for fences on ``sides``.

    A fence followed by one on the other side reaches to :func:`fence_clearance`
    short of the far edge: the part leaves it there, next to the other
    side's edge, where the next fence starts. A run of m fences on one side
    is a staircase: the part leaves each where it ends, so the next one on
    the same side must reach further. The run's reaches are spaced evenly
    from where the part comes in (the clearance, or the far side of the
    infeed lane for the first fence) to the clearance short of the far edge.

    Examples
    --------
    >>> [round(r, 6) for r in fence_reaches(["left", "right"], 8.0, 2.0)]      # alternating: all the way
    [5.4, 5.4]
    >>> [round(r, 6) for r in fence_reaches(["left", "left", "right"], 8.0, 2.0)]  # a staircase from the infeed
    [4.7, 5.4, 5.4]
    """
    from itertools import groupby

    W = float(belt_width)
    c = fence_clearance(part_size, W)
    out = []
    for _, run in groupby(sides):
        m = len(list(run))
        base = c if out else INFEED * W
        out += [float(base + (i + 1) * (W - c - base) / m) for i in range(m)]
    return tuple(out)


def drawn_fence_length(beta: float, belt_width: float, part_size: float) -> float:
    """A fence's length in the layout: from its edge of the belt to a clearance short of the far edge.

    Examples
    --------
    >>> round(drawn_fence_length(math.pi / 2, 8.0, 2.0), 6)     # a 2-unit part on a belt 8 wide
    5.4
    """
    return float((belt_width - fence_clearance(part_size, belt_width)) / math.sin(beta))


# ---------------------------------------------------------------------------
# The part's geometry against a fence
# ---------------------------------------------------------------------------

def support_radius(part) -> float:
    """a: the largest distance from the centre of mass to the part (its support lies within it)."""
    return float(np.max(np.linalg.norm(part.hull - part.com, axis=1)))


def _rotated(part, phi):
    c, s = math.cos(phi), math.sin(phi)
    q = part.hull - part.com
    return np.column_stack([q[:, 0] * c - q[:, 1] * s, q[:, 0] * s + q[:, 1] * c])


def _lever(part, phi: np.ndarray, tau: float) -> np.ndarray:
    """c(phi): distance from the centre of mass to the line of force through the lowest hull point."""
    q = part.hull - part.com
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    x = q[None, :, 0] * c - q[None, :, 1] * s
    y = q[None, :, 0] * s + q[None, :, 1] * c
    i = np.argmin(y, axis=1)
    r = np.arange(len(phi))
    return np.abs(x[r, i] * math.sin(tau) - y[r, i] * math.cos(tau))


def _advance(part, a: float, phi0: float, phi1: float, tau: float) -> float:
    """Peshkin and Sanderson's bound on the advance that turns the part from phi0 to phi1."""
    span = phi1 - phi0
    n = max(2, int(math.ceil(abs(span) / STEP)))
    mid = phi0 + (np.arange(n) + 0.5) * (span / n)
    c = np.maximum(_lever(part, mid, tau), 1e-12)
    return float(np.sum((a * a + c * c) / c) * abs(span) / n)


def _functions(vote, step):
    """The push functions of a fence over its friction range (one per topology cell of tau)."""
    t0, t1 = step.tau_range
    return tau_set(vote, t0, t1, ends=True, at=0.5 * (t0 + t1)).reps


def _stable_at(pf, phi):
    """The stable orientation of push function ``pf`` at ``phi`` (or None)."""
    for so in pf.orientations:
        d = abs(wrap(so.phi - phi + math.pi) - math.pi)
        if d < 1e-6:
            return so
    return None


def tail_rate(part, vote, step, friction) -> float:
    """The slowest turn per unit advance a part aligned against a curved fence is sure of.

    While the part stays aligned, the fence's force meets its resting edge
    at a distance c from the centre of mass, and the part turns at least at
    c / (a^2 + c^2) per unit advance (Peshkin and Sanderson). If the part
    lags behind the curve, that point moves upstream along the edge, up to
    its end at d, the length of edge upstream of where the force meets it
    (the friction tilts that point downstream by h tan theta; the smallest
    theta is the worst). The rate is sure up to c = min(d, a), so the part
    keeps up with a curve turning at most min(d, a) / (a^2 + min(d, a)^2)
    per unit advance, for every orientation it may rest in after the step.

    Examples
    --------
    >>> import feederplan as fp
    >>> rect = fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> plan = fp.solve(rect, fp.Friction(0.0), fp.FeederSpec("conveyor", tails=True), n_starts=500)
    >>> round(tail_rate(rect, fp.vote_curve(rect), plan.steps[-1], plan.friction), 4)   # a^2 = 1.25, d = 1
    0.4444
    """
    a = support_radius(part)
    theta = friction.theta_lo
    side = step.side
    downstream = -1.0 if side == "left" else 1.0       # the fence frame's x runs upstream on the left
    rate = 1.0 / (2.0 * a)
    for phi in step.orientations:
        for pf in _functions(vote, step):
            so = _stable_at(pf, phi)
            if so is None or so.edge is None:
                continue
            q = _rotated(part, so.phi)
            h = -float(q[:, 1].min())
            on = np.abs(q[:, 1] + h) < 1e-9 * max(part.size, 1.0) + 1e-12
            xs = q[on, 0]
            foot = downstream * h * math.tan(theta)
            d = min(max(float((xs.max() - foot) if side == "left" else (foot - xs.min())), 1e-12), a)
            rate = min(rate, d / (a * a + d * d))
    return float(rate)


def tail_shape(beta: float, rate: float, theta: float, end: float = TAIL_END, n: int = TAIL_POINTS):
    """(points, length): the shortest curve turning from beta to ``end`` that the part follows.

    At angle gamma to the belt's motion the belt advances the fence into the
    part by sin(gamma) cos(theta) / cos(gamma + theta) per unit slide along
    it (the slide is cot(gamma) - tan(theta) per unit advance), so a part
    sure to turn ``rate`` per unit advance follows a curvature of ``rate``
    times that. The shortest tail has exactly that curvature: with l the
    length along it, dl / dgamma = cos(gamma + theta) / (rate cos(theta)
    sin(gamma)), and its length is (ln(sin(beta) / sin(end)) - tan(theta)
    (beta - end)) / rate. The points (x along the belt's motion, y across it
    towards the far edge) are integrated in gamma.

    Examples
    --------
    >>> pts, L = tail_shape(np.radians(40.0), 0.5, 0.0)
    >>> round(L, 4), round(float(2 * np.log(np.sin(np.radians(40)) / np.sin(TAIL_END))), 4)
    (5.8267, 5.8267)
    >>> bool(np.all(np.diff(pts[:, 0]) > 0)), pts.shape
    (True, (48, 2))
    """
    g = np.linspace(beta, end, 8 * n + 1)
    dl = np.cos(g + theta) / (rate * math.cos(theta) * np.sin(g))
    # trapezoidal integration of the arc length and of its x and y in gamma (gamma decreasing)
    dg = g[0] - g[1]
    cx = 0.5 * (dl[1:] * np.cos(g[1:]) + dl[:-1] * np.cos(g[:-1])) * dg
    cy = 0.5 * (dl[1:] * np.sin(g[1:]) + dl[:-1] * np.sin(g[:-1])) * dg
    x, y = np.concatenate([[0.0], np.cumsum(cx)]), np.concatenate([[0.0], np.cumsum(cy)])
    pick = np.linspace(0, len(g) - 1, n + 1).round().astype(int)[1:]
    length = (math.log(math.sin(beta) / math.sin(end)) - math.tan(theta) * (beta - end)) / rate
    return np.column_stack([x[pick], y[pick]]), float(length)


def tails(plan) -> tuple:
    """Each fence's :class:`Tail` (None for a straight fence)."""
    part, vote = plan.part, vote_curve(plan.part)
    theta = plan.friction.theta_lo
    out = []
    for st in plan.steps:
        if not getattr(st, "tail", False):
            out.append(None)
            continue
        rate = tail_rate(part, vote, st, plan.friction)
        pts, length = tail_shape(float(st.beta), rate, theta)
        out.append(Tail(beta=float(st.beta), rate=rate, points=pts, length=length,
                        sense=1 if st.side == "left" else -1))
    return tuple(out)


# ---------------------------------------------------------------------------
# Departure, push distance, belt width
# ---------------------------------------------------------------------------

def _room(pfs, phis, sense: int, allowed, period: float) -> float:
    """How far each of ``phis`` may turn in ``sense`` and still end in ``allowed``, for every push function.

    Crossing into a neighbouring funnel is harmless when that funnel's
    stable orientation is among ``allowed`` (the orientations the plan
    holds after the fence, modulo ``period``): the plan's later fences
    orient every one of them.
    """
    room = np.inf
    for pf in pfs:
        b = np.asarray(pf.breakpoints)
        if len(b) == 0:
            continue
        stable = np.asarray(pf.stable)
        for phi in phis:
            x = float(wrap(phi))
            d = (b - x) % TWO_PI if sense > 0 else (x - b) % TWO_PI
            order = np.argsort(d)
            for i in order:         # cross the breakpoints in turn until a funnel ends elsewhere
                beyond = stable[i] if sense > 0 else stable[(i - 1) % len(b)]
                if not any(abs(float(wrap(beyond - o + 0.5 * period, period)) - 0.5 * period) < 1e-6 for o in allowed):
                    room = min(room, float(d[i]))
                    break
    return room


def departures(plan) -> tuple:
    """The :class:`Departure` of each fence of a conveyor ``plan``."""
    vote = vote_curve(plan.part)
    steps = plan.steps
    out = []
    for k, st in enumerate(steps):
        sense = 1 if st.side == "left" else -1
        tail = getattr(st, "tail", False)
        bound = TAIL_END if tail else float(st.beta)
        turn = float(st.beta) - TAIL_END if tail else 0.0
        if k + 1 == len(steps):
            room = np.inf
        else:
            nxt = steps[k + 1]
            leave = st.offset + sense * turn           # the frame the fence's end leaves the part in
            phis = [float(wrap(o + leave - nxt.offset)) for o in st.orientations]
            room = _room(_functions(vote, nxt), phis, sense, nxt.orientations, plan.part.period)
        out.append(Departure(k, sense, bound, room, turn))
    return tuple(out)


def _advances(plan, deps) -> list:
    """The largest advance each fence needs, over the orientations it may receive."""
    part, vote = plan.part, vote_curve(plan.part)
    a = support_radius(part)
    steps = plan.steps
    out = []
    for k, st in enumerate(steps):
        worst = 0.0
        for pf in _functions(vote, st):
            b = np.asarray(pf.breakpoints)
            if len(b) == 0:
                continue
            if k == 0:
                # every start at least FIRST_MARGIN inside its funnel: the worst are the funnels' ends
                starts = [(float(so.funnel[0] + FIRST_MARGIN), so.phi) for so in pf.orientations] + \
                         [(float(so.funnel[1] - FIRST_MARGIN), so.phi) for so in pf.orientations]
            else:
                prev = steps[k - 1]
                d = deps[k - 1]
                starts = []
                for o in prev.orientations:
                    phi = float(wrap(o + prev.exit_offset - st.offset))
                    if not d.covered:           # the fence may get anything: only the planned start counts
                        ends = [phi]
                    elif getattr(prev, "tail", False):      # the plan takes the middle of the tail's exit
                        ends = [phi - 0.5 * d.sense * d.bound, phi + 0.5 * d.sense * d.bound]
                    else:                       # a straight tip: from no turn to a turn of beta
                        ends = [phi, phi + d.sense * d.bound]
                    for e in ends:
                        so = pf.orientations[int(pf.funnel_index(e))]
                        lo, hi = so.funnel
                        x = so.phi + float(wrap(e - so.phi + math.pi) - math.pi)
                        starts.append((float(np.clip(x, lo, hi)), so.phi))
            for phi0, phi1 in starts:
                worst = max(worst, _advance(part, a, phi0, phi1, pf.tau))
        out.append(worst)
    return out


def _available(plan, k: int, width: float, tail_drop: float, reaches=None) -> float:
    """The straight length of fence k left after the part first touches it, on a belt ``width`` wide."""
    st = plan.steps[k]
    sides = [s.side for s in plan.steps]
    reaches = fence_reaches(sides, width, plan.part.size) if reaches is None else reaches
    reach = reaches[k] - tail_drop       # across the belt from its edge, straight section
    a = support_radius(plan.part)
    if k == 0:
        arrive = INFEED * width + a            # the far side of the infeed lane, plus the part's reach
    else:       # it left the previous fence's end: that far from this edge on the same side, else the rest
        arrive = (reaches[k - 1] if sides[k - 1] == sides[k] else width - reaches[k - 1]) + a
    return float((reach - arrive) / math.sin(st.beta))


def push_lengths(plan, width=None, deps=None, tls=None, advances=None) -> tuple:
    """The :class:`FenceLength` of each fence on a belt ``width`` wide (default: the plan's)."""
    width = float(plan.belt_width if width is None else width)
    deps = departures(plan) if deps is None else deps
    tls = tails(plan) if tls is None else tls
    advances = _advances(plan, deps) if advances is None else advances
    theta = plan.friction.theta_lo
    reaches = fence_reaches([st.side for st in plan.steps], width, plan.part.size)
    out = []
    for k, st in enumerate(plan.steps):
        slide = 1.0 / math.tan(st.beta) - math.tan(theta)
        drop = 0.0 if tls[k] is None else tls[k].drop      # the tail's reach across comes off the straight part
        out.append(FenceLength(k, advances[k], advances[k] * max(slide, 0.0),
                               _available(plan, k, width, drop, reaches)))
    return tuple(out)


def belt_check(plan) -> BeltCheck:
    """Departures, push distances and the narrowest belt of a conveyor ``plan``."""
    deps = departures(plan)
    tls = tails(plan)
    adv = _advances(plan, deps)

    def ok(w):
        return all(f.enough for f in push_lengths(plan, w, deps, tls, adv))

    W = float(plan.belt_width)
    lo, hi = 0.0, W
    if not ok(hi):
        hi = W
        for _ in range(60):
            hi *= 2.0
            if ok(hi):
                break
        else:
            hi = np.inf
    if math.isfinite(hi):
        for _ in range(60):
            if hi - lo <= 1e-4 * max(hi, 1e-12):
                break
            mid = 0.5 * (lo + hi)
            if ok(mid):
                hi = mid
            else:
                lo = mid
    vote = vote_curve(plan.part)
    n_b = max((len(pf.breakpoints) for pf in _functions(vote, plan.steps[0])), default=0)
    same = tuple(k for k in range(len(plan.steps) - 1) if plan.steps[k].side == plan.steps[k + 1].side)
    return BeltCheck(departures=deps, lengths=push_lengths(plan, W, deps, tls, adv), belt_width=W,
                     width_needed=float(hi), first_uncovered=float(min(1.0, 2.0 * FIRST_MARGIN * n_b / TWO_PI)),
                     same_side=same)

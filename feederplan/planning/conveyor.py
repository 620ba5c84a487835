"""The conveyor model: fixed fences across a moving belt, alternating sides.

A fence's push function depends on its side only (tau = 90 -+ theta while
the part slides along it); the fence angle beta sets the offset between
consecutive fences (docs/mechanics.md, "Conveyor fences"). The plan is the
forward search of :mod:`feederplan.planning.fences`. The allowed fence
angles are cut below the jamming angle of the friction
(:func:`usable_beta_range`).

References
----------
.. [1] R.-P. Berretty, K. Goldberg, M. H. Overmars, A. F. van der Stappen,
   "Computing fence designs for orienting parts", Comput. Geom. 10, 1998.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from ..errors import ConfigError, NoPlanError
from ..mechanics.friction import Friction
from ..mechanics.vote import VoteCurve, wrap
from ..tolerances import FINAL_TOL
from .actions import cached_push_function, resting_edge, tau_functions, tau_map, tau_set
from .arcs import StepMap
from .belt import TAIL_END, drawn_fence_length
from .fences import fence_plan
from .model import Column, FeederModel, ModelPlan, NotProved, Setting, deg, number, orientations_from_dict

__all__ = ["FenceSide", "ConveyorStep", "ConveyorModel", "fence_sides", "fence_taus", "usable_beta_range", "tail_exits",
           "DEFAULT_BETA_DEG", "JAM_MARGIN", "DEFAULT_BELT_FACTOR", "SIDES"]

#: The default fence angles (degrees), cut below the jamming angle of the friction.
DEFAULT_BETA_DEG = (10.0, 75.0)
#: The default beta range stays this far (radians) below the jamming angle.
JAM_MARGIN = np.radians(2.0)
#: Default belt width as a multiple of the part's size.
DEFAULT_BELT_FACTOR = 4.0
#: The belt's sides a fence can stand on.
SIDES = ("left", "right")


@dataclass(frozen=True)
class FenceSide:
    """A conveyor side: its step map and the fence offsets it allows (radians).

    The offset of a fence is o = pi - beta on the left and o = beta on the
    right; the part's orientation relative to the fence is phi = omega - o.
    """

    side: str
    map: StepMap | None
    offsets: tuple
    tau_lo: float
    tau_hi: float


def fence_taus(side: str, friction: Friction) -> tuple:
    """(tau_lo, tau_hi) of a fence on ``side``: 90 deg - theta on the left, 90 deg + theta on the right.

    Examples
    --------
    >>> [round(math.degrees(t), 2) for t in fence_taus("left", Friction(0.0, 1.0))]
    [45.0, 90.0]
    """
    tl, th = friction.theta_lo, friction.theta_hi
    if side == "left":
        return 0.5 * np.pi - th, 0.5 * np.pi - tl
    return 0.5 * np.pi + tl, 0.5 * np.pi + th


def fence_sides(vote: VoteCurve, period: float, friction: Friction, beta_range: tuple, slack: float = 0.0,
                grow: float = 0.0, bounds=None) -> dict:
    """The left and right fences' step maps and offset intervals.

    ``slack`` (radians, or a function of the tau interval) widens each side's
    tau interval, as for free pushes (:func:`feederplan.planning.push.push_actions`). For a
    polygon's tolerance class (``bounds``) each side's map comes from its bounds
    (:func:`~feederplan.planning.classes.class_step_map`, its blocked intervals grown by the
    largest tilt: the fence search carries no pads), and ``slack`` and ``grow`` are not used.

    Examples
    --------
    >>> from feederplan.geometry.part import make_part
    >>> from feederplan.mechanics.vote import vote_curve
    >>> vc = vote_curve(make_part([[0, 0], [2, 0], [2, 1], [0, 1]]))
    >>> s = fence_sides(vc, np.pi, Friction(0.0), (np.radians(10), np.radians(75)))
    >>> np.degrees(s["left"].offsets).round(6).tolist(), np.degrees(s["right"].offsets).round(6).tolist()
    ([105.0, 170.0], [10.0, 75.0])
    """
    blo, bhi = beta_range
    out = {}
    for side, O in (("left", (np.pi - bhi, np.pi - blo)), ("right", (blo, bhi))):
        t0, t1 = fence_taus(side, friction)
        if bounds is not None and vote.exact:
            from .classes import class_step_map

            m = class_step_map(vote, period, t0, t1, bounds, label=side, grow=True)
            out[side] = FenceSide(side, m, (float(O[0]), float(O[1])), t0, t1)
            continue
        sl = slack(t0, t1) if callable(slack) else slack
        ts = tau_set(vote, t0 - sl, t1 + sl, ends=sl == 0, at=0.5 * (t0 + t1))
        m = tau_map(vote, period, ts, label=side, grow=grow)
        out[side] = FenceSide(side, m, (float(O[0]), float(O[1])), ts.lo, ts.hi)
    return out


@functools.lru_cache(maxsize=8)
def _belt_check(plan):
    from .belt import belt_check

    return belt_check(plan)


def tail_exits_offset(side: str) -> float:
    """The exit offset of a fence with a curved tail on ``side`` (radians): the tail ends at
    TAIL_END to the belt and the part turns by up to that much more as it leaves, so the
    middle, TAIL_END / 2 short of a fence along the belt (:mod:`feederplan.planning.belt`).

    Examples
    --------
    >>> round(math.degrees(tail_exits_offset("left")), 6), round(math.degrees(tail_exits_offset("right")), 6)
    (179.0, 1.0)
    """
    half = 0.5 * TAIL_END
    return float(np.pi - half if side == "left" else half)


def tail_exits(spec) -> Optional[dict]:
    """The exit offset of each side's fences when they have curved tails (None without).

    Examples
    --------
    >>> from feederplan.planning.feeder import FeederSpec
    >>> tail_exits(FeederSpec("conveyor")) is None, sorted(tail_exits(FeederSpec("conveyor", tails=True)))
    (True, ['left', 'right'])
    """
    if not spec.tails:
        return None
    return {side: tail_exits_offset(side) for side in SIDES}


def tail_margin(spec) -> float:
    """The smallest margin of every fence after the first: the spec's, and with tails at least
    TAIL_END / 2 (the uncertainty of the exit the planner takes)."""
    return max(spec.min_margin, 0.5 * TAIL_END) if spec.tails else spec.min_margin


def usable_beta_range(beta_range: Optional[tuple], friction: Friction, *, where: str = "feeder") -> tuple:
    """(beta range, note): the allowed fence angles that let the part slide (radians).

    A fence at beta >= 90 deg - theta_max jams the part. The user states
    what the hardware allows (None: the default [10, 75] deg) and the physics
    narrows it: the range is cut to ``JAM_MARGIN`` below the jamming angle,
    with a note saying so (None when nothing was cut).

    Raises
    ------
    ConfigError
        When no allowed angle lets the part slide.

    Examples
    --------
    >>> r, note = usable_beta_range((np.radians(10), np.radians(75)), Friction(0.3))
    >>> np.degrees(r).round(2).tolist(), note
    ([10.0, 71.3], 'beta_deg cut to [10, 71.30]: steeper fences jam the part at mu = 0.3 (it slides only below 73.3 deg)')
    >>> usable_beta_range((np.radians(75), np.radians(80)), Friction(0.3), where="f.yaml: feeder")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: f.yaml: feeder.beta_deg: expected fence angles below 90 - theta_max = 73.3 deg (mu up to 0.3), got [75, 80]: every allowed fence jams the part
    """
    jam = 0.5 * np.pi - friction.theta_hi
    top = jam - JAM_MARGIN
    if beta_range is None:
        lo, hi = np.radians(DEFAULT_BETA_DEG[0]), min(np.radians(DEFAULT_BETA_DEG[1]), top)
        if hi <= lo:
            raise ConfigError(
                f"{where}.beta_deg: no default fence angle lets the part slide: the friction "
                f"(mu up to {friction.mu_hi:g}) jams it on any fence steeper than "
                f"{np.degrees(jam):.1f} deg; give beta_deg below that")
        return (float(lo), float(hi)), None
    lo, hi = beta_range
    if hi < jam:
        return (float(lo), float(hi)), None
    if top <= lo:
        raise ConfigError(
            f"{where}.beta_deg: expected fence angles below 90 - theta_max = {np.degrees(jam):.1f} deg "
            f"(mu up to {friction.mu_hi:g}), got [{np.degrees(lo):g}, {np.degrees(hi):g}]: "
            "every allowed fence jams the part")
    note = (f"beta_deg cut to [{np.degrees(lo):g}, {np.degrees(top):.2f}]: steeper fences jam the part "
            f"at mu = {friction} (it slides only below {np.degrees(jam):.1f} deg)")
    return (float(lo), float(top)), note


@dataclass(frozen=True)
class ConveyorStep:
    """One fence of a conveyor design (radians; degrees only in :meth:`to_dict`).

    Attributes
    ----------
    side : {"left", "right"}
        The side of the belt the fence is mounted on.
    beta : float
        The fence's angle to the belt's motion.
    fence_length : float
        Its length across the whole belt (belt width / sin beta), the part's units.
    drawn_length : float
        Its length in the layout: it stops a clearance short of the far
        edge, so the part can leave its end
        (:func:`feederplan.planning.belt.drawn_fence_length`).
    tau_range : (float, float)
        Effective force directions over the friction range.
    orientations : tuple of float
        Orientations still possible after the fence, relative to it.
    margin : float
        Smallest distance from a possible orientation to a funnel boundary
        (inf for the first fence, which takes any orientation).
    tail : bool
        The fence ends in a curved tail that turns it to run with the belt
        (:mod:`feederplan.planning.belt`): the part leaves with its resting
        edge along the belt.
    """

    side: str
    beta: float
    fence_length: float
    drawn_length: float
    tau_range: tuple
    orientations: tuple = ()
    margin: float = np.inf
    tail: bool = False

    direction_margin = np.inf

    @property
    def offset(self) -> float:
        """World angle (radians) of the fence's frame: pi - beta (left), beta (right)."""
        return float(np.pi - self.beta if self.side == "left" else self.beta)

    @property
    def exit_offset(self) -> float:
        """World angle (radians) of the frame the part leaves the fence in: its own
        (:attr:`offset`) for a straight fence; with a tail, the middle of where the tail
        leaves it, TAIL_END / 2 short of a fence along the belt (pi - TAIL_END / 2 on the
        left, TAIL_END / 2 on the right; :mod:`feederplan.planning.belt`)."""
        if not self.tail:
            return self.offset
        return tail_exits_offset(self.side)

    @property
    def tail_turn(self) -> float:
        """The rotation (radians, anticlockwise positive) the planner takes the tail to give the
        part: beta - TAIL_END / 2 on the left, minus that on the right, 0 without a tail."""
        return float(wrap(self.exit_offset - self.offset + np.pi) - np.pi)

    @property
    def push_direction(self) -> float:
        """The fence's motion relative to the part in the fence's frame (radians): the belt's
        motion seen from a fence at angle beta."""
        return float(self.beta if self.side == "left" else np.pi - self.beta)

    @classmethod
    def make(cls, side: str, beta: float, friction: Friction, belt_width: float, part_size: float,
             **fields) -> "ConveyorStep":
        """A fence with its lengths and effective directions computed from the belt and the part."""
        return cls(side=side, beta=float(beta), fence_length=float(belt_width / np.sin(beta)),
                   drawn_length=drawn_fence_length(beta, belt_width, part_size),
                   tau_range=fence_taus(side, friction), **fields)

    def to_dict(self) -> dict:
        """The fence in a plan file (degrees; lengths in the part's units)."""
        d = {"side": self.side, "beta_deg": deg(self.beta), "fence_length": float(self.fence_length),
             "drawn_length": float(self.drawn_length),
             "orientations_deg": [deg(o) for o in self.orientations], "margin_deg": deg(self.margin)}
        if self.tail:
            d["tail"] = True
        return d

    @classmethod
    def from_dict(cls, data: dict, *, where: str, friction: Friction, belt_width: float,
                  part_size: float) -> "ConveyorStep":
        """The fence from its :meth:`to_dict` form (its lengths follow from the belt)."""
        side = data.get("side")
        if side not in SIDES:
            raise ConfigError(f"{where}.side: expected 'left' or 'right', got {side!r:.40}")
        if "beta_deg" not in data:
            raise ConfigError(f"{where}.beta_deg: expected a number, got nothing")
        beta = np.radians(number(data["beta_deg"], f"{where}.beta_deg"))
        if not 0 < beta < 0.5 * np.pi:
            raise ConfigError(f"{where}.beta_deg: expected an angle strictly between 0 and 90, "
                              f"got {np.degrees(beta):g}")
        tail = data.get("tail", False)
        if not isinstance(tail, bool):
            raise ConfigError(f"{where}.tail: expected true or false, got {tail!r:.40}")
        return cls.make(side, beta, friction, belt_width, part_size, tail=tail,
                        orientations=orientations_from_dict(data, where))


#: The note of a design with straight fences where the spec left tails to the planner.
STRAIGHT_NOTE = ("no design with curved tails: {why}; these fences are straight (on a belt a part may turn as it "
                 "leaves a straight tip, see the warnings)")
#: The note of a design with fences on one side in a row where the spec left the sides to the planner.
SAME_SIDE_NOTE = ("no design with alternating sides: {why}; fences on one side in a row stand as a staircase, each "
                  "reaching further across the belt")


def _laid(steps, width: float, part_size: float) -> tuple:
    """``steps`` with their lengths on a belt ``width`` wide, each fence reaching as far as its place allows."""
    from .belt import fence_reaches

    reaches = fence_reaches([st.side for st in steps], width, part_size)
    return tuple(replace(st, fence_length=float(width / np.sin(st.beta)), drawn_length=float(r / np.sin(st.beta)))
                 for st, r in zip(steps, reaches))


def _round_up(x: float) -> float:
    """``x`` rounded up to three significant figures.

    Examples
    --------
    >>> _round_up(646.41), _round_up(18.07), _round_up(0.1234)
    (647.0, 18.1, 0.124)
    """
    step = 10.0 ** (math.floor(math.log10(x)) - 2)
    return float(round(math.ceil(x / step - 1e-9) * step, 12))


class ConveyorModel(FeederModel):
    """Fixed fences over a moving belt, alternating sides (Berretty et al.'s forward search).

    The search is exact for one friction value: every (arc, side, offset
    interval) state the fences can reach is explored breadth-first, so the
    first design found is the shortest (:mod:`feederplan.planning.fences`).
    Over a friction range it is sound but not exhaustive: "no design" is
    then "not found", not a proof.
    """

    name = "conveyor"
    nouns = ("fence", "fences")
    step_type = ConveyorStep
    settings = (Setting("beta_deg", "beta_range", "angle range", (0.0, 90.0)),
                Setting("alternate", "alternate", "bool"),
                Setting("belt_width", "belt_width", "length"),
                Setting("tails", "tails", "bool"))
    bitmap = True
    uses_belt = True
    range_search_exhaustive = False

    def prepare(self, spec, friction, part, *, where="feeder"):
        beta_range, note = usable_beta_range(spec.beta_range, friction, where=where)
        belt = spec.belt_width or DEFAULT_BELT_FACTOR * part.size
        return replace(spec, beta_range=beta_range, belt_width=float(belt)), (() if note is None else (note,))

    def lay_out(self, plan, asked):
        """The plan's fences laid out on its belt, the narrowest that suffices when ``asked`` gives no belt width.

        Fences on one side in a row stand as a staircase
        (:func:`~feederplan.planning.belt.fence_reaches`); ``asked`` None keeps
        the plan's belt (a plan file). The default belt (:data:`DEFAULT_BELT_FACTOR` part sizes) is widened,
        never narrowed, to :attr:`~feederplan.planning.belt.BeltCheck.width_needed`
        rounded up to three significant figures, with a note; a belt the user
        gives is kept, and :meth:`remarks` warns when it is too narrow.
        """
        if not plan.steps:
            return plan
        width, notes = plan.belt_width, plan.notes
        if asked is not None and asked.belt_width is None:     # the check reads the belt, not the drawn lengths
            need = self.belt_check(plan).width_needed
            if math.isfinite(need) and need > plan.belt_width:
                width = _round_up(need)
                u = f" {plan.part.units}" if plan.part.units else ""
                notes += (f"belt {width:g}{u} wide: the narrowest on which every fence is long enough for the part to "
                          f"finish turning in the worst case (the default, {plan.belt_width:g}{u}, is not; "
                          "feeder.belt_width sets it)",)
        return replace(plan, steps=_laid(plan.steps, width, plan.part.size), belt_width=width, notes=notes)

    def variants(self, spec):
        """The specs tried in turn, preferred first: what ``spec`` leaves to the planner (None) is chosen.

        Curved tails before straight fences, and alternating sides before
        fences on one side in a row (a staircase, which needs a wider belt).
        """
        tails = (True, False) if spec.tails is None else (spec.tails,)
        sides = (True, False) if spec.alternate is None else (spec.alternate,)
        return tuple(replace(spec, tails=t, alternate=a) for t in tails for a in sides)

    def variant_note(self, spec, chosen, failed):
        """Why ``chosen`` (one of :meth:`variants`) was taken: ``failed`` maps each variant tried before
        to its search's dead end (None when ``chosen`` is what ``spec`` asks for)."""
        words = {(v.tails, v.alternate): str(e).removeprefix("no plan exists: ") for v, e in failed.items()}
        notes = []
        if spec.tails is None and not chosen.tails:
            why = words.get((True, chosen.alternate), words.get((True, True)))
            notes.append(STRAIGHT_NOTE.format(why=why))
        if spec.alternate is None and not chosen.alternate:
            notes.append(SAME_SIDE_NOTE.format(why=words.get((chosen.tails, True))))
        return "; ".join(notes) or None

    def search(self, part, vote, friction, spec, *, where="feeder", bounds=None):
        """The shortest design of the first of :meth:`variants` that has one (:meth:`first_variant`).

        A later variant is taken only when the searches of those before end
        without a design; the plan's note says why (their own words: "no
        plan exists" is a proof that there is none).
        """
        found, _, note = self.first_variant(
            spec, lambda s: self._search(part, vote, friction, s, where=where, bounds=bounds))
        return found if note is None else replace(found, notes=found.notes + (note,))

    def shortest(self, part, vote, friction, spec, *, bounds=None):
        """The length of the shortest design of the first of :meth:`variants` that has one."""
        return self.first_variant(spec, lambda s: self._shortest(part, vote, friction, s, bounds=bounds))[0]

    def _search(self, part, vote, friction, spec, *, where="feeder", bounds=None):
        sides = self._sides(part, vote, friction, spec, bounds)
        try:
            fp = fence_plan(sides, alternate=spec.alternate, min_margin=tail_margin(spec),
                            max_length=spec.max_length, exits=tail_exits(spec))
        except NoPlanError as err:
            if friction.is_range and err.reason == "stuck":
                # the union over the range may hold orientations no single mu reaches: arcs are
                # sound there but not exhaustive (see feederplan.planning.fences), so this is no proof
                raise NoPlanError(f"no fence design found for every mu in {friction}: "
                                  f"{str(err).removeprefix('no plan exists: ')}; over a friction range "
                                  "the arc search is not exhaustive, so this is not a proof (a narrower "
                                  "range, or one friction value, may help)", reason="not found") from None
            raise
        steps = []
        for st in fp.steps:
            beta = np.pi - st.offset if st.side == "left" else st.offset
            steps.append(ConveyorStep.make(st.side, beta, friction, spec.belt_width, part.size,
                                           orientations=tuple(float(v) for v in st.orientations),
                                           margin=st.margin, tail=spec.tails))
        return ModelPlan(tuple(steps), part.period, float(steps[-1].orientations[0]))

    def _shortest(self, part, vote, friction, spec, *, bounds=None):
        sides = self._sides(part, vote, friction, spec, bounds)
        return fence_plan(sides, alternate=spec.alternate, min_margin=tail_margin(spec), lengths_only=True,
                          exits=tail_exits(spec)).length

    def _sides(self, part, vote, friction, spec, bounds):
        return fence_sides(vote, part.period, friction, spec.beta_range, 0.0 if bounds is None else bounds.slack,
                           self.margin_floor(bounds), bounds=bounds)

    def bitmap_step(self, part, action, friction, spec):
        side, beta = action
        return ConveyorStep.make(side, beta, friction, spec.belt_width, part.size, tail=spec.tails)

    def shift(self, previous, step):
        return (0.0 if previous is None else previous.exit_offset) - step.offset

    def step_function(self, part, vote, step, mu):
        theta = math.atan(mu)
        if step.beta >= 0.5 * np.pi - theta:      # the fence jams the part
            return None
        return cached_push_function(vote, 0.5 * np.pi - theta if step.side == "left" else 0.5 * np.pi + theta)

    def step_functions(self, part, vote, step, friction, index=0, bounds=None):
        if step.beta >= 0.5 * np.pi - friction.theta_hi:
            raise NotProved(f"not proved: fence {index + 1} at beta = {np.degrees(step.beta):.2f} deg "
                            f"jams the part at mu = {friction.mu_hi:g}")
        return tau_functions(vote, *fence_taus(step.side, friction), index, bounds)

    class_maps = True

    def class_map(self, part, vote, step, friction, bounds):
        from .classes import class_step_map

        if step.beta >= 0.5 * np.pi - friction.theta_hi:
            raise NotProved(f"not proved: a fence at beta = {np.degrees(step.beta):.2f} deg "
                            f"jams the part at mu = {friction.mu_hi:g}")
        return class_step_map(vote, part.period, *fence_taus(step.side, friction), bounds, grow=True)

    def resting(self, part, vote, period, final, step, tol=FINAL_TOL):
        return (*resting_edge(vote, period, final, *step.tau_range, tol), None)

    def world_orientation(self, plan) -> float:
        """The part's world orientation after the last fence (radians), its tail included."""
        return float(wrap(plan.final + plan.steps[-1].exit_offset))

    def columns(self, plan):
        return (Column("side", 5, lambda s: s.side), Column("beta", 8, lambda s: f"{np.degrees(s.beta):.2f}"),
                Column("across", 9, lambda s: f"{s.fence_length:.4g}"),
                Column("drawn", 9, lambda s: f"{s.drawn_length:.4g}"))

    def legend_text(self, plan):
        return (f"beta: fence angle to the belt's motion; across: the fence's length across a belt "
                f"{plan.belt_width:g} {plan.part.units} wide; drawn: its length in the layout (it stops short "
                "of the far edge, so the part can leave its end)")

    def final_extras(self, plan):
        return {"world_orientation_deg": deg(self.world_orientation(plan))}

    def plan_extras(self, plan):
        return {"belt_width": float(plan.belt_width), "belt": self.belt_check(plan).to_dict()}

    def belt_check(self, plan):
        """The design against the belt: departures, push distances, belt width (:mod:`feederplan.planning.belt`).

        Kept per plan (a plan is never changed), so its table and its JSON share one check.
        """
        return _belt_check(plan)

    def remarks(self, plan):
        from .belt import tails

        straight = any(STRAIGHT_NOTE.split(":")[0] in n for n in plan.notes)
        lines = [("warning", w) for w in self.belt_check(plan).warnings(plan.part.units, suggest_tails=not straight)]
        tl = [(k, t) for k, t in enumerate(tails(plan)) if t is not None]
        if tl:
            lines.append(("note", f"curved tails (length, reach across the belt; each ends {np.degrees(TAIL_END):g} "
                          "deg to the belt's motion): " + ", ".join(
                              f"fence {k + 1}: {t.length:.4g}, {t.drop:.4g} {plan.part.units}".rstrip() for k, t in tl)))
        return tuple(lines)

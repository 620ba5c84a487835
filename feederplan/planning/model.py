"""The feeder-model protocol: what one kind of step can do, as one object.

A *feeder model* is a kind of orienting step: a free push, a conveyor fence,
a squeeze, a push-grasp. Everything that differs between them lives in one
subclass of :class:`FeederModel` in one module (:mod:`~feederplan.planning.push`,
:mod:`~feederplan.planning.conveyor`, :mod:`~feederplan.planning.jaws`), and
the rest of the library asks the model object it gets from the registry
(:func:`feeder_model`), never compares names. Adding a model is one module
and one line in :mod:`feederplan.planning.registry` (docs/planning.md,
"Adding a feeder model").

The protocol, in the order the pipeline uses it:

* **settings**: the ``feeder:`` keys the model reads (:class:`Setting`,
  with their limits), and :meth:`FeederModel.prepare`, which narrows the
  settings to what the physics allows (the conveyor cuts fence angles
  below jamming);
* **search**: :meth:`FeederModel.search` (the shortest, largest-margin plan
  as typed steps) and :meth:`FeederModel.shortest` (its length only);
* **concrete steps**: :meth:`FeederModel.shift` (the rotation before a
  step), :meth:`FeederModel.step_function` (what a step does at one
  friction value: the re-simulation) and :meth:`FeederModel.step_functions`
  (what it may do over a friction range: the proof);
* **the result**: :meth:`FeederModel.final_period`,
  :meth:`FeederModel.resting` (what the part rests on at the end), the
  model's typed step (``step_type``, with ``to_dict``/``from_dict``),
  its table columns (:class:`Column`) and wording.

Model classes hold data and mechanics only; readers, writers, pictures and
simulators keep small adapters keyed by the model object.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np

from ..errors import ConfigError, NoPlanError, close_matches
from .registry import MODELS, load_model

__all__ = ["FeederModel", "Setting", "Column", "ModelPlan", "NotProved", "feeder_model",
           "model_names", "registered_models", "check_model_name", "deg", "number", "orientations_from_dict"]


@dataclass(frozen=True)
class Setting:
    """One ``feeder:`` key a model reads.

    Attributes
    ----------
    key : str
        The key in the part file (``"delta_deg"``).
    attr : str
        The :class:`~feederplan.planning.feeder.FeederSpec` attribute it sets.
    kind : {"angle range", "bool", "length"}
        How the value is read: a range [min, max] of degrees strictly
        between ``limits``, true/false, or a positive length in the part's units.
    limits : tuple
        ``(lo, hi)`` for an angle range (degrees, exclusive).
    """

    key: str
    attr: str
    kind: str
    limits: tuple = ()


@dataclass(frozen=True)
class Column:
    """One column of a model's plan table: its title, width and cell text."""

    title: str
    width: int
    cell: Callable


@dataclass(frozen=True)
class ModelPlan:
    """What a model's search returns: typed steps, their period and notes.

    Attributes
    ----------
    steps : tuple
        The model's typed steps (radians).
    period : float
        The period (radians) of the final orientation.
    final : float
        The final orientation, relative to the last step's frame (radians).
    notes : tuple of str
        What the search chose and why, printed with the plan (e.g. straight
        fences where no design with curved tails exists).
    """

    steps: tuple
    period: float
    final: float
    notes: tuple = ()


class NotProved(Exception):
    """A step that the exact composition cannot take (its text is the proof's detail)."""


class FeederModel(abc.ABC):
    """The protocol every feeder model follows (one instance per model, in the registry).

    Attributes
    ----------
    name : str
        The model's name in part files, the CLI and JSON.
    nouns : (str, str)
        What one step is called, singular and plural ("push", "pushes").
    step_type : type or tuple of type
        The model's typed step(s).
    uses_friction : bool
        False for a model whose outcome does not depend on mu (frictionless
        jaws): its output says nothing of friction.
    settings : tuple of Setting
        The ``feeder:`` keys the model reads (besides ``model``,
        ``max_length`` and ``min_margin_deg``, which every model reads).
    bitmap : bool
        The seed paper's bitmap planner plans this model too.
    uses_belt : bool
        The plan's steps stand over a belt of a width (``belt_width``).
    range_search_exhaustive : bool
        Its search over a friction range is exhaustive, so "no plan" there
        is a proof (conveyor fences: sound but not exhaustive).
    legend : str
        The line under the plan table that explains its columns.
    """

    name: str = ""
    nouns: tuple = ("step", "steps")
    step_type: type = object
    uses_friction: bool = True
    settings: tuple = ()
    bitmap: bool = False
    uses_belt: bool = False
    range_search_exhaustive: bool = True
    legend: str = ""

    def __repr__(self) -> str:
        return f"<feeder model {self.name!r}>"

    def noun(self, n: int) -> str:
        """The step's name for ``n`` steps (``"1 push"``, ``"3 pushes"``)."""
        return self.nouns[n != 1]

    # -- settings ---------------------------------------------------------------------------
    def prepare(self, spec, friction, part, *, where: str = "feeder"):
        """(spec, notes): the settings narrowed to what the physics allows at ``friction``.

        The default changes nothing.
        """
        return spec, ()

    def variants(self, spec) -> tuple:
        """The specs to plan with, in order of preference: the first that has a plan is taken.

        The default is ``spec`` alone; the conveyor tries curved tails before
        straight fences when ``spec.tails`` is None, and alternating sides
        first when ``spec.alternate`` is None.
        """
        return (spec,)

    def first_variant(self, spec, attempt: Callable) -> tuple:
        """(result, variant, note): ``attempt(variant)`` for the first of :meth:`variants` that raises no
        NoPlanError, with :meth:`variant_note`; the last variant's NoPlanError when none has a plan."""
        variants = self.variants(spec)
        failed = {}
        for k, s in enumerate(variants):
            try:
                result = attempt(s)
            except NoPlanError as err:
                if k + 1 == len(variants):
                    raise
                failed[s] = err
                continue
            return result, s, self.variant_note(spec, s, failed)

    def variant_note(self, spec, chosen, failed) -> Optional[str]:
        """The note of a plan made with ``chosen``, one of :meth:`variants` of ``spec``, after
        ``failed`` (variant -> NoPlanError) had none; None when there is nothing to say."""
        return None

    def lay_out(self, plan, asked):
        """The verified ``plan`` as laid out on the hardware; ``asked`` is the spec before :meth:`prepare`.

        The default changes nothing; the conveyor widens a default belt to
        the narrowest one on which every fence is long enough.
        """
        return plan

    # -- search -----------------------------------------------------------------------------
    @abc.abstractmethod
    def search(self, part, vote, friction, spec, *, where: str = "feeder", bounds=None) -> ModelPlan:
        """The shortest plan with the largest margin (raises NoPlanError when none exists).

        With ``bounds`` (:class:`~feederplan.geometry.tolerance.ToleranceBounds`)
        the plan holds for every part of the tolerance class: each step's
        tau interval is widened by ``bounds.tau`` and its margin is at least
        :meth:`margin_floor`.
        """

    @abc.abstractmethod
    def shortest(self, part, vote, friction, spec, *, bounds=None) -> int:
        """The length of the shortest plan (no margin search; raises NoPlanError)."""

    def margin_floor(self, bounds) -> float:
        """How far (radians) a tolerance class's parts may enter a step off the planned orientations.

        The orientations before a step are rests of the step before, and a
        part of the class rests on its own copy of the edge, turned by up to
        ``bounds.orientation``: every blocked interval of the step's map grows
        by that. The step's own funnel boundaries need no more: a part's
        divergent boundaries lie in the sweep of the widened tau interval
        (``bounds.tau`` covers the contact's turn and the edge's tilt), and
        its rests are the drawing's possible rests, each turned by its edge's
        tilt (docs/tolerance.md). A plan's margins are what is left beyond the
        class.
        """
        return 0.0 if bounds is None else float(bounds.orientation)

    #: True when the model's steps have maps for a whole tolerance class (:meth:`class_map`), which its
    #: search and its proof use for a polygon's class.
    class_maps: bool = False

    def class_map(self, part, vote, step, friction, bounds):
        """The step's map for every part of the class ``bounds`` (:func:`~feederplan.planning.classes.class_step_map`),
        which the proof composes (its rests carry pads, or its blocked intervals are grown); None where a
        part of the class may roll. Raises NotProved where the step cannot work (a fence that jams)."""
        raise NotImplementedError(f"{self.name}: no class maps")

    def rest_pads(self, bounds):
        """The tolerance bounds whose per-rest offsets (:meth:`~feederplan.geometry.tolerance.ToleranceBounds.pad_at`)
        the model's maps carry (:attr:`~feederplan.planning.arcs.StepMap.pads`), or None: the model grows
        its blocked intervals by :meth:`margin_floor` instead."""
        return None

    def indistinct(self, bounds) -> float:
        """Rests closer than this (radians) are one for a tolerance class (the proof merges them as the
        model's step maps do); 0: the free pushes and fences keep every rest apart."""
        return 0.0

    def final_spread(self, bounds, final: float, period: float) -> float:
        """How far (radians) a part of a tolerance class may end from the plan's final orientation ``final``.

        It rests on its own copy of the final edge, which has turned by up to
        that edge's tilt (a vertex it may have on its hull that the drawing
        does not included: :meth:`~feederplan.geometry.tolerance.ToleranceBounds.pad_at`).
        """
        return 0.0 if bounds is None else float(bounds.pad_at([final], period)[0])

    def bitmap_step(self, part, action, friction, spec):
        """A step of the bitmap planner's plan from its (shift, direction or side) pair."""
        raise ConfigError(f"planner: the bitmap planner plans pushes and fences, got model {self.name!r}")

    # -- concrete steps ---------------------------------------------------------------------
    @abc.abstractmethod
    def shift(self, previous, step) -> float:
        """Rotation (radians) of the part relative to ``step``'s frame before it.

        ``previous`` is the step before (None for the first): an orientation
        relative to the previous step's frame, plus this shift, is relative
        to this step's.
        """

    @abc.abstractmethod
    def step_function(self, part, vote, step, mu: float):
        """The step's function at friction ``mu`` (callable on orientations, with
        ``margin``, ``stable`` and ``breakpoints``), or None where the step jams the part."""

    @abc.abstractmethod
    def step_functions(self, part, vote, step, friction, index: int = 0, bounds=None) -> tuple:
        """(functions, blocked) of the step over a friction range, for the exact proof.

        ``functions`` are one step function per topology cell (their union
        is every outcome), ``blocked`` the arrays (lo, hi) of orientations
        whose outcome may change inside the range. Raises :class:`NotProved`
        with the reason when the composition cannot take the step
        (``index`` is the step's place in the plan, for that reason). With
        ``bounds`` the functions and blocked intervals cover the tolerance
        class (:meth:`search`).
        """

    def final_period(self, part, steps) -> float:
        """The period (radians) of the plan's final orientation (the part's symmetry)."""
        return part.period

    @abc.abstractmethod
    def resting(self, part, vote, period, final, step, tol: float = 1e-6) -> tuple:
        """(edge, contact, jaw contacts or None) of the final orientation after ``step`` (a stable
        orientation within ``tol`` radians of ``final``)."""

    # -- output -----------------------------------------------------------------------------
    @abc.abstractmethod
    def columns(self, plan) -> tuple:
        """The :class:`Column` of the plan table between the step number and the margin."""

    def legend_text(self, plan) -> str:
        """The line under the plan table."""
        return self.legend

    def final_extras(self, plan) -> dict:
        """Model-specific keys of the JSON ``final`` object."""
        return {}

    def final_touches(self, plan):
        """What touches each side of the final rest, for a model where the part rests on no single
        fence (parallel jaws): ``(which, kind, points)`` triples, or None (the part rests on
        ``plan.final_edge``)."""
        return None

    def plan_extras(self, plan) -> dict:
        """Model-specific top-level keys of the plan's JSON."""
        return {}

    def remarks(self, plan) -> tuple:
        """Model-specific lines about the plan in the hardware, as ``solve`` prints them:
        ``(kind, text)`` pairs, kind ``"warning"`` or ``"note"``."""
        return ()

    def step_from_dict(self, data: dict, *, where: str, friction, belt_width: float, part_size: float):
        """A typed step from its ``to_dict`` form (raises ConfigError naming the key ``where``)."""
        return self.step_type.from_dict(data, where=where, friction=friction, belt_width=belt_width,
                                        part_size=part_size)


def model_names() -> tuple:
    """The registered models' names, in registration order."""
    return tuple(MODELS)


def registered_models() -> tuple:
    """The registered model objects, in registration order (every model's module is imported)."""
    return tuple(load_model(name) for name in MODELS)


def check_model_name(name, where: str = "feeder.model") -> str:
    """``name`` if it names a registered model, else a ConfigError with a did-you-mean."""
    if isinstance(name, str) and name in MODELS:
        return name
    near = close_matches(str(name), list(MODELS), n=1)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    raise ConfigError(f"{where}: expected one of {', '.join(repr(m) for m in MODELS)}, got {name!r}{hint}")


def feeder_model(name, where: str = "feeder.model") -> FeederModel:
    """The registered model called ``name`` (a FeederModel passes through).

    Examples
    --------
    >>> feeder_model("conveyor").nouns
    ('fence', 'fences')
    >>> feeder_model("pushh")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: feeder.model: expected one of 'push', 'conveyor', 'squeeze', 'push-grasp', got 'pushh' (did you mean 'push'?)
    """
    if isinstance(name, FeederModel):
        return name
    return load_model(check_model_name(name, where))


def deg(x) -> Optional[float]:
    """Degrees, rounded to 1e-9 deg (None for an infinite value): the JSON's angles."""
    x = float(x)
    return float(np.round(np.degrees(x), 9)) if np.isfinite(x) else None


def number(v, where: str) -> float:
    """``v`` as a finite float, else a ConfigError naming ``where`` (plan files).

    Examples
    --------
    >>> number(3, "plan.yaml: mu")
    3.0
    >>> number("x", "plan.yaml: mu")
    Traceback (most recent call last):
    ...
    feederplan.errors.ConfigError: plan.yaml: mu: expected a finite number, got 'x'
    """
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
        raise ConfigError(f"{where}: expected a finite number, got {v!r:.40}")
    return float(v)


def orientations_from_dict(data: dict, where: str) -> tuple:
    """A step's ``orientations_deg`` (optional) in radians."""
    return tuple(float(np.radians(number(o, f"{where}.orientations_deg"))) for o in data.get("orientations_deg", []))

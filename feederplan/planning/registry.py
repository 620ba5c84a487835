"""The registry of feeder models: the one place a model is added.

Every part of feederplan that differs by model asks the model object it
gets from :func:`feederplan.planning.model.feeder_model`; the CLI's choices
come from :func:`~feederplan.planning.model.model_names`. A new model is one
module (a :class:`~feederplan.planning.model.FeederModel` subclass, see
docs/planning.md, "Adding a feeder model") and one line in :data:`MODELS`.

A model is named here by its module and class, and made the first time it
is asked for (:func:`load_model`): a command that plans with pushes never
imports the conveyor's fence search or the jaws' squeeze functions. Each
model is made once; ``PUSH``, ``CONVEYOR``, ``SQUEEZE`` and ``PUSH_GRASP``
(each model's name in capitals) are the same objects.

Examples
--------
>>> from feederplan.planning.model import feeder_model, model_names
>>> model_names()
('push', 'conveyor', 'squeeze', 'push-grasp')
>>> from feederplan.planning.registry import CONVEYOR
>>> CONVEYOR is feeder_model("conveyor")
True
"""

from __future__ import annotations

import importlib

#: Every model: its name -> (its module of :mod:`feederplan.planning`, its class), in the order of the CLI's choices.
MODELS = {
    "push": ("push", "PushModel"),
    "conveyor": ("conveyor", "ConveyorModel"),
    "squeeze": ("jaws", "SqueezeModel"),
    "push-grasp": ("jaws", "PushGraspModel"),
}

__all__ = ["MODELS", "load_model", *(name.upper().replace("-", "_") for name in MODELS)]

_MADE: dict = {}


def load_model(name: str):
    """The model called ``name`` (a key of :data:`MODELS`), made on first use and the same object after.

    Raises
    ------
    KeyError
        ``name`` is not a registered model (:func:`~feederplan.planning.model.check_model_name`
        says so to users).
    """
    model = _MADE.get(name)
    if model is None:
        module, cls = MODELS[name]
        made = getattr(importlib.import_module(f"{__package__}.{module}"), cls)()
        if made.name != name:
            raise ValueError(f"registry: {cls} is called {made.name!r}, registered as {name!r}")
        model = _MADE.setdefault(name, made)    # two threads asking at once get one object
    return model


def __getattr__(attr: str):
    """``PUSH``, ``CONVEYOR``, ...: the model whose name this is in capitals."""
    name = attr.lower().replace("_", "-")
    if attr.isupper() and name in MODELS:
        return load_model(name)
    raise AttributeError(f"module {__name__!r} has no attribute {attr!r}")

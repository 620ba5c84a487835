"""The registry of feeder models: the one place a model is added.

Every part of feederplan that differs by model asks the model object it
gets from :func:`feederplan.planning.model.feeder_model`; the CLI's choices
come from :func:`~feederplan.planning.model.model_names`. A new model is one
module (a :class:`~feederplan.planning.model.FeederModel` subclass, see
docs/planning.md, "Adding a feeder model") and one line below.

Examples
--------
>>> from feederplan.planning.model import model_names
>>> model_names()
('push', 'conveyor', 'squeeze', 'push-grasp')
"""

from __future__ import annotations

from .conveyor import ConveyorModel
from .jaws import PushGraspModel, SqueezeModel
from .model import register_model
from .push import PushModel

__all__ = ["PUSH", "CONVEYOR", "SQUEEZE", "PUSH_GRASP"]

PUSH = register_model(PushModel())
CONVEYOR = register_model(ConveyorModel())
SQUEEZE = register_model(SqueezeModel())
PUSH_GRASP = register_model(PushGraspModel())

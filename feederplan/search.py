"""Breadth-first search for the shortest plan, written against a successor function.

The search knows nothing of geometry: a model gives ``initial()`` and
``successors(state)`` (lists of ``(action, state, margin)``), ``key(state)``
(hashable, equal for equivalent states) and ``orientations(state)``. A
state is a goal when one orientation is left. Among the shortest plans the
one whose smallest step margin is largest is returned.

References
----------
.. [1] K. Y. Goldberg, "Orienting polygonal parts without sensors",
   Algorithmica 10, 1993 (breadth-first search over orientation sets).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from .errors import NoPlanError

__all__ = ["SearchNode", "shortest_plan", "MAX_STATES"]

#: Stop when a level would hold more states than this.
MAX_STATES = 200_000


@dataclass(frozen=True, eq=False)
class SearchNode:
    """A state reached by a sequence of actions."""

    state: Any
    action: Any
    parent: Optional["SearchNode"]
    margin: float          # smallest orientation margin along the path (radians)
    depth: int

    def path(self) -> list["SearchNode"]:
        out, n = [], self
        while n is not None:
            out.append(n)
            n = n.parent
        return out[::-1]


def _score(node: SearchNode):
    dm = getattr(node.action, "direction_margin", np.inf)
    return (node.margin, dm)


def shortest_plan(model, max_length: int, *, max_states: int = MAX_STATES) -> SearchNode:
    """The goal node of a shortest plan with the largest margin.

    Raises
    ------
    NoPlanError
        When no sequence of at most ``max_length`` steps leaves one orientation.
    """
    level = {}
    for action, state, margin in model.initial():
        k = model.key(state)
        node = SearchNode(state, action, None, margin, 1)
        if k not in level or _score(level[k]) < _score(node):
            level[k] = node
    if not level:
        raise NoPlanError("no admissible action has a stable orientation: every push rolls the part",
                          reason="rolls")
    seen = set(level)
    for depth in range(1, max_length + 1):
        goals = [n for n in level.values() if len(model.orientations(n.state)) == 1]
        if goals:
            return max(goals, key=_score)
        if depth == max_length:
            break
        # all successors first: keys (the costly part) only when no goal is found
        found = []
        for node in level.values():
            for action, state, margin in model.successors(node.state):
                found.append((node, action, state, margin))
        goals = [SearchNode(s, a, n, min(n.margin, m), depth + 1)
                 for n, a, s, m in found if len(model.orientations(s)) == 1]
        if goals:
            return max(goals, key=_score)
        nxt = {}
        for node, action, state, margin in found:
            k = model.key(state)
            if k in seen:
                continue
            cand = SearchNode(state, action, node, min(node.margin, margin), depth + 1)
            old = nxt.get(k)
            if old is None or _score(old) < _score(cand):
                nxt[k] = cand
            if len(nxt) > max_states:
                raise NoPlanError(f"search stopped: more than {max_states} states at depth {depth + 1}",
                                  reason="too many states")
        if not nxt:
            smallest = min(len(model.orientations(n.state)) for n in level.values())
            raise NoPlanError(
                f"no plan exists: no action reduces the uncertainty below {smallest} orientations",
                reason="stuck")
        seen.update(nxt)
        level = nxt
    smallest = min(len(model.orientations(n.state)) for n in level.values())
    raise NoPlanError(f"no plan of at most {max_length} steps: the best leaves {smallest} orientations",
                      reason="length")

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
#: Most mutually non-dominated nodes kept for one key.
MAX_PER_KEY = 6


@dataclass(frozen=True, eq=False)
class SearchNode:
    """A state reached by a sequence of actions."""

    state: Any
    action: Any
    parent: Optional["SearchNode"]
    margin: float          # smallest orientation margin along the path (radians)
    depth: int
    step_margin: float = float("inf")   # this step's own margin

    def path(self) -> list["SearchNode"]:
        out, n = [], self
        while n is not None:
            out.append(n)
            n = n.parent
        return out[::-1]


def _score(node: SearchNode):
    dm = getattr(node.action, "direction_margin", np.inf)
    return (node.margin, dm)


def _covers(model, a, b) -> bool:
    """Whether state ``a`` can do all that state ``b`` (of the same key) can."""
    f = getattr(model, "covers", None)
    return True if f is None else f(a, b)


def _insert(model, bucket: list, cand: SearchNode) -> None:
    """Keep the nodes of one key that no other node dominates."""
    sc = _score(cand)
    for e in bucket:
        if _score(e) >= sc and _covers(model, e.state, cand.state):
            return
    bucket[:] = [e for e in bucket if not (sc >= _score(e) and _covers(model, cand.state, e.state))]
    bucket.append(cand)
    if len(bucket) > MAX_PER_KEY:
        bucket.sort(key=_score, reverse=True)
        del bucket[MAX_PER_KEY:]


def _prune(model, level: dict) -> dict:
    """Drop nodes the model says are dominated by others of the level (``model.dominated``)."""
    f = getattr(model, "dominated", None)
    if f is None:
        return level
    nodes = [n for b in level.values() for n in b]
    drop = f([n.state for n in nodes], [_score(n) for n in nodes])
    if not drop.any():
        return level
    out = {}
    for n, d in zip(nodes, drop):
        if not d:
            out.setdefault(model.key(n.state), []).append(n)
    return out


def shortest_plan(model, max_length: int, *, max_states: int = MAX_STATES,
                  min_margin: float = 0.0) -> SearchNode:
    """The goal node of a shortest plan with the largest margin.

    A model may define ``covers(a, b)``: state ``a`` can do all that state
    ``b`` of the same key can (default: always). Nodes of one key that
    neither covers with a better margin are all kept. A model may also define
    ``dominated(states, scores)``: a boolean mask of the states that another
    state of the level makes redundant (it can do all they can, with no
    smaller margin so far).

    Raises
    ------
    NoPlanError
        When no sequence of at most ``max_length`` steps leaves one orientation.
    """
    level = {}
    for action, state, margin in model.initial():
        _insert(model, level.setdefault(model.key(state), []),
                SearchNode(state, action, None, margin, 1, margin))
    if not level:
        raise NoPlanError("no admissible action has a stable orientation: every push rolls the "
                          "part or leaves it translating without turning", reason="rolls")
    level = _prune(model, level)
    seen = {k: [n.state for n in b] for k, b in level.items()}
    for depth in range(1, max_length + 1):
        nodes = [n for b in level.values() for n in b]
        goals = [n for n in nodes if len(model.orientations(n.state)) == 1]
        if goals:
            return max(goals, key=_score)
        if depth == max_length:
            break
        # all successors first: keys (the costly part) only when no goal is found
        found = []
        for node in nodes:
            for action, state, margin in model.successors(node.state):
                if margin >= min_margin:
                    found.append((node, action, state, margin))
        goals = [SearchNode(s, a, n, min(n.margin, m), depth + 1, m)
                 for n, a, s, m in found if len(model.orientations(s)) == 1]
        if goals:
            return max(goals, key=_score)
        nxt = {}
        for node, action, state, margin in found:
            k = model.key(state)
            if any(_covers(model, old, state) for old in seen.get(k, ())):
                continue
            _insert(model, nxt.setdefault(k, []),
                    SearchNode(state, action, node, min(node.margin, margin), depth + 1, margin))
            if len(nxt) > max_states:
                raise NoPlanError(f"search stopped: more than {max_states} states at depth {depth + 1}",
                                  reason="too many states")
        if not nxt:
            smallest = min(len(model.orientations(n.state)) for n in nodes)
            safe = (f" while keeping {np.degrees(min_margin):g} deg from every funnel boundary"
                    if min_margin > 0 else "")
            raise NoPlanError(
                f"no plan exists: no action reduces the uncertainty below {smallest} orientations{safe}",
                reason="stuck")
        nxt = _prune(model, nxt)
        for k, b in nxt.items():
            seen.setdefault(k, []).extend(n.state for n in b)
        level = nxt
    smallest = min(len(model.orientations(n.state)) for b in level.values() for n in b)
    steps = "step" if max_length == 1 else "steps"
    safe = f" with margins of at least {np.degrees(min_margin):g} deg" if min_margin > 0 else ""
    raise NoPlanError(f"no plan of at most {max_length} {steps}{safe}: the best leaves {smallest} "
                      "orientations", reason="length")

"""Geometry of a conveyor fence layout: where the fences stand and where the part goes.

The belt (width ``plan.belt_width``, the part's units) runs in +x with its
centre line on y = 0; a left fence is mounted on the +y edge, a right fence
on the -y edge, and slopes into the belt at its angle beta to the motion,
reaching to a clearance from the far edge (so the part can leave its end);
fences on one side in a row stand as a staircase, each reaching further
(:func:`feederplan.planning.belt.fence_reaches`).
Fences follow one another along x with a gap of two part sizes. For one
start orientation, the part's trip rests it against each fence near its
end, as the plan's push functions say.

This is computation only (no drawing): it is shared by the picture
:func:`feederplan.drawing.layout.plot_layout` and the workshop drawing
:mod:`feederplan.readwrite.layout_dxf`. Lengths are in the part's units,
angles in radians.

Examples
--------
>>> import feederplan as fp
>>> plan = fp.solve(fp.make_part([[0, 0], [2, 0], [2, 1], [0, 1]]), fp.Friction(0.0), fp.FeederSpec("conveyor"))
>>> fences, path, ghosts, belt = layout_geometry(plan, START_ORIENTATION)
>>> plan.belt_width, [st.side for st in plan.steps], [float(f["start"][1]) for f in fences]
(18.1, ['right', 'left'], [-9.05, 9.05])
>>> [round(float(f["length"]), 3) for f in fences], [len(f["tail"]) > 0 for f in fences], path.shape
([20.098, 20.176], [True, True], (8, 2))
"""

from __future__ import annotations

import numpy as np

from ..mechanics.funnels import push_function
from ..mechanics.vote import vote_curve, wrap
from .belt import drawn_fence_length, fence_clearance, tails

__all__ = ["START_ORIENTATION", "rotation", "fence_clearance", "drawn_fence_length", "layout_geometry"]

#: World orientation (radians) of the part drawn at the start of a conveyor
#: layout: any orientation reaches the exit in the same one.
START_ORIENTATION = np.radians(37.0)


def rotation(angle):
    """The 2 x 2 anticlockwise rotation by ``angle`` (radians).

    Examples
    --------
    >>> (rotation(np.pi / 2) @ [1.0, 0.0]).round(12).tolist()
    [0.0, 1.0]
    """
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def _fence_geometry(plan, gap):
    """Start, end, direction, upstream normal, drawn length and curved tail of every fence.

    Each fence is a dict: ``start``, ``end`` (its straight section), ``d``
    (unit, downstream), ``n`` (unit normal to the part's side), ``length``
    (straight), ``sgn`` (+1 left, -1 right), ``tail`` (k, 2) points of its
    curved tail after ``end`` (k = 0 without) and ``turn`` (the tail's
    signed turn, radians: from beta to ``belt.TAIL_END``).

    A fence with a tail (:mod:`feederplan.planning.belt`) keeps its reach
    across the belt: its straight section is shortened by the tail's drop
    across the belt, and the tail's arc follows it.
    """
    W = float(plan.belt_width)
    half = 0.5 * W
    x = 0.0
    out = []
    tls = _tails(plan)
    for st, tl in zip(plan.steps, tls):
        b = float(st.beta)
        sgn = 1.0 if st.side == "left" else -1.0
        length = float(st.drawn_length)
        if tl is not None:
            length = max(length - tl.drop / np.sin(b), 0.0)
        start = np.array([x, sgn * half])
        d = np.array([np.cos(b), -sgn * np.sin(b)])          # along the fence, downstream
        normal = np.array([-np.sin(b), -sgn * np.cos(b)])    # the side the part is on
        end = start + length * d
        if tl is None:
            tail, turn = np.zeros((0, 2)), 0.0
        else:       # the tail's local frame: x along the belt, y across towards the far edge
            tail, turn = end + tl.points * np.array([1.0, -sgn]), tl.turn
        last = tail[-1] if len(tail) else end
        out.append(dict(start=start, end=end, d=d, n=normal, length=length, sgn=sgn, tail=tail, turn=turn))
        x = float(last[0]) + gap
    return out


def _tails(plan):
    """Each step's tail (None without one)."""
    if not any(getattr(st, "tail", False) for st in plan.steps):
        return [None] * len(plan.steps)
    return list(tails(plan))


def layout_geometry(plan, start):
    """Fences, the part's trip for one start, and the belt's extent of a conveyor layout.

    Returns ``(fences, path, ghosts, (belt_lo, belt_hi))``: the fences of
    :func:`_fence_geometry`, the path (k, 2) of the centre of mass from the
    entry (``path[0]``) to the exit (``path[-1]``), ``(omega, com)`` of the
    part resting near the end of each fence, and the belt's x range. Shared
    by :func:`feederplan.drawing.layout.plot_layout` and
    :mod:`feederplan.readwrite.layout_dxf`. ``start`` and omega are world
    orientations (radians); lengths and points are in the part's units.
    """
    part = plan.part
    size = part.size
    fences = _fence_geometry(plan, 2.0 * size)
    body = part.outline - part.com
    vote = vote_curve(part)

    # the part's trip for one start: rest against each fence near its end
    omega = float(start)
    x0 = -1.6 * size
    y = 0.0
    path = [(x0, y)]
    ghosts = []
    for st, f in zip(plan.steps, fences):
        off = st.offset
        p = push_function(vote, float(st.tau_range[0]))
        omega = float(wrap(p(wrap(omega - off)) + off))
        q = body @ rotation(omega).T
        height = -float((q @ f["n"]).min())
        s_end = max(f["length"] - float((q @ f["d"]).max()) - 0.04 * size, 0.0)
        line0 = f["start"] + height * f["n"]                 # the com slides on this line
        s_hit = float(np.clip((y - line0[1]) / f["d"][1], 0.0, s_end))
        com = line0 + s_end * f["d"]
        path += [tuple(line0 + s_hit * f["d"]), tuple(com)]
        ghosts.append((omega, com))
        if len(f["tail"]):      # the tail turns the part, aligned, towards the belt's motion
            omega = float(wrap(omega + st.tail_turn))
            q = body @ rotation(omega).T
            g = np.arctan2(*(f["tail"][-1] - f["tail"][-2])[::-1])       # the part rests on the tail's end
            n_out = np.array([-np.sin(g), np.cos(g)]) * (1.0 if f["sgn"] < 0 else -1.0)
            height = -float((q @ n_out).min())
            com = f["tail"][-1] + height * n_out - np.array([float(q[:, 0].max()) + 0.04 * size, 0.0])
            path.append(tuple(com))
            ghosts.append((omega, com))
        y = float(com[1])
    x_exit = float(max(f["tail"][-1][0] if len(f["tail"]) else f["end"][0] for f in fences)) + 2.2 * size
    path.append((x_exit, y))
    return fences, np.array(path), ghosts, (x0 - 1.8 * size, x_exit + 1.6 * size)

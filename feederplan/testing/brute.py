"""An independent brute-force simulator of quasi-static fence pushes.

It integrates Mason's voting rule in small rotation steps and shares no code
with :mod:`feederplan.mechanics.vote`, :mod:`feederplan.mechanics.funnels` or
:mod:`feederplan.mechanics.psd`: the functions take plain arrays and degrees/radians
exactly as documented, so the tests can hold the library against it.

Physics (docs/mechanics.md, restated from scratch)
--------------------------------------------------
At orientation phi the hull vertices are rotated anticlockwise by phi (body
frame -> fence frame); the contact p is the lowest rotated vertex and psi is
the direction of c - p, anticlockwise from the fence, in (0, pi). With the
effective force direction tau = clip(delta, pi/2 - theta, pi/2 + theta),
theta = atan(mu), the part turns anticlockwise (phi += step) where
psi > tau and clockwise (phi -= step) where psi <= tau (a tie, measure zero,
counts as clockwise). A start has come to rest when its turning sense
reverses: it then straddles a convergent boundary (psi falls through tau as
phi increases), which for a polygon is an edge lying flat. A start that
turns through ``max_turn`` without reversing rolls.

Final orientations
------------------
When the sense reverses between phi_{k-1} and phi_k, the rest orientation
lies between them. If the flat orientation of a hull edge (phi_e = -angle of
the anticlockwise edge direction) lies in that step, the result is snapped
to phi_e exactly; otherwise (a curved outline sampled into short chords
that are not flat edges, or a tie) it is the midpoint of the two
orientations, within ``step / 2`` of the true rest orientation. Callers that
do not rely on snapping should compare with a tolerance of ``2 * step``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["effective_tau", "rest_orientation", "simulate_plan", "BruteSqueeze", "DEFAULT_STEP", "SQUEEZE_STEP",
           "SQUEEZE_STALL", "TAIL_END_DEG"]

TWO_PI = 2.0 * np.pi
#: Default rotation step of the integration (radians; 0.05 degree).
DEFAULT_STEP = float(np.radians(0.05))
#: Slack (radians) when deciding whether a flat orientation lies in the last step.
SNAP_SLACK = 1e-9
#: Default grid step (radians) of the squeeze's width walk.
SQUEEZE_STEP = float(np.radians(0.005))
#: The squeeze walk's part stalls where the width falls by less than this (times the part's size) per
#: grid step, in radians: a finite jaw force against table friction.
SQUEEZE_STALL = 2 * SQUEEZE_STEP


def effective_tau(delta, mu):
    """tau = clip(delta, pi/2 - atan(mu), pi/2 + atan(mu)) (radians).

    Examples
    --------
    >>> round(float(np.degrees(effective_tau(np.radians(10.0), 1.0))), 9)
    45.0
    >>> round(float(np.degrees(effective_tau(np.radians(100.0), 1.0))), 9)
    100.0
    """
    theta = np.arctan(mu)
    return np.clip(delta, 0.5 * np.pi - theta, 0.5 * np.pi + theta)


def _wrap(x):
    y = np.mod(x, TWO_PI)
    return np.where(y >= TWO_PI * (1.0 - 1e-13), 0.0, y)


def rest_orientation(hull, com, phi0, tau, *, step=DEFAULT_STEP, max_turn=2.2 * np.pi, snap=True):
    """Integrate the voting rule from each initial orientation until rest.

    Parameters
    ----------
    hull : array_like, shape (n, 2)
        Convex hull vertices in the body frame, in order around the hull
        (anticlockwise for snapping). The lowest vertex is found by a full
        search at the start and then followed from vertex to neighbour, which
        is exact on a convex polygon (heights along its cycle are unimodal).
    com : array_like, shape (2,)
        Centre of mass in the body frame.
    phi0 : array_like
        Initial orientations (radians).
    tau : float
        Effective force direction (radians, in (0, pi)).
    step : float
        Rotation per integration step (radians).
    max_turn : float
        A start that turns through more than this without reversing rolls.
    snap : bool
        Snap rest orientations to the exact flat orientation of an edge lying
        in the last step (see the module docstring).

    Returns
    -------
    phi_final : ndarray, shape of ``phi0``
        Rest orientations in [0, 2*pi); NaN where the part rolled.
    rolled : ndarray of bool, shape of ``phi0``
        True where the start turned through ``max_turn`` without coming to rest.

    Examples
    --------
    A 2 x 1 rectangle pushed along the normal (tau = 90 deg):

    >>> rect = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float)
    >>> phi, rolled = rest_orientation(rect, [1.0, 0.5], np.radians([10, 80, 100, 350]), np.pi / 2)
    >>> np.degrees(phi).round(9).tolist(), rolled.tolist()
    ([0.0, 90.0, 90.0, 0.0], [False, False, False, False])
    >>> rest_orientation(rect, [1.0, 0.5], [0.3], np.radians(20))[1].tolist()
    [True]
    """
    hull = np.asarray(hull, dtype=float)
    com = np.asarray(com, dtype=float)
    start = np.asarray(phi0, dtype=float)
    shape = start.shape
    start = start.ravel()
    tau = float(tau)
    ct, st = np.cos(tau), np.sin(tau)
    rel = hull - com                                  # v - c, body frame
    vx = np.ascontiguousarray(rel[:, 0])
    vy = np.ascontiguousarray(rel[:, 1])
    m = len(hull)
    nxt = np.roll(np.arange(m), -1)
    prv = np.roll(np.arange(m), 1)
    side = np.roll(hull, -1, axis=0) - hull
    flat = np.mod(-np.arctan2(side[:, 1], side[:, 0]), TWO_PI)

    n = len(start)
    final = np.full(n, np.nan)
    rolled = np.zeros(n, dtype=bool)
    active = np.arange(n)
    base = start.copy()
    # the lowest vertex at the start: a full search once ...
    s, c = np.sin(base), np.cos(base)
    j = np.argmin(np.multiply.outer(s, vx) + np.multiply.outer(c, vy), axis=1)
    move = np.zeros(n)                     # +step / -step: the sense so far (0 before the first move)
    max_steps = int(np.ceil(max_turn / step))
    for it in range(max_steps + 1):
        if len(active) == 0:
            break
        # an active start has never reversed: it has turned it * step in one sense
        phi = base + move * it
        s, c = np.sin(phi), np.cos(phi)
        h = s * vx[j] + c * vy[j]                    # height of v_j - c in the fence frame
        # ... then follow it: on a convex hull the heights along the vertex
        # cycle are unimodal, so a vertex lower than both neighbours is lowest
        for nb in (nxt, prv):
            while True:
                k = nb[j]
                hk = s * vx[k] + c * vy[k]
                lower = hk < h
                if not lower.any():
                    break
                j = np.where(lower, k, j)
                h = np.where(lower, hk, h)
        # c - p in the fence frame is (-(c vx - s vy), -h); psi > tau iff it
        # lies left of the ray at tau (both angles are in (0, pi))
        px = s * vy[j] - c * vx[j]
        up = ct * (-h) - st * px > 0.0
        sense = np.where(up, step, -step)
        if it:
            done = sense != move
            if done.any():
                hit = active[done]
                last = phi[done]
                final[hit] = _rest(last - move[done], last, flat if snap else None)
                keep = ~done
                active, base, sense, j = active[keep], base[keep], sense[keep], j[keep]
        move = sense
    rolled[active] = True
    return final.reshape(shape), rolled.reshape(shape)


def _rest(before, last, flat):
    """Rest orientation in the step (before, last): a flat orientation in it, else the midpoint."""
    mid = 0.5 * (before + last)
    out = _wrap(mid)
    if flat is None or len(flat) == 0:
        return out
    half = 0.5 * np.abs(last - before) + SNAP_SLACK
    d = np.mod(flat[None, :] - mid[:, None] + np.pi, TWO_PI) - np.pi   # signed, (-pi, pi]
    k = np.argmin(np.abs(d), axis=1)
    near = np.abs(d[np.arange(len(mid)), k]) <= half
    return np.where(near, _wrap(flat[k]), out)


#: Where a curved tail ends: this many degrees to the belt's motion (docs/belt.md).
TAIL_END_DEG = 2.0


def simulate_plan(hull, com, model, steps, mu, phi0, *, step=DEFAULT_STEP):
    """Run a plan's steps (as in its JSON output) by brute force.

    Parameters
    ----------
    hull, com : array_like
        Convex hull vertices (n, 2) and centre of mass (2,), body frame.
    model : {"push", "conveyor"}
    steps : sequence of dict
        Free pushes ``{"alpha_deg", "delta_deg"}`` (phi_k = rest(phi_{k-1} +
        alpha_k), alpha applied at the first step too) or conveyor fences
        ``{"side": "left" | "right", "beta_deg"[, "tail": True]}``, degrees.
    mu : float
        Fence friction coefficient.
    phi0 : array_like
        Initial orientations (radians): relative to the first fence for
        pushes, world orientations omega for a conveyor.
    step : float
        Integration step (radians), see :func:`rest_orientation`.

    Returns
    -------
    phi : ndarray
        Final orientation relative to the last fence (radians, [0, 2*pi));
        NaN where not ``ok``.
    ok : ndarray of bool
        False where the part rolled at some step or a fence jammed it
        (beta >= 90 deg - theta).

    Examples
    --------
    >>> rect = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float)
    >>> steps = [{"alpha_deg": 0.0, "delta_deg": 90.0}, {"alpha_deg": 45.0, "delta_deg": 90.0}]
    >>> phi, ok = simulate_plan(rect, [1, 0.5], "push", steps, 0.0, np.radians([5, 85, 170]))
    >>> np.degrees(phi).round(9).tolist(), ok.tolist()
    ([0.0, 180.0, 180.0], [True, True, True])
    """
    theta = float(np.arctan(mu))
    x = np.array(np.asarray(phi0, dtype=float), copy=True).ravel()
    ok = np.ones(x.shape, dtype=bool)
    #: the plan file's model names this brute force reads: is each step a conveyor fence?
    fences = {"push": False, "conveyor": True}.get(model)
    if fences is None:
        raise ValueError(f"model: expected 'push' or 'conveyor', got {model!r}")
    phi = x
    for st in steps:
        if not fences:
            alpha = np.radians(float(st["alpha_deg"]))
            tau = effective_tau(np.radians(float(st["delta_deg"])), mu)
            rel = x + alpha
            offset = 0.0
        else:
            beta = np.radians(float(st["beta_deg"]))
            if beta >= 0.5 * np.pi - theta:
                ok[:] = False
                return np.full(x.shape, np.nan), ok
            if st["side"] == "left":
                offset, tau = np.pi - beta, 0.5 * np.pi - theta
            elif st["side"] == "right":
                offset, tau = beta, 0.5 * np.pi + theta
            else:
                raise ValueError(f"side: expected 'left' or 'right', got {st['side']!r}")
            rel = x - offset
        phi = np.full(x.shape, np.nan)
        live = np.nonzero(ok)[0]
        res, rolled = rest_orientation(hull, com, _wrap(rel[live]), tau, step=step)
        phi[live] = res
        ok[live[rolled]] = False
        if fences and st.get("tail"):
            # a curved tail turns the part, resting edge on it, towards the belt's motion until the
            # edge runs at TAIL_END_DEG to the belt; leaving, it turns by up to TAIL_END_DEG more:
            # the middle of that is the world frame 180 - TAIL_END_DEG / 2 (left) or TAIL_END_DEG / 2
            offset = np.radians(180.0 - 0.5 * TAIL_END_DEG if st["side"] == "left" else 0.5 * TAIL_END_DEG)
        x = phi + offset            # world orientation (conveyor); phi itself (push)
    return np.where(ok, phi, np.nan), ok


class BruteSqueeze:
    """Width on a fine grid of rotations and the downhill walk on it (parallel jaws).

    The jaws close along the fence frame's y axis; at orientation phi the
    opening is ``max(y) - min(y)`` of the rotated points. With ``stall`` the
    part moves on only while the width falls by more than
    :data:`SQUEEZE_STALL` per radian (a finite jaw force against table
    friction): it stops where the width is stationary, at a tie as at a
    minimum. Without, it walks on while the width falls at all (Goldberg's
    model). It shares no code with :mod:`feederplan.mechanics.squeeze`.

    Examples
    --------
    >>> rect = np.array([[0, 0], [2, 0], [2, 1], [0, 1]], float)
    >>> np.degrees(BruteSqueeze(rect, step=np.radians(0.1))(np.radians([10, 80]))).round(6).tolist()
    [0.0, 90.0]
    """

    def __init__(self, points, step=SQUEEZE_STEP, stall=True):
        pts = np.asarray(points, dtype=float)
        self.n = int(round(TWO_PI / step))
        self.step = TWO_PI / self.n
        self.phi = np.arange(self.n) * self.step
        y = np.outer(np.sin(self.phi), pts[:, 0]) + np.outer(np.cos(self.phi), pts[:, 1])
        self.d = y.max(axis=1) - y.min(axis=1)
        size = np.ptp(pts, axis=0).max()
        fall = (SQUEEZE_STALL * size * self.step) if stall else 0.0
        i = np.arange(self.n)
        left, right = np.roll(self.d, 1), np.roll(self.d, -1)
        go_left = (self.d - left > fall) & (left <= right)
        go_right = (self.d - right > fall) & ~go_left
        nxt = np.where(go_left, i - 1, np.where(go_right, i + 1, i))
        nxt = np.mod(nxt, self.n)
        for _ in range(int(np.ceil(np.log2(self.n))) + 1):   # pointer jumping to the minimum
            nxt = nxt[nxt]
        self.sink = nxt

    def __call__(self, phi0):
        k = np.mod(np.rint(np.asarray(phi0) / self.step).astype(int), self.n)
        return self.phi[self.sink[k]]

    def maxima(self) -> np.ndarray:
        """Grid orientations (radians) where the width is a strict local maximum: the squeeze's
        divergent boundaries."""
        left, right = np.roll(self.d, 1), np.roll(self.d, -1)
        return self.phi[(self.d > left) & (self.d >= right)]

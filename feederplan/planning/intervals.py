"""Keyed interval sets as sorted numpy arrays: union, difference and intersection, a whole layer at once.

The fence search (:mod:`feederplan.planning.fences`) keeps, for every state
key (side, arc), the fence offsets still possible: a finite union of closed
intervals. Here every key's intervals live in three arrays, ``key`` (int64),
``lo`` and ``hi`` (float), sorted by (key, lo); a set is *normal* when the
intervals of one key are disjoint and not touching. Every operation is a
handful of numpy sorts and binary searches over all keys together, not a
Python loop over intervals.

How the binary searches stay exact
----------------------------------
To search every key's intervals in one call, the values are *folded* onto
one line: ``x = rank(key) * FOLD + value``, with the keys' ranks dense
(0, 1, 2, ...) and ``FOLD`` wider than any value's range, so that the
intervals of different keys never interleave. The folded numbers only
decide *which* intervals can overlap; every end that is returned is
computed from the unfolded values. Rounding in the fold (of the order of
1e-16 times the number of keys) can at worst merge two intervals of one key
that are closer than that, or miss an overlap thinner than that; both are
far below ``OFFSET_TOL``, the thinnest piece kept, so the sets are the
exact ones up to pieces the search drops anyway.

A *thin* family (every interval a point: a fence angle fixed to one value)
keeps at most one interval per key, and a difference removes a key already
present.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..tolerances import OFFSET_TOL

__all__ = ["KeyedIntervals", "FOLD", "keyed", "union", "difference", "intersect", "concat", "expand_ranges"]

#: Fold width: every value handled here lies in [0, pi] (fence offsets), well inside it.
FOLD = 4.0


@dataclass(frozen=True)
class KeyedIntervals:
    """Closed intervals [lo, hi] of values (radians), each under an integer key.

    Attributes
    ----------
    key : ndarray of int64
    lo, hi : ndarray of float
        The ends, ``lo <= hi``; sorted by (key, lo) and disjoint per key
        when built by :func:`union`.
    """

    key: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    def __len__(self) -> int:
        return len(self.key)

    def take(self, idx) -> "KeyedIntervals":
        """The intervals at the given indices (or boolean mask)."""
        return KeyedIntervals(self.key[idx], self.lo[idx], self.hi[idx])

    @property
    def widths(self) -> np.ndarray:
        return self.hi - self.lo


def keyed(key, lo, hi) -> KeyedIntervals:
    """Arrays as a :class:`KeyedIntervals` (not normalised)."""
    return KeyedIntervals(np.asarray(key, np.int64), np.asarray(lo, float), np.asarray(hi, float))


def concat(*sets: KeyedIntervals) -> KeyedIntervals:
    """All the intervals of several sets (not normalised)."""
    return KeyedIntervals(np.concatenate([s.key for s in sets]), np.concatenate([s.lo for s in sets]),
                          np.concatenate([s.hi for s in sets]))


def expand_ranges(start, stop):
    """(owner, index): every index of [start[r], stop[r]) for each r, with its r (empty ranges skipped).

    >>> [v.tolist() for v in expand_ranges(np.array([0, 5, 2]), np.array([2, 5, 4]))]
    [[0, 0, 2, 2], [0, 1, 2, 3]]
    """
    start = np.asarray(start, np.int64)
    count = np.maximum(np.asarray(stop, np.int64) - start, 0)
    owner = np.repeat(np.arange(len(start)), count)
    first = np.cumsum(count) - count
    return owner, start[owner] + (np.arange(len(owner)) - first[owner])


def _ranks(*keys):
    """Dense ranks of the keys of several arrays, in one numbering."""
    _, inv = np.unique(np.concatenate(keys), return_inverse=True)
    out, at = [], 0
    for k in keys:
        out.append(inv[at:at + len(k)].astype(float) * FOLD)
        at += len(k)
    return out


def union(s: KeyedIntervals, *, thin: bool = False) -> KeyedIntervals:
    """The normal form of ``s``: per key, overlapping or touching intervals merged.

    >>> u = union(keyed([2, 1, 2, 2], [0.5, 0.1, 0.1, 1.0], [0.9, 0.2, 0.6, 1.2]))
    >>> u.key.tolist(), u.lo.tolist(), u.hi.tolist()
    ([1, 2, 2], [0.1, 0.1, 1.0], [0.2, 0.9, 1.2])
    """
    if len(s) == 0:
        return s
    order = np.lexsort((s.lo, s.key))
    key, lo, hi = s.key[order], s.lo[order], s.hi[order]
    new_key = np.empty(len(key), bool)
    new_key[0] = True
    np.not_equal(key[1:], key[:-1], out=new_key[1:])
    if thin:
        starts = np.flatnonzero(new_key)
    else:
        base = np.cumsum(new_key).astype(float) * FOLD
        reach = np.maximum.accumulate(base + hi)
        starts = np.flatnonzero(np.concatenate([[True], base[1:] + lo[1:] > reach[:-1]]))
    return KeyedIntervals(key[starts], np.minimum.reduceat(lo, starts), np.maximum.reduceat(hi, starts))


def difference(a: KeyedIntervals, r: KeyedIntervals, *, thin: bool = False) -> KeyedIntervals:
    """``a`` less ``r`` (both normal), pieces thinner than ``OFFSET_TOL`` dropped.

    >>> d = difference(keyed([1, 2], [0.0, 0.0], [1.0, 1.0]), keyed([1, 1], [0.2, 0.6], [0.4, 0.7]))
    >>> d.key.tolist(), d.lo.tolist(), d.hi.tolist()
    ([1, 1, 1, 2], [0.0, 0.4, 0.7, 0.0], [0.2, 0.6, 1.0, 1.0])
    """
    if len(a) == 0 or len(r) == 0:
        return a
    if thin:
        return a.take(~np.isin(a.key, r.key))
    ba, br = _ranks(a.key, r.key)
    j0 = np.searchsorted(br + r.hi, ba + a.lo, side="left")
    j1 = np.searchsorted(br + r.lo, ba + a.hi, side="right")
    count = np.maximum(j1 - j0, 0)
    owner, pos = expand_ranges(np.zeros(len(a), np.int64), count + 1)
    j = j0[owner] + pos
    last = len(r) - 1
    left = np.where(pos == 0, a.lo[owner], r.hi[np.clip(j - 1, 0, last)])
    right = np.where(pos == count[owner], a.hi[owner], r.lo[np.clip(j, 0, last)])
    left = np.maximum(left, a.lo[owner])
    right = np.minimum(right, a.hi[owner])
    keep = right - left > OFFSET_TOL
    return KeyedIntervals(a.key[owner[keep]], left[keep], right[keep])


def intersect(a: KeyedIntervals, b: KeyedIntervals, *, thin: bool = False):
    """Every nonempty ``a[i] & b[j]`` of one key (``b`` normal): (set, i, j).

    Pieces thinner than ``OFFSET_TOL`` are dropped (points are kept in a
    thin family). The result is normal when ``a`` is.

    >>> s, i, j = intersect(keyed([1, 1, 2], [0.0, 0.5, 0.0], [0.3, 2.0, 1.0]), keyed([1, 1], [0.2, 0.9], [0.6, 1.1]))
    >>> s.lo.tolist(), s.hi.tolist(), i.tolist(), j.tolist()
    ([0.2, 0.5, 0.9], [0.3, 0.6, 1.1], [0, 1, 1], [0, 0, 1])
    """
    empty = np.zeros(0, np.int64)
    if len(a) == 0 or len(b) == 0:
        return KeyedIntervals(empty, np.zeros(0), np.zeros(0)), empty, empty
    if thin:
        i = np.arange(len(a))
        j = np.clip(np.searchsorted(b.key, a.key), 0, len(b) - 1)
        lo, hi = np.maximum(a.lo, b.lo[j]), np.minimum(a.hi, b.hi[j])
        keep = (b.key[j] == a.key) & (hi >= lo)
    else:
        ba, bb = _ranks(a.key, b.key)
        j0 = np.searchsorted(bb + b.hi, ba + a.lo, side="left")
        j1 = np.searchsorted(bb + b.lo, ba + a.hi, side="right")
        i, j = expand_ranges(j0, j1)
        lo, hi = np.maximum(a.lo[i], b.lo[j]), np.minimum(a.hi[i], b.hi[j])
        keep = (hi - lo > OFFSET_TOL) & (b.key[j] == a.key[i])
    i, j = i[keep], j[keep]
    return KeyedIntervals(a.key[i], lo[keep], hi[keep]), i, j

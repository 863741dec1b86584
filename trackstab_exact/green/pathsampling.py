"""Values of a function smooth along a path with few evaluations (multilevel cubic interpolation)."""

from __future__ import annotations

import numpy as np

__all__ = ["lagrange4", "path_values"]


def lagrange4(s):
    """Cubic Lagrange weights for nodes −1, 0, 1, 2 at offset s."""
    return (-s * (s - 1) * (s - 2) / 6, (s + 1) * (s - 1) * (s - 2) / 2,
            -(s + 1) * s * (s - 2) / 2, (s + 1) * s * (s - 1) / 6)


def _cubic_at(vals, targets, starts, h, n):
    """The cubic interpolant of the step-h grid at ``targets`` (stencil b−h, b, b+h, b+2h with
    b = start, shifted inside [0, n−1])."""
    b = np.clip(starts, h, n - 1 - 2 * h)
    w = lagrange4((targets - b) / h)
    return sum(wi * vals[x] for wi, x in zip(w, (b - h, b, b + h, b + 2 * h)))


def path_values(f, n: int, rtol: float, h0: int = 64, progress=None) -> tuple[np.ndarray, int]:
    """Values f(j) for j = 0..n−1 of a function smooth along a path, with few evaluations.

    Multilevel: f on every h0-th index, then on the midpoints of every interval; an interval
    whose midpoint agrees with the cubic interpolant of the step-h grid to ``rtol`` (relative)
    is filled by that interpolant, the others are halved — down to h = 1, where everything is
    evaluated.  n − 1 must be a multiple of h0.  Returns (values, number of evaluations).
    """
    if (n - 1) % h0:
        raise ValueError("internal: n - 1 must be a multiple of h0")
    vals = np.zeros(n, dtype=complex)
    known = np.zeros(n, dtype=bool)
    idx = np.arange(0, n, h0)
    vals[idx] = f(idx)
    known[idx] = True
    count = idx.size
    h = h0
    starts = idx[:-1]
    while starts.size and h >= 2:
        half = h // 2
        mids = starts + half
        vals[mids] = f(mids)
        known[mids] = True
        count += mids.size
        if progress is not None:
            progress.update(mids.size)
        b = np.clip(starts, h, n - 1 - 2 * h)
        if not all(known[x].all() for x in (b - h, b, b + h, b + 2 * h)):
            raise RuntimeError("internal: stencil point unknown")
        interp = _cubic_at(vals, mids, starts, h, n)
        ok = np.abs(interp - vals[mids]) <= rtol * np.abs(vals[mids])
        # fill the resolved intervals
        good = starts[ok]
        if good.size and h > 2:
            off = np.arange(1, h)
            off = off[off != half]
            tgt = good[:, None] + off[None, :]
            vals[tgt] = _cubic_at(vals, tgt, good[:, None], h, n)
            known[tgt] = True
        bad = starts[~ok]
        starts = np.concatenate([bad, bad + half]) if half >= 1 else bad[:0]
        starts.sort()
        h = half
    if not known.all():
        raise RuntimeError("internal: path sampling incomplete")
    return vals, count

"""Float polynomial kernels of the float tiers: power tables, row-wise Horner with derivatives, companion-matrix roots, Newton polish, root continuation along sorted points, root error bounds and separations."""

from __future__ import annotations

import numpy as np

from .model import EPS
from .values import FLEXIBILITY_STATS


#: batches of at most this many rows are evaluated through power tables (a few numpy calls)
#: instead of Horner loops (one numpy call per coefficient): the single-point path
SMALL_BATCH = 4


def powers(x, n):
    """x^0 … x^n along a new last axis (cumulative products; same dtype as x)."""
    V = np.empty(x.shape + (n + 1,), dtype=x.dtype)
    V[..., 0] = 1
    if n:
        V[..., 1:] = x[..., None]
        np.cumprod(V[..., 1:], axis=-1, out=V[..., 1:])
    return V


def small_powers(x, n):
    """The power table of x for a small batch (see :data:`SMALL_BATCH`), else None."""
    return powers(x, n) if x.shape[0] <= SMALL_BATCH else None


def horner_cols(C, x, V=None):
    """Σ_k C[:, k] x^k (C shape (N, n+1); x shape (N,) or (N, m), evaluated row-wise).

    ``V``: a power table of x (:func:`powers`, at least n + 1 powers) to evaluate with instead."""
    n = C.shape[-1] - 1
    if V is None and C.shape[0] <= SMALL_BATCH:
        V = powers(np.asarray(x, dtype=np.result_type(C, x)), n)
    if V is not None:
        dt = np.result_type(C, V)
        return np.einsum("n...k,nk->n...", V[..., :n + 1].astype(dt, copy=False), C.astype(dt, copy=False))
    if x.ndim == 2:
        acc = np.empty(x.shape, dtype=np.result_type(C, x))
        acc[...] = C[:, n:n + 1]
        for k in range(n - 1, -1, -1):
            acc *= x
            acc += C[:, k:k + 1]
        return acc
    acc = C[:, n].astype(np.result_type(C, x))
    for k in range(n - 1, -1, -1):
        acc = acc * x + C[:, k]
    return acc


def horner_d(C, x, nder=1, V=None):
    """Row-wise value and the first ``nder`` (1 or 2) derivatives at x (N, m) in one pass
    (``V``: a power table of x to evaluate with, as in :func:`horner_cols`)."""
    n = C.shape[-1] - 1
    dt = np.result_type(C, x)
    if V is None and C.shape[0] <= SMALL_BATCH:
        V = powers(x.astype(dt), n)
    if V is not None:
        V = V[..., :n + 1]
        k = np.arange(n + 1)
        Cd = C.astype(dt, copy=False)
        f = np.einsum("nmk,nk->nm", V, Cd)
        d1 = np.einsum("nmk,nk->nm", V[..., :-1], Cd[:, 1:] * k[1:])
        if nder > 1:
            return f, d1, np.einsum("nmk,nk->nm", V[..., :-2], Cd[:, 2:] * (k[2:] * k[1:-1]))
        return f, d1
    f = np.empty(x.shape, dtype=dt)
    f[...] = C[:, n:n + 1]
    d1 = np.zeros(x.shape, dtype=dt)
    d2 = np.zeros(x.shape, dtype=dt) if nder > 1 else None
    for k in range(n - 1, -1, -1):
        if d2 is not None:
            d2 *= x
            d2 += d1
        d1 *= x
        d1 += f
        f *= x
        f += C[:, k:k + 1]
    if d2 is not None:
        return f, d1, 2 * d2
    return f, d1


def companion_roots(C):
    """All roots of the rows of C (ascending coefficients, C[:, -1] != 0) via batched eigvals."""
    N, m = C.shape
    n = m - 1
    if n == 1:
        return (-C[:, 0] / C[:, 1])[:, None]
    with np.errstate(all="ignore"):
        a = C[:, :n] / C[:, n:]
    M = np.zeros((N, n, n), dtype=complex)
    M[:, 0, :] = -a[:, ::-1]
    idx = np.arange(n - 1)
    M[:, idx + 1, idx] = 1.0
    ok = np.isfinite(M).all(axis=(1, 2))
    R = np.full((N, n), np.nan + 0j)
    if ok.any():
        R[ok] = np.linalg.eigvals(M[ok])
    FLEXIBILITY_STATS.eig_points += int(N)
    return R


def _newton_steps(C, R, iters):
    """Simultaneous (independent) Newton steps on the roots R (N, n); returns (R, |last step|)."""
    step = np.zeros(R.shape)
    for _ in range(iters):
        f, d = horner_d(C, R)
        with np.errstate(all="ignore"):
            dz = f / d
        dz = np.where(np.isfinite(dz), dz, 0)
        R = R - dz
        step = np.abs(dz)
    return R, step


def continued_roots(C, order, block):
    """Roots of the rows of C continued along ``order``: companion eigenvalues at every
    ``block``-th point, then waves of Newton steps seeded by the previous point's roots."""
    N, n1 = C.shape
    Cs = C[order]
    R = np.empty((N, n1 - 1), dtype=complex)
    anchors = np.arange(0, N, block)
    R[anchors] = companion_roots(Cs[anchors])
    for j in range(1, block):
        pos = anchors + j
        pos = pos[pos < N]
        if pos.size == 0:
            break
        R[pos], _ = _newton_steps(Cs[pos], R[pos - 1], 1)
    FLEXIBILITY_STATS.continued_points += int(N - anchors.size)
    out = np.empty_like(R)
    out[order] = R
    return out


def separation(R):
    """Distance of each root to the nearest other root of its row (computed in float64)."""
    N, n = R.shape
    if n < 2:
        return np.full(R.shape, np.inf)
    if N <= SMALL_BATCH:
        d = np.abs(R[:, :, None].astype(complex) - R[:, None, :].astype(complex))
        d[:, np.arange(n), np.arange(n)] = np.inf
        return d.min(axis=2)
    Re = np.ascontiguousarray(R.real, dtype=float)
    Im = np.ascontiguousarray(R.imag, dtype=float)
    sep2 = np.full(R.shape, np.inf)
    base = np.arange(n)
    for j in range(1, n):
        idx = (base + j) % n
        dr = Re - Re[:, idx]
        di = Im - Im[:, idx]
        dr *= dr
        di *= di
        dr += di
        np.minimum(sep2, dr, out=sep2)
    return np.sqrt(sep2)


def root_quality(C, Cabs, R, eps=EPS, max_extra=3):
    """Newton polish, then per-root diagnostics at the polished roots.

    One Newton step for every row, and up to ``max_extra`` more for the rows whose residual
    |f/f'| still exceeds ten times the rounding level.  Returns (R, err, sep, D1, D2): err is the
    first-order root error bound (|f(p)| + 2nε Σ c̄_j |p|^j) / |f'(p)| with c̄_j bounding |c_j|
    plus the coefficient's own evaluation error (Horner's rounding bound γ_2n ≈ 2nε): the exact
    root of the exact polynomial lies within about err of p; sep the distance to the nearest
    other root; D1, D2 the first two derivatives of the polynomial at p.
    """
    n = C.shape[1] - 1
    R, _step = _newton_steps(C, R, 1)
    V = small_powers(R, n)
    f, D1, D2 = horner_d(C, R, 2, V=V)
    scale = horner_cols(Cabs, np.abs(R), V=None if V is None else np.abs(V))
    for _ in range(max_extra):
        with np.errstate(all="ignore"):
            resid = np.abs(f) > 20 * n * eps * scale
        rows = np.nonzero(resid.any(axis=1) & np.isfinite(R).all(axis=1))[0]
        if rows.size == 0:
            break
        Rr, _ = _newton_steps(C[rows], R[rows], 1)
        R[rows] = Rr
        f[rows], D1[rows], D2[rows] = horner_d(C[rows], Rr, 2)
        scale[rows] = horner_cols(Cabs[rows], np.abs(Rr))
    return R, root_error(f, D1, scale, n, eps), separation(R), D1, D2


def root_error(f, D1, scale, n, eps):
    """First-order error bound of a root p: (|f(p)| + 2nε Σ c̄_j |p|^j) / |f'(p)| (inf if undefined)."""
    with np.errstate(all="ignore"):
        err = (2 * n * eps * scale + np.abs(f)) / np.abs(D1)
    return np.where(np.isfinite(err), err, np.inf)

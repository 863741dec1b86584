"""Float polynomial kernels of the float tiers: power tables, row-wise Horner with derivatives,
companion-matrix roots, Newton polish, root continuation along sorted points, root error bounds
and separations."""

from __future__ import annotations

import numpy as np

from trackstab_exact.core.polyroots import companion_roots as core_companion_roots
from trackstab_exact.core.polyroots import horner, horner_derivs, newton_polish, power_table

from .error_formulas import root_error_bound
from .model import EPS
from .values import FLEXIBILITY_STATS


#: batches of at most this many rows are evaluated through power tables (a few numpy calls)
#: instead of Horner loops (one numpy call per coefficient): the single-point path
SMALL_BATCH = 4


#: x^0 … x^n along a new last axis (the core's power table)
powers = power_table


def small_powers(x, n):
    """The power table of x for a small batch (see :data:`SMALL_BATCH`), else None."""
    return powers(x, n) if x.shape[0] <= SMALL_BATCH else None


def horner_cols(C, x, V=None):
    """Σ_k C[:, k] x^k row-wise (C (N, n+1); x (N,) or (N, m)): the core's Horner, through a power
    table of x for a small batch (:data:`SMALL_BATCH` rows) or the given one ``V``."""
    if V is None and C.shape[0] <= SMALL_BATCH:
        V = power_table(np.asarray(x, dtype=np.result_type(C, x)), C.shape[-1] - 1)
    return horner(C, x, powers=V)


def horner_d(C, x, nder=1, V=None):
    """Row-wise value and the first ``nder`` (1 or 2) derivatives at x (N, m) (the core's
    :func:`~trackstab_exact.core.polyroots.horner_derivs`; power tables as in :func:`horner_cols`)."""
    if V is None and C.shape[0] <= SMALL_BATCH:
        V = power_table(x.astype(np.result_type(C, x)), C.shape[-1] - 1)
    return horner_derivs(C, x, nder, powers=V)


def companion_roots(C):
    """All roots of the rows of C (ascending coefficients): the core's batched companion
    eigenvalues, counted in :data:`FLEXIBILITY_STATS`."""
    FLEXIBILITY_STATS.eig_points += int(C.shape[0])
    return core_companion_roots(C)


def _newton_steps(C, R, iters):
    """``iters`` simultaneous Newton steps on the roots R (N, n); returns (R, |last step|)."""
    pol = newton_polish(C, R, iters)
    return pol.roots, pol.step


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
        err = root_error_bound(f, D1, scale, n, eps)
    return np.where(np.isfinite(err), err, np.inf)

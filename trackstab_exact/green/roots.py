"""All roots of a batch of polynomials (rows of descending coefficients): companion + Newton."""

from __future__ import annotations

import numpy as np

__all__ = ["horner", "horner2", "eig_roots", "newton", "roots_batch"]


def horner(c: np.ndarray, z: np.ndarray):
    """p(z), p'(z) for coefficient rows c (N, n+1) (descending) at z (N, m)."""
    p = np.repeat(c[:, :1], z.shape[1], axis=1)
    dp = np.zeros_like(z)
    for j in range(1, c.shape[1]):
        dp *= z
        dp += p
        p *= z
        p += c[:, j:j + 1]
    return p, dp


def horner2(c: np.ndarray, z: np.ndarray):
    """p, p', p'' at z."""
    p = np.repeat(c[:, :1], z.shape[1], axis=1)
    dp = np.zeros_like(z)
    d2p = np.zeros_like(z)
    for j in range(1, c.shape[1]):
        d2p = d2p * z + 2 * dp
        dp = dp * z + p
        p = p * z + c[:, j:j + 1]
    return p, dp, d2p


def eig_roots(c: np.ndarray) -> np.ndarray:
    """Roots of each row polynomial by companion eigenvalues (LAPACK, balanced)."""
    n = c.shape[1] - 1
    cm = c[:, 1:] / c[:, :1]
    C = np.zeros((c.shape[0], n, n), dtype=complex)
    C[:, 0, :] = -cm
    idx = np.arange(n - 1)
    C[:, idx + 1, idx] = 1.0
    return np.linalg.eigvals(C)


def newton(c: np.ndarray, z: np.ndarray, maxit: int):
    """Vectorized Newton on all roots of each row.

    Returns (z, converged, last_step): a row has converged when every root's step is below
    1e-12 |z| or has stopped shrinking at the rounding level (< 1e-9 |z|).
    """
    ok = np.zeros(z.shape[0], dtype=bool)
    active = np.arange(z.shape[0])
    prev = np.full(z.shape, np.inf)
    last = np.full(z.shape, np.inf)
    for _ in range(maxit):
        za = z[active]
        p, dp = horner(c[active], za)
        with np.errstate(all="ignore"):
            step = p / dp
        step = np.where(np.isfinite(step), step, 0.0)
        a = np.abs(step)
        az = np.abs(za)
        z[active] = za - step
        last[active] = a
        fin = (a <= 1e-12 * az) | ((a >= 0.5 * prev[active]) & (a <= 1e-9 * az))
        conv = fin.all(axis=1)
        prev[active] = a
        ok[active[conv]] = True
        active = active[~conv]
        if active.size == 0:
            break
    return z, ok, last


def roots_batch(c: np.ndarray, coarse: int = 16):
    """All roots of the row polynomials c (N, n+1), and the size of the last Newton step.

    Companion eigenvalues on every ``coarse``-th row (the rows are points along a path, so
    neighbours are close), seeded vectorized Newton on the others, and a check that each row's
    roots converged, are distinct and satisfy Vieta's first and last relations; failing rows
    are redone with eigenvalues.  (Batched eigenvalues cost ~50 µs a row, a Newton step ~1 µs.)
    """
    N, n = c.shape[0], c.shape[1] - 1
    if N <= 4 * coarse or coarse <= 1:
        z = eig_roots(c)
        z, _, last = newton(c, z, 4)
        return z, last
    idx = np.arange(0, N, coarse)
    z0 = eig_roots(c[idx])
    near = np.minimum(np.rint(np.arange(N) / coarse).astype(int), len(idx) - 1)
    z = z0[near]
    z, ok, last = newton(c, z, 16)
    with np.errstate(all="ignore"):
        az = np.abs(z)
        e1 = np.abs(z.sum(1) + c[:, 1] / c[:, 0]) / az.sum(1)
        iz = 1 / z
        e2 = np.abs(iz.sum(1) + c[:, n - 1] / c[:, n]) / np.abs(iz).sum(1)
        d = np.abs(z[:, :, None] - z[:, None, :])
        d[:, np.arange(n), np.arange(n)] = np.inf
        sep = d.min(axis=(1, 2)) / az.max(1)
    bad = ~(last <= 1e-7 * az).all(1) | ~(e1 < 1e-6) | ~(e2 < 1e-6) | ~(sep > 1e-7)
    if bad.any():
        zb = eig_roots(c[bad])
        zb, _, lb = newton(c[bad], zb, 4)
        z[bad] = zb
        last[bad] = lb
    return z, last

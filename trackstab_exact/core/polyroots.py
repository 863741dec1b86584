"""Polynomials in float arithmetic: one Horner, one batched root finder.

Coefficient order is **ascending** everywhere: ``c[..., k]`` multiplies ``x**k`` (the order the
generated polynomials use); a descending table is passed as ``c[..., ::-1]``.

Batching
--------
A numpy coefficient array ``c`` has shape ``batch + (n + 1,)``.  The points ``x`` either have
the batch shape (one point per polynomial) or one more trailing axis (``batch + (m,)``: m
points per polynomial, e.g. all its roots).  A Python list or tuple of coefficients is
evaluated with plain arithmetic, so scalars of any number type (mpmath, python-flint balls,
Fractions) use the same function.

>>> import numpy as np
>>> c = np.array([[2.0, -3.0, 1.0],          # (x − 1)(x − 2)
...               [-1.0, 0.0, 1.0]])         # (x − 1)(x + 1)
>>> np.sort_complex(companion_roots(c)).real
array([[ 1.,  2.],
       [-1.,  1.]])
>>> horner(c, np.array([3.0, 3.0]))
array([2., 8.])
>>> horner([2, -3, 1], 5)
12
"""

from __future__ import annotations

from dataclasses import dataclass

import flint
import numpy as np

from trackstab_exact.errors import PrecisionNotReached

__all__ = ["horner", "horner_derivs", "derivative_coeffs", "power_table", "companion_roots",
           "newton_polish", "NewtonPolish", "continued_roots", "to_fmpz_poly", "positive_real_roots"]


def power_table(x, n: int) -> np.ndarray:
    """x^0 … x^n along a new last axis (cumulative products, the dtype of x).

    For a small batch evaluated against several polynomials (:func:`horner` ``powers=``), one
    table replaces a Horner loop per polynomial.
    """
    x = np.asarray(x)
    V = np.empty(x.shape + (n + 1,), dtype=x.dtype)
    V[..., 0] = 1
    if n:
        V[..., 1:] = x[..., None]
        np.cumprod(V[..., 1:], axis=-1, out=V[..., 1:])
    return V


def _by_power(c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The coefficients with the power axis first, broadcastable against x."""
    ck = np.moveaxis(c, -1, 0)
    return ck[..., None] if x.ndim == c.ndim else ck


def _einsum_spec(c: np.ndarray, x: np.ndarray) -> str:
    return "...mk,...k->...m" if x.ndim == c.ndim else "...k,...k->..."


def horner(c, x, *, powers=None):
    """Σ_k c[..., k] x^k (ascending coefficients; batching as in the module docstring).

    ``powers``: a :func:`power_table` of x (at least n + 1 powers) to evaluate with instead.
    """
    if isinstance(c, (list, tuple)):
        acc = c[-1]
        for ck in reversed(c[:-1]):
            acc = acc * x + ck
        return acc
    c, x = np.asarray(c), np.asarray(x)
    n = c.shape[-1] - 1
    dt = np.result_type(c, x)
    if powers is not None:
        return np.einsum(_einsum_spec(c, x), powers[..., :n + 1].astype(dt, copy=False), c.astype(dt, copy=False))
    ck = _by_power(c, x)
    acc = np.empty(np.broadcast_shapes(ck.shape[1:], x.shape), dtype=dt)
    acc[...] = ck[n]
    for k in range(n - 1, -1, -1):
        acc *= x
        acc += ck[k]
    return acc


def horner_derivs(c, x, nder: int = 1, *, powers=None):
    """(p, p') or, with ``nder=2``, (p, p', p'') at x in one Horner pass (batching as
    :func:`horner`; a list of coefficients of any number type works too)."""
    if nder not in (1, 2):
        raise ValueError(f"nder must be 1 or 2, got {nder!r}")
    if powers is not None:
        d1c = derivative_coeffs(np.asarray(c))
        out = [horner(c, x, powers=powers), horner(d1c, x, powers=powers)]
        if nder == 2:
            out.append(horner(derivative_coeffs(d1c), x, powers=powers))
        return tuple(out)
    if isinstance(c, (list, tuple)):
        f = c[-1]
        d1 = d2 = 0 * f
        for ck in reversed(c[:-1]):
            d2 = d2 * x + d1
            d1 = d1 * x + f
            f = f * x + ck
        return (f, d1, 2 * d2) if nder == 2 else (f, d1)
    c, x = np.asarray(c), np.asarray(x)
    ck = _by_power(c, x)
    f = np.empty(np.broadcast_shapes(ck.shape[1:], x.shape), dtype=np.result_type(c, x))
    f[...] = ck[-1]
    d1 = np.zeros_like(f)
    d2 = np.zeros_like(f) if nder == 2 else None
    for k in range(len(ck) - 2, -1, -1):   # in place: the hot loop of the float paths
        if d2 is not None:
            d2 *= x
            d2 += d1
        d1 *= x
        d1 += f
        f *= x
        f += ck[k]
    return (f, d1, 2 * d2) if nder == 2 else (f, d1)


def derivative_coeffs(c):
    """Ascending coefficients of the derivative (last axis; a list gives a list).

    >>> derivative_coeffs([5, 3, 2])
    [3, 4]
    """
    if isinstance(c, (list, tuple)):
        return [k * c[k] for k in range(1, len(c))]
    c = np.asarray(c)
    return c[..., 1:] * np.arange(1, c.shape[-1])


def companion_roots(c) -> np.ndarray:
    """All n roots of every polynomial ``c[..., :]`` (ascending, degree n = ``c.shape[-1] − 1``).

    Eigenvalues of the batched companion matrices (LAPACK ``geev``, balanced); a polynomial
    whose leading coefficient is 0 or whose coefficients are not finite gets NaN roots.
    Returns complex, shape ``c.shape[:-1] + (n,)``; no Newton polish (see
    :func:`newton_polish`).
    """
    c = np.asarray(c)
    batch, n = c.shape[:-1], c.shape[-1] - 1
    C = c.reshape(-1, n + 1)
    with np.errstate(all="ignore"):
        a = C[:, :n] / C[:, n:]
    if n == 1:
        return (-a).astype(complex).reshape(batch + (1,))
    M = np.zeros((C.shape[0], n, n), dtype=complex)
    M[:, 0, :] = -a[:, ::-1]
    idx = np.arange(n - 1)
    M[:, idx + 1, idx] = 1.0
    ok = np.isfinite(M).all(axis=(1, 2))
    R = np.full((C.shape[0], n), np.nan + 0j)
    if ok.any():
        R[ok] = np.linalg.eigvals(M[ok])
    return R.reshape(batch + (n,))


@dataclass(frozen=True, eq=False)
class NewtonPolish:
    """Result of :func:`newton_polish`.

    Attributes
    ----------
    roots : ndarray
        The polished roots (shape of the input roots).
    step : ndarray
        |last Newton step| per root.
    converged : ndarray of bool or None
        Per polynomial (``roots.shape[:-1]``): every root's step fell below ``rtol·|z|`` or
        stalled at the rounding level; ``None`` for a fixed number of steps (``rtol=None``).
    """

    roots: np.ndarray
    step: np.ndarray
    converged: np.ndarray | None


def _newton_step(c, z):
    f, d = horner_derivs(c, z)
    with np.errstate(all="ignore"):
        dz = f / d
    return np.where(np.isfinite(dz), dz, 0)


def newton_polish(c, r, iters: int, *, rtol: float | None = None, stall_rtol: float = 1e-9) -> NewtonPolish:
    """Simultaneous, independent Newton steps on the roots ``r`` (``batch + (m,)``) of ``c``.

    ``rtol=None``: exactly ``iters`` steps on every root.  With ``rtol``: at most ``iters``
    steps; a polynomial stops when each of its roots moved by at most ``rtol·|z|``, or by at
    most ``stall_rtol·|z|`` without halving (stalled at the rounding level).  A step that is
    not finite (zero derivative) is skipped.
    """
    c = np.asarray(c)
    z = np.array(r, dtype=np.result_type(c, r, complex))
    if rtol is None:
        step = np.zeros(z.shape)
        for _ in range(iters):
            dz = _newton_step(c, z)
            z = z - dz
            step = np.abs(dz)
        return NewtonPolish(z, step, None)
    batch = z.shape[:-1]
    C, Z = c.reshape((-1,) + c.shape[-1:]), z.reshape((-1,) + z.shape[-1:])
    ok = np.zeros(Z.shape[0], dtype=bool)
    active = np.arange(Z.shape[0])
    prev, last = np.full(Z.shape, np.inf), np.full(Z.shape, np.inf)
    for _ in range(iters):
        za = Z[active]
        dz = _newton_step(C[active], za)
        a, az = np.abs(dz), np.abs(za)
        Z[active] = za - dz
        last[active] = a
        conv = ((a <= rtol * az) | ((a >= 0.5 * prev[active]) & (a <= stall_rtol * az))).all(axis=1)
        prev[active] = a
        ok[active[conv]] = True
        active = active[~conv]
        if active.size == 0:
            break
    return NewtonPolish(Z.reshape(z.shape), last.reshape(z.shape), ok.reshape(batch))


def _suspect_rows(c: np.ndarray, z: np.ndarray, step: np.ndarray) -> np.ndarray:
    """Rows whose roots did not converge, are not distinct, or miss Vieta's first/last relation."""
    n = c.shape[1] - 1
    with np.errstate(all="ignore"):
        az = np.abs(z)
        e1 = np.abs(z.sum(1) + c[:, n - 1] / c[:, n]) / az.sum(1)
        iz = 1 / z
        e2 = np.abs(iz.sum(1) + c[:, 1] / c[:, 0]) / np.abs(iz).sum(1)
        d = np.abs(z[:, :, None] - z[:, None, :])
        d[:, np.arange(n), np.arange(n)] = np.inf
        sep = d.min(axis=(1, 2)) / az.max(1)
    return ~(step <= 1e-7 * az).all(1) | ~(e1 < 1e-6) | ~(e2 < 1e-6) | ~(sep > 1e-7)


def continued_roots(c, coarse: int = 16):
    """All roots of the rows of ``c`` (N, n + 1; neighbouring rows are close, e.g. points along a
    path), and |last Newton step| per root.

    Companion eigenvalues on every ``coarse``-th row, Newton (at most 16 steps, ``rtol=1e-12``)
    seeded from the nearest of them on the others; a row that does not converge, has two roots
    closer than 1e-7 (relative) or misses Vieta's relations for Σz and Σ1/z by 1e-6 is redone
    from its own eigenvalues.  (A batched eigenvalue costs ~50 µs a row, a Newton step ~1 µs.)
    Small batches (N ≤ 4·coarse) use eigenvalues and 4 Newton steps throughout.
    """
    c = np.asarray(c)
    N = c.shape[0]
    if N <= 4 * coarse or coarse <= 1:
        pol = newton_polish(c, companion_roots(c), 4, rtol=1e-12)
        return pol.roots, pol.step
    idx = np.arange(0, N, coarse)
    near = np.minimum(np.rint(np.arange(N) / coarse).astype(int), len(idx) - 1)
    pol = newton_polish(c, companion_roots(c[idx])[near], 16, rtol=1e-12)
    z, step = pol.roots, pol.step
    bad = _suspect_rows(c, z, step)
    if bad.any():
        redo = newton_polish(c[bad], companion_roots(c[bad]), 4, rtol=1e-12)
        z[bad], step[bad] = redo.roots, redo.step
    return z, step


# ------------------------------------------------------------------ exact polynomials (python-flint)
def to_fmpz_poly(q: flint.fmpq_poly) -> flint.fmpz_poly:
    """The integer polynomial q·den(q) (same roots as q).

    >>> to_fmpz_poly(flint.fmpq_poly([flint.fmpq(1, 2), 1]))
    2*x + 1
    """
    if q.is_zero():
        return flint.fmpz_poly([])
    return flint.fmpz_poly([int(x) for x in (q * q.denom()).numer().coeffs()])


def positive_real_roots(poly: flint.fmpq_poly) -> list:
    """Certified real roots > 0 of a squarefree rational polynomial, as arb at the working
    precision; :class:`~trackstab_exact.errors.PrecisionNotReached` if a sign is undecided.

    >>> [r.str(5) for r in positive_real_roots(flint.fmpq_poly([-2, 0, 1]))]
    ['[1.4142 +/- 1.36e-5]']
    """
    out = []
    for r, _m in to_fmpz_poly(poly).complex_roots():
        if not r.imag.is_zero():
            continue
        if r.real > 0:
            out.append(r.real)
        elif not r.real < 0:
            raise PrecisionNotReached(reason="sign of a real root")
    return out

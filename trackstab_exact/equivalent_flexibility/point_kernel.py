"""The float64 single-point tier of K compiled (numba): the computation of
:func:`~trackstab_exact.equivalent_flexibility.point._point_terms` followed by
:func:`~trackstab_exact.equivalent_flexibility.float_batch.float_sums` at ξ = 0, in one call of
~15 µs instead of ~0.4 ms of numpy calls.

Same steps, same error formulas (:mod:`.error_formulas`, compiled from the one source): the
coefficients of the six polynomials at (q, α) from the stacked dense tables, the bound of |d3's
coefficients| plus their evaluation error, the Newton polish of the seeded poles (one step, up
to three more while a residual exceeds 20nε·scale), the root error bounds and separations, the
residue terms of K, ∂K/∂q, ∂K/∂α on the closing side and their relative error, which is infinite
when a pole is not finite, two poles are closer than 50 times their bounds, or a side is not
decided (|Im p| < 4 err).  ``tests/equivalent_flexibility/test_point_kernel.py`` checks it against
the numpy path.

numba is a dependency; without it (or with ``TRACKSTAB_NO_JIT=1`` in the environment) the numpy
path runs, with the same results to rounding.  The first call in a new installation compiles
(a few seconds), then loads from a cache on disk (:func:`_cache_dir`).
"""

from __future__ import annotations

import hashlib
import math
import os

import numpy as np

from . import error_formulas as ef

try:  # pragma: no cover - depends on the installation
    if os.environ.get("TRACKSTAB_NO_JIT"):
        raise ImportError("TRACKSTAB_NO_JIT is set")
    import numba
except ImportError:  # pragma: no cover
    numba = None


#: whether the compiled kernel is used (numba importable and not disabled)
AVAILABLE = numba is not None


def _cache_dir() -> str:
    """Where the compiled code is cached: a directory named by a hash of this module, of the
    error formulas it compiles and of the numba version (numba itself checks only the defining
    file's time stamp, so a changed formula would otherwise load stale code)."""
    h = hashlib.sha256(numba.__version__.encode())
    for f in (ef.__file__, __file__):
        with open(f, "rb") as fh:
            h.update(fh.read())
    base = os.environ.get("TRACKSTAB_NUMBA_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "trackstab_exact", "numba")
    return os.path.join(base, h.hexdigest()[:16])


_CACHE_DIR = _cache_dir() if AVAILABLE else None


def _jit(f, cache=True):
    """f compiled (nopython, numpy's floating-point error model) and, with ``cache``, cached in
    :data:`_CACHE_DIR`; f itself when numba is not available."""
    if not AVAILABLE:
        return f
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = _CACHE_DIR  # read once, when the dispatcher's cache is created
    try:
        return numba.njit(cache=cache, nogil=True, error_model="numpy")(f)
    finally:
        numba.config.CACHE_DIR = saved


_root_error_bound = _jit(ef.root_error_bound, cache=False)
_residue_slope = _jit(ef.residue_slope, cache=False)
_residue_error = _jit(ef.residue_error, cache=False)
_pole_shift = _jit(ef.pole_shift, cache=False)
_derivative_residue = _jit(ef.derivative_residue, cache=False)
_pole_sensitivity = _jit(ef.pole_sensitivity, cache=False)
_sum_relative_error = _jit(ef.sum_relative_error, cache=False)


def _finite(z):
    return math.isfinite(z.real) and math.isfinite(z.imag)


_finite_c = _jit(_finite, cache=False)


def _coefficients(T, A3, D, n, nqa3, af, q, eps):
    """c (all stacked coefficients at (q, α)), Ca3 (|d3 coefficients| + evaluation error bound)
    and M (n+1, 11): the columns d3, d3', d3'', d2, d2', ∂q d3, ∂q d3', ∂q d2, ∂α d3, ∂α d3', ∂α d2."""
    L, NQ, NA = T.shape
    c = np.zeros(L, np.complex128)
    for l in range(L):
        s = 0j
        qi = 1.0 + 0j
        for i in range(NQ):
            si = 0j
            aj = 1.0
            for j in range(NA):
                si += T[l, i, j] * aj
                aj *= af
            s += si * qi
            qi *= q
        c[l] = s
    Ca3 = np.empty(n + 1)
    aq, aa = abs(q), abs(af)
    for k in range(n + 1):
        s = 0.0
        qi = 1.0
        for i in range(NQ):
            si = 0.0
            aj = 1.0
            for j in range(NA):
                si += A3[k, i, j] * aj
                aj *= aa
            s += si * qi
            qi *= aq
        Ca3[k] = abs(c[k]) + 4 * nqa3 * eps * s
    M = np.zeros((n + 1, 11), np.complex128)
    for col in range(11):
        for k in range(n + 1):
            row = col * (n + 1) + k
            s = 0j
            for l in range(L):
                if D[row, l] != 0:
                    s += D[row, l] * c[l]
            M[k, col] = s
    return c, Ca3, M


_coefficients_c = _jit(_coefficients)


def _polish(M, Ca3, R, n, eps):
    """Newton on d3 from R (in place): one step, up to three more while some |d3(p)| exceeds
    20nε·scale (as the numpy path)."""
    dz = np.empty(n, np.complex128)
    for it in range(4):
        done = True
        for r in range(n):
            x, f, fp, sc, p = R[r], 0j, 0j, 0.0, 1.0 + 0j
            for k in range(n + 1):
                f += M[k, 0] * p
                fp += M[k, 1] * p
                sc += abs(p) * Ca3[k]
                p *= x
            if abs(f) > 20 * n * eps * sc:
                done = False
            dz[r] = f / fp if fp != 0 else complex(math.nan, math.nan)  # (numba raises on /0j)
        if it > 0 and done:
            return
        for r in range(n):
            if _finite_c(dz[r]):
                R[r] -= dz[r]


_polish_c = _jit(_polish)


def _values_at_poles(M, Ca3, R, n, m):
    """Y (n, 11): the columns of M at the poles; scale, nscale: Σ c̄_k |p|^k of d3 and of d2."""
    Y = np.zeros((n, 11), np.complex128)
    scale = np.zeros(n)
    nscale = np.zeros(n)
    for r in range(n):
        x, p = R[r], 1.0 + 0j
        for k in range(n + 1):
            for col in range(11):
                Y[r, col] += M[k, col] * p
            scale[r] += abs(p) * Ca3[k]
            if k <= m:
                nscale[r] += abs(p) * abs(M[k, 3])
            p *= x
    return Y, scale, nscale


_values_at_poles_c = _jit(_values_at_poles)


def _sums(Y, scale, nscale, R, n, eps, close_up):
    """The residue sums of K, ∂K/∂q, ∂K/∂α over the closing side (ξ = 0) and their relative
    error (float_sums' rule: infinite if a pole is not finite, too close to another or undecided)."""
    acc = np.zeros(3, np.complex128)     # S, G_q, G_α
    err_sum = np.zeros(3)
    abs_sum = np.zeros(3)
    bad = False
    for r in range(n):
        x = R[r]
        D1, D2, N0, N1 = Y[r, 1], Y[r, 2], Y[r, 3], Y[r, 4]
        if D1 == 0:  # a double pole in floating point: no error bound (numba raises on /0j)
            bad = True
            continue
        err = _root_error_bound(Y[r, 0], D1, scale[r], n, eps)
        if not math.isfinite(err):
            err = math.inf
        sep = math.inf
        for s in range(n):
            if s != r:
                sep = min(sep, abs(x - R[s]))
        if not _finite_c(x) or sep < 50 * err or not (abs(x.imag) / err >= 4):
            bad = True
        if (x.imag > 0) != close_up:
            continue
        t = N0 / D1
        acc[0] += t
        abs_sum[0] += abs(t)
        err_sum[0] += _residue_error(_residue_slope(N0, N1, D1, D2), err, N0, D1, scale[r],
                                     nscale[r], 1.0, n, eps)
        sens = _pole_sensitivity(err, sep, D1, D2, 0.0)
        for e in range(2):
            dp = _pole_shift(Y[r, 5 + 3 * e], D1)
            g = _derivative_residue(Y[r, 7 + 3 * e], N1, N0, D1, D2, Y[r, 6 + 3 * e], dp)
            acc[1 + e] += g
            abs_sum[1 + e] += abs(g)
            err_sum[1 + e] += abs(g) * sens
    rel = 0.0
    for e in range(3):
        x = _sum_relative_error(err_sum[e], abs_sum[e], acc[e], n, eps)
        rel = max(rel, x if math.isfinite(x) else math.inf)
    return acc, (math.inf if bad else rel)


_sums_c = _jit(_sums)


def _kernel(T, A3, D, n, m, nqa3, af, q, seeds, eps, close_up):
    """status 0: (S, G_q, G_α), rel and the polished poles; 1: the leading coefficient vanishes
    or a coefficient is not finite; 2: no seeds given: ``c`` returned for the eigenvalues."""
    c, Ca3, M = _coefficients_c(T, A3, D, n, nqa3, af, q, eps)
    acc = np.zeros(3, np.complex128)
    ok = c[n] != 0
    for k in range(c.shape[0]):
        ok = ok and _finite_c(c[k])
    if not ok:
        return 1, acc, math.inf, c
    if seeds.shape[0] != n:
        return 2, acc, math.inf, c
    R = seeds.copy()
    _polish_c(M, Ca3, R, n, eps)
    Y, scale, nscale = _values_at_poles_c(M, Ca3, R, n, m)
    acc, rel = _sums_c(Y, scale, nscale, R, n, eps, close_up)
    return 0, acc, rel, R


_kernel_c = _jit(_kernel)


_NO_SEEDS = np.zeros(0, np.complex128)


def point_float64(st, af: float, q: complex, seeds, eps: float, close_up: bool, eig):
    """The compiled float64 tier at one point (ξ = 0) on the stacked tables ``st``
    (:class:`~trackstab_exact.equivalent_flexibility.point._PointStack`).

    ``seeds``: approximate poles or None (then ``eig(c)`` gives them from the d3 coefficients
    ``c``, ascending).  Returns None when the leading coefficient of d3 vanishes in floating point,
    else (S, G_q, G_α, rel, R): the residue sums (K = ±2πi S) and the polished poles R (n,)."""
    R0 = _NO_SEEDS if seeds is None else np.ascontiguousarray(seeds, dtype=np.complex128)
    args = (st.T, st.A3, st.D, st.n, st.m, st.nqa3, float(af), complex(q))
    status, acc, rel, out = _kernel_c(*args, R0, eps, bool(close_up))
    if status == 2:
        R0 = np.ascontiguousarray(eig(out[:st.n + 1]), dtype=np.complex128)
        status, acc, rel, out = _kernel_c(*args, R0, eps, bool(close_up))
    if status == 1:
        return None
    return complex(acc[0]), complex(acc[1]), complex(acc[2]), float(rel), out


def warm() -> None:
    """Compile (or load from the cache) the kernel now, e.g. before forking workers."""
    if AVAILABLE:
        T = np.zeros((2, 1, 1), np.complex128)
        T[1] = 1.0
        _kernel_c(T, np.ones((2, 1, 1)), np.zeros((22, 2)), 1, 0, 2, 0.5, 0.5 + 0j,
                  np.zeros(1, np.complex128), 2.0 ** -52, True)

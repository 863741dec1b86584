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

import dataclasses
import functools
import hashlib
import importlib.util
import math
import os

import numpy as np

from . import error_formulas as ef

#: whether the compiled kernel is used (numba installed and ``TRACKSTAB_NO_JIT`` not set); numba
#: itself is imported at the first use (:func:`compile_kernel`), not with the package
AVAILABLE = not os.environ.get("TRACKSTAB_NO_JIT") and importlib.util.find_spec("numba") is not None


def _cache_dir(numba) -> str:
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


def _jit(numba, f, cache_dir):
    """f compiled (nopython, numpy's floating-point error model), cached in ``cache_dir``
    (None: not cached)."""
    saved = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = cache_dir or saved  # read once, when the dispatcher's cache is made
    try:
        return numba.njit(cache=cache_dir is not None, nogil=True, error_model="numpy")(f)
    finally:
        numba.config.CACHE_DIR = saved


_FORMULAS = ("root_error_bound", "residue_slope", "residue_error", "pole_shift",
             "derivative_residue", "pole_sensitivity", "sum_relative_error")


_STEPS = ("_alpha_tables", "_coefficients", "_polish", "_values_at_poles", "_sums", "_point",
          "_kernel", "_rows", "_d3_rows")


@functools.lru_cache(maxsize=None)
def compile_kernel() -> bool:
    """Import numba and make the compiled functions (the names ``_<formula>``, ``_finite_c`` and
    ``<step>_c`` of this module, which the steps call); their code is compiled, or loaded from
    the cache, at the first call.  False when the kernel is not :data:`AVAILABLE`."""
    if not AVAILABLE:
        return False
    import numba
    g = globals()
    for name in _FORMULAS:
        g["_" + name] = _jit(numba, getattr(ef, name), None)
    g["_finite_c"] = _jit(numba, _finite, None)
    cache = _cache_dir(numba)
    for name in _STEPS:
        g[name + "_c"] = _jit(numba, g[name], cache)
    return True


def _finite(z):
    return math.isfinite(z.real) and math.isfinite(z.imag)




def _alpha_tables(T, A3, af):
    """The stacked tables at α: Tq[l, i] = Σ_j T[l, i, j] α^j and A3q[k, i] = Σ_j |T_d3[k, i, j]| |α|^j."""
    L, NQ, NA = T.shape
    Tq = np.zeros((L, NQ), np.complex128)
    A3q = np.zeros((A3.shape[0], NQ))
    aa = abs(af)
    for i in range(NQ):
        for l in range(L):
            si, aj = 0j, 1.0
            for j in range(NA):
                si += T[l, i, j] * aj
                aj *= af
            Tq[l, i] = si
        for k in range(A3.shape[0]):
            si, aj = 0.0, 1.0
            for j in range(NA):
                si += A3[k, i, j] * aj
                aj *= aa
            A3q[k, i] = si
    return Tq, A3q


def _coefficients(Tq, A3q, dl, df, n, nqa3, q, eps):
    """c (all stacked coefficients at (q, α)), Ca3 (|d3 coefficients| + evaluation error bound)
    and M (n+1, 11): the columns d3, d3', d3'', d2, d2', ∂q d3, ∂q d3', ∂q d2, ∂α d3, ∂α d3', ∂α d2
    (row ``col·(n+1) + k`` of the selection/derivative map is ``df`` times coefficient ``dl``)."""
    L, NQ = Tq.shape
    c = np.zeros(L, np.complex128)
    for l in range(L):
        s, qi = 0j, 1.0 + 0j
        for i in range(NQ):
            s += Tq[l, i] * qi
            qi *= q
        c[l] = s
    Ca3 = np.empty(n + 1)
    aq = abs(q)
    for k in range(n + 1):
        s, qi = 0.0, 1.0
        for i in range(NQ):
            s += A3q[k, i] * qi
            qi *= aq
        Ca3[k] = abs(c[k]) + 4 * nqa3 * eps * s
    M = np.zeros((n + 1, 11), np.complex128)
    for col in range(11):
        for k in range(n + 1):
            row = col * (n + 1) + k
            if dl[row] >= 0:
                M[k, col] = df[row] * c[dl[row]]
    return c, Ca3, M


def _polish(M, Ca3, R, n, eps):
    """Newton on d3 from R (in place): one step, up to three more while some |d3(p)| exceeds
    20nε·scale (as the numpy path)."""
    dz = np.empty(n, np.complex128)
    for it in range(4):
        done = True
        for r in range(n):
            x, f, fp, sc, p, pa = R[r], 0j, 0j, 0.0, 1.0 + 0j, 1.0
            ax = abs(x)
            for k in range(n + 1):
                f += M[k, 0] * p
                fp += M[k, 1] * p
                sc += pa * Ca3[k]   # |p|^k (numpy: |p^k|, the same to rounding)
                p *= x
                pa *= ax
            if abs(f) > 20 * n * eps * sc:
                done = False
            dz[r] = f / fp if fp != 0 else complex(math.nan, math.nan)  # (numba raises on /0j)
        if it > 0 and done:
            return
        for r in range(n):
            if _finite_c(dz[r]):
                R[r] -= dz[r]




def _values_at_poles(M, Ca3, R, n, m):
    """Y (n, 11): the columns of M at the poles; scale, nscale: Σ c̄_k |p|^k of d3 and of d2."""
    Y = np.zeros((n, 11), np.complex128)
    scale = np.zeros(n)
    nscale = np.zeros(n)
    for r in range(n):
        x, p, pa = R[r], 1.0 + 0j, 1.0
        ax = abs(x)
        for k in range(n + 1):
            for col in range(11):
                Y[r, col] += M[k, col] * p
            scale[r] += pa * Ca3[k]
            if k <= m:
                nscale[r] += pa * abs(M[k, 3])
            p *= x
            pa *= ax
    return Y, scale, nscale




def _sums(Y, scale, nscale, R, n, eps, close_up):
    """The residue sums of K, ∂K/∂q, ∂K/∂α over the closing side (ξ = 0), their relative error
    (float_sums' rule: infinite if a pole is not finite, too close to another or undecided) and
    float_sums' diagnostics: (acc, rel, min |Im p|/err, min sep/err, Σ|t|/|S|, broken); broken:
    some root is not well separated (sep ≤ 50 err) or not accurate (err ≥ 1e-8 |p|), the rule by
    which the numpy path recomputes a continued row from eigenvalues."""
    acc = np.zeros(3, np.complex128)     # S, G_q, G_α
    err_sum = np.zeros(3)
    abs_sum = np.zeros(3)
    bad = False
    broken = False          # the numpy path's rule for recomputing a row from eigenvalues
    mmin, smin = math.inf, math.inf
    for r in range(n):
        x = R[r]
        D1, D2, N0, N1 = Y[r, 1], Y[r, 2], Y[r, 3], Y[r, 4]
        if D1 == 0:  # a double pole in floating point: no error bound (numba raises on /0j)
            bad, broken, mmin, smin = True, True, 0.0, 0.0
            continue
        err = _root_error_bound(Y[r, 0], D1, scale[r], n, eps)
        if not math.isfinite(err):
            err = math.inf
        sep = math.inf
        for s in range(n):
            if s != r:
                sep = min(sep, abs(x - R[s]))
        mk, sk = abs(x.imag) / err, sep / err
        mmin = min(mmin, mk if math.isfinite(mk) else 0.0)
        smin = min(smin, 0.0 if math.isnan(sk) else sk)
        if not _finite_c(x) or sep < 50 * err or not (mk >= 4):
            bad = True
        if not (sep > 50 * err and err < 1e-8 * abs(x)):
            broken = True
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
    return acc, (math.inf if bad else rel), mmin, smin, abs_sum[0] / abs(acc[0]), broken


def _point(Tq, A3q, dl, df, n, m, nqa3, q, seeds, eps, close_up):
    """One point on the tables at α: (status, acc, rel, R, c, diag) with status 0: done;
    1: the leading coefficient vanishes or a coefficient is not finite; 2: ``seeds`` is not a
    root set (length ≠ n): ``c`` for the eigenvalues.  diag = (min margin, min sep/err, cancel,
    1.0 if the root set is broken else 0.0)."""
    c, Ca3, M = _coefficients_c(Tq, A3q, dl, df, n, nqa3, q, eps)
    acc = np.zeros(3, np.complex128)
    diag = (0.0, 0.0, 1.0, 1.0)
    ok = c[n] != 0
    for k in range(c.shape[0]):
        ok = ok and _finite_c(c[k])
    if not ok:
        return 1, acc, math.inf, seeds, c, diag
    if seeds.shape[0] != n:
        return 2, acc, math.inf, seeds, c, diag
    R = seeds.copy()
    _polish_c(M, Ca3, R, n, eps)
    Y, scale, nscale = _values_at_poles_c(M, Ca3, R, n, m)
    acc, rel, mmin, smin, cancel, broken = _sums_c(Y, scale, nscale, R, n, eps, close_up)
    return 0, acc, rel, R, c, (mmin, smin, cancel, 1.0 if broken else 0.0)


def _kernel(T, A3, dl, df, n, m, nqa3, af, q, seeds, eps, close_up):
    """One point (α, q): :func:`_point` on the tables at α."""
    Tq, A3q = _alpha_tables_c(T, A3, af)
    status, acc, rel, R, c, _diag = _point_c(Tq, A3q, dl, df, n, m, nqa3, q, seeds, eps, close_up)
    return status, acc, rel, (c if status else R)


def _rows(Tq, A3q, dl, df, n, m, nqa3, q, seeds, own, eps, close_up, out):
    """The rows of ``q`` with ``out``'s mask set, into ``out`` = (acc (N, 3), rel, diag (N, 3),
    R (N, n), evaluated (N,), mask (N,)).  A row with ``own[i]`` starts from ``seeds[i]``, the
    others from the poles of the last valid row before them (rel < inf; rows sorted so that
    neighbours are close)."""
    acc_o, rel_o, diag_o, R_o, ev_o, mask = out
    R = seeds[0].copy()
    for i in range(q.shape[0]):
        if not mask[i]:
            continue
        start = seeds[i] if own[i] else R
        status, acc, rel, Rt, _c, diag = _point_c(Tq, A3q, dl, df, n, m, nqa3, q[i], start, eps,
                                                  close_up)
        if status != 0:
            continue
        acc_o[i], rel_o[i], R_o[i], ev_o[i] = acc, rel, Rt, True
        diag_o[i, 0], diag_o[i, 1], diag_o[i, 2], diag_o[i, 3] = diag
        if diag[3] == 0.0:
            R = Rt
    return 0


def _d3_rows(Tq, A3q, dl, df, n, nqa3, q, rows, eps):
    """The d3 coefficients (ascending in p) at the points ``q[rows]`` (for their eigenvalues)."""
    C = np.zeros((rows.shape[0], n + 1), np.complex128)
    for r in range(rows.shape[0]):
        c, _Ca3, _M = _coefficients_c(Tq, A3q, dl, df, n, nqa3, q[rows[r]], eps)
        C[r] = c[:n + 1]
    return C


#: the names the steps call, uncompiled until :func:`compile_kernel` replaces them
_root_error_bound, _residue_slope, _residue_error = ef.root_error_bound, ef.residue_slope, ef.residue_error
_pole_shift, _derivative_residue = ef.pole_shift, ef.derivative_residue
_pole_sensitivity, _sum_relative_error = ef.pole_sensitivity, ef.sum_relative_error
_finite_c, _coefficients_c, _polish_c = _finite, _coefficients, _polish
_values_at_poles_c, _sums_c, _kernel_c = _values_at_poles, _sums, _kernel
_alpha_tables_c, _point_c, _rows_c, _d3_rows_c = _alpha_tables, _point, _rows, _d3_rows


_NO_SEEDS = np.zeros(0, np.complex128)


def point_float64(st, af: float, q: complex, seeds, eps: float, close_up: bool, eig):
    """The compiled float64 tier at one point (ξ = 0) on the stacked tables ``st``
    (:class:`~trackstab_exact.equivalent_flexibility.stack.PointStack`).

    ``seeds``: approximate poles or None (then ``eig(c)`` gives them from the d3 coefficients
    ``c``, ascending).  Returns None when the leading coefficient of d3 vanishes in floating point,
    else (S, G_q, G_α, rel, R): the residue sums (K = ±2πi S) and the polished poles R (n,)."""
    compile_kernel()
    R0 = _NO_SEEDS if seeds is None else np.ascontiguousarray(seeds, dtype=np.complex128)
    args = (st.T, st.A3, st.dl, st.df, st.n, st.m, st.nqa3, float(af), complex(q))
    status, acc, rel, out = _kernel_c(*args, R0, eps, bool(close_up))
    if status == 2:
        R0 = np.ascontiguousarray(eig(out[:st.n + 1]), dtype=np.complex128)
        status, acc, rel, out = _kernel_c(*args, R0, eps, bool(close_up))
    if status == 1:
        return None
    return complex(acc[0]), complex(acc[1]), complex(acc[2]), float(rel), out


#: rows between two companion-eigenvalue anchors of :func:`rows_float64`
ANCHOR_EVERY = 32


@dataclasses.dataclass(frozen=True)
class RowValues:
    """What :func:`rows_float64` gives per row: the residue sums (columns S, G_q, G_α; K = ±2πi S),
    their relative error (inf where not evaluated or not valid), float_sums' diagnostics
    (min |Im p|/err, min sep/err, Σ|t|/|S|, 1.0 where the root set is broken), the poles, and
    whether the row was evaluated."""

    acc: np.ndarray
    rel: np.ndarray
    diag: np.ndarray
    R: np.ndarray
    evaluated: np.ndarray


def rows_float64(st, af: float, q, eps: float, close_up: bool, eig) -> RowValues:
    """The compiled float64 tier at many points of one α (ξ = 0): the rows of ``q`` in the given
    order (sort them so that neighbours are close); eigenvalues (``eig(C)``: the roots of the rows
    of C, ascending coefficients) at every :data:`ANCHOR_EVERY`-th row, the rows between seeded
    by the poles of the last valid row; the rows whose seeded set is not valid again from their
    own eigenvalues (one batched call, as the numpy path recomputes such rows)."""
    compile_kernel()
    q = np.ascontiguousarray(q, dtype=np.complex128)
    N, n = q.size, st.n
    Tq, A3q = _alpha_tables_c(st.T, st.A3, float(af))
    out = (np.zeros((N, 3), np.complex128), np.full(N, math.inf), np.zeros((N, 4)),
           np.full((N, n), complex(math.nan, math.nan)), np.zeros(N, np.bool_), np.ones(N, np.bool_))
    tables = (Tq, A3q, st.dl, st.df, n)
    seeds = np.zeros((N, n), np.complex128)
    own = np.zeros(N, np.bool_)
    own[::ANCHOR_EVERY] = True      # eigenvalues at every ANCHOR_EVERY-th row
    rows = np.nonzero(own)[0]
    seeds[rows] = eig(_d3_rows_c(*tables, st.nqa3, q, rows, eps))
    _rows_c(*tables, st.m, st.nqa3, q, seeds, own, eps, bool(close_up), out)
    retry = np.nonzero(out[4] & (out[2][:, 3] != 0) & ~own)[0]
    if retry.size:
        seeds[retry] = eig(_d3_rows_c(*tables, st.nqa3, q, retry, eps))
        out[5][:] = False
        out[5][retry] = True
        own[:] = True
        _rows_c(*tables, st.m, st.nqa3, q, seeds, own, eps, bool(close_up), out)
    return RowValues(out[0], out[1], out[2], out[3], out[4])


@dataclasses.dataclass(frozen=True)
class _WarmStack:
    """A tiny stand-in of the stacked tables (the fields the kernel reads) for :func:`warm`."""

    T: np.ndarray
    A3: np.ndarray
    dl: np.ndarray
    df: np.ndarray
    n: int
    m: int
    nqa3: int


def warm() -> None:
    """Compile (or load from the cache) the kernel now, e.g. before forking workers."""
    if compile_kernel():
        T = np.zeros((2, 1, 1), np.complex128)
        T[1] = 1.0
        dl = np.full(22, -1, np.int64)
        _kernel_c(T, np.ones((2, 1, 1)), dl, np.zeros(22), 1, 0, 2, 0.5, 0.5 + 0j,
                  np.zeros(1, np.complex128), 2.0 ** -52, True)
        rows_float64(_WarmStack(T, np.ones((2, 1, 1)), dl, np.zeros(22), 1, 0, 2), 0.5,
                     np.array([0.5 + 0j, 0.6 + 0j]), 2.0 ** -52, True,
                     lambda C: np.zeros((C.shape[0], 1), np.complex128))

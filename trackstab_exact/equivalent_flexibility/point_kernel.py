"""The float64 tier of K compiled (numba), at single points and at the rows of one α (ξ = 0).

Single points (:func:`point_float64`, for ``flexibility_point``): the computation of
:func:`~trackstab_exact.equivalent_flexibility.point._point_terms` followed by
:func:`~trackstab_exact.equivalent_flexibility.float_batch.float_sums`, in one call of ~15 µs
instead of ~0.4 ms of numpy calls.  Rows (:func:`rows_float64`, for the float mode's groups of
one exact α): what :func:`~trackstab_exact.equivalent_flexibility.float_batch.group_eval` does
for such a group — the exactly rounded per-α tables, roots continued along the sorted rows with
companion-eigenvalue anchors, rows whose root set is broken recomputed from their own
eigenvalues, the second basis x = p − q/α where the estimate exceeds rtol (per pole the better
of the two, ``_combine_terms``' rule).

Same steps, same error formulas (:mod:`.error_formulas`, compiled from the one source): the
coefficients of the six polynomials at (q, α), the bound of |d3's coefficients| plus their
evaluation error, the Newton polish of the seeded poles (one step, up to three more while a
residual exceeds 20nε·scale), the root error bounds and separations, the residue terms of K,
∂K/∂q, ∂K/∂α on the closing side and their relative error, which is infinite when a pole is not
finite, two poles are closer than 50 times their bounds, or a side is not decided
(|Im p| < 4 err).  ``tests/equivalent_flexibility/test_point_kernel.py`` checks both against the
numpy path.

numba is a dependency; without it (or with ``TRACKSTAB_NO_JIT=1`` in the environment) the numpy
path runs, with the same results to rounding.  The first call in a new installation compiles
(several seconds) into a cache on disk (:func:`trackstab_exact.core.jit.cache_dir`) and builds
the ahead-of-time module of the entry points (:func:`trackstab_exact.core.jit.build_aot`), which
later processes load instead, without importing numba.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from trackstab_exact.core import jit
from trackstab_exact.core.precision import EPS64
from . import error_formulas as ef
from .stack import AlphaStack, tiny_point_stack
from trackstab_exact.core.caches import memoized

#: whether the compiled kernel is used (:data:`trackstab_exact.core.jit.AVAILABLE`; the tests
#: switch it off here to run the numpy path)
AVAILABLE = jit.AVAILABLE


_FORMULAS = ("root_error_bound", "residue_slope", "residue_error", "pole_shift",
             "derivative_residue", "derivative_residue_size", "derivative_error",
             "pole_sensitivity", "sum_relative_error")


_STEPS = ("abs_alpha_table", "coefficient_bounds", "coefficient_scale", "pole_scales",
          "_alpha_tables", "_coefficients", "_polish", "_values_at_poles", "_terms", "_combine",
          "_sum_terms", "_basis", "_point", "_kernel", "_d3_rows", "_row", "_rows")


#: the compiled functions that Python calls, by their names in the ahead-of-time module
_ENTRIES = {"alpha_tables": "_alpha_tables_c", "d3_rows": "_d3_rows_c", "kernel": "_kernel_c",
            "rows": "_rows_c"}
#: the sources of the compiled code (its cache key)
SOURCES = (ef.__file__, __file__)


@memoized("equivalent_flexibility.point_kernel: binding of the compiled entry points", maxsize=None, kind="compiled")
def compile_kernel() -> bool:
    """Bind the compiled entry points: from the ahead-of-time module where it is built, else
    numba's JIT (:func:`compile_steps`), which then builds the module for the next processes
    (:func:`trackstab_exact.core.jit.bind_kernel`).  False when the kernel is not
    :data:`AVAILABLE`."""
    if not AVAILABLE:
        return False
    return jit.bind_kernel("point_kernel", SOURCES, _ENTRIES, globals(), compile_steps, _warm_up)


def _warm_up() -> None:
    """One call of every entry point (its signature), on the tiny stack."""
    st = tiny_point_stack()
    _point_float64(st, 0.5, 0.5 + 0j, None, EPS64, True, lambda c: np.zeros(1, np.complex128))
    _warm_rows(st)


@memoized("equivalent_flexibility.point_kernel: JIT of the steps", maxsize=None, kind="compiled")
def compile_steps() -> None:
    """numba's JIT of every step (the names ``_<formula>``, ``_finite_c`` and ``<step>_c`` of this
    module, which the steps call; the double-double tier compiles them into its own steps):
    compiled, or loaded from numba's cache, at the first call.  Imports numba."""
    g = globals()
    for name in _FORMULAS:
        g["_" + name] = jit.compiled(getattr(ef, name))
    g["_finite_c"] = jit.compiled(_finite)
    for name in _STEPS:
        g[name + "_c"] = jit.compiled(g[name], SOURCES)


def _finite(z):
    return math.isfinite(z.real) and math.isfinite(z.imag)


def _alpha_tables(T, A3, af):
    """The stacked tables at α: Tq[l, i] = Σ_j T[l, i, j] α^j and A3q[k, i] = Σ_j |T_d3[k, i, j]| |α|^j."""
    L, NQ, NA = T.shape
    Tq = np.zeros((L, NQ), np.complex128)
    for i in range(NQ):  # Horner in α
        for l in range(L):
            si = T[l, i, NA - 1]
            for j in range(NA - 2, -1, -1):
                si = si * af + T[l, i, j]
            Tq[l, i] = si
    return Tq, abs_alpha_table_c(A3, af)


def abs_alpha_table(A3, af):
    """A3q[k, i] = Σ_j |T_d3[k, i, j]| |α|^j (Horner in |α|)."""
    K, NQ, NA = A3.shape
    A3q = np.zeros((K, NQ))
    aa = abs(af)
    for i in range(NQ):
        for k in range(K):
            si = A3[k, i, NA - 1]
            for j in range(NA - 2, -1, -1):
                si = si * aa + A3[k, i, j]
            A3q[k, i] = si
    return A3q


def coefficient_bounds(A3q, c, n, nqa3, q, eps):
    """Ca3[k] = |c_k| + 4·nqa3·ε Σ_i A3q[k, i] |q|^i: the d3 coefficients' magnitudes plus their
    evaluation error bound (Horner's rounding over the q- and α-terms)."""
    NQ = A3q.shape[1]
    Ca3 = np.empty(n + 1)
    aq = abs(q)
    for k in range(n + 1):
        s = A3q[k, NQ - 1]
        for i in range(NQ - 2, -1, -1):
            s = s * aq + A3q[k, i]
        Ca3[k] = abs(c[k]) + 4 * nqa3 * eps * s
    return Ca3


def _coefficients(Tq, A3q, dl, df, n, nqa3, q, eps):
    """c (all stacked coefficients at (q, α)), Ca3 (|d3 coefficients| + evaluation error bound)
    and M (n+1, 11): the columns d3, d3', d3'', d2, d2', ∂q d3, ∂q d3', ∂q d2, ∂α d3, ∂α d3', ∂α d2
    (row ``col·(n+1) + k`` of the selection/derivative map is ``df`` times coefficient ``dl``)."""
    L, NQ = Tq.shape
    c = np.zeros(L, np.complex128)
    for l in range(L):  # Horner in q (as the float mode)
        s = Tq[l, NQ - 1]
        for i in range(NQ - 2, -1, -1):
            s = s * q + Tq[l, i]
        c[l] = s
    Ca3 = coefficient_bounds_c(A3q, c, n, nqa3, q, eps)
    M = np.zeros((n + 1, 11), np.complex128)
    for col in range(11):
        for k in range(n + 1):
            row = col * (n + 1) + k
            if dl[row] >= 0:
                M[k, col] = df[row] * c[dl[row]]
    return c, Ca3, M


def _polish(M, Ca3, R, n, eps, iters):
    """Newton on d3 from R (in place): one step, up to ``iters`` − 1 more while some |d3(p)|
    exceeds 20nε·scale (the numpy paths: 4 at a point, 5 along continued rows)."""
    dz = np.empty(n, np.complex128)
    for it in range(iters):
        done = True
        for r in range(n):  # Horner (as the numpy path's row-wise evaluation)
            x = R[r]
            ax = abs(x)
            f, fp = M[n, 0], M[n, 1]
            for k in range(n - 1, -1, -1):
                f = f * x + M[k, 0]
                fp = fp * x + M[k, 1]
            if abs(f) > 20 * n * eps * coefficient_scale_c(Ca3, n, ax):
                done = False
            dz[r] = f / fp if fp != 0 else complex(math.nan, math.nan)  # (numba raises on /0j)
        if it > 0 and done:
            return
        for r in range(n):
            if _finite_c(dz[r]):
                R[r] -= dz[r]


def _values_at_poles(M, Ca3, R, n, m):
    """Y (n, 11): the columns of M at the poles; scale, nscale: Σ c̄_k |p|^k of d3 and of d2
    (all by Horner's rule)."""
    Y = np.zeros((n, 11), np.complex128)
    scale = np.zeros(n)
    nscale = np.zeros(n)
    for r in range(n):  # Horner in each column
        x = R[r]
        ax = abs(x)
        for col in range(11):
            y = M[n, col]
            for k in range(n - 1, -1, -1):
                y = y * x + M[k, col]
            Y[r, col] = y
        scale[r], nscale[r] = pole_scales_c(Ca3, M[:, 3], n, m, ax)
    return Y, scale, nscale


def coefficient_scale(Ca3, n, ax):
    """Σ_k Ca3[k] |p|^k (Horner in |p|): the size of d3's terms at a pole (its error bounds)."""
    sc = Ca3[n]
    for k in range(n - 1, -1, -1):
        sc = sc * ax + Ca3[k]
    return sc


def pole_scales(Ca3, d2, n, m, ax):
    """scale, nscale at a pole of modulus ``ax``: :func:`coefficient_scale` of d3 and
    Σ_{k ≤ m} |d2_k| |p|^k of d2 (``d2``: its coefficients, ascending)."""
    ns = abs(d2[m]) if m <= n else 0.0
    for k in range(m - 1, -1, -1):
        ns = ns * ax + abs(d2[k])
    return coefficient_scale_c(Ca3, n, ax), ns


def _terms(Y, scale, nscale, R, u, n, eps):
    """Per-pole terms in the variable x = p − u (u = 0: p itself; u = q/α: the second basis):
    the poles p = R + u, their error bounds (plus 2ε(|u| + |p|) for the shift), separations, the
    residues t of K and g of ∂K/∂q, ∂K/∂α with their error bounds (residue_terms_float's
    formulas), and whether the root set is broken (some sep ≤ 50 err or err ≥ 1e-8 |x|: the rule
    by which the numpy path recomputes a continued row from eigenvalues)."""
    p = R + u
    err = np.full(n, math.inf)
    sep = np.full(n, math.inf)
    t = np.full(n, complex(math.nan, math.nan))
    terr = np.full(n, math.inf)
    g = np.full((2, n), complex(math.nan, math.nan))
    gerr = np.full((2, n), math.inf)
    broken = False
    for r in range(n):
        x = R[r]
        for s in range(n):
            if s != r:
                sep[r] = min(sep[r], abs(x - R[s]))
        D1, D2, N0, N1 = Y[r, 1], Y[r, 2], Y[r, 3], Y[r, 4]
        if D1 == 0:  # a double pole in floating point: no error bound (numba raises on /0j)
            broken = True
            continue
        e = _root_error_bound(Y[r, 0], D1, scale[r], n, eps)
        if not math.isfinite(e):
            e = math.inf
        if not (sep[r] > 50 * e and e < 1e-8 * abs(x)):
            broken = True
        if u != 0:
            e = e + 2 * eps * (abs(u) + abs(p[r]))
        err[r] = e
        t[r] = N0 / D1
        terr[r] = _residue_error(_residue_slope(N0, N1, D1, D2), e, N0, D1, scale[r], nscale[r],
                                 1.0, n, eps)
        sens = _pole_sensitivity(e, sep[r], D1, D2, 0.0)
        for k in range(2):
            dp = _pole_shift(Y[r, 5 + 3 * k], D1)
            g[k, r] = _derivative_residue(Y[r, 7 + 3 * k], N1, N0, D1, D2, Y[r, 6 + 3 * k], dp)
            size = _derivative_residue_size(Y[r, 7 + 3 * k], N1, N0, D1, D2, Y[r, 6 + 3 * k], dp)
            gerr[k, r] = _derivative_error(size, sens, n, eps)
    return p, err, sep, t, terr, g, gerr, broken


def _combine(A, B, n):
    """Per pole, the second basis' terms ``B`` where they found the same pole with a smaller
    error bound (``_combine_terms``' rule), into ``A`` (in place)."""
    p1, e1, s1, t1, te1, g1, ge1 = A
    p2, e2, s2, t2, te2, g2, ge2 = B
    for r in range(n):
        same = abs(p2[r] - p1[r]) <= 10 * (e1[r] + e2[r]) + 1e-12 * abs(p1[r])
        if same and e2[r] < e1[r] and _finite_c(p2[r]):
            p1[r], e1[r], s1[r], t1[r], te1[r] = p2[r], e2[r], s2[r], t2[r], te2[r]
            for k in range(2):
                g1[k, r], ge1[k, r] = g2[k, r], ge2[k, r]


def _sum_terms(p, err, sep, t, terr, g, gerr, n, eps, close_up, nsum):
    """float_sums at one point: the sums of K, ∂K/∂q, ∂K/∂α over the closing side (ξ = 0), their
    relative error (infinite if a pole is not finite, too close to another or undecided) and the
    diagnostics (acc, rel, min |Im p|/err, min sep/err, Σ|t|/|S|); ``nsum``: how many of the
    three sums the relative error covers (1: K; 2: and ∂K/∂q; 3: and ∂K/∂α — the ones asked for)."""
    acc = np.zeros(3, np.complex128)     # S, G_q, G_α
    err_sum = np.zeros(3)
    abs_sum = np.zeros(3)
    bad = False
    mmin, smin = math.inf, math.inf
    for r in range(n):
        mk, sk = abs(p[r].imag) / err[r], sep[r] / err[r]
        mmin = min(mmin, mk if math.isfinite(mk) else 0.0)
        smin = min(smin, 0.0 if math.isnan(sk) else sk)
        if not _finite_c(p[r]) or sep[r] < 50 * err[r] or not (mk >= 4):
            bad = True
        if (p[r].imag > 0) != close_up:
            continue
        acc[0] += t[r]
        abs_sum[0] += abs(t[r])
        err_sum[0] += terr[r]
        for k in range(2):
            acc[1 + k] += g[k, r]
            abs_sum[1 + k] += abs(g[k, r])
            err_sum[1 + k] += gerr[k, r]
    rel = 0.0
    for e in range(nsum):
        x = _sum_relative_error(err_sum[e], abs_sum[e], acc[e], n, eps)
        rel = max(rel, x if math.isfinite(x) else math.inf)
    return acc, (math.inf if bad else rel), mmin, smin, abs_sum[0] / abs(acc[0])


def _basis(Tq, A3q, dl, df, n, m, nqa, q, start, u, eps, iters):
    """The terms (:func:`_terms`) at q in one basis (tables in x = p − u) from the start poles
    ``start`` (in p); None when the leading coefficient vanishes or a coefficient is not finite.
    Also returns the polished roots in x."""
    c, Ca3, M = _coefficients_c(Tq, A3q, dl, df, n, nqa, q, eps)
    ok = c[n] != 0
    for k in range(c.shape[0]):
        ok = ok and _finite_c(c[k])
    if not ok:
        return None
    R = start - u
    _polish_c(M, Ca3, R, n, eps, iters)
    Y, scale, nscale = _values_at_poles_c(M, Ca3, R, n, m)
    return _terms_c(Y, scale, nscale, R, u, n, eps), R


def _point(Tq, A3q, dl, df, n, m, nqa3, q, seeds, eps, close_up):
    """One point on the tables at α: (status, acc, rel, R) with status 0: done (R: the polished
    poles); 1: the leading coefficient vanishes or a coefficient is not finite."""
    acc = np.zeros(3, np.complex128)
    r = _basis_c(Tq, A3q, dl, df, n, m, nqa3, q, seeds, 0j, eps, 4)
    if r is None:
        return 1, acc, math.inf, seeds
    (p, err, sep, t, terr, g, gerr, _broken), R = r
    acc, rel, _mm, _sm, _ca = _sum_terms_c(p, err, sep, t, terr, g, gerr, n, eps, close_up, 3)
    return 0, acc, rel, R


def _kernel(T, A3, dl, df, n, m, nqa3, af, q, seeds, eps, close_up):
    """One point (α, q): :func:`_point` on the dense tables contracted at α."""
    Tq, A3q = _alpha_tables_c(T, A3, af)
    return _point_c(Tq, A3q, dl, df, n, m, nqa3, q, seeds, eps, close_up)


def _d3_rows(Tq, A3q, dl, df, n, nqa3, q, rows, eps):
    """The d3 coefficients (ascending in p) at the points ``q[rows]`` (for their eigenvalues)."""
    C = np.zeros((rows.shape[0], n + 1), np.complex128)
    for r in range(rows.shape[0]):
        c, _Ca3, _M = _coefficients_c(Tq, A3q, dl, df, n, nqa3, q[rows[r]], eps)
        C[r] = c[:n + 1]
    return C


#: rows between two companion-eigenvalue anchors
ANCHOR_EVERY = 32


#: Newton steps at most on a continued row (the numpy path: one in the continuation, one and up
#: to three more in root_quality)
ROW_POLISH = 5


def _row(A, B, dl, df, n, m, q, u, start, eps, close_up, rtol, dual, nsum):
    """One row: (status, acc, rel, diag (4,), p, R in p): basis 1 from ``start``, then, if its
    estimate exceeds rtol and ``dual``, the second basis (tables ``B``) from its poles."""
    TqA, A3A, nqA = A
    acc = np.zeros(3, np.complex128)
    diag = np.zeros(4)
    r1 = _basis_c(TqA, A3A, dl, df, n, m, nqA, q, start, 0j, eps, ROW_POLISH)
    if r1 is None:
        return 1, acc, math.inf, diag, start, start
    (p, err, sep, t, terr, g, gerr, broken), R = r1
    terms = (p, err, sep, t, terr, g, gerr)
    acc, rel, mm, sm, ca = _sum_terms_c(p, err, sep, t, terr, g, gerr, n, eps, close_up,
                                           nsum)
    fin = True
    for r in range(n):
        fin = fin and _finite_c(p[r])
    if dual and not (rel <= rtol) and fin:
        TqB, A3B, nqB = B
        r2 = _basis_c(TqB, A3B, dl, df, n, m, nqB, q, p, u, eps, ROW_POLISH)
        if r2 is not None:
            (p2, e2, s2, t2, te2, g2, ge2, _b2), _R2 = r2
            _combine_c(terms, (p2, e2, s2, t2, te2, g2, ge2), n)
            acc, rel, mm, sm, ca = _sum_terms_c(p, err, sep, t, terr, g, gerr, n, eps, close_up,
                                           nsum)
    diag[0], diag[1], diag[2], diag[3] = mm, sm, ca, 1.0 if broken else 0.0
    return 0, acc, rel, diag, p, R


def _rows(A, B, dl, df, n, m, q, u, seeds, own, eps, close_up, rtol, dual, nsum, out):
    """The rows of ``q`` with ``out``'s mask set, into ``out`` = (acc (N, 3), rel, diag (N, 4),
    p (N, n), evaluated (N,), mask (N,)).  A row with ``own[i]`` starts from ``seeds[i]``, the
    others from the basis-1 poles of the last row before them whose root set is not broken."""
    acc_o, rel_o, diag_o, p_o, ev_o, mask = out
    R = seeds[0].copy()
    Rp = R.copy()
    ql = qp = q[0]
    two = False  # R and Rp: the poles of two rows continued one from the other (same order)
    for i in range(q.shape[0]):
        if not mask[i]:
            continue
        start = seeds[i] if own[i] else R
        if not own[i] and two:  # secant predictor through the last two rows
            f = (q[i] - ql) / (ql - qp)
            if abs(f) <= 2.0:
                start = R + f * (R - Rp)
        status, acc, rel, diag, p, Rt = _row_c(A, B, dl, df, n, m, q[i], u[i], start, eps,
                                               close_up, rtol, dual, nsum)
        if status != 0:
            continue
        acc_o[i], rel_o[i], diag_o[i], p_o[i], ev_o[i] = acc, rel, diag, p, True
        if diag[3] == 0.0:
            two = not own[i] and ql != q[i]
            Rp, qp = R, ql
            R, ql = Rt, q[i]
    return 0


@dataclasses.dataclass(frozen=True)
class RowValues:
    """What :func:`rows_float64` gives per row: the residue sums (columns S, G_q, G_α; K = ±2πi S),
    their relative error (inf where not evaluated or not valid), float_sums' diagnostics
    (min |Im p|/err, min sep/err, Σ|t|/|S|, 1.0 where the basis-1 root set is broken), the poles,
    and whether the row was evaluated."""

    acc: np.ndarray
    rel: np.ndarray
    diag: np.ndarray
    R: np.ndarray
    evaluated: np.ndarray
    shifted: int = 0   # rows evaluated in the second basis too


def rows_float64(st, A, shifted, q, u, eps: float, close_up: bool, rtol: float, eig,
                 nsum: int = 3) -> RowValues:
    """The compiled float64 tier at the rows ``q`` of one α (ξ = 0; sort the rows so that
    neighbours are close).  ``st``: the :class:`~.stack.PointStack` (selection map); ``A``: the
    :class:`~.stack.AlphaStack` of the α in p; ``shifted()``: the one in x = p − q/α (built only
    when some row needs the second basis; None: no second basis); ``u`` = q/α; ``eig(C)``: the
    roots of the rows of C (ascending coefficients); ``nsum``: the sums whose error counts (1: K,
    2: and ∂K/∂q, 3: and ∂K/∂α; the tables may leave the others zero)."""
    compile_kernel()
    return _rows_float64(st, A, shifted, q, u, eps, close_up, rtol, eig, nsum)


def _rows_float64(st, A, shifted, q, u, eps, close_up, rtol, eig, nsum) -> RowValues:
    """:func:`rows_float64` on the entry points bound now (also while :func:`compile_kernel` runs)."""
    q = np.ascontiguousarray(q, dtype=np.complex128)
    u = np.ascontiguousarray(u, dtype=np.complex128)
    N, n = q.size, st.n
    TA = (A.Tq, A.A3q, A.nq)
    out = (np.zeros((N, 3), np.complex128), np.full(N, math.inf), np.zeros((N, 4)),
           np.full((N, n), complex(math.nan, math.nan)), np.zeros(N, np.bool_), np.ones(N, np.bool_))
    args = (st.dl, st.df, n, st.m, q, u)
    seeds = np.zeros((N, n), np.complex128)
    own = np.zeros(N, np.bool_)
    own[::ANCHOR_EVERY] = True
    rows = np.nonzero(own)[0]
    seeds[rows] = eig(_d3_rows_c(A.Tq, A.A3q, st.dl, st.df, n, A.nq, q, rows, eps))
    _rows_c(TA, TA, *args, seeds, own, eps, bool(close_up), rtol, False, nsum, out)
    retry = np.nonzero(out[4] & (out[2][:, 3] != 0) & ~own)[0]
    own[:] = True
    if retry.size:  # broken root sets: again from their own eigenvalues
        seeds[retry] = eig(_d3_rows_c(A.Tq, A.A3q, st.dl, st.df, n, A.nq, q, retry, eps))
        _pass(out, retry, lambda: _rows_c(TA, TA, *args, seeds, own, eps, bool(close_up), rtol,
                                           False, nsum, out))
    dual = np.nonzero(out[4] & ~(out[1] <= rtol) & np.isfinite(out[3]).all(axis=1))[0]
    B = shifted() if dual.size else None
    if B is not None:  # the second basis, from the poles found
        seeds[dual] = out[3][dual]
        TB = (B.Tq, B.A3q, B.nq)
        _pass(out, dual, lambda: _rows_c(TA, TB, *args, seeds, own, eps, bool(close_up), rtol,
                                          True, nsum, out))
    return RowValues(out[0], out[1], out[2], out[3], out[4], int(dual.size) if B is not None else 0)


def _pass(out, rows, run):
    """Run ``run`` on the rows ``rows`` only (``out``'s mask)."""
    out[5][:] = False
    out[5][rows] = True
    run()


def _warm_rows(st) -> None:
    """Compile (or load) :func:`rows_float64` on the tiny tables ``st`` (see :func:`warm`)."""
    A = AlphaStack(np.ascontiguousarray(st.T[:, :, 0]), np.ones((st.A3.shape[0], 1)), 1)
    _rows_float64(st, A, lambda: A, np.array([0.5 + 0j, 0.6 + 0j]), np.array([1 + 0j, 1.2 + 0j]),
                  EPS64, True, 0.0, lambda C: np.zeros((C.shape[0], st.n), np.complex128), 3)


#: the names the steps call, uncompiled until :func:`compile_kernel` replaces them
_root_error_bound, _residue_slope, _residue_error = ef.root_error_bound, ef.residue_slope, ef.residue_error
_pole_shift, _derivative_residue = ef.pole_shift, ef.derivative_residue
_derivative_residue_size, _derivative_error = ef.derivative_residue_size, ef.derivative_error
_pole_sensitivity, _sum_relative_error = ef.pole_sensitivity, ef.sum_relative_error
_finite_c, _coefficients_c, _polish_c = _finite, _coefficients, _polish
abs_alpha_table_c, coefficient_bounds_c = abs_alpha_table, coefficient_bounds
coefficient_scale_c, pole_scales_c = coefficient_scale, pole_scales
_values_at_poles_c, _terms_c, _combine_c, _sum_terms_c = _values_at_poles, _terms, _combine, _sum_terms
_basis_c, _point_c, _kernel_c = _basis, _point, _kernel
_alpha_tables_c, _d3_rows_c, _row_c, _rows_c = _alpha_tables, _d3_rows, _row, _rows


def point_float64(st, af: float, q: complex, seeds, eps: float, close_up: bool, eig):
    """The compiled float64 tier at one point (ξ = 0) on the stacked tables ``st``
    (:class:`~trackstab_exact.equivalent_flexibility.stack.PointStack`).

    ``seeds``: approximate poles or None (then ``eig(c)`` gives them from the d3 coefficients
    ``c``, ascending).  Returns None when the leading coefficient of d3 vanishes in floating point,
    else (S, G_q, G_α, rel, R): the residue sums (K = ±2πi S) and the polished poles R (n,)."""
    compile_kernel()
    return _point_float64(st, af, q, seeds, eps, close_up, eig)


def _point_float64(st, af, q, seeds, eps, close_up, eig):
    """:func:`point_float64` on the entry points bound now (also while :func:`compile_kernel` runs)."""
    if seeds is None:
        Tq, A3q = _alpha_tables_c(st.T, st.A3, float(af))
        C = _d3_rows_c(Tq, A3q, st.dl, st.df, st.n, st.nqa3, np.array([complex(q)]),
                       np.zeros(1, np.int64), eps)
        if not (C[0, st.n] != 0 and np.isfinite(C).all()):
            return None
        seeds = eig(C[0])
    R0 = np.ascontiguousarray(seeds, dtype=np.complex128)
    return point_result(*_kernel_c(st.T, st.A3, st.dl, st.df, st.n, st.m, st.nqa3, float(af),
                                   complex(q), R0, eps, bool(close_up)))


def point_result(status, acc, rel, R):
    """A compiled point's (status, sums (3,), rel, poles) as :func:`point_float64` returns it:
    None for status 1 (a coefficient not usable), else (S, G_q, G_α, rel, R)."""
    if status == 1:
        return None
    return complex(acc[0]), complex(acc[1]), complex(acc[2]), float(rel), R


def warm() -> None:
    """Compile (or load) the kernel now, e.g. before forking workers."""
    compile_kernel()

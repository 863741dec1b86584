"""The double-double tier of K at single points (ξ = 0), compiled (numba): tier 2 of
``flexibility_point`` where the compiled kernel is available (the numpy longdouble tier
otherwise, and for ξ ≠ 0).

The steps of the float64 kernel (:mod:`.point_kernel`) — the stacked tables contracted at α
and q, the Newton polish of the poles from the float64 ones, the polynomials at the poles, the
residue terms of K, ∂K/∂q, ∂K/∂α on the closing side — with every value in double-double
arithmetic (:mod:`trackstab_exact.core.double_double`, ~32 digits), and their error bounds from the
same formulas (:mod:`.error_formulas`) at the unit roundoff ``EPS_DD`` = 2⁻⁹⁶ of one complex
double-double operation.  The tables are the exact coefficients rounded to double-double
(:meth:`~.model.Model.dense_dd`).  The values of the formulas that are not bounds (a residue
d2/d3', its derivatives, a pole's shift −∂d3/d3') are restated here in double-double operations;
``tests/equivalent_flexibility/test_point_kernel_dd.py`` checks them against the float formulas and
the tier against ball arithmetic.
"""

from __future__ import annotations

import math

import numpy as np

from trackstab_exact.core import double_double as dd
from trackstab_exact.core import jit
from trackstab_exact.core.double_double import (EPS_DD, c_abs, c_add, c_div, c_finite, c_hi,
                                                 c_load, c_lo, c_mul, c_mul_d, c_of, c_sub,
                                                 c_value)
from . import error_formulas as ef
from . import point_kernel
from .point_kernel import point_result
from .stack import PointStackDD, tiny_point_stack
from trackstab_exact.core.caches import memoized

#: Newton steps at most from the float64 poles (one, then more while a residual exceeds
#: 20nε·scale: quadratic convergence takes float64 accuracy to double-double in one or two)
POLISH = 8


def _alpha_tables(Th, Tl, A3, af):
    """The stacked tables at α (Horner in α): the coefficients in q as double-double (Qh, Ql)
    and A3q (:func:`.point_kernel.abs_alpha_table`)."""
    L, NQ, NA = Th.shape
    Qh = np.zeros((L, NQ), np.complex128)
    Ql = np.zeros((L, NQ), np.complex128)
    for l in range(L):
        for i in range(NQ):
            s = c_load(Th[l, i, NA - 1], Tl[l, i, NA - 1])
            for j in range(NA - 2, -1, -1):
                s = c_add(c_mul_d(s, af), c_load(Th[l, i, j], Tl[l, i, j]))
            Qh[l, i], Ql[l, i] = c_hi(s), c_lo(s)
    return Qh, Ql, abs_alpha_table(A3, af)


def _coefficients(Qh, Ql, A3q, dl, df, n, nqa3, q, eps):
    """c at (q, α) (double-double, as Mh + Ml columns: d3, d3', d3'', d2, d2', ∂q d3, ∂q d3', ∂q d2,
    ∂α d3, ∂α d3', ∂α d2), Ca3 (|d3 coefficients| + their evaluation error bound); status False
    when the leading coefficient vanishes or a coefficient is not finite."""
    L, NQ = Qh.shape
    ch = np.zeros(L, np.complex128)
    cl = np.zeros(L, np.complex128)
    qd = c_of(q)
    ok = True
    for l in range(L):  # Horner in q
        s = c_load(Qh[l, NQ - 1], Ql[l, NQ - 1])
        for i in range(NQ - 2, -1, -1):
            s = c_add(c_mul(s, qd), c_load(Qh[l, i], Ql[l, i]))
        ch[l], cl[l] = c_hi(s), c_lo(s)
        ok = ok and c_finite(s)
    ok = ok and ch[n] != 0
    Ca3 = coefficient_bounds(A3q, ch, n, nqa3, q, eps)
    Mh = np.zeros((n + 1, 11), np.complex128)
    Ml = np.zeros((n + 1, 11), np.complex128)
    for col in range(11):
        for k in range(n + 1):
            row = col * (n + 1) + k
            if dl[row] >= 0:
                v = c_mul_d(c_load(ch[dl[row]], cl[dl[row]]), df[row])
                Mh[k, col], Ml[k, col] = c_hi(v), c_lo(v)
    return ok, Mh, Ml, Ca3


def _horner_col(Mh, Ml, col, top, x):
    """Σ_{k ≤ top} M[k, col] x^k (double-double, Horner)."""
    y = c_load(Mh[top, col], Ml[top, col])
    for k in range(top - 1, -1, -1):
        y = c_add(c_mul(y, x), c_load(Mh[k, col], Ml[k, col]))
    return y


def _polish(Mh, Ml, Ca3, Rh, Rl, n, eps, iters):
    """Newton on d3 from the poles R (double-double, in place): one step, up to ``iters`` − 1
    more while some |d3(p)| exceeds 20nε·scale."""
    dzh = np.zeros(n, np.complex128)
    dzl = np.zeros(n, np.complex128)
    for it in range(iters):
        done = True
        for r in range(n):
            x = c_load(Rh[r], Rl[r])
            f = _horner_col(Mh, Ml, 0, n, x)
            fp = _horner_col(Mh, Ml, 1, n, x)
            if c_abs(f) > 20 * n * eps * coefficient_scale(Ca3, n, c_abs(x)):
                done = False
            dz = c_div(f, fp)  # (nan where fp = 0: no step)
            dzh[r], dzl[r] = c_hi(dz), c_lo(dz)
        if it > 0 and done:
            return
        for r in range(n):
            dz = c_load(dzh[r], dzl[r])
            if c_finite(dz):
                x = c_sub(c_load(Rh[r], Rl[r]), dz)
                Rh[r], Rl[r] = c_hi(x), c_lo(x)


def _terms(Mh, Ml, Ca3, Rh, Rl, n, m, eps):
    """Per pole: p (as Rh + Rl), its error bound, separation, the residue t of K and g of ∂K/∂q,
    ∂K/∂α (double-double) with their error bounds (the float formulas at ε)."""
    err = np.full(n, math.inf)
    sep = np.full(n, math.inf)
    th = np.zeros(n, np.complex128)
    tl = np.zeros(n, np.complex128)
    terr = np.full(n, math.inf)
    gh = np.zeros((2, n), np.complex128)
    gl = np.zeros((2, n), np.complex128)
    gerr = np.full((2, n), math.inf)
    Yh = np.zeros(11, np.complex128)
    Yl = np.zeros(11, np.complex128)
    for r in range(n):
        x = c_load(Rh[r], Rl[r])
        for s in range(n):
            if s != r:
                sep[r] = min(sep[r], c_abs(c_sub(x, c_load(Rh[s], Rl[s]))))
        for col in range(11):
            y = _horner_col(Mh, Ml, col, n, x)
            Yh[col], Yl[col] = c_hi(y), c_lo(y)
        F, D1, D2 = c_load(Yh[0], Yl[0]), c_load(Yh[1], Yl[1]), c_load(Yh[2], Yl[2])
        N0, N1 = c_load(Yh[3], Yl[3]), c_load(Yh[4], Yl[4])
        if c_abs(D1) == 0:
            continue
        scale, nscale = pole_scales(Ca3, Mh[:, 3], n, m, c_abs(x))
        hD1, hD2, hN0, hN1 = c_hi(D1), c_hi(D2), c_hi(N0), c_hi(N1)
        e = _root_error_bound(c_hi(F), hD1, scale, n, eps)
        err[r] = e if math.isfinite(e) else math.inf
        t = c_div(N0, D1)
        th[r], tl[r] = c_hi(t), c_lo(t)
        terr[r] = _residue_error(_residue_slope(hN0, hN1, hD1, hD2), err[r], hN0, hD1, scale,
                                 nscale, 1.0, n, eps)
        sens = _pole_sensitivity(err[r], sep[r], hD1, hD2, 0.0)
        for k in range(2):
            j = 5 + 3 * k
            Dp, dDv, Np = c_load(Yh[j], Yl[j]), c_load(Yh[j + 1], Yl[j + 1]), c_load(Yh[j + 2], Yl[j + 2])
            dp, g = derivative_residue_dd(Np, N1, N0, D1, D2, dDv, Dp)
            gh[k, r], gl[k, r] = c_hi(g), c_lo(g)
            size = _derivative_residue_size(c_hi(Np), hN1, hN0, hD1, hD2, c_hi(dDv), c_hi(dp))
            gerr[k, r] = _derivative_error(size, sens, n, eps)
    return err, sep, th, tl, terr, gh, gl, gerr


def derivative_residue_dd(Np, N1, N0, D1, D2, dDv, Dp):
    """:func:`~.error_formulas.pole_shift` and :func:`~.error_formulas.derivative_residue` in
    double-double: dp = −Dp/d3', (∂θ d2 + d2'·dp)/d3' − d2 (∂θ d3' + d3''·dp)/d3'²."""
    dp = c_div(Dp, D1)
    dp = (-dp[0], -dp[1], -dp[2], -dp[3])
    g = c_sub(c_div(c_add(Np, c_mul(N1, dp)), D1),
              c_div(c_mul(N0, c_add(dDv, c_mul(D2, dp))), c_mul(D1, D1)))
    return dp, g


def _point(Th, Tl, A3, dl, df, n, m, nqa3, af, q, seeds, eps, close_up, iters):
    """One point (α, q) from the float64 poles ``seeds``: (status, sums (3,) rounded to float64,
    rel, poles (n,) rounded); status 1 when a coefficient is not usable."""
    acc = np.zeros(3, np.complex128)
    Qh, Ql, A3q = _alpha_tables_c(Th, Tl, A3, af)
    ok, Mh, Ml, Ca3 = _coefficients_c(Qh, Ql, A3q, dl, df, n, nqa3, q, eps)
    if not ok:
        return 1, acc, math.inf, seeds
    Rh = seeds.copy()
    Rl = np.zeros(n, np.complex128)
    _polish_c(Mh, Ml, Ca3, Rh, Rl, n, eps, iters)
    err, sep, th, tl, terr, gh, gl, gerr = _terms_c(Mh, Ml, Ca3, Rh, Rl, n, m, eps)
    Sh = np.zeros(3, np.complex128)
    Sl = np.zeros(3, np.complex128)
    err_sum = np.zeros(3)
    abs_sum = np.zeros(3)
    bad = False
    R = np.empty(n, np.complex128)
    for r in range(n):
        p = c_load(Rh[r], Rl[r])
        R[r] = c_value(p)
        mk = abs(Rh[r].imag) / err[r]
        if not c_finite(p) or sep[r] < 50 * err[r] or not (mk >= 4):
            bad = True
        if (Rh[r].imag > 0) != close_up:
            continue
        t = c_load(th[r], tl[r])
        s0 = c_add(c_load(Sh[0], Sl[0]), t)
        Sh[0], Sl[0] = c_hi(s0), c_lo(s0)
        abs_sum[0] += c_abs(t)
        err_sum[0] += terr[r]
        for k in range(2):
            g = c_load(gh[k, r], gl[k, r])
            sk = c_add(c_load(Sh[1 + k], Sl[1 + k]), g)
            Sh[1 + k], Sl[1 + k] = c_hi(sk), c_lo(sk)
            abs_sum[1 + k] += c_abs(g)
            err_sum[1 + k] += gerr[k, r]
    rel = 0.0
    for e in range(3):
        acc[e] = c_value(c_load(Sh[e], Sl[e]))
        x = _sum_relative_error(err_sum[e], abs_sum[e], Sh[e], n, eps)
        rel = max(rel, x if math.isfinite(x) else math.inf)
    # the sums are returned rounded to float64 and then multiplied by ±2πi (2π itself rounded):
    # three roundings of 2⁻⁵³, rounded up
    rel = math.inf if bad else rel + 2.0 ** -51
    return 0, acc, rel, R


#: the names the steps call, uncompiled until :func:`compile_kernel` replaces them
_root_error_bound, _residue_slope, _residue_error = ef.root_error_bound, ef.residue_slope, ef.residue_error
_derivative_residue_size, _derivative_error = ef.derivative_residue_size, ef.derivative_error
_pole_sensitivity, _sum_relative_error = ef.pole_sensitivity, ef.sum_relative_error
_alpha_tables_c, _coefficients_c, _polish_c, _terms_c, _point_c = (
    _alpha_tables, _coefficients, _polish, _terms, _point)
abs_alpha_table, coefficient_bounds = point_kernel.abs_alpha_table, point_kernel.coefficient_bounds
coefficient_scale, pole_scales = point_kernel.coefficient_scale, point_kernel.pole_scales

_FORMULAS = ("root_error_bound", "residue_slope", "residue_error", "derivative_residue_size",
             "derivative_error", "pole_sensitivity", "sum_relative_error")
_STEPS = ("derivative_residue_dd", "_horner_col", "_alpha_tables", "_coefficients", "_polish",
          "_terms", "_point")
_SHARED = ("abs_alpha_table", "coefficient_bounds", "coefficient_scale", "pole_scales")


#: the sources of the compiled code (its cache key)
SOURCES = (ef.__file__, dd.__file__, point_kernel.__file__, __file__)


@memoized("equivalent_flexibility.point_kernel_dd: binding of the compiled tier", maxsize=None, kind="compiled")
def compile_kernel() -> bool:
    """Bind the compiled tier: from the ahead-of-time module where it is built, else numba's JIT
    (:func:`compile_steps`), which then builds the module
    (:func:`trackstab_exact.core.jit.bind_kernel`); False without numba (:data:`jit.AVAILABLE`)."""
    return jit.bind_kernel("point_kernel_dd", SOURCES, {"point": "_point_c"}, globals(), compile_steps, _warm_up)


def _warm_up() -> None:
    """One call of the entry point (its signature), on the tiny stack."""
    st = tiny_point_stack()
    _point_dd(PointStackDD(st.T, st.T * 0, st.A3, st.n, st.m, st.nqa3, st.dl, st.df), 0.5,
              0.5 + 0j, np.zeros(1, np.complex128), True)


@memoized("equivalent_flexibility.point_kernel_dd: JIT of the steps", maxsize=None, kind="compiled")
def compile_steps() -> None:
    """numba's JIT of the tier's steps (the float64 kernel's shared steps and the double-double
    arithmetic compiled in).  Imports numba."""
    g = globals()
    point_kernel.compile_steps()
    for name in _SHARED:  # (steps shared with the float64 kernel, compiled there)
        g[name] = getattr(point_kernel, name + "_c")
    dd.compile_functions()
    for name in dd.FUNCTIONS:  # the arithmetic, compiled into the steps
        if name in g:
            g[name] = getattr(dd, name)
    for name in _FORMULAS:
        g["_" + name] = jit.compiled(getattr(ef, name))
    for name in _STEPS:
        c = jit.compiled(g[name], SOURCES)
        g[name] = c
        g[name + "_c"] = c


def point_dd(tables, af: float, q: complex, seeds, close_up: bool):
    """The double-double tier at one point (ξ = 0) from the float64 poles ``seeds`` (n,) on
    ``tables`` (:class:`~.stack.PointStackDD`): None when a coefficient is not usable, else
    (S, G_q, G_α, rel, R) as :func:`.point_kernel.point_float64` gives them."""
    compile_kernel()
    return _point_dd(tables, af, q, seeds, close_up)


def _point_dd(tables, af, q, seeds, close_up):
    """:func:`point_dd` on the entry point bound now (also while :func:`compile_kernel` runs)."""
    st = tables
    R0 = np.ascontiguousarray(seeds, dtype=np.complex128)
    return point_result(*_point_c(st.Th, st.Tl, st.A3, st.dl, st.df, st.n, st.m, st.nqa3,
                                  float(af), complex(q), R0, EPS_DD, bool(close_up), POLISH))


def warm() -> None:
    """Compile (or load) the tier now, e.g. before forking workers."""
    compile_kernel()

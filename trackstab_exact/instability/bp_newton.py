"""Newton on d3 = ∂d3/∂p = 0 in (p, q) at fixed α on the dense d3 table: branch points q_b (two
poles p colliding) from nearby starts, and dq_b/dα there; one scalar loop per point, compiled
(numba, :mod:`trackstab_exact.core.jit`) or, without numba, run as it is."""

from __future__ import annotations

import math

import numpy as np

from trackstab_exact.core import jit

from .settings import EPS64
from trackstab_exact.core.caches import memoized


def _coefficients(T, q, a, c, cq, ca):
    """c_k = Σ_ij T[k, i, j] q^i α^j and its q- and α-derivatives (Horner in α, then in q)."""
    K, NQ, NA = T.shape
    for k in range(K):
        s, sq, sa = 0j, 0j, 0j
        for i in range(NQ - 1, -1, -1):
            v, va = T[k, i, NA - 1], 0j
            for j in range(NA - 2, -1, -1):
                va = va * a + v
                v = v * a + T[k, i, j]
            sq = sq * q + s
            s = s * q + v
            sa = sa * q + va
        c[k], cq[k], ca[k] = s, sq, sa


def _at_pole(c, cq, x):
    """d3, ∂p d3, ∂p² d3, ∂q d3, ∂q∂p d3 at p = x (Horner with derivatives)."""
    f, f1, f2, g, g1 = 0j, 0j, 0j, 0j, 0j
    for k in range(c.shape[0] - 1, -1, -1):
        f2 = f2 * x + f1
        f1 = f1 * x + f
        f = f * x + c[k]
        g1 = g1 * x + g
        g = g * x + cq[k]
    return f, f1, 2 * f2, g, g1


def _finite(z):
    return math.isfinite(z.real) and math.isfinite(z.imag)


def _newton(T, a, p, q, iters, rtol, eps, ok, dqda):
    """Newton from (p[r], q[r]) for every r, in place; ok[r]: |dq| reached rtol·|q| (or the
    rounding floor of q, 16ε(|q| + α|p|)) before a step failed (singular Jacobian, non-finite
    step); dqda[r] = −∂α d3 / ∂q d3 at the last point."""
    K = T.shape[0]
    c = np.zeros(K, np.complex128)
    cq = np.zeros(K, np.complex128)
    ca = np.zeros(K, np.complex128)
    nan = complex(math.nan, math.nan)
    for r in range(p.shape[0]):
        for _ in range(iters):
            pa, qa = p[r], q[r]
            _coefficients(T, qa, a, c, cq, ca)
            F1, F2, F2p, F1q, F2q = _at_pole(c, cq, pa)
            det = F2 * F2q - F1q * F2p
            if det == 0:  # (numba raises on a complex /0)
                break
            dp = (F1 * F2q - F1q * F2) / det
            dq = (F2 * F2 - F2p * F1) / det
            if not (_finite(dp) and _finite(dq)):
                break
            p[r], q[r] = pa - dp, qa - dq
            if abs(dq) <= max(rtol * abs(qa), 16 * eps * (abs(qa) + abs(a) * abs(pa))):
                ok[r] = True
                break
        _coefficients(T, q[r], a, c, cq, ca)
        _f, _f1, _f2, Fq, _g1 = _at_pole(c, cq, p[r])
        Fa = 0j
        for k in range(K - 1, -1, -1):
            Fa = Fa * p[r] + ca[k]
        dqda[r] = -Fa / Fq if Fq != 0 else nan
    return 0


#: the sources of the compiled code (its cache key)
SOURCES = (__file__, jit.__file__)


@memoized("instability.bp_newton: binding of the compiled Newton step", maxsize=None, kind="compiled")
def _kernel():
    """:func:`_newton` compiled (its callees compiled into it): from the ahead-of-time module
    where it is built, else numba's JIT (which then builds the module;
    :func:`trackstab_exact.core.jit.bind_kernel`); itself without numba."""
    if not jit.bind_kernel("bp_newton", SOURCES, {"newton": "_newton_c"}, globals(), _compile_steps, _warm_up):
        return _newton
    return _newton_c


def _compile_steps() -> None:
    """numba's JIT of the Newton step and its callees (compiled into it)."""
    global _coefficients, _at_pole, _finite, _newton_c
    _coefficients, _at_pole, _finite = (jit.compiled(f) for f in (_coefficients, _at_pole, _finite))
    _newton_c = jit.compiled(_newton, SOURCES)


def _warm_up() -> None:
    """One call of the compiled step (its signature)."""
    _call(_newton_c, np.ones((3, 1, 1), complex), 0.5, [0.1j], [0.2j], 1, 1e-12)


#: the compiled Newton step once bound (:func:`_kernel`)
_newton_c = None


def bp_newton(T, alpha_f, p, q, iters=30, rtol=1e-12):
    """Newton on d3 = ∂d3/∂p = 0 in (p, q) at α = ``alpha_f`` from the starts (p, q) (arrays):
    (p, q, ok, dq/dα) at the solutions (``ok``: converged to rtol).

    Examples
    --------
    A branch point (d3 = ∂d3/∂p = 0) of Case 4 at α = 0.5, refined from a rough start
    (the start from :func:`~trackstab_exact.instability.branch_points.branch_points_full`):

    >>> from fractions import Fraction
    >>> from trackstab_exact.instability.branch_points import branch_points_full, d3_table
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> qs, ps, _ = branch_points_full(P, Fraction(1, 2))
    >>> k = int(np.argmin([abs(q - 0.0338) for q in qs]))
    >>> p, q, ok, dq = bp_newton(d3_table(P), 0.5, np.array([ps[k] * 1.001]), np.array([qs[k] * 1.001]))
    >>> bool(ok[0]), round(float(abs(q[0] - qs[k])), 12)
    (True, 0.0)
    """
    return _call(_kernel(), T, alpha_f, p, q, iters, rtol)


def _call(kernel, T, alpha_f, p, q, iters, rtol):
    """:func:`bp_newton` through ``kernel`` (the compiled loop, or :func:`_newton` itself)."""
    p = np.array(p, dtype=complex).ravel()
    q = np.array(q, dtype=complex).ravel()
    ok = np.zeros(p.shape, bool)
    dqda = np.zeros(p.shape, complex)
    T = np.ascontiguousarray(T, dtype=complex)
    kernel(T, float(alpha_f), p, q, int(iters), float(rtol), EPS64, ok, dqda)
    return p, q, ok, dqda


def warm() -> None:
    """Compile (or load from the cache) the kernel now, e.g. before forking workers."""
    bp_newton(np.ones((3, 1, 1), complex), 0.5, [0.1j], [0.2j], iters=1)

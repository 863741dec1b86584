"""Branch points q_b(α) of K(0, q) (zeros of Disc_p d3) and the singular frequencies (their real
parts): exact undamped roots moved to the damped model by Newton on d3 = ∂d3/∂p = 0."""

from __future__ import annotations

from fractions import Fraction
import math

import flint
import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.core.numbers import fraction_to_fmpq as _fmpq
from trackstab_exact.core.precision import workprec
from trackstab_exact.equivalent_flexibility.float_roots import companion_roots
from trackstab_exact.equivalent_flexibility import point_kernel, point_kernel_dd
from trackstab_exact.equivalent_flexibility.stack import point_stack_dd
from trackstab_exact.equivalent_flexibility.point import point_stack
from trackstab_exact.equivalent_flexibility.model import model_for
from trackstab_exact.guards import require_static_stability
from trackstab_exact.params import TrackParams

from . import bp_newton as _bp_kernel
from .bp_newton import bp_newton
from .checks import check_alpha, check_params
from trackstab_exact.core.caches import memoized


@memoized("instability.branch_points: undamped d3 polynomials", maxsize=64)
def _undamped_d3_mpoly(params: TrackParams):
    """The undamped d3 as an exact polynomial in (p, q, a) (python-flint)."""
    P0 = params.undamped_copy()
    ctx = flint.fmpq_mpoly_ctx.get(("p", "q", "a"), "lex")
    p, q, a = ctx.gens()
    coeffs = gen.d3(q, a, *[_fmpq(v) for v in P0.as_tuple()], I=0)
    d = ctx.from_dict({})
    for k, ck in enumerate(coeffs):
        d = d + ck * p ** k
    return d


@memoized("instability.branch_points: undamped discriminants", maxsize=64)
def _undamped_disc_mpoly(params: TrackParams):
    """Disc_p of the undamped d3 as an exact polynomial in (q, a) (once per parameter set)."""
    return _undamped_d3_mpoly(params).discriminant("p")


@memoized("instability.branch_points: undamped discriminant zeros", maxsize=2048)
def _undamped_disc_roots(params: TrackParams, alpha: Fraction) -> tuple:
    """All complex zeros q of the discriminant in p of the undamped d3(p; q, α) (an exact
    polynomial in q; its zeros isolated by python-flint)."""
    disc = _undamped_disc_mpoly(params).subs({"a": _fmpq(alpha)})
    terms = disc.to_dict()
    if not terms:
        return ()
    deg = max(e[1] for e in terms)
    cs = [flint.fmpq(0)] * (deg + 1)
    for e, v in terms.items():
        cs[e[1]] += v
    up = flint.fmpq_poly(cs)
    if up.degree() < 1:
        return ()
    num = up.numer()
    roots = []
    with workprec(64):
        try:
            roots = [complex(r.mid()) for r in flint.acb_poly(num).roots()]
        except ValueError:  # clustered roots at 64 bits: squarefree factors, certified isolation
            _, facs = num.factor_squarefree()
            for fac, _mult in facs:
                if fac.degree() >= 1:
                    roots.extend(complex(r.mid()) for r, _m in fac.complex_roots())
    return tuple(roots)


def _row_roots(C):
    """Roots of each row of C (N, n+1; ascending coefficients), trailing zero coefficients
    dropped row by row: a list of arrays (batched companion eigenvalues where the degree is full,
    :func:`trackstab_exact.equivalent_flexibility._companion_roots`)."""
    C = np.asarray(C, dtype=complex)
    full = C[:, -1] != 0
    out = [None] * C.shape[0]
    if full.any():
        idx = np.nonzero(full)[0]
        R = companion_roots(C[idx])
        for i, r in zip(idx, R):
            out[i] = r
    for i in np.nonzero(~full)[0]:
        c = C[i]
        nz = np.nonzero(c)[0]
        out[i] = companion_roots(c[None, :nz[-1] + 1])[0] if nz.size > 1 else np.zeros(0, complex)
    return out


def _double_root_ps(params, alpha_f, q0):
    """The double root p of the undamped d3(·; q0) for each q0 (the closest pair of roots,
    averaged)."""
    q0 = np.atleast_1d(np.asarray(q0, dtype=complex))
    C = _table_eval(d3_table(params.undamped_copy()), q0, alpha_f)[0].T
    return np.array([_closest_pair_mean(r) for r in _row_roots(C)], dtype=complex).reshape(q0.shape)


def _closest_pair_mean(r) -> complex:
    """The mean of the two closest of the roots r (the root itself if there is one)."""
    if len(r) < 2:
        return complex(r[0]) if len(r) else 0j
    d = np.abs(r[:, None] - r[None, :]) + np.eye(len(r)) * 1e300
    i, j = np.unravel_index(np.argmin(d), d.shape)
    return complex(0.5 * (r[i] + r[j]))


def prepare_tables(params: TrackParams) -> None:
    """Build the per-parameter-set tables of the slice scans once (the exact undamped discriminant,
    the dense d3 table, the single-point tables of K, the compiled kernels), e.g. before forking workers that inherit them."""
    import numpy.ma  # noqa: F401  (np.unique imports it at its first call: once, not in every worker)
    _undamped_disc_mpoly(params)
    d3_table(params)
    d3_table(params.undamped_copy())  # (the double roots of the undamped d3)
    point_stack(model_for(params))
    point_kernel.warm()
    point_kernel_dd.warm()
    point_stack_dd(model_for(params))
    _bp_kernel.warm()


def d3_table(params: TrackParams) -> np.ndarray:
    """Dense complex table T[k, i, j] with d3 = Σ_k p^k Σ_{i,j} T[k, i, j] q^i α^j: the model's
    (:meth:`~trackstab_exact.equivalent_flexibility.model.Model.dense`, one table per parameter set).

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> d3_table(P).ndim
    3
    """
    return model_for(params).dense("d3")


def _table_eval(T, q, a):
    """Coefficients c[k, n] at points (q_n, a_n) and their q- and α-derivatives."""
    q = np.atleast_1d(np.asarray(q, dtype=complex))
    a = np.broadcast_to(np.asarray(a, dtype=float), q.shape)
    nq, na = T.shape[1], T.shape[2]
    Vq = q[:, None] ** np.arange(nq)
    Va = a[:, None] ** np.arange(na)
    dVq = np.zeros_like(Vq)
    dVq[:, 1:] = Vq[:, :-1] * np.arange(1, nq)
    dVa = np.zeros_like(Va)
    dVa[:, 1:] = Va[:, :-1] * np.arange(1, na)
    C = np.einsum("kij,ni,nj->kn", T, Vq, Va)
    Cq = np.einsum("kij,ni,nj->kn", T, dVq, Va)
    Ca = np.einsum("kij,ni,nj->kn", T, Vq, dVa)
    return C, Cq, Ca


def bp_newton_table(T, alpha_f, p, q, iters=30, rtol=1e-12):
    """Newton on d3 = ∂d3/∂p = 0 in (p, q) using the dense table; also dq/dα at the solution
    (:func:`~trackstab_exact.instability.bp_newton.bp_newton`)."""
    return bp_newton(T, alpha_f, p, q, iters, rtol)


@memoized("instability.branch_points: damped branch points", maxsize=2048)
def branch_points_full(params: TrackParams, alpha: Fraction) -> tuple:
    """((q_b…), (p_b…), (singular…)): damped discriminant zeros (those near the positive axis
    moved by Newton to the damped model and classified by :func:`singular_flags`)."""
    q0s = _undamped_disc_roots(params, alpha)
    if not q0s:
        return (), (), ()
    q0 = np.array(q0s, dtype=complex)
    af = float(alpha)
    out = q0.copy()
    pout = np.full(q0.shape, np.nan + 0j)
    near = (q0.real > -0.05 * np.abs(q0) - 1e-9) & (np.abs(q0.imag) < 0.5 * np.abs(q0) + 1e-6)
    idx = np.nonzero(near)[0]
    if idx.size:
        p0 = _double_root_ps(params, af, q0[idx])
        dmax = float(max(params.damping))
        steps = 1 if dmax <= 1e-3 else int(min(12, 2 + math.ceil(math.log10(dmax / 1e-3) * 4)))
        p, q = p0, q0[idx].copy()
        good = np.ones(idx.size, bool)
        for s in range(1, steps + 1):
            Pt = params.with_(eta_p=params.eta_p * s / steps, eta_b=params.eta_b * s / steps,
                              eta_f=params.eta_f * s / steps) if steps > 1 else params
            pn, qn, ok, _ = bp_newton_table(d3_table(Pt), af, p, q)
            jump = np.abs(qn - q) > 0.5 * np.abs(q) + 10 * dmax
            good &= ok & ~jump
            p = np.where(good, pn, p)
            q = np.where(good, qn, q)
        out[idx] = np.where(good, q, q0[idx])
        pout[idx] = np.where(good, p, np.nan)
    # only the refined zeros near the positive axis are classified; the others stay "singular"
    # (conservative: they only make the grid finer where K is smooth anyway)
    sing = np.ones(out.size, bool)
    if idx.size:
        sing[idx] = singular_flags(params, af, out[idx], pout[idx])
    sing = tuple(bool(x) for x in sing)
    return tuple(complex(z) for z in out), tuple(complex(z) for z in pout), sing


def singular_flags(params, af, qb, pb) -> np.ndarray:
    """Whether each collision (p_b, q_b) is a branch point of K(0, ·) seen from the real axis:
    at real q = Re q_b the two poles next to p_b lie on opposite sides of the real p-axis (a
    collision of two poles on the same side leaves the residue sum analytic).  One batched root
    computation for all of them."""
    qb = np.atleast_1d(np.asarray(qb, dtype=complex))
    pb = np.atleast_1d(np.asarray(pb, dtype=complex))
    out = np.ones(qb.size, bool)
    fin = np.isfinite(pb) & np.isfinite(qb)
    if not fin.any():
        return out
    idx = np.nonzero(fin)[0]
    C = _table_eval(d3_table(params), qb[idx].real.astype(complex), af)[0].T
    for k, r in zip(idx, _row_roots(C)):
        if len(r) < 2:
            continue
        i = np.argsort(np.abs(r - pb[k]))[:2]
        s = np.sign(r[i].imag)
        out[k] = bool(s[0] != s[1] or s[0] == 0)
    return out


def branch_points_cached(params: TrackParams, alpha: Fraction) -> tuple:
    """Branch points of K(0, ·) (singular collisions, see :func:`singular_flags`)."""
    qs, _ps, sing = branch_points_full(params, alpha)
    return tuple(q for q, s in zip(qs, sing) if s)


def branch_points(params, alpha) -> np.ndarray:
    """Complex q where two p-poles of d2/d3 collide (damped discriminant zeros), all of them.

    The zeros of the undamped discriminant Disc_p d3(p; q, α) are exact (python-flint); those near
    the positive real q-axis are moved to the damped model by Newton on d3 = ∂d3/∂p = 0.

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> bps = branch_points(P, "0.5")
    >>> bps.size, [round(float(abs(b)), 6) for b in sorted(bps, key=abs)[:2]]
    (32, [0.033809, 0.036284])
    """
    params = check_params(params)
    return np.array(branch_points_cached(params, check_alpha(alpha)), dtype=complex)


def singular_frequencies(params, alpha) -> np.ndarray:
    """Undamped singular frequencies at α: real q > 0 where d3(p; q) has a double *real* root p.

    These are where the zeros of Im K(0, q) cluster at low damping (the damped branch points sit
    at distance ≈ η above them).

    Examples
    --------
    The branch points of Case 4 at α = 0.5 next to the positive q-axis, where the slice scans
    refine their grids:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> singular_frequencies(P, "0.5").round(6)
    array([0.033809, 0.043042, 0.043116])
    """
    if not isinstance(params, TrackParams):
        raise ValueError("params must be a TrackParams")
    require_static_stability(params)
    a = check_alpha(alpha)
    z = np.array(_undamped_disc_roots(params, a), dtype=complex)
    z = z[(z.real > 0) & (np.abs(z.imag) <= 1e-12 * np.abs(z))].real
    if not z.size:
        return np.zeros(0)
    p = _double_root_ps(params, float(a), z)
    return np.sort(z[np.abs(p.imag) <= 1e-6 * np.maximum(1.0, np.abs(p))])


def bp_distance(q, bps):
    """Distance from real q to the nearest branch point (vectorized over q).

    Examples
    --------
    >>> bp_distance(np.array([0.0, 2.0]), np.array([1 + 1j, 3 + 0j]))
    array([1.41421356, 1.        ])
    """
    if bps.size == 0:
        return np.full(np.shape(q), np.inf)
    return np.min(np.abs(np.asarray(q, dtype=float)[..., None] - bps[None, :]), axis=-1)


def q_max(bps) -> float:
    """The top of a slice scan: four times the largest modulus of the branch points ``bps`` with
    Re q > 0, at least 2.

    Examples
    --------
    >>> q_max(np.array([0.3 + 0.1j, -5.0])), q_max(np.array([1.0 + 0.5j]))
    (2.0, 4.47213595499958)
    """
    pos = bps[bps.real > 0] if bps.size else bps
    r = float(np.max(np.abs(pos))) if pos.size else 0.0
    return max(4.0 * r, 2.0)

"""Instability lines and the critical velocity of a moving mass (Secs. 3.2, 5.2–5.4).

The mass-induced frequencies q_M are the roots of the characteristic equation (Eqs. 38, 41–43)

    f(q) = π − 2 ηM q² K(0, q) = 0,

K the equivalent flexibility (Eq. 37, :func:`trackstab_exact.flexibility.flexibility`); the motion
is unstable when some q_M has Im q_M < 0 (time factor e^{iqτ}).  A root crosses the real axis
exactly where K(0, q) is real for a real q, at the mass ratio ηM = π/(2 q² K(0, q)) (Sec. 3.2).
Those points, traced over α, are the *instability lines* of Figs. 6, 7, 13–19.

Contents
--------
* :func:`instability_points` — every real q > 0 with Im K(0, q) = 0 at one α (a complete scan).
* :func:`instability_lines` — the branches in the α–ηM plane (continuation along Im K = 0).
* :func:`stability` — number of mass-induced frequencies with Im q_M < 0 (argument principle).
* :func:`mass_critical_velocity` — the lowest unstable α for a given ηM, to any number of digits,
  with every α-interval of instability.
* :func:`classify` — regular / irregular (Sec. 5.3, properties (i)–(iv)).

Completeness of the scan at fixed α (why no crossing is missed)
---------------------------------------------------------------
K(0, ·) restricted to real q is the restriction of a function analytic off the points where two
p-poles of d2/d3 collide, i.e. off the zeros q_b of the discriminant Disc_p d3(p; q, α) (a p-pole
crossing the real p-axis only happens at Im q > 0 for a damped model and does not affect the
analytic continuation from the real axis).  The scan therefore:

1. computes every zero of the *undamped* discriminant exactly (python-flint, a polynomial of
   degree ≈ 38 in q) and moves each to its damped position by Newton on d3 = ∂d3/∂p = 0 in (p, q);
   with damping η the near-real ones sit at distance ≈ η from the real axis — these are the
   singular frequencies where K varies on a scale η;
2. samples q from 0 (Im K(0, 0) = 0 by the symmetry K(0, −q) = conj K(0, q), so the scan works with
   g(q) = Im K(0, q)/q, which is analytic at 0 with g(0) = Im ∂K/∂q(0, 0)) with steps
   h ≤ c·ρ(q), ρ(q) the distance to the nearest q_b (c = ``grid_factor``, 0.15);
3. on every interval uses the cubic Hermite interpolant of g (values and analytic ∂K/∂q): by the
   Cauchy estimate on a disc of radius ≈ ρ/2 its error is below ≈ c⁴·M (M ≈ |K| + ρ|∂K/∂q| at the
   ends); an interval with no sign change but whose interpolant comes within that bound of zero
   is bisected until a pair of roots is resolved or excluded;
4. signs of Im K that the float path cannot decide (|Im K| below its error estimate) are
   decided in ball arithmetic;
5. above q_max = max(4 max |q_b|, 2) the flexibility tends to the free-beam value
   K ≈ −(π/2)(1 + i)(2q)^(−3/2) (phase −3π/4): the scan checks on a tail grid up to 30 q_max that
   |K/K_beam − 1| < 1/2 (so Im K < 0, no crossing) and extends q_max if not.
Below any q the value ηM = π/(2q²K) is large for small q, but the scan starts at q = 0 anyway, so
points with huge ηM are found too.

Branches (continuation)
-----------------------
The curve g(α, q) = 0 is traced by pseudo-arclength continuation in coordinates adapted to the
nearest near-real branch point q_b(α) (tracked in α by Newton):  v = asinh((q − Re q_b)/|Im q_b|),
so a branch that runs at a distance 1e-8 from a singular frequency at damping 1e-10 is as smooth in
(α, v) as one far from it.  Derivatives are analytic (∂K/∂q, ∂K/∂α from the residues).  Seeds
come from complete slice scans on an α grid; every slice point must lie on a traced branch, and
near-misses (an extremum of g in q close to zero compared with |∂g/∂α|·Δα) add slices, so closed
branches born between slices are found.

Low damping: cores of crossings, error-bounded values, no bridging
-----------------------------------------------------------------
Where two singular frequencies cross (and where one reaches q = 0, a CV) the zero set of Im K
has structure on the scale of the damping in both α and q: at η = 1e-10 the instability line
of Case 1 folds twice within 1e-12 of the crossing at α ≈ 0.151650023 and dips to ηM ≈ 16
there — an interval of instability 1.5e-8 wide for ηM = 60.  Three things resolve it:

1. *Ladders of slices.*  Every such crossing is predicted from the branch points of the seeding
   slices and refined by Newton on the tracked branch points (:func:`_special_points`); its core
   width w = |Im q_b| / |Re(q_b1' − q_b2')| sets extra complete slices at α_c ± w·32^k, from the
   core out to the seeding step, so a complete scan meets the structure on every scale.
2. *Error-bounded values of K.*  The continuation evaluates K, ∂K/∂q, ∂K/∂α with
   :func:`~trackstab_exact.flexibility.flexibility_point` (float64 with a real a-posteriori bound,
   else longdouble, else ball arithmetic); the corrector's tolerances follow that bound and the
   resolution of the float coordinates (next to a core K changes by ~1e-6 per ulp of α).  A
   trace that stalls is retried with tighter bounds, then with ball arithmetic only
   (``_ESCALATION``).
3. *No bridging.*  A trace that still cannot continue ends "stalled"; the end is reported in
   :attr:`InstabilityLines.unresolved` and the lines are not ``complete``.  Results built on
   them say so (``complete`` / ``checked``) or, when asked to be strict, raise
   :class:`IncompleteResultError`.

The ends of intervals of instability are proved by :mod:`trackstab_exact.level_crossing`
(Krawczyk in (α, q) with ball values of K and its Jacobian over the box); the count N on each
interval is the branch formula, checked by the argument principle and by the certified
direction of each crossing.  What is *not* proved is the absence of a component of Im K = 0
that meets no slice: between slices completeness rests on the continuation, the ladders and the
near-miss slices, and is tested by refinement (half the slice step and half the grid factor
give the same answer).

Supported range (bounded time): damping ratios in [1e-12, 1] (``DAMPING_RANGE``) and α ≤ 20
(``ALPHA_MAX``); outside it every public function of this module refuses at once.

Sign convention of the branch count
-----------------------------------
Along the real axis f has Im f = −2ηM q² Im K and, at a crossing q_k, Re f = π(1 − ηM/ηM_k).
f(0) = π and arg f → π/4 as q → +∞ (free beam); with f(−q) = conj f(q) the argument principle on
the lower half plane gives N = −2 w, w the winding of f(q), q ∈ [0, ∞), around 0 counted at the
crossings of the negative real axis.  Those are the crossings with 0 < ηM_k < ηM and each adds
sign(d Im K/dq) to w, so

    N = 2 Σ_{0 < ηM_k < ηM} −sign(d Im K/dq)(q_k)       (verified; the issue's formula is right).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from fractions import Fraction

import flint
import mpmath
import numpy as np

from trackstab_exact import polynomials as gen
from trackstab_exact._numbers import arb_mid_fraction as _arb_to_fraction
from trackstab_exact._numbers import bits_for_digits as _bits
from trackstab_exact._numbers import fraction_to_fmpq as _fmpq
from trackstab_exact._numbers import real_arg, real_range, to_fraction
from trackstab_exact.flexibility import PoleOnRealAxisError, _companion_roots, flexibility, flexibility_point
from trackstab_exact.level_crossing import CrossingNotCertified, certify_level_crossing, level_newton_float
from trackstab_exact.guards import require_static_stability
from trackstab_exact.params import TrackParams
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import StabilityVerdict, TableMixin

__all__ = [
    "InstabilityPoint",
    "InstabilityPoints",
    "instability_points",
    "InstabilityBranch",
    "InstabilityLines",
    "UnresolvedPiece",
    "instability_lines",
    "OnStabilityBoundary",
    "stability",
    "MassCriticalVelocity",
    "mass_critical_velocity",
    "UnstableInterval",
    "UnstableIntervals",
    "unstable_intervals",
    "IncompleteResultError",
    "Classification",
    "classify",
    "branch_points",
    "singular_frequencies",
]

GRID_FACTOR = 0.15
#: float-mode error level accepted while scanning (points above it go to ball arithmetic)
SCAN_RTOL = 1e-6
#: error bound of K accepted while tracing (the corrector's tolerances follow the actual bound);
#: slice crossings are re-solved at MATCH_RTOL
TRACE_RTOL = 1e-5
MATCH_RTOL = 1e-10
#: error levels of K in the Newton refinement of the zeros found by a scan: the iteration runs
#: with the first, and finishes with the second once it reaches the first's noise level
ROOT_RTOL = 1e-9
ROOT_RTOL_FINAL = 1e-10
#: error levels of K, in turn, where the argument principle meets a value of f close to 0
#: (float tiers, then ball arithmetic)
ARGUMENT_RTOL = (1e-13, 1e-25)
#: (rtol, min_tier) of K when a trace stalls: float tiers to a tighter bound, then balls only
_ESCALATION = ((TRACE_RTOL, 1), (1e-10, 1), (1e-13, 3))
#: accepted steps at a raised accuracy after which the trace steps back down one level
_DEESCALATE_AFTER = 25
_HERMITE_EPS = 4e-3
#: damping ratios ηp, ηb, ηf supported by the instability analysis (bounded time; refused outside)
DAMPING_RANGE = (Fraction(1, 10 ** 12), Fraction(1))
#: largest velocity ratio α supported by the instability analysis
ALPHA_MAX = 20


# ============================================================================ helpers
def _check_params(params) -> TrackParams:
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    if params.eta_p <= 0 or params.eta_b <= 0 or params.eta_f <= 0:
        raise ValueError(
            "params must be damped (eta_p, eta_b, eta_f > 0): K(0, q) has poles on the real p-axis "
            f"otherwise; got damping {tuple(str(d) for d in params.damping)} — use "
            "params.with_damping(eta)")
    lo, hi = DAMPING_RANGE
    for name, d in (("eta_p", params.eta_p), ("eta_b", params.eta_b), ("eta_f", params.eta_f)):
        if not lo <= d <= hi:
            raise ValueError(
                f"{name} = {float(d):.3g} is outside the supported damping range [{float(lo):g}, "
                f"{float(hi):g}] of the instability analysis (below it the singular structure of K "
                "is finer than the bounded-time search resolves) — use params.with_damping(eta)")
    return require_static_stability(params)


def _check_alpha(alpha, name="alpha") -> Fraction:
    a = real_arg(alpha, name, positive=True)
    if a > ALPHA_MAX:
        raise ValueError(f"{name} = {float(a):g} is above the supported α ≤ {ALPHA_MAX} of the "
                         "instability analysis")
    return a


def _check_alpha_range(lo, hi):
    if hi > ALPHA_MAX:
        raise ValueError(f"alpha_range ends at {float(hi):g}, above the supported α ≤ {ALPHA_MAX} of "
                         "the instability analysis")


def _float_params(params: TrackParams):
    return params.as_tuple(float)


def _coeff_matrix(fun, q, alpha, P):
    """Coefficients (ascending p) of a generated polynomial at an array of complex q: (n, N)."""
    q = np.asarray(q, dtype=complex)
    c = fun(q, alpha, *P, I=1j)
    return np.array([np.broadcast_to(np.asarray(ci, dtype=complex), q.shape) for ci in c])


def _horner(c, x):
    """Σ_k c[k] x^k for coefficient matrix c (n, N) and x (N,)."""
    acc = np.zeros_like(x, dtype=complex) + c[-1]
    for k in range(c.shape[0] - 2, -1, -1):
        acc = acc * x + c[k]
    return acc


def _dcoeff(c):
    n = c.shape[0]
    return c[1:] * np.arange(1, n)[:, None]


# ============================================================================ singular structure
@functools.lru_cache(maxsize=64)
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


@functools.lru_cache(maxsize=64)
def _undamped_disc_mpoly(params: TrackParams):
    """Disc_p of the undamped d3 as an exact polynomial in (q, a) (once per parameter set)."""
    return _undamped_d3_mpoly(params).discriminant("p")


@functools.lru_cache(maxsize=2048)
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
    old = flint.ctx.prec
    roots = []
    try:
        flint.ctx.prec = 64
        try:
            roots = [complex(r.mid()) for r in flint.acb_poly(num).roots()]
        except ValueError:  # clustered roots at 64 bits: squarefree factors, certified isolation
            _, facs = num.factor_squarefree()
            for fac, _mult in facs:
                if fac.degree() >= 1:
                    roots.extend(complex(r.mid()) for r, _m in fac.complex_roots())
    finally:
        flint.ctx.prec = old
    return tuple(roots)


def _row_roots(C):
    """Roots of each row of C (N, n+1; ascending coefficients), trailing zero coefficients
    dropped row by row: a list of arrays (batched companion eigenvalues where the degree is full,
    :func:`trackstab_exact.flexibility._companion_roots`)."""
    C = np.asarray(C, dtype=complex)
    full = C[:, -1] != 0
    out = [None] * C.shape[0]
    if full.any():
        idx = np.nonzero(full)[0]
        R = _companion_roots(C[idx])
        for i, r in zip(idx, R):
            out[i] = r
    for i in np.nonzero(~full)[0]:
        c = C[i]
        nz = np.nonzero(c)[0]
        out[i] = _companion_roots(c[None, :nz[-1] + 1])[0] if nz.size > 1 else np.zeros(0, complex)
    return out


def _double_root_ps(params, alpha_f, q0):
    """The double root p of the undamped d3(·; q0) for each q0 (the closest pair of roots,
    averaged)."""
    q0 = np.atleast_1d(np.asarray(q0, dtype=complex))
    C = _table_eval(_d3_table(params.undamped_copy()), q0, alpha_f)[0].T
    return np.array([_closest_pair_mean(r) for r in _row_roots(C)], dtype=complex).reshape(q0.shape)


def _closest_pair_mean(r) -> complex:
    """The mean of the two closest of the roots r (the root itself if there is one)."""
    if len(r) < 2:
        return complex(r[0]) if len(r) else 0j
    d = np.abs(r[:, None] - r[None, :]) + np.eye(len(r)) * 1e300
    i, j = np.unravel_index(np.argmin(d), d.shape)
    return complex(0.5 * (r[i] + r[j]))


def _bp_newton(Pf, alpha_f, p, q, iters=40, rtol=1e-12):
    """Newton on d3 = ∂d3/∂p = 0 in (p, q) (vectorized); returns (p, q, converged)."""
    p = np.array(p, dtype=complex).ravel()
    q = np.array(q, dtype=complex).ravel()
    ok = np.zeros(p.shape, bool)
    act = np.arange(p.size)
    for _ in range(iters):
        if act.size == 0:
            break
        pa, qa = p[act], q[act]
        c = _coeff_matrix(gen.d3, qa, alpha_f, Pf)
        cq = _coeff_matrix(gen.d3_dq, qa, alpha_f, Pf)
        c1 = _dcoeff(c)
        c2 = _dcoeff(c1)
        cq1 = _dcoeff(cq)
        F1 = _horner(c, pa)
        F2 = _horner(c1, pa)
        F2p = _horner(c2, pa)
        F1q = _horner(cq, pa)
        F2q = _horner(cq1, pa)
        det = F2 * F2q - F1q * F2p
        with np.errstate(all="ignore"):
            dp = (F1 * F2q - F1q * F2) / det
            dq = (F2 * F2 - F2p * F1) / det
        bad = ~np.isfinite(dp) | ~np.isfinite(dq)
        dp = np.where(bad, 0, dp)
        dq = np.where(bad, 0, dq)
        p[act] = pa - dp
        q[act] = qa - dq
        done = (np.abs(dq) <= rtol * np.maximum(np.abs(qa), 1e-300)) & ~bad
        ok[act[done]] = True
        act = act[~done & ~bad]
    return p, q, ok


@functools.lru_cache(maxsize=64)
def _d3_table(params: TrackParams) -> np.ndarray:
    """Dense complex table T[k, i, j] with d3 = Σ_k p^k Σ_{i,j} T[k, i, j] q^i α^j (exact → float)."""
    return _dense_table(params, gen.d3)


@functools.lru_cache(maxsize=64)
def _d2_table(params: TrackParams) -> np.ndarray:
    """Dense complex table of d2 (as :func:`_d3_table`)."""
    return _dense_table(params, gen.d2)


def _dense_table(params, fun):
    ctx = flint.fmpq_mpoly_ctx.get(("q", "a", "i"), "lex")
    q, a, i = ctx.gens()
    coeffs = fun(q, a, *[_fmpq(v) for v in params.as_tuple()], I=i)
    entries = []
    for k, c in enumerate(coeffs):
        if hasattr(c, "to_dict"):
            for (eq, ea, ei), v in c.to_dict().items():
                entries.append((k, int(eq), int(ea), (1, 1j, -1, -1j)[int(ei) % 4] * float(v)))
        elif c != 0:
            entries.append((k, 0, 0, complex(float(c))))
    nq = 1 + max(e[1] for e in entries)
    na = 1 + max(e[2] for e in entries)
    T = np.zeros((len(coeffs), nq, na), dtype=complex)
    for k, eq, ea, v in entries:
        T[k, eq, ea] += v
    return T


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


_EPS64 = float(np.finfo(float).eps)


def _bp_newton_table(T, alpha_f, p, q, iters=30, rtol=1e-12):
    """Newton on d3 = ∂d3/∂p = 0 in (p, q) using the dense table; also dq/dα at the solution."""
    p = np.array(p, dtype=complex).ravel()
    q = np.array(q, dtype=complex).ravel()
    ok = np.zeros(p.shape, bool)
    act = np.arange(p.size)
    for _ in range(iters):
        if act.size == 0:
            break
        pa, qa = p[act], q[act]
        c, cq, _ca = _table_eval(T, qa, alpha_f)
        c1 = _dcoeff(c)
        F1, F2, F2p = _horner(c, pa), _horner(c1, pa), _horner(_dcoeff(c1), pa)
        F1q, F2q = _horner(cq, pa), _horner(_dcoeff(cq), pa)
        det = F2 * F2q - F1q * F2p
        with np.errstate(all="ignore"):
            dp = (F1 * F2q - F1q * F2) / det
            dq = (F2 * F2 - F2p * F1) / det
        bad = ~np.isfinite(dp) | ~np.isfinite(dq)
        p[act] = pa - np.where(bad, 0, dp)
        q[act] = qa - np.where(bad, 0, dq)
        # converged: |dq| at rtol, or at the rounding floor of q (next to q = 0, where a branch
        # point goes through the axis at a CV, rtol·|q| is below what float64 resolves)
        floor = 16 * _EPS64 * (np.abs(qa) + abs(alpha_f) * np.abs(pa))
        done = (np.abs(dq) <= np.maximum(rtol * np.abs(qa), floor)) & ~bad
        ok[act[done]] = True
        act = act[~done & ~bad]
    c, cq, ca = _table_eval(T, q, alpha_f)
    with np.errstate(all="ignore"):
        dqda = -_horner(ca, p) / _horner(cq, p)
    return p, q, ok, dqda


@functools.lru_cache(maxsize=2048)
def _branch_points_full(params: TrackParams, alpha: Fraction) -> tuple:
    """((q_b…), (p_b…), (singular…)): damped discriminant zeros (those near the positive axis
    moved by Newton to the damped model and classified by :func:`_singular_flags`)."""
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
            pn, qn, ok, _ = _bp_newton_table(_d3_table(Pt), af, p, q)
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
        sing[idx] = _singular_flags(params, af, out[idx], pout[idx])
    sing = tuple(bool(x) for x in sing)
    return tuple(complex(z) for z in out), tuple(complex(z) for z in pout), sing


def _singular_flags(params, af, qb, pb) -> np.ndarray:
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
    C = _table_eval(_d3_table(params), qb[idx].real.astype(complex), af)[0].T
    for k, r in zip(idx, _row_roots(C)):
        if len(r) < 2:
            continue
        i = np.argsort(np.abs(r - pb[k]))[:2]
        s = np.sign(r[i].imag)
        out[k] = bool(s[0] != s[1] or s[0] == 0)
    return out


def _branch_points_cached(params: TrackParams, alpha: Fraction) -> tuple:
    """Branch points of K(0, ·) (singular collisions, see :func:`_singular_flags`)."""
    qs, _ps, sing = _branch_points_full(params, alpha)
    return tuple(q for q, s in zip(qs, sing) if s)


def branch_points(params, alpha) -> np.ndarray:
    """Complex q where two p-poles of d2/d3 collide (damped discriminant zeros), all of them.

    The zeros of the undamped discriminant Disc_p d3(p; q, α) are exact (python-flint); those near
    the positive real q-axis are moved to the damped model by Newton on d3 = ∂d3/∂p = 0.
    """
    params = _check_params(params)
    return np.array(_branch_points_cached(params, _check_alpha(alpha)), dtype=complex)


def singular_frequencies(params, alpha) -> np.ndarray:
    """Undamped singular frequencies at α: real q > 0 where d3(p; q) has a double *real* root p.

    These are where the zeros of Im K(0, q) cluster at low damping (the damped branch points sit
    at distance ≈ η above them).
    """
    if not isinstance(params, TrackParams):
        raise ValueError("params must be a TrackParams")
    require_static_stability(params)
    a = _check_alpha(alpha)
    z = np.array(_undamped_disc_roots(params, a), dtype=complex)
    z = z[(z.real > 0) & (np.abs(z.imag) <= 1e-12 * np.abs(z))].real
    if not z.size:
        return np.zeros(0)
    p = _double_root_ps(params, float(a), z)
    return np.sort(z[np.abs(p.imag) <= 1e-6 * np.maximum(1.0, np.abs(p))])


# ============================================================================ the q-grid
def _rho(q, bps):
    """Distance from real q to the nearest branch point (vectorized over q)."""
    if bps.size == 0:
        return np.full(np.shape(q), np.inf)
    return np.min(np.abs(np.asarray(q, dtype=float)[..., None] - bps[None, :]), axis=-1)


def _q_max(bps) -> float:
    pos = bps[bps.real > 0] if bps.size else bps
    r = float(np.max(np.abs(pos))) if pos.size else 0.0
    return max(4.0 * r, 2.0)


def _scan_grid(bps, q_hi, c=GRID_FACTOR, h_cap=None):
    """Points 0 = q_0 < q_1 < … ≥ q_hi with spacing ≈ c ρ(q) (ρ: distance to the nearest
    branch point), capped at h_cap (default q_hi/40).

    Vectorized: the cell count C(q) = ∫_0^q dq'/(c min(ρ, h_cap/c)) is integrated on the union
    of local geometric grids around every branch point (q_b ± |Im q_b| sinh(c n/2)), which
    resolves ρ, and the grid is placed at the integers of C.
    """
    h_cap = q_hi / 40 if h_cap is None else h_cap
    b = np.asarray(bps, dtype=complex)
    parts = [np.linspace(0.0, q_hi, int(math.ceil(q_hi / h_cap)) * 2 + 1)]
    for z in b:
        x = z.real
        w = max(abs(z.imag), 1e-13 * max(abs(x), 1e-3))
        if x + q_hi < 0 or x - q_hi > q_hi:
            continue
        nmax = math.asinh(2 * q_hi / w) / (0.5 * c)
        n = np.arange(0, int(math.ceil(nmax)) + 1) * (0.5 * c)
        off = w * np.sinh(n)
        off = off[off <= 2 * q_hi]
        parts.append(x + off)
        parts.append(x - off)
    U = np.concatenate(parts)
    U = np.unique(U[(U >= 0) & (U <= q_hi)])
    if U[0] > 0:
        U = np.concatenate([[0.0], U])
    if U[-1] < q_hi:
        U = np.concatenate([U, [q_hi]])
    rho = _rho(U, b) if b.size else np.full(U.shape, np.inf)
    rho = np.maximum(rho, 1e-13 * np.maximum(U, 1e-3))  # (a branch point left on the axis)
    dens = 1.0 / (c * np.minimum(rho, h_cap / c))
    C = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(U))])
    if not C[-1] < 2e6:  # pragma: no cover - never seen
        raise RuntimeError(f"the q-grid would need {C[-1]:.3g} points (branch points {b})")
    n = int(math.ceil(C[-1]))
    targets = np.arange(0, n + 1, dtype=float)
    q = np.interp(targets, C, U)
    q = np.unique(np.concatenate([q, [q_hi]]))
    return q


def _k_beam(q):
    """Free-beam limit of K(0, q) for large real q > 0: −(π/2)(1 + i)(2q)^(−3/2)."""
    return -(np.pi / 2) * (1 + 1j) * (2 * np.asarray(q, dtype=float)) ** -1.5


# ============================================================================ evaluation
@dataclass
class _Samples:
    """g = Im K/q on a q-grid with its derivative, the K values and their error estimates."""

    q: np.ndarray
    K: np.ndarray
    Kq: np.ndarray
    rel: np.ndarray
    g: np.ndarray = None
    gp: np.ndarray = None

    def __post_init__(self):
        q, K, Kq = self.q, self.K, self.Kq
        with np.errstate(all="ignore"):
            g = np.where(q > 0, K.imag / np.where(q > 0, q, 1), Kq.imag)
            gp = np.where(q > 0, (q * Kq.imag - K.imag) / np.where(q > 0, q, 1) ** 2, np.nan)
        self.g, self.gp = g, gp


def _evaluate(params, alpha_f, q, rtol=SCAN_RTOL):
    q = np.asarray(q, dtype=float)
    (K, Kq), info = flexibility(params, alpha_f, q, derivative=True, rtol=rtol, return_info=True)
    K = np.atleast_1d(np.asarray(K, dtype=complex))
    Kq = np.atleast_1d(np.asarray(Kq, dtype=complex))
    rel = np.atleast_1d(np.asarray(info.rel_error, dtype=float))
    rel = np.minimum(rel, rtol)  # the float tiers' estimate, or 10^-digits of the ball fallback
    return _Samples(np.atleast_1d(q), K, Kq, rel)


def _sign_certain(params, alpha: Fraction, q: float, what="K") -> int:
    """Sign of Im K(0, q) (what="K") or of Im ∂K/∂q (what="Kq", used at q = 0) in ball arithmetic."""
    for digits in (12, 25, 50, 100):
        K, Kq = flexibility(params, alpha, Fraction(q), digits=digits, derivative=True)
        x = (K if what == "K" else Kq).imag
        if x > 0:
            return 1
        if x < 0:
            return -1
    return 0


def _certified_signs(params, alpha: Fraction, s: _Samples) -> np.ndarray:
    """sign(g) at the samples; signs the float estimate cannot decide come from ball arithmetic."""
    sg = np.sign(s.g).astype(int)
    absK = np.where(s.q > 0, np.abs(s.K), np.abs(s.Kq))
    val = np.where(s.q > 0, s.K.imag, s.Kq.imag)
    unsure = np.abs(val) <= 50 * s.rel * absK + 1e-300
    for i in np.nonzero(unsure)[0]:
        sg[i] = _sign_certain(params, alpha, float(s.q[i]), "K" if s.q[i] > 0 else "Kq")
    return sg


def _hermite_min(qa, qb, ga, gb, ma, mb, nt=24):
    """Samples of the cubic Hermite interpolant on each interval: (values (N, nt), t)."""
    t = np.linspace(0, 1, nt + 2)[1:-1]
    h = (qb - qa)[:, None]
    t2, t3 = t * t, t * t * t
    h00 = 2 * t3 - 3 * t2 + 1
    h10 = t3 - 2 * t2 + t
    h01 = -2 * t3 + 3 * t2
    h11 = t3 - t2
    ma = np.where(np.isfinite(ma), ma, (gb - ga) / (qb - qa))
    mb = np.where(np.isfinite(mb), mb, (gb - ga) / (qb - qa))
    H = (ga[:, None] * h00 + h * ma[:, None] * h10 + gb[:, None] * h01 + h * mb[:, None] * h11)
    return H, t


def _carry(q_old, values, q_new):
    """Per-sample integers of the points q_old carried over to the refined grid q_new (0 at
    the new points)."""
    out = np.zeros(q_new.size, dtype=values.dtype)
    out[np.searchsorted(q_new, q_old)] = values
    return out


def _replace(s: _Samples, t: _Samples) -> _Samples:
    """s with the values at t's points (a subset of s.q) replaced by t's."""
    idx = np.searchsorted(s.q, t.q)
    K, Kq, rel = s.K.copy(), s.Kq.copy(), s.rel.copy()
    K[idx], Kq[idx], rel[idx] = t.K, t.Kq, t.rel
    return _Samples(s.q, K, Kq, rel)


def _merge(s: _Samples, t: _Samples) -> _Samples:
    q = np.concatenate([s.q, t.q])
    order = np.argsort(q, kind="stable")
    q = q[order]
    keep = np.concatenate([[True], np.diff(q) > 0])
    idx = order[keep]

    def cat(a, b):
        return np.concatenate([a, b])[idx]

    return _Samples(q[keep], cat(s.K, t.K), cat(s.Kq, t.Kq), cat(s.rel, t.rel))


@dataclass
class _Scan:
    """Raw result of a complete slice scan at one α (internal)."""

    alpha: Fraction
    samples: _Samples
    signs: np.ndarray
    bps: np.ndarray
    q_max: float
    brackets: list
    near_misses: list  # (q, g, scale)


def _interval_bounds(s: _Samples, bps, grid_factor):
    """Hermite error bound for g on each interval [q_j, q_{j+1}] (see module docstring)."""
    q = s.q
    rho = _rho(q, bps)
    rho = np.where(np.isfinite(rho), rho, np.maximum(q, 1.0))
    M = np.abs(s.K) + rho * np.abs(s.Kq)
    h = np.diff(q)
    Mi = np.maximum(M[:-1], M[1:])
    rho_i = np.minimum(rho[:-1], rho[1:])
    qa = q[:-1]
    denom = np.maximum(qa, h)
    Mg = Mi / denom
    Mg = np.where(qa == 0, np.maximum(Mg, np.abs(s.Kq[0])), Mg)
    ratio = np.minimum(h / (grid_factor * np.maximum(rho_i, 1e-300)), 4.0)
    return _HERMITE_EPS * ratio ** 4 * Mg, Mg


def _scan(params, alpha: Fraction, *, grid_factor=GRID_FACTOR, rtol=SCAN_RTOL, max_rounds=60):
    af = float(alpha)
    bps = np.array(_branch_points_cached(params, alpha), dtype=complex)
    q_hi = _q_max(bps)
    grid = _scan_grid(bps, q_hi, grid_factor)
    s = _evaluate(params, af, grid, rtol)
    # ---- tail beyond q_max: K must be within a factor 1/2 of the free-beam value (Im K < 0)
    for _ in range(6):
        tail = q_hi * np.geomspace(1.25, 30, 10)
        st = _evaluate(params, af, tail, rtol)
        dev = np.abs(st.K / _k_beam(tail) - 1)
        bad = (dev >= 0.5) | (st.K.imag >= 0)
        if not bad.any():
            break
        q_new = float(tail[np.nonzero(bad)[0][-1]]) * 2
        extra = _scan_grid(bps, q_new, grid_factor, h_cap=q_new / 40)
        extra = extra[extra > q_hi]
        s = _merge(s, _evaluate(params, af, extra, rtol))
        q_hi = float(s.q[-1])
    else:  # pragma: no cover - never seen for admissible parameters
        raise RuntimeError(f"K(0, q) does not approach the free-beam limit up to q = {q_hi:g} at α = {af}")
    sg = _certified_signs(params, alpha, s)
    # ---- refinement of intervals whose Hermite interpolant comes close to zero
    for _ in range(max_rounds):
        same = (sg[:-1] == sg[1:]) & (sg[:-1] != 0)
        idx = np.nonzero(same)[0]
        if idx.size == 0:
            break
        bound, _Mg = _interval_bounds(s, bps, grid_factor)
        H, _t = _hermite_min(s.q[idx], s.q[idx + 1], s.g[idx], s.g[idx + 1], s.gp[idx], s.gp[idx + 1])
        m = (H * sg[idx][:, None]).min(axis=1)
        width_ok = (s.q[idx + 1] - s.q[idx]) > 1e-13 * np.maximum(s.q[idx + 1], 1e-300)
        sus = (m < bound[idx]) & width_ok
        if not sus.any():
            break
        j = idx[sus]
        mids = 0.5 * (s.q[j] + s.q[j + 1])
        t = _evaluate(params, af, mids, rtol)
        s = _merge(s, t)
        sg = _certified_signs(params, alpha, s)
    # ---- near misses: interior extrema of g that come close to zero (for closed branches)
    near = []
    same = (sg[:-1] == sg[1:]) & (sg[:-1] != 0)
    idx = np.nonzero(same & (s.gp[:-1] * s.gp[1:] < 0) & (s.gp[:-1] * sg[:-1] < 0))[0]
    if idx.size:
        _bound, Mg = _interval_bounds(s, bps, grid_factor)
        H, t = _hermite_min(s.q[idx], s.q[idx + 1], s.g[idx], s.g[idx + 1], s.gp[idx], s.gp[idx + 1])
        k = np.argmin(H * sg[idx][:, None], axis=1)
        for n, j in enumerate(idx):
            gmin = float(H[n, k[n]])
            if abs(gmin) < 0.3 * Mg[j]:
                qm = float(s.q[j] + t[k[n]] * (s.q[j + 1] - s.q[j]))
                near.append((qm, gmin, float(Mg[j])))
    # ---- brackets of sign changes (and exact zeros)
    brackets = []
    for j in range(len(s.q) - 1):
        a, b = sg[j], sg[j + 1]
        if s.q[j + 1] <= 0:
            continue
        if a * b < 0:
            brackets.append((j, j + 1))
        elif b == 0 and j + 1 < len(s.q) - 1:
            brackets.append((j + 1, j + 1))
    return _Scan(alpha, s, sg, bps, q_hi, brackets, near)


def _hermite_root(lo, hi, ga, gb, ma, mb, steps=30):
    """A zero of the cubic Hermite interpolant of g on [lo, hi] (values ga, gb of opposite sign,
    slopes ma, mb): a start for Newton that is good to the interpolant's accuracy."""
    h = hi - lo
    ma = ma if math.isfinite(ma) else (gb - ga) / h
    mb = mb if math.isfinite(mb) else (gb - ga) / h

    def H(t):
        t2, t3 = t * t, t * t * t
        return (ga * (2 * t3 - 3 * t2 + 1) + h * ma * (t3 - 2 * t2 + t) + gb * (-2 * t3 + 3 * t2)
                + h * mb * (t3 - t2))

    t0, t1, f0 = 0.0, 1.0, ga
    for _ in range(steps):
        tm = 0.5 * (t0 + t1)
        fm = H(tm)
        if (fm > 0) == (f0 > 0):
            t0, f0 = tm, fm
        else:
            t1 = tm
    return lo + 0.5 * (t0 + t1) * h


def _refine_roots(params, af, scan: _Scan, iters=60):
    """Safeguarded Newton on g = Im K/q in every bracket of the scan; returns root q values.

    Single-point values of K (:func:`flexibility_point`): accurate to ROOT_RTOL while the
    iteration moves, to ROOT_RTOL_FINAL once it reaches that noise level (a few last steps).
    An exact zero is kept (it is a bracket end then); an iteration that runs out of steps
    returns the middle of its (always valid) bracket."""
    s, sg = scan.samples, scan.signs
    out = []
    for a, b in scan.brackets:
        lo, hi = float(s.q[a]), float(s.q[b])
        if lo == hi:
            out.append(lo)
            continue
        slo = sg[a]
        x = _hermite_root(lo, hi, float(s.g[a]), float(s.g[b]), float(s.gp[a]), float(s.gp[b]))
        rtol, seeds = ROOT_RTOL, None
        for _ in range(iters):
            v = flexibility_point(params, af, x, rtol=rtol, seeds=seeds)
            seeds = v.poles
            g = v.K.imag / x
            gp = (x * v.Kq.imag - v.K.imag) / (x * x)
            if abs(v.K.imag) <= 4 * v.rel_error * abs(v.K):  # at the noise level of K
                if rtol == ROOT_RTOL_FINAL:
                    break
                rtol = ROOT_RTOL_FINAL
                continue
            if g == 0:
                break
            if (g > 0) == (slo > 0):
                lo = x
            else:
                hi = x
            xn = x - g / gp if gp != 0 else math.nan
            if not (lo < xn < hi):
                xn = 0.5 * (lo + hi)
            done = abs(xn - x) <= 2e-16 * x or hi - lo <= 4e-16 * x
            x = xn
            if done:
                break
        else:
            x = 0.5 * (lo + hi)
        out.append(x)
    return np.array(out, dtype=float)


# ============================================================================ public: points
def _mpf_from_arb(x):
    m, e = x.mid().man_exp()
    return mpmath.ldexp(mpmath.mpf(int(m)), int(e))


def _mpc_from_acb(z):
    return mpmath.mpc(_mpf_from_arb(z.real), _mpf_from_arb(z.imag))


@dataclass(frozen=True)
class InstabilityPoint:
    """One real q > 0 with Im K(0, q) = 0 at a given α (a point of an instability line).

    Attributes
    ----------
    alpha : Fraction
        The velocity ratio α (exact, as given).
    q : float or mpmath.mpf
        The real mass-induced frequency at this point.
    K : complex or mpmath.mpc
        K(0, q) (real up to rounding).
    eta_M : float or mpmath.mpf
        ηM = π/(2 q² K(0, q)) (Sec. 3.2); ``eta_M <= 0`` points are kept and flagged
        (``physical`` is False).
    sign : int
        sign of d Im K/dq at the point; a root of f crosses into the lower half plane (unstable)
        when ηM grows past ``eta_M`` if sign = −1 (see :func:`stability`).
    dq_dalpha, deta_M_dalpha : float
        Slopes along the branch through the point (implicit differentiation of Im K = 0).
    """

    alpha: Fraction
    q: object
    K: object
    eta_M: object
    sign: int
    dq_dalpha: float
    deta_M_dalpha: float

    @property
    def physical(self) -> bool:
        return self.eta_M > 0


def _point_from_values(alpha, q, K, Kq, Ka) -> InstabilityPoint:
    """Point with slopes from float values (q float, K, Kq, Ka complex)."""
    eta = math.pi / (2 * q * q * K.real) if K.real != 0 else math.inf
    sgn = int(np.sign(Kq.imag))
    with np.errstate(all="ignore"):
        dq = -Ka.imag / Kq.imag if Kq.imag != 0 else math.inf
        dK = Kq.real * dq + Ka.real
        de = -eta * (2 * dq / q + dK / K.real)
    return InstabilityPoint(alpha, float(q), complex(K), float(eta), sgn, float(dq), float(de))


def _polish_precision(params, alpha: Fraction, q0: float, digits: int) -> InstabilityPoint:
    """Newton on Im K(0, q) = 0 in ball arithmetic at ``digits`` + 10 digits."""
    from trackstab_exact.flexibility import working_precision

    wd = digits + 10
    q = Fraction(q0)
    tol = Fraction(1, 10 ** (digits + 4))
    with working_precision(_bits(wd)):
        for _ in range(40):
            K, Kq = flexibility(params, alpha, q, digits=wd, derivative=True)
            step = K.imag / Kq.imag
            qn = _arb_to_fraction(flint.arb(_fmpq(q)) - step)
            done = abs(qn - q) <= tol * abs(q)
            q = qn
            if done:
                break
        K, Kq, Ka = flexibility(params, alpha, q, digits=wd, derivative="both")
        qa = flint.arb(_fmpq(q))
        eta = flint.arb.pi() / (2 * qa * qa * K.real)
        with mpmath.workdps(wd):
            qm = mpmath.mpf(q.numerator) / q.denominator
            em = _mpf_from_arb(eta)
            Km = _mpc_from_acb(K)
    pf = _point_from_values(alpha, float(q), complex(K.mid()), complex(Kq.mid()), complex(Ka.mid()))
    sgn = 1 if Kq.imag > 0 else (-1 if Kq.imag < 0 else 0)
    return InstabilityPoint(alpha, qm, Km, em, sgn, pf.dq_dalpha, pf.deta_M_dalpha)


@dataclass(frozen=True)
class InstabilityPoints(TableMixin):
    """All real q > 0 with Im K(0, q) = 0 at one α (result of :func:`instability_points`).

    Iterate over it (or index it) for the :class:`InstabilityPoint` s, sorted by q.
    ``q_max`` is the bound above which the scan proved K close to the free beam (no crossing),
    ``n_samples`` the number of q at which K was evaluated, ``near_misses`` the interior extrema
    of Im K/q that came close to zero without a crossing (q, value, scale).
    """

    params: TrackParams
    alpha: Fraction
    points: tuple
    q_max: float
    n_samples: int
    near_misses: tuple = ()
    digits: int | None = None

    table_title = "instability points (Im K(0, q) = 0)"

    def __len__(self):
        return len(self.points)

    def __iter__(self):
        return iter(self.points)

    def __getitem__(self, i):
        return self.points[i]

    def unstable_count(self, eta_M) -> int:
        """N = 2 Σ_{0<ηM_k<ηM} −sign(d Im K/dq): unstable mass-induced frequencies at this ηM."""
        e = float(real_arg(eta_M, "eta_M", positive=True))
        return int(sum(-2 * p.sign for p in self.points if 0 < float(p.eta_M) < e))

    def to_records(self):
        rows = []
        for p in self.points:
            rows.append({"alpha": float(self.alpha), "q": p.q, "eta_M": p.eta_M, "K": p.K.real,
                         "sign_dImK_dq": p.sign, "physical": p.physical,
                         "dq_dalpha": p.dq_dalpha, "deta_M_dalpha": p.deta_M_dalpha})
        return rows


def _points_from_scan(params, alpha: Fraction, scan: _Scan, digits=None):
    af = float(alpha)
    roots = _refine_roots(params, af, scan)
    pts = []
    if roots.size:
        K, Kq, Ka = flexibility(params, af, roots, derivative="both", rtol=SCAN_RTOL)
        K, Kq, Ka = (np.atleast_1d(np.asarray(x, dtype=complex)) for x in (K, Kq, Ka))
        for i, q in enumerate(roots):
            if digits is None:
                pts.append(_point_from_values(alpha, float(q), K[i], Kq[i], Ka[i]))
            else:
                pts.append(_polish_precision(params, alpha, float(q), digits))
    return pts


def instability_points(params, alpha, *, digits=None, grid_factor=GRID_FACTOR) -> InstabilityPoints:
    """Every real q > 0 with Im K(0, q) = 0 at velocity ratio α (Sec. 3.2).

    Parameters
    ----------
    params : TrackParams
        A damped parameter set (ηp, ηb, ηf > 0).
    alpha : number
        Velocity ratio α > 0 (Eq. 11); exact inputs are used exactly.
    digits : int or None
        None: float results (q to ~1e-12 relative, less next to branch points at very low
        damping); an int: each point polished by Newton in ball arithmetic to ``digits`` digits
        (mpmath numbers).
    grid_factor : float
        Step of the scan relative to the distance to the nearest branch point (default 0.15).

    Returns
    -------
    InstabilityPoints
        Points sorted by q, each with K, ηM = π/(2q²K) (ηM ≤ 0 kept, ``physical`` False),
        sign(d Im K/dq) and slopes along the branch.  The completeness argument is in the module
        docstring: the scan starts at q = 0, is refined near every branch point, checks Hermite
        interpolants for near-double roots and proves the free-beam tail above ``q_max``.
    """
    params = _check_params(params)
    a = _check_alpha(alpha)
    if digits is not None:
        digits = int(digits)
        if digits < 1:
            raise ValueError(f"digits must be a positive integer, got {digits}")
    gf = float(grid_factor)
    if not 0 < gf <= 0.5:
        raise ValueError(f"grid_factor must be in (0, 0.5], got {grid_factor!r}")
    scan = _scan(params, a, grid_factor=gf)
    pts = _points_from_scan(params, a, scan, digits)
    return InstabilityPoints(params, a, tuple(pts), float(scan.q_max), int(len(scan.samples.q)),
                             tuple(scan.near_misses), digits)


# ============================================================================ public: stability
class OnStabilityBoundary(ValueError):
    """The characteristic function vanishes on the real q-axis (ηM exactly on an instability line)."""


def _stability_argument(params, alpha: Fraction, eta_M: float, *, grid_factor=GRID_FACTOR,
                        rtol=SCAN_RTOL, max_rounds=80) -> int:
    """N from the argument principle on the lower half q-plane (see the module docstring)."""
    af = float(alpha)
    scan = _scan(params, alpha, grid_factor=grid_factor, rtol=rtol)
    s = scan.samples
    q_end = scan.q_max
    tail = q_end * np.geomspace(1.25, 30, 10)
    s = _merge(s, _evaluate(params, af, tail, rtol))
    bps = scan.bps
    two = 2.0 * eta_M

    tightened = np.zeros(s.q.size, int)  # how many times each value was re-evaluated tighter
    for _ in range(max_rounds):
        q = s.q
        f = np.pi - two * q * q * s.K
        fp = -two * (2 * q * s.K + q * q * s.Kq)
        af_ = np.abs(f)
        # f must be known much better than its size (the refinement compares neighbours to
        # 50 %): values within 1000 error bounds of 0 are re-evaluated to 1e-13, and a point
        # still within 8 bounds of 0 is on the boundary as far as K can tell
        errf = two * q * q * np.abs(s.K) * s.rel
        weak = af_ <= 8 * errf
        redo = np.nonzero((af_ <= 1000 * errf) & (tightened < len(ARGUMENT_RTOL)))[0]
        if redo.size:
            level = int(tightened[redo].max())
            s = _replace(s, _evaluate(params, af, q[redo], ARGUMENT_RTOL[level]))
            tightened[redo] = level + 1
            continue
        if np.any(weak | (af_ <= 1e-12 * np.pi)):
            i = int(np.argmin(af_))
            raise OnStabilityBoundary(
                f"π − 2ηM q² K(0, q) vanishes at q ≈ {q[i]:.15g} (α = {af}, ηM = {eta_M}) to within "
                "the accuracy of K: the point is on (or within rounding of) an instability line")
        rho = _rho(q, bps)
        rho = np.where(np.isfinite(rho), rho, np.maximum(q, 1.0))
        Mf = np.abs(f - np.pi) + rho * np.abs(fp)
        h = np.diff(q)
        rho_i = np.maximum(np.minimum(rho[:-1], rho[1:]), 1e-300)
        ratio = np.minimum(h / (grid_factor * rho_i), 4.0)
        bound = _HERMITE_EPS * ratio ** 4 * np.maximum(Mf[:-1], Mf[1:])
        fmin = np.minimum(af_[:-1], af_[1:])
        rel = np.abs(f[1:] - f[:-1]) / fmin
        # next to a root just off the axis f is a straight line in q over many samples: there
        # the chord is exact up to the curvature, and it decides the winding however fast |f|
        # changes, as long as it passes 0 at a distance well above the curvature and the noise
        df = f[1:] - f[:-1]
        with np.errstate(all="ignore"):
            t = np.clip(-(f[:-1] * np.conj(df)).real / np.abs(df) ** 2, 0, 1)
        dchord = np.abs(f[:-1] + t * df)
        curv = np.maximum(np.abs(df - fp[:-1] * h), np.abs(df - fp[1:] * h))
        linear = (curv <= 0.1 * dchord) & (dchord >= 8 * np.maximum(errf[:-1], errf[1:]))
        open_ = ((rel > 0.5) | (bound > 0.25 * fmin)) & ~linear
        sus = open_ & (h > 1e-14 * q[1:])
        if not sus.any():
            if open_.any():  # unresolved at the float resolution of q
                i = int(np.nonzero(open_)[0][0])
                raise OnStabilityBoundary(
                    f"the argument of π − 2ηM q² K(0, q) is not resolved near q ≈ {q[i]:.15g} at the "
                    f"resolution of q (α = {af}, ηM = {eta_M}): the point is within rounding of an "
                    "instability line")
            break
        j = np.nonzero(sus)[0]
        s = _merge(s, _evaluate(params, af, 0.5 * (q[j] + q[j + 1]), rtol))
        tightened = _carry(q, tightened, s.q)
    else:
        raise OnStabilityBoundary(f"the argument of π − 2ηM q² K(0, q) is not resolved in {max_rounds} "
                                  f"refinement rounds (α = {af}, ηM = {eta_M})")
    q = s.q
    f = np.pi - two * q * q * s.K
    dtheta = np.angle(f[1:] / f[:-1])
    theta = float(np.sum(dtheta))  # arg f(q_end) − arg f(0), arg f(0) = 0
    m = round((theta - np.pi / 4) / (2 * np.pi))
    if abs(theta - np.pi / 4 - 2 * np.pi * m) > np.pi / 3:  # pragma: no cover - tail check failed
        raise RuntimeError(f"arg f does not approach π/4 at q = {q[-1]:g} (α = {af}, ηM = {eta_M})")
    return int(-2 * m)


def stability(params, alpha, eta_M, *, method="argument", grid_factor=GRID_FACTOR) -> StabilityVerdict:
    """Number of mass-induced frequencies q_M with Im q_M < 0 (0: stable), Secs. 3.1–3.2.

    Returns a :class:`~trackstab_exact.results.StabilityVerdict`: an ``int`` (N; ``== 0``,
    ``int(...)`` work as for a bare count) that prints N, the verdict and, after
    ``.locate_roots()``, the unstable roots; ``.crossings`` lists the branch crossings below ηM
    (method "branches").

    Parameters
    ----------
    params : TrackParams (damped)
    alpha : number
        Velocity ratio α > 0.
    eta_M : number
        Mass ratio ηM = Mχ/m > 0 (Eq. 14).
    method : {"argument", "branches"}
        "argument": the argument principle for f(q) = π − 2ηM q² K(0, q) on the lower half
        q-plane (K is analytic there for positive damping): along the real axis, sampled on the
        branch-point-adapted grid of :func:`instability_points` and refined until the relative
        change of f between neighbours is below 1/2 and its Hermite error bound is below |f|/4;
        f(0) = π, arg f → π/4 as q → ∞ (free beam), and f(−q) = conj f(q), so
        N = −(arg f(∞) − arg f(0) − π/4)/π·… = −2 m with arg f(∞) = π/4 + 2πm.
        "branches": N = 2 Σ_{0<ηM_k<ηM} −sign(d Im K/dq) over the instability points at α.

    Raises
    ------
    OnStabilityBoundary
        When f vanishes on the real axis (ηM exactly on an instability line).
    """
    params = _check_params(params)
    a = _check_alpha(alpha)
    e_ex = real_arg(eta_M, "eta_M", positive=True)
    e = float(e_ex)
    info = dict(params=params, alpha=a, eta_M=e_ex, method=method)
    if method == "argument":
        return StabilityVerdict(_stability_argument(params, a, e, grid_factor=float(grid_factor)), **info)
    if method == "branches":
        pts = instability_points(params, a, grid_factor=grid_factor)
        return StabilityVerdict(pts.unstable_count(e), crossings=[p for p in pts if 0 < float(p.eta_M) < e],
                                **info)
    raise ValueError(f"method must be 'argument' or 'branches', got {method!r}")


# ============================================================================ continuation
_VIRTUAL_W = 1e-6  # the origin as a virtual reference: v = asinh(q / 1e-6) ≈ log-scale in q
_S_ALPHA = 0.01    # α-scale of the continuation metric


class _BPTrack:
    """Singular branch points near the positive real q-axis, followed in α with stable ids
    (Newton on the d3 table from a first-order prediction; re-isolated exactly when a point
    jumps or the α step is large)."""

    def __init__(self, params):
        self.params = params
        self.T = _d3_table(params)
        self.alpha = None
        self.q = np.zeros(0, complex)
        self.p = np.zeros(0, complex)
        self.dq = np.zeros(0, complex)
        self.ids = np.zeros(0, int)
        self._next = 0

    def _exact(self, af):
        qs, ps, sing = _branch_points_full(self.params, Fraction(af))
        q, p = np.array(qs, dtype=complex), np.array(ps, dtype=complex)
        keep = (np.isfinite(p) & (q.real > 0) & (np.abs(q.imag) < 0.5 * np.abs(q))
                & np.array(sing, bool) & (np.abs(q.imag) > 1e-13 * np.abs(q)))
        if keep.any():
            p, q, _ok, dq = _bp_newton_table(self.T, af, p[keep], q[keep])
            return p, q, dq
        return p[:0], q[:0], q[:0]

    def _set(self, af, p, q, dq, ids, im0=None):
        if im0 is None:
            im0 = np.abs(q.imag)
        # a collision followed by Newton may slide onto a non-singular partner (two poles on the
        # same side): re-validate when |Im q_b| has changed by more than a factor 1.5
        chk = (np.abs(q.imag) < im0 / 1.5) | (np.abs(q.imag) > 1.5 * im0)
        if chk.any():
            keep = np.ones(q.size, bool)
            k = np.nonzero(chk)[0]
            keep[k] = (_singular_flags(self.params, af, q[k], p[k])
                       & (np.abs(q[k].imag) > 1e-13 * np.abs(q[k])))
            im0[k] = np.abs(q[k].imag)
            p, q, dq, ids, im0 = p[keep], q[keep], dq[keep], ids[keep], im0[keep]
        self.alpha, self.p, self.q, self.dq, self.ids, self.im0 = af, p, q, dq, ids, im0

    def at(self, af):
        if self.alpha is None:
            p, q, dq = self._exact(af)
            ids = np.arange(self._next, self._next + q.size)
            self._next += q.size
            self._set(af, p, q, dq, ids)
            return
        if af == self.alpha:
            return
        good = np.zeros(self.q.size, bool)
        if self.q.size and abs(af - self.alpha) <= 0.02:
            qpred = self.q + self.dq * (af - self.alpha)
            p, q, ok, dq = _bp_newton_table(self.T, af, self.p, qpred)
            tol = 2 * np.abs(qpred - self.q) + 0.05 * np.abs(self.q.imag) + 1e-15
            good = (ok & (np.abs(q - qpred) <= tol) & np.isfinite(q)
                    & (np.abs(q.imag - qpred.imag) <= 0.5 * np.abs(qpred.imag)))
            if good.all():
                self._set(af, p, q, dq, self.ids, self.im0.copy())
                return
        # re-isolate and match the old ids by prediction
        p2, q2, dq2 = self._exact(af)
        qpred = self.q + self.dq * (af - self.alpha) if self.q.size else self.q
        ids2 = np.full(q2.size, -1)
        used = set()
        for k in np.argsort(np.abs(qpred.imag)) if qpred.size else []:
            if q2.size == 0:
                break
            d = np.abs(q2 - qpred[k])
            j = int(np.argmin(d))
            if j not in used and d[j] <= 2 * abs(qpred[k] - self.q[k]) + 0.5 * abs(self.q[k].imag) + 1e-12:
                ids2[j] = self.ids[k]
                used.add(j)
        for j in range(q2.size):
            if ids2[j] < 0:
                ids2[j] = self._next
                self._next += 1
        self._set(af, p2, q2, dq2, ids2)

    def get(self, af, bid):
        """(q_b, dq_b/dα) of branch point ``bid`` at α, or None if it is not followed any more."""
        self.at(af)
        k = np.nonzero(self.ids == bid)[0]
        if k.size == 0:
            return None
        return complex(self.q[k[0]]), complex(self.dq[k[0]])

    def nearest(self, af, q_real):
        """(id, q_b, dq_b/dα) of the branch point nearest to the real point q (id −1: the virtual
        reference at the origin, q_b = i·1e-6, when it is nearer)."""
        self.at(af)
        best = (-1, 1j * _VIRTUAL_W, 0j)
        dbest = abs(q_real - 1j * _VIRTUAL_W)
        for k in range(self.q.size):
            d = abs(q_real - self.q[k])
            if d < dbest:
                dbest = d
                best = (int(self.ids[k]), complex(self.q[k]), complex(self.dq[k]))
        return best


@dataclass
class _Sample:
    alpha: float
    q: float
    eta_M: float
    sign: int
    K: complex
    bracket: tuple = None  # a window-edge point: the traced samples (inside, outside) around it
    q_tol: float = math.nan  # an interpolated slice crossing: how far from q the root may lie


def _ref_at(ref, af):
    """(q_b, dq_b/dα) of a reference ``ref`` = (id, q_b0, q_b0', α0, q_b0'') at α: the
    quadratic model q_b0 + q_b0'Δ + q_b0''Δ²/2 (Δ = α − α0).  At branch offsets ~1e-8 (damping
    1e-10) a linear model would bend the branch artificially in (α, v)."""
    _bid, qb0, dqb0, a0, d2 = ref
    d = af - a0
    return qb0 + d * (dqb0 + 0.5 * d * d2), dqb0 + d * d2


#: a Newton step below this (relative to the coordinate's scale) ends the corrector without one
#: more evaluation: the point is then within 1e-8 ρ of the curve in q (ρ: distance to the
#: reference branch point), far inside the 1e-5 ρ that slice matching allows
_STEP_OK = 1e-8


def _converged(G, tol, d, d_prev, d_ok) -> bool:
    """Newton on G = Im K/|K| has converged: |G| is below its noise level ``tol`` and the next
    step ``d`` is either below ``d_ok`` or no longer shrinking (it stagnates at the rounding
    level of K: as close as the arithmetic gets).  A small |G| alone is not enough: next to
    q = 0 at a CV, G changes by 1e-11 over a step of 1e-4 in v."""
    return abs(G) < tol and (abs(d) <= d_ok or abs(d) > 0.5 * d_prev)


class _Tracer:
    """Pseudo-arclength continuation of g(α, q) = Im K(0, q; α)/q = 0 in (A = α/S_α, v)."""

    H_MAX = 2.0
    H_MIN = 1e-12
    MAX_STEPS = 3000

    def __init__(self, params, alpha_lo, alpha_hi, eta_cap, rtol=None):
        self.params = params
        self.lo, self.hi = float(alpha_lo), float(alpha_hi)
        self.eta_cap = float(eta_cap)
        self.rtol = TRACE_RTOL if rtol is None else rtol
        self.min_tier = 1
        self.track = _BPTrack(params)
        self.n_eval = 0
        self.tiers = [0, 0, 0, 0]
        self.rejects = {}
        self.last_err = 0.0
        self._seeds = None
        self.level = 0
        self.escalations = [0] * len(_ESCALATION)
        self.q_cap = math.inf

    def _reject(self, why):
        self.rejects[why] = self.rejects.get(why, 0) + 1

    # ---------------------------------------------------------------- evaluation
    def K3(self, af, q, rtol=None):
        """K, ∂K/∂q, ∂K/∂α at (α, q) from :func:`flexibility_point` (seeded with the poles of the
        previous evaluation); the relative error bound is kept in ``last_err``."""
        self.n_eval += 1
        v = flexibility_point(self.params, af, q, rtol=min(rtol or 1.0, self.rtol), seeds=self._seeds,
                              min_tier=self.min_tier)
        self._seeds = v.poles
        self.tiers[v.tier] += 1
        self.last_err = v.rel_error
        return v.K, v.Kq, v.Ka

    def ev(self, A, v, ref, rtol=None):
        """Values at (A, v).  Inside a step the reference branch point moves on the quadratic
        model of :func:`_ref_at`, so the map (A, v) → q is smooth and exactly known.  ``tol`` is
        the noise level of G = Im K/|K| (from the error bound of K at ``rtol``)."""
        af = A * _S_ALPHA
        qb, dqb = _ref_at(ref, af)
        w = abs(qb.imag)
        if not w > 0:
            return None
        q = qb.real + w * math.sinh(v)
        if not (0 < q <= self.q_cap and math.isfinite(q)):
            return None  # (a diverging Newton step: beyond the tail every scan proved crossing-free)
        try:
            K, Kq, Ka = self.K3(af, q, rtol)
        except (PoleOnRealAxisError, ValueError):
            return None  # K undecidable here within the precision cap: not a point of the trace
        g = K.imag / q
        gq = (q * Kq.imag - K.imag) / (q * q)
        ga = Ka.imag / q
        scale = abs(K) / q
        if not (scale > 0 and math.isfinite(scale)):
            return None
        dq_dv = w * math.cosh(v)
        dw = math.copysign(1.0, qb.imag) * dqb.imag
        dq_dA = _S_ALPHA * (dqb.real + dw * math.sinh(v))
        G = g / scale
        GA = (ga * _S_ALPHA + gq * dq_dA) / scale
        Gv = gq * dq_dv / scale
        # noise level of G: the error bound of K, plus what the float coordinate being solved
        # for can resolve (next to the cores of crossings at damping 1e-10, K changes by ~1e-6
        # per ulp of α): "tol_v" when v is solved for at fixed α, "tol_A" when α is
        noise = max(1e-10, 4 * self.last_err)
        fv = abs(Gv) * max(math.ulp(v), math.ulp(q) / dq_dv)
        fa = abs(GA) * max(math.ulp(A), math.ulp(af) / _S_ALPHA)
        return dict(A=A, v=v, af=af, q=q, K=K, Kq=Kq, Ka=Ka, G=G, GA=GA, Gv=Gv, ref=ref,
                    tol_v=noise + 2 * fv, tol_A=noise + 2 * fa, tol=noise + fv + fa)

    @staticmethod
    def coords(q, ref, af=None):
        qb = ref[1] if af is None else _ref_at(ref, af)[0]
        return math.asinh((q - qb.real) / abs(qb.imag))

    def make_ref(self, af, q):
        bid, qb, dqb = self.track.nearest(af, q)
        return (bid, qb, dqb, af, self.second_derivative(bid, af, dqb))

    def second_derivative(self, bid, af, dqb):
        """q_b'' at α by a central difference of the tracked q_b' (0 for the virtual origin)."""
        if bid < 0:
            return 0j
        h = 1e-6 * max(af, 1e-3)
        saved = (self.track.alpha, self.track.p, self.track.q, self.track.dq, self.track.ids,
                 self.track.im0)
        r1 = self.track.get(af + h, bid)
        r0 = self.track.get(af - h, bid)
        (self.track.alpha, self.track.p, self.track.q, self.track.dq, self.track.ids,
         self.track.im0) = saved
        if r0 is None or r1 is None:
            return 0j
        return (r1[1] - r0[1]) / (2 * h)

    @staticmethod
    def sample(e) -> _Sample:
        K = e["K"]
        eta = math.pi / (2 * e["q"] ** 2 * K.real) if K.real != 0 else math.inf
        return _Sample(e["af"], e["q"], eta, int(np.sign(e["Kq"].imag)), K)

    # ---------------------------------------------------------------- pieces
    def correct_fixed_alpha(self, A, v0, ref, iters=14, rtol=None):
        """Newton in v at fixed A (used at seeds, slice crossings and window edges); converged
        as :func:`_converged` says, or when the step is below 1e-11 and |G| at the new point is
        within 10× the noise level."""
        v = v0
        d_prev = math.inf
        for _ in range(iters):
            e = self.ev(A, v, ref, rtol)
            if e is None or e["Gv"] == 0:
                return None
            dv = -e["G"] / e["Gv"]
            if not math.isfinite(dv):
                return None
            if _converged(e["G"], e["tol_v"], dv, d_prev, _STEP_OK * max(1.0, abs(v))):
                return e
            d_prev = abs(dv)
            v += dv
            if abs(dv) < 1e-11 * max(1.0, abs(v)):
                e = self.ev(A, v, ref, rtol)
                return e if (e is not None and abs(e["G"]) < 10 * e["tol_v"]) else None
        return None

    def corrector(self, xp, t, ref, lam=1.0, max_it=8):
        """Local-parametrization corrector: Newton in v at the predicted A when the tangent is
        not steep in (A, v) (one α per step: K's per-α tables are reused), else Newton in A at
        the predicted v (folds in α are passed this way).  Converged as :func:`_converged` says
        (noise level: the error bound of K plus the resolution of the float coordinate solved
        for), or when the step is below 1e-10 and |G| at the new point is within 10× that level."""
        A, v = xp
        fix_A = abs(lam * t[0]) >= 0.3
        d_prev = math.inf
        for it in range(1, max_it + 1):
            e = self.ev(A, v, ref)
            if e is None:
                return None, it
            der = e["Gv"] if fix_A else e["GA"]
            if der == 0 or not math.isfinite(der):
                return None, it
            d = -e["G"] / der
            if not math.isfinite(d) or abs(d) * (1.0 if fix_A else lam) > 2.0:
                return None, it
            small = abs(d) < 1e-10 * (max(1.0, abs(v)) if fix_A else 1.0 / lam)
            tol = e["tol_v"] if fix_A else e["tol_A"]
            d_ok = _STEP_OK * (max(1.0, abs(v)) if fix_A else 1.0 / lam)
            if _converged(e["G"], tol, d, d_prev, d_ok):
                return e, it
            d_prev = abs(d)
            if fix_A:
                v += d
            else:
                A += d
            if small:
                e = self.ev(A, v, ref)
                if e is None or not abs(e["G"]) < 10 * (e["tol_v"] if fix_A else e["tol_A"]):
                    return None, it
                return e, it
        return None, max_it

    @staticmethod
    def tangent(e, lam, t_old=None):
        """Unit tangent in the scaled coordinates (λA, v), as an unscaled direction (dA, dv)
        normalised so that hypot(λ dA, dv) = 1, oriented along ``t_old``."""
        tA, tv = -e["Gv"] / lam, e["GA"] / lam ** 2 * lam  # ∝ (−G_v, G_{A'}) with A' = λA
        # (λ dA, dv) ∝ (−G_v, G_A/λ)  ⇒  dA ∝ −G_v/λ, dv ∝ G_A/λ
        tA, tv = -e["Gv"] / lam, e["GA"] / lam
        n = math.hypot(lam * tA, tv)
        if n == 0 or not math.isfinite(n):
            return None
        tA, tv = tA / n, tv / n
        if t_old is not None and lam * lam * tA * t_old[0] + tv * t_old[1] < 0:
            tA, tv = -tA, -tv
        return (tA, tv)

    def transform_tangent(self, e, t, new_ref, lam=1.0):
        """v and the tangent direction of point ``e`` in the coordinates of ``new_ref``."""
        qb, dqb = _ref_at(e["ref"], e["af"])
        w = abs(qb.imag)
        v = e["v"]
        dw = math.copysign(1.0, qb.imag) * dqb.imag
        dq = t[0] * _S_ALPHA * (dqb.real + dw * math.sinh(v)) + t[1] * w * math.cosh(v)
        dA = t[0]
        qn, dqn = _ref_at(new_ref, e["af"])
        wn = abs(qn.imag)
        vn = math.asinh((e["q"] - qn.real) / wn)
        dwn = math.copysign(1.0, qn.imag) * dqn.imag
        dqdA = _S_ALPHA * (dqn.real + dwn * math.sinh(vn))
        dv = (dq - dqdA * dA) / (wn * math.cosh(vn))
        n = math.hypot(lam * dA, dv)
        return vn, (dA / n, dv / n)

    # ---------------------------------------------------------------- asymptotes
    def asymptote_q0(self, af):
        """α* with Im ∂K/∂q(0, 0; α*) = 0 near ``af`` (a branch meets q = 0, ηM → ∞)."""
        def h(a):
            return self.K3(a, 0.0)[1].imag
        try:
            return self._secant_q0(h, af)
        except (PoleOnRealAxisError, ValueError):
            return None  # K undecidable on the way: the asymptote is left unclassified

    @staticmethod
    def _secant_q0(h, af):
        a0, a1 = af, af * (1 + 1e-6)
        h0, h1 = h(a0), h(a1)
        for _ in range(40):
            if h1 == h0:
                break
            a2 = a1 - h1 * (a1 - a0) / (h1 - h0)
            if not (a2 > 0 and abs(a2 - af) < 0.05):
                return None
            a0, h0, a1 = a1, h1, a2
            h1 = h(a1)
            if abs(a1 - a0) < 1e-14 * abs(a1):
                break
        return a1 if abs(a1 - af) < 0.05 else None

    def asymptote_K0(self, af, q):
        """(α0, q0) with K(0, q0; α0) = 0 near (af, q) (a branch through a zero of K, ηM → ±∞)."""
        a = af
        for _ in range(40):
            if not (0 < q <= self.q_cap and a > 0):
                return None
            try:
                K, Kq, Ka = self.K3(a, q)
            except (PoleOnRealAxisError, ValueError):
                return None  # K undecidable on the way: the asymptote is left unclassified
            det = Ka.real * Kq.imag - Kq.real * Ka.imag
            if det == 0:
                return None
            da = (-K.real * Kq.imag + Kq.real * K.imag) / det
            dq = (-Ka.real * K.imag + Ka.imag * K.real) / det
            a, q = a + da, q + dq
            if abs(da) < 1e-14 * abs(a) and abs(dq) < 1e-14 * abs(q):
                break
        if abs(a - af) < 0.05 and q > 0:
            return a, q
        return None

    def classify_exit(self, e_old, e_new):
        s_old, s_new = self.sample(e_old), self.sample(e_new)
        dlq = math.log(s_new.q / s_old.q)
        dlk = math.log(abs(s_new.K.real) / abs(s_old.K.real)) if s_old.K.real and s_new.K.real else 0.0
        if abs(2 * dlq) >= abs(dlk):
            a = self.asymptote_q0(s_new.alpha)
            return ("q->0", a if a is not None else s_new.alpha)
        r = self.asymptote_K0(s_new.alpha, s_new.q)
        return ("K->0", r[0] if r is not None else s_new.alpha)

    def _phys_dir(self, e, t):
        """Direction (dα/ρ, dq/ρ) in the (α, q) plane of tangent t at point e (ρ: the local
        q-scale), for comparing directions across coordinate changes."""
        qb, dqb = _ref_at(e["ref"], e["af"])
        w = abs(qb.imag)
        dw = math.copysign(1.0, qb.imag) * dqb.imag
        da = t[0] * _S_ALPHA
        dq = da * (dqb.real + dw * math.sinh(e["v"])) + t[1] * w * math.cosh(e["v"])
        rho = max(abs(e["q"] - qb), 1e-300)
        return (da / rho, dq / rho)

    def metric_scale(self, e):
        """λ for the metric (λA, v): the α-scale on which other branch points move past the point,
        relative to the reference, λ = S_α max_j |q_bj' − q_ref'| / |q − q_bj| (≥ 1).  Where two
        singular curves cross, K has features ~1e-6 wide in α and λ ~ 1e4 keeps them round."""
        self.track.at(e["af"])
        bid = e["ref"][0]
        dqb = _ref_at(e["ref"], e["af"])[1]
        lam = 1.0
        for k in range(self.track.q.size):
            if int(self.track.ids[k]) == bid:
                continue
            d = abs(e["q"] - self.track.q[k])
            if d > 0:
                lam = max(lam, _S_ALPHA * abs(self.track.dq[k] - dqb) / d)
        return min(lam, 1e14)

    def _set_level(self, level) -> bool:
        """Accuracy level of K for the trace (index into :data:`_ESCALATION`); False if none."""
        if level >= len(_ESCALATION):
            return False
        self.level = level
        self.rtol, self.min_tier = _ESCALATION[level]
        self.escalations[level] += 1
        return True

    # ---------------------------------------------------------------- the trace
    def run(self, seed_alpha, seed_q, direction, slices, on_cross):
        """Trace from a seed point; ``direction`` ±1 orients the first tangent (+1: towards
        increasing α, or increasing v at a vertical tangent).  ``on_cross(j, sample, n)`` is
        called at every crossing of slice j (n: samples so far); it returns True when the crossing
        is the seed itself (closed), "join" when it is a point owned by another branch.
        Returns (samples, end, end_alpha).

        Where the corrector fails at the smallest step (twice, from fresh restarts) the accuracy
        of K is raised (:data:`_ESCALATION`: tighter error bounds, then ball arithmetic only)
        before the trace is given up as "stalled"."""
        self.track = _BPTrack(self.params)
        self._set_level(0)
        A0 = seed_alpha / _S_ALPHA
        ref = self.make_ref(seed_alpha, seed_q)
        e = self.correct_fixed_alpha(A0, self.coords(seed_q, ref), ref)
        if e is None:
            return [], "stalled", seed_alpha
        lam = self.metric_scale(e)
        t = self.tangent(e, lam)
        if t is None:
            return [self.sample(e)], "stalled", seed_alpha
        if (t[0] if abs(lam * t[0]) > 1e-9 else t[1]) * direction < 0:
            t = (-t[0], -t[1])
        samples = [self.sample(e)]
        h = 0.05
        restarts = 0
        accepted_at_level = 0
        for _ in range(self.MAX_STEPS):
            xp = (e["A"] + h * t[0], e["v"] + h * t[1])
            en, its = self.corrector(xp, t, e["ref"], lam)
            tn = None
            if en is not None and not en["K"].real > 0:
                # past a zero of Re K (ηM → +∞ there): approach it with shorter steps, so that the
                # trace leaves through the top of the window (ηM > cap) and every level below is
                # bracketed by two samples; at the smallest step the end is "K->0"
                self._reject("K<=0")
                if h * 0.3 < self.H_MIN:
                    r = self.asymptote_K0(e["af"], e["q"])
                    return samples, "K->0", (r[0] if r is not None else e["af"])
                h *= 0.3
                continue
            if en is not None:
                tn = self.tangent(en, lam, t)
                if tn is not None:
                    cosang = lam * lam * tn[0] * t[0] + tn[1] * t[1]
                    dist = math.hypot(lam * (en["A"] - xp[0]), en["v"] - xp[1])
                    if cosang < 0.97 or dist > 0.5 * h + 1e-12:
                        self._reject("angle" if cosang < 0.97 else "dist")
                        tn = None
                    else:
                        # no jump to a neighbouring curve: the chord midpoint must lie next to the
                        # curve (|G| ≈ |∇G| κ h²/8 for a smooth arc with κh ≤ 0.25)
                        em = self.ev(0.5 * (e["A"] + en["A"]), 0.5 * (e["v"] + en["v"]), e["ref"])
                        chord = math.hypot(lam * (en["A"] - e["A"]), en["v"] - e["v"])
                        grad = math.hypot(e["GA"] / lam, e["Gv"])
                        if em is None or abs(em["G"]) > 0.05 * grad * chord + em["tol"]:
                            self._reject("jump")
                            tn = None
                else:
                    self._reject("tangent")
            else:
                self._reject("newton")
            if tn is None:
                h *= 0.3
                if h < self.H_MIN:
                    if restarts >= 2:
                        if not self._set_level(self.level + 1):
                            return samples, "stalled", e["af"]
                        restarts = 0
                        accepted_at_level = 0
                    # restart from the last point: fresh reference, metric and tangent
                    restarts += 1
                    self.track = _BPTrack(self.params)
                    ref = self.make_ref(e["af"], e["q"])
                    e2 = self.correct_fixed_alpha(e["A"], self.coords(e["q"], ref), ref)
                    if e2 is None:
                        return samples, "stalled", e["af"]
                    lam2 = self.metric_scale(e2)
                    t2 = self.tangent(e2, lam2)
                    if t2 is None:
                        return samples, "stalled", e["af"]
                    # keep the direction of travel (compare in the physical (α, q) plane)
                    d_old = self._phys_dir(e, t)
                    d_new = self._phys_dir(e2, t2)
                    if d_old[0] * d_new[0] + d_old[1] * d_new[1] < 0:
                        t2 = (-t2[0], -t2[1])
                    e, t, lam, h = e2, t2, lam2, 1e-3
                continue
            # ---------------- events on the accepted segment e -> en
            a_old, a_new = e["af"], en["af"]
            lo_, hi_ = (a_old, a_new) if a_new >= a_old else (a_new, a_old)
            if a_new > a_old:
                js = np.nonzero((slices > a_old) & (slices <= a_new))[0]
            else:
                js = np.nonzero((slices < a_old) & (slices >= a_new))[0][::-1]
            for j in js:
                aj = float(slices[j])
                if aj < self.lo or aj > self.hi:
                    continue
                fr = (aj - a_old) / (a_new - a_old)
                v_lin = e["v"] + fr * (en["v"] - e["v"])
                ec = self.correct_fixed_alpha(aj / _S_ALPHA, v_lin, e["ref"], rtol=MATCH_RTOL)
                if ec is None and t[0] * tn[0] < 0:
                    # the curve turns in α inside this segment (a fold): the chord may cross a
                    # slice the curve never reaches — nothing to match there
                    continue
                if ec is None:
                    # interpolated point (matched with a looser tolerance)
                    q_lin = e["q"] + fr * (en["q"] - e["q"])
                    sc = _Sample(aj, q_lin, math.nan, e["Kq"].imag > 0 and 1 or -1, 0j,
                                 q_tol=max(1e-3 * q_lin, 1.5 * abs(en["q"] - e["q"])))
                else:
                    sc = self.sample(ec)
                res = on_cross(int(j), sc, len(samples))
                if res == "join":
                    samples.append(sc)
                    return samples, "joined", aj
                if res:
                    samples.append(sc)
                    return samples, "closed", aj
            if a_new < self.lo or a_new > self.hi:
                ab = self.lo if a_new < self.lo else self.hi
                fr = (ab - a_old) / (a_new - a_old)
                eb = self.correct_fixed_alpha(ab / _S_ALPHA, e["v"] + fr * (en["v"] - e["v"]), e["ref"],
                                              rtol=MATCH_RTOL)
                if eb is not None:
                    samples.append(self.sample(eb))
                return samples, ("alpha_min" if ab == self.lo else "alpha_max"), ab
            sn = self.sample(en)
            if not math.isfinite(sn.eta_M):  # pragma: no cover - Re K > 0 was checked above
                r = self.asymptote_K0(e["af"], e["q"])
                return samples, "K->0", (r[0] if r is not None else e["af"])
            if sn.eta_M > self.eta_cap:
                samples.append(sn)
                kind, a_end = self.classify_exit(e, en)
                return samples, kind, a_end
            e, t = en, tn
            samples.append(sn)
            # back to cheaper values of K once the trace has gone on well at a raised accuracy
            accepted_at_level += 1
            if self.level > 0 and accepted_at_level >= _DEESCALATE_AFTER:
                self._set_level(self.level - 1)
                accepted_at_level = 0
            # crawling (steps accepted but no progress, e.g. at the noise floor of K inside a
            # crossing core at very low damping): raise the accuracy, or give up (stalled)
            if len(samples) > 400 and len(samples) % 100 == 0:
                s_old = samples[-400]
                if (abs(sn.alpha - s_old.alpha) < 1e-9 * sn.alpha
                        and abs(math.log(sn.q / s_old.q)) < 1e-7):
                    if not self._set_level(self.level + 1):
                        return samples, "stalled", e["af"]
            grow = 2.0 if its <= 2 else (1.5 if its == 3 else (1.0 if its == 4 else 0.6))
            h = min(self.H_MAX, h * grow)
            # ---------------- metric: A is scaled by λ ≈ |G_A/G_v| (slowly decreasing), so that
            # thin folds (α-widths ≪ 1e-6) are round in (λA, v)
            lam_new = self.metric_scale(e)
            lam_new = min(max(lam_new, lam / 4), 4 * lam)
            if lam_new != lam:
                n = math.hypot(lam_new * t[0], t[1])
                h = h * math.hypot(lam_new * t[0], t[1]) / math.hypot(lam * t[0], t[1])
                t = (t[0] / n, t[1] / n)
                lam = lam_new
            # ---------------- refresh the reference at the new α (exact position; switch to
            # another branch point when it is much closer)
            old_ref = e["ref"]
            cur = self.track.get(e["af"], old_ref[0]) if old_ref[0] >= 0 else (1j * _VIRTUAL_W, 0j)
            bid_c, qb_c, _dq_c = self.track.nearest(e["af"], e["q"])
            if cur is None or (bid_c != old_ref[0]
                               and abs(qb_c - e["q"]) < 0.7 * abs(cur[0] - e["q"])):
                new_ref = self.make_ref(e["af"], e["q"])
            else:
                da_ = e["af"] - old_ref[3]
                d2 = (cur[1] - old_ref[2]) / da_ if abs(da_) > 1e-9 * max(e["af"], 1e-3) else old_ref[4]
                new_ref = (old_ref[0], cur[0], cur[1], e["af"], d2)
            vn, t = self.transform_tangent(e, t, new_ref, lam)
            e = dict(e, v=vn, ref=new_ref)
        return samples, "max_steps", e["af"]


# ============================================================================ slices (work items)
@dataclass(frozen=True)
class _SliceData:
    """Picklable result of one slice scan (a work item of :func:`instability_lines`)."""

    alpha: Fraction
    q: tuple
    eta_M: tuple
    sign: tuple
    dq_dalpha: tuple
    deta_dalpha: tuple
    rho: tuple
    near: tuple  # (q, g, scale, dg/dα)
    n_samples: int
    bp_q: tuple = ()   # singular branch points near the positive real axis
    bp_dq: tuple = ()  # their dq_b/dα
    bp_p: tuple = ()   # the double root p_b of each
    q_max: float = math.inf  # above it the scan proved K free-beam-like (no crossing)


def _slice_job(args) -> _SliceData:
    """Complete scan at one α (pure function of picklable inputs: any executor can run it)."""
    params, alpha, grid_factor = args
    scan = _scan(params, alpha, grid_factor=grid_factor)
    pts = _points_from_scan(params, alpha, scan)
    bps = scan.bps
    near = []
    if scan.near_misses:
        qs = np.array([m[0] for m in scan.near_misses])
        _K, _Kq, Ka = flexibility(params, float(alpha), qs, derivative="both", rtol=SCAN_RTOL)
        Ka = np.atleast_1d(np.asarray(Ka, dtype=complex))
        for (qm, gm, sc), ka in zip(scan.near_misses, Ka):
            near.append((float(qm), float(gm), float(sc), float(ka.imag / qm)))
    rho = tuple(float(_rho(np.array([p.q]), bps)[0]) if bps.size else float(p.q) for p in pts)
    qs, ps, sing = _branch_points_full(params, alpha)
    qs, ps = np.array(qs, dtype=complex), np.array(ps, dtype=complex)
    sel = (np.array(sing, bool) & np.isfinite(ps) & (qs.real > 0) & (np.abs(qs.imag) < 0.1 * qs.real)
           & (np.abs(qs.imag) > 1e-13 * np.abs(qs)))
    bq, bdq, bp = qs[:0], qs[:0], qs[:0]
    if sel.any():
        bp, bq, _ok, bdq = _bp_newton_table(_d3_table(params), float(alpha), ps[sel], qs[sel])
    return _SliceData(alpha, tuple(p.q for p in pts), tuple(p.eta_M for p in pts),
                      tuple(p.sign for p in pts), tuple(p.dq_dalpha for p in pts),
                      tuple(p.deta_M_dalpha for p in pts), rho, tuple(near), len(scan.samples.q),
                      tuple(complex(z) for z in bq), tuple(complex(z) for z in bdq),
                      tuple(complex(z) for z in bp), float(scan.q_max))


def _local_pool(params, alpha):
    """A process pool on this machine's cores ("serial" on one core), its workers forked from a
    process that has built the tables of ``params`` (one slice scan at ``alpha``), so that no
    worker builds them again."""
    import concurrent.futures as cf
    import os
    n = min(os.cpu_count() or 1, 8)
    if n < 2:
        return "serial"
    _slice_job((params, Fraction(alpha), GRID_FACTOR))
    return cf.ProcessPoolExecutor(max_workers=n)


def _shutdown(pool):
    """Shut down a pool made by :func:`_local_pool` (nothing for None or "serial")."""
    if hasattr(pool, "shutdown"):
        pool.shutdown()


def _run_jobs(fn, items, executor, progress, desc):
    """Map ``fn`` over ``items`` with an Executor (None: a local process pool; "serial": here)."""
    items = list(items)
    if not items:
        return []
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(items), desc=desc, leave=False)
    out = [None] * len(items)
    own = None
    try:
        if executor == "serial" or (executor is None and len(items) < 4):
            for i, it in enumerate(items):
                out[i] = fn(it)
                if bar:
                    bar.update(1)
            return out
        import concurrent.futures as cf
        if executor is None:
            import os
            own = cf.ProcessPoolExecutor(max_workers=max(1, min(os.cpu_count() or 1, 8)))
            executor = own
        futs = {executor.submit(fn, it): i for i, it in enumerate(items)}
        for f in cf.as_completed(futs):
            out[futs[f]] = f.result()
            if bar:
                bar.update(1)
        return out
    finally:
        if own is not None:
            own.shutdown()
        if bar:
            bar.close()


# ============================================================================ branches
@dataclass(frozen=True)
class InstabilityBranch:
    """One branch of the instability lines inside the window (Figs. 6, 7, 13–19).

    Attributes
    ----------
    alpha, q, eta_M : numpy arrays
        Samples along the branch in tracing order (α, real mass-induced frequency, ηM).
    sign : numpy array of int
        sign(d Im K/dq) along the branch (constant between folds in α).
    closed : bool
        The branch is a closed curve lying entirely inside the window.
    ends : (str, str)
        How each end behaves: "q->0" (asymptote ηM → ∞ as q → 0 at a fixed α), "K->0"
        (asymptote ηM → ∞ where K(0, q) → 0), "alpha_min"/"alpha_max" (leaves the α-window;
        at "alpha_max" a decreasing ηM is the ηM → 0 as α → ∞ behaviour), "eta_M_max" (leaves the
        window through the top), "closed", or "stalled" (continuation failed; reported, never
        hidden).
    end_alpha : (float, float)
        α at each end (the asymptote's α for "q->0"/"K->0").
    """

    alpha: np.ndarray
    q: np.ndarray
    eta_M: np.ndarray
    sign: np.ndarray
    closed: bool
    ends: tuple
    end_alpha: tuple
    end_brackets: tuple = field(default=(None, None), repr=False, compare=False)

    @property
    def alpha_min(self) -> float:
        return float(np.min(self.alpha))

    @property
    def alpha_max(self) -> float:
        return float(np.max(self.alpha))

    @property
    def eta_M_min(self) -> float:
        return float(np.min(self.eta_M))

    def __len__(self):
        return len(self.alpha)


_UNRESOLVED_ENDS = ("stalled", "max_steps")


@dataclass(frozen=True)
class UnresolvedPiece:
    """Where a traced branch could not be continued (even with ball arithmetic): the branch is
    not known beyond this point.  ``reason``: "stalled" (the corrector fails at the smallest
    step) or "max_steps" (the step budget of one trace was used up)."""

    alpha: float
    q: float
    eta_M: float
    reason: str


@dataclass(frozen=True)
class InstabilityLines(TableMixin):
    """Result of :func:`instability_lines`: the branches in the α–ηM window.

    ``slices`` are the α of the complete scans that seeded and checked the continuation;
    ``unmatched`` counts slice crossings of a traced branch that could not be resolved there
    and lie near no scanned point (``unmatched_at``: slice α, crossing q, nearest scanned q);
    ``added_at`` lists verified zeros of Im K a trace found on a slice its scan had missed (a
    pair of roots at the tip of a fold closer than the scan's grid); ``unresolved`` lists the
    ends where a trace stalled (:class:`UnresolvedPiece`).  The result is ``complete`` only when
    nothing is unmatched or unresolved.  ``evaluation_tiers`` counts the single-point values of
    K the tracer used per tier (float64, longdouble, ball arithmetic).
    """

    params: TrackParams
    alpha_range: tuple
    eta_M_max: float
    branches: tuple
    slices: tuple
    unmatched: int = 0
    n_evaluations: int = 0
    digits: int | None = None
    unresolved: tuple = ()
    evaluation_tiers: tuple = ()
    unmatched_at: tuple = ()  # (slice α, crossing q, nearest scanned q) of each unmatched crossing
    added_at: tuple = ()  # (slice α, q): verified zeros a trace found on a slice its scan missed

    @property
    def complete(self) -> bool:
        """True when every trace resolved its curve and every slice point was matched."""
        return not self.unresolved and self.unmatched == 0

    table_title = "instability branches"

    @property
    def n_branches(self) -> int:
        return len(self.branches)

    @property
    def n_closed(self) -> int:
        return sum(1 for b in self.branches if b.closed)

    def __len__(self):
        return len(self.branches)

    def __iter__(self):
        return iter(self.branches)

    def __getitem__(self, i):
        return self.branches[i]

    def to_records(self):
        rows = []
        for i, b in enumerate(self.branches):
            rows.append({"branch": i, "alpha_min": b.alpha_min, "alpha_max": b.alpha_max,
                         "eta_M_min": b.eta_M_min, "closed": b.closed, "start": b.ends[0],
                         "end": b.ends[1], "start_alpha": b.end_alpha[0], "end_alpha": b.end_alpha[1],
                         "points": len(b)})
        return rows

    def sample_records(self):
        """Every sample of every branch (for CSV files of the figures)."""
        rows = []
        for i, b in enumerate(self.branches):
            for a, q, e, s in zip(b.alpha, b.q, b.eta_M, b.sign):
                rows.append({"branch": i, "alpha": float(a), "q": float(q), "eta_M": float(e),
                             "sign_dImK_dq": int(s)})
        return rows

    def level_crossings(self, eta_M) -> tuple:
        """The points (α, q) where the traced branches cross the level ηM (0 < ηM ≤ eta_M_max),
        sorted by α: each bracketed by two traced samples, solved along their chord (or by
        bisection on slices where the branch bends too much for it) and by Newton on
        π − 2ηM q² K(0, q; α) = 0 (floats, ~1e-15 relative; certify one with
        :func:`trackstab_exact.level_crossing.certify_level_crossing`).  Raises
        :class:`IncompleteResultError` (``partial``: the crossings solved so far) where a
        bracketed crossing cannot be solved: none is dropped."""
        e = float(real_arg(eta_M, "eta_M", positive=True))
        if e > self.eta_M_max:
            raise ValueError(f"eta_M = {e:g} is above the window top eta_M_max = {self.eta_M_max:g}")
        found = []
        for b in self.branches:
            E = np.asarray(b.eta_M, dtype=float)
            open_ends = _open_asymptotic_ends(b, e)
            if open_ends:
                k = open_ends[0]
                raise IncompleteResultError(
                    f"a branch ends at an asymptote ηM → ∞ ({b.ends[k]}) from ηM = {E[k]:.6g} below "
                    f"the level {e:g} at α = {b.alpha[k]:.12g}: its crossing is not bracketed by samples",
                    tuple(_dedupe_events(found)))
            for i in np.nonzero((E[:-1] - e) * (E[1:] - e) < 0)[0]:
                inside, outside = (i, i + 1) if E[i] < e else (i + 1, i)
                pair = ((float(b.alpha[inside]), float(b.q[inside])),
                        (float(b.alpha[outside]), float(b.q[outside])))
                r = _solve_level_crossing(self.params, e, *pair)
                if r is None:
                    raise IncompleteResultError(
                        f"the crossing of ηM = {e:g} between the traced samples α = {pair[0][0]:.12g} "
                        f"and {pair[1][0]:.12g} could not be solved", tuple(_dedupe_events(found)))
                found.append(_Event(*r))
        return tuple(_dedupe_events(found))

    def unstable_count(self, alpha, eta_M) -> int:
        """N = 2 Σ −sign over the branch points at α with 0 < ηM_k < ηM (from the traced lines;
        α and ηM must lie inside the window)."""
        a = float(alpha)
        e = float(eta_M)
        N = 0
        for b in self.branches:
            A, E, S = b.alpha, b.eta_M, b.sign
            for i in range(len(A) - 1):
                a0, a1 = A[i], A[i + 1]
                if (a0 - a) * (a1 - a) < 0 or a1 == a:
                    fr = (a - a0) / (a1 - a0) if a1 != a0 else 0.0
                    ek = math.exp(math.log(E[i]) + fr * (math.log(E[i + 1]) - math.log(E[i])))
                    if ek < e:
                        N += -2 * int(S[i] if fr < 0.5 else S[i + 1])
        return N


def _clip_curve(S, ends, end_alpha, closed, emax):
    """Split a traced curve into the runs inside the window 0 < ηM ≤ emax (InstabilityBranch)."""
    if not S:
        return []
    E = np.array([s.eta_M for s in S])
    inside = (E > 0) & (E <= emax)
    if closed and inside.all():
        return [_branch(S, True, ("closed", "closed"), (S[0].alpha, S[0].alpha))]
    if closed:
        # rotate so that the curve starts outside the window (runs do not wrap around)
        i = int(np.nonzero(~inside)[0][0])
        S = S[i:] + S[1:i + 1]
        E = np.array([s.eta_M for s in S])
        inside = (E > 0) & (E <= emax)
        ends, end_alpha = ("eta_M_max", "eta_M_max"), (S[0].alpha, S[-1].alpha)
    out = []
    n = len(S)
    i = 0
    while i < n:
        if not inside[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and inside[j + 1]:
            j += 1
        run = list(S[i:j + 1])
        e0, a0 = (ends[0], end_alpha[0]) if i == 0 else ("eta_M_max", None)
        e1, a1 = (ends[1], end_alpha[1]) if j == n - 1 else ("eta_M_max", None)
        if i > 0:
            run.insert(0, _level_point(S[i - 1], S[i], emax))
            a0 = run[0].alpha
        if j < n - 1:
            run.append(_level_point(S[j], S[j + 1], emax))
            a1 = run[-1].alpha
        out.append(_branch(run, False, (e0, e1), (a0, a1)))
        i = j + 1
    return out


def _level_point(s0, s1, level):
    """Point of the segment s0–s1 where ηM = level (log-linear interpolation)."""
    l0 = math.log(s0.eta_M) if s0.eta_M > 0 else -700.0
    l1 = math.log(s1.eta_M) if s1.eta_M > 0 else -700.0
    lv = math.log(level)
    fr = (lv - l0) / (l1 - l0) if l1 != l0 else 0.0
    fr = min(max(fr, 0.0), 1.0)
    inside, outside = (s0, s1) if s0.eta_M <= level else (s1, s0)
    return _Sample(s0.alpha + fr * (s1.alpha - s0.alpha), s0.q + fr * (s1.q - s0.q), level,
                   s0.sign if fr < 0.5 else s1.sign, s0.K, (inside, outside))


def _branch(run, closed, ends, end_alpha):
    brackets = tuple(None if s.bracket is None else tuple((b.alpha, b.q) for b in s.bracket)
                     for s in (run[0], run[-1]))
    return InstabilityBranch(np.array([s.alpha for s in run]), np.array([s.q for s in run]),
                             np.array([s.eta_M for s in run]), np.array([s.sign for s in run], dtype=int),
                             closed, tuple(ends), tuple(float(a) for a in end_alpha), brackets)


def _slice_alphas(lo: Fraction, hi: Fraction, step: Fraction):
    n = max(2, int(math.ceil((hi - lo) / step)))
    return [lo + (hi - lo) * Fraction(k, n) for k in range(n + 1)]


def _near_miss_alphas(data, lo, hi):
    """Extra slices where an extremum of Im K/q in q is predicted to touch zero between slices
    (to first order in α): a closed branch may be born there."""
    out = []
    al = [d.alpha for d in data]
    for j, d in enumerate(data):
        gap_l = float(d.alpha - al[j - 1]) if j > 0 else 0.0
        gap_r = float(al[j + 1] - d.alpha) if j + 1 < len(al) else 0.0
        for qm, gm, sc, ga in d.near:
            if ga == 0 or not math.isfinite(ga):
                continue
            da = -gm / ga
            gap = gap_r if da > 0 else gap_l
            if 0 < abs(da) < 1.5 * gap:
                for f in (1.0, 1.15):
                    a = d.alpha + Fraction(da * f).limit_denominator(10 ** 12)
                    if lo < a < hi:
                        out.append(a)
    # drop near-duplicates of existing slices
    have = sorted(float(a) for a in al)
    res = []
    for a in sorted(set(out)):
        k = np.searchsorted(have, float(a))
        close = any(abs(float(a) - have[i]) < 1e-9 for i in (k - 1, k) if 0 <= i < len(have))
        if not close and not any(abs(float(a) - float(b)) < 1e-9 for b in res):
            res.append(a)
    return res


@dataclass(frozen=True)
class _Special:
    """An α where two singular frequencies cross (or one reaches q = 0, a CV), refined by
    Newton on the tracked branch points; ``width`` is the α-scale of its core at this damping
    (|Im q_b| over the relative speed of the branch points), where K's structure is finest."""

    alpha: float
    q: float
    width: float


def _special_candidates(data, lo, hi):
    """First-order predictions (α, p_i, q_i, p_k, q_k) of the crossings from each slice's branch
    points (k = None: q_i reaching q = 0)."""
    out = []
    al = [float(d.alpha) for d in data]
    for j, d in enumerate(data):
        a = al[j]
        gap_l = a - al[j - 1] if j > 0 else 0.0
        gap_r = al[j + 1] - a if j + 1 < len(al) else 0.0
        qs, dqs = list(d.bp_q), list(d.bp_dq)
        ps = list(d.bp_p) if d.bp_p else [complex(np.nan)] * len(qs)
        for i in range(len(qs)):
            pairs = [(None, -qs[i].real / dqs[i].real if dqs[i].real != 0 else math.inf)]
            for k in range(i + 1, len(qs)):
                dd = (dqs[i] - dqs[k]).real
                pairs.append((k, -(qs[i] - qs[k]).real / dd if dd != 0 else math.inf))
            for k, da in pairs:
                c = a + da
                if (a - 0.5 * gap_l) <= c <= (a + 0.5 * gap_r) and float(lo) < c < float(hi):
                    pk = (ps[k], qs[k] + dqs[k] * da) if k is not None else (None, None)
                    out.append((c, ps[i], qs[i] + dqs[i] * da, pk[0], pk[1]))
        # pairs seen on different slices: a branch point born between two slices (e.g. the
        # mirror of one that went through q = 0) can cross one that was there before
        if j + 1 < len(data):
            nxt = data[j + 1]
            b = al[j + 1]
            ps2 = list(nxt.bp_p) if nxt.bp_p else [complex(np.nan)] * len(nxt.bp_q)
            for i in range(len(qs)):
                for k in range(len(nxt.bp_q)):
                    qk, dqk = nxt.bp_q[k], nxt.bp_dq[k]
                    dd = (dqs[i] - dqk).real
                    if dd == 0:
                        continue
                    c = (qk.real - qs[i].real + dqs[i].real * a - dqk.real * b) / dd
                    if a < c < b and float(lo) < c < float(hi):
                        out.append((c, ps[i], qs[i] + dqs[i] * (c - a), ps2[k], qk + dqk * (c - b)))
    return out


def _refine_special(T, c, p1, q1, p2, q2, iters=12):
    """Newton in α on Re(q_b1(α) − q_b2(α)) = 0 (or Re q_b1(α) = 0 when p2 is None), the branch
    points followed by Newton on d3 = ∂d3/∂p = 0; a :class:`_Special` or None."""
    pair = p2 is not None
    p = np.array([p1, p2] if pair else [p1], dtype=complex)
    q = np.array([q1, q2] if pair else [q1], dtype=complex)
    if not np.all(np.isfinite(p)):
        return None
    for _ in range(iters):
        pn, qn, ok, dq = _bp_newton_table(T, c, p, q)
        if not ok.all():
            return None
        h = (qn[0] - qn[1]).real if pair else qn[0].real
        dh = (dq[0] - dq[1]).real if pair else dq[0].real
        if dh == 0 or not math.isfinite(dh):
            return None
        im = float(np.max(np.abs(qn.imag)))
        width = max(im / abs(dh), 1e-15 * c)
        step = -h / dh
        c_new = c + step
        if not c_new > 0 or abs(step) > 0.05 * c:
            return None
        p, q = pn, qn + dq * step
        c = c_new
        if abs(step) <= 1e-3 * width:
            return _Special(c, float(q[0].real), width)
    return None


def _special_points(params, data, lo, hi):
    """α where two singular frequencies cross, or one reaches q = 0 (a CV), each refined to its
    core (:func:`_refine_special`); near-duplicates merged."""
    T = _d3_table(params)
    found = []
    for c, p1, q1, p2, q2 in _special_candidates(data, lo, hi):
        sp = _refine_special(T, c, p1, q1, p2, q2)
        if sp is not None and float(lo) < sp.alpha < float(hi):
            found.append(sp)
    # a core wider than the seeding step needs no ladder (and a "crossing" of a branch point
    # with itself, seen on two slices, comes out with a huge width)
    found = sorted((sp for sp in found if sp.width < _MAX_CORE_WIDTH), key=lambda s: s.alpha)
    out = []
    for sp in found:
        if out and abs(sp.alpha - out[-1].alpha) <= 10 * min(sp.width, out[-1].width) + 1e-15:
            continue
        out.append(sp)
    return out


#: ratio of consecutive rungs of a ladder (α_c ± w·R^k); the refinement test runs with √R
LADDER_RATIO = 1000.0
#: cores wider than this (in α) are not special: the seeding slices resolve them
_MAX_CORE_WIDTH = 1e-2


def _ladder_alphas(specials, step, lo, hi, have, ratio=LADDER_RATIO):
    """Slices at α_c ± w·R^k (R = ``ratio``, k = 0, 1, … up to the slice step) around
    every special point:
    from the core of the crossing (w its width) out to the seeding slices, so that the
    continuation meets a complete scan on every scale of the structure."""
    res = []
    for sp in specials:
        off = sp.width
        while off < float(step):
            for sgn in (-1, 1):
                a = sp.alpha + sgn * off
                if float(lo) < a < float(hi):
                    res.append(Fraction(a))
            off *= ratio
    have = set(have)
    return sorted(a for a in set(res) if a not in have)


def instability_lines(params, alpha_range, eta_M_max, *, digits=None, executor=None, progress=None,
                      slice_step="0.005", grid_factor=GRID_FACTOR, eta_cap_factor=100,
                      ladder_ratio=LADDER_RATIO):
    """The branches of the instability lines in the window α ∈ alpha_range, 0 < ηM ≤ eta_M_max.

    Parameters
    ----------
    params : TrackParams (damped)
    alpha_range : (lo, hi)
        α-window, 0 < lo < hi.
    eta_M_max : number
        Upper ηM of the window (the paper's figures use 10⁴ at low damping).
    digits : int or None
        None: float samples.  An int: every sample is re-solved at its α in ball arithmetic
        (Newton on Im K = 0) to ``digits`` digits (the arrays stay float64).
    executor : concurrent.futures.Executor, "serial" or None
        Runs the slice scans (pure picklable work items ``_slice_job((params, α, grid_factor))``);
        None → a local process pool; a dask.distributed ``Client.get_executor()`` works the same
        way (only ``submit`` and ``concurrent.futures.as_completed`` are used).  Use processes,
        not threads: python-flint's working precision is process-global.
    progress : bool or None
        tqdm progress bar over the slices (None: the session default, off in library calls;
        see :mod:`trackstab_exact.progress`).
    slice_step : number
        Spacing of the seeding slices (default 0.005); slices are added where a closed branch
        may be born between them (near-miss test of the scans).
    eta_cap_factor : number
        Branches are followed up to ηM = eta_cap_factor·eta_M_max before they count as leaving
        the window through the top (and their asymptote is classified there).
    ladder_ratio : number > 1
        Ratio of consecutive rungs of the ladders of slices around the cores of singular-frequency
        crossings (α_c ± w·R^k, w the core width, up to the slice step; default
        :data:`LADDER_RATIO`).  Like ``slice_step`` and ``grid_factor`` a sampling parameter:
        the refinement tests check that √R gives the same lines.

    Returns
    -------
    InstabilityLines

    Notes
    -----
    Seeds: every point of a slice scan inside the window (and points above it whose ηM-slope
    could bring them in before the next slice).  Each seed is continued in both directions
    (pseudo-arclength / local parametrization in the coordinates of the module docstring);
    every crossing of another slice is matched against that slice's points, so every scanned
    point is used once and a branch that returns to its seed is closed.
    """
    params = _check_params(params)
    progress = _resolve_progress(progress)
    lo, hi = real_range(alpha_range, "alpha_range", positive=True)
    _check_alpha_range(lo, hi)
    emax = float(real_arg(eta_M_max, "eta_M_max", positive=True))
    step = real_arg(slice_step, "slice_step", positive=True)
    gf = float(grid_factor)
    cap = float(real_arg(eta_cap_factor, "eta_cap_factor", positive=True))
    if digits is not None and int(digits) < 1:
        raise ValueError(f"digits must be a positive integer, got {digits}")
    ratio = float(real_arg(ladder_ratio, "ladder_ratio", positive=True))
    if not ratio > 1:
        raise ValueError(f"ladder_ratio must be > 1, got {ladder_ratio}")
    own = _local_pool(params, lo) if executor is None else None
    try:
        data = _all_slices(params, lo, hi, step, gf, ratio, own or executor, progress)
    finally:
        _shutdown(own)
    return _lines_from_slices(params, lo, hi, emax, data, cap, digits, progress)


def _all_slices(params, lo, hi, step, gf, ratio, executor, progress):
    """The complete slice scans of the lines: seeding slices every ``step``, ladders down to the
    cores of singular-frequency crossings, near-miss slices (up to three rounds)."""
    alphas = _slice_alphas(lo, hi, step)
    data = _run_jobs(_slice_job, [(params, a, gf) for a in alphas], executor, progress,
                     "instability slices")
    data.sort(key=lambda d: d.alpha)
    special = _special_points(params, data, lo, hi)
    extra = _ladder_alphas(special, step, lo, hi, [d.alpha for d in data], ratio)
    data += _run_jobs(_slice_job, [(params, a, gf) for a in extra], executor, progress,
                      "crossing slices")
    for _ in range(3):
        data.sort(key=lambda d: d.alpha)
        extra = _near_miss_alphas(data, lo, hi)
        if not extra:
            break
        data += _run_jobs(_slice_job, [(params, a, gf) for a in extra], executor, progress,
                          "near-miss slices")
    data.sort(key=lambda d: d.alpha)
    return data


def _lines_from_slices(params, lo, hi, emax, data, cap, digits=None, progress=False):
    slices = np.array([float(d.alpha) for d in data])
    tracer = _Tracer(params, lo, hi, cap * emax)
    tracer.q_cap = 4 * max((d.q_max for d in data), default=math.inf)
    unmatched = [0]
    unmatched_at = []
    added_at = []
    gaps = np.diff(slices) if slices.size > 1 else np.array([0.0])

    def is_seed(j, k):
        e = data[j].eta_M[k]
        if 0 < e <= emax:
            return True
        if e > emax:
            gap = max(gaps[j - 1] if j > 0 else 0.0, gaps[j] if j < len(gaps) else 0.0)
            return e - abs(data[j].deta_dalpha[k]) * gap <= emax
        return False

    seeds = [(j, k) for j in range(len(data)) for k in range(len(data[j].q)) if is_seed(j, k)]
    curves = []  # [samples, ends, end_alpha, closed]
    owner = {}   # (slice, point) -> (curve id, index in that curve's samples)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(seeds), desc="tracing branches", leave=False)
    for (j, k) in seeds:
        if bar:
            bar.update(1)
        if (j, k) in owner:
            continue
        cid = len(curves)
        d = data[j]
        hits = {"f": [], "b": []}
        joined = {}

        offset = {"f": 0, "b": 0}

        def matcher(piece, seed=(j, k)):
            def on_cross(jj, s, n_done):
                n_done = n_done + offset[piece]
                dd = data[jj]
                best, bd = None, math.inf
                loose = not math.isfinite(s.eta_M)
                for kk, qk in enumerate(dd.q):
                    # an interpolated crossing is known to within the q-extent of its segment
                    tol = max(1e-5 * dd.rho[kk], 1e-10 * qk) if not loose else s.q_tol
                    dist = abs(s.q - qk)
                    # the two arms of a fold lie close together but cross a slice with opposite
                    # signs of d Im K/dq: a match must agree in sign as well as in q
                    if dist <= tol and dist < bd and (loose or dd.sign[kk] == s.sign):
                        best, bd = kk, dist
                if best is None:
                    if loose:
                        if any(abs(s.q - qk) <= 10 * s.q_tol for qk in dd.q):
                            return False  # an interpolated crossing near the slice's points
                        unmatched[0] += 1
                        unmatched_at.append((float(dd.alpha), float(s.q), math.nan))
                    elif 0 < s.eta_M <= emax:
                        # a converged crossing is a verified zero of Im K on the slice that the
                        # scan missed (two roots at the tip of a fold can lie closer than its
                        # grid resolves): the trace is the better record there, kept as "added"
                        added_at.append((float(dd.alpha), float(s.q)))
                    return False
                key = (jj, best)
                if key == seed:
                    return n_done >= 3 and not loose  # back at the seed after a tour: closed
                if key in owner and owner[key][0] != cid:
                    joined[piece] = owner[key]
                    return "join"
                hits[piece].append((key, n_done))
                return False
            return on_cross

        def trace_dir(sign, piece):
            """Trace in one direction.  A trace that stalls even with ball arithmetic ends
            "stalled" there: the end is reported as an unresolved piece, never bridged."""
            S_, end, ae = tracer.run(float(d.alpha), d.q[k], sign, slices, matcher(piece))
            offset[piece] = len(S_) - 1
            if not S_:
                S_ = [_Sample(float(d.alpha), d.q[k], d.eta_M[k], d.sign[k], 0j)]
            return S_, end, ae

        S_f, end_f, a_f = trace_dir(+1, "f")
        if end_f == "closed":
            curves.append([S_f, ("closed", "closed"), (a_f, a_f), True])
            owner[(j, k)] = (cid, 0)
            for key, i in hits["f"]:
                owner[key] = (cid, i)
            continue
        S_b, end_b, a_b = trace_dir(-1, "b")
        Lb = len(S_b)
        S = list(reversed(S_b))[:-1] + list(S_f) if S_b else list(S_f)
        off = Lb - 1 if S_b else 0
        curve = [S, (end_b, end_f), (a_b, a_f), False]
        idx = {}
        idx[(j, k)] = off
        for key, i in hits["f"]:
            idx[key] = off + i
        for key, i in hits["b"]:
            idx[key] = max(0, Lb - 1 - i)
        # joins onto curves traced earlier (which stalled): glue instead of duplicating
        target = None
        if "f" in joined:
            target = joined["f"]
        elif "b" in joined:
            target = joined["b"]
            S = list(reversed(S))
            curve = [S, (end_f, end_b), (a_f, a_b), False]
            idx = {key: len(S) - 1 - i for key, i in idx.items()}
        if target is not None:
            c_old, m = target
            O = curves[c_old]
            if O[1][1] in ("stalled", "max_steps"):
                merged = O[0][:m + 1] + list(reversed(S))[1:]
                O_new = [merged, (O[1][0], curve[1][0]), (O[2][0], curve[2][0]), False]
                for key, i in idx.items():
                    owner[key] = (c_old, m + (len(S) - 1 - i))
            elif O[1][0] in ("stalled", "max_steps"):
                merged = S + O[0][m + 1:]
                shift = len(S) - (m + 1)
                for key, (cc, i) in list(owner.items()):
                    if cc == c_old:
                        owner[key] = (c_old, max(0, i + shift))
                for key, i in idx.items():
                    owner[key] = (c_old, i)
                O_new = [merged, (curve[1][0], O[1][1]), (curve[2][0], O[2][1]), False]
            else:  # joined a complete curve: keep this one as a separate (short) piece
                O_new = None
            if O_new is not None:
                curves[c_old] = O_new
                continue
            if curve[1][0] == "joined" and curve[1][1] == "joined":
                continue  # a duplicate of parts of curves traced already
        curves.append(curve)
        for key, i in idx.items():
            owner[key] = (cid, i)
    if bar:
        bar.close()
    branches = []
    unresolved = []
    for S, ends, ea, closed in curves:
        for end, s_end in ((ends[0], S[0]), (ends[1], S[-1])):
            if end in _UNRESOLVED_ENDS:
                unresolved.append(UnresolvedPiece(float(s_end.alpha), float(s_end.q),
                                                  float(s_end.eta_M), end))
        if digits is not None:
            S = _polish_samples(params, S, int(digits))
        branches.extend(_clip_curve(S, ends, ea, closed, emax))
    branches.sort(key=lambda b: (b.alpha_min, b.eta_M_min))
    return InstabilityLines(params, (lo, hi), emax, tuple(branches), tuple(d.alpha for d in data),
                            unmatched[0], tracer.n_eval, digits, tuple(unresolved),
                            tuple(tracer.tiers[1:]), tuple(unmatched_at), tuple(added_at))


def _polish_samples(params, S, digits):
    out = []
    for s in S:
        try:
            p = _polish_precision(params, Fraction(s.alpha), s.q, digits)
            out.append(_Sample(s.alpha, float(p.q), float(p.eta_M), p.sign, complex(p.K)))
        except Exception:  # pragma: no cover - keep the float sample if the ball Newton fails
            out.append(s)
    return out


# ============================================================================ critical velocity
class IncompleteResultError(RuntimeError):
    """A result would rest on a piece the code could not resolve: a trace that stalled even in
    ball arithmetic, a scanned point no branch passed, or counts that disagree.  ``partial`` is
    the result as far as it goes (never to be read as complete)."""

    def __init__(self, message, partial=None):
        super().__init__(message)
        self.partial = partial


@dataclass(frozen=True)
class UnstableInterval:
    """An α-interval of instability at fixed ηM with ``N`` unstable mass-induced frequencies.

    ``lo_err`` / ``hi_err`` bound the error of each end (Krawczyk boxes of the level crossing;
    0 at an end of the searched range, which is exact)."""

    alpha_lo: object
    alpha_hi: object
    N: int
    lo_err: float = 0.0
    hi_err: float = 0.0


@dataclass(frozen=True)
class UnstableIntervals(TableMixin):
    """Result of :func:`unstable_intervals`: every α-interval of instability in the range.

    ``intervals`` are maximal intervals of constant N > 0; ``checked`` is True when the count
    inside every interval was confirmed by the argument principle (:func:`stability`) and every
    jump of N equals the certified direction of its crossing (±2); ``complete`` is True when
    the instability lines behind it have no unresolved piece (see ``unresolved``);
    ``guarantee`` says what the ends and the counts rest on.
    """

    params: TrackParams
    eta_M: Fraction
    alpha_range: tuple
    intervals: tuple
    digits: int
    checked: bool
    lines: object = field(default=None, repr=False, compare=False)
    complete: bool = True
    unresolved: tuple = ()
    guarantee: str = ""

    table_title = "unstable α-intervals"

    def __len__(self):
        return len(self.intervals)

    def __iter__(self):
        return iter(self.intervals)

    def __getitem__(self, i):
        return self.intervals[i]

    def to_records(self):
        d = self.digits

        def fmt(x):
            return mpmath.nstr(x, d) if isinstance(x, mpmath.mpf) else x

        return [{"alpha_lo": fmt(iv.alpha_lo), "lo_err": iv.lo_err, "alpha_hi": fmt(iv.alpha_hi),
                 "hi_err": iv.hi_err, "N": iv.N} for iv in self.intervals]


@dataclass(frozen=True)
class _Event:
    """A crossing of the level ηM by a traced branch: (α, q) as floats (certified on demand)."""

    alpha: float
    q: float


def _level_events(params, e: float, lo, hi, lines) -> list:
    """The crossings of the level ηM (= the window top of ``lines``) by the traced branches:
    at every clipped end "eta_M_max" the crossing is bracketed by two traced samples (inside and
    outside the window) and solved (:func:`_solve_level_crossing`); duplicates merged.  Returns
    (events, failed): the α of the ends whose crossing could not be solved."""
    found, failed = [], []
    for b in lines.branches:
        failed += [float(b.alpha[idx]) for idx in _open_asymptotic_ends(b, e)]
        for k, (end, idx) in enumerate(((b.ends[0], 0), (b.ends[1], -1))):
            if end != "eta_M_max":
                continue
            start = (float(b.alpha[idx]), float(b.q[idx]))
            if b.end_brackets[k] is not None:
                r = _solve_level_crossing(params, e, *b.end_brackets[k])
            else:
                r = level_newton_float(params, e, *start)
            if r is None:
                failed.append(start[0])  # a crossing that could not be solved: never dropped
            elif float(lo) < r[0] < float(hi):
                found.append(_Event(*r))
    return _dedupe_events(found), failed


def _open_asymptotic_ends(b, e: float) -> list:
    """Indices (0, -1) of the ends of branch ``b`` that go to ηM → ∞ (q → 0 or Re K → 0) from a
    last sample below the level e: a crossing of e lies beyond the samples there.  (The tracer
    approaches both asymptotes until ηM exceeds the window's cap, so this is empty unless a
    trace gave up at its smallest step.)"""
    return [idx for end, idx in ((b.ends[0], 0), (b.ends[1], -1))
            if end in ("q->0", "K->0") and 0 < b.eta_M[idx] < e]


def _solve_level_crossing(params, e: float, inside, outside):
    """The crossing of the level ηM = e by a branch between two traced samples (α, q), inside
    (ηM < e) and outside: Newton on π − 2e q²K = 0 (:func:`level_newton_float`) from the point
    of the branch found along the chord (:func:`_level_on_chord`), else by bisection on slices
    (:func:`_level_on_slices`), else from the chord's last iterate or the inside sample (seeds
    only: what counts is Newton's converged solution).  A Newton result is kept only next to
    the bracket — q within the samples' q-range widened by their q-distance, α within their
    α-range widened by the same relative amount (the arc can bulge beyond both samples in α at a
    fold between them) — as a step to another crossing is not this one.  None when no start
    converges there."""
    (a0, q0), (a1, q1) = inside, outside
    # the arc between the samples may bulge beyond both in α (a fold between them): as far in α,
    # relatively, as the samples are apart in q
    dq = abs(q1 - q0)
    reach = abs(a1 - a0) + dq * max(a0, a1) / min(q0, q1) + 1e-12 * abs(a0)
    chord = _level_on_chord(params, e, inside, outside)
    converged = chord if chord is not None and chord[2] else None
    seed = chord if chord is not None and not chord[2] else None
    starts = (lambda: converged, lambda: _level_on_slices(params, e, inside, outside),
              lambda: seed, lambda: inside)
    for find in starts:
        start = find()
        if start is None:
            continue
        start = start[:2]
        r = level_newton_float(params, e, *start)
        if (r is not None and min(a0, a1) - reach <= r[0] <= max(a0, a1) + reach
                and min(q0, q1) - dq <= r[1] <= max(q0, q1) + dq):
            return r
    return None


def _dedupe_events(found):
    found = sorted(found, key=lambda ev: ev.alpha)
    out = []
    for ev in found:
        if any(abs(ev.alpha - o.alpha) <= 1e-13 * ev.alpha and abs(ev.q - o.q) <= 1e-9 * ev.q
               for o in out[-3:]):
            continue
        out.append(ev)
    return out


def _level_on_slices(params, e: float, inside, outside, iters=60):
    """As :func:`_level_on_chord`, where the branch bends too much between the two samples for
    its chord: ηM − e is bracketed in α between them, each α solved for q at fixed α in the
    coordinates the tracer uses (v = asinh((q − Re q_b)/|Im q_b|) around the nearest branch
    point), from q interpolated geometrically.  None where that fails too (e.g. a fold between
    the samples)."""
    (a0, q0), (a1, q1) = inside, outside
    tr = _Tracer(params, min(a0, a1), max(a0, a1), math.inf)
    bid = tr.track.nearest(a0, q0)[0]

    def ref_at(a):
        got = tr.track.get(a, bid) if bid >= 0 else (1j * _VIRTUAL_W, 0j)
        return None if got is None else (bid, got[0], got[1], a, 0j)

    r0, r1 = ref_at(a0), ref_at(a1)
    if r0 is None or r1 is None:
        return None
    v0, v1 = tr.coords(q0, r0), tr.coords(q1, r1)

    def eta_at(t):
        a = a0 + t * (a1 - a0)
        ref = ref_at(a)
        if ref is None:
            return None
        ev = tr.correct_fixed_alpha(a / _S_ALPHA, v0 + t * (v1 - v0), ref, rtol=1e-10)
        if ev is None or ev["K"].real == 0:
            return None
        return ev["af"], ev["q"], math.pi / (2 * ev["q"] ** 2 * ev["K"].real) - e

    lo_, hi_ = (0.0, eta_at(0.0)), (1.0, eta_at(1.0))
    if lo_[1] is None or hi_[1] is None or not (lo_[1][2] < 0 < hi_[1][2]):
        return None
    for _ in range(iters):
        t = 0.5 * (lo_[0] + hi_[0])
        r = eta_at(t)
        if r is None:
            return None
        if r[2] < 0:
            lo_ = (t, r)
        else:
            hi_ = (t, r)
        if hi_[0] - lo_[0] <= 1e-12:
            break
    return lo_[1][0], lo_[1][1]


def _level_on_chord(params, e: float, inside, outside, iters=40):
    """The point of the branch where ηM = e between two traced samples (α, q) inside (ηM < e)
    and outside the window: points t of the chord are moved onto Im K = 0 along its normal (in
    coordinates scaled by the chord), and ηM − e is bracketed in t (Illinois regula falsi).
    Returns (α, q, converged) — the last iterate when the bracketing did not converge (a seed,
    never an answer) — or None where a point of the chord cannot be moved onto the curve."""
    (a0, q0), (a1, q1) = inside, outside
    da, dq = a1 - a0, q1 - q0
    da = da if da != 0 else 1e-16 * a0
    dq = dq if dq != 0 else 1e-16 * q0
    seeds = [None]

    def on_curve(t):
        s = 0.0
        for _ in range(30):
            a, q = a0 + (t + s) * da, q0 + (t - s) * dq
            if not (a > 0 and q > 0):
                return None
            v = flexibility_point(params, a, q, rtol=1e-8, seeds=seeds[0])
            seeds[0] = v.poles
            gs = v.Ka.imag * da - v.Kq.imag * dq  # d Im K / ds
            if gs == 0 or not math.isfinite(gs):
                return None
            step = -v.K.imag / gs
            s += step
            # converged at the noise level of K or at the resolution of the float coordinates
            if (abs(v.K.imag) <= 4 * v.rel_error * abs(v.K)
                    or (abs(step * da) <= 4 * math.ulp(a) and abs(step * dq) <= 4 * math.ulp(q))):
                return a, q, math.pi / (2 * q * q * v.K.real) - e
        return None

    lo_, hi_ = (0.0, on_curve(0.0)), (1.0, on_curve(1.0))
    if lo_[1] is None or hi_[1] is None or not (lo_[1][2] < 0 < hi_[1][2] or hi_[1][2] < 0 < lo_[1][2]):
        return None
    side = 0
    for _ in range(iters):
        (t0, r0), (t1, r1) = lo_, hi_
        f0, f1 = r0[2], r1[2]
        t = t0 - f0 * (t1 - t0) / (f1 - f0)
        r = on_curve(t)
        if r is None:
            return None
        if abs(r[2]) <= 1e-13 * e or abs(t1 - t0) <= 1e-15:
            return r[0], r[1], True
        if (r[2] < 0) == (f0 < 0):
            lo_ = (t, r)
            if side == -1:
                hi_ = (t1, (r1[0], r1[1], r1[2] / 2))
            side = -1
        else:
            hi_ = (t, r)
            if side == 1:
                lo_ = (t0, (r0[0], r0[1], r0[2] / 2))
            side = 1
    return r[0], r[1], False  # not converged: never an answer, a seed for Newton at most


def _argument_count(params, alpha: float, e: float):
    """N by the argument principle at α (None where it cannot be decided)."""
    try:
        return _stability_argument(params, Fraction(alpha), e)
    except (OnStabilityBoundary, RuntimeError):  # pragma: no cover
        return None


def _interval_counts(params, e: float, cuts, lines, check: bool):
    """N on each interval between consecutive cuts: the branch count, confirmed by the
    argument principle at the midpoint (``check``), and at both ends of the range (just inside
    them: a level crossing missed in the first or last interval would show there).  Returns
    (counts, first_bad): the lowest α from which a count disagrees (inf if none)."""
    counts, bad = [], math.inf
    for a0, a1 in zip(cuts[:-1], cuts[1:]):
        mid = 0.5 * (a0 + a1)
        N = lines.unstable_count(mid, e)
        if check and a1 - a0 > 1e-15 * a1:
            Na = _argument_count(params, mid, e)
            if Na != N:
                bad = min(bad, a0)
                N = Na if Na is not None else N
        counts.append(N)
    if check:
        if _argument_count(params, cuts[0] + 1e-9 * (cuts[1] - cuts[0]), e) != counts[0]:
            bad = min(bad, cuts[0])
        if _argument_count(params, cuts[-1] - 1e-9 * (cuts[-1] - cuts[-2]), e) != counts[-1]:
            bad = min(bad, cuts[-2])
    return counts, bad


def _events_and_intervals(params, eta_M: Fraction, lo, hi, lines, digits, check=True):
    """Level crossings ηM_k(α) = ηM on the traced branches → intervals of constant N.

    Every crossing that bounds an interval is certified (Krawczyk, :func:`certify_level_crossing`)
    and its direction (±2) must equal the jump of N there.  Returns (intervals, first_bad,
    events, crossings): ``first_bad`` is the lowest α from which the counts or the crossing
    directions disagree (inf when everything agrees)."""
    e = float(eta_M)
    events, failed = _level_events(params, e, lo, hi, lines)
    cuts = [float(lo)] + [ev.alpha for ev in events] + [float(hi)]
    counts, bad = _interval_counts(params, e, cuts, lines, check)
    bad = min([bad] + failed)  # above an unsolved crossing nothing is known
    crossings = {}

    def crossing(i):  # the event between intervals i-1 and i
        if i not in crossings:
            ev = events[i - 1]
            try:
                crossings[i] = certify_level_crossing(params, eta_M, ev.alpha, ev.q, digits=digits or 15)
            except CrossingNotCertified:
                crossings[i] = None
        return crossings[i]

    def end(i):
        if i == 0:
            return Fraction(lo), 0.0
        if i == len(cuts) - 1:
            return Fraction(hi), 0.0
        c = crossing(i)
        if c is None:
            return events[i - 1].alpha, math.inf
        return (c.alpha if digits is not None else float(c.alpha)), c.alpha_err

    for i in range(1, len(counts)):
        jump = counts[i] - counts[i - 1]
        if jump != 0 or counts[i] > 0 or counts[i - 1] > 0:
            c = crossing(i)
            if c is None or c.dN != jump:
                bad = min(bad, cuts[i])
    intervals = []
    i = 0
    while i < len(counts):
        if counts[i] <= 0:
            i += 1
            continue
        j = i
        while j + 1 < len(counts) and counts[j + 1] == counts[i]:
            j += 1
        (a0, e0), (a1, e1) = end(i), end(j + 1)
        intervals.append(UnstableInterval(a0, a1, int(counts[i]), e0, e1))
        i = j + 1
    return intervals, bad, events, crossings


_GUARANTEE_INTERVALS = (
    "ends: Krawczyk boxes of π − 2ηM q²K(0, q; α) = 0 (ball arithmetic); N: branch formula on the "
    "traced lines = argument principle at each interval's midpoint = sum of the certified "
    "crossing directions; completeness: complete scans on the slices (seeding grid, ladders down "
    "to the cores of singular-frequency crossings, near-miss slices) joined by continuation — "
    "no proof between slices")


def unstable_intervals(params, eta_M, alpha_range=(Fraction(1, 20), 5), *, digits=15, executor=None,
                       progress=None, slice_step="0.005", strict=False) -> UnstableIntervals:
    """Every α-interval of instability of a mass ηM in ``alpha_range`` (Secs. 3.2, 5.3–5.4).

    The instability lines are traced in the window ηM_k ≤ ηM; their crossings of the level ηM
    are certified (Krawczyk in (α, q), :mod:`trackstab_exact.level_crossing`) and give each end
    with a proven error bound (``lo_err``/``hi_err``); N between crossings is the branch count,
    confirmed by the argument principle and by the certified crossing directions.  Intervals
    are maximal intervals of constant N > 0.  They can be very narrow at low damping (widths
    ~1e-8 at damping 1e-10 next to crossings of singular frequencies); the slices reach down to
    the cores of those crossings.

    ``strict=True`` raises :class:`IncompleteResultError` when a trace could not be resolved or
    the counts disagree; otherwise the result says so (``complete`` / ``checked``).
    """
    params = _check_params(params)
    progress = _resolve_progress(progress)
    e = real_arg(eta_M, "eta_M", positive=True)
    lo, hi = real_range(alpha_range, "alpha_range", positive=True)
    _check_alpha_range(lo, hi)
    digits = _check_digits(digits)
    lines = instability_lines(params, (lo, hi), e, executor=executor, progress=progress,
                              slice_step=slice_step)
    ivs, bad, _ev, _cr = _events_and_intervals(params, e, lo, hi, lines, digits)
    ok = bad == math.inf
    res = UnstableIntervals(params, e, (lo, hi), tuple(ivs), digits, ok, lines, lines.complete,
                            lines.unresolved, _GUARANTEE_INTERVALS)
    if strict and not (ok and lines.complete):
        raise IncompleteResultError(_incomplete_message(lines, ok), res)
    return res


def _incomplete_message(lines, ok):
    parts = []
    if lines.unresolved:
        parts.append(f"{len(lines.unresolved)} trace(s) stalled even in ball arithmetic, first at "
                     f"α = {lines.unresolved[0].alpha:.12g}, q = {lines.unresolved[0].q:.6g}")
    if lines.unmatched:
        parts.append(f"{lines.unmatched} slice crossing(s) matched no scanned point")
    if not ok:
        parts.append("N from the branches, the argument principle and the crossing directions disagree")
    return "the instability lines are not complete: " + "; ".join(parts)


def _check_digits(digits):
    try:
        d = int(digits)
    except (TypeError, ValueError):
        raise ValueError(f"digits must be a positive integer, got {digits!r}") from None
    if d < 1 or d != digits:
        raise ValueError(f"digits must be a positive integer, got {digits!r}")
    return d


@dataclass(frozen=True)
class MassCriticalVelocity(TableMixin):
    """Critical velocity of a moving mass (Sec. 3.2): the lowest unstable α for a given ηM.

    Attributes
    ----------
    alpha : mpmath.mpf
        The critical velocity ratio, correct to ``digits`` digits (below it the motion is
        stable in the whole searched range, see ``completeness``).
    alpha_err : float
        Proven bound of the error of ``alpha`` (radius of the Krawczyk box of the crossing).
    q : mpmath.mpf
        The real mass-induced frequency at the limit (the root of π − 2ηM q² K that crosses the
        real axis there); ``q_err`` its proven error bound.
    eta_M : Fraction
    digits : int
    unstable_components : int
        Number of mass-induced frequencies with Im q_M < 0 just above ``alpha``.
    error : float
        ``alpha_err`` relative to ``alpha``.
    alpha_range : (Fraction, Fraction)
        The searched range.
    certificate : str
        What was proved about the crossing itself.
    complete : bool
        True when everything below ``alpha`` rests on resolved traces and agreeing counts.
    completeness : str
        How the absence of instability below ``alpha`` was established (and what is not proved).
    """

    params: TrackParams
    eta_M: Fraction
    alpha: object
    q: object
    digits: int
    unstable_components: int
    error: float
    alpha_range: tuple
    alpha_err: float = math.inf
    q_err: float = math.inf
    certificate: str = ""
    complete: bool = False
    completeness: str = ""

    table_title = "critical velocity of the moving mass"

    def to_records(self):
        return [{"eta_M": self.eta_M, "alpha": mpmath.nstr(self.alpha, self.digits),
                 "alpha_err": self.alpha_err, "q": mpmath.nstr(self.q, self.digits),
                 "N_above": self.unstable_components, "digits": self.digits,
                 "complete": self.complete}]


def mass_critical_velocity(params, eta_M, alpha_range=(Fraction(1, 20), 5), *, digits=15,
                           executor="serial", progress=None, slice_step="0.01",
                           chunk="0.1", strict=True) -> MassCriticalVelocity:
    """The lowest α at which a mass ηM moving on the track becomes unstable (Sec. 3.2).

    The range is searched upward in chunks of width ``chunk``: in each, the instability lines
    of the window ηM_k ≤ ηM are traced (complete slice scans every ``slice_step``, ladders of
    slices down to the cores of singular-frequency crossings, continuation with error-bounded
    values of K that escalate to ball arithmetic); the first crossing of the level ηM after
    which N > 0 (confirmed by the argument principle and by the crossing's certified direction)
    is enclosed by a Krawczyk test in (α, q): ``alpha_err`` is a proven bound.

    With ``strict=True`` (default) a search that rests on an unresolved trace below the answer
    raises :class:`IncompleteResultError` (its ``partial`` holds the result as far as it goes);
    with ``strict=False`` the result is returned with ``complete=False``.

    Raises
    ------
    ValueError
        When the motion is stable in the whole range (or unstable at its lower end).
    IncompleteResultError
        See ``strict``.
    """
    params = _check_params(params)
    progress = _resolve_progress(progress)
    e = real_arg(eta_M, "eta_M", positive=True)
    lo, hi = real_range(alpha_range, "alpha_range", positive=True)
    _check_alpha_range(lo, hi)
    digits = _check_digits(digits)
    width = real_arg(chunk, "chunk", positive=True)
    own = _local_pool(params, lo) if executor is None else None
    try:
        return _mass_critical_search(params, e, lo, hi, digits, width, own or executor, progress,
                                     slice_step, strict)
    finally:
        _shutdown(own)


def _mass_critical_search(params, e, lo, hi, digits, width, executor, progress, slice_step, strict):
    a = lo
    stats = {"slices": 0, "specials": 0, "unresolved": [], "unmatched": 0, "agreed": True}
    while a < hi:
        b = min(hi, a + width)
        lines = instability_lines(params, (a, b), e, executor=executor, progress=progress,
                                  slice_step=slice_step)
        ivs, bad, _ev, crossings = _events_and_intervals(params, e, a, b, lines, digits)
        stats["slices"] += len(lines.slices)
        if ivs:
            first = ivs[0]
            if first.alpha_lo == a and a == lo:
                raise ValueError(f"the motion is already unstable at the lower end α = {float(lo)} "
                                 "of alpha_range; lower it")
            onset = float(first.alpha_lo)
            # only what lies at or below the onset matters for it (and the count just above)
            stats["agreed"] &= bad > onset
            stats["unmatched"] += sum(1 for u in lines.unmatched_at if u[0] <= onset)
            stats["unresolved"] += [u for u in lines.unresolved if u.alpha <= onset]
            c = next((c for c in crossings.values() if c is not None and c.alpha == first.alpha_lo), None)
            if c is None:
                raise IncompleteResultError(
                    f"the instability of ηM = {float(e)} starts at α ≈ {onset:.15g} (chunk [{float(a):g}, "
                    f"{float(b):g}]), but that onset is not a certified level crossing (the chunk starts "
                    "unstable, or the Krawczyk test failed there)")
            return _mass_result(params, e, c, first.N, digits, (lo, hi), stats, strict)
        stats["agreed"] &= bad == math.inf
        stats["unmatched"] += lines.unmatched
        stats["unresolved"] += list(lines.unresolved)
        a = b
    if stats["unresolved"] or stats["unmatched"] or not stats["agreed"]:
        raise IncompleteResultError(
            f"no instability of ηM = {float(e)} found in alpha_range = ({float(lo)}, {float(hi)}), "
            f"but {len(stats['unresolved'])} trace(s) stalled and {stats['unmatched']} slice crossing(s) "
            "were unmatched: the search is not complete")
    raise ValueError(f"no instability of ηM = {float(e)} in alpha_range = ({float(lo)}, {float(hi)})")


def _mass_result(params, e, c, N, digits, rng, stats, strict):
    complete = not stats["unresolved"] and not stats["unmatched"] and stats["agreed"]
    how = (f"{stats['slices']} complete slice scans below the onset joined by continuation "
           f"(error-bounded K, escalating to balls); N by branch formula = argument principle = "
           f"certified crossing directions; {len(stats['unresolved'])} unresolved trace(s), "
           f"{stats['unmatched']} unmatched slice crossing(s); between slices: continuation and "
           "near-miss slices (not a proof)")
    res = MassCriticalVelocity(params, e, c.alpha, c.q, digits, N, c.alpha_err / float(c.alpha), rng,
                               c.alpha_err, c.q_err, c.guarantee, complete, how)
    if strict and not complete:
        u = stats["unresolved"]
        where = f" (first at α = {u[0].alpha:.12g}, q = {u[0].q:.6g})" if u else ""
        raise IncompleteResultError(
            f"the onset α = {float(c.alpha):.15g} was found, but the search below it is not complete: "
            f"{len(u)} trace(s) stalled even in ball arithmetic{where}, {stats['unmatched']} slice "
            "crossing(s) unmatched" + ("" if stats["agreed"] else ", counts disagree")
            + "; pass strict=False to get the result marked incomplete", res)
    return res


# ============================================================================ classification
@dataclass(frozen=True)
class Classification(TableMixin):
    """Result of :func:`classify`: "regular" when properties (i)–(iv) of Sec. 5.3 hold.

    ``failed`` lists the properties that fail ("i" … "iv"), ``details`` says where.
    """

    kind: str
    failed: tuple
    details: tuple
    boundaries: tuple

    table_title = "classification (Sec. 5.3)"

    @property
    def regular(self) -> bool:
        return self.kind == "regular"

    def to_records(self):
        rows = [{"property": p, "holds": p not in self.failed,
                 "detail": "; ".join(d for d in self.details if d.startswith(f"({p})"))}
                for p in ("i", "ii", "iii", "iv")]
        return rows


_ASYMPTOTIC_TOP = ("q->0", "eta_M_max", "K->0")


def classify(lines, resonances, *, pcv=()) -> Classification:
    """Regular or irregular instability lines (Sec. 5.3).

    Parameters
    ----------
    lines : InstabilityLines or a sequence of them
        One damping level, or several (property (iii) compares levels).
    resonances : ResonanceTable or sequence of (alpha, kind) / objects with ``alpha``, ``kind``
        The moving-force resonances (:func:`trackstab_exact.critical_velocities`); CVs delimit
        the regions, FCVs are ignored (they have no effect on the lines, Sec. 5.3).
    pcv : sequence of numbers
        Pseudocritical velocities (Table 3) that delimit regions as well.

    Properties (Sec. 5.3): (i) at most one branch in each region between consecutive CV/PCV
    (the last region extends to α → ∞); (ii) no branch crosses a CV or PCV; (iii) branches of
    lower damping lie below those of higher damping and do not cross; (iv) in every region
    but the last both ends of a branch go to infinite ηM (q → 0, or out through the top of the
    window), in the last region the left end goes to infinite ηM and the right end to ηM → 0
    (it leaves the window at its α-end with ηM decreasing).
    """
    levels = [lines] if isinstance(lines, InstabilityLines) else list(lines)
    if not levels or not all(isinstance(L, InstabilityLines) for L in levels):
        raise ValueError("lines must be an InstabilityLines or a non-empty sequence of them")
    bounds = []
    for r in resonances:
        if hasattr(r, "kind"):
            a, kind = r.alpha, r.kind
        else:
            a, kind = r
        if str(kind).upper().startswith("CV") or str(kind).upper() == "PCV":
            bounds.append(float(a))
    bounds += [float(x) for x in pcv]
    bounds = sorted(set(bounds))
    if not bounds:
        raise ValueError("no CV or PCV given: the regions are undefined")
    failed, details = set(), []

    def region(a):
        return int(np.searchsorted(bounds, a))  # 0: left of the first, len(bounds): last region

    last = len(bounds)
    for L in levels:
        eta = float(max(L.params.damping))
        per = {}
        for i, b in enumerate(L.branches):
            ra, rb = region(b.alpha_min), region(b.alpha_max)
            if ra != rb:
                failed.add("ii")
                crossed = [c for c in bounds if b.alpha_min < c < b.alpha_max]
                details.append(f"(ii) η={eta:g}: branch {i} crosses α = "
                               + ", ".join(f"{c:.4g}" for c in crossed))
            r = region(0.5 * (b.alpha_min + b.alpha_max))
            per.setdefault(r, []).append(i)
            # (iv) ends
            e0, e1 = b.ends
            if b.closed:
                failed.add("iv")
                details.append(f"(iv) η={eta:g}: branch {i} is closed")
                continue
            if r == last:
                dec = len(b.eta_M) > 1 and b.eta_M[-1] < b.eta_M[-2]
                right = e1 if b.alpha[-1] >= b.alpha[0] else e0
                left = e0 if b.alpha[-1] >= b.alpha[0] else e1
                if left not in _ASYMPTOTIC_TOP or right != "alpha_max" or not dec:
                    failed.add("iv")
                    details.append(f"(iv) η={eta:g}: branch {i} in the last region ends {b.ends}")
            elif e0 not in _ASYMPTOTIC_TOP or e1 not in _ASYMPTOTIC_TOP:
                failed.add("iv")
                details.append(f"(iv) η={eta:g}: branch {i} ends {b.ends}")
        for r, idx in per.items():
            if len(idx) > 1:
                failed.add("i")
                details.append(f"(i) η={eta:g}: {len(idx)} branches in region {r}")
    # (iii) ordering with damping
    levels_sorted = sorted(levels, key=lambda L: float(max(L.params.damping)), reverse=True)
    for hiL, loL in zip(levels_sorted, levels_sorted[1:]):
        for i, b in enumerate(loL.branches):
            for bh in hiL.branches:
                lo_a, hi_a = max(b.alpha_min, bh.alpha_min), min(b.alpha_max, bh.alpha_max)
                if hi_a <= lo_a or region(0.5 * (lo_a + hi_a)) != region(0.5 * (b.alpha_min + b.alpha_max)):
                    continue
                grid = np.linspace(lo_a, hi_a, 50)[1:-1]
                lo_e = _branch_eta_at(b, grid)
                hi_e = _branch_eta_at(bh, grid)
                ok = np.isfinite(lo_e) & np.isfinite(hi_e)
                if ok.any() and np.any(lo_e[ok] > hi_e[ok] * (1 + 1e-9)):
                    failed.add("iii")
                    details.append(f"(iii) η={float(max(loL.params.damping)):g} branch {i} rises above "
                                   f"η={float(max(hiL.params.damping)):g} in α ∈ [{lo_a:.4g}, {hi_a:.4g}]")
                    break
    kind = "regular" if not failed else "irregular"
    return Classification(kind, tuple(sorted(failed, key=["i", "ii", "iii", "iv"].index)), tuple(details),
                          tuple(bounds))


def _branch_eta_at(b, grid):
    """Lowest ηM of a branch at each α of ``grid`` (NaN where the branch does not reach)."""
    out = np.full(grid.shape, np.nan)
    A, E = b.alpha, b.eta_M
    for i in range(len(A) - 1):
        a0, a1 = A[i], A[i + 1]
        if a0 == a1:
            continue
        lo, hi = min(a0, a1), max(a0, a1)
        m = (grid >= lo) & (grid <= hi)
        if m.any():
            fr = (grid[m] - a0) / (a1 - a0)
            e = np.exp(np.log(E[i]) + fr * (np.log(E[i + 1]) - np.log(E[i])))
            out[m] = np.where(np.isnan(out[m]), e, np.minimum(out[m], e))
    return out

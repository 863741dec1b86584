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
from trackstab_exact._numbers import real_arg, real_range, to_fraction
from trackstab_exact.flexibility import flexibility
from trackstab_exact.params import TrackParams
from trackstab_exact.results import TableMixin

__all__ = [
    "InstabilityPoint",
    "InstabilityPoints",
    "instability_points",
    "singular_frequencies",
]

GRID_FACTOR = 0.15
#: float-mode error level accepted while scanning (points above it go to ball arithmetic)
SCAN_RTOL = 1e-6
_HERMITE_EPS = 4e-3


# ============================================================================ helpers
def _check_params(params) -> TrackParams:
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    if params.eta_p <= 0 or params.eta_b <= 0 or params.eta_f <= 0:
        raise ValueError(
            "params must be damped (eta_p, eta_b, eta_f > 0): K(0, q) has poles on the real p-axis "
            f"otherwise; got damping {tuple(str(d) for d in params.damping)} — use "
            "params.with_damping(eta)")
    return params


def _check_alpha(alpha, name="alpha") -> Fraction:
    a = real_arg(alpha, name, positive=True)
    return a


def _fmpq(f: Fraction):
    return flint.fmpq(f.numerator, f.denominator)


def _arb_to_fraction(x) -> Fraction:
    m, e = x.mid().man_exp()
    m, e = int(m), int(e)
    return Fraction(m * 2 ** e) if e >= 0 else Fraction(m, 2 ** (-e))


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
@functools.lru_cache(maxsize=2048)
def _undamped_disc_roots(params: TrackParams, alpha: Fraction) -> tuple:
    """All complex zeros q of the discriminant in p of the undamped d3(p; q, α) (exact polynomial)."""
    P0 = params.undamped_copy()
    ctx = flint.fmpq_mpoly_ctx.get(("p", "q"), "lex")
    p, q = ctx.gens()
    coeffs = gen.d3(q, _fmpq(alpha), *[_fmpq(v) for v in P0.as_tuple()], I=0)
    d = ctx.from_dict({})
    for k, ck in enumerate(coeffs):
        d = d + ck * p ** k
    disc = d.discriminant("p")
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
    _, facs = num.factor_squarefree()
    old = flint.ctx.prec
    try:
        flint.ctx.prec = 64
        for fac, _mult in facs:
            if fac.degree() < 1:
                continue
            for r, _m in fac.complex_roots():
                roots.append(complex(r.mid()))
    finally:
        flint.ctx.prec = old
    return tuple(roots)


def _double_root_p(P0f, alpha_f, q0):
    """The double root p of the undamped d3(·; q0) (the closest pair of roots, averaged)."""
    c = np.array([complex(x) for x in gen.d3(complex(q0), alpha_f, *P0f, I=1j)])
    while len(c) > 1 and c[-1] == 0:
        c = c[:-1]
    r = np.roots(c[::-1])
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


@functools.lru_cache(maxsize=2048)
def _branch_points_cached(params: TrackParams, alpha: Fraction) -> tuple:
    q0s = _undamped_disc_roots(params, alpha)
    if not q0s:
        return ()
    q0 = np.array(q0s, dtype=complex)
    af = float(alpha)
    P0f = _float_params(params.undamped_copy())
    Pf = _float_params(params)
    # only zeros that can shape K near the positive real axis need the damped position
    near = (q0.real > -0.05 * np.abs(q0) - 1e-9) & (np.abs(q0.imag) < 0.5 * np.abs(q0) + 1e-6)
    out = q0.copy()
    idx = np.nonzero(near)[0]
    if idx.size:
        p0 = np.array([_double_root_p(P0f, af, q0[i]) for i in idx])
        # homotopy in the damping (one step for light damping)
        dmax = float(max(params.damping))
        steps = 1 if dmax <= 1e-3 else int(min(12, 2 + math.ceil(math.log10(dmax / 1e-3) * 4)))
        p, q = p0, q0[idx].copy()
        good = np.ones(idx.size, bool)
        for s in range(1, steps + 1):
            t = s / steps
            Pt = Pf[:6] + tuple(t * x for x in Pf[6:])
            pn, qn, ok = _bp_newton(Pt, af, p, q)
            jump = np.abs(qn - q) > 0.5 * np.abs(q) + 10 * dmax
            good &= ok & ~jump
            p = np.where(good, pn, p)
            q = np.where(good, qn, q)
        out[idx] = np.where(good, q, q0[idx])
    return tuple(complex(z) for z in out)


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
    a = _check_alpha(alpha)
    P0f = _float_params(params.undamped_copy())
    out = []
    for z in _undamped_disc_roots(params, a):
        if z.real > 0 and abs(z.imag) <= 1e-12 * abs(z):
            p = _double_root_p(P0f, float(a), z.real)
            if abs(p.imag) <= 1e-6 * max(1.0, abs(p)):
                out.append(z.real)
    return np.array(sorted(out))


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
    """Points 0 = q_0 < q_1 < … ≥ q_hi with q_{j+1} − q_j ≤ c ρ(q_j) (ρ: distance to the nearest
    branch point), capped at h_cap (default q_hi/40)."""
    h_cap = q_hi / 40 if h_cap is None else h_cap
    b = [complex(z) for z in bps]
    out = [0.0]
    q = 0.0
    while q < q_hi:
        rho = min((abs(q - z) for z in b), default=math.inf)
        h = min(c * rho, h_cap, c * q + h_cap) if rho < math.inf else h_cap
        h = max(h, 4e-16 * max(q, 1e-300), 1e-300)
        q = q + h
        out.append(q)
    return np.array(out)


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
    rel = np.where(np.asarray(info.fallback).ravel(), 1e-13, np.minimum(rel, rtol))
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
    ratio = np.minimum(h / (grid_factor * rho_i), 4.0)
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


def _refine_roots(params, af, scan: _Scan, rtol=SCAN_RTOL, iters=80):
    """Safeguarded Newton on g in every bracket at once; returns root q values (float)."""
    s, sg = scan.samples, scan.signs
    if not scan.brackets:
        return np.zeros(0)
    lo = np.array([s.q[a] for a, b in scan.brackets])
    hi = np.array([s.q[b] for a, b in scan.brackets])
    slo = np.array([sg[a] for a, b in scan.brackets], dtype=float)
    exact = lo == hi
    x = lo.copy()
    # start from the secant of the bracket
    ga = np.array([s.g[a] for a, b in scan.brackets])
    gb = np.array([s.g[b] for a, b in scan.brackets])
    with np.errstate(all="ignore"):
        x = np.where(exact, lo, lo - ga * (hi - lo) / (gb - ga))
    x = np.where(np.isfinite(x) & (x > lo) & (x < hi), x, 0.5 * (lo + hi))
    act = ~exact
    for _ in range(iters):
        ia = np.nonzero(act)[0]
        if ia.size == 0:
            break
        t = _evaluate(params, af, x[ia], rtol)
        g, gp = t.g, t.gp
        sgn = np.sign(g)
        # update brackets
        left = sgn == slo[ia]
        lo[ia] = np.where(left, x[ia], lo[ia])
        hi[ia] = np.where(~left, x[ia], hi[ia])
        with np.errstate(all="ignore"):
            xn = x[ia] - g / gp
        inside = np.isfinite(xn) & (xn > lo[ia]) & (xn < hi[ia])
        xn = np.where(inside, xn, 0.5 * (lo[ia] + hi[ia]))
        step = np.abs(xn - x[ia])
        x[ia] = xn
        done = (sgn == 0) | (step <= 2e-16 * x[ia]) | ((hi[ia] - lo[ia]) <= 4e-16 * x[ia])
        act[ia[done]] = False
    return x


# ============================================================================ public: points
def _mpf_from_arb(x):
    m, e = x.mid().man_exp()
    return mpmath.ldexp(mpmath.mpf(int(m)), int(e))


def _mpc_from_acb(z):
    return mpmath.mpc(_mpf_from_arb(z.real), _mpf_from_arb(z.imag))


def _bits(digits: int) -> int:
    return int(math.ceil(digits * math.log2(10))) + 16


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

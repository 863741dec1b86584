"""Green's-function method (Sec. 4 of the paper, Eqs. 72–117, Appendix A).

Two things live here: the **D-decomposition** stability verdict (Sec. 4.1, Figs. 3, 4, 20) and
the **time response with a contact spring** (Sec. 4.2, Figs. 21, 22).  Both are built from the
generated coefficients h_j(α, q̄), r_j(α, q̄) of H(λ) = Σ h_j λ^(8−j) and R(λ) = Σ r_j λ^(4−j)
(Eqs. 87, 90, Appendix A) — *not* from :func:`trackstab_exact.equivalent_flexibility.flexibility` — so that
they are an independent route to the results of the semi-analytical method.

The Green's sum and its relation to K
-------------------------------------
λ = D_ξ is the ξ-derivative, so λ = i p for the Fourier variable p (∂/∂ξ → ip), and the
generated identity H(λ = ip; q̄ = iq) = d3(p; q), R(λ = ip; q̄ = iq) = d2(p; q) holds.  Hence
p = −iλ and **Re λ > 0 ⇔ Im p < 0** (the lower half p-plane).  The Green's function of H
(Eq. 96) decaying at ξ → ±∞ is

    g(ξ) = −Σ_{Re λ_i > 0} e^{λ_i ξ}/H'(λ_i)   (ξ < 0),      g(ξ) = Σ_{Re λ_i < 0} e^{λ_i ξ}/H'(λ_i)   (ξ > 0),

and with H'(λ_i) = h0 Π_{k≠i}(λ_i − λ_k) = −h0 Π_{k≠i}(λ_k − λ_i) (seven factors) this is the
paper's G_H^- with its printed sign.  Define the **Green's sum**

    S(α, q̄) = Σ_{Re λ_i > 0} R(λ_i)/H'(λ_i) = −(1/h0) Σ_{i=1}^{n} R(λ_i) / Π_{k≠i}(λ_k − λ_i).

Then (R g)(0) = −S, the frequency-domain Green's function of the beam at the mass (Eq. 112) is
G_w(0, 0, iq) = −S, and closing the p-integral of Eq. 37 in the lower half plane,

    K(0, q) = −2πi Σ_{Im p_k < 0} d2(p_k)/d3'(p_k) = −2π S(α, q̄ = iq),   i.e.   G_w(0, 0, iq) = K(0, q)/(2π).

The characteristic equation 1 + 4 ηM q̄² (R g)(0) = 0 (Eqs. 92–95) is Z(α, q̄) = 1 with

    Z(α, q̄) = 4 ηM q̄² S(α, q̄) = −(4 ηM q̄²/h0) Σ_{i=1}^{n} R(λ_i)/Π_{k≠i}(λ_k − λ_i)     (Eq. 98),

(the extraction of the paper lost the leading minus of Eq. 98), and therefore, exactly,

    **Z(α, q̄ = iq) = 2 ηM q² K(0, q)/π**   (and Z(α, −iq) = conj Z(α, iq) for real q),

so Z = 1 is the semi-analytical characteristic equation π − 2 ηM q² K(0, q) = 0.  With a linear
contact spring κc between mass and beam the characteristic equation becomes
1 − Z(α, q̄) + ηM q̄²/κc = 0, i.e. Z_c = Z − ηM q̄²/κc = 1 (on q̄ = iq: Z_c = Z + ηM q²/κc).

Time domain (Eqs. 99–117)
-------------------------
The mass and the beam are joined by a spring that can only push (Heaviside contact):
(ηM/2) z̃'' = ηC − η̃Pc, η̃Pc = (κc/2)(z̃ − w̃(0, τ)) H(z̃ − w̃(0, τ)), w̃(0, τ) = 8 ∫ g_w(τ − ς)
η̃Pc(ς) dς, g_w(τ) = (1/2π) ∫ G_w(0, 0, iq) e^{iqτ} dq, g_z(τ) = 2τ/ηM.  The spring is
compressed when the mass is *below* the beam (downward displacements positive), so it pushes
when z̃ > w̃; the "(w̃ − z̃) H(w̃ − z̃)" of Eqs. 103, 107, 117 as read has the wrong sign (with it
the static contact would be an anti-spring; docs/errata.md, entry 1).

The literal scheme of Eqs. 114–117 (g_w and η̃Pc linear per step) is only conditionally
stable: near τ = 0, g_w ≈ √τ/(4√π), and once the contact spring is stiff compared with the
beam's compliance over one step (κc ≳ C Δτ^(−3/2)) the step recursion amplifies every step.
At the paper's κc = 9425.049 and Δτ = 0.0258 it diverges with a linear spring (so does the
exact product integration with the same linear force); with the Heaviside contact the growing
sawtooth is clipped into spurious loss of contact ('chatter').  The spring-on-beam mode q̄ ≈ (κc/2)^(2/3) e^{±2πi/3}
(period ≈ Δτ there) is not resolved.  The default discretization is therefore Lubich's
convolution quadrature on BDF2 for the beam (and BDF2 for the mass), which is A-stable for
this passive coupling at any κc and Δτ and second-order accurate; Eqs. 114–117 remain available
(``weights="paper"`` / ``"exact"``).  See :func:`green_kernel` and :func:`green_time_series`.

Float and precision paths
-------------------------
:func:`green_sum`, :func:`green_flexibility` and :func:`z_function` take ``digits=None``
(numpy, vectorized) or an int (python-flint balls, certified digits).  The float path estimates its own error (root errors from the rounding level of H, the margin of
each root from the imaginary axis, cancellation in the sum) and recomputes doubtful points in
precision mode.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field
from fractions import Fraction

import flint
import numpy as np

from trackstab_exact import polynomials as gen
from trackstab_exact._numbers import GaussianRational, shown, to_acb, to_arb, to_complex_fraction, to_fraction
from trackstab_exact.equivalent_flexibility import working_precision  # a utility only: Z is computed from h_j, r_j, not from K
from trackstab_exact.guards import AccuracyWarning, require_damped, require_static_stability
from trackstab_exact.params import TrackParams, _short
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import TableMixin

__all__ = [
    "green_sum",
    "green_flexibility",
    "z_function",
    "d_decomposition",
    "DDecomposition",
    "characteristic_root",
    "contact_growth_rates",
    "green_stability_limit",
    "StabilityLimit",
    "GrowthRateTable",
    "green_kernel",
    "GreenKernel",
    "green_time_series",
    "GreenTimeSeries",
]

_EPS = float(np.finfo(float).eps)
_LOG2_10 = math.log2(10)


# =============================================================================== arguments
def _check_params(params) -> TrackParams:
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    return require_static_stability(params)


_check_damped = require_damped


#: largest α of the D-decomposition: its adaptive sampling of Z(α, iq) grows steeply with α
#: (0.7 s at α = 5, 1.5 s at 10, 46 s at 14 for Case 4 at damping 1e-6), so beyond it the
#: function refuses rather than run unbounded; stability(...) (argument principle on K) covers
#: the instability analysis up to its own limit.
D_DECOMPOSITION_ALPHA_MAX = 10


def _alpha_exact(alpha, limit=None) -> Fraction:
    a = to_fraction(alpha, "alpha")
    if a <= 0:
        raise ValueError(f"alpha must be > 0 (a moving mass), got {shown(alpha)}")
    if limit is not None and a > limit:
        raise ValueError(f"alpha = {float(a):g} is above α ≤ {limit}, the range in which the "
                         "D-decomposition answers in bounded time; use stability(params, alpha, "
                         "eta_M) (argument principle on K) for the verdict")
    return a


def _positive(x, name) -> Fraction:
    f = to_fraction(x, name)
    if f <= 0:
        raise ValueError(f"{name} must be > 0, got {shown(x)}")
    return f


def _kappa_c(kappa_c):
    if kappa_c is None:
        return None
    return _positive(kappa_c, "kappa_c")


def _check_digits(digits):
    if digits is None:
        return None
    if isinstance(digits, bool) or not isinstance(digits, (int, np.integer)) or digits < 1:
        raise ValueError(f"digits must be a positive int or None, got {digits!r}")
    return int(digits)


def _as_complex_array(x, name) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=complex)
    except (TypeError, ValueError):
        a = np.asarray([complex(to_complex_fraction(v, name)) for v in np.ravel(x)],
                       dtype=complex).reshape(np.shape(x))
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    return a


_workprec = working_precision  # one context manager for flint precision (flexibility module)


# =============================================================================== coefficient tables
class _QPoly:
    """Exact polynomial in q̄ (list of Fractions, ascending): the number type that turns the
    generated h_j(α, q̄), r_j(α, q̄) into coefficient tables (no formula is typed here)."""

    __slots__ = ("c",)

    def __init__(self, c):
        self.c = list(c)

    @staticmethod
    def _co(x):
        return x if isinstance(x, _QPoly) else _QPoly([x])

    def __add__(self, o):
        o = self._co(o)
        n = max(len(self.c), len(o.c))
        a = self.c + [0] * (n - len(self.c))
        b = o.c + [0] * (n - len(o.c))
        return _QPoly([x + y for x, y in zip(a, b)])

    __radd__ = __add__

    def __neg__(self):
        return _QPoly([-x for x in self.c])

    def __sub__(self, o):
        return self + (-self._co(o))

    def __rsub__(self, o):
        return self._co(o) + (-self)

    def __mul__(self, o):
        o = self._co(o)
        out = [0] * (len(self.c) + len(o.c) - 1)
        for i, x in enumerate(self.c):
            if x:
                for j, y in enumerate(o.c):
                    out[i + j] += x * y
        return _QPoly(out)

    __rmul__ = __mul__

    def __pow__(self, k):
        out = _QPoly([1])
        for _ in range(int(k)):
            out = out * self
        return out


def _table(entries) -> np.ndarray:
    """(number of polynomials, degree+1) float table, descending powers of q̄ per row."""
    polys = [e.c if isinstance(e, _QPoly) else [e] for e in entries]
    d = max(len(p) for p in polys)
    T = np.zeros((len(polys), d))
    for i, p in enumerate(polys):
        for k, v in enumerate(p):
            T[i, d - 1 - k] = float(v)
    return T


@dataclass(frozen=True)
class _Model:
    """h_j(α, q̄) and r_j(α, q̄) as exact polynomials in q̄ (float tables), for one (params, α)."""

    H: np.ndarray        # (n+1, dq+1): row j = coefficients of h_j in q̄ (descending)
    dH: np.ndarray       # ∂/∂q̄ of the rows of H
    R: np.ndarray        # (5, dr+1)
    degree: int          # degree of H in λ (8, or 7 where μb α² = ηs)

    @staticmethod
    def _evalq(T, qbar):
        out = np.empty((qbar.shape[0], T.shape[0]), dtype=complex)
        out[:] = T[:, 0]
        for k in range(1, T.shape[1]):
            out *= qbar[:, None]
            out += T[:, k]
        return out

    def h(self, qbar):
        return self._evalq(self.H, qbar)

    def h_q(self, qbar):
        return self._evalq(self.dH, qbar)

    def r(self, qbar):
        return self._evalq(self.R, qbar)


@functools.lru_cache(maxsize=64)
def _model(params: TrackParams, alpha: Fraction) -> _Model:
    x = _QPoly([Fraction(0), Fraction(1)])
    hh = gen.h(alpha, x, *params.as_tuple())
    rr = gen.r(alpha, x, *params.as_tuple())
    degree = 8
    if _is_zero(hh[0]):
        hh = hh[1:]
        degree = 7
        if _is_zero(hh[0]):
            raise ValueError("the degree of H in λ dropped by two (alpha too small?)")
    H = _table(hh)
    dcols = H.shape[1] - 1
    dH = H[:, :-1] * np.arange(dcols, 0, -1)[None, :] if dcols > 0 else np.zeros((H.shape[0], 1))
    return _Model(H=H, dH=dH, R=_table(rr), degree=degree)


def _is_zero(e) -> bool:
    if isinstance(e, _QPoly):
        return all(v == 0 for v in e.c)
    return e == 0


# =============================================================================== float core
def _horner(c: np.ndarray, z: np.ndarray):
    """p(z), p'(z) for coefficient rows c (N, n+1) (descending) at z (N, m)."""
    p = np.repeat(c[:, :1], z.shape[1], axis=1)
    dp = np.zeros_like(z)
    for j in range(1, c.shape[1]):
        dp *= z
        dp += p
        p *= z
        p += c[:, j:j + 1]
    return p, dp


def _horner2(c: np.ndarray, z: np.ndarray):
    """p, p', p'' at z."""
    p = np.repeat(c[:, :1], z.shape[1], axis=1)
    dp = np.zeros_like(z)
    d2p = np.zeros_like(z)
    for j in range(1, c.shape[1]):
        d2p = d2p * z + 2 * dp
        dp = dp * z + p
        p = p * z + c[:, j:j + 1]
    return p, dp, d2p


def _eig_roots(c: np.ndarray) -> np.ndarray:
    """Roots of each row polynomial by companion eigenvalues (LAPACK, balanced)."""
    n = c.shape[1] - 1
    cm = c[:, 1:] / c[:, :1]
    C = np.zeros((c.shape[0], n, n), dtype=complex)
    C[:, 0, :] = -cm
    idx = np.arange(n - 1)
    C[:, idx + 1, idx] = 1.0
    return np.linalg.eigvals(C)


def _newton(c: np.ndarray, z: np.ndarray, maxit: int):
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
        p, dp = _horner(c[active], za)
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


def _roots_batch(c: np.ndarray, coarse: int = 16):
    """All roots of the row polynomials c (N, n+1), and the size of the last Newton step.

    Companion eigenvalues on every ``coarse``-th row (the rows are points along a path, so
    neighbours are close), seeded vectorized Newton on the others, and a check that each row's
    roots converged, are distinct and satisfy Vieta's first and last relations; failing rows
    are redone with eigenvalues.  (Batched eigenvalues cost ~50 µs a row, a Newton step ~1 µs.)
    """
    N, n = c.shape[0], c.shape[1] - 1
    if N <= 4 * coarse or coarse <= 1:
        z = _eig_roots(c)
        z, _, last = _newton(c, z, 4)
        return z, last
    idx = np.arange(0, N, coarse)
    z0 = _eig_roots(c[idx])
    near = np.minimum(np.rint(np.arange(N) / coarse).astype(int), len(idx) - 1)
    z = z0[near]
    z, ok, last = _newton(c, z, 16)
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
        zb = _eig_roots(c[bad])
        zb, _, lb = _newton(c[bad], zb, 4)
        z[bad] = zb
        last[bad] = lb
    return z, last


def _sum_float_core(model: _Model, qbar: np.ndarray, *, coarse: int = 16, full: bool = False):
    """S(α, q̄) = Σ_{Re λ>0} R(λ)/H'(λ) vectorized, with an a-posteriori error estimate.

    Returns (S, rel_err, margin, lam) (and the terms R/H' of every root if ``full``).  The error
    model: a root is known to δλ = 2ε Σ|h_j||λ|^(8−j)/|H'(λ)| (or the last Newton step, if
    larger), propagated through R/H'; a root whose side is uncertain (|Re λ| < 100 δλ) adds its
    whole term |R/H'|, since it might belong to the other side.  (Far out, the roots near
    λ ≈ iq/α of the foundation layers are barely off the axis and their side is uncertain in
    float, but their terms are tiny: this keeps such points in float.)  Calibrated against ball
    arithmetic the estimate is pessimistic by about 10–100×.  ``margin`` is the smallest
    |Re λ|/δλ over the roots whose terms are not negligible.
    """
    h = model.h(qbar)
    r = model.r(qbar)
    lam, last = _roots_batch(h, coarse)
    Hv, dH, d2H = _horner2(h, lam)
    Rv, dR = _horner(r, lam)
    with np.errstate(all="ignore"):
        terms = Rv / dH
        habs, _ = _horner(np.abs(h), np.abs(lam))
        dlam = np.maximum(2 * _EPS * habs / np.abs(dH), last)
        margin = np.abs(lam.real) / dlam
        tsens = (np.abs(dR) + np.abs(Rv) * np.abs(d2H / dH)) / np.abs(dH) * dlam
    right = lam.real > 0
    S = np.where(right, terms, 0).sum(axis=1)
    aS = np.abs(S)
    at = np.abs(terms)
    unsure = ~(margin >= 100)
    with np.errstate(all="ignore"):
        e = np.where(right, at * 8 * _EPS + tsens, 0) + np.where(unsure, at, 0)
        err = e.sum(axis=1) / aS
        relevant = at > 1e-13 * aS[:, None]
    err = np.where(np.isfinite(err), err, np.inf)
    mm = np.where(relevant, margin, np.inf).min(axis=1)
    if full:
        return S, err, mm, lam, terms
    return S, err, mm, lam


# =============================================================================== precision core
def _bits(digits: int) -> int:
    return int(math.ceil(digits * _LOG2_10)) + 2


def _sum_acb(params: TrackParams, alpha: Fraction, qbar: GaussianRational, digits: int,
             maxprec: int = 4096):
    """S(α, q̄) as an acb ball with ``digits`` correct significant digits (or ValueError).

    Roots of H isolated by python-flint (``acb_poly.roots``), each root's side of the
    imaginary axis decided rigorously, R/H' summed in ball arithmetic; the precision doubles
    until the result's radius meets the target.
    """
    target = _bits(digits)
    prec = max(64, target + 30)
    last = None
    while prec <= maxprec:
        with _workprec(prec):
            Pa = params.as_tuple(to_arb)
            al = to_arb(alpha)
            qb = to_acb(qbar)
            hh = [flint.acb(x) for x in gen.h(al, qb, *Pa)]
            if alpha * alpha * params.mu_b == params.eta_s:
                hh = hh[1:]
            Hp = flint.acb_poly(list(reversed(hh)))
            Rp = flint.acb_poly(list(reversed([flint.acb(x) for x in gen.r(al, qb, *Pa)])))
            dH = Hp.derivative()
            cf = [complex(c.mid()) for c in hh]
            bound = max([1.0] + [2 * abs(cf[j] / cf[0]) ** (1.0 / j) for j in range(1, len(cf)) if cf[j]])
            # root radius tied to the working precision, so that raising it sharpens the roots
            tol = flint.arb(2) ** (-max(target + 16, (3 * prec) // 4)) * flint.arb(bound)
            try:
                lams = Hp.roots(tol=tol, maxprec=4 * prec)
            except ValueError as e:
                last = e
                prec *= 2
                continue
            s = flint.acb(0)
            undecided = False
            for lam in lams:
                if lam.real > 0:
                    s += Rp(lam) / dH(lam)
                elif not lam.real < 0:
                    undecided = True
                    break
            if undecided:
                last = ValueError("a root of H lies on the imaginary axis within its enclosure")
                prec *= 2
                continue
            if s.is_finite() and s.rel_accuracy_bits() >= target:
                return s
            last = ValueError(f"result not accurate to {digits} digits at {prec} bits")
            prec *= 2
    raise ValueError(f"Green's sum at q̄ = {complex(qbar)}: {last} (maxprec {maxprec} bits reached; "
                     "a root of H on the imaginary axis means Z is undefined there — add damping)")


def _fallback(params, a_ex, qbar, S, err, tol):
    """Recompute in ball arithmetic the points whose error estimate exceeds ``tol`` (array/scalar)."""
    bad = ~(err <= tol)
    if bad.any():
        tmin = float(np.min(np.broadcast_to(tol, err.shape)[bad]))
        fd = max(4, int(math.ceil(-math.log10(max(tmin, 1e-30)))) + 3)
        for i in np.nonzero(bad)[0]:
            S[i] = complex(_sum_acb(params, a_ex, to_complex_fraction(complex(qbar[i]), "qbar"), fd))
            err[i] = 10.0 ** (-fd)
    return S, err


def _sum_float(params: TrackParams, a_ex: Fraction, qbar: np.ndarray, rtol: float, *, coarse: int = 16,
               return_roots: bool = False):
    """Float S with the precision fallback for doubtful points (1-D qbar)."""
    model = _model(params, a_ex)
    S, err, margin, lam, terms = _sum_float_core(model, qbar, coarse=coarse, full=True)
    S, err = _fallback(params, a_ex, qbar, S, err, rtol)
    if return_roots:
        return S, err, lam, terms
    return S, err


# =============================================================================== public: S, K, Z
def green_sum(params, alpha, qbar, *, digits=None, rtol=1e-10, return_error=False):
    """The Green's sum S(α, q̄) = Σ_{Re λ_i > 0} R(λ_i)/H'(λ_i) (Eqs. 96–98, 112).

    λ_i are the roots of H(λ) = Σ h_j(α, q̄) λ^(8−j) (Eq. 87), R(λ) = Σ r_j(α, q̄) λ^(4−j)
    (Eq. 90).  G_w(0, 0, iq) = −S(α, iq) = K(0, q)/(2π) and Z = 4 ηM q̄² S.

    Parameters
    ----------
    params : TrackParams
    alpha : number, > 0 (floats are read through their shortest repr)
    qbar : number or array (complex)
        Laplace variable q̄ = iq (time factor e^{q̄ τ}); Re q̄ > 0 is the unstable side.  Arrays
        are best passed as points along a path (neighbours seed each other's root finding).
    digits : int or None
        None: float mode (numpy complex); int: python-flint ``acb`` (a list for arrays) with that
        many correct significant digits.
    rtol : float
        Float mode: points whose error estimate exceeds ``rtol`` (or whose roots are too close to
        the imaginary axis to tell their side) are recomputed in precision mode.
    return_error : bool
        Float mode: also return the estimated relative error per point.
    """
    params = _check_params(params)
    digits = _check_digits(digits)
    a = _alpha_exact(alpha)
    if digits is not None:
        if np.ndim(qbar) == 0:
            return _sum_acb(params, a, to_complex_fraction(qbar, "qbar"), digits)
        return [_sum_acb(params, a, to_complex_fraction(x, "qbar"), digits) for x in np.ravel(qbar)]
    rtol = float(rtol)
    if not 0 < rtol < 1:
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    qb = _as_complex_array(qbar, "qbar")
    shape = qb.shape
    S, err = _sum_float(params, a, qb.ravel(), rtol)
    if np.ndim(qbar) == 0:
        return (complex(S[0]), float(err[0])) if return_error else complex(S[0])
    S = S.reshape(shape)
    return (S, err.reshape(shape)) if return_error else S


def green_flexibility(params, alpha, q, *, digits=None, rtol=1e-10):
    """K(0, q) by the D-decomposition route: K(0, q) = −2π S(α, q̄ = iq) = 2π G_w(0, 0, iq).

    An independent computation of the equivalent flexibility of Eq. 37 (roots λ of H in the
    right half λ-plane instead of the residues of d2/d3 in the upper half p-plane).  ``q`` may be
    complex (the inverse-Laplace contour has Im q < 0).  Float or precision mode as
    :func:`green_sum`.
    """
    if digits is not None:
        digits = _check_digits(digits)
        if np.ndim(q) == 0:
            qq = to_complex_fraction(q, "q")
            s = green_sum(params, alpha, GaussianRational(-qq.im, qq.re), digits=digits + 1)
            with _workprec(_bits(digits) + 20):
                return -2 * flint.arb.pi() * s
        return [green_flexibility(params, alpha, x, digits=digits) for x in np.ravel(q)]
    qa = _as_complex_array(q, "q")
    S = green_sum(params, alpha, 1j * qa, rtol=rtol)
    return -2 * np.pi * S


def z_function(params, alpha, qbar, eta_M, *, kappa_c=None, digits=None, rtol=1e-10):
    """Z(α, q̄) of Eq. 98 (sign restored): Z = 4 ηM q̄² S(α, q̄) = −(4ηM q̄²/h0) Σ R(λ_i)/Π(λ_k − λ_i).

    On q̄ = iq (real q), Z(α, iq) = 2 ηM q² K(0, q)/π exactly.  With ``kappa_c`` the contact
    spring's term is included: Z_c = Z − ηM q̄²/κc (the characteristic equation stays Z_c = 1).
    Float mode returns numpy complex; ``digits=int`` an acb ball (list for arrays).
    """
    eta_M_f = _positive(eta_M, "eta_M")
    kc = _kappa_c(kappa_c)
    if digits is not None:
        digits = _check_digits(digits)
        if np.ndim(qbar) != 0:
            return [z_function(params, alpha, x, eta_M, kappa_c=kappa_c, digits=digits) for x in np.ravel(qbar)]
        qq = to_complex_fraction(qbar, "qbar")
        s = green_sum(params, alpha, qq, digits=digits + 2)
        with _workprec(_bits(digits) + 30):
            qb = to_acb(qq)
            z = 4 * to_arb(eta_M_f) * qb * qb * s
            if kc is not None:
                z -= to_arb(eta_M_f) * qb * qb / to_arb(kc)
        return z
    qb = _as_complex_array(qbar, "qbar")
    S = green_sum(params, alpha, qb, rtol=rtol)
    z = 4 * float(eta_M_f) * qb * qb * S
    if kc is not None:
        z = z - float(eta_M_f) * qb * qb / float(kc)
    return z


# =============================================================================== D-decomposition
def _width_estimate(model: _Model, q: np.ndarray, lam: np.ndarray, terms=None, S=None) -> np.ndarray:
    """Local feature width of Z(α, iq) in q.

    Z(α, iq) has narrow features where a root of H from the right half λ-plane and one from
    the left half pinch the imaginary axis (a nearly undamped wave of the track; the feature is
    about as wide as the damping, and both roots' terms R/H' grow like the inverse of their
    distance).  Roots on the same side may approach each other freely (their terms in S combine
    into a symmetric, analytic function).  The estimate is the minimum over right roots i and
    left roots k of |λ_i − λ_k| / (|dλ_i/dq| + |dλ_k/dq|), with |dλ/dq| = |H_q̄(λ)/H_λ(λ)|
    (exact derivative of the h_j in q̄); pairs whose terms are both below 1e-6 |S| cannot move
    Z visibly and are skipped (given ``terms`` and ``S``) — far out in q the foundation roots
    near λ ≈ iq/α have terms ~1e-9 |S| and float positions too rough to estimate a width; where
    the curve comes close to (1, 0) the |ΔZ| < 0.2 |1 − Z| rule resolves it anyway.
    """
    qb = 1j * q
    h = model.h(qb)
    hq = model.h_q(qb)
    Hq, _ = _horner(hq, lam)
    _, Hl = _horner(h, lam)
    with np.errstate(all="ignore"):
        dl = np.abs(Hq / Hl)
        right = lam.real > 0
        pair = right[:, :, None] & ~right[:, None, :]
        if terms is not None:
            big = np.abs(terms) >= 1e-6 * np.abs(S)[:, None]
            pair &= big[:, :, None] | big[:, None, :]
        dist = np.abs(lam[:, :, None] - lam[:, None, :])
        w = dist / (dl[:, :, None] + dl[:, None, :])
    w = np.where(pair & np.isfinite(w), w, np.inf)
    return w.min(axis=(1, 2))


def _wrap(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


@dataclass(frozen=True)
class DDecomposition(TableMixin):
    """Result of :func:`d_decomposition` (Sec. 4.1, Figs. 3, 4, 20).

    Attributes
    ----------
    q, z : arrays
        Adaptive samples q ≥ 0 (ascending, q[0] = 0) and Z_c(α, iq) there (Z_c = Z without a
        contact spring).  The other half of the curve, Z(α, −iq) = conj Z(α, iq), is in
        :attr:`curve`.
    zeta, z_shifted :
        Z_c(α, ζ + iq) at the same q for a small ζ > 0: the curve drawn inside the unstable
        side (the paper's second curve in Figs. 3, 4, 20).
    unstable_roots : int
        Number of roots of Z_c(α, q̄) = 1 with Re q̄ > 0, i.e. Im q < 0 (growth e^{iqτ}).
    phase_inf : float
        Unwrapped arg(1 − Z_c(α, iq)) continued from q = 0 to q = ∞.
    closest_q, closest_distance : float
        Where the curve passes nearest to the point (1, 0), and that distance.
    asymptotic_ratio : complex
        (1 − Z_c)/(C (iq)^β) at the last sample (→ 1; see the Notes of :func:`d_decomposition`).
    """

    params: TrackParams
    alpha: Fraction
    eta_M: Fraction
    kappa_c: Fraction | None
    q: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    zeta: float
    z_shifted: np.ndarray = field(repr=False)
    unstable_roots: int
    phase_inf: float
    q_tail: float
    closest_q: float
    closest_distance: float
    asymptotic_ratio: complex

    table_title = "D-decomposition (Eq. 98): roots of Z(α, q̄) = 1 with Re q̄ > 0"

    @property
    def stable(self) -> bool:
        return self.unstable_roots == 0

    @property
    def curve(self):
        """(q, Z) over −Q ≤ q ≤ Q: the closed D-decomposition curve Z(α, ±iq)."""
        q = np.concatenate([-self.q[:0:-1], self.q])
        z = np.concatenate([np.conj(self.z[:0:-1]), self.z])
        return q, z

    def to_records(self) -> list[dict]:
        return [{
            "alpha": float(self.alpha), "eta_M": float(self.eta_M),
            "kappa_c": "rigid" if self.kappa_c is None else float(self.kappa_c),
            "unstable_roots": self.unstable_roots, "stable": self.stable,
            "closest_q": self.closest_q, "closest_distance": self.closest_distance,
            "samples": int(self.q.size), "q_tail": self.q_tail,
        }]


def _zc_samples(params, a_ex, model, q, eta_M, kc, rtol=1e-10):
    """Z_c(α, iq) and the local feature width for real q ≥ 0.

    Float first; a point is recomputed in ball arithmetic only if its error estimate exceeds
    max(rtol, 1e-3 |1 − Z|/|Z|): the verdict needs Z accurately only where the curve comes
    near the point (1, 0) (far out in q, |1 − Z| ≈ |Z| is large and 1e-3 is plenty).
    """
    qb = 1j * q
    S, err, _, lam, terms = _sum_float_core(model, qb, full=True)
    z = 4 * eta_M * qb * qb * S
    if kc is not None:
        z = z - eta_M * qb * qb / kc
    with np.errstate(all="ignore"):
        tol = np.maximum(rtol, 1e-3 * np.abs(1 - z) / np.abs(z))
    tol = np.where(np.isfinite(tol), tol, rtol)
    if np.any(~(err <= tol)):
        S, err = _fallback(params, a_ex, qb, S, err, tol)
        z = 4 * eta_M * qb * qb * S
        if kc is not None:
            z = z - eta_M * qb * qb / kc
    return z, _width_estimate(model, q, lam, terms, S)


def d_decomposition(params, alpha, eta_M, *, kappa_c=None, q_max=None, zeta=None,
                    max_points: int = 400_000, rtol: float = 1e-9, progress=None) -> DDecomposition:
    """D-decomposition of the moving mass (Sec. 4.1): the curve Z(α, ±iq) and the verdict.

    Parameters
    ----------
    params : TrackParams (damped)
    alpha : number > 0;  eta_M : number > 0 (ηM = Mχ/m)
    kappa_c : number or None
        Contact-spring stiffness κc (Eq. 104); None is the rigid contact of the semi-analytical
        method.
    q_max : float or None
        Upper end of the sampled range; None chooses it from the track's frequencies and
        extends it until the asymptotic regime is reached.
    zeta : float or None
        Shift of the second, 'unstable-side' curve Z(α, ζ + iq) (default: such that it passes
        about half the closest distance from the first one near the point (1, 0)).
    max_points : cap on the number of samples (ValueError beyond).
    rtol : relative accuracy of Z at the samples (float path; doubtful points are recomputed in
        ball arithmetic).
    progress : tqdm bar over the samples (None: the session default, :mod:`trackstab_exact.progress`).

    Returns
    -------
    DDecomposition
        ``.stable``, ``.unstable_roots``, the sampled curve and the plot data
        (:func:`trackstab_exact.plotting.plot_d_decomposition`).

    Notes
    -----
    **Counting.**  f(q̄) = 1 − Z_c(α, q̄) is analytic in Re q̄ > 0 (the damped beam alone has no
    growing free waves, so no root λ of H crosses the imaginary axis there) and its zeros there
    are the unstable roots.  The argument principle on the boundary of the right half plane —
    the imaginary axis q̄ = iq run from q = +∞ to −∞, then the half circle at infinity — counts
    them: N = (Δ_axis arg f + Δ_arc arg f)/(2π).

    * **q → 0.**  Z_c(α, 0) = 0 (the factor q̄²; S is finite for a damped model), so f(0) = 1
      and the phase φ(q) = arg f(iq) starts at 0.  By the symmetry Z(α, −iq) = conj Z(α, iq),
      φ(−q) = −φ(q) and Δ_axis = −2 φ(+∞): only q ≥ 0 is sampled.
    * **|q| → ∞.**  K(0, q) → π/(4 q̄^{3/2}) (the beam term p⁴ + 4q̄² dominates d3/d2), so
      Z → −(ηM/2) q̄^{1/2} and f ~ C q̄^β with C = ηM/2, β = 1/2; with a contact spring the term
      ηM q̄²/κc takes over (C = ηM/κc, β = 2).  The arc then contributes βπ and φ(+∞) =
      βπ/2 + 2πm, so **N = −2m** with m = (φ(∞) − βπ/2)/(2π).  (N is even: a real root q̄ > 0
      comes with a second one, since f(0) > 0 and f(+∞) > 0.)  The samples are extended in q
      until |f/(C (iq)^β) − 1| < 0.3 at the last three; φ(∞) is the last unwrapped phase plus the
      wrapped difference to βπ/2.
    * **In between** the samples are adaptive: every interval is shorter than a third of the
      local feature width (:func:`_width_estimate`: narrow features are about as wide as the
      damping) and |ΔZ| < 0.2 |1 − Z| across it, so every phase increment is resolved and no
      chord passes on the wrong side of the point 1.

    The verdict is correct when these resolution conditions hold.
    """
    params = _check_params(params)
    _check_damped(params, "d_decomposition")
    a_ex = _alpha_exact(alpha, D_DECOMPOSITION_ALPHA_MAX)
    eM = _positive(eta_M, "eta_M")
    kc = _kappa_c(kappa_c)
    model = _model(params, a_ex)
    al = float(a_ex)
    eMf = float(eM)
    kcf = None if kc is None else float(kc)
    eta_max = float(max(params.damping))
    if zeta is not None:
        zeta = float(to_fraction(zeta, "zeta"))
        if zeta <= 0:
            raise ValueError(f"zeta must be > 0, got {zeta}")
    # frequency scale of the track: local natural frequencies and the beam's cut-on
    om2 = [float((params.kappa_p + params.kappa_b) / params.mu_s), float((params.kappa_b + 1) / params.mu_b),
           float(params.kappa_p), 1.0]
    q_scale = math.sqrt(max(om2)) * (1 + al) + 1.0
    q_hi = 20.0 * q_scale if q_max is None else float(_positive(q_max, "q_max"))
    q_dense = min(4.0 * q_scale, q_hi)
    base = np.linspace(0.0, q_dense, 801)
    if q_hi > q_dense:
        base = np.concatenate([base, np.geomspace(q_dense, q_hi, 200)[1:]])
    beta = 0.5 if kc is None else 2.0

    def asym(qq):
        qb = 1j * np.asarray(qq)
        if kc is None:
            return (eMf / 2) * np.sqrt(qb)
        return eMf * qb * qb / kcf

    from tqdm import tqdm
    bar = tqdm(desc="D-decomposition", unit="pt", disable=not _resolve_progress(progress), leave=False)
    q = np.unique(base)
    z, wid = _zc_samples(params, a_ex, model, q, eMf, kcf, rtol)
    bar.update(q.size)
    for _round in range(400):
        if q_max is None:
            rat = (1 - z[-3:]) / asym(q[-3:])
            if not np.all(np.abs(rat - 1) < 0.3):
                if q[-1] > 1e7:
                    raise ValueError("d_decomposition: no asymptotic regime of Z up to q = 1e7")
                new = np.geomspace(q[-1], 4 * q[-1], 40)[1:]
                zn, wn = _zc_samples(params, a_ex, model, new, eMf, kcf, rtol)
                q = np.concatenate([q, new])
                z = np.concatenate([z, zn])
                wid = np.concatenate([wid, wn])
                bar.update(new.size)
                continue
        dqs = np.diff(q)
        w_int = np.minimum(wid[:-1], wid[1:])
        dist = np.minimum(np.abs(1 - z[:-1]), np.abs(1 - z[1:]))
        need = (dqs > w_int / 3) | (np.abs(np.diff(z)) > 0.2 * dist)
        need &= dqs > 1e-13 * np.maximum(1.0, q[1:])
        if not need.any():
            break
        mids = 0.5 * (q[:-1][need] + q[1:][need])
        if q.size + mids.size > max_points:
            raise ValueError(f"d_decomposition: more than max_points={max_points} samples needed "
                             "(damping too small for the resolution requested?)")
        zm, wm = _zc_samples(params, a_ex, model, mids, eMf, kcf, rtol)
        q = np.concatenate([q, mids])
        z = np.concatenate([z, zm])
        wid = np.concatenate([wid, wm])
        o = np.argsort(q, kind="stable")
        q, z, wid = q[o], z[o], wid[o]
        bar.update(mids.size)
    else:
        raise ValueError("d_decomposition: adaptive sampling did not settle")
    bar.close()
    f = 1 - z
    phi = np.unwrap(np.angle(f))
    phi -= phi[0]  # f(0) = 1
    ratio = complex(f[-1] / asym(q[-1]))
    phase_inf = float(phi[-1] + _wrap(beta * np.pi / 2 - phi[-1]))
    m = (phase_inf - beta * np.pi / 2) / (2 * np.pi)
    mi = int(round(m))
    N = -2 * mi
    if N < 0:
        raise ValueError("d_decomposition: negative root count — the sampling did not resolve the curve")
    d1 = np.abs(1 - z)
    k = int(np.argmin(d1))
    if zeta is None:
        # shift the second curve by about half the closest distance near the point (1, 0)
        kk = min(max(k, 1), q.size - 2)
        dz = abs((z[kk + 1] - z[kk - 1]) / (q[kk + 1] - q[kk - 1]))
        zeta = 0.5 * d1[k] / dz if dz > 0 else 1e-4
        zeta = float(min(max(zeta, 1e-12), max(1e-4, 0.02 * eta_max)))
    qb = zeta + 1j * q
    S_sh = _sum_float_core(model, qb)[0]      # for the picture only: float, no fallback
    z_sh = 4 * eMf * qb * qb * S_sh
    if kcf is not None:
        z_sh = z_sh - eMf * qb * qb / kcf
    return DDecomposition(params=params, alpha=a_ex, eta_M=eM, kappa_c=kc, q=q, z=z, zeta=zeta,
                          z_shifted=z_sh, unstable_roots=N, phase_inf=phase_inf, q_tail=float(q[-1]),
                          closest_q=float(q[k]), closest_distance=float(d1[k]), asymptotic_ratio=ratio)


# =============================================================================== characteristic roots
def _sum_scalar(params, a_ex, qbar: complex) -> complex:
    """S at one q̄ (float), continued analytically from the real q axis when Re q̄ < 0.

    For Re q̄ < 0 (Im q > 0, the stable side) the residue-defined S stops being the analytic
    continuation of S from the real axis once a root of H has crossed the imaginary λ axis;
    there the roots are followed from q̄ = i·Im q̄ along a straight path and the set that was
    'right' on the real q axis is kept.
    """
    model = _model(params, a_ex)
    qb = np.array([complex(qbar)])
    h = model.h(qb)
    r = model.r(qb)
    if qbar.real >= 0:
        z = _eig_roots(h)
        z, _, _ = _newton(h, z, 6)
        sel = z.real > 0
    else:
        start = 1j * qbar.imag
        h0 = model.h(np.array([start]))
        z = _eig_roots(h0)
        z, _, _ = _newton(h0, z, 6)
        sel = z.real > 0
        # follow the roots from q̄ = i Im q̄ to q̄ with adaptive steps in t ∈ [0, 1]
        t, dt_ = 0.0, 1.0 / 16
        while t < 1.0:
            tn = min(1.0, t + dt_)
            ht = model.h(np.array([start + tn * qbar.real]))
            zn, conv, _ = _newton(ht, z.copy(), 30)
            dprev = np.abs(z[0][:, None] - z[0][None, :])
            np.fill_diagonal(dprev, np.inf)
            moved = np.abs(zn[0] - z[0])
            if conv.all() and np.all(moved < 0.3 * dprev.min(axis=1)):
                z, t = zn, tn
                dt_ = min(2 * dt_, 1.0 / 4)
            else:
                dt_ /= 2
                if dt_ < 1e-9:
                    raise ValueError("root continuation failed (a branch point of S near the path)")
    _, dH = _horner(h, z)
    Rv, _ = _horner(r, z)
    return complex(np.where(sel, Rv / dH, 0).sum())


def characteristic_root(params, alpha, eta_M, q0, *, kappa_c=None, tol: float = 1e-12,
                        maxit: int = 80) -> complex:
    """A root q_M of the characteristic equation Z_c(α, iq) = 1 near ``q0`` (secant iteration).

    The time factor is e^{iqτ}: Im q_M < 0 grows at the rate −Im q_M.  Roots on the stable side
    (Im q_M > 0) are roots of the analytic continuation of Z from the real axis (the roots λ
    are followed, see :func:`_sum_scalar`).  Uses the Green's route only (float).
    """
    params = _check_params(params)
    _check_damped(params, "characteristic_root")
    a = _alpha_exact(alpha)
    eM = float(_positive(eta_M, "eta_M"))
    kc = _kappa_c(kappa_c)
    kcf = None if kc is None else float(kc)

    def F(q):
        qb = 1j * q
        z = 4 * eM * qb * qb * _sum_scalar(params, a, qb)
        if kcf is not None:
            z -= eM * qb * qb / kcf
        return 1 - z

    x0 = complex(q0)
    x1 = x0 * (1 + 1e-4) + 1e-7
    f0, f1 = F(x0), F(x1)
    for _ in range(maxit):
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        x0, f0 = x1, f1
        x1, f1 = x2, F(x2)
        if abs(x1 - x0) <= tol * max(1.0, abs(x1)):
            return complex(x1)
    if abs(f1) < 1e-9:
        return complex(x1)
    raise ValueError(f"characteristic_root: no convergence from q0 = {q0} (last |f| = {abs(f1):.3g})")


@dataclass(frozen=True)
class StabilityLimit(TableMixin):
    """Result of :func:`green_stability_limit`; unpacks as ``alpha, q_M = ...`` (floats).

    Attributes
    ----------
    alpha : float
        The limit (Im q_M(α) = 0), as the float the secant iteration ends on.
    q_M : complex
        The critical root there.
    alpha_err : float
        Estimated |error| of ``alpha``: the last secant step plus the noise of Im q_M (two
        root solves from different starts, plus a few ulps of q_M) over the slope
        dIm q_M/dα.  An estimate (float Green's route), not a certified bound.
    digits : int
        Significant digits of ``alpha`` that this estimate supports (what it prints).
    """

    alpha: float
    q_M: complex
    alpha_err: float
    digits: int
    eta_M: Fraction

    table_title = "stability limit (Im q_M = 0), Green's route (float; digits estimated)"

    def __iter__(self):
        return iter((self.alpha, self.q_M))

    def __len__(self):
        return 2

    def __getitem__(self, i):
        return (self.alpha, self.q_M)[i]

    @property
    def alpha_text(self) -> str:
        """α rounded to the digits it has earned."""
        return f"{self.alpha:.{max(1, self.digits)}g}"

    def to_records(self) -> list[dict]:
        return [{"eta_M": self.eta_M, "alpha_limit": self.alpha_text, "alpha_err": f"{self.alpha_err:.1e}",
                 "digits": self.digits, "Re q_M": self.q_M.real, "Im q_M": self.q_M.imag}]


def green_stability_limit(params, eta_M, alpha_lo, alpha_hi, *, tol: float = 1e-15) -> StabilityLimit:
    """The velocity ratio α in [alpha_lo, alpha_hi] where the critical root crosses the real axis.

    Secant iteration on Im q_M(α) = 0, q_M from :func:`characteristic_root` started at the
    D-decomposition's closest approach to (1, 0) at each α (at low damping q_M sits in a
    feature of Z about as wide as the damping, so it is not continued blindly in α).  Green's
    route only: a stability limit independent of the instability lines of
    :mod:`trackstab_exact.instability`.  ``alpha_lo``/``alpha_hi`` must bracket the limit
    (e.g. a stable and an unstable verdict of :func:`d_decomposition`).
    Returns a :class:`StabilityLimit`, which unpacks as (α_limit, q_M) (floats) and says how
    many digits of α_limit are earned (``alpha_err``, ``digits``; printed rounded to them).
    """
    params = _check_params(params)
    a0 = float(_alpha_exact(alpha_lo))
    a1 = float(_alpha_exact(alpha_hi))
    if not a0 < a1:
        raise ValueError(f"need alpha_lo < alpha_hi, got {alpha_lo!r}, {alpha_hi!r}")

    seeds = {}

    def root(a):
        seeds[a] = d_decomposition(params, a, eta_M).closest_q
        return characteristic_root(params, a, eta_M, seeds[a])

    r0, r1 = root(a0), root(a1)
    f0, f1 = r0.imag, r1.imag
    if f0 * f1 > 0:
        raise ValueError(f"Im q_M has the same sign at both ends ({f0:.3g}, {f1:.3g}): not a bracket")
    slope = abs((f1 - f0) / (a1 - a0))  # dIm q_M/dα across the bracket (for the error estimate)
    for _ in range(60):
        a2 = a1 - f1 * (a1 - a0) / (f1 - f0)
        r2 = root(a2)
        a0, f0 = a1, f1
        a1, f1, r1 = a2, r2.imag, r2
        if abs(a1 - a0) <= tol * abs(a1) or f1 == 0:
            return _limit_result(params, eta_M, a0, a1, slope, r1, seeds[a1])
    raise ValueError("green_stability_limit: no convergence")


def _limit_result(params, eta_M, a0, a1, slope, r1, seed) -> StabilityLimit:
    """The limit with its earned digits: noise of Im q_M over the slope, plus the last step."""
    r2 = characteristic_root(params, a1, eta_M, complex(seed) * (1 + 1e-6) + 1e-9j)
    noise = abs(r2.imag - r1.imag) + 4 * 2.2e-16 * abs(r1)  # two solves, plus a few ulps of q_M
    err = abs(a1 - a0) + (noise / slope if slope > 0 else math.inf)
    err = max(err, 2.2e-16 * abs(a1))
    digits = 0 if not math.isfinite(err) else max(0, min(16, int(math.floor(-math.log10(err / abs(a1))))))
    return StabilityLimit(alpha=float(a1), q_M=complex(r1), alpha_err=float(err), digits=digits,
                          eta_M=_positive(eta_M, "eta_M"))


@dataclass(frozen=True)
class GrowthRateTable(TableMixin):
    """Mass-induced root q_M and growth rate −Im q_M versus the contact stiffness κc."""

    alpha: Fraction
    eta_M: Fraction
    kappa_c: tuple
    roots: tuple
    rigid_root: complex

    table_title = "critical root of 1 − Z(α, iq) − ηM q²/κc = 0 (growth e^{−Im q τ})"

    @property
    def growth_rates(self) -> np.ndarray:
        return -np.imag(np.array(self.roots))

    def to_records(self) -> list[dict]:
        rows = [{"kappa_c": float(k), "Re_qM": r.real, "Im_qM": r.imag, "growth_rate": -r.imag,
                 "diff_to_rigid": abs(r - self.rigid_root)} for k, r in zip(self.kappa_c, self.roots)]
        rows.append({"kappa_c": math.inf, "Re_qM": self.rigid_root.real, "Im_qM": self.rigid_root.imag,
                     "growth_rate": -self.rigid_root.imag, "diff_to_rigid": 0.0})
        return rows


def contact_growth_rates(params, alpha, eta_M, kappa_cs, *, q0=None) -> GrowthRateTable:
    """Growth rate of the critical mass-induced root for each contact stiffness in ``kappa_cs``.

    The rigid root (κc = ∞) is found from the D-decomposition's closest approach to (1, 0) (or
    from ``q0``); the spring roots are continued from it in decreasing κc.  Shows how the
    Green's-function model tends to the semi-analytical (rigid-contact) verdict as κc → ∞
    (Sec. 5.5, Fig. 22): the root moves by O(1/κc).
    """
    params = _check_params(params)
    if q0 is None:
        q0 = d_decomposition(params, alpha, eta_M).closest_q
    rigid = characteristic_root(params, alpha, eta_M, q0)
    ks = sorted((_positive(k, "kappa_c") for k in kappa_cs), reverse=True)
    roots = []
    prev = rigid
    for k in ks:
        prev = characteristic_root(params, alpha, eta_M, prev, kappa_c=k)
        roots.append(prev)
    return GrowthRateTable(alpha=_alpha_exact(alpha), eta_M=_positive(eta_M, "eta_M"), kappa_c=tuple(ks),
                           roots=tuple(roots), rigid_root=rigid)


# =============================================================================== sampling along a path
def _lagrange4(s):
    """Cubic Lagrange weights for nodes −1, 0, 1, 2 at offset s."""
    return (-s * (s - 1) * (s - 2) / 6, (s + 1) * (s - 1) * (s - 2) / 2,
            -(s + 1) * s * (s - 2) / 2, (s + 1) * s * (s - 1) / 6)


def _path_values(f, n: int, rtol: float, h0: int = 64, progress=None) -> tuple[np.ndarray, int]:
    """Values f(j) for j = 0..n−1 of a function smooth along a path, with few evaluations.

    Multilevel: f on every h0-th index, then on the midpoints of every interval; an interval
    whose midpoint agrees with the cubic interpolant of the step-h grid to ``rtol`` (relative)
    is filled by that interpolant, the others are halved — down to h = 1, where everything is
    evaluated.  n − 1 must be a multiple of h0.  Returns (values, number of evaluations).
    """
    if (n - 1) % h0:
        raise ValueError("internal: n - 1 must be a multiple of h0")
    vals = np.zeros(n, dtype=complex)
    known = np.zeros(n, dtype=bool)
    idx = np.arange(0, n, h0)
    vals[idx] = f(idx)
    known[idx] = True
    count = idx.size
    h = h0
    starts = idx[:-1]
    while starts.size and h >= 2:
        half = h // 2
        mids = starts + half
        vals[mids] = f(mids)
        known[mids] = True
        count += mids.size
        if progress is not None:
            progress.update(mids.size)
        # stencil base: nodes b−h, b, b+h, b+2h with b = start, shifted inside [0, n−1]
        b = np.clip(starts, h, n - 1 - 2 * h)
        s = (mids - b) / h
        w = _lagrange4(s)
        nodes = [b - h, b, b + h, b + 2 * h]
        if not all(known[x].all() for x in nodes):
            raise RuntimeError("internal: stencil point unknown")
        interp = sum(wi * vals[x] for wi, x in zip(w, nodes))
        ok = np.abs(interp - vals[mids]) <= rtol * np.abs(vals[mids])
        # fill the resolved intervals
        good = starts[ok]
        if good.size and h > 2:
            off = np.arange(1, h)
            off = off[off != half]
            tgt = good[:, None] + off[None, :]
            bb = np.clip(good, h, n - 1 - 2 * h)[:, None]
            ss = (tgt - bb) / h
            ww = _lagrange4(ss)
            nn = [bb - h, bb, bb + h, bb + 2 * h]
            vals[tgt] = sum(wi * vals[x] for wi, x in zip(ww, nn))
            known[tgt] = True
        bad = starts[~ok]
        starts = np.concatenate([bad, bad + half]) if half >= 1 else bad[:0]
        starts.sort()
        h = half
    if not known.all():
        raise RuntimeError("internal: path sampling incomplete")
    return vals, count


# =============================================================================== time-domain kernel
_C_SING = 1.0          # shift c of the subtracted singular part (1/8)(q̄ + c)^(-3/2)
_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)
_CQ_RHO_DIGITS = 13.0  # ρ^N = 10^-13 for the convolution-quadrature circle
_LINE_DAMPING = 28.0   # a·NΔτ for the Bromwich line of the product-integration weights
_KERNEL_SUM_RTOL = 1e-8  # precision-fallback threshold of the Green's sums in the kernel


def _g_sing(t):
    """Inverse Laplace transform of (1/8)(q̄ + c)^(-3/2): √τ e^{−cτ}/(4√π)."""
    t = np.asarray(t, dtype=float)
    return np.where(t > 0, np.sqrt(np.maximum(t, 0)) * np.exp(-_C_SING * t) / (4 * math.sqrt(math.pi)), 0.0)


def _hat_avg_sing(dtau: float, kmax: int) -> np.ndarray:
    """ω^s_k = ∫ g_s(kΔ − s)(1 − |s|/Δ) ds, k = 0..kmax (Gauss–Legendre; √ at τ = 0 substituted)."""
    k = np.arange(kmax + 1, dtype=float)
    out = np.zeros(kmax + 1)
    xg = 0.5 * (_GL_X + 1)
    wg = 0.5 * _GL_W

    def piece(u0, u1, wfun):
        u = u0[:, None] + (u1 - u0)[:, None] * xg[None, :]
        return ((u1 - u0)[:, None] * wg[None, :] * wfun(u) * _g_sing(u)).sum(1)

    kk = k[2:]
    out[2:] += piece((kk - 1) * dtau, kk * dtau, lambda u: (u - (kk[:, None] - 1) * dtau) / dtau)
    kk = k[1:]
    out[1:] += piece(kk * dtau, (kk + 1) * dtau, lambda u: ((kk[:, None] + 1) * dtau - u) / dtau)
    t = math.sqrt(dtau) * xg
    wt = math.sqrt(dtau) * wg * 2 * t
    u = t * t
    out[0] += (wt * (1 - u / dtau) * _g_sing(u)).sum()
    if kmax >= 1:
        out[1] += (wt * (u / dtau) * _g_sing(u)).sum()
    return out


@dataclass(frozen=True)
class GreenKernel:
    """Discrete beam kernel of the convolution w̃_n = 8 Σ_j ω_{n−j} η̃Pc_j (Eqs. 108, 113–115).

    ``weights`` tells how ω was obtained: "cq" (BDF2 convolution quadrature, the default),
    "exact" (hat averages of the exact g_w: product integration for a piecewise-linear force) or
    "paper" (Eq. 115: g_w also linear between its samples).  ``g[k]`` = g_w(kΔτ) (for plots),
    ``G0`` = G_w(0) = K(0, 0)/(2π); ``evaluations`` is the number of Green's sums computed.
    """

    alpha: Fraction
    dtau: float
    n_steps: int
    omega: np.ndarray = field(repr=False)
    g: np.ndarray = field(repr=False)
    weights: str
    n_fft: int
    evaluations: int
    G0: float


def _fft_len(n: int) -> int:
    return 1 << max(10, int(math.ceil(math.log2(2.5 * (n + 2)))))


def green_kernel(params, alpha, dtau, n_steps, *, weights: str = "cq", n_fft=None, rtol: float = 1e-10,
                 with_g: bool = True, progress=None) -> GreenKernel:
    """The beam's Green's function at the mass, g_w(τ) (Eqs. 109–112), as convolution weights.

    g_w(τ) = (1/2π) ∫ G_w(0, 0, iq) e^{iqτ} dq is the inverse Laplace transform of
    G_w(q̄) = −S(α, q̄) = K(0, q)/(2π), computed by the Green's route (:func:`green_sum`), never
    from K's residues.  Numerics:

    * **Weights.**  ``"cq"`` (default): Lubich's convolution quadrature on BDF2,
      Σ_k ω_k ζ^k = G_w(δ(ζ)/Δτ), δ(ζ) = (1 − ζ) + (1 − ζ)²/2.  It inherits A-stability from
      BDF2: the discrete contact problem is stable for every κc and Δτ (the mobility q̄G_w is
      positive real), and second-order accurate.  ``"exact"``: ω_k = ∫ g_w(kΔτ − s) φ(s) ds with
      φ the hat function of width 2Δτ (exact product integration of Eq. 114 for a
      piecewise-linear force).  ``"paper"``: Eq. 115, g_w linear between its samples,
      ω_k = Δτ(γ_{k−1} + 4γ_k + γ_{k+1})/6, ω_0 = Δτ γ_1/6.  The last two are only
      *conditionally* stable: with g_w ≈ √τ/(4√π) near 0 the step recursion amplifies by a
      factor > 1 once κc ≳ C Δτ^(−3/2) (the contact mode of the spring on the beam,
      q̄ ≈ (κc/2)^(2/3) e^{±2πi/3}, is then unresolved); at κc = 9425.049, Δτ = 0.0258 they
      diverge.
    * **q-range, step, damping.**  "cq": G_w at q̄_j = δ(ρ e^{2πij/N})/Δτ, j = 0..N/2 (conjugate
      symmetry gives the rest), N ≥ 2.5 (n_steps + 2) a power of 2 and ρ^N = 1e-13; one real
      FFT gives ω_k ρ^k.  Frequencies reach |q̄| = 4/Δτ; the radius ρ < 1 is the damping that
      keeps the wrap-around error at 1e-13 however slowly g_w decays (almost undamped track),
      with rounding amplified by at most ρ^(−n) ≤ 10^5.2.  "exact"/"paper": the Bromwich line
      q̄ = a + iq_r, q_r = 0 … π/Δτ (the Nyquist range of the step), δq = 2π/(NΔτ),
      a = 28/(NΔτ) (wrap-around e^{−28}); the known part (1/8)(q̄ + 1)^{−3/2} of the tail
      G_w ~ 1/(8 q̄^{3/2}) (transform √τ e^{−τ}/(4√π)) is subtracted before the FFT and added
      back exactly, so the aliasing of the q^{−3/2} tail is removed.
    * **Cost.**  G_w varies slowly along the contour except at low frequency, so it is computed
      on every 64th point and refined where a cubic interpolant misses by more than ``rtol``
      (:func:`_path_values`); typically 5–15 % of the N/2 points are evaluated.

    Parameters
    ----------
    params : TrackParams (damped);  alpha : number > 0
    dtau : time step Δτ;  n_steps : number of steps (weights ω_0..ω_{n_steps})
    weights : "cq", "exact" or "paper";  n_fft : override N;  rtol : sampling tolerance
    with_g : also compute the samples g_w(kΔτ) (one more FFT)
    """
    params = _check_params(params)
    _check_damped(params, "green_kernel")
    a_ex = _alpha_exact(alpha)
    dt = float(_positive(dtau, "dtau"))
    n = int(n_steps)
    if n < 1:
        raise ValueError(f"n_steps must be >= 1, got {n_steps!r}")
    if weights not in ("cq", "exact", "paper"):
        raise ValueError(f"weights must be 'cq', 'exact' or 'paper', got {weights!r}")
    N = _fft_len(n) if n_fft is None else int(n_fft)
    if N < 2 * (n + 2) or N & (N - 1):
        raise ValueError(f"n_fft must be a power of 2 and >= 2 (n_steps + 2), got {n_fft!r}")
    M = N // 2 + 1
    from tqdm import tqdm
    bar = tqdm(desc="Green's function g_w", unit="pt", disable=not _resolve_progress(progress), leave=False)
    k = np.arange(n + 2)
    G0 = float((-_sum_float(params, a_ex, np.array([0j]), rtol)[0][0]).real)
    if weights == "cq":
        rho = 10.0 ** (-_CQ_RHO_DIGITS / N)
        zeta = rho * np.exp(2j * np.pi * np.arange(M) / N)
        qb = ((1 - zeta) + 0.5 * (1 - zeta) ** 2) / dt

        def f(j):
            return -_sum_float(params, a_ex, qb[j], max(rtol, _KERNEL_SUM_RTOL))[0]

        G, count = _path_values(f, M, rtol, progress=bar)
        om = np.fft.irfft(np.conj(G), n=N)[: n + 2] * rho ** (-k.astype(float))
        g = None
        if with_g:
            # samples of g_w from the same data would be CQ-smoothed; use the Bromwich line
            g = _line_samples(params, a_ex, dt, n, N, rtol, bar)[0]
    else:
        g, om, count = _line_samples(params, a_ex, dt, n, N, rtol, bar, hat=(weights == "exact"))
        count = count
        if weights == "paper":
            om = np.empty(n + 2)
            om[0] = dt * g[1] / 6
            om[1:-1] = dt * (g[:-2] + 4 * g[1:-1] + g[2:]) / 6
            om[-1] = dt * (g[-2] + 4 * g[-1]) / 6
    bar.close()
    return GreenKernel(alpha=a_ex, dtau=dt, n_steps=n, omega=om[: n + 1],
                       g=np.zeros(0) if g is None else g[: n + 1], weights=weights, n_fft=N,
                       evaluations=int(count), G0=G0)


def _line_samples(params, a_ex, dt, n, N, rtol, bar, hat=False):
    """g_w(kΔτ) (and the hat averages ω_k if ``hat``) from G_w on the Bromwich line."""
    M = N // 2 + 1
    period = N * dt
    a = _LINE_DAMPING / period
    qb = a + 1j * np.arange(M) * (2 * np.pi / period)

    def f(j):
        return -_sum_float(params, a_ex, qb[j], max(rtol, _KERNEL_SUM_RTOL))[0]

    G, count = _path_values(f, M, rtol, progress=bar)
    Gs = 0.125 * (qb + _C_SING) ** -1.5
    k = np.arange(n + 2)
    amp = np.exp(a * dt * k)
    g = amp / dt * np.fft.irfft(G - Gs, n=N)[: n + 2] + _g_sing(k * dt)
    g[0] = 0.0
    om = None
    if hat:
        x = qb * (dt / 2)
        sx = np.sinh(x) / x
        om = amp / dt * np.fft.irfft((G - Gs) * dt * sx * sx, n=N)[: n + 2] + _hat_avg_sing(dt, n + 1)
    return g, om, count


# =============================================================================== time stepping
_BASE_BLOCK = 64


class _Stepper:
    """Step-by-step solution of Eqs. 115–117 with a fast history sum.

    w̃_n = 8 (Σ_{j<n} ω_{n−j} P_j + ω_0 P_n); the mass follows (ηM/2) z̃'' = ηC − P
    (mode "cq": BDF2 for the P-driven part, the constant force exactly — the same A-stable
    discretization as the beam; mode "product": exact double integration for a
    piecewise-linear P, Eq. 116); the contact law (Eq. 117) then gives P_n in closed form.
    The history Σ_{j<n} ω_{n−j} P_j is a divide-and-conquer ('relaxed') convolution: once the
    first half of a block [lo, hi) is solved, its effect on the second half is added with one
    FFT convolution (cyclic length hi − lo suffices: the wrap-around only reaches indices that
    are not used), and blocks of ``_BASE_BLOCK`` steps are done directly — O(N log² N).
    """

    def __init__(self, omega, dtau, eta_M, kappa_c, eta_C, unilateral, mode, n, bar):
        self.n = n
        B = _BASE_BLOCK
        L = B
        while L < n + 1:
            L *= 2
        self.L = L
        om = np.zeros(L)
        m = min(L, omega.size)
        om[:m] = omega[:m]
        self.om = om
        self.om_rev = om[B::-1].copy()          # om_rev[i] = om[B − i]
        self.ffts = {}
        self.acc = np.zeros(L)
        self.P = np.zeros(L)
        self.w = np.zeros(L)
        self.z = np.zeros(L)
        self.dt = dtau
        self.c2 = 2.0 / eta_M
        self.kc2 = None if kappa_c is None else kappa_c / 2
        self.eC = eta_C
        self.uni = unilateral
        self.mode = mode
        # mass state: "product": (z, v) of the whole mass; "cq": (y, v) with y'' = c2 P (BDF2)
        self.s1 = [0.0, 0.0]   # previous two y (cq) / z (product: last only)
        self.s2 = [0.0, 0.0]   # previous two v
        self.bar = bar

    def kernel_fft(self, size):
        f = self.ffts.get(size)
        if f is None:
            f = np.fft.rfft(self.om[:size])
            self.ffts[size] = f
        return f

    def solve(self, lo, hi):
        if hi - lo <= _BASE_BLOCK:
            self.base(lo, hi)
            return
        mid = (lo + hi) // 2
        self.solve(lo, mid)
        if mid <= self.n:
            size = hi - lo
            x = np.fft.rfft(self.P[lo:mid], n=size)
            c = np.fft.irfft(x * self.kernel_fft(size), n=size)
            self.acc[mid:hi] += c[mid - lo:]
            self.solve(mid, hi)

    def base(self, lo, hi):
        P, w, z, acc = self.P, self.w, self.z, self.acc
        om_rev, B = self.om_rev, _BASE_BLOCK
        om0 = self.om[0]
        dt, c2, kc2, eC, uni = self.dt, self.c2, self.kc2, self.eC, self.uni
        dot = np.dot
        top = min(hi, self.n + 1)
        y1, y2 = self.s1
        v1, v2 = self.s2
        cq = self.mode == "cq"
        if cq:
            cv = 2 * dt * c2 / 3
            cy = 2 * dt * cv / 3
            eCM = eC * c2 / 2
        else:
            cy = c2 * dt * dt / 6
        coef = 8 * om0 + cy
        for n in range(max(lo, 1), top):
            hist = acc[n] + (dot(P[lo:n], om_rev[B - (n - lo):B]) if n > lo else 0.0)
            if cq:
                v_k = (4 * v1 - v2) / 3
                y_k = (4 * y1 - y2) / 3 + (2 * dt / 3) * v_k
                t = n * dt
                zk = eCM * t * t - y_k
            else:
                Pm = P[n - 1]
                zk = y1 + dt * v1 + c2 * dt * dt * (eC / 2 - Pm / 3)
            dk = zk - 8 * hist
            if kc2 is None:
                Pn = dk / coef
            elif dk > 0 or not uni:
                Pn = kc2 * dk / (1 + kc2 * coef)
            else:
                Pn = 0.0
            P[n] = Pn
            w[n] = 8 * (hist + om0 * Pn)
            if cq:
                vn = v_k + cv * Pn
                yn = y_k + cy * Pn
                z[n] = zk - cy * Pn
                y2, y1 = y1, yn
                v2, v1 = v1, vn
            else:
                zn = zk - cy * Pn
                z[n] = zn
                v1 = v1 + c2 * dt * (eC - 0.5 * (Pm + Pn))
                y1 = zn
        self.s1 = [y1, y2]
        self.s2 = [v1, v2]
        if self.bar is not None:
            self.bar.update(max(0, top - lo))


@dataclass(frozen=True)
class GreenTimeSeries(TableMixin):
    """Result of :func:`green_time_series`: the mass–beam history with a contact spring.

    Attributes
    ----------
    tau : τ_n = nΔτ;  w : w̃(0, τ_n) (beam under the mass);  z : z̃(τ_n) (the mass);
    contact_force : η̃Pc(τ_n) (0 where contact is lost);  kernel : the :class:`GreenKernel` used.
    dtau_error : float or None
        Estimated max |error of w̃| / max |w̃| from the step: |w̃_Δτ − w̃_2Δτ|/3 at the common
        times (Richardson, second order); None when not checked (``check=False``), NaN when the
        run at 2Δτ diverged.
    dtau_needed : float or None
        The Δτ that brings the estimate to ``rtol`` (set when the check failed).
    rtol : float
        The requested accuracy of the check.
    """

    params: TrackParams
    alpha: Fraction
    eta_M: Fraction
    kappa_c: Fraction | None
    eta_C: Fraction
    unilateral: bool
    tau: np.ndarray = field(repr=False)
    w: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    contact_force: np.ndarray = field(repr=False)
    kernel: GreenKernel = field(repr=False)
    dtau_error: float | None = None
    dtau_needed: float | None = None
    rtol: float | None = None

    @property
    def table_title(self) -> str:  # type: ignore[override]
        kc = "rigid" if self.kappa_c is None else _short(self.kappa_c)
        acc = ""
        if self.dtau_error is not None:
            acc = (f"; Δτ error ≈ {self.dtau_error:.2g}" if self.dtau_needed is None else
                   f"; Δτ error ≈ {self.dtau_error:.2g} > rtol — use Δτ ≤ {self.dtau_needed:.3g}")
        return (f"Green's-function time series (Eqs. 114–117), α = {_short(self.alpha)}, ηM = {_short(self.eta_M)}, "
                f"κc = {kc}, Δτ = {self.kernel.dtau:g}{acc}")

    def _n_records(self) -> int:
        return int(self.tau.size)

    def _records_at(self, idx) -> list[dict]:
        return [{"tau": float(self.tau[i]), "w": float(self.w[i]), "z": float(self.z[i]),
                 "contact_force": float(self.contact_force[i])} for i in idx]

    @property
    def contact(self) -> np.ndarray:
        """True where the spring is compressed (contact), False where it is lost."""
        return self.contact_force > 0

    @property
    def static_deflection(self) -> float:
        """4 ηC K(0, 0)/π = 8 ηC G_w(0): the steady deflection under the moving force."""
        return float(8 * float(self.eta_C) * self.kernel.G0)

    def at(self, taus) -> np.ndarray:
        """w̃(0, τ) at arbitrary τ in [0, τ_max] (cubic interpolation between the steps)."""
        t = np.asarray(taus, dtype=float)
        if np.any(t < 0) or np.any(t > self.tau[-1] * (1 + 1e-12)):
            raise ValueError(f"taus must lie in [0, {self.tau[-1]}]")
        x = np.clip(t / self.kernel.dtau, 0, self.tau.size - 1)
        b = np.clip(np.floor(x).astype(int), 1, max(1, self.tau.size - 3))
        s = x - b
        wts = _lagrange4(s)
        return sum(wi * self.w[np.clip(b + j, 0, self.w.size - 1)] for wi, j in zip(wts, (-1, 0, 1, 2)))

    def growth_rate(self, tau_min=None, tau_max=None) -> float:
        """Exponential rate σ of the oscillation about the static deflection, w̃ − w_st ~ e^{στ}.

        Least-squares slope of log of the local maxima of |w̃ − w_st| in [tau_min, tau_max]
        (default: the second half of the series).  Negative: decaying (stable).
        """
        t0 = self.tau[-1] / 2 if tau_min is None else float(tau_min)
        t1 = self.tau[-1] if tau_max is None else float(tau_max)
        d = np.abs(self.w - self.static_deflection)
        m = (self.tau >= t0) & (self.tau <= t1)
        dd, tt = d[m], self.tau[m]
        pk = np.nonzero((dd[1:-1] >= dd[:-2]) & (dd[1:-1] > dd[2:]))[0] + 1
        if pk.size < 3:
            raise ValueError("growth_rate: fewer than 3 oscillation peaks in the window")
        A = np.vstack([tt[pk], np.ones(pk.size)]).T
        slope, _ = np.linalg.lstsq(A, np.log(dd[pk]), rcond=None)[0]
        return float(slope)

    def to_records(self) -> list[dict]:
        return self._records_at(range(self.tau.size))

    def plot(self, ax=None, **kw):
        """w̃(0, τ) against τ (:func:`trackstab_exact.plotting.plot_green_series`); returns the figure."""
        from trackstab_exact.plotting import plot_green_series

        kw.setdefault("every", max(1, self.tau.size // 20000))
        kw.setdefault("title", self.table_title)
        return plot_green_series([self], ax, **kw).figure


_COARSE_KERNELS: dict = {}


def _coarse_kernel(params, a_ex, dt, n, weights):
    """The kernel at 2Δτ for the step check (kept for the next series with the same settings)."""
    key = (params, a_ex, dt, n, weights)
    if key not in _COARSE_KERNELS:
        if len(_COARSE_KERNELS) >= 4:
            _COARSE_KERNELS.pop(next(iter(_COARSE_KERNELS)))
        _COARSE_KERNELS[key] = green_kernel(params, a_ex, dt, n, weights=weights, with_g=False, progress=False)
    return _COARSE_KERNELS[key]


def _step_series(kernel, dt, n, eM, kc, eC, unilateral, weights, bar):
    """(w, z, P) of Eqs. 115–117 on n steps of Δτ = dt with the weights of ``kernel``."""
    st = _Stepper(kernel.omega, dt, float(eM), None if kc is None else float(kc), float(eC),
                  bool(unilateral), "cq" if weights == "cq" else "product", n, bar)
    msg = ("the time stepping diverged (weights='exact'/'paper' are unstable for stiff contact "
           "springs; use weights='cq' or a smaller dtau)")
    try:
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
            st.solve(0, st.L)
    except FloatingPointError:
        raise ValueError(msg) from None
    if not np.all(np.isfinite(st.w[: n + 1])):
        raise ValueError(msg)
    return st.w[: n + 1].copy(), st.z[: n + 1].copy(), st.P[: n + 1].copy()


def _dtau_check(params, a_ex, dt, n, eM, kc, eC, unilateral, weights, w, rtol):
    """(error estimate, Δτ needed or None): the series again at 2Δτ, Richardson for order 2."""
    n2 = n // 2
    if n2 < 4:
        return None, None
    try:
        k2 = _coarse_kernel(params, a_ex, 2 * dt, n2, weights)
        w2 = _step_series(k2, 2 * dt, n2, eM, kc, eC, unilateral, weights, None)[0]
    except ValueError:
        return math.nan, dt / 2
    scale = float(np.max(np.abs(w))) or 1.0
    err = float(np.max(np.abs(w[: 2 * n2 + 1: 2] - w2))) / 3 / scale
    if err <= rtol:
        return err, None
    return err, dt * math.sqrt(rtol / err) * 0.9


def green_time_series(params, alpha, eta_M, kappa_c, tau_max, dtau, *, eta_C=1, unilateral: bool = True,
                      weights: str = "cq", kernel: GreenKernel | None = None,
                      progress=None, rtol: float = 1e-3, check: bool = True) -> GreenTimeSeries:
    """Time history of the moving mass on the beam with a contact spring (Sec. 4.2, Eqs. 99–117).

    Beam and mass start at rest, the spring unstressed; at τ = 0 the force ηC starts to act on
    the mass (homogeneous initial conditions, assumption (v)).  Unknowns at τ_n = nΔτ:

    * contact force η̃Pc,n = (κc/2)(z̃_n − w̃_n) H(z̃_n − w̃_n) (Eqs. 107, 117; the spring is
      compressed when the mass is below the beam surface, downward positive; contact can be lost
      and regained);
    * beam w̃_n = 8 Σ_j ω_{n−j} η̃Pc,j (Eqs. 108, 115; ω from :func:`green_kernel`);
    * mass (ηM/2) z̃'' = ηC − η̃Pc (Eqs. 106, 109, 116, g_z = 2τ/ηM).

    The three give η̃Pc,n from one linear equation (or 0 if the spring would be in tension).

    Parameters
    ----------
    params : TrackParams (damped);  alpha : α > 0;  eta_M : ηM > 0
    kappa_c : κc > 0, or None for a rigid (bilateral) contact — the semi-analytical model
    tau_max : final time (the last step is the first τ_n ≥ tau_max);  dtau : Δτ
    eta_C : force ratio ηC (1 in the paper)
    unilateral : the Heaviside contact (default); False keeps a linear spring (tension allowed)
    weights : "cq" (default, unconditionally stable), "exact" or "paper" — see
        :func:`green_kernel` (the latter two are unstable for stiff springs)
    kernel : a precomputed :class:`GreenKernel` (same α, Δτ, weights, enough steps) to reuse
    progress : tqdm bars (None: the session default, :mod:`trackstab_exact.progress`)
    rtol, check : the step check: the series is recomputed at 2Δτ (half the steps, about half
        the cost) and the difference gives the error of the Δτ series (Richardson, order 2);
        above ``rtol`` (relative to max |w̃|) an :class:`~trackstab_exact.AccuracyWarning` names
        the Δτ needed.  The estimate is in ``dtau_error``/``dtau_needed`` of the result.

    Returns
    -------
    GreenTimeSeries with numpy arrays ``tau``, ``w``, ``z``, ``contact_force``.
    """
    params = _check_params(params)
    a_ex = _alpha_exact(alpha)
    eM = _positive(eta_M, "eta_M")
    kc = None if kappa_c is None else _positive(kappa_c, "kappa_c")
    eC = _positive(eta_C, "eta_C")
    T = float(_positive(tau_max, "tau_max"))
    dt = float(_positive(dtau, "dtau"))
    n = int(math.ceil(T / dt - 1e-9))
    if n > 50_000_000:
        raise ValueError(f"{n} steps requested; reduce tau_max/dtau")
    if kernel is None:
        kernel = green_kernel(params, a_ex, dt, n, weights=weights, with_g=False, progress=progress)
    elif kernel.alpha != a_ex or kernel.dtau != dt or kernel.n_steps < n or kernel.weights != weights:
        raise ValueError("kernel does not match (alpha, dtau, weights) or is too short")
    from tqdm import tqdm
    bar = tqdm(total=n + 1, desc="Green's series", unit="step", disable=not _resolve_progress(progress),
               leave=False)
    try:
        w, z, P = _step_series(kernel, dt, n, eM, kc, eC, unilateral, weights, bar)
    finally:
        bar.close()
    err = need = None
    rtol = float(rtol)
    if not 0 < rtol < 1:
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    if check:
        err, need = _dtau_check(params, a_ex, dt, n, eM, kc, eC, unilateral, weights, w, rtol)
        if need is not None:
            what = ("the check at 2Δτ diverged" if math.isnan(err) else
                    f"its estimated error is {err:.2g} of max |w| (rtol = {rtol:g})")
            first = ("" if math.isnan(err) or err < 0.05 else
                     " (far from converged, so a first estimate: the check repeats at the new step)")
            warnings.warn(f"green_time_series: Δτ = {dt:g} is too coarse: {what}; use dtau ≤ {need:.3g}{first}",
                          AccuracyWarning, stacklevel=2)
    tau = np.arange(n + 1) * dt
    return GreenTimeSeries(params=params, alpha=a_ex, eta_M=eM, kappa_c=kc, eta_C=eC, unilateral=bool(unilateral),
                           tau=tau, w=w, z=z, contact_force=P, kernel=kernel, dtau_error=err, dtau_needed=need,
                           rtol=rtol)

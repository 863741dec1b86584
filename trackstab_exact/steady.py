"""Steady state under a moving force, parametric analysis and pseudocritical velocities.

Paper: Secs. 3.3 (end), 5.2, 5.3; Figs. 5, 9–12; Table 3.

Steady-state deflection (Eqs. 44–58)
------------------------------------
In the moving frame ξ = χ(x − vt) the force ηC = 1 gives, with the Fourier convention
∂/∂ξ → ip (inverse (1/2π)∫ … e^{ipξ} dp),

    W(p) = 8 ηC d2st/d3st,   V(p) = 8 ηC C12st/d3st,   U(p) = 8 ηC C13st/d3st      (Eq. 58)

(Cramer's rule for the right-hand side (8 ηC, 0, 0); C12, C13 the cofactors, generated as
``nVst``, ``nUst``).  Hence

    w̃(ξ) = (1/2π) ∫ W e^{ipξ} dp = (4 ηC/π) K_st(ξ),    K_st(ξ) = ∫ d2st/d3st e^{ipξ} dp,

i.e. the factor is 8/(2π) = 4/π, consistent with Eq. 38 at q → 0 (W̃(0, q) ≈ 4 ηC K/(iqπ)).
For ξ ≥ 0 the contour closes above, for ξ < 0 below (residues at the zeros of d3st;
:func:`trackstab_exact.equivalent_flexibility.residue_integral`).  Undamped, real poles are assigned
by the radiation condition: the side they move to under a small positive increase of the
damping (all three ratios scaled; for an undamped model ηp = ηb = ηf = η).  With that rule
the undamped result is the limit of the damped one.

Static and Winkler limits (tested)
----------------------------------
* α → 0, undamped, ηs = 0: w̃(0) = κ_eff^(−3/4), 1/κ_eff = 1/κp + 1/κb + 1 (three springs in
  series under a Winkler beam: ∫ dp/(p⁴ + 4κ) = (π/4) κ^(−3/4)).
* Reference Winkler beam (κp, κb → ∞, μs, μb → 0, ηs = ηN = 0, no damping): W = 8/(p⁴ − 4α²p² + 4),
  whose classical closed form (:func:`winkler_steady_deflection`) is, with a = √(1 + α²),
  b = √(1 − α²) for α < 1,

      w̃(ξ) = e^{−b|ξ|} [cos(aξ)/b + sin(a|ξ|)/a]            (w̃(0) = 1/√(1 − α²)),

  and for α > 1 (radiation limit; k₁,₂² = 2α² ± 2√(α⁴ − 1), k₁k₂ = 2, the short wave k₁ ahead
  of the load, the long wave k₂ behind it)

      w̃(ξ) = −2 sin(k₁ξ) / (k₁ √(α⁴ − 1))   (ξ ≥ 0),
      w̃(ξ) = −2 sin(k₂ξ) / (k₂ √(α⁴ − 1))   (ξ < 0)            (w̃(0) = 0).

Parametric analysis (Sec. 5.2–5.3, Figs. 5, 9–12)
--------------------------------------------------
For each α: the global maximum and minimum of w̃ over the whole beam and w̃(0) at the active
point.  The deflection is represented as a finite sum of exponentials (poles and residues),
scanned on a grid fine enough for its shortest wave, continued outwards until the envelope
of every decaying term is negligible, and refined by Newton steps on w̃'(ξ) = 0.  Undamped,
waves radiated along the real poles do not decay; the supremum over the beam then includes
their amplitude sum (approached far from the load: reported at ξ = ±∞).  Every reported value
at a finite ξ is recomputed with :func:`~trackstab_exact.equivalent_flexibility.residue_integral` and
checked against the representation.

Pseudocritical velocities
-------------------------
:func:`pseudocritical_velocities` locates the local extremes of the three curves (coarse
sweep, then refinement to ``refine`` in α), attaches them to the exact critical velocities
(:func:`trackstab_exact.resonance.critical_velocities`) and to the exact pseudocritical
candidates (:func:`pseudocritical_candidates`), and reports for each region the CV/FCV/PCV,
the α of each extreme and whether they coincide (the paper's "ambiguous").

:func:`pseudocritical_candidates` (beyond the paper): the complex roots ᾱ of the resonance
resultant Res_p̄(F, ∂F/∂p̄) (the exact route of :mod:`trackstab_exact.resonance`) with
Re ᾱ > 0, i.e. the complex stationary points of the dispersion curves α_k(p) = ϖ_k(p)/p
(∂_p d3st = 0 ⇔ dα/dp = 0 on d3st = 0).  Undamped and ηs = 0 (ηN = 0) the resultant is even in
ᾱ and has degree 10, so #resonances + 2 × #complex pairs with Re ᾱ > 0 = 5: exactly the
"missing" critical velocities.  For ηs > 0 the degree is 12; the two extra roots are the
conjugate pair born at ᾱ = 0 for ηs → 0 that follows the ballast-shear asymptote
α∞ = √(ηs/μb); it is identified by continuation in ηs and not a pseudocritical candidate.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from fractions import Fraction

import flint
import mpmath
import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact._numbers import GaussianRational, real_arg, real_range, to_fraction
from trackstab_exact.equivalent_flexibility import residue_integral
from trackstab_exact.guards import require_static_stability
from trackstab_exact.params import TrackParams
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import TableMixin

__all__ = [
    "steady_deflection",
    "winkler_steady_deflection",
    "SteadyShape",
    "steady_shape",
    "SteadySweep",
    "parametric_sweep",
    "PseudocriticalVelocity",
    "PseudocriticalAnalysis",
    "pseudocritical_velocities",
    "PseudocriticalCandidate",
    "pseudocritical_candidates",
]

_LAYERS = {"beam": "d2st", "sleeper": "nVst", "ballast": "nUst"}
_EPS = np.finfo(float).eps


# ----------------------------------------------------------------------------- arguments
def _check_params(params) -> TrackParams:
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    return require_static_stability(params)


def _check_layer(layer) -> str:
    if layer not in _LAYERS:
        raise ValueError(f"layer must be one of {sorted(_LAYERS)}, got {layer!r}")
    return layer


def _real_array(x, name, *, nonnegative=False, positive=False) -> np.ndarray:
    """A float array from scalar/array input; ValueError naming ``name`` for NaN/inf/sign."""
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, (list, tuple, np.ndarray)):
        arr = np.asarray(x)
        if arr.dtype == object or arr.dtype.kind in "US":
            arr = np.array([float(to_fraction(v, name)) for v in arr.ravel()]).reshape(arr.shape)
        elif arr.dtype.kind == "c":
            if np.any(arr.imag != 0):
                raise ValueError(f"{name} must be real")
            arr = arr.real
        arr = arr.astype(float)
        if arr.size == 0:
            raise ValueError(f"{name} is empty")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite (got NaN or inf)")
    else:
        arr = np.asarray(float(to_fraction(x, name)))
    if positive and np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0")
    if nonnegative and np.any(arr < 0):
        raise ValueError(f"{name} must be >= 0")
    return arr


def _damping_direction(params: TrackParams) -> tuple:
    """Direction in (ηp, ηb, ηf) of the radiation rule: the damping scaled, or equal damping."""
    d = params.damping
    return d if any(v != 0 for v in d) else (Fraction(1),) * 3


# -------------------------------------------------------------------- coefficient lists
def _with_damping_t(params: TrackParams, t):
    """Parameter tuple with the damping moved along the radiation direction by t."""
    P = list(params.as_tuple())
    d = _damping_direction(params)
    for k in range(3):
        P[6 + k] = P[6 + k] + t * d[k]
    return P


def _float_coeffs(params: TrackParams, alpha: np.ndarray, name: str) -> list:
    """Coefficients (ascending in p) of a generated steady polynomial at float α (arrays)."""
    Pt = params.as_tuple(float)
    cs = getattr(gen, name)(alpha, *Pt, I=1j)
    return [np.broadcast_to(np.asarray(c, dtype=complex), alpha.shape) for c in cs]


def _float_radiation_dir(params: TrackParams, alpha: np.ndarray) -> list:
    """∂d3st/∂t along the damping direction, at float α.

    d3st is a cubic in the damping scale t (products of D2, D4, D6, each linear in its ratio),
    so the 4-point formula g'(0) = (−2g(−1) − 3g(0) + 6g(1) − g(2))/6 is exact.
    """
    d = [float(v) for v in _damping_direction(params)]
    P0 = list(params.as_tuple(float))

    def at(t):
        P = P0[:6] + [P0[6 + k] + t * d[k] for k in range(3)]
        return [np.broadcast_to(np.asarray(c, dtype=complex), alpha.shape)
                for c in gen.d3st(alpha, *P, I=1j)]

    gm, g0, g1, g2 = at(-1.0), at(0.0), at(1.0), at(2.0)
    return [(-2 * a - 3 * b + 6 * c - e) / 6 for a, b, c, e in zip(gm, g0, g1, g2)]


def _exact_coeffs(params: TrackParams, alpha: Fraction, name: str) -> list:
    """Exact GaussianRational coefficients of a generated steady polynomial at rational α."""
    I = GaussianRational(0, 1)
    return [c if isinstance(c, GaussianRational) else GaussianRational(c, 0)
            for c in getattr(gen, name)(alpha, *params.as_tuple(), I=I)]


def _exact_radiation_dir(params: TrackParams, alpha: Fraction) -> list:
    I = GaussianRational(0, 1)

    def at(t):
        return [c if isinstance(c, GaussianRational) else GaussianRational(c, 0)
                for c in gen.d3st(alpha, *_with_damping_t(params, Fraction(t)), I=I)]

    gm, g0, g1, g2 = at(-1), at(0), at(1), at(2)
    return [(a * -2 + b * -3 + c * 6 - e) / 6 for a, b, c, e in zip(gm, g0, g1, g2)]


# ------------------------------------------------------------------ steady deflection
def steady_deflection(params: TrackParams, alpha, xi=0, *, layer: str = "beam", digits=None):
    """Steady-state deflection under the moving force ηC = 1 (Sec. 3.3, Eq. 58).

    w̃(ξ) = (1/2π) ∫ 8 d2st/d3st e^{ipξ} dp = (4/π) K_st(ξ) (``layer="beam"``); the sleeper
    (``"sleeper"``, ũ_s from C12st) and ballast (``"ballast"``, ũ_b from C13st) deflections
    likewise.  Units: w_st = Pχ/(2k_f) (Eq. 15).

    Parameters
    ----------
    params : TrackParams
        Damped, or undamped (then the radiation-condition limit of vanishing damping).
    alpha : number or array_like
        Velocity ratio α ≥ 0 (α = 0 is the static deflection).
    xi : number or array_like
        ξ = χ (x − vt): ξ > 0 ahead of the load.  ``alpha`` and ``xi`` broadcast together.
    layer : {"beam", "sleeper", "ballast"}
    digits : int, optional
        ``None``: float (numpy array, or float for scalar input).  An int: python-flint
        ``arb`` balls (an object array for array input) certified to ``digits`` digits by the
        precision path of ``residue_integral``.

    Returns
    -------
    float, ndarray or arb
        The (real) deflection.

    Raises
    ------
    ValueError
        Bad arguments; ``PoleOnRealAxisError`` (a ValueError) at a resonance (a double real
        pole, e.g. α exactly at a critical velocity of an undamped model).
    """
    params = _check_params(params)
    _check_layer(layer)
    if digits is not None:
        return _steady_precise(params, alpha, xi, layer, digits)
    a = _real_array(alpha, "alpha", nonnegative=True)
    x = _real_array(xi, "xi")
    scalar = a.ndim == 0 and x.ndim == 0
    A, X = np.broadcast_arrays(a, x)
    out = _float_integral(params, A.reshape(-1), X.reshape(-1), layer).reshape(A.shape)
    if scalar:
        return float(out.reshape(()))
    return out


#: below this |ξ| the batched (scaled) evaluation is replaced by a direct call at that ξ
_XI_TINY = 1e-6


def _float_integral(params, a: np.ndarray, x: np.ndarray, layer: str) -> np.ndarray:
    """w̃ at the pairs (α_i, ξ_i) through ``residue_integral`` (float mode), batched over both.

    ``residue_integral`` takes one ξ per call; the substitution u = p|ξ| makes every ξ ≠ 0 of
    one sign a single batched call at ξ = ±1:

        ∫ N(p)/D(p) e^{ipξ} dp = (1/|ξ|) ∫ Ñ(u)/D̃(u) e^{± iu} du,   ñ_k = n_k |ξ|^(−k),
        d̃_k = d_k |ξ|^(−k)

    (the radiation direction scales like D, so every pole keeps its side).  Rows are
    normalized by their largest denominator coefficient.
    """
    out = np.empty(a.shape)
    groups = [(x == 0, 0.0)]
    groups.append((x >= _XI_TINY, 1.0))
    groups.append((x <= -_XI_TINY, -1.0))
    tiny = (x != 0) & (np.abs(x) < _XI_TINY)
    for sel, sgn in groups:
        if np.any(sel):
            out[sel] = _batch(params, a[sel], x[sel], sgn, layer)
    for i in np.nonzero(tiny)[0]:
        out[i] = _batch(params, a[i:i + 1], x[i:i + 1], None, layer)[0]
    return out


def _batch(params, a, x, sgn, layer):
    """One residue_integral call for pairs (α, ξ) with ξ of sign ``sgn`` (0: ξ = 0; None: as is)."""
    ua, inv = np.unique(a, return_inverse=True)
    num = np.stack([8 * c for c in _float_coeffs(params, ua, _LAYERS[layer])], axis=1)[inv]
    den = np.stack(_float_coeffs(params, ua, "d3st"), axis=1)[inv]
    rd = np.stack(_float_radiation_dir(params, ua), axis=1)[inv]
    if sgn is None:
        xi_call, fac = float(x[0]), np.ones(1)
    elif sgn == 0:
        xi_call, fac = 0.0, np.ones(a.size)
    else:
        xi_call = sgn
        ax = np.abs(x)
        fac = 1.0 / ax
        num = num * ax[:, None] ** -np.arange(num.shape[1])
        den = den * ax[:, None] ** -np.arange(den.shape[1])
        rd = rd * ax[:, None] ** -np.arange(rd.shape[1])
    norm = np.abs(den).max(axis=1)
    num, den, rd = num / norm[:, None], den / norm[:, None], rd / norm[:, None]
    try:
        val = residue_integral(list(num.T), list(den.T), xi_call, radiation_dir=list(rd.T))
        return fac * np.atleast_1d(np.asarray(val)).reshape(-1).real / (2 * math.pi)
    except ValueError as err:
        if "could not reach" not in str(err):
            raise
    # some integral vanishes exactly (see _exact_zero_fallback)
    res = np.empty(a.size)
    for i in range(a.size):
        try:
            v = residue_integral(list(num[i]), list(den[i]), xi_call, radiation_dir=list(rd[i]))
            res[i] = fac[i] * complex(v).real / (2 * math.pi)
        except ValueError as err:
            if "could not reach" not in str(err):
                raise
            res[i] = _exact_zero_fallback(params, a[i], x[i], layer)
    return res


def _exact_zero_fallback(params, alpha, xi, layer):
    """The float residue sum where ``residue_integral`` cannot certify a relative accuracy.

    That happens where the integral vanishes exactly (undamped, every pole on the closing side
    real: the residues of the even integrand cancel in pairs, as for the supercritical
    Winkler beam at ξ = 0); the value returned is then at rounding level.
    """
    T = _steady_terms(params, np.array([float(alpha)]), layer)
    k, c, _ = _side_arrays(T, 0, xi >= 0)
    return float(_eval_side(k, c, [abs(float(xi))])[0])


def _steady_precise(params, alpha, xi, layer, digits):
    if isinstance(digits, bool) or not isinstance(digits, int) or digits < 1:
        raise ValueError(f"digits must be a positive integer, got {digits!r}")
    scalar = not isinstance(alpha, (list, tuple, np.ndarray)) and not isinstance(xi, (list, tuple, np.ndarray))
    al = np.asarray(alpha, dtype=object)
    xs = np.asarray(xi, dtype=object)
    A, X = np.broadcast_arrays(al, xs)
    out = np.empty(A.shape, dtype=object)
    cache = {}
    for idx in np.ndindex(A.shape):
        a = real_arg(A[idx], "alpha", nonnegative=True)
        x = real_arg(X[idx], "xi")
        if a not in cache:
            num = [c * 8 for c in _exact_coeffs(params, a, _LAYERS[layer])]
            den = _exact_coeffs(params, a, "d3st")
            rd = _exact_radiation_dir(params, a)
            cache[a] = (num, den, rd)
        num, den, rd = cache[a]
        # a few guard digits for the division by 2π and the real part
        val = residue_integral(num, den, x, digits=digits + 2, radiation_dir=rd)
        old = flint.ctx.prec
        flint.ctx.prec = max(old, int(3.33 * digits) + 64)
        try:
            out[idx] = val.real / (2 * flint.arb.pi())
        finally:
            flint.ctx.prec = old
    if scalar:
        return out.reshape(())[()]
    return out


def winkler_steady_deflection(alpha, xi):
    """Classical closed form for a force moving on an undamped Winkler beam (reference beam).

    Dimensionless as the paper (κ_eff = 1, w_st = Pχ/(2k_f)): w'''' + 4α² w'' + 4 w = 8 δ(ξ).
    For α < 1, with a = √(1 + α²), b = √(1 − α²):
    w̃ = e^{−b|ξ|}(cos(aξ)/b + sin(a|ξ|)/a).  For α > 1 (radiation condition), with
    k₁,₂ = √(2α² ± 2√(α⁴ − 1)): w̃ = −2 sin(k₁ξ)/(k₁√(α⁴ − 1)) ahead (ξ ≥ 0) and
    −2 sin(k₂ξ)/(k₂√(α⁴ − 1)) behind (ξ < 0).  α = 1 is the critical velocity (no steady state).
    """
    a = _real_array(alpha, "alpha", nonnegative=True)
    x = _real_array(xi, "xi")
    if np.any(a == 1):
        raise ValueError("alpha = 1 is the critical velocity of the Winkler beam: no steady state")
    A, X = np.broadcast_arrays(a, x)
    out = np.empty(A.shape)
    sub = A < 1
    if np.any(sub):
        aa = np.sqrt(1 + A[sub] ** 2)
        bb = np.sqrt(1 - A[sub] ** 2)
        xx = X[sub]
        out[sub] = np.exp(-bb * np.abs(xx)) * (np.cos(aa * xx) / bb + np.sin(aa * np.abs(xx)) / aa)
    sup = ~sub
    if np.any(sup):
        A4 = A[sup] ** 4
        s = np.sqrt(A4 - 1)
        k1 = np.sqrt(2 * A[sup] ** 2 + 2 * s)
        k2 = np.sqrt(2 * A[sup] ** 2 - 2 * s)
        xx = X[sup]
        out[sup] = np.where(xx >= 0, -2 * np.sin(k1 * xx) / (k1 * s), -2 * np.sin(k2 * xx) / (k2 * s))
    if a.ndim == 0 and x.ndim == 0:
        return float(out.reshape(()))
    return out


# ------------------------------------------------------------ exponential-sum representation
def _batched_roots(C: np.ndarray) -> np.ndarray:
    """Roots of each row of C (ascending coefficients, nonzero last), companion + Newton."""
    n = C.shape[1] - 1
    a = C[:, :n] / C[:, n:]
    M = np.zeros((C.shape[0], n, n), dtype=complex)
    M[:, 0, :] = -a[:, ::-1]
    M[:, np.arange(1, n), np.arange(n - 1)] = 1.0
    R = np.linalg.eigvals(M)
    dC = C[:, 1:] * np.arange(1, n + 1)
    for _ in range(3):
        f = _horner(C, R)
        df = _horner(dC, R)
        with np.errstate(all="ignore"):
            step = f / df
        R = R - np.where(np.isfinite(step), step, 0)
    return R


def _horner(C: np.ndarray, R: np.ndarray) -> np.ndarray:
    acc = np.zeros(R.shape, dtype=complex)
    for k in range(C.shape[1] - 1, -1, -1):
        acc = acc * R + C[:, k:k + 1]
    return acc


@dataclass(frozen=True, eq=False)
class _Terms:
    """w̃(ξ) = Re Σ_k c_k e^{i p_k ξ} over the poles of one side (per α): ξ ≥ 0 uses ``up``,
    ξ < 0 uses ``down``.  ``persistent`` marks undamped real poles (radiated waves)."""

    poles: np.ndarray       # (N, n)
    coef: np.ndarray        # (N, n): i·8·num/d3st' (upper) or −i·8·num/d3st' (lower), /2π·2π
    up: np.ndarray          # (N, n) bool
    persistent: np.ndarray  # (N, n) bool


def _steady_terms(params: TrackParams, alpha: np.ndarray, layer: str = "beam") -> _Terms:
    """Poles and residues of 8·num/d3st at each α (float), sides by the radiation rule."""
    den = np.stack(_float_coeffs(params, alpha, "d3st"), axis=1)
    num = np.stack([8 * c for c in _float_coeffs(params, alpha, _LAYERS[layer])], axis=1)
    rdir = np.stack(_float_radiation_dir(params, alpha), axis=1)
    N = alpha.size
    nmax = den.shape[1] - 1
    poles = np.full((N, nmax), np.nan + 0j)
    coef = np.zeros((N, nmax), dtype=complex)
    up = np.zeros((N, nmax), dtype=bool)
    pers = np.zeros((N, nmax), dtype=bool)
    nz = den != 0
    degs = nmax - np.argmax(nz[:, ::-1], axis=1)
    undamped = params.undamped
    for d in np.unique(degs):
        idx = np.nonzero(degs == d)[0]
        C = den[idx, :d + 1]
        R = _batched_roots(C)
        dC = C[:, 1:] * np.arange(1, d + 1)
        D1 = _horner(dC, R)
        Nv = _horner(num[idx], R)
        Rd = _horner(rdir[idx, :d + 1], R)
        with np.errstate(all="ignore"):
            v = -Rd / D1
        scale = np.maximum(np.abs(R), 1.0)
        near = np.abs(R.imag) <= 1e-9 * scale
        side = np.where(near, v.imag > 0, R.imag > 0)
        res = Nv / D1
        poles[idx, :d] = R
        coef[idx, :d] = np.where(side, 1j * res, -1j * res)
        up[idx, :d] = side
        pers[idx, :d] = near & undamped
    return _Terms(poles, coef, up, pers)


def _side_arrays(T: _Terms, i: int, upper: bool):
    """(k, c, persistent) of the terms for ξ = ±η, η ≥ 0 written as Re Σ c e^{ikη}, Im k ≥ 0."""
    ok = np.isfinite(T.poles[i])
    sel = ok & (T.up[i] if upper else ~T.up[i])
    k = T.poles[i][sel] if upper else -T.poles[i][sel]
    c = T.coef[i][sel]
    per = T.persistent[i][sel]
    if np.any(per):
        k = np.where(per, k.real + 0j, k)
    return k, c, per


def _eval_side(k, c, eta, deriv=0):
    E = np.exp(1j * np.outer(eta, k))
    f = (c * (1j * k) ** deriv)[None, :] * E
    return f.sum(axis=1).real


def _refine_extreme(k, c, eta0, lo, hi, sign):
    """Newton on f'(η) = 0 from η0 inside [lo, hi]; sign = +1 for max, −1 for min."""
    x = eta0
    for _ in range(30):
        f1 = _eval_side(k, c, [x], 1)[0]
        f2 = _eval_side(k, c, [x], 2)[0]
        if sign * f2 >= 0 or f2 == 0:
            break
        step = -f1 / f2
        xn = min(max(x + step, lo), hi)
        if abs(xn - x) <= 1e-14 * max(1.0, abs(x)):
            x = xn
            break
        x = xn
    return x


@dataclass(frozen=True)
class _SideExtremes:
    vmax: float
    emax: float   # η of the max (inf: approached far away)
    vmin: float
    emin: float
    truncated: float  # bound on what a longer scan could add (0 if complete)


def _side_extremes(k, c, per, *, points_per_wave=24, tol=1e-12, max_points=400_000):
    """Global max and min of f(η) = Re Σ c e^{ikη} over η ≥ 0 (η = 0 included)."""
    if k.size == 0:
        return _SideExtremes(0.0, math.inf, 0.0, math.inf, 0.0)
    mag = np.abs(c)
    total = mag.sum()
    relevant = mag > 1e-9 * total
    kr = np.abs(k.real[relevant])
    kmax = max(float(kr.max()) if kr.size else 0.0, 1e-3)
    gam = np.where(per, 0.0, np.maximum(k.imag, 0.0))
    dec = ~per
    h = 2 * math.pi / kmax / points_per_wave
    # decay length: the scan ends where the decaying envelope is negligible
    env_end = 0.0
    if np.any(dec & relevant):
        g = gam[dec & relevant]
        m = mag[dec & relevant]
        gmin = max(float(g.min()), 1e-300)
        env_end = float(np.log(max(m.sum(), 1e-300) / (tol * total)) / gmin) if gmin > 0 else math.inf
        env_end = max(env_end, 0.0)
    pers_amp = float(mag[per].sum())
    X = min(env_end, h * max_points)
    X = max(X, 20 * h)
    n = int(math.ceil(X / h)) + 1
    best_max, best_min = (-math.inf, 0.0), (math.inf, 0.0)
    chunk = 20_000
    for s in range(0, n, chunk):
        eta = np.arange(s, min(n, s + chunk)) * h
        f = _eval_side(k, c, eta)
        i1, i0 = int(np.argmax(f)), int(np.argmin(f))
        if f[i1] > best_max[0]:
            best_max = (float(f[i1]), float(eta[i1]))
        if f[i0] < best_min[0]:
            best_min = (float(f[i0]), float(eta[i0]))
    Xend = (n - 1) * h
    trunc = float((mag[dec] * np.exp(-gam[dec] * Xend)).sum()) if np.any(dec) else 0.0
    out = []
    for (val, e0), sign in ((best_max, 1), (best_min, -1)):
        lo, hi = max(e0 - h, 0.0), e0 + h
        e = _refine_extreme(k, c, e0, lo, hi, sign)
        v = float(_eval_side(k, c, [e])[0])
        if sign * v < sign * val:
            e, v = e0, val
        if pers_amp > 0 and pers_amp > sign * v:
            # the radiated waves' amplitude sum is approached far from the load
            e, v = math.inf, sign * pers_amp
        out.append((v, e))
    if trunc <= tol * total:
        trunc = 0.0
    return _SideExtremes(out[0][0], out[0][1], out[1][0], out[1][1], trunc)


def _global_extremes(T: _Terms, i: int, **kw):
    """(max, ξ_max, min, ξ_min, tail) of w̃ over the whole beam at row i."""
    ku, cu, pu = _side_arrays(T, i, True)
    kd, cd, pd = _side_arrays(T, i, False)
    up = _side_extremes(ku, cu, pu, **kw)
    dn = _side_extremes(kd, cd, pd, **kw)
    if up.vmax >= dn.vmax:
        vmax, xmax = up.vmax, up.emax
    else:
        vmax, xmax = dn.vmax, -dn.emax
    if up.vmin <= dn.vmin:
        vmin, xmin = up.vmin, up.emin
    else:
        vmin, xmin = dn.vmin, -dn.emin
    return vmax, xmax, vmin, xmin, max(up.truncated, dn.truncated)


# -------------------------------------------------------------------------- steady shapes
@dataclass(frozen=True, eq=False)
class SteadyShape(TableMixin):
    """Deflection shapes w̃, ũ_s, ũ_b over ξ at one α (Sec. 3.3)."""

    params: TrackParams
    alpha: float
    xi: np.ndarray = field(repr=False)
    w: np.ndarray = field(repr=False)
    u_s: np.ndarray = field(repr=False)
    u_b: np.ndarray = field(repr=False)

    table_title = "Steady-state deflection shapes"

    def to_records(self) -> list[dict]:
        return [{"xi": float(a), "w": float(b), "u_s": float(c), "u_b": float(d)}
                for a, b, c, d in zip(self.xi, self.w, self.u_s, self.u_b)]


def steady_shape(params: TrackParams, alpha, xi) -> SteadyShape:
    """Beam, sleeper and ballast steady deflections at one α over an array of ξ.

    Same definitions as :func:`steady_deflection` (which this calls per layer).
    """
    a = float(_real_array(alpha, "alpha", nonnegative=True))
    x = _real_array(xi, "xi").reshape(-1)
    vals = [steady_deflection(params, a, x, layer=lay) for lay in ("beam", "sleeper", "ballast")]
    return SteadyShape(params, a, x, *vals)


# ----------------------------------------------------------------------- parametric sweep
@dataclass(frozen=True, eq=False)
class SteadySweep(TableMixin):
    """Parametric analysis of the steady state (Figs. 5, 9–12).

    Attributes
    ----------
    params : TrackParams
        The model as analysed (its damping is the damping used).
    alphas : ndarray
    w_max, xi_max : ndarray
        Global maximum of w̃ over the beam and where (±inf: the supremum of undamped radiated
        waves, approached far from the load).
    w_min, xi_min : ndarray
        Global minimum and where.
    w_active : ndarray
        w̃(0), the deflection at the active point (AP).
    tail : ndarray
        Bound on what a longer ξ-scan could still change (0 when the scan is complete).
    layer : str
    """

    params: TrackParams
    alphas: np.ndarray = field(repr=False)
    w_max: np.ndarray = field(repr=False)
    xi_max: np.ndarray = field(repr=False)
    w_min: np.ndarray = field(repr=False)
    xi_min: np.ndarray = field(repr=False)
    w_active: np.ndarray = field(repr=False)
    tail: np.ndarray = field(repr=False)
    layer: str = "beam"

    table_title = "Steady-state parametric analysis"

    @property
    def damping(self) -> tuple:
        return self.params.damping

    def to_records(self) -> list[dict]:
        return [{"alpha": float(a), "w_max": float(b), "xi_max": float(c), "w_min": float(d),
                 "xi_min": float(e), "w_active": float(f)}
                for a, b, c, d, e, f in zip(self.alphas, self.w_max, self.xi_max, self.w_min,
                                            self.xi_min, self.w_active)]

    def curve(self, name: str) -> np.ndarray:
        """``"max"``, ``"min"`` or ``"active"``."""
        return {"max": self.w_max, "min": self.w_min, "active": self.w_active}[name]


def parametric_sweep(params: TrackParams, alphas, *, layer: str = "beam", progress=None,
                     verify: bool = True, max_points: int = 400_000, chunk: int = 64) -> SteadySweep:
    """Global max/min of the steady deflection over the beam and at the active point, per α.

    Parameters
    ----------
    params : TrackParams
        Damped, or undamped (radiation limit; the radiated waves then do not decay and the
        supremum over the beam includes their amplitude sum).
    alphas : array_like
        Velocity ratios α > 0.
    layer : {"beam", "sleeper", "ballast"}
    progress : bool or None
        tqdm progress bar (None: the session default, see :mod:`trackstab_exact.progress`).
    verify : bool
        Recompute w̃(0) and each extreme at finite ξ with ``residue_integral`` (through
        :func:`steady_deflection`) and check the exponential-sum representation against it.
    max_points : int
        Cap on the ξ-grid per side (lightly damped waves decay slowly); the result's ``tail``
        bounds what was left out.

    Returns
    -------
    SteadySweep
    """
    params = _check_params(params)
    _check_layer(layer)
    al = _real_array(alphas, "alphas", positive=True).reshape(-1)
    n = al.size
    out = np.zeros((6, n))
    from tqdm.auto import tqdm

    bar = tqdm(total=n, desc="steady sweep", unit="α", disable=not _resolve_progress(progress))
    try:
        for s in range(0, n, chunk):
            a = al[s:s + chunk]
            T = _steady_terms(params, a, layer)
            for j in range(a.size):
                out[:5, s + j] = _global_extremes(T, j, max_points=max_points)
            out[5, s:s + a.size] = _active(T)
            bar.update(a.size)
    finally:
        bar.close()
    vmax, xmax, vmin, xmin, tail, act = out
    if verify:
        _verify(params, al, layer, act, vmax, xmax, vmin, xmin)
        act = steady_deflection(params, al, 0.0, layer=layer)
    return SteadySweep(params, al, vmax, xmax, vmin, xmin, np.atleast_1d(act), tail, layer)


def _active(T: _Terms) -> np.ndarray:
    c = np.where(np.isfinite(T.poles) & T.up, T.coef, 0)
    return c.sum(axis=1).real


def _verify(params, al, layer, act, vmax, xmax, vmin, xmin):
    ref = np.atleast_1d(steady_deflection(params, al, 0.0, layer=layer))
    scale = np.maximum(np.maximum(np.abs(vmax), np.abs(vmin)), 1e-300)
    bad = np.abs(ref - act) > 1e-7 * scale
    for vals, xs in ((vmax, xmax), (vmin, xmin)):
        fin = np.isfinite(xs)
        if np.any(fin):
            r = np.atleast_1d(steady_deflection(params, al[fin], xs[fin], layer=layer))
            bad[fin] |= np.abs(r - vals[fin]) > 1e-7 * scale[fin]
    if np.any(bad):
        i = int(np.argmax(bad))
        raise RuntimeError(
            f"parametric_sweep: the pole-residue representation disagrees with residue_integral "
            f"at alpha = {al[i]!r} for {params} (ill-conditioned roots?)")


# ------------------------------------------------------------ pseudocritical candidates
def _resultant_roots(params: TrackParams, prec: int):
    """Complex roots ᾱ (acb) of the resonance resultant without the factors ᾱ and μb ᾱ − ηs,
    with the double root p̄(ᾱ) from :mod:`trackstab_exact.resonance`'s exact system."""
    from trackstab_exact import resonance as res

    S = res._build_system(params)
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        out = []
        for kind, data in S.sources:
            if kind == "generic":
                g, u, v = data
                uu = flint.acb_poly([flint.acb(c) for c in u.coeffs()])
                vv = flint.acb_poly([flint.acb(c) for c in v.coeffs()])
                for r, _m in res._to_fmpz_poly(g).complex_roots():
                    out.append((r, -vv(r) / uu(r)))
            elif kind == "field":
                g, G = data
                c0 = flint.acb_poly([flint.acb(c) for c in G[0].coeffs()])
                for r, _m in res._to_fmpz_poly(g).complex_roots():
                    out.append((r, -c0(r)))
        return out
    finally:
        flint.ctx.prec = old


def _asymptote_pair(params: TrackParams) -> list:
    """The two roots ᾱ of the ballast-shear pair, by continuation in ηs ([] if ηs = 0).

    For ηs > 0 the resultant has two roots more than for ηs = 0; followed along ηs·t, t → 0,
    they tend to ᾱ = 0 (like t ηs/μb), all others to the ηs = 0 roots.
    """
    if params.eta_s == 0:
        return []

    # the resultant once as a polynomial in (ᾱ, s = ηs): Res_p̄(F, ∂F/∂p̄) with symbolic ηs
    ctx = flint.fmpq_mpoly_ctx.get(("x", "a", "s"), "lex")
    x, a, s = ctx.gens()
    vals = [flint.fmpq(v.numerator, v.denominator) for v in params.undamped_copy().as_tuple()]
    vals[4] = s
    F = gen.F_undamped(*vals)
    Fm = ctx.from_dict({})
    for j, row in enumerate(F):
        for k, c in enumerate(row):
            if hasattr(c, "derivative") or c != 0:
                Fm = Fm + c * x ** j * a ** k
    Rs = Fm.resultant(Fm.derivative("x"), "x")
    es = params.eta_s
    mu_b = params.mu_b

    def roots(t):
        """Roots ᾱ of the resultant at ηs·t without the factors ᾱ and μb ᾱ − ηs t (float)."""
        st = es * t
        sv = flint.fmpq(st.numerator, st.denominator)
        d = Rs.subs({"s": sv}).to_dict()
        deg = max(e[1] for e in d)
        cs = [flint.fmpq(0)] * (deg + 1)
        for e, v in d.items():
            cs[e[1]] = v
        R = flint.fmpq_poly(cs)
        # drop ᾱ = 0 and the leading-coefficient line μb ᾱ = ηs t exactly (no double roots there)
        xa = flint.fmpq_poly([0, 1])
        while R(0) == 0:
            R = R // xa
        line = flint.fmpq_poly([-sv, flint.fmpq(mu_b.numerator, mu_b.denominator)])
        while st != 0 and (R % line).is_zero():
            R = R // line
        c = np.array([float(v) for v in R.coeffs()])
        return np.roots(c[::-1] / np.abs(c).max())

    # start where the extra pair is tiny (|ᾱ| ~ ηs t/μb) and the others are near the ηs = 0 roots
    base = np.abs(roots(Fraction(0)))
    scale = float(base[base > 0].min()) if np.any(base > 0) else 1.0
    t = Fraction(1)
    while float(es * t / mu_b) > 1e-7 * scale:
        t /= 2
    if t < Fraction(1, 2 ** 40):
        raise RuntimeError("pseudocritical_candidates: ηs/μb too large for the continuation start")
    r = roots(t)
    extra = r[np.abs(r) < 1e-3 * scale]
    if extra.size != 2:
        raise RuntimeError(f"pseudocritical_candidates: expected two extra roots near ᾱ = 0 for small ηs, "
                           f"found {extra.size}")
    t0 = t
    return [_follow(roots, complex(e), t0) for e in extra]


def _follow(roots, cur: complex, t: Fraction) -> complex:
    """Follow one root of ``roots(t)`` from t up to 1 (secant predictor in log t, first step
    ∝ t; the step is halved while the nearest root is not clearly the nearest)."""
    prev = None
    step = Fraction(8)
    def snap(v: Fraction) -> Fraction:  # keep t on a dyadic grid: exact arithmetic stays small
        return min(Fraction(1), max(Fraction(math.ceil(v * 2 ** 48), 2 ** 48), t + Fraction(1, 2 ** 48)))

    while t < 1:
        tn = snap(t * step)
        for _depth in range(30):
            nxt = roots(tn)
            if prev is None:
                pred = cur * float(tn / t)
            else:
                lt, ltn = math.log(t), math.log(tn)
                pred = cur + (cur - prev[1]) * (ltn - lt) / (lt - prev[0])
            dist = np.abs(nxt - pred)
            i = int(np.argmin(dist))
            d = np.sort(dist)
            if d[0] < 0.25 * d[1]:
                break
            tn = snap((t + tn) / 2)
        else:
            raise RuntimeError("pseudocritical_candidates: the ηs continuation of the shear-asymptote pair "
                               "is ambiguous (it meets another root)")
        ratio = tn / t
        if ratio < 1 + Fraction(1, 2 ** 20):
            raise RuntimeError("pseudocritical_candidates: the ηs continuation of the shear-asymptote pair "
                               "is ambiguous (it meets another root)")
        step = min(Fraction(8), ratio * ratio) if _depth == 0 else ratio
        prev = (math.log(t), cur)
        cur, t = complex(nxt[i]), tn
    return cur



@dataclass(frozen=True)
class PseudocriticalCandidate:
    """A complex stationary point of the dispersion curves near the real α axis (beyond the paper).

    Attributes
    ----------
    alpha : mpmath.mpc
        α = √ᾱ (principal, Re α > 0, Im α > 0 representative of a conjugate pair), ᾱ a complex
        root of Res_p̄(d3st, ∂d3st/∂p̄) (undamped).
    p : mpmath.mpc
        The double root p of d3st at that ᾱ (Re p > 0).
    window : (float, float)
        Re α ∓ 3 |Im α|: where the extremes of the sweep that it explains are expected.
    """

    alpha: mpmath.mpc
    p: mpmath.mpc
    window: tuple

    @property
    def alpha_re(self) -> float:
        return float(self.alpha.real)

    @property
    def alpha_im(self) -> float:
        return float(self.alpha.imag)


#: half-width of a candidate's window in units of |Im α|
WINDOW_FACTOR = 3


def pseudocritical_candidates(params: TrackParams, *, digits: int = 15) -> list:
    """Exact pseudocritical candidates: complex roots of the resonance resultant (beyond the paper).

    The resonances of the moving force are the real double roots (α, p) of the undamped
    d3st (Sec. 3.3); their α are the real positive roots ᾱ of R(ᾱ) = Res_p̄(F, ∂F/∂p̄)
    (:mod:`trackstab_exact.resonance`).  The *complex* roots with Re ᾱ > 0 are complex
    stationary points of α_k(p) (dα/dp = −∂_p d3st/∂_α d3st = 0): near-misses of a resonance.
    Each one is listed with its window Re α ∓ 3|Im α| where the steady-state extremes it
    produces lie (tested against :func:`parametric_sweep` on the paper's cases).  For ηs > 0 the
    pair that follows the ballast-shear asymptote √(ηs/μb) (identified by continuation in
    ηs, :func:`_asymptote_pair`) is excluded: it is not seen in the beam deflection.

    Parameters
    ----------
    params : TrackParams
        μs, μb, κp, κb, ηs, ηN (damping ignored).
    digits : int
        Digits of α and p (Arb enclosures of the roots at the matching precision).

    Returns
    -------
    list of PseudocriticalCandidate, sorted by Re α.
    """
    params = _check_params(params).undamped_copy()
    if isinstance(digits, bool) or not isinstance(digits, int) or digits < 1:
        raise ValueError(f"digits must be a positive integer, got {digits!r}")
    prec = int(digits * 3.33) + 30
    roots = _resultant_roots(params, prec)
    try:
        skip = _asymptote_pair(params)
    except RuntimeError as err:
        warnings.warn(f"{err}; no root is excluded as the shear-asymptote pair", UserWarning, stacklevel=2)
        skip = []
    out = []
    with mpmath.workdps(digits + 5):
        for r, pb in roots:
            if r.imag.contains(0) or not (r.imag > 0):
                continue
            if not (r.real > 0):
                continue
            rc = complex(r.mid())
            if any(abs(rc - z) <= 1e-6 * abs(z) for z in skip):
                continue
            a = mpmath.sqrt(mpmath.mpc(r.real.mid().str(digits + 5, radius=False),
                                       r.imag.mid().str(digits + 5, radius=False)))
            pbm = mpmath.mpc(pb.real.mid().str(digits + 5, radius=False),
                             pb.imag.mid().str(digits + 5, radius=False))
            p = mpmath.sqrt(pbm)
            if p.real < 0:
                p = -p
            w = WINDOW_FACTOR * abs(float(a.imag))
            out.append(PseudocriticalCandidate(+a, +p, (float(a.real) - w, float(a.real) + w)))
    out.sort(key=lambda c: c.alpha_re)
    return out


# ------------------------------------------------------------- pseudocritical velocities
@dataclass(frozen=True)
class PseudocriticalVelocity:
    """One critical (CV), false critical (FCV) or pseudocritical (PCV) velocity (Table 3).

    Attributes
    ----------
    label : str
        ``"CV1"``…``"CV3"``, ``"FCV"``, ``"PCV1"``, ``"PCV2"``…
    kind : str
        ``"CV"``, ``"FCV"`` or ``"PCV"``.
    alpha : float
        The velocity ratio: the exact resonance for CV/FCV; for a PCV the α of the largest
        |extreme| of w̃ over the beam.
    alpha_max, alpha_min, alpha_active : float or None
        α of the local maximum of max_ξ w̃, of the local minimum of min_ξ w̃ and of the
        local maximum of |w̃(0)| in the region (largest of each if several) (undamped CV/FCV: the resonance itself,
        where the deflection diverges).  ``None`` if that curve has no extreme there.
    grid_alphas : tuple
        The same three α as found on the coarse grid (step ``step``, the paper's α-step).
    extremes : tuple
        All local extremes found in the region: (curve, α refined, value, α on the grid).
    ambiguous : bool
        The paper's "ambiguous": on the coarse grid (the paper's α-step) the three extremes do
        not fall at the same α.
    spread : float
        max − min of the three refined α.
    damping : tuple
        (ηp, ηb, ηf) used in the sweep.
    candidate : complex or None
        For a PCV, the exact candidate α (:func:`pseudocritical_candidates`) of the region.
    """

    label: str
    kind: str
    alpha: float
    alpha_max: float | None
    alpha_min: float | None
    alpha_active: float | None
    grid_alphas: tuple
    extremes: tuple
    ambiguous: bool
    spread: float
    damping: tuple
    candidate: complex | None = None


@dataclass(frozen=True, eq=False)
class PseudocriticalAnalysis(TableMixin):
    """The CVs, FCVs and PCVs of one parameter set (a sequence of :class:`PseudocriticalVelocity`).

    Attributes
    ----------
    params : TrackParams
        As analysed (its damping is the sweep's).
    items : tuple of PseudocriticalVelocity, sorted by α
    sweep : SteadySweep
        The coarse sweep.
    other_extremes : tuple
        Local extremes of the sweep outside every CV/FCV/PCV region: (curve, α, value).
    step, refine : float
    """

    params: TrackParams
    items: tuple
    sweep: SteadySweep = field(repr=False)
    other_extremes: tuple = ()
    step: float = 1e-3
    refine: float = 1e-4

    def __len__(self):
        return len(self.items)

    def __iter__(self):
        return iter(self.items)

    def __getitem__(self, i):
        return self.items[i]

    @property
    def table_title(self) -> str:  # type: ignore[override]
        return (f"Critical and pseudocritical velocities (steady-state sweep, damping "
                f"{tuple(float(d) for d in self.params.damping)}) for {self.params}")

    def by_label(self, label: str) -> PseudocriticalVelocity:
        for it in self.items:
            if it.label == label:
                return it
        raise KeyError(label)

    def to_records(self) -> list[dict]:
        def f(x):
            return "" if x is None else round(x, 6)

        rows = []
        for it in self.items:
            rows.append({"label": it.label, "kind": it.kind, "alpha": round(it.alpha, 6),
                         "alpha_max": f(it.alpha_max), "alpha_min": f(it.alpha_min),
                         "alpha_active": f(it.alpha_active),
                         "grid": "/".join("-" if x is None else f"{x:.6g}" for x in it.grid_alphas),
                         "ambiguous": it.ambiguous,
                         "spread": round(it.spread, 6),
                         "candidate": "" if it.candidate is None else
                         f"{it.candidate.real:.5f}{it.candidate.imag:+.5f}i",
                         "damping": "/".join(f"{float(d):g}" for d in it.damping)})
        return rows


def _local_extremes(al, y, kind):
    """Indices of interior local maxima (kind=+1) or minima (−1) of y on the grid al."""
    s = kind * y
    i = np.nonzero((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:]))[0] + 1
    return i


def _refine_alpha(P, layer, a0, da, curve, kind, levels=2):
    """Refine a local extreme of a sweep curve around a0 on grids of step da, da/10, …"""
    a = a0
    for lev in range(levels):
        h = da / (10 ** lev)
        grid = np.round(a + h * np.arange(-10, 11), 12)
        grid = grid[grid > 0]
        S = parametric_sweep(P, grid, layer=layer, progress=False)
        y = S.curve(curve)
        if kind == 0:
            j = int(np.argmax(np.abs(y)))
        else:
            j = int(np.argmax(kind * y))
        a = float(grid[j])
        val = float(y[j])
    return a, val


def pseudocritical_velocities(params: TrackParams, *, damping=None, alpha_range=None,
                              step=1e-3, refine=1e-4, layer: str = "beam",
                              progress=None) -> PseudocriticalAnalysis:
    """Critical, false critical and pseudocritical velocities from the steady-state sweep.

    A coarse :func:`parametric_sweep` over ``alpha_range`` (step ``step``) finds the local
    extremes of max_ξ w̃, min_ξ w̃ and |w̃(0)|; each is refined on grids of step ``refine`` and
    ``refine``/10.  Regions: the exact resonances (:func:`~trackstab_exact.resonance.critical_velocities`,
    CV/FCV) and the exact candidates (:func:`pseudocritical_candidates`, PCV), each owning the
    extremes inside its window (CV/FCV: ±max(2 %, 5 steps); PCV: Re α ± 3|Im α|, at least
    ±5 steps; both at least ±min(25 %, 1.5 η) of α with damping η, since damping moves the
    extremes; windows are cut halfway to the neighbouring region).  PCVs are numbered by the
    critical velocities that are missing (CV1, CV2, CV3: the branches of the dispersion
    curves), so Case 2 (only CV3) has PCV1 and PCV2.

    Parameters
    ----------
    params : TrackParams
    damping : None, "params" or number
        ``None`` (default): undamped, radiation limit (ηp = ηb = ηf = 0, as Fig. 5 states; this
        reproduces Table 3).  ``"params"``: the damping of ``params``.  A number η: equal
        damping ηp = ηb = ηf = η.
    alpha_range : (lo, hi), optional
        Default (step, 1.15 × the largest resonance or candidate).
    step, refine : float
        Coarse step and first refinement step (the second is refine/10).

    Returns
    -------
    PseudocriticalAnalysis
    """
    from trackstab_exact.resonance import critical_velocities

    params = _check_params(params)
    _check_layer(layer)
    step = float(real_arg(step, "step", positive=True))
    refine = float(real_arg(refine, "refine", positive=True))
    if damping is None:
        P = params.undamped_copy()
    elif isinstance(damping, str) and damping == "params":
        P = params
    else:
        eta = real_arg(damping, "damping", nonnegative=True)
        P = params.with_damping(eta)
    res = critical_velocities(params.undamped_copy(), digits=15)
    cands = pseudocritical_candidates(params)
    if alpha_range is None:
        top = max([float(r.alpha) for r in res] + [c.alpha_re for c in cands] + [0.1])
        lo, hi = step, 1.15 * top
    else:
        lo, hi = (float(v) for v in real_range(alpha_range, "alpha_range", positive=True))
    n = int(math.floor((hi - lo) / step)) + 1
    if n > 200_000:
        raise ValueError(f"alpha_range/step gives {n} points; increase step")
    grid = np.round(lo + step * np.arange(n), 12)
    # avoid evaluating exactly at an undamped resonance
    if P.undamped:
        for r in res:
            grid = grid[np.abs(grid - float(r.alpha)) > 1e-9]
    S = parametric_sweep(P, grid, layer=layer, progress=progress)

    # regions
    regions = []
    # damping moves the extremes away from the undamped resonances / candidates: widen by O(η)
    shift = min(0.25, 1.5 * float(max(P.damping)))
    for r in res:
        a = float(r.alpha)
        regions.append({"kind": r.kind, "label": f"CV{r.branch}" if r.kind == "CV" else "FCV",
                        "center": a, "half": max(0.02 * a, 5 * step, shift * a), "cand": None})
    present = {r.branch for r in res if r.kind == "CV"}
    missing = [k for k in (1, 2, 3) if k not in present]
    for j, c in enumerate(cands):
        lab = f"PCV{missing[j]}" if len(cands) == len(missing) else f"PCV{j + 1}"
        regions.append({"kind": "PCV", "label": lab, "center": c.alpha_re,
                        "half": max(WINDOW_FACTOR * abs(c.alpha_im), 5 * step, shift * c.alpha_re),
                        "cand": complex(c.alpha)})
    regions.sort(key=lambda g: g["center"])
    for i, g in enumerate(regions):
        a_lo, a_hi = g["center"] - g["half"], g["center"] + g["half"]
        if i > 0:
            a_lo = max(a_lo, 0.5 * (regions[i - 1]["center"] + g["center"]))
        if i + 1 < len(regions):
            a_hi = min(a_hi, 0.5 * (regions[i + 1]["center"] + g["center"]))
        g["lo"], g["hi"] = a_lo, a_hi

    def in_undamped_resonance(a):
        return P.undamped and any(g["kind"] != "PCV" and g["lo"] <= a <= g["hi"] for g in regions)

    found = []  # (curve, alpha refined, value, alpha on the grid)
    for curve, kind in (("max", 1), ("min", -1), ("active", 0)):
        y = S.curve(curve)
        ys = np.abs(y) if kind == 0 else y
        floor = 1e-8 * float(np.abs(y).max())
        for i in _local_extremes(S.alphas, ys, 1 if kind == 0 else kind):
            if abs(y[i]) <= floor:
                continue  # numerical zeros (e.g. w̃(0) ≈ 0 between resonances, undamped)
            if in_undamped_resonance(float(S.alphas[i])):
                continue  # undamped, the curves diverge at the resonance itself
            a, v = _refine_alpha(P, layer, float(S.alphas[i]), refine, curve, kind)
            found.append((curve, a, v, float(S.alphas[i])))
    # undamped resonances: the curves diverge there; do not count the grid points next to them
    items, used = [], set()
    for g in regions:
        inside = [e for e in found if g["lo"] <= e[1] <= g["hi"]]
        for e in inside:
            used.add(e)
        if g["kind"] in ("CV", "FCV") and P.undamped:
            am = an = aa = g["center"]
            grid3 = (am, an, aa)
        else:
            am, gm = _pick(inside, "max", 1)
            an, gn = _pick(inside, "min", -1)
            aa, ga = _pick(inside, "active", 0)
            grid3 = (gm, gn, ga)
        alphas = [x for x in (am, an, aa) if x is not None]
        spread = (max(alphas) - min(alphas)) if alphas else 0.0
        gl = [x for x in grid3 if x is not None]
        ambiguous = bool(gl) and (max(gl) - min(gl)) > 0.5 * step
        if g["kind"] == "PCV":
            best = _pick(inside, ("max", "min"), 0)[0]
            alpha = best if best is not None else g["center"]
        else:
            alpha = g["center"]
        items.append(PseudocriticalVelocity(
            label=g["label"], kind=g["kind"], alpha=float(alpha), alpha_max=am, alpha_min=an,
            alpha_active=aa, grid_alphas=grid3, extremes=tuple(sorted(inside, key=lambda e: e[1])),
            ambiguous=ambiguous, spread=float(spread),
            damping=P.damping, candidate=g["cand"]))
    others = tuple(sorted((e for e in found if e not in used), key=lambda e: e[1]))
    return PseudocriticalAnalysis(P, tuple(items), S, others, step, refine)


def _pick(extremes, curve, kind):
    """(α refined, α on the grid) of the most extreme entry of ``curve`` (a name or names)."""
    names = (curve,) if isinstance(curve, str) else curve
    sel = [e for e in extremes if e[0] in names]
    if not sel:
        return None, None
    if kind == 0:
        e = max(sel, key=lambda e: abs(e[2]))
    else:
        e = max(sel, key=lambda e: kind * e[2])
    return float(e[1]), float(e[3])

"""Steady-state deflection under a moving force (Secs. 3.3, Eqs. 44–58) and its closed-form limits.

In the moving frame ξ = χ(x − vt) the force ηC = 1 gives, with the Fourier convention
∂/∂ξ → ip (inverse (1/2π)∫ … e^{ipξ} dp),

    W(p) = 8 ηC d2st/d3st,   V(p) = 8 ηC C12st/d3st,   U(p) = 8 ηC C13st/d3st      (Eq. 58)

(Cramer's rule for the right-hand side (8 ηC, 0, 0); C12, C13 the cofactors, generated as
``nVst``, ``nUst``).  Hence

    w̃(ξ) = (1/2π) ∫ W e^{ipξ} dp = (4 ηC/π) K_st(ξ),    K_st(ξ) = ∫ d2st/d3st e^{ipξ} dp,

i.e. the factor is 8/(2π) = 4/π, consistent with Eq. 38 at q → 0 (W̃(0, q) ≈ 4 ηC K/(iqπ)).
For ξ ≥ 0 the contour closes above, for ξ < 0 below (residues at the zeros of d3st;
:func:`trackstab_exact.equivalent_flexibility.residue_integral`).  Undamped, real poles are assigned
by the radiation condition (:mod:`~trackstab_exact.steady.coefficients`); with that rule the
undamped result is the limit of the damped one.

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
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import flint
import numpy as np

from trackstab_exact.core.checks import check_digits
from trackstab_exact.guards import check_params
from trackstab_exact.core.numbers import real_arg
from trackstab_exact.core.precision import bits_for_digits, workprec
from trackstab_exact.equivalent_flexibility import residue_integral
from trackstab_exact.params import TrackParams
from trackstab_exact.results import TableMixin
from trackstab_exact.steady.arguments import LAYERS, check_layer, real_array
from trackstab_exact.steady.coefficients import (exact_coeffs, exact_radiation_dir, float_coeffs,
                                                 float_radiation_dir)
from trackstab_exact.steady.terms import steady_terms

__all__ = ["steady_deflection", "winkler_steady_deflection", "SteadyShape", "steady_shape"]

#: below this |ξ| the batched (scaled) evaluation is replaced by a direct call at that ξ
_XI_TINY = 1e-6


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

    Examples
    --------
    The static limit: three springs in series under a Winkler beam, w̃(0) = κ_eff^(−3/4).

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case2")                 # μs = 6, μb = 35, κp = 30, κb = 7, undamped
    >>> k_eff = 1 / (1 / 30 + 1 / 7 + 1)
    >>> abs(steady_deflection(P, 0, 0) - k_eff ** -0.75) < 1e-12
    True
    >>> w = steady_deflection(P, "3/10", "3/2", digits=30)     # a certified arb ball
    >>> abs(float(w) - steady_deflection(P, 0.3, 1.5)) < 1e-12
    True
    """
    params = check_params(params)
    check_layer(layer)
    if digits is not None:
        return _steady_precise(params, alpha, xi, layer, digits)
    a = real_array(alpha, "alpha", nonnegative=True)
    x = real_array(xi, "xi")
    scalar = a.ndim == 0 and x.ndim == 0
    A, X = np.broadcast_arrays(a, x)
    out = _float_integral(params, A.reshape(-1), X.reshape(-1), layer).reshape(A.shape)
    if scalar:
        return float(out.reshape(()))
    return out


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
    groups = [(x == 0, 0.0), (x >= _XI_TINY, 1.0), (x <= -_XI_TINY, -1.0)]
    tiny = (x != 0) & (np.abs(x) < _XI_TINY)
    for sel, sgn in groups:
        if np.any(sel):
            out[sel] = _batch(params, a[sel], x[sel], sgn, layer)
    for i in np.nonzero(tiny)[0]:
        out[i] = _batch(params, a[i:i + 1], x[i:i + 1], None, layer)[0]
    return out


def _scaled_rows(params, a, x, sgn, layer):
    """(num, den, radiation dir, ξ of the call, factor) for one batched ``residue_integral`` call."""
    ua, inv = np.unique(a, return_inverse=True)
    num = np.stack([8 * c for c in float_coeffs(params, ua, LAYERS[layer])], axis=1)[inv]
    den = np.stack(float_coeffs(params, ua, "d3st"), axis=1)[inv]
    rd = np.stack(float_radiation_dir(params, ua), axis=1)[inv]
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
    return num / norm[:, None], den / norm[:, None], rd / norm[:, None], xi_call, fac


def _batch(params, a, x, sgn, layer):
    """One residue_integral call for pairs (α, ξ) with ξ of sign ``sgn`` (0: ξ = 0; None: as is)."""
    num, den, rd, xi_call, fac = _scaled_rows(params, a, x, sgn, layer)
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
    T = steady_terms(params, np.array([float(alpha)]), layer)
    return float(T.side(0, xi >= 0)([abs(float(xi))])[0])


def _steady_precise(params, alpha, xi, layer, digits):
    check_digits(digits)
    scalar = not isinstance(alpha, (list, tuple, np.ndarray)) and not isinstance(xi, (list, tuple, np.ndarray))
    A, X = np.broadcast_arrays(np.asarray(alpha, dtype=object), np.asarray(xi, dtype=object))
    out = np.empty(A.shape, dtype=object)
    cache = {}
    for idx in np.ndindex(A.shape):
        a = real_arg(A[idx], "alpha", nonnegative=True)
        x = real_arg(X[idx], "xi")
        if a not in cache:
            num = [c * 8 for c in exact_coeffs(params, a, LAYERS[layer])]
            cache[a] = (num, exact_coeffs(params, a, "d3st"), exact_radiation_dir(params, a))
        num, den, rd = cache[a]
        # a few guard digits for the division by 2π and the real part
        val = residue_integral(num, den, x, digits=digits + 2, radiation_dir=rd)
        with workprec(max(flint.ctx.prec, bits_for_digits(digits + 2))):
            out[idx] = val.real / (2 * flint.arb.pi())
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

    Examples
    --------
    >>> bool(winkler_steady_deflection(0.5, 0) == 1 / np.sqrt(1 - 0.5 ** 2))     # w̃(0) = 1/√(1 − α²)
    True
    """
    a = real_array(alpha, "alpha", nonnegative=True)
    x = real_array(xi, "xi")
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


@dataclass(frozen=True, eq=False)
class SteadyShape(TableMixin):
    """Deflection shapes w̃, ũ_s, ũ_b over ξ at one α (Sec. 3.3)."""

    params: TrackParams
    alpha: float
    xi: np.ndarray = field(repr=False)
    w: np.ndarray = field(repr=False)
    u_s: np.ndarray = field(repr=False)
    u_b: np.ndarray = field(repr=False)

    guarantee: ClassVar[str] = "a-posteriori: each value by residue_integral in float mode, to its rtol"

    table_title = "Steady-state deflection shapes"

    def table_rows(self) -> list[dict]:
        return [{"xi": float(a), "w": float(b), "u_s": float(c), "u_b": float(d)}
                for a, b, c, d in zip(self.xi, self.w, self.u_s, self.u_b)]


def steady_shape(params: TrackParams, alpha, xi) -> SteadyShape:
    """Beam, sleeper and ballast steady deflections at one α over an array of ξ.

    Same definitions as :func:`steady_deflection` (which this calls per layer).

    Examples
    --------
    The steady-state shapes of rail (w) and ballast (u_b) at ξ = −2, 0 and 2 from a load moving
    at α = 0.3 on Case 4 (damping 0.01):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> s = steady_shape(P, "0.3", [-2.0, 0.0, 2.0])
    >>> [round(float(w), 6) for w in s.w], [round(float(u), 6) for u in s.u_b]
    ([31.339046, 29.450472, 7.454668], [1.758118, 0.427085, -0.453314])
    """
    a = float(real_array(alpha, "alpha", nonnegative=True))
    x = real_array(xi, "xi").reshape(-1)
    vals = [steady_deflection(params, a, x, layer=lay) for lay in ("beam", "sleeper", "ballast")]
    return SteadyShape(params, a, x, *vals)

"""The Green's sum S(α, q̄), the flexibility K(0, q) = −2πS and Z(α, q̄) (Eqs. 96–98, 112).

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

A vehicle
---------
A vehicle of apparent mass η_v(q̄) = num(q̄)/den(q̄) on a contact of compliance c = 1/(2κc)
(:mod:`trackstab_exact.vehicles`; c = 0 rigid) has the characteristic function
Φ(q) = π den(q̄) + 2 q̄² num(q̄)(K(0, q) + π c).  With K = −2πS,

    Φ/(π den) = 1 − Z_v,      **Z_v(α, q̄) = η_v(q̄) q̄² (4S − 2c) = 4 η_v q̄² S − η_v q̄²/κc**,

Eq. 98 with ηM replaced by η_v(q̄); for the rigid mass (η_v = ηM) Z_v is Z_c.  The pole-free form
is Φ/π = den − den·Z_v, and den·Z_v = num(q̄) q̄² (4S − 2c) is :func:`z_from_sum` with
num(q̄) in the place of ηM (:func:`characteristic_from_sum`).
"""

from __future__ import annotations

from dataclasses import dataclass

import flint
import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.core.checks import check_alpha, check_digits, check_rtol, positive
from trackstab_exact.guards import check_params
from trackstab_exact.core.numbers import GaussianRational, to_acb, to_arb, to_complex_fraction
from trackstab_exact.core.polyroots import continued_roots, horner, horner_derivs
from trackstab_exact.core.precision import EPS64, PrecisionNotReached, bits_for_digits, digits_for_rtol, escalate, workprec
from trackstab_exact.green.arguments import complex_array, vehicle_argument
from trackstab_exact.green.model import GreenModel, green_model
from trackstab_exact.params import TrackParams
from trackstab_exact.vehicles.characteristic import poly_value

__all__ = ["green_sum", "green_flexibility", "z_function", "green_characteristic", "FloatSums", "float_sums",
           "ball_sum", "checked_float_sums", "recompute_doubtful", "z_from_sum", "characteristic_from_sum"]

_EPS = EPS64


# =============================================================================== float core
@dataclass(frozen=True)
class FloatSums:
    """S(α, q̄) at many q̄ (float) with what the error estimate and the callers need.

    ``S`` the sums, ``err`` the estimated relative error, ``margin`` the smallest |Re λ|/δλ over
    the roots whose terms matter, ``lam`` (N, n) the roots of H, ``terms`` R(λ)/H'(λ) per root.
    """

    S: np.ndarray
    err: np.ndarray
    margin: np.ndarray
    lam: np.ndarray
    terms: np.ndarray


def float_sums(model: GreenModel, qbar: np.ndarray, *, coarse: int = 16) -> FloatSums:
    """S(α, q̄) = Σ_{Re λ>0} R(λ)/H'(λ) vectorized, with an a-posteriori error estimate.

    The error model: a root is known to δλ = 2ε Σ_k|h_k||λ|^k/|H'(λ)| (or the last Newton
    step, if larger), propagated through R/H'; a root whose side is uncertain (|Re λ| < 100 δλ)
    adds its whole term |R/H'|, since it might belong to the other side.  (Far out, the roots
    near λ ≈ iq/α of the foundation layers are barely off the axis and their side is uncertain
    in float, but their terms are tiny: this keeps such points in float.)  Calibrated against
    ball arithmetic the estimate is pessimistic by about 10–100×.
    """
    h = model.h(qbar)
    r = model.r(qbar)
    lam, last = continued_roots(h, coarse)
    Hv, dH, d2H = horner_derivs(h, lam, 2)
    Rv, dR = horner_derivs(r, lam)
    with np.errstate(all="ignore"):
        terms = Rv / dH
        habs = horner(np.abs(h), np.abs(lam))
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
    return FloatSums(S=S, err=err, margin=mm, lam=lam, terms=terms)


# =============================================================================== precision core
def _ball_sum_at(params, alpha, qbar, digits, prec):
    """One attempt at ``prec`` bits: the acb sum (PrecisionNotReached when it does not decide)."""
    target = bits_for_digits(digits)
    Pa = params.as_tuple(to_arb)
    al = to_arb(alpha)
    qb = to_acb(qbar)
    hh = [flint.acb(x) for x in gen.h(al, qb, *Pa)]
    if alpha * alpha * params.mu_b == params.eta_s:
        hh = hh[1:]
    Hp = flint.acb_poly(list(reversed(hh)))
    Rp = flint.acb_poly(list(reversed([flint.acb(x) for x in gen.r(al, qb, *Pa)])))
    dH = Hp.derivative()
    cf = [complex(c.mid()) for c in hh]          # descending: cf[0] leads
    bound = max([1.0] + [2 * abs(cf[j] / cf[0]) ** (1.0 / j) for j in range(1, len(cf)) if cf[j]])
    # root radius tied to the working precision, so that raising it sharpens the roots
    tol = flint.arb(2) ** (-max(target + 16, (3 * prec) // 4)) * flint.arb(bound)
    try:
        lams = Hp.roots(tol=tol, maxprec=4 * prec)
    except ValueError as e:
        raise PrecisionNotReached(reason=str(e)) from None
    s = flint.acb(0)
    for lam in lams:
        if lam.real > 0:
            s += Rp(lam) / dH(lam)
        elif not lam.real < 0:
            raise PrecisionNotReached(reason="a root of H lies on the imaginary axis within its enclosure")
    if s.is_finite() and s.rel_accuracy_bits() >= target:
        return s
    raise PrecisionNotReached(reason=f"result not accurate to {digits} digits at {prec} bits")


def ball_sum(params: TrackParams, alpha, qbar: GaussianRational, digits: int, maxprec: int | None = None):
    """S(α, q̄) as an acb ball with ``digits`` correct significant digits.

    Roots of H isolated by python-flint (``acb_poly.roots``), each root's side of the
    imaginary axis decided rigorously, R/H' summed in ball arithmetic; the precision doubles
    (:func:`~trackstab_exact.core.precision.escalate`) until the result's radius meets the
    target, up to ``maxprec`` bits (default: the package's cap), then
    :class:`~trackstab_exact.errors.PrecisionCapReached` (a ValueError).
    """
    return escalate(lambda prec: _ball_sum_at(params, alpha, qbar, digits, prec), digits,
                    start_bits=max(64, bits_for_digits(digits) + 16), cap=maxprec,
                    what=f"Green's sum at q̄ = {complex(qbar)}",
                    hint="a root of H on the imaginary axis means Z is undefined there — add damping")


def recompute_doubtful(params, a_ex, qbar, S, err, tol):
    """Recompute in ball arithmetic the points whose error estimate exceeds ``tol`` (array/scalar).

    ``S`` and ``err`` are updated in place and returned.
    """
    bad = ~(err <= tol)
    if bad.any():
        tmin = float(np.min(np.broadcast_to(tol, err.shape)[bad]))
        fd = digits_for_rtol(max(tmin, 1e-30))
        for i in np.nonzero(bad)[0]:
            S[i] = complex(ball_sum(params, a_ex, to_complex_fraction(complex(qbar[i]), "qbar"), fd))
            err[i] = 10.0 ** (-fd)
    return S, err


def checked_float_sums(params: TrackParams, a_ex, qbar: np.ndarray, rtol: float, *, coarse: int = 16) -> FloatSums:
    """Float S with the precision fallback for the points whose estimate exceeds ``rtol`` (1-D qbar)."""
    fs = float_sums(green_model(params, a_ex), qbar, coarse=coarse)
    recompute_doubtful(params, a_ex, qbar, fs.S, fs.err, rtol)
    return fs


def z_from_sum(S, qbar, eta_M, kappa_c=None):
    """Z_c = 4 ηM q̄² S − ηM q̄²/κc (Eq. 98; no spring term when ``kappa_c`` is None).

    Works for numpy arrays and for python-flint balls alike (pass numbers of that type).
    """
    z = 4 * eta_M * qbar * qbar * S
    if kappa_c is not None:
        z = z - eta_M * qbar * qbar / kappa_c
    return z


def characteristic_from_sum(S, qbar, den, num, kappa_c=None):
    """(den(q̄), den(q̄)·Z_v(q̄)) of a vehicle from the Green's sum S (Eq. 98 closed with η_v).

    Φ/π = den − den·Z_v is the vehicle's characteristic function over π (pole-free: no division
    by den), Z_v = (den·Z_v)/den its D-decomposition curve; den·Z_v = num(q̄) q̄² (4S − 1/κc) is
    :func:`z_from_sum` with num(q̄) in the place of ηM.  For the rigid mass (den = [1],
    num = [ηM]) the pair is (1, Z_c), bit for bit.

    Parameters
    ----------
    S, qbar : numbers or arrays
        The Green's sum at q̄ (numpy, or python-flint balls).
    den, num : sequences
        Coefficients of den(q̄), num(q̄), ascending, in the same number type
        (:attr:`~trackstab_exact.vehicles.Vehicle.den_coeffs`, ``num_coeffs`` converted).
    kappa_c : number or None
        Contact stiffness κc (None: rigid contact).

    Examples
    --------
    >>> D, U = characteristic_from_sum(0.1 + 0.2j, 0.5j, [0.5, 0.4, 30.0], [30.0, 24.0, 900.0])
    >>> abs((D - U) - (D - (30 + 24 * 0.5j + 900 * 0.5j**2) * (0.5j)**2 * 4 * (0.1 + 0.2j))) < 1e-12
    True
    """
    return poly_value(den, qbar), z_from_sum(S, qbar, poly_value(num, qbar), kappa_c)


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

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> s = green_sum(P, "0.4637", 0.3j, digits=20)          # a certified ball
    >>> s.rel_accuracy_bits() >= 66
    True
    >>> abs(green_sum(P, "0.4637", 0.3j) - complex(s)) < 1e-10 * abs(complex(s))   # the float path
    True
    """
    params = check_params(params)
    digits = check_digits(digits, allow_none=True)
    a = check_alpha(alpha)
    if digits is not None:
        if np.ndim(qbar) == 0:
            return ball_sum(params, a, to_complex_fraction(qbar, "qbar"), digits)
        return [ball_sum(params, a, to_complex_fraction(x, "qbar"), digits) for x in np.ravel(qbar)]
    rtol = check_rtol(rtol)
    qb = complex_array(qbar, "qbar")
    shape = qb.shape
    fs = checked_float_sums(params, a, qb.ravel(), rtol)
    S, err = fs.S, fs.err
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

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> from trackstab_exact import flexibility
    >>> K = flexibility(P, 0.4637, 0.3)                       # residues of d2/d3 (Eq. 37)
    >>> abs(green_flexibility(P, "0.4637", 0.3) - K) < 1e-10 * abs(K)   # roots of H (Eq. 98)
    True
    """
    if digits is not None:
        digits = check_digits(digits)
        if np.ndim(q) == 0:
            qq = to_complex_fraction(q, "q")
            s = green_sum(params, alpha, GaussianRational(-qq.im, qq.re), digits=digits + 1)
            with workprec(bits_for_digits(digits + 1)):
                return -2 * flint.arb.pi() * s
        return [green_flexibility(params, alpha, x, digits=digits) for x in np.ravel(q)]
    qa = complex_array(q, "q")
    S = green_sum(params, alpha, 1j * qa, rtol=rtol)
    return -2 * np.pi * S


def _vehicle_balls(vehicle):
    """den, num and κc of a vehicle as arb balls at the working precision (None: rigid contact)."""
    kc = vehicle.kappa_c
    return ([to_arb(c) for c in vehicle.den_coeffs], [to_arb(c) for c in vehicle.num_coeffs],
            None if kc is None else to_arb(kc))


def _vehicle_floats(vehicle):
    """den, num and κc of a vehicle in float64 (None: rigid contact)."""
    kc = vehicle.kappa_c
    return ([float(c) for c in vehicle.den_coeffs], [float(c) for c in vehicle.num_coeffs],
            None if kc is None else float(kc))


def z_function(params, alpha, qbar, eta_M, *, kappa_c=None, digits=None, rtol=1e-10):
    """Z(α, q̄) of Eq. 98 (sign restored): Z = 4 ηM q̄² S = −(4ηM q̄²/h0) Σ R(λ_i)/Π(λ_k − λ_i).

    On q̄ = iq (real q), Z(α, iq) = 2 ηM q² K(0, q)/π exactly.  With ``kappa_c`` the contact
    spring's term is included: Z_c = Z − ηM q̄²/κc (the characteristic equation stays Z_c = 1).
    For a vehicle (``eta_M`` a :class:`~trackstab_exact.vehicles.Vehicle`) it is
    Z_v = η_v(q̄) q̄² (4S − 2c) with its apparent mass η_v = num/den and contact compliance
    c = 1/(2κc): the characteristic equation Φ = π den (1 − Z_v) = 0 (module docstring); Z_v is
    infinite at a zero of den (a suspension without damper, on the imaginary axis).
    Float mode returns numpy complex; ``digits=int`` an acb ball (list for arrays).

    Examples
    --------
    >>> from trackstab_exact import TrackParams, TwoMassOscillator
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> from trackstab_exact import flexibility
    >>> q = 0.3
    >>> z = z_function(P, "0.4637", 1j * q, 60)
    >>> bool(abs(z - 2 * 60 * q**2 * flexibility(P, 0.4637, q) / np.pi) < 1e-10 * abs(z))   # Z = 2ηM q² K/π
    True
    >>> v = TwoMassOscillator(30, 30, "0.5", "0.2")
    >>> zv = z_function(P, "0.4637", 1j * q, v)
    >>> bool(abs(zv - v.equivalent_mass(q) * 2 * q**2 * flexibility(P, 0.4637, q) / np.pi) < 1e-10 * abs(zv))
    True
    """
    vehicle = vehicle_argument(eta_M, kappa_c)
    if digits is not None:
        digits = check_digits(digits)
        if np.ndim(qbar) != 0:
            return [z_function(params, alpha, x, vehicle, digits=digits) for x in np.ravel(qbar)]
        qq = to_complex_fraction(qbar, "qbar")
        s = green_sum(params, alpha, qq, digits=digits + 2)
        with workprec(bits_for_digits(digits + 2)):
            D, U = characteristic_from_sum(s, to_acb(qq), *_vehicle_balls(vehicle))
            return U / D
    qb = complex_array(qbar, "qbar")
    S = green_sum(params, alpha, qb, rtol=rtol)
    D, U = characteristic_from_sum(S, qb, *_vehicle_floats(vehicle))
    with np.errstate(divide="ignore", invalid="ignore"):
        return U / D


def green_characteristic(params, alpha, q, eta_M, *, kappa_c=None, digits=None, rtol=1e-10):
    """The characteristic function Φ(q) = π den(q̄)(1 − Z_v(α, q̄)) of a vehicle, by the Green's route.

    Φ(q) = π den(q̄) + 2 q̄² num(q̄)(K(0, q) + π c) (q̄ = iq; Eqs. 38, 95, 98 closed with the
    vehicle's apparent mass η_v = num/den, :mod:`trackstab_exact.vehicles`) with K = −2πS from
    the roots of H (:func:`green_sum`): the independent twin of
    ``vehicle.characteristic(q, flexibility(params, alpha, q))`` (residues of d2/d3, Eq. 37).
    Pole-free: computed as π (den − den·Z_v) (:func:`characteristic_from_sum`), finite at the
    zeros of den.  For a rigid mass in rigid contact it is π − 2ηM q² K(0, q).

    Parameters
    ----------
    params : TrackParams;  alpha : number > 0
    q : number or array
        Frequency (real, or complex with Im q < 0 on the unstable side).
    eta_M : number or Vehicle
        ηM of a rigid mass, or a vehicle (:class:`~trackstab_exact.vehicles.RigidMass`,
        :class:`~trackstab_exact.vehicles.TwoMassOscillator`).
    kappa_c : number or None
        Contact stiffness of a rigid mass given by ηM (with a vehicle: None or its own).
    digits, rtol :
        Float or precision mode, as :func:`green_sum`.

    Examples
    --------
    >>> from trackstab_exact import TrackParams, TwoMassOscillator, flexibility
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> v = TwoMassOscillator(30, 30, "0.5", "0.2", kappa_c="94.25049")
    >>> q = np.array([0.05, 0.3, 2.0])
    >>> phi = green_characteristic(P, "0.46", q, v)
    >>> bool(np.allclose(phi, v.characteristic(q, flexibility(P, 0.46, q)), rtol=1e-10, atol=0))
    True
    """
    vehicle = vehicle_argument(eta_M, kappa_c)
    if digits is not None:
        digits = check_digits(digits)
        if np.ndim(q) != 0:
            return [green_characteristic(params, alpha, x, vehicle, digits=digits) for x in np.ravel(q)]
        qq = to_complex_fraction(q, "q")
        qb = GaussianRational(-qq.im, qq.re)
        s = green_sum(params, alpha, qb, digits=digits + 2)
        with workprec(bits_for_digits(digits + 2)):
            D, U = characteristic_from_sum(s, to_acb(qb), *_vehicle_balls(vehicle))
            return flint.arb.pi() * (D - U)
    qa = complex_array(q, "q")
    qb = 1j * qa
    S = green_sum(params, alpha, qb, rtol=rtol)
    D, U = characteristic_from_sum(S, qb, *_vehicle_floats(vehicle))
    return np.pi * (D - U)

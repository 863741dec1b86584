"""The public evaluators: flexibility (Eq. 37, vectorized, float tiers or ball arithmetic) and
residue_integral (the general residue integral of a rational function of p)."""

from __future__ import annotations

import dataclasses

from flint import acb
from flint import acb_poly
from flint import arb
import numpy as np

from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import certified

from trackstab_exact.core.checks import check_digits, check_rtol
from trackstab_exact.guards import check_params
from .args import exact_complex, exact_real, gauss_binary
from .ball import CAP_HINT, BallPolys, acb_from_gauss, ball_residues, flexibility_balls
from trackstab_exact.core.precision import bits_for_digits, cap_for, digits_for_rtol, escalate
from trackstab_exact.errors import PrecisionNotReached
from .float_batch import flexibility_float, float_core
from .float_discs import pole_seeds
from .model import model_for
from .values import FLEXIBILITY_STATS, FlexibilityValues


def flexibility(params, alpha, q, xi=0, *, digits=None, derivative=False, radiation=False,
                progress=None, rtol=1e-10, return_info=False, maxprec=None):
    """Equivalent flexibility K(ξ, q) of Eq. 37 by residues (Eqs. 36–38, 43).

    Parameters
    ----------
    params : TrackParams
    alpha : number or array
        Velocity ratio α ≥ 0 (Eq. 11).  Float mode: scalar or numpy array broadcastable with q.
    q : number or array
        Laplace frequency (time factor e^{iqτ}); complex allowed (the inverse-Laplace contour runs
        at Im q = −a < 0).
    xi : real
        Position ξ relative to the mass.  ξ ≥ 0 closes the contour in the upper half p-plane,
        ξ < 0 in the lower one.
    digits : int or None
        None → float mode (numpy, complex results); an int → precision mode, python-flint
        ``acb`` balls whose radius guarantees ``digits`` significant digits.
    derivative : False, True or "both"
        True → (K, ∂K/∂q); "both" → (K, ∂K/∂q, ∂K/∂α), analytic from the residues
        (dp_k/dq = −∂_q d3/∂_p d3 at p_k).
    radiation : bool
        Assign poles on the real axis to the half plane they move to under vanishing positive
        damping (see the module docstring).  Without it such a pole raises
        :class:`PoleOnRealAxisError`.
    progress : bool or None
        tqdm bar (None: the session default, see :mod:`trackstab_exact.progress`) over the points recomputed in precision mode (float mode) or over q (precision).
    rtol : float
        Float mode: points whose a-posteriori relative error estimate exceeds ``rtol`` are
        recomputed in precision mode (``fallback_digits`` = digits of rtol + 3).
    return_info : bool
        Float mode: also return a :class:`FlexibilityInfo`.
    maxprec : int, optional
        Cap of the working precision (bits); default
        :func:`~trackstab_exact.core.precision.precision_cap` ``(digits)``,
        max(8192, 64·digits + 4096).

    Notes
    -----
    Float mode reads float α, q exactly as binary numbers (the fallback evaluates at the same
    binary value); precision mode reads floats through their shortest repr (0.1 → 1/10), like
    every other exact input.

    Returns
    -------
    complex, FlexibilityValues, CertifiedBall, list or tuple
        Float mode: a complex number for scalar ``alpha`` and ``q``, else a
        :class:`~trackstab_exact.equivalent_flexibility.values.FlexibilityValues` array of their
        broadcast shape; with ``derivative`` the tuple (K, ∂K/∂q) or (K, ∂K/∂q, ∂K/∂α); with
        ``return_info`` the pair (result, :class:`FlexibilityInfo`).  Precision mode: an ``acb``
        ball that prints the digits it certifies (with ``derivative`` a tuple of balls) for scalar
        ``alpha`` and ``q``, else a flat list of them over the broadcast (α, q) pairs.

    Examples
    --------
    Case 4 at damping 0.01, α = 0.5: the flexibility under the load at q = 1, certified to 15
    digits, then float values along q and the q-derivative (the inputs of the stability analysis):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> flexibility(P, "0.5", 1, digits=15)
    [-0.434173050401261 +/- ...] + [-0.678675184553422 +/- ...]j
    >>> K = flexibility(P, 0.5, [0.5, 1.0, 2.0])
    >>> [complex(round(z.real, 6), round(z.imag, 6)) for z in K.values]
    [(-0.649397-2.263367j), (-0.434173-0.678675j), (-0.176345-0.21698j)]
    >>> K, Kq = flexibility(P, 0.5, 1.0, derivative=True)
    >>> f"{K:.6g}  {Kq:.6g}"
    '-0.434173-0.678675j  0.505073+1.1543j'
    """
    check_params(params)
    progress = _resolve_progress(progress)
    if derivative not in (False, True, "both"):
        raise ValueError(f"derivative must be False, True or 'both', got {derivative!r}")
    xi_f = exact_real(xi, "xi", binary_float=digits is None)
    model = model_for(params)
    if digits is not None:
        digits = check_digits(digits)
        ev = _BallEvaluator(model, xi_f, digits, derivative, radiation, cap_for(maxprec, digits))
        return ev.values(alpha, q, progress)
    return _float_mode(params, model, alpha, q, xi_f, derivative=derivative, radiation=radiation,
                       rtol=rtol, return_info=return_info, maxprec=maxprec, progress=progress)


@dataclasses.dataclass(frozen=True)
class _BallEvaluator:
    """The precision-mode settings of one :func:`flexibility` call (exact ξ, digits, derivative
    flag, radiation rule, precision cap)."""

    model: object
    xi: object
    digits: int
    derivative: object
    radiation: bool
    maxprec: int

    def value(self, alpha, q):
        """Certified ball (or tuple of balls) at one (α, q) (exact, or read exactly)."""
        return self.exact_value(exact_real(alpha, "alpha", nonnegative=True), exact_complex(q, "q"))

    def exact_value(self, a, qq, seeds=None):
        """The same at the exact α = ``a`` (Fraction) and q = ``qq`` (GaussianRational);
        ``seeds``: float approximations of the poles there
        (:class:`~trackstab_exact.equivalent_flexibility.float_discs.PoleSeeds`), or None."""
        return _balls(flexibility_balls(self.model, a, qq, self.xi, self.digits, self.derivative,
                                        self.radiation, self.maxprec, seeds), self.digits)

    def values(self, alpha, q, progress):
        """One value for scalar α and q, else a flat list over the broadcast (α, q) pairs (the
        poles of all points at one α seeded together, :func:`pole_seeds`)."""
        if np.ndim(alpha) == 0 and np.ndim(q) == 0:
            return self.value(alpha, q)
        A, Q = np.broadcast_arrays(np.asarray(alpha, dtype=object), np.asarray(q, dtype=object))
        alphas = [exact_real(a_, "alpha", nonnegative=True) for a_ in A.ravel()]
        qs = [exact_complex(q_, "q") for q_ in Q.ravel()]
        seeds = pole_seeds(self.model, alphas, qs)
        it = range(len(qs))
        if progress:
            from tqdm import tqdm
            it = tqdm(it, desc="flexibility", leave=False)
        return [self.exact_value(alphas[i], qs[i], seeds[i]) for i in it]


def _float_array(x, name, dtype, exact):
    """``x`` as a numpy array of ``dtype``, entries numpy cannot convert read by ``exact``."""
    try:
        return np.asarray(x, dtype=dtype)
    except (TypeError, ValueError):
        return np.asarray([dtype(exact(v, name)) for v in np.ravel(x)]).reshape(np.shape(x))


def _float_alpha(alpha):
    """α as a finite, non-negative float array (float mode)."""
    A = _float_array(alpha, "alpha", float, exact_real)
    if not np.all(np.isfinite(A)):
        raise ValueError("alpha must be finite")
    if np.any(A < 0):
        raise ValueError("alpha must be >= 0")
    return A


def _float_q(q):
    """q as a finite complex array (float mode)."""
    Q = _float_array(q, "q", complex, exact_complex)
    if not np.all(np.isfinite(Q)):
        raise ValueError("q must be finite")
    return Q


def _float_mode(params, model, alpha, q, xi_f, *, derivative, radiation, rtol, return_info, maxprec,
                progress):
    """Float mode of :func:`flexibility`: the tiered batch over the broadcast (α, q), results in
    the inputs' shape (complex for scalars, FlexibilityValues for arrays without derivatives)."""
    rtol = check_rtol(rtol)
    fallback_digits = digits_for_rtol(rtol)
    scalar_out = np.ndim(alpha) == 0 and np.ndim(q) == 0
    A, Q = np.broadcast_arrays(_float_alpha(alpha), _float_q(q))
    shape = Q.shape
    K, dKq, dKa, info = flexibility_float(model, A.ravel(), Q.ravel(), float(xi_f), derivative,
                                          radiation, rtol, fallback_digits, cap_for(maxprec, fallback_digits), progress)

    def shaped(x):
        if scalar_out:
            return complex(x[0])
        return x.reshape(shape)

    if derivative is True:
        res = (shaped(K), shaped(dKq))
    elif derivative == "both":
        res = (shaped(K), shaped(dKq), shaped(dKa))
    else:
        res = shaped(K)
        if not scalar_out:
            res = FlexibilityValues(res, params=params, alpha=A.reshape(shape) if np.ndim(alpha) else float(A.flat[0]),
                                    q=Q.reshape(shape), xi=float(xi_f))
    if return_info:
        return res, _shaped_info(info, shape)
    return res


def _shaped_info(info, shape):
    """The per-point arrays of a FlexibilityInfo reshaped to the inputs' shape."""
    return dataclasses.replace(info, rel_error=info.rel_error.reshape(shape),
                               rel_error_float64=info.rel_error_float64.reshape(shape),
                               fallback=info.fallback.reshape(shape),
                               min_im_margin=info.min_im_margin.reshape(shape),
                               min_separation=info.min_separation.reshape(shape),
                               cancellation=info.cancellation.reshape(shape),
                               tier=info.tier.reshape(shape))


def _balls(res, digits):
    """Precision-mode results as balls that print the digits they certify."""
    if isinstance(res, tuple):
        return tuple(certified(x, digits) for x in res)
    return certified(res, digits)


def residue_integral(num, den, xi=0, *, digits=None, radiation_dir=None, rtol=1e-10,
                     maxprec=None):
    """∫_{−∞}^{∞} num(p)/den(p) e^{ipξ} dp by residues at the zeros of ``den``.

    Parameters
    ----------
    num, den : sequences of coefficients (ascending powers of p)
        Float mode: each entry a scalar or numpy array (a batch; all broadcast together).
        Precision mode: numbers convertible to ``acb`` (exact inputs are exact; ``acb`` balls keep
        their radius).  Requires deg num ≤ deg den − 2 (or ξ ≠ 0 and deg num ≤ deg den − 1).
    xi : real
        ξ ≥ 0 closes in the upper half plane, ξ < 0 in the lower one.
    digits : int or None
        None → float mode (complex / complex array); int → an ``acb`` ball with ``digits`` digits.
    radiation_dir : sequence of coefficients or None
        ∂den/∂η along a damping direction: a pole on the real axis goes to the side of
        Im(−∂_η den/∂_p den) > 0.  Without it such a pole raises :class:`PoleOnRealAxisError`.

    rtol : float
        Float mode: points whose a-posteriori error estimate exceeds ``rtol`` are recomputed in
        precision mode, reading the float coefficients as exact binary numbers (the result is
        then the integral for exactly those coefficients).

    Returns
    -------
    complex, ndarray or CertifiedBall
        Float mode: a complex number (an array for array coefficients); precision mode: an
        ``acb`` ball that prints the digits it certifies.

    Examples
    --------
    ∫ e^{ipξ}/(1 + p²) dp = π e^{−|ξ|}: π at ξ = 0 (a certified ball, then a float), π/e at ξ = 1.

    >>> residue_integral([1], [1, 0, 1], digits=15)
    [3.14159265358979 +/- ...]
    >>> residue_integral([1], [1, 0, 1], digits=30)
    [3.14159265358979323846264338328 +/- ...] + [+/- ...]j
    >>> round(residue_integral([1], [1, 0, 1]).real, 12)
    3.14159265359
    >>> round(residue_integral([1], [1, 0, 1], 1).real, 12)
    1.155727349791
    """
    xi_f = exact_real(xi, "xi", binary_float=digits is None)
    if len(den) < 2:
        raise ValueError("den must have degree >= 1")
    if digits is not None:
        digits = check_digits(digits)
        return _residue_integral_ball(num, den, xi_f, digits, radiation_dir, cap_for(maxprec, digits))
    return _residue_integral_float(num, den, xi_f, radiation_dir, rtol, maxprec)


def _residue_integral_ball(num, den, xi_f, digits, radiation_dir, maxprec):
    """Precision mode of :func:`residue_integral`: ball attempts at rising precision up to ``maxprec``."""
    bits = bits_for_digits(digits)
    K = escalate(lambda prec: _residue_attempt(num, den, xi_f, radiation_dir, prec, bits, maxprec),
                 digits, start_bits=bits + 32, cap=maxprec, hint=CAP_HINT)
    return certified(K, digits)


def _acb_coeffs(cs, name):
    """Coefficients as ``acb`` (balls kept, other entries read exactly), trailing zeros dropped."""
    out = []
    for j, c in enumerate(cs):
        if isinstance(c, (acb, arb)):
            out.append(acb(c))
        else:
            out.append(acb_from_gauss(exact_complex(c, f"{name}[{j}]")))
    return out


def _trimmed(cs):
    """``cs`` without its trailing (exactly) zero coefficients."""
    while cs and cs[-1].is_zero():
        cs.pop()
    return cs


def _check_ball_degrees(dc, nc, xi_f):
    """den of degree ≥ 1 with a leading ball away from 0 (else more precision), and deg num
    small enough for the integral to converge."""
    if len(dc) < 2:
        raise ValueError("den has degree < 1")
    if dc[-1].contains(0):
        raise PrecisionNotReached()
    dd = len(dc) - 1
    nd = len(nc) - 1
    if nd > dd - 2 and not (xi_f != 0 and nd <= dd - 1):
        raise ValueError(f"deg num = {nd} too large for deg den = {dd}: the integral does not converge")


def _residue_attempt(num, den, xi_f, radiation_dir, prec, bits, maxprec):
    """One ball-arithmetic evaluation at working precision ``prec``; raises
    PrecisionNotReached (with a suggested precision) if the result has fewer than ``bits``."""
    close_up = xi_f >= 0
    dc = _trimmed(_acb_coeffs(den, "den"))
    nc = _trimmed(_acb_coeffs(num, "num"))
    _check_ball_degrees(dc, nc, xi_f)
    D = acb_poly(dc)
    Nn = acb_poly(nc) if nc else acb_poly([0])
    real_poly = all(c.imag.is_zero() for c in dc)
    Rd = acb_poly(_acb_coeffs(radiation_dir, "radiation_dir")) if radiation_dir is not None else None
    out, _roots = ball_residues(BallPolys(D, Nn, [], Rd), xi_f, prec, maxprec, None, bits,
                                real_poly=real_poly, radiation=Rd is not None)
    return out[0]


@dataclasses.dataclass(frozen=True)
class _FloatRows:
    """The float-mode batch of :func:`residue_integral`: one row of coefficients (ascending
    powers) per point for the numerator, the denominator and the radiation direction (or
    None), and the batch's shape."""

    num: np.ndarray
    den: np.ndarray
    direction: np.ndarray | None
    shape: tuple


def _float_rows(num, den, radiation_dir):
    """The coefficient sequences broadcast together into rows of finite complex numbers."""
    arrs = [np.asarray(c, dtype=complex) for c in list(num) + list(den)]
    if radiation_dir is not None:
        arrs += [np.asarray(c, dtype=complex) for c in radiation_dir]
    b = np.broadcast_arrays(*arrs)
    flat = [x.ravel() for x in b]
    nn = len(num)
    nd = len(den)
    Nm = np.stack(flat[:nn], axis=1) if nn else np.zeros((flat[0].size, 1), complex)
    C = np.stack(flat[nn:nn + nd], axis=1)
    Rd = np.stack(flat[nn + nd:], axis=1) if radiation_dir is not None else None
    for x in flat:
        if not np.all(np.isfinite(x)):
            raise ValueError("coefficients must be finite")
    return _FloatRows(Nm, C, Rd, b[0].shape)


def _row_degrees(M):
    """Exact degree of each row of coefficients (−1 for a zero row)."""
    nz = M != 0
    return np.where(nz.any(axis=1), M.shape[1] - 1 - np.argmax(nz[:, ::-1], axis=1), -1)


def _residue_integral_float(num, den, xi_f, radiation_dir, rtol, maxprec):
    """Float mode of :func:`residue_integral`: rows grouped by exact degree of den, each group
    by the float residue core, points over ``rtol`` recomputed in precision mode."""
    rtol = check_rtol(rtol)
    maxprec = cap_for(maxprec, digits_for_rtol(rtol))
    fallback_digits = digits_for_rtol(rtol)
    rows = _float_rows(num, den, radiation_dir)
    out = np.zeros(rows.den.shape[0], dtype=complex)
    degs = _row_degrees(rows.den)
    ndeg_rows = _row_degrees(rows.num)
    for d in np.unique(degs):
        idx = np.nonzero(degs == d)[0]
        if d < 1:
            raise ValueError("den has degree < 1")
        if np.any(ndeg_rows[idx] > d - 2) and not (xi_f != 0 and np.all(ndeg_rows[idx] <= d - 1)):
            raise ValueError("deg num too large for deg den: the integral does not converge")
        out[idx] = _residue_group_float(rows, idx, d, xi_f, rtol, fallback_digits, maxprec)
    if rows.shape == ():
        return complex(out[0])
    return out.reshape(rows.shape)


def _residue_group_float(rows, idx, d, xi_f, rtol, fallback_digits, maxprec):
    """The integrals of the rows ``idx`` (den of exact degree ``d``) in float64; rows whose
    estimate exceeds ``rtol`` in precision mode with the float coefficients read as exact."""
    close_up = xi_f >= 0
    sgn = (2j * np.pi) if close_up else (-2j * np.pi)
    Cd = rows.den[idx, :d + 1]
    Rd = rows.direction
    S, r_, _m, _c, _, _R = float_core(Cd, np.abs(Cd), rows.num[idx], float(xi_f), close_up,
                                      radiation_dir=None if Rd is None else Rd[idx, :d + 1])
    vals = sgn * S
    for j in np.nonzero(~(r_ <= rtol))[0]:
        i = idx[j]
        FLEXIBILITY_STATS.fallback_points += 1
        v = residue_integral(
            [gauss_binary(x) for x in rows.num[i]], [gauss_binary(x) for x in rows.den[i, :d + 1]], xi_f,
            digits=fallback_digits, maxprec=maxprec,
            radiation_dir=None if Rd is None else [gauss_binary(x) for x in Rd[i, :d + 1]])
        vals[j] = complex(v.mid())
    return vals

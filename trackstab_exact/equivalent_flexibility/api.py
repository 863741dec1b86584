"""The public evaluators: flexibility (Eq. 37, vectorized, float tiers or ball arithmetic) and residue_integral (the general residue integral of a rational function of p)."""

from __future__ import annotations

import dataclasses
import math

from flint import acb
from flint import acb_poly
from flint import arb
import numpy as np

from trackstab_exact.core.numbers import fraction_to_fmpq as _fmpq
from trackstab_exact.progress import resolve as _resolve_progress
from trackstab_exact.results import certified

from trackstab_exact.core.checks import check_digits, check_params
from .args import exact_complex, exact_real, gauss_binary
from .ball import CAP_HINT, acb_from_gauss, acb_ok, flexibility_balls, residue_terms_ball, roots_and_sides
from trackstab_exact.core.precision import bits_for_digits, escalate
from trackstab_exact.errors import PrecisionNotReached
from .float_batch import flexibility_float, float_core
from .model import DEFAULT_MAXPREC, model_for
from .point import digits_for_rtol
from .values import FLEXIBILITY_STATS, FlexibilityValues


def flexibility(params, alpha, q, xi=0, *, digits=None, derivative=False, radiation=False,
                progress=None, rtol=1e-10, return_info=False, maxprec=DEFAULT_MAXPREC):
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
    maxprec : int
        Cap of the working precision (bits) in precision mode.

    Notes
    -----
    Float mode reads float α, q exactly as binary numbers (the fallback evaluates at the same
    binary value); precision mode reads floats through their shortest repr (0.1 → 1/10), like
    every other exact input.
    """
    check_params(params)
    progress = _resolve_progress(progress)
    if derivative not in (False, True, "both"):
        raise ValueError(f"derivative must be False, True or 'both', got {derivative!r}")
    xi_f = exact_real(xi, "xi", binary_float=digits is None)
    model = model_for(params)
    if digits is not None:
        digits = check_digits(digits)
        maxprec = int(maxprec)
        a_scalar = np.ndim(alpha) == 0
        q_scalar = np.ndim(q) == 0
        if a_scalar and q_scalar:
            a = exact_real(alpha, "alpha", nonnegative=True)
            qq = exact_complex(q, "q")
            return _balls(flexibility_balls(model, a, qq, xi_f, digits, derivative, radiation, maxprec),
                          digits)
        A = np.asarray(alpha, dtype=object)
        Q = np.asarray(q, dtype=object)
        A, Q = np.broadcast_arrays(A, Q)
        out = []
        it = list(zip(A.ravel(), Q.ravel()))
        if progress:
            from tqdm import tqdm
            it = tqdm(it, desc="flexibility", leave=False)
        for a_, q_ in it:
            a = exact_real(a_, "alpha", nonnegative=True)
            qq = exact_complex(q_, "q")
            out.append(_balls(flexibility_balls(model, a, qq, xi_f, digits, derivative, radiation,
                                                     maxprec), digits))
        return out
    # float mode
    rtol = float(rtol)
    if not (0 < rtol < 1):
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    fallback_digits = digits_for_rtol(rtol)
    scalar_out = np.ndim(alpha) == 0 and np.ndim(q) == 0
    try:
        A = np.asarray(alpha, dtype=float)
    except (TypeError, ValueError):
        A = np.asarray([float(exact_real(x, "alpha")) for x in np.ravel(alpha)]).reshape(np.shape(alpha))
    if not np.all(np.isfinite(A)):
        raise ValueError("alpha must be finite")
    if np.any(A < 0):
        raise ValueError("alpha must be >= 0")
    try:
        Q = np.asarray(q, dtype=complex)
    except (TypeError, ValueError):
        Q = np.asarray([complex(exact_complex(x, "q")) for x in np.ravel(q)]).reshape(np.shape(q))
    if not np.all(np.isfinite(Q)):
        raise ValueError("q must be finite")
    A, Q = np.broadcast_arrays(A, Q)
    shape = Q.shape
    K, dKq, dKa, info = flexibility_float(model, A.ravel(), Q.ravel(), float(xi_f), derivative,
                                           radiation, rtol, fallback_digits, int(maxprec), progress)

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
        info = dataclasses.replace(info, rel_error=info.rel_error.reshape(shape),
                                   rel_error_float64=info.rel_error_float64.reshape(shape),
                                   fallback=info.fallback.reshape(shape),
                                   min_im_margin=info.min_im_margin.reshape(shape),
                                   min_separation=info.min_separation.reshape(shape),
                                   cancellation=info.cancellation.reshape(shape),
                                   tier=info.tier.reshape(shape))
        return res, info
    return res


def _balls(res, digits):
    """Precision-mode results as balls that print the digits they certify."""
    if isinstance(res, tuple):
        return tuple(certified(x, digits) for x in res)
    return certified(res, digits)


def residue_integral(num, den, xi=0, *, digits=None, radiation_dir=None, rtol=1e-10,
                     maxprec=DEFAULT_MAXPREC):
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
    complex, ndarray or acb.
    """
    xi_f = exact_real(xi, "xi", binary_float=digits is None)
    if len(den) < 2:
        raise ValueError("den must have degree >= 1")
    if digits is not None:
        digits = check_digits(digits)
        maxprec = int(maxprec)
        close_up = xi_f >= 0

        def attempt(prec, bits):
            def conv(cs, name):
                out = []
                for j, c in enumerate(cs):
                    if isinstance(c, (acb, arb)):
                        out.append(acb(c))
                    else:
                        out.append(acb_from_gauss(exact_complex(c, f"{name}[{j}]")))
                return out

            dc = conv(den, "den")
            nc = conv(num, "num")
            while dc and dc[-1].is_zero():
                dc.pop()
            while nc and nc[-1].is_zero():
                nc.pop()
            if len(dc) < 2:
                raise ValueError("den has degree < 1")
            if dc[-1].contains(0):
                raise PrecisionNotReached()
            dd = len(dc) - 1
            nd = len(nc) - 1
            if nd > dd - 2 and not (xi_f != 0 and nd <= dd - 1):
                raise ValueError(f"deg num = {nd} too large for deg den = {dd}: the integral does not converge")
            D = acb_poly(dc)
            Nn = acb_poly(nc) if nc else acb_poly([0])
            real_poly = all(c.imag.is_zero() for c in dc)
            Rd = acb_poly(conv(radiation_dir, "radiation_dir")) if radiation_dir is not None else None
            roots, sides, _dD = roots_and_sides(D, prec, maxprec, None, want=1 if close_up else -1,
                                                 real_poly=real_poly, radiation=Rd is not None,
                                                 direction_poly=Rd)
            xa = arb(_fmpq(xi_f)) if xi_f != 0 else None
            S = residue_terms_ball(Nn, D, roots, sides, xa, close_up)
            two_pi_i = acb(0, 2) * arb.pi()
            K = two_pi_i * S if close_up else -two_pi_i * S
            if not acb_ok(K, bits):
                raise PrecisionNotReached(prec + max(32, bits - max(K.rel_accuracy_bits(), 0)))
            return K

        bits = bits_for_digits(digits)
        return escalate(lambda prec: attempt(prec, bits), digits, start_bits=bits + 32, cap=maxprec,
                        hint=CAP_HINT)
    # float mode
    rtol = float(rtol)
    if not (0 < rtol < 1):
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    fallback_digits = max(4, int(math.ceil(-math.log10(rtol))) + 3)
    arrs = [np.asarray(c, dtype=complex) for c in list(num) + list(den)]
    if radiation_dir is not None:
        arrs += [np.asarray(c, dtype=complex) for c in radiation_dir]
    b = np.broadcast_arrays(*arrs)
    shape = b[0].shape
    flat = [x.ravel() for x in b]
    nn = len(num)
    nd = len(den)
    Nm = np.stack(flat[:nn], axis=1) if nn else np.zeros((flat[0].size, 1), complex)
    C = np.stack(flat[nn:nn + nd], axis=1)
    Rd = np.stack(flat[nn + nd:], axis=1) if radiation_dir is not None else None
    for x in flat:
        if not np.all(np.isfinite(x)):
            raise ValueError("coefficients must be finite")
    Npts = C.shape[0]
    out = np.zeros(Npts, dtype=complex)
    close_up = xi_f >= 0
    sgn = (2j * np.pi) if close_up else (-2j * np.pi)
    # group rows by their exact degree
    nz = C != 0
    degs = np.where(nz.any(axis=1), nd - 1 - np.argmax(nz[:, ::-1], axis=1), -1)
    ndeg_rows = np.where((Nm != 0).any(axis=1), Nm.shape[1] - 1 - np.argmax((Nm != 0)[:, ::-1], axis=1), -1)
    for d in np.unique(degs):
        idx = np.nonzero(degs == d)[0]
        if d < 1:
            raise ValueError("den has degree < 1")
        if np.any(ndeg_rows[idx] > d - 2) and not (xi_f != 0 and np.all(ndeg_rows[idx] <= d - 1)):
            raise ValueError("deg num too large for deg den: the integral does not converge")
        Cd = C[idx, :d + 1]
        S, r_, _m, _c, _, _R = float_core(Cd, np.abs(Cd), Nm[idx], float(xi_f), close_up,
                                           radiation_dir=None if Rd is None else Rd[idx, :d + 1])
        out[idx] = sgn * S
        # points whose estimate exceeds rtol: precision mode with the float coefficients as exact
        for i in idx[~(r_ <= rtol)]:
            FLEXIBILITY_STATS.fallback_points += 1
            v = residue_integral(
                [gauss_binary(x) for x in Nm[i]], [gauss_binary(x) for x in C[i, :d + 1]], xi_f,
                digits=fallback_digits, maxprec=maxprec,
                radiation_dir=None if Rd is None else [gauss_binary(x) for x in Rd[i, :d + 1]])
            out[i] = complex(v.mid())
    if shape == ():
        return complex(out[0])
    return out.reshape(shape)

"""Argument checks of the Green's-function stage (exact conversion, ranges, types)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from trackstab_exact._numbers import shown, to_complex_fraction, to_fraction
from trackstab_exact.guards import require_static_stability
from trackstab_exact.params import TrackParams


def check_params(params) -> TrackParams:
    """``params`` if it is a statically stable :class:`TrackParams` (else ValueError/BucklingError)."""
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    return require_static_stability(params)


def check_alpha(alpha, limit=None) -> Fraction:
    """α > 0 as an exact Fraction (and ≤ ``limit`` if given, naming the D-decomposition's range)."""
    a = to_fraction(alpha, "alpha")
    if a <= 0:
        raise ValueError(f"alpha must be > 0 (a moving mass), got {shown(alpha)}")
    if limit is not None and a > limit:
        raise ValueError(f"alpha = {float(a):g} is above α ≤ {limit}, the range in which the "
                         "D-decomposition answers in bounded time; use stability(params, alpha, "
                         "eta_M) (argument principle on K) for the verdict")
    return a


def positive(x, name) -> Fraction:
    """``x`` > 0 as an exact Fraction (ValueError naming ``name`` otherwise)."""
    f = to_fraction(x, name)
    if f <= 0:
        raise ValueError(f"{name} must be > 0, got {shown(x)}")
    return f


def contact_stiffness(kappa_c) -> Fraction | None:
    """κc > 0 as a Fraction, or None for the rigid contact."""
    if kappa_c is None:
        return None
    return positive(kappa_c, "kappa_c")


def check_digits(digits) -> int | None:
    """None (float mode) or a positive int."""
    if digits is None:
        return None
    if isinstance(digits, bool) or not isinstance(digits, (int, np.integer)) or digits < 1:
        raise ValueError(f"digits must be a positive int or None, got {digits!r}")
    return int(digits)


def check_rtol(rtol) -> float:
    """A relative tolerance in (0, 1)."""
    rtol = float(rtol)
    if not 0 < rtol < 1:
        raise ValueError(f"rtol must be in (0, 1), got {rtol!r}")
    return rtol


def complex_array(x, name) -> np.ndarray:
    """A finite complex numpy array from numbers of any accepted type."""
    try:
        a = np.asarray(x, dtype=complex)
    except (TypeError, ValueError):
        a = np.asarray([complex(to_complex_fraction(v, name)) for v in np.ravel(x)],
                       dtype=complex).reshape(np.shape(x))
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite")
    return a

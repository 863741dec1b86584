"""Argument checks and exact readings of the evaluators' inputs (α, ξ, q as exact binary or
rational numbers)."""

from __future__ import annotations

from fractions import Fraction
import math

import flint
import numpy as np

from trackstab_exact.core.numbers import GaussianRational
from trackstab_exact.core.numbers import shown
from trackstab_exact.core.numbers import to_complex_fraction
from trackstab_exact.core.numbers import to_fraction


def _checked_float(x, name, nonnegative) -> float:
    """A float (or an int exact in float64) as its float, finite and (``nonnegative``) ≥ 0."""
    f = float(x)
    if not math.isfinite(f):
        raise ValueError(f"{name} must be finite, got {shown(x)}")
    if nonnegative and f < 0:
        raise ValueError(f"{name} must be >= 0, got {shown(x)}")
    return f


def exact_real(x, name, *, nonnegative=False, binary_float=False):
    if binary_float and isinstance(x, (float, np.floating)):
        return Fraction(_checked_float(x, name, nonnegative))
    f = to_fraction(x, name)
    if nonnegative and f < 0:
        raise ValueError(f"{name} must be >= 0, got {shown(x)}")
    return f


def binary_float(x, name, *, nonnegative=False) -> float:
    """The float of :func:`exact_real` with ``binary_float=True`` (a float read as its exact
    binary value), the same checks; a float or int is read directly (its float is exact or, for
    an int beyond 2⁵³, the same correctly rounded value)."""
    if isinstance(x, (float, np.floating)) or (type(x) is int and abs(x) < 2 ** 53):
        return _checked_float(x, name, nonnegative)
    return float(exact_real(x, name, nonnegative=nonnegative, binary_float=True))


def gauss_binary(x) -> GaussianRational:
    """A float/complex number read exactly as its binary value."""
    c = complex(x)
    return GaussianRational(Fraction(c.real), Fraction(c.imag))


def exact_complex(x, name, *, binary_float=False):
    if binary_float and isinstance(x, (float, complex, np.floating, np.complexfloating)):
        c = complex(x)
        if not (math.isfinite(c.real) and math.isfinite(c.imag)):
            raise ValueError(f"{name} must be finite, got {shown(x)}")
        return GaussianRational(Fraction(c.real), Fraction(c.imag))
    if isinstance(x, (flint.acb,)) and not x.is_finite():
        raise ValueError(f"{name} must be finite, got {x}")
    g = to_complex_fraction(x, name)
    return g

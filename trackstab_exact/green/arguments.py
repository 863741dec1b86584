"""Argument checks particular to the Green's-function stage (the shared ones are in
:mod:`trackstab_exact.core.checks`)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from trackstab_exact.core.checks import positive
from trackstab_exact.core.numbers import to_complex_fraction

__all__ = ["contact_stiffness", "complex_array"]


def contact_stiffness(kappa_c) -> Fraction | None:
    """κc > 0 as a Fraction, or None for the rigid contact."""
    if kappa_c is None:
        return None
    return positive(kappa_c, "kappa_c")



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

"""The generated steady polynomials at α (ascending in p) and the radiation direction.

Undamped, real poles are assigned by the radiation condition: the side they move to under a
small positive increase of the damping (all three ratios scaled; for an undamped model
ηp = ηb = ηf = η).  The direction of that increase is ∂d3st/∂t, computed here exactly.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from trackstab_exact import _generated as gen
from trackstab_exact.core.numbers import GaussianRational
from trackstab_exact.params import TrackParams

__all__ = ["damping_direction", "float_coeffs", "float_radiation_dir", "exact_coeffs", "exact_radiation_dir"]


def damping_direction(params: TrackParams) -> tuple:
    """Direction in (ηp, ηb, ηf) of the radiation rule: the damping scaled, or equal damping."""
    d = params.damping
    return d if any(v != 0 for v in d) else (Fraction(1),) * 3


def _with_damping_t(params: TrackParams, t):
    """Parameter tuple with the damping moved along the radiation direction by t."""
    P = list(params.as_tuple())
    d = damping_direction(params)
    for k in range(3):
        P[6 + k] = P[6 + k] + t * d[k]
    return P


def float_coeffs(params: TrackParams, alpha: np.ndarray, name: str) -> list:
    """Coefficients (ascending in p) of a generated steady polynomial at float α (arrays)."""
    Pt = params.as_tuple(float)
    cs = getattr(gen, name)(alpha, *Pt, I=1j)
    return [np.broadcast_to(np.asarray(c, dtype=complex), alpha.shape) for c in cs]


def float_radiation_dir(params: TrackParams, alpha: np.ndarray) -> list:
    """∂d3st/∂t along the damping direction, at float α.

    d3st is a cubic in the damping scale t (products of D2, D4, D6, each linear in its ratio),
    so the 4-point formula g'(0) = (−2g(−1) − 3g(0) + 6g(1) − g(2))/6 is exact.
    """
    d = [float(v) for v in damping_direction(params)]
    P0 = list(params.as_tuple(float))

    def at(t):
        P = P0[:6] + [P0[6 + k] + t * d[k] for k in range(3)]
        return [np.broadcast_to(np.asarray(c, dtype=complex), alpha.shape)
                for c in gen.d3st(alpha, *P, I=1j)]

    gm, g0, g1, g2 = at(-1.0), at(0.0), at(1.0), at(2.0)
    return [(-2 * a - 3 * b + 6 * c - e) / 6 for a, b, c, e in zip(gm, g0, g1, g2)]


def _gaussian(cs) -> list:
    return [c if isinstance(c, GaussianRational) else GaussianRational(c, 0) for c in cs]


def exact_coeffs(params: TrackParams, alpha: Fraction, name: str) -> list:
    """Exact GaussianRational coefficients of a generated steady polynomial at rational α."""
    return _gaussian(getattr(gen, name)(alpha, *params.as_tuple(), I=GaussianRational(0, 1)))


def exact_radiation_dir(params: TrackParams, alpha: Fraction) -> list:
    """∂d3st/∂t along the damping direction, exactly (the 4-point formula of the float path)."""
    def at(t):
        return _gaussian(gen.d3st(alpha, *_with_damping_t(params, Fraction(t)), I=GaussianRational(0, 1)))

    gm, g0, g1, g2 = at(-1), at(0), at(1), at(2)
    return [(a * -2 + b * -3 + c * 6 - e) / 6 for a, b, c, e in zip(gm, g0, g1, g2)]

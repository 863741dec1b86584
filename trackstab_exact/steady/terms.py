"""The steady deflection as a finite sum of exponentials: poles and residues of 8·num/d3st.

For ξ ≥ 0 the contour closes above, for ξ < 0 below, so w̃(ξ) = Re Σ_k c_k e^{i p_k ξ} over the
poles of one side; undamped, the real poles are assigned by the radiation rule
(:mod:`~trackstab_exact.steady.coefficients`) and radiate waves that do not decay.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trackstab_exact.core.polyroots import companion_roots, derivative_coeffs, horner, newton_polish
from trackstab_exact.params import TrackParams
from trackstab_exact.steady.arguments import LAYERS
from trackstab_exact.steady.coefficients import float_coeffs, float_radiation_dir

__all__ = ["PoleTerms", "SideTerms", "steady_terms"]


@dataclass(frozen=True)
class SideTerms:
    """f(η) = Re Σ c e^{ikη} for η ≥ 0 (Im k ≥ 0): one side of the load, ξ = ±η.

    ``persistent`` marks the undamped radiated waves (their k made real).
    """

    k: np.ndarray
    c: np.ndarray
    persistent: np.ndarray

    def __call__(self, eta, deriv: int = 0) -> np.ndarray:
        """f (or its ``deriv``-th derivative) at the points ``eta``."""
        E = np.exp(1j * np.outer(eta, self.k))
        f = (self.c * (1j * self.k) ** deriv)[None, :] * E
        return f.sum(axis=1).real


@dataclass(frozen=True, eq=False)
class PoleTerms:
    """w̃(ξ) = Re Σ_k c_k e^{i p_k ξ} over the poles of one side (per α): ξ ≥ 0 uses ``up``,
    ξ < 0 uses ``down``.  ``persistent`` marks undamped real poles (radiated waves)."""

    poles: np.ndarray       # (N, n)
    coef: np.ndarray        # (N, n): i·8·num/d3st' (upper) or −i·8·num/d3st' (lower), /2π·2π
    up: np.ndarray          # (N, n) bool
    persistent: np.ndarray  # (N, n) bool

    def side(self, i: int, upper: bool) -> SideTerms:
        """The terms of row i for ξ = ±η, η ≥ 0, written as Re Σ c e^{ikη}, Im k ≥ 0."""
        ok = np.isfinite(self.poles[i])
        sel = ok & (self.up[i] if upper else ~self.up[i])
        k = self.poles[i][sel] if upper else -self.poles[i][sel]
        c = self.coef[i][sel]
        per = self.persistent[i][sel]
        if np.any(per):
            k = np.where(per, k.real + 0j, k)
        return SideTerms(k, c, per)

    def at_load(self) -> np.ndarray:
        """w̃(0) per row: the sum of the upper coefficients."""
        c = np.where(np.isfinite(self.poles) & self.up, self.coef, 0)
        return c.sum(axis=1).real


def steady_terms(params: TrackParams, alpha: np.ndarray, layer: str = "beam") -> PoleTerms:
    """Poles and residues of 8·num/d3st at each α (float), sides by the radiation rule."""
    den = np.stack(float_coeffs(params, alpha, "d3st"), axis=1)
    num = np.stack([8 * c for c in float_coeffs(params, alpha, LAYERS[layer])], axis=1)
    rdir = np.stack(float_radiation_dir(params, alpha), axis=1)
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
        R = newton_polish(C, companion_roots(C), 3).roots    # three Newton steps on every root
        D1 = horner(derivative_coeffs(C), R)
        Nv = horner(num[idx], R)
        Rd = horner(rdir[idx, :d + 1], R)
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
    return PoleTerms(poles, coef, up, pers)

"""The a-posteriori error formulas of the float tiers of K (Eq. 37 by residues), written once.

Each function is plain arithmetic on its arguments, so the same source serves the vectorized
numpy tiers (arrays, rows × poles) and the compiled single-point kernel
(:mod:`~trackstab_exact.equivalent_flexibility.point_kernel`, which compiles these very
functions with numba and calls them on scalars).  Callers handle floating-point states
(``np.errstate``) and non-finite results.

>>> root_error_bound(1e-15, 2.0, 1.0, 4, 2.0 ** -52) == (8 * 2.0 ** -52 + 1e-15) / 2
True
"""

from __future__ import annotations


def root_error_bound(f, D1, scale, n, eps):
    """First-order error bound of a pole p of d3: (|f(p)| + 2nε Σ c̄_j |p|^j) / |f'(p)|.

    ``f``, ``D1``: d3 and d3' at p; ``scale``: Σ c̄_j |p|^j with c̄_j bounding |c_j| plus the
    coefficient's own evaluation error (Horner's rounding bound γ_2n ≈ 2nε)."""
    return (2 * n * eps * scale + abs(f)) / abs(D1)


def residue_slope(N0, N1, D1, D2):
    """d/dp of the residue d2/d3' at p (its sensitivity to the pole position)."""
    return (N1 * D1 - N0 * D2) / (D1 * D1)


def residue_error(dt, err, N0, D1, scale, nscale, aE, n, eps):
    """Error bound of one residue term t = d2/d3' e^{ipξ}: |dt/dp|·err(p) plus the rounding of
    d2 and d3' at p (``nscale``, ``scale``: their coefficient-magnitude sums; ``aE`` = |e^{ipξ}|)."""
    return abs(dt) * err + 4 * n * eps * (nscale / abs(D1) + abs(N0) * scale / abs(D1) ** 2) * aE


def pole_shift(Dp, D1):
    """dp/dθ of a pole for a parameter θ: −∂θ d3(p) / d3'(p)."""
    return -Dp / D1


def derivative_residue(Np, N1, N0, D1, D2, dDv, dp):
    """d/dθ of the residue d2/d3' at a pole that moves by dp (before the factor e^{ipξ}):
    (∂θ d2 + d2'·dp)/d3' − d2 (∂θ d3' + d3''·dp)/d3'²."""
    return (Np + N1 * dp) / D1 - N0 * (dDv + D2 * dp) / (D1 * D1)


def derivative_residue_size(Np, N1, N0, D1, D2, dDv, dp):
    """The size of the parts of :func:`derivative_residue` (|∂θ d2| + |d2'·dp|)/|d3'| +
    |d2| (|∂θ d3'| + |d3''·dp|)/|d3'|²: what its error scales with (the two parts can cancel, so
    |the residue| itself can be far smaller)."""
    return (abs(Np) + abs(N1 * dp)) / abs(D1) + abs(N0) * (abs(dDv) + abs(D2 * dp)) / abs(D1) ** 2


def derivative_error(size, sens, n, eps):
    """Error bound of a derivative term of this ``size``: its sensitivity to the pole position
    (:func:`pole_sensitivity`) plus the rounding of its parts (4nε)."""
    return size * (sens + 4 * n * eps)


def pole_sensitivity(err, sep, D1, D2, xi):
    """Relative sensitivity of a derivative term to the pole position, times its error:
    err·(3/sep + |d3''/d3'| + |ξ| + 1)."""
    return err * (3.0 / sep + abs(D2 / D1) + abs(xi) + 1.0)


def sum_relative_error(err_sum, abs_sum, S, n, eps):
    """Relative error of a residue sum S: (Σ term errors + 4nε Σ |terms|) / |S|."""
    return (err_sum + 4 * n * eps * abs_sum) / abs(S)

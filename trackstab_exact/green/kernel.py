"""The beam's Green's function at the mass, g_w(τ), as convolution weights (Eqs. 108–115).

The literal scheme of Eqs. 114–117 (g_w and η̃Pc linear per step) is only conditionally
stable: near τ = 0, g_w ≈ √τ/(4√π), and once the contact spring is stiff compared with the
beam's compliance over one step (κc ≳ C Δτ^(−3/2)) the step recursion amplifies every step.
At the paper's κc = 9425.049 and Δτ = 0.0258 it diverges with a linear spring (so does the
exact product integration with the same linear force); with the Heaviside contact the growing
sawtooth is clipped into spurious loss of contact ('chatter').  The spring-on-beam mode
q̄ ≈ (κc/2)^(2/3) e^{±2πi/3} (period ≈ Δτ there) is not resolved.  The default discretization
is therefore Lubich's convolution quadrature on BDF2 for the beam (and BDF2 for the mass),
which is A-stable for this passive coupling at any κc and Δτ and second-order accurate;
Eqs. 114–117 remain available (``weights="paper"`` / ``"exact"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar
from fractions import Fraction

import numpy as np

from trackstab_exact.core.checks import check_alpha, positive
from trackstab_exact.guards import check_params
from trackstab_exact.green.pathsampling import path_values
from trackstab_exact.green.sums import checked_float_sums
from trackstab_exact.guards import require_damped
from trackstab_exact.progress import resolve as resolve_progress

__all__ = ["GreenKernel", "green_kernel", "WEIGHTS"]

#: the discretizations of the beam's convolution
WEIGHTS = ("cq", "exact", "paper")
_C_SING = 1.0          # shift c of the subtracted singular part (1/8)(q̄ + c)^(-3/2)
_GL_X, _GL_W = np.polynomial.legendre.leggauss(24)
_CQ_RHO_DIGITS = 13.0  # ρ^N = 10^-13 for the convolution-quadrature circle
_LINE_DAMPING = 28.0   # a·NΔτ for the Bromwich line of the product-integration weights
_KERNEL_SUM_RTOL = 1e-8  # precision-fallback threshold of the Green's sums in the kernel


@dataclass(frozen=True)
class GreenKernel:
    """Discrete beam kernel of the convolution w̃_n = 8 Σ_j ω_{n−j} η̃Pc_j (Eqs. 108, 113–115).

    ``weights`` tells how ω was obtained: "cq" (BDF2 convolution quadrature, the default),
    "exact" (hat averages of the exact g_w: product integration for a piecewise-linear force) or
    "paper" (Eq. 115: g_w also linear between its samples).  ``g[k]`` = g_w(kΔτ) (for plots),
    ``G0`` = G_w(0) = K(0, 0)/(2π); ``evaluations`` is the number of Green's sums computed.
    """

    alpha: Fraction
    dtau: float
    n_steps: int
    omega: np.ndarray = field(repr=False)
    g: np.ndarray = field(repr=False)
    weights: str
    n_fft: int
    evaluations: int
    G0: float

    guarantee: ClassVar[str] = ("a-posteriori: G_w sampled to rtol (every 64th point, refined where a cubic "
                                "interpolant misses); the BDF2 discretisation itself has no estimate")


def _g_sing(t):
    """Inverse Laplace transform of (1/8)(q̄ + c)^(-3/2): √τ e^{−cτ}/(4√π)."""
    t = np.asarray(t, dtype=float)
    return np.where(t > 0, np.sqrt(np.maximum(t, 0)) * np.exp(-_C_SING * t) / (4 * math.sqrt(math.pi)), 0.0)


def _hat_avg_sing(dtau: float, kmax: int) -> np.ndarray:
    """ω^s_k = ∫ g_s(kΔ − s)(1 − |s|/Δ) ds, k = 0..kmax (Gauss–Legendre; √ at τ = 0 substituted)."""
    k = np.arange(kmax + 1, dtype=float)
    out = np.zeros(kmax + 1)
    xg = 0.5 * (_GL_X + 1)
    wg = 0.5 * _GL_W

    def piece(u0, u1, wfun):
        u = u0[:, None] + (u1 - u0)[:, None] * xg[None, :]
        return ((u1 - u0)[:, None] * wg[None, :] * wfun(u) * _g_sing(u)).sum(1)

    kk = k[2:]
    out[2:] += piece((kk - 1) * dtau, kk * dtau, lambda u: (u - (kk[:, None] - 1) * dtau) / dtau)
    kk = k[1:]
    out[1:] += piece(kk * dtau, (kk + 1) * dtau, lambda u: ((kk[:, None] + 1) * dtau - u) / dtau)
    t = math.sqrt(dtau) * xg
    wt = math.sqrt(dtau) * wg * 2 * t
    u = t * t
    out[0] += (wt * (1 - u / dtau) * _g_sing(u)).sum()
    if kmax >= 1:
        out[1] += (wt * (u / dtau) * _g_sing(u)).sum()
    return out


def _fft_len(n: int) -> int:
    return 1 << max(10, int(math.ceil(math.log2(2.5 * (n + 2)))))


def _Gw_along(params, a_ex, qb, rtol, bar):
    """G_w = −S at the contour points ``qb`` (sampled by :func:`path_values`) and the count."""
    def f(j):
        return -checked_float_sums(params, a_ex, qb[j], max(rtol, _KERNEL_SUM_RTOL)).S

    return path_values(f, qb.size, rtol, progress=bar)


def _cq_weights(params, a_ex, dt, n, N, rtol, bar):
    """BDF2 convolution-quadrature weights ω_0..ω_{n+1} and the number of Green's sums."""
    M = N // 2 + 1
    k = np.arange(n + 2)
    rho = 10.0 ** (-_CQ_RHO_DIGITS / N)
    zeta = rho * np.exp(2j * np.pi * np.arange(M) / N)
    qb = ((1 - zeta) + 0.5 * (1 - zeta) ** 2) / dt
    G, count = _Gw_along(params, a_ex, qb, rtol, bar)
    return np.fft.irfft(np.conj(G), n=N)[: n + 2] * rho ** (-k.astype(float)), count


def _line_samples(params, a_ex, dt, n, N, rtol, bar, hat=False):
    """g_w(kΔτ) (and the hat averages ω_k if ``hat``) from G_w on the Bromwich line."""
    M = N // 2 + 1
    period = N * dt
    a = _LINE_DAMPING / period
    qb = a + 1j * np.arange(M) * (2 * np.pi / period)
    G, count = _Gw_along(params, a_ex, qb, rtol, bar)
    Gs = 0.125 * (qb + _C_SING) ** -1.5
    k = np.arange(n + 2)
    amp = np.exp(a * dt * k)
    g = amp / dt * np.fft.irfft(G - Gs, n=N)[: n + 2] + _g_sing(k * dt)
    g[0] = 0.0
    om = None
    if hat:
        x = qb * (dt / 2)
        sx = np.sinh(x) / x
        om = amp / dt * np.fft.irfft((G - Gs) * dt * sx * sx, n=N)[: n + 2] + _hat_avg_sing(dt, n + 1)
    return g, om, count


def _paper_weights(g, dt, n):
    """Eq. 115: ω_k = Δτ(γ_{k−1} + 4γ_k + γ_{k+1})/6, ω_0 = Δτ γ_1/6."""
    om = np.empty(n + 2)
    om[0] = dt * g[1] / 6
    om[1:-1] = dt * (g[:-2] + 4 * g[1:-1] + g[2:]) / 6
    om[-1] = dt * (g[-2] + 4 * g[-1]) / 6
    return om


def green_kernel(params, alpha, dtau, n_steps, *, weights: str = "cq", n_fft=None, rtol: float = 1e-10,
                 with_g: bool = True, progress=None) -> GreenKernel:
    """The beam's Green's function at the mass, g_w(τ) (Eqs. 109–112), as convolution weights.

    g_w(τ) = (1/2π) ∫ G_w(0, 0, iq) e^{iqτ} dq is the inverse Laplace transform of
    G_w(q̄) = −S(α, q̄) = K(0, q)/(2π), computed by the Green's route (:func:`green_sum`), never
    from K's residues.  Numerics:

    * **Weights.**  ``"cq"`` (default): Lubich's convolution quadrature on BDF2,
      Σ_k ω_k ζ^k = G_w(δ(ζ)/Δτ), δ(ζ) = (1 − ζ) + (1 − ζ)²/2.  It inherits A-stability from
      BDF2: the discrete contact problem is stable for every κc and Δτ (the mobility q̄G_w is
      positive real), and second-order accurate.  ``"exact"``: ω_k = ∫ g_w(kΔτ − s) φ(s) ds with
      φ the hat function of width 2Δτ (exact product integration of Eq. 114 for a
      piecewise-linear force).  ``"paper"``: Eq. 115, g_w linear between its samples,
      ω_k = Δτ(γ_{k−1} + 4γ_k + γ_{k+1})/6, ω_0 = Δτ γ_1/6.  The last two are only
      *conditionally* stable: with g_w ≈ √τ/(4√π) near 0 the step recursion amplifies by a
      factor > 1 once κc ≳ C Δτ^(−3/2) (the contact mode of the spring on the beam,
      q̄ ≈ (κc/2)^(2/3) e^{±2πi/3}, is then unresolved); at κc = 9425.049, Δτ = 0.0258 they
      diverge.
    * **q-range, step, damping.**  "cq": G_w at q̄_j = δ(ρ e^{2πij/N})/Δτ, j = 0..N/2 (conjugate
      symmetry gives the rest), N ≥ 2.5 (n_steps + 2) a power of 2 and ρ^N = 1e-13; one real
      FFT gives ω_k ρ^k.  Frequencies reach ``|q̄| = 4/Δτ``; the radius ρ < 1 is the damping that
      keeps the wrap-around error at 1e-13 however slowly g_w decays (almost undamped track),
      with rounding amplified by at most ρ^(−n) ≤ 10^5.2.  "exact"/"paper": the Bromwich line
      q̄ = a + iq_r, q_r = 0 … π/Δτ (the Nyquist range of the step), δq = 2π/(NΔτ),
      a = 28/(NΔτ) (wrap-around e^{−28}); the known part (1/8)(q̄ + 1)^{−3/2} of the tail
      G_w ~ 1/(8 q̄^{3/2}) (transform √τ e^{−τ}/(4√π)) is subtracted before the FFT and added
      back exactly, so the aliasing of the q^{−3/2} tail is removed.
    * **Cost.**  G_w varies slowly along the contour except at low frequency, so it is computed
      on every 64th point and refined where a cubic interpolant misses by more than ``rtol``
      (:func:`~trackstab_exact.green.pathsampling.path_values`); typically 5–15 % of the N/2
      points are evaluated.

    Parameters
    ----------
    params : TrackParams (damped);  alpha : number > 0
    dtau : time step Δτ;  n_steps : number of steps (weights ω_0..ω_{n_steps})
    weights : "cq", "exact" or "paper";  n_fft : override N;  rtol : sampling tolerance
    with_g : also compute the samples g_w(kΔτ) (one more FFT)

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> from trackstab_exact import flexibility
    >>> k = green_kernel(P, "0.4637", 0.1, 200)
    >>> K0 = flexibility(P, 0.4637, 0.0).real
    >>> abs(k.G0 - K0 / (2 * np.pi)) < 1e-10 * K0, k.omega.size
    (True, 201)
    """
    params = check_params(params)
    require_damped(params, "green_kernel")
    a_ex = check_alpha(alpha)
    dt = float(positive(dtau, "dtau"))
    n = int(n_steps)
    if n < 1:
        raise ValueError(f"n_steps must be >= 1, got {n_steps!r}")
    if weights not in WEIGHTS:
        raise ValueError(f"weights must be 'cq', 'exact' or 'paper', got {weights!r}")
    N = _fft_len(n) if n_fft is None else int(n_fft)
    if N < 2 * (n + 2) or N & (N - 1):
        raise ValueError(f"n_fft must be a power of 2 and >= 2 (n_steps + 2), got {n_fft!r}")
    from tqdm import tqdm
    bar = tqdm(desc="Green's function g_w", unit="pt", disable=not resolve_progress(progress), leave=False)
    G0 = float((-checked_float_sums(params, a_ex, np.array([0j]), rtol).S[0]).real)
    g = None
    if weights == "cq":
        om, count = _cq_weights(params, a_ex, dt, n, N, rtol, bar)
        if with_g:
            # samples of g_w from the same data would be CQ-smoothed; use the Bromwich line
            g = _line_samples(params, a_ex, dt, n, N, rtol, bar)[0]
    else:
        g, om, count = _line_samples(params, a_ex, dt, n, N, rtol, bar, hat=(weights == "exact"))
        if weights == "paper":
            om = _paper_weights(g, dt, n)
    bar.close()
    return GreenKernel(alpha=a_ex, dtau=dt, n_steps=n, omega=om[: n + 1],
                       g=np.zeros(0) if g is None else g[: n + 1], weights=weights, n_fft=N,
                       evaluations=int(count), G0=G0)

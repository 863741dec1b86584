"""Trigonometric sums on a uniform frequency grid: Σ_k c_k e^{i k δ t} at many t, directly or, on a
uniform grid of t, by the chirp-z transform (Bluestein's FFT), each with a bound of its rounding error.

The sums are those of a trapezoidal rule for a Fourier-type integral (the inverse Laplace transform
of Eq. 120): coefficients c_k at the nodes k·δ, k = 0, …, N − 1, evaluated at times t_j.

* :func:`direct_sums` forms every phase (q_k t_j) and sums cos and sin by matrix products: N·M
  cosines and sines.
* :func:`chirp_sums` takes t_j = t_0 + j h: with θ = δ h, jk = (j² + k² − (k − j)²)/2 turns
  Σ_k b_k e^{iθjk} into w_j Σ_k (b_k w_k) conj(w_{k−j}), w_n = e^{iθn²/2}, a convolution done by
  FFTs of length L ≥ N + M − 1 (b_k = c_k e^{i q_k t_0}): O((N + M) log(N + M)) instead of N·M.

Both return an absolute bound of the rounding error of each sum, in units of the unit roundoff
ε = 2^-53, from the standard analyses (Higham, *Accuracy and Stability of Numerical Algorithms*,
2nd ed., Secs. 3.1 and 24.1):

* direct: a phase computed with an error ≤ ε(2|q_k t_j| + 2) and a sum of N terms
  (γ_N ≤ 1.01 Nε) give ≤ ε(2 max|q t| + 3 + 1.01 N) Σ|c_k|;
* chirp: the chirp phases θn²/2 are formed in numpy's ``longdouble`` (64-bit mantissa where the
  platform has it, else float64: the bound uses the type's own unit roundoff), an error
  ≤ 3(2 ε_L max θn²/2 + ε) Σ|c_k| for the three chirp factors of a term; the FFT's norm-wise
  bound ‖fl(F x) − F x‖₂ ≤ η ‖F x‖₂, η = 8 ε log₂ L (Thm 24.2 with twiddle factors accurate to
  ε), applied to the three transforms gives ≤ η ‖b‖₂ (max |F r| + √(L(N + M))) + η ‖y‖₂ for
  every output of the convolution y; plus ε(2 q_max |t_0| + 1) Σ|c_k| for the phases of b.

>>> import numpy as np
>>> c = np.exp(-np.arange(200) / 50.0) + 0j
>>> t = 0.5 + 0.25 * np.arange(300)
>>> s1, e1 = direct_sums(c, 0.01, t)
>>> s2, e2 = chirp_sums(c, 0.01, t[0], 0.25, t.size)
>>> bool(np.max(np.abs(s1 - s2)) <= e1 + e2), bool(e2 < 1e-10 * np.abs(c).sum())
(True, True)
"""

from __future__ import annotations

import math

import numpy as np

from trackstab_exact.core.precision import UNIT_ROUNDOFF64, UNIT_ROUNDOFF_LONGDOUBLE

__all__ = ["direct_sums", "chirp_sums", "uniform_grid", "fft_length"]

#: the unit roundoffs of float64 and of numpy's longdouble (core/precision's)
EPS, EPS_LONG = UNIT_ROUNDOFF64, UNIT_ROUNDOFF_LONGDOUBLE


def fft_length(n: int) -> int:
    """The smallest 2^a 3^b 5^c ≥ n (a fast FFT length)."""
    n = max(int(n), 1)
    best = 1 << (n - 1).bit_length()
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            m = p35
            while m < n:
                m *= 2
            best = min(best, m)
            p35 *= 3
        p5 *= 5
    return best


def direct_sums(c, dq: float, t, chunk: int = 2_000_000, *, real: bool = False):
    """S_j = Σ_k c_k e^{i q_k t_j} with q_k = k·dq (the float products), at every t of the flat
    array ``t``, by matrix products in blocks of about ``chunk`` (t, q) pairs.

    Returns (S, bound): the sums (only their real parts, float, with ``real=True``) and the
    absolute bound of their rounding error (one number, valid for every t_j; module docstring).
    """
    c = np.asarray(c, dtype=complex)
    t = np.asarray(t, dtype=float)
    q = np.arange(c.size) * float(dq)
    out = np.empty(t.size, dtype=float if real else complex)
    step = max(1, int(chunk) // max(q.size, 1))
    cr, ci = c.real, c.imag
    for s in range(0, t.size, step):
        ph = np.outer(t[s:s + step], q)
        cs, sn = np.cos(ph), np.sin(ph)
        re = cs @ cr - sn @ ci
        out[s:s + step] = re if real else re + 1j * (sn @ cr + cs @ ci)
    qt = float(q[-1] * np.max(np.abs(t))) if t.size and q.size else 0.0
    bound = EPS * (2 * qt + 3 + 1.01 * c.size) * float(np.sum(np.abs(c)))
    return out, bound


def chirp_sums(c, dq: float, t0: float, h: float, m: int):
    """S_j = Σ_k c_k e^{i k dq (t_0 + j h)}, j = 0, …, m − 1, by the chirp-z transform (Bluestein).

    Returns (S, bound) as :func:`direct_sums`.  The phases are those of the exact nodes k·dq and
    times t_0 + j h (the float values of dq, t_0, h).
    """
    c = np.asarray(c, dtype=complex)
    n, m = c.size, int(m)
    L = fft_length(n + m - 1)
    theta = np.longdouble(dq) * np.longdouble(h)
    k = np.arange(max(n, m), dtype=np.longdouble)
    ph = theta / 2 * k * k
    w = np.cos(ph).astype(float) + 1j * np.sin(ph).astype(float)
    b = c if t0 == 0 else c * np.exp(1j * (np.arange(n) * float(dq)) * float(t0))
    r = np.zeros(L, dtype=complex)
    r[:m] = np.conj(w[:m])
    r[L - n + 1:] = np.conj(w[1:n][::-1])
    Fr = np.fft.fft(r)
    y = np.fft.ifft(np.fft.fft(b * w[:n], L) * Fr)[:m]
    eta = 8 * EPS * math.log2(L)
    sum_c = float(np.sum(np.abs(c)))
    norm_b = float(np.sqrt(np.sum(np.abs(b) ** 2)))
    bound = (3 * (2 * EPS_LONG * float(ph[-1]) + EPS) * sum_c
             + eta * norm_b * (float(np.max(np.abs(Fr))) + math.sqrt(L * (n + m)))
             + eta * float(np.sqrt(np.sum(np.abs(y) ** 2)))
             + EPS * (2 * (n - 1) * float(dq) * abs(float(t0)) + 1) * sum_c)
    return w[:m] * y, bound


def uniform_grid(t, min_points: int = 16):
    """Whether the distinct values of ``t`` are a uniform grid t_0 + j h, j = 0, …, M − 1.

    Returns (t_0, h, M, j, dev): the grid, the index j of every entry of the flat ``t`` and the
    largest |t − (t_0 + j h)| (a few ulps for ``np.arange`` or ``np.linspace`` grids); None when
    there are fewer than ``min_points`` distinct values or they are not uniform to 8 ulps of
    max |t|.
    """
    t = np.asarray(t, dtype=float).ravel()
    u, inv = np.unique(t, return_inverse=True)
    if u.size < max(int(min_points), 2):
        return None
    h = (u[-1] - u[0]) / (u.size - 1)
    grid = u[0] + np.arange(u.size) * h
    dev = float(np.max(np.abs(u - grid)))
    if not (h > 0 and dev <= 8 * EPS * max(abs(u[0]), abs(u[-1]))):
        return None
    return float(u[0]), float(h), int(u.size), inv.ravel(), dev

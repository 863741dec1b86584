"""Picture of a stability verdict: the curve f(q) = π − 2ηM q² K(0, q) (Sec. 3.2)."""

from __future__ import annotations

import numpy as np

from trackstab_exact import api as ts

__all__ = ["plot_stability"]


def plot_stability(verdict, ax=None, *, n: int = 4000, q_max: float | None = None):
    """f(q) = π − 2ηM q² K(0, q) for real q (and its mirror f(−q) = conj f(q)), around 0.

    The argument principle counts N from how this curve winds about 0 (see
    :func:`trackstab_exact.stability`).  The picture samples ``n`` points on a log grid plus
    dense grids around every real q with Im K(0, q) = 0 (where f is real and the curve may pass
    0; at low damping these features are as narrow as the damping).  The count itself comes
    from the adaptive scan of :func:`trackstab_exact.stability`.

    Parameters
    ----------
    verdict : StabilityVerdict (from :func:`trackstab_exact.stability`)
    """
    import matplotlib.pyplot as plt

    a, e = float(verdict.alpha), float(verdict.eta_M)
    q_hi = 20.0 if q_max is None else float(q_max)
    parts = [np.geomspace(1e-4, q_hi, n)]
    width = max(1e-7, 50 * float(max(verdict.params.damping)))
    for p in ts.instability_points(verdict.params, verdict.alpha):
        qk = float(p.q)
        parts.append(qk * (1 + width * np.sinh(np.linspace(-6, 6, 600)) / np.sinh(6)))
    q = np.unique(np.concatenate(parts))
    q = q[q > 0]
    K = np.asarray(ts.flexibility(verdict.params, a, q), dtype=complex)
    f = np.pi - 2 * e * q * q * K
    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 5), layout="constrained")
    ax.plot(f.real, f.imag, lw=1.0, label="f(q), q > 0")
    ax.plot(f.real, -f.imag, lw=0.8, ls="--", color="C0", alpha=0.6, label="f(−q) = conj f(q)")
    ax.plot([0], [0], "k+", ms=12, mew=1.5, label="0")
    lim = 4 * np.pi
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("Re f")
    ax.set_ylabel("Im f")
    ax.set_title(f"α = {a:g}, ηM = {e:g}: N = {int(verdict)} ({verdict.verdict})", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    # how the curve passes 0: an inset of half-width 8 × its closest distance
    d = float(np.min(np.abs(f)))
    if 0 < d < 0.5:
        r = 8 * d
        ins = ax.inset_axes([0.04, 0.04, 0.4, 0.4])
        ins.plot(f.real, f.imag, lw=1.0)
        ins.plot(f.real, -f.imag, lw=0.8, ls="--", color="C0", alpha=0.6)
        ins.plot([0], [0], "k+", ms=10, mew=1.2)
        ins.set_xlim(-r, r)
        ins.set_ylim(-r, r)
        ins.tick_params(labelsize=6)
        ins.set_title(f"near 0 (closest |f| = {d:.2g})", fontsize=6)
    return ax.figure

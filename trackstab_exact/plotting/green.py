"""Plots of the Green's-function method: D-decomposition diagrams (Figs. 3, 4, 20) and time
series with a contact spring against the semi-analytical series (Figs. 21, 22)."""

from __future__ import annotations

import numpy as np

from trackstab_exact import api as ts

__all__ = ["plot_d_decomposition", "plot_green_series", "plot_green_kernel"]


def _zoom_box(res: ts.DDecomposition):
    """A window around (1, 0) that shows how the curve passes the point."""
    d = max(res.closest_distance, 1e-12)
    return 8 * d


def plot_d_decomposition(res: ts.DDecomposition, ax=None, *, zoom=None, shifted: bool = True, title=None,
                         legend: bool = True):
    """The D-decomposition diagram of Sec. 4.1: the curve (Re Z(α, ±iq), Im Z(α, ±iq)).

    Parameters
    ----------
    res : DDecomposition (from :func:`trackstab_exact.d_decomposition`)
    ax : matplotlib Axes, optional
    zoom : None, "auto" or float
        None: the whole curve (|Z| clipped to a readable range); "auto": a window of
        half-width 8× the closest distance around the point (1, 0) (how the paper's Fig. 20
        shows the decision); a float: that half-width.
    shifted : draw Z(α, ζ ± iq) for the small ζ > 0 of ``res`` (dashed; it runs through the
        unstable side, like the paper's second curve).
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5.2, 4.6), layout="constrained")
    q, z = res.curve
    ax.plot(z.real, z.imag, "-", color="tab:blue", lw=1.4, label="Z(α, ±iq)")
    if shifted:
        zs = np.concatenate([np.conj(res.z_shifted[:0:-1]), res.z_shifted])
        ax.plot(zs.real, zs.imag, "--", color="tab:orange", lw=1.0, label=f"Z(α, ζ ± iq), ζ = {res.zeta:.3g}")
    ax.plot([1], [0], "o", color="k", ms=5, label="(1, 0)")
    # direction of increasing q on the upper branch near the closest approach
    k = int(np.argmin(np.abs(1 - res.z)))
    if 0 < k < res.z.size - 1:
        z0, z1 = res.z[k], res.z[k + 1]
        ax.annotate("", xy=(z1.real, z1.imag), xytext=(z0.real, z0.imag),
                    arrowprops=dict(arrowstyle="->", color="tab:blue"))
    if zoom is not None:
        hw = _zoom_box(res) if zoom == "auto" else float(zoom)
        ax.set_xlim(1 - hw, 1 + hw)
        ax.set_ylim(-hw, hw)
    else:
        r = np.percentile(np.abs(z), 90)
        lim = max(2.0, 1.2 * r)
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
    ax.axhline(0, color="0.8", lw=0.6, zorder=0)
    ax.axvline(0, color="0.8", lw=0.6, zorder=0)
    ax.set_xlabel("Re Z")
    ax.set_ylabel("Im Z")
    verdict = "stable" if res.stable else f"unstable ({res.unstable_roots} roots, Im q < 0)"
    kc = "" if res.kappa_c is None else f", κc = {float(res.kappa_c):g}"
    ax.set_title(title or f"α = {float(res.alpha):g}, ηM = {float(res.eta_M):g}{kc}: {verdict}", fontsize=9)
    if legend:
        ax.legend(fontsize=7, loc="best")
    return ax


def plot_green_series(series, ax=None, *, labels=None, sam=None, sam_label="SAM", every: int = 1,
                      title=None):
    """Beam deflection under the mass, w̃(0, τ), from one or more Green's-function series.

    Parameters
    ----------
    series : GreenTimeSeries or a list of them
    labels : labels of the series (default "GFM κc = …")
    sam : (taus, w) of a semi-analytical series to draw on top (markers), optional
    every : plot every n-th time step (long series)
    """
    import matplotlib.pyplot as plt

    if isinstance(series, ts.GreenTimeSeries):
        series = [series]
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 3.6), layout="constrained")
    if labels is None:
        labels = ["GFM rigid" if s.kappa_c is None else f"GFM κc = {float(s.kappa_c):g}" for s in series]
    for s, lab in zip(series, labels):
        ax.plot(s.tau[::every], s.w[::every], lw=0.8, label=lab)
    if sam is not None:
        t, w = sam
        ax.plot(t, w, ".", ms=2.5, color="k", label=sam_label)
    ax.set_xlabel("τ")
    ax.set_ylabel("w̃(0, τ)")
    if title:
        ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="best")
    return ax


def plot_green_kernel(kernel: ts.GreenKernel, ax=None, *, tau_max=None):
    """The beam's time-domain Green's function at the mass g_w(τ) (Eq. 112) with √τ/(4√π)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3.4), layout="constrained")
    if kernel.g.size == 0:
        raise ValueError("the kernel was computed with with_g=False")
    tau = np.arange(kernel.g.size) * kernel.dtau
    m = tau <= (tau_max if tau_max is not None else tau[-1])
    ax.plot(tau[m], kernel.g[m], lw=0.9, label="g_w(τ)")
    ts = tau[m][tau[m] < 2]
    ax.plot(ts, np.sqrt(ts) / (4 * np.sqrt(np.pi)), "--", lw=0.8, label="√τ/(4√π)")
    ax.set_xlabel("τ")
    ax.set_ylabel("g_w")
    ax.legend(fontsize=7)
    return ax

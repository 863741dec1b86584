"""Plots of the steady-state parametric analysis (Figs. 5, 9–12) and the finite-beam validation."""

from __future__ import annotations

import numpy as np

from trackstab_exact import api as ts

__all__ = ["plot_parametric", "plot_parametric_family", "plot_finite_beam_response", "plot_finite_beam_growth"]

_CURVES = (("max", "max", "tab:red"), ("min", "min", "tab:blue"), ("active", "AP", "k"))
_LINE = {"CV": dict(color="0.3", ls="-", lw=0.9), "FCV": dict(color="tab:orange", ls="--", lw=0.9),
         "PCV": dict(color="tab:green", ls=":", lw=1.2)}


def _auto_ylim(sweep: ts.SteadySweep, sel):
    ys = np.concatenate([np.abs(sweep.curve(c)[sel]) for c, _, _ in _CURVES])
    ys = ys[np.isfinite(ys)]
    if ys.size == 0:
        return (-1, 1)
    top = float(np.percentile(ys, 97)) * 1.6 + 1e-12
    return (-top, top)


def plot_parametric(sweep: ts.SteadySweep, analysis: ts.PseudocriticalAnalysis | None = None, *, ax=None,
                    xlim=None, ylim=None, title: str | None = None, labels: bool = True):
    """max_ξ w̃, min_ξ w̃ and w̃(0) against α, with CV / FCV / PCV lines (Figs. 9–12).

    Parameters
    ----------
    sweep : SteadySweep
        From :func:`~trackstab_exact.steady.parametric_sweep`.
    analysis : PseudocriticalAnalysis, optional
        Vertical lines at its CVs (solid), FCVs (dashed) and PCVs (dotted), labelled.
    xlim, ylim : (lo, hi), optional
        Default: the sweep's range; ±1.6 × the 97th percentile of |w̃| (undamped curves diverge
        at CVs and FCVs).

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.0), layout="constrained")
    al = sweep.alphas
    lo, hi = xlim if xlim is not None else (float(al.min()), float(al.max()))
    sel = (al >= lo) & (al <= hi)
    for name, lab, col in _CURVES:
        ax.plot(al[sel], sweep.curve(name)[sel], color=col, lw=1.0, label=lab)
    ax.axhline(0, color="0.7", lw=0.5)
    if analysis is not None:
        for it in analysis:
            if lo <= it.alpha <= hi:
                ax.axvline(it.alpha, **_LINE[it.kind])
                if labels:
                    ax.annotate(f"{it.label} {it.alpha:.3f}", (it.alpha, 1.0), xycoords=("data", "axes fraction"),
                                rotation=90, va="top", ha="right", fontsize=7, color=_LINE[it.kind]["color"])
    ax.set_xlim(lo, hi)
    ax.set_ylim(*(ylim if ylim is not None else _auto_ylim(sweep, sel)))
    ax.set_xlabel("α")
    ax.set_ylabel("w̃ / w_st")
    damp = "/".join(f"{float(d):g}" for d in sweep.params.damping)
    ax.set_title(title if title is not None else f"steady state, η = {damp}", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    return ax


def plot_parametric_family(sweeps, labels, *, markers=None, fig=None, title: str | None = None,
                           ylim=None):
    """Fig. 5 style: max, min and w̃(0) against α for a family of parameter sets (three panels).

    ``markers``: optional list (per sweep) of (α, kind) pairs drawn as ticks on the curves
    (CV: circle, PCV: triangle).
    """
    import matplotlib.pyplot as plt

    if fig is None:
        fig = plt.figure(figsize=(12, 4.2), layout="constrained")
    axes = fig.subplots(1, 3, sharex=True)
    cmap = plt.get_cmap("viridis")
    n = len(sweeps)
    for i, (S, lab) in enumerate(zip(sweeps, labels)):
        col = cmap(i / max(1, n - 1))
        for ax, (name, nice, _) in zip(axes, _CURVES):
            y = S.curve(name)
            ax.plot(S.alphas, y, color=col, lw=0.9, label=lab)
            if markers is not None:
                for a, kind in markers[i]:
                    j = int(np.argmin(np.abs(S.alphas - a)))
                    ax.plot([S.alphas[j]], [np.clip(y[j], *(ax.get_ylim()))], marker="o" if kind == "CV" else "^",
                            color=col, ms=4, mfc="white" if kind == "PCV" else col)
    for ax, (name, nice, _) in zip(axes, _CURVES):
        allv = np.concatenate([np.abs(S.curve(name)) for S in sweeps])
        top = float(np.percentile(allv[np.isfinite(allv)], 97)) * 1.6
        lo = -top if name != "max" else -0.1 * top
        hi = top if name != "min" else 0.1 * top
        ax.set_ylim(*(ylim if ylim is not None else (lo, hi)))
        ax.set_title(nice, fontsize=9)
        ax.set_xlabel("α")
        ax.axhline(0, color="0.7", lw=0.5)
    axes[0].set_ylabel("w̃ / w_st")
    axes[2].legend(fontsize=6, ncol=2)
    if title:
        fig.suptitle(title, fontsize=9)
    return fig


def plot_finite_beam_response(response: ts.FiniteBeamResponse, steady_value=None, *, ax=None, title=None):
    """Deflection at the moving point of the finite beam against the load position, with the
    infinite-beam steady value w̃(0) (Sec. 3.4 validation)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.6), layout="constrained")
    ax.plot(response.position, response.w, lw=0.8, label=f"finite beam, L̃ = {response.length:g}")
    if steady_value is not None:
        ax.axhline(steady_value, color="tab:red", ls="--", lw=1.0, label="infinite beam, steady state")
    ax.set_xlabel("load position χx")
    ax.set_ylabel("w̃ at the moving point")
    ax.set_title(title if title is not None else f"α = {response.alpha:g}", fontsize=9)
    ax.legend(fontsize=7)
    return ax


def plot_finite_beam_growth(alphas, peaks: dict, resonances=(), *, ax=None, title=None):
    """Largest |w̃| at the moving point over the traverse against α, one curve per beam length
    (``peaks``: {L̃: array}); resonances (α, label, kind) as vertical lines."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 3.6), layout="constrained")
    for L, y in sorted(peaks.items()):
        ax.plot(alphas, y, marker=".", lw=0.9, label=f"L̃ = {L:g}")
    for a, lab, kind in resonances:
        if alphas.min() <= a <= alphas.max():
            ax.axvline(a, **_LINE[kind])
            ax.annotate(f"{lab} {a:.4f}", (a, 1.0), xycoords=("data", "axes fraction"), rotation=90,
                        va="top", ha="right", fontsize=7)
    ax.set_yscale("log")
    ax.set_xlabel("α")
    ax.set_ylabel("max |w̃| at the moving point")
    ax.set_title(title or "finite beam: resonance at CV and FCV", fontsize=9)
    ax.legend(fontsize=7)
    return ax

"""Dispersion diagram of the long finite beam (Sec. 3.4) with the moving-force resonances (Sec. 3.3)."""

from __future__ import annotations

import numpy as np

from trackstab_exact.params import TrackParams
from trackstab_exact.resonance import (ResonanceTable, alpha_branches, critical_velocities,
                                       dispersion_branches)

__all__ = ["plot_dispersion"]

_BRANCH_COLORS = ("tab:blue", "tab:green", "tab:purple")
_KIND_STYLE = {"CV": dict(color="tab:red", marker="o", mfc="tab:red"),
               "FCV": dict(color="tab:orange", marker="s", mfc="white")}


def plot_dispersion(params: TrackParams, table: ResonanceTable | None = None, *, p_max=None,
                    n: int = 1200, log: bool | None = None, fig=None, title: str | None = None):
    """Two-panel dispersion diagram: ϖ_k(p) with the tangent lines ϖ = α p, and α_k(p) = ϖ_k/p.

    Parameters
    ----------
    params : TrackParams
        Damping is ignored (undamped branches, Eqs. 67–68).
    table : ResonanceTable, optional
        The resonances to mark; computed with :func:`critical_velocities` (15 digits) if omitted.
    p_max : float, optional
        Right end of the p-axis (default 1.6 × the largest resonant p, at least 2).
    n : int
        Number of p samples per curve.
    log : bool, optional
        Logarithmic axes (ϖ–p log-log, α log); default: when the resonant α span more than a
        factor 4 (the tangent lines ϖ = α p are then parallel lines of slope 1).
    fig : matplotlib Figure, optional
        Figure to draw into (two axes are added); a new one otherwise.

    Returns
    -------
    matplotlib.figure.Figure
        Left: ϖ_1, ϖ_2, ϖ_3 against p, each CV (filled circle) and FCV (open square) at its
        tangency point with the line ϖ = α p through the origin.  Right: α_k(p) with the
        stationary points marked (minima CV, maxima FCV) and labelled as in Table 3.
    """
    import matplotlib.pyplot as plt

    if table is None:
        table = critical_velocities(params, digits=15)
    ps_res = [float(r.p) for r in table]
    al_res = [float(r.alpha) for r in table]
    if p_max is None:
        p_max = max(2.0, 1.6 * max(ps_res, default=1.0))
    if log is None:
        log = bool(al_res) and max(al_res) > 4 * min(al_res)
    p = np.geomspace(p_max / 200, p_max, n) if log else np.linspace(p_max / n, p_max, n)
    w = dispersion_branches(params, p)
    a = alpha_branches(params, p)
    if fig is None:
        fig = plt.figure(figsize=(11, 4.4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)

    w_top = 1.35 * max([al * pp for al, pp in zip(al_res, ps_res)] + [float(np.nanmax(w[:, 1]))])
    for k in range(3):
        ax1.plot(p, w[:, k], color=_BRANCH_COLORS[k], lw=1.6, label=f"ϖ$_{k + 1}$(p)")
        ax2.plot(p, a[:, k], color=_BRANCH_COLORS[k], lw=1.6, label=f"α$_{k + 1}$(p) = ϖ$_{k + 1}$/p")
    seen = set()
    for i, (r, al, pp) in enumerate(zip(table, al_res, ps_res)):
        st = _KIND_STYLE[r.kind]
        lab = r.kind if r.kind not in seen else None
        seen.add(r.kind)
        ax1.plot([p[0], p_max], [al * p[0], al * p_max], color=st["color"], lw=0.8, ls="--", alpha=0.8)
        ax1.plot([pp], [al * pp], ls="none", ms=6, marker=st["marker"], color=st["color"],
                 mfc=st["mfc"], label=lab)
        ax2.plot([pp], [al], ls="none", ms=6, marker=st["marker"], color=st["color"], mfc=st["mfc"],
                 label=lab)
        ax2.annotate(f"{r.label} {al:.3f}", (pp, al), textcoords="offset points",
                     xytext=(6, 5 if i % 2 == 0 else -11),
                     fontsize=8, color=st["color"])
    if log:
        ax1.set_xscale("log")
        ax1.set_yscale("log")
        ax1.set_xlim(p[0], p_max)
        ax1.set_ylim(max(float(np.nanmin(w[:, 0])), 1e-3 * w_top) / 1.5, w_top)
        ax2.set_yscale("log")
    else:
        ax1.set_xlim(0, p_max)
        ax1.set_ylim(0, w_top)
    ax1.set_xlabel("wavenumber p")
    ax1.set_ylabel("natural frequency ϖ")
    ax1.set_title("(a) dispersion branches, tangent lines ϖ = α p")
    ax1.legend(fontsize=8, loc="upper left")
    a_top = 1.6 * max(al_res, default=1.0)
    ax2.set_xlim(0 if not log else p[0], p_max)
    ax2.set_ylim(0 if not log else min(al_res) / 3, a_top)
    if log:
        ax2.set_xscale("log")
    ax2.set_xlabel("wavenumber p")
    ax2.set_ylabel("velocity ratio α")
    ax2.set_title("(b) α$_k$(p): minima CV, maxima FCV")
    ax2.legend(fontsize=8, loc="best")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    _zoom_closest_pair(ax2, params, table, al_res, ps_res, log)
    fig.suptitle(title if title is not None else f"Dispersion diagram, {params}", fontsize=9)
    return fig


def _zoom_closest_pair(ax, params, table, al_res, ps_res, log):
    """Inset of panel (b) around the two resonances closest on the plot (if they overlap)."""
    if len(table) < 2:
        return
    fig = ax.figure
    fig.canvas.draw_idle()
    to_axes = ax.transData + ax.transAxes.inverted()
    xy = to_axes.transform(np.column_stack([ps_res, al_res]))
    best, pair = np.inf, None
    for i in range(len(xy)):
        for j in range(i + 1, len(xy)):
            d = float(np.hypot(*(xy[i] - xy[j])))
            if d < best:
                best, pair = d, (i, j)
    if best > 0.04:
        return
    ax.legend(fontsize=7, loc="lower left")
    i, j = pair
    pc, ac = (ps_res[i] + ps_res[j]) / 2, (al_res[i] + al_res[j]) / 2
    dp = max(abs(ps_res[i] - ps_res[j]), 1e-6 * pc) * 4
    da = max(abs(al_res[i] - al_res[j]), 1e-6 * ac) * 4
    ins = ax.inset_axes([0.52, 0.42, 0.45, 0.33])
    pz = np.linspace(pc - dp, pc + dp, 400)
    az = alpha_branches(params, pz)
    for k in range(3):
        ins.plot(pz, az[:, k], color=_BRANCH_COLORS[k], lw=1.2)
    for idx in (i, j):
        r = table[idx]
        st = _KIND_STYLE[r.kind]
        ins.plot([ps_res[idx]], [al_res[idx]], ls="none", ms=5, marker=st["marker"], color=st["color"],
                 mfc=st["mfc"])
    ins.set_xlim(pc - dp, pc + dp)
    ins.set_ylim(ac - da, ac + da)
    ins.tick_params(labelsize=6)
    ins.set_title(f"zoom: {table[i].label} / {table[j].label}", fontsize=7)
    ins.grid(alpha=0.3)

"""Instability lines in the α–ηM plane (Figs. 6, 7, 13–19) and real mass-induced frequencies q_M
against α (Figs. 8, 13b, 14b)."""

from __future__ import annotations

import numpy as np

from trackstab_exact.instability import InstabilityLines

__all__ = ["plot_instability_lines", "plot_qm"]

_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink",
           "tab:gray", "tab:olive", "tab:cyan")


def _levels(lines):
    if isinstance(lines, InstabilityLines):
        return [lines]
    levels = list(lines)
    if not levels or not all(isinstance(L, InstabilityLines) for L in levels):
        raise ValueError("lines must be an InstabilityLines or a sequence of them")
    return levels


def _label(L, labels, i):
    if labels is not None:
        return labels[i]
    d = L.params.damping
    if d[0] == d[1] == d[2]:
        return f"ηp = ηb = ηf = {float(d[0]):g}"
    return "ηp, ηb, ηf = " + ", ".join(f"{float(x):g}" for x in d)


def _vertical_lines(ax, resonances, pcv):
    out = []
    if resonances is not None:
        for r in resonances:
            a, kind = (r.alpha, r.kind) if hasattr(r, "kind") else r
            lab = getattr(r, "label", kind)
            ls = "-" if str(kind).upper().startswith("CV") else ":"
            ax.axvline(float(a), color="k", lw=0.8, ls=ls)
            out.append((float(a), lab))
    for k, a in enumerate(pcv or ()):
        ax.axvline(float(a), color="0.4", lw=0.8, ls="--")
        out.append((float(a), f"PCV{k + 1}"))
    return out


def plot_instability_lines(lines, resonances=None, *, pcv=(), labels=None, ax=None, eta_M_max=None,
                           alpha_range=None, log=True, title=None, mark_closed=True):
    """Branches of the instability lines in the α–ηM plane with CV/FCV (and PCV) vertical lines.

    Parameters
    ----------
    lines : InstabilityLines or a sequence of them (several damping levels on one figure)
    resonances : ResonanceTable or sequence of (α, kind), optional
        Drawn as vertical lines: CV solid, FCV dotted (Table 3).
    pcv : sequence of numbers
        Pseudocritical velocities, dashed vertical lines.
    labels : sequence of str, optional
        Legend entries per damping level (default: the damping values).
    eta_M_max, alpha_range : optional
        Axis limits (default: the window of the first level).
    log : bool
        Logarithmic ηM axis (the paper's low-damping figures use it).
    mark_closed : bool
        Closed branches drawn with a thicker line.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    levels = _levels(lines)
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 5), layout="constrained")
    else:
        fig = ax.figure
    for i, L in enumerate(levels):
        c = _COLORS[i % len(_COLORS)]
        first = True
        for b in L.branches:
            ax.plot(b.alpha, b.eta_M, color=c, lw=2.0 if (b.closed and mark_closed) else 1.2,
                    label=_label(L, labels, i) if first else None)
            first = False
        if first:  # no branch in the window: keep the legend entry
            ax.plot([], [], color=c, label=_label(L, labels, i))
    marks = _vertical_lines(ax, resonances, pcv)
    lo, hi = alpha_range if alpha_range is not None else (float(levels[0].alpha_range[0]),
                                                          float(levels[0].alpha_range[1]))
    ax.set_xlim(float(lo), float(hi))
    top = float(eta_M_max) if eta_M_max is not None else levels[0].eta_M_max
    if log:
        ax.set_yscale("log")
        mins = [b.eta_M_min for L in levels for b in L.branches]
        bottom = max(min(mins) / 2, top * 1e-6) if mins else top * 1e-3
        ax.set_ylim(bottom, top)
    else:
        ax.set_ylim(0, top)
    for a, lab in marks:
        if float(lo) <= a <= float(hi):
            ax.text(a, 1.01, lab, transform=ax.get_xaxis_transform(), rotation=90, fontsize=7,
                    ha="center", va="bottom")
    ax.set_xlabel("α")
    ax.set_ylabel("ηM")
    ax.legend(fontsize=8, loc="best")
    if title:
        ax.set_title(title, pad=28)
    return fig


def plot_qm(lines, resonances=None, *, pcv=(), labels=None, ax=None, alpha_range=None, log=True,
            title=None):
    """Real-valued mass-induced frequencies q_M on the instability lines against α (Fig. 8).

    Same arguments as :func:`plot_instability_lines`; the ordinate is the real q of each branch
    point (where a root of π − 2ηM q² K crosses the real axis).
    """
    import matplotlib.pyplot as plt

    levels = _levels(lines)
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 5), layout="constrained")
    else:
        fig = ax.figure
    for i, L in enumerate(levels):
        c = _COLORS[i % len(_COLORS)]
        first = True
        for b in L.branches:
            ax.plot(b.alpha, b.q, color=c, lw=1.2, label=_label(L, labels, i) if first else None)
            first = False
        if first:
            ax.plot([], [], color=c, label=_label(L, labels, i))
    _vertical_lines(ax, resonances, pcv)
    lo, hi = alpha_range if alpha_range is not None else (float(levels[0].alpha_range[0]),
                                                          float(levels[0].alpha_range[1]))
    ax.set_xlim(float(lo), float(hi))
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("α")
    ax.set_ylabel("q_M (real)")
    ax.legend(fontsize=8, loc="best")
    if title:
        ax.set_title(title)
    return fig

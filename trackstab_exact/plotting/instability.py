"""Instability lines in the α–ηM plane (Figs. 6, 7, 13–19) and real mass-induced frequencies q_M
against α (Figs. 8, 13b, 14b).

Reading aids the figures of the paper leave to the eye: each branch has its own colour (several
damping levels on one axes share a hue family, one shade per branch), closed branches are drawn
thicker with a marker at their lowest ηM, the legend says in words where each branch starts and
ends, the CV/FCV labels are spread so that they never overlap (a thin leader points to each
line), an optional inset zooms into the crowded region near the critical velocities, and an
optional level ηM is drawn with its unstable α-intervals shaded (from :func:`unstable_intervals`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.artist import Artist
from matplotlib.text import Text
from matplotlib.ticker import MaxNLocator

from trackstab_exact import api as ts

__all__ = ["plot_instability_lines", "plot_qm", "branch_description", "damping_label"]

_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink",
           "tab:gray", "tab:olive", "tab:cyan")
#: one colour family per damping level when several levels share an axes
_FAMILIES = ("Blues", "Oranges", "Greens", "Reds", "Purples", "Greys")

_END_WORDS = {
    "q->0": "q → 0 asymptote",
    "K->0": "K → 0 asymptote",
    "alpha_min": "left edge",
    "alpha_max": "right edge",
    "eta_M_max": "top",
    "closed": "closed",
    "stalled": "stalled (unresolved)",
}

_INTERVAL_COLOR = "crimson"


def _levels(lines):
    if isinstance(lines, ts.InstabilityLines):
        return [lines]
    levels = list(lines)
    if not levels or not all(isinstance(L, ts.InstabilityLines) for L in levels):
        raise ValueError("lines must be an InstabilityLines or a sequence of them")
    return levels


def damping_label(params) -> str:
    """The damping of a parameter set in words: ``"ηp = ηb = ηf = 1e-06"`` (or the three values)."""
    d = params.damping
    if d[0] == d[1] == d[2]:
        return f"ηp = ηb = ηf = {float(d[0]):g}"
    return "ηp, ηb, ηf = " + ", ".join(f"{float(x):g}" for x in d)


def _label(L, labels, i):
    return labels[i] if labels is not None else damping_label(L.params)


def _fmt_eta(x) -> str:
    return f"{x:.0f}" if x >= 100 else f"{x:.3g}"


def branch_description(branch, index: int) -> str:
    """One legend line for a branch: its number, how its ends leave the window, its lowest ηM.

    >>> from types import SimpleNamespace as NS
    >>> import numpy as np
    >>> b = NS(closed=False, ends=("eta_M_max", "alpha_max"), eta_M=np.array([40.0, 17.9, 20.0]))
    >>> branch_description(b, 0)
    'branch 1: top → right edge, lowest ηM 17.9'
    >>> branch_description(NS(closed=False, ends=("eta_M_max", "eta_M_max"), eta_M=np.array([7e3, 1e4])), 1)
    'branch 2: a dip in from the top, lowest ηM 7000'
    >>> branch_description(NS(closed=True, ends=("closed", "closed"), eta_M=np.array([300.0, 280.0])), 2)
    'branch 3: closed loop, lowest ηM 280'
    """
    low = _fmt_eta(float(np.min(branch.eta_M))) if len(branch.eta_M) else "?"
    if branch.closed:
        return f"branch {index + 1}: closed loop, lowest ηM {low}"
    if tuple(branch.ends) == ("eta_M_max", "eta_M_max"):
        return f"branch {index + 1}: a dip in from the top, lowest ηM {low}"
    a, b = (_END_WORDS.get(e, str(e)) for e in branch.ends)
    return f"branch {index + 1}: {a} → {b}, lowest ηM {low}"


def _branch_colors(levels, color_by, level_colors=None):
    """Colour of every (level, branch): distinct per branch; a hue family per level if several;
    ``level_colors`` (one colour per level) colours every branch of a level alike."""
    import matplotlib

    if color_by not in ("auto", "branch", "level"):
        raise ValueError(f"color_by must be 'auto', 'branch' or 'level', not {color_by!r}")
    if level_colors is not None:
        if len(level_colors) != len(levels):
            raise ValueError(f"level_colors must give one colour per level ({len(levels)}), not {len(level_colors)}")
        return [[c] * len(L.branches) + ([c] if not L.branches else []) for c, L in zip(level_colors, levels)]
    if color_by == "auto":
        color_by = "branch" if len(levels) == 1 else "level"
    out = []
    for i, L in enumerate(levels):
        n = len(L.branches)
        if color_by == "branch" and len(levels) == 1:
            cmap = matplotlib.colormaps["tab20"] if n > len(_COLORS) else None
            out.append([cmap(k % 20) if cmap else _COLORS[k] for k in range(n)])
        else:
            fam = matplotlib.colormaps[_FAMILIES[i % len(_FAMILIES)]]
            shades = np.linspace(0.9, 0.45, n) if n > 1 else [0.75]
            out.append([fam(s) for s in shades])
    return out


def _draw_branches(ax, levels, colors, y, mark_closed, linestyles=None):
    """The branch curves (``y``: "eta_M" or "q"; ``linestyles``: one per level, or None for
    solid lines); returns legend handles and labels."""
    from matplotlib.lines import Line2D

    handles, texts = [], []
    single = len(levels) == 1
    styles = list(linestyles) if linestyles is not None else ["-"] * len(levels)
    if len(styles) != len(levels):
        raise ValueError(f"linestyles must give one style per level ({len(levels)}), not {len(styles)}")
    for i, L in enumerate(levels):
        for k, b in enumerate(L.branches):
            closed = bool(b.closed and mark_closed)
            (h,) = ax.plot(b.alpha, getattr(b, y), color=colors[i][k], lw=2.4 if closed else 1.3,
                           ls=styles[i], solid_capstyle="round", zorder=3)
            if closed:
                j = int(np.argmin(b.eta_M))
                ax.plot([b.alpha[j]], [getattr(b, y)[j]], marker="o", ms=5, color=colors[i][k], mec="k",
                        mew=0.6, zorder=4)
            if single:
                handles.append(h)
                texts.append(branch_description(b, k))
        if not single:
            mid = colors[i][len(colors[i]) // 2] if colors[i] else "0.5"
            nc = sum(1 for b in L.branches if b.closed)
            handles.append(Line2D([], [], color=mid, lw=2, ls=styles[i]))
            texts.append(f"{damping_label(L.params)}: {_count_words(len(L.branches), nc)}")
    if mark_closed and any(b.closed for L in levels for b in L.branches) and not single:
        handles.append(Line2D([], [], color="0.3", lw=2.4, marker="o", mec="k", mew=0.6, ms=5))
        texts.append("closed branch (thick, ● at its lowest ηM)")
    if single and not levels[0].branches:
        handles.append(Line2D([], [], color="0.5"))
        texts.append("no branch in the window")
    return handles, texts


def _count_words(n, nc) -> str:
    closed = "none closed" if nc == 0 else f"{nc} closed"
    return f"{n} branch{'es' if n != 1 else ''}, {closed}"


def _vertical_lines(ax, resonances, pcv):
    out = []
    if resonances is not None:
        for r in resonances:
            a, kind = (r.alpha, r.kind) if hasattr(r, "kind") else r
            lab = getattr(r, "label", kind)
            ls = "-" if str(kind).upper().startswith("CV") else ":"
            ax.axvline(float(a), color="k", lw=0.8, ls=ls, zorder=1)
            out.append((float(a), str(lab)))
    for k, a in enumerate(pcv or ()):
        ax.axvline(float(a), color="0.4", lw=0.8, ls="--", zorder=1)
        out.append((float(a), f"PCV{k + 1}"))
    return out


def _spread(xs, widths, lo=0.0, hi=1.0):
    """Centres for labels of the given widths, as close as possible to ``xs`` (sorted) without
    overlapping, inside [lo, hi] (all in axes fractions).

    >>> [round(x, 3) for x in _spread([0.5, 0.5, 0.5], [0.1, 0.1, 0.1])]
    [0.4, 0.5, 0.6]
    >>> [round(x, 3) for x in _spread([0.1, 0.9], [0.1, 0.1])]
    [0.1, 0.9]
    """
    order = np.argsort(xs)
    x = np.asarray(xs, float)[order]
    w = np.asarray(widths, float)[order]
    # clusters of touching labels, each centred on the mean of its targets
    groups = [[i] for i in range(len(x))]
    while True:
        pos = []
        for g in groups:
            span = w[g].sum()
            centre = float(np.mean(x[g]))
            start = min(max(centre - span / 2, lo), max(hi - span, lo))
            pos.append(start)
        merged = False
        for j in range(len(groups) - 1):
            end_j = pos[j] + w[groups[j]].sum()
            if end_j > pos[j + 1] + 1e-12:
                groups[j:j + 2] = [groups[j] + groups[j + 1]]
                merged = True
                break
        if not merged:
            break
    centres = np.empty(len(x))
    for g, start in zip(groups, pos):
        c = start
        for i in g:
            centres[i] = c + w[i] / 2
            c += w[i]
    out = np.empty(len(x))
    out[order] = centres
    return [float(v) for v in out]


class _LabelSpreader(Artist):
    """Moves resonance labels apart at draw time, once the layout has fixed the axes' size.

    Added to an axes as an invisible artist drawn before the labels (lowest zorder): its
    ``draw`` measures each label with the renderer and spreads the labels (:func:`_spread`)
    along the axes, so that they never overlap whatever the final figure layout.
    """

    def __init__(self, texts, alphas, y):
        super().__init__()
        self._texts, self._alphas, self._y = texts, alphas, y
        self.set_zorder(-100)

    def draw(self, renderer):
        ax = self.axes
        box = ax.get_window_extent(renderer)
        if box.width <= 0:
            return
        xs = [(ax.transData.transform((a, 1.0))[0] - box.x0) / box.width for a in self._alphas]
        widths = [Text.get_window_extent(t, renderer).width / box.width + 0.012 for t in self._texts]
        for t, c in zip(self._texts, _spread(xs, widths)):
            if hasattr(t, "xyann"):
                t.xyann = (c, self._y)
            else:
                t.set_position((c, self._y))


def _label_lines(ax, marks, lo, hi, fontsize=7):
    """CV/FCV/PCV names above the axes, spread so that they never overlap, each with a leader
    line to its vertical line.  Returns the text artists."""
    inside = [(a, lab) for a, lab in marks if lo <= a <= hi]
    if not inside:
        return []
    tr = ax.transScale + ax.transLimits
    texts = []
    for a, lab in inside:
        xc = float(tr.transform((a, 1.0))[0])
        t = ax.annotate(lab, xy=(a, 1.0), xycoords=ax.get_xaxis_transform(), xytext=(xc, 1.045),
                        textcoords="axes fraction", ha="center", va="bottom", fontsize=fontsize,
                        arrowprops=dict(arrowstyle="-", lw=0.5, color="0.3", shrinkA=0, shrinkB=0),
                        annotation_clip=False)
        t.set_gid("resonance-label")
        texts.append(t)
    ax.add_artist(_LabelSpreader(texts, [a for a, _ in inside], 1.045))
    return texts


def _interval_bounds(intervals):
    out = []
    for iv in intervals or ():
        lo, hi = (iv.alpha_lo, iv.alpha_hi) if hasattr(iv, "alpha_lo") else iv
        out.append((float(lo), float(hi)))
    return out


def _fmt_alpha(x) -> str:
    return f"{x:.6f}".rstrip("0").rstrip(".")


def _interval_words(level, bounds, hi_end=None) -> str:
    if not bounds:
        return f"ηM = {level:g}: stable in the window"
    parts = [f"[{_fmt_alpha(a)}, {_fmt_alpha(b)}]" for a, b in bounds[:3]]
    more = f" ∪ … ({len(bounds)} intervals)" if len(bounds) > 3 else ""
    return f"ηM = {level:g}: unstable for α in " + " ∪ ".join(parts) + more


def _draw_level(ax, level, bounds, narrow_marks=True):
    """The level ηM (dashed) with its unstable α-intervals shaded and drawn thick on the level."""
    ax.axhline(level, color="k", lw=0.9, ls="--", zorder=2)
    lo, hi = ax.get_xlim()
    for a, b in bounds:
        ax.axvspan(a, b, color=_INTERVAL_COLOR, alpha=0.12, lw=0, zorder=0)
        ax.plot([a, b], [level, level], color=_INTERVAL_COLOR, lw=4, solid_capstyle="butt", zorder=5)
        if narrow_marks and (b - a) < 0.01 * (hi - lo):   # too narrow to see: mark it
            ax.plot([0.5 * (a + b)], [level], marker="v", ms=7, color=_INTERVAL_COLOR, mec="k", mew=0.5,
                    zorder=6)
    ax.set_xlim(lo, hi)


def _ylim(levels, top, log, alpha_window=None):
    etas = []
    for L in levels:
        for b in L.branches:
            e = np.asarray(b.eta_M, float)
            if alpha_window is not None:
                a = np.asarray(b.alpha, float)
                e = e[(a >= alpha_window[0]) & (a <= alpha_window[1])]
            etas.extend(e[np.isfinite(e) & (e > 0)])
    if not log:
        return 0.0, top
    if not etas:
        return top * 1e-3, top
    return max(min(etas) / 2, top * 1e-6), top


def _add_inset(ax, levels, colors, inset, marks, log, top, level, bounds, mark_closed, bounds_box,
               linestyles=None):
    """Zoom into α ∈ [a0, a1] (and ηM ∈ [e0, e1] if given) in an inset axes."""
    if len(inset) not in (2, 4):
        raise ValueError("inset must be (alpha_lo, alpha_hi) or (alpha_lo, alpha_hi, eta_lo, eta_hi)")
    a0, a1 = float(inset[0]), float(inset[1])
    if not a0 < a1:
        raise ValueError(f"inset α-range must be increasing, got {a0} … {a1}")
    axin = ax.inset_axes(bounds_box)
    axin.set_gid("zoom-inset")
    _draw_branches(axin, levels, colors, "eta_M", mark_closed, linestyles)
    for a, lab in marks:
        if a0 <= a <= a1:
            axin.axvline(a, color="k", lw=0.7, ls="-" if lab.upper().startswith("CV") else ":", zorder=1)
    axin.set_xlim(a0, a1)
    if log:
        axin.set_yscale("log")
    y0, y1 = ax.get_ylim()
    e0, e1 = (float(inset[2]), float(inset[3])) if len(inset) == 4 else _ylim(levels, top, log, (a0, a1))
    axin.set_ylim(max(e0, y0), min(e1, y1))
    if level is not None:
        _draw_level(axin, level, bounds)
    axin.tick_params(labelsize=6)
    axin.xaxis.set_major_locator(MaxNLocator(4))
    axin.set_title(f"zoom: α ∈ [{_fmt_alpha(a0)}, {_fmt_alpha(a1)}]", fontsize=7, pad=2)
    # the resonance names inside the zoom, spread like the main ones
    inside = [(a, lab) for a, lab in marks if a0 <= a <= a1]
    texts = []
    for a, lab in inside:
        t = axin.text(0.5, 0.02, lab, transform=axin.transAxes, fontsize=6, ha="center", va="bottom",
                      bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8))
        t.set_gid("resonance-label")
        texts.append(t)
    if texts:
        axin.add_artist(_LabelSpreader(texts, [a for a, _ in inside], 0.02))
    ax.indicate_inset_zoom(axin, edgecolor="0.3", lw=0.8)
    return axin


def plot_instability_lines(lines, resonances=None, *, pcv=(), labels=None, ax=None, eta_M_max=None,
                           alpha_range=None, log=True, title=None, mark_closed=True, color_by="auto",
                           inset=None, inset_bounds=(0.53, 0.47, 0.44, 0.44), level=None, intervals=None,
                           legend="below", level_colors=None, linestyles=None):
    """Branches of the instability lines in the α–ηM plane with CV/FCV (and PCV) vertical lines.

    Parameters
    ----------
    lines : InstabilityLines or a sequence of them (several damping levels on one figure)
    resonances : ResonanceTable or sequence of (α, kind), optional
        Drawn as vertical lines: CV solid, FCV dotted (Table 3); their names are spread above
        the axes so that close ones (Case 4: CV2, FCV, CV3 within 0.02) do not overlap.
    pcv : sequence of numbers
        Pseudocritical velocities, dashed vertical lines.
    labels : sequence of str, optional
        Legend entries per damping level (default: the damping values).
    eta_M_max, alpha_range : optional
        Axis limits (default: the window of the first level).
    log : bool
        Logarithmic ηM axis (the paper's low-damping figures use it).
    mark_closed : bool
        Closed branches drawn thicker, with a marker at their lowest ηM.
    color_by : "auto", "branch" or "level"
        "auto": one colour per branch for a single level; for several levels one hue family per
        level, one shade per branch.
    inset : (α_lo, α_hi) or (α_lo, α_hi, ηM_lo, ηM_hi), optional
        Zoom into this region in an inset axes (placed at ``inset_bounds``, axes fractions
        x, y, width, height), with the zoomed region outlined on the main axes.
    level : number, optional
        A mass ratio ηM drawn as a dashed horizontal line; ``intervals`` (an
        :class:`UnstableIntervals` result or (α_lo, α_hi) pairs) are shaded and drawn thick on
        it, narrow ones marked with ▼, and listed in the legend.
    legend : "below", "inside" or False
        Where the legend goes ("below": under the axes, where it covers no curve).
    level_colors : sequence of colours, optional
        One colour per level of ``lines``: every branch of a level in it (overrides
        ``color_by``), e.g. to compare contacts or parameter sets on one axes.
    linestyles : sequence of matplotlib line styles, optional
        One per level (default: solid), so that levels whose branches nearly coincide stay
        distinguishable; the legend shows each level's style.

    Returns
    -------
    matplotlib.figure.Figure
        The inset, if any, is in ``ax.child_axes`` (gid ``"zoom-inset"``).
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    fr = _LinesFrame.draw(lines, resonances, pcv, labels, ax, alpha_range, color_by, "eta_M", mark_closed,
                          level_colors=level_colors, linestyles=linestyles)
    ax, levels = fr.ax, fr.levels
    top = float(eta_M_max) if eta_M_max is not None else float(levels[0].eta_M_max)
    if log:
        ax.set_yscale("log")
    ax.set_ylim(*_ylim(levels, top, log))
    bounds = _interval_bounds(intervals.intervals if hasattr(intervals, "intervals") else intervals)
    if level is None and hasattr(intervals, "eta_M"):
        level = intervals.eta_M
    if level is not None:
        level = float(level)
        _draw_level(ax, level, bounds)
        fr.handles.append(Line2D([], [], color="k", ls="--", lw=0.9))
        fr.texts.append(_interval_words(level, bounds))
        if bounds:
            fr.handles.append(Patch(color=_INTERVAL_COLOR, alpha=0.35))
            fr.texts.append("unstable α-interval (▼ marks one too narrow to see)")
    _label_lines(ax, fr.marks, fr.lo, fr.hi)
    if inset is not None:
        _add_inset(ax, levels, fr.colors, inset, fr.marks, log, top, level, bounds, mark_closed, inset_bounds,
                   linestyles)
    ax.set_ylabel("mass ratio ηM" + (" (log scale)" if log else ""))
    fr.finish(legend, "lower left", title)
    return fr.fig


@dataclass
class _LinesFrame:
    """What both line plots share: the axes with the branches drawn, their legend entries, the
    vertical resonance lines and the α-window."""

    fig: object
    ax: object
    levels: list
    colors: list
    handles: list
    texts: list
    marks: list
    lo: float
    hi: float

    @classmethod
    def draw(cls, lines, resonances, pcv, labels, ax, alpha_range, color_by, ordinate, mark_closed,
             level_colors=None, linestyles=None):
        """New axes (or ``ax``) with every branch of ``lines`` against α (``ordinate``: ``"eta_M"``
        or ``"q"``), the resonance lines, and the α-window set (``level_colors``, ``linestyles``:
        one per level, see :func:`plot_instability_lines`)."""
        import matplotlib.pyplot as plt

        levels = _levels(lines)
        if ax is None:
            fig, ax = plt.subplots(figsize=(7.5, 5.6), layout="constrained")
        else:
            fig = ax.figure
        colors = _branch_colors(levels, color_by, level_colors)
        handles, texts = _draw_branches(ax, levels, colors, ordinate, mark_closed, linestyles)
        if labels is not None and len(levels) > 1:
            texts[:len(levels)] = [f"{labels[i]}: {_count_words(len(L.branches), L.n_closed)}"
                                   for i, L in enumerate(levels)]
        marks = _vertical_lines(ax, resonances, pcv)
        lo, hi = alpha_range if alpha_range is not None else (float(levels[0].alpha_range[0]),
                                                              float(levels[0].alpha_range[1]))
        ax.set_xlim(float(lo), float(hi))
        return cls(fig, ax, levels, colors, handles, texts, marks, float(lo), float(hi))

    def finish(self, legend, inside_loc: str, title) -> None:
        """The α label, the legend ("below" the axes, "inside" at ``inside_loc``, or False) and
        the title."""
        self.ax.set_xlabel("velocity ratio α")
        if legend == "below":
            self.ax.legend(self.handles, self.texts, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13),
                           ncol=2 if len(self.texts) > 8 else 1, frameon=False)
        elif legend == "inside":
            self.ax.legend(self.handles, self.texts, fontsize=7, loc=inside_loc)
        elif legend:
            raise ValueError(f"legend must be 'below', 'inside' or False, not {legend!r}")
        if title:
            self.ax.set_title(title, pad=30, fontsize=9)


def plot_qm(lines, resonances=None, *, pcv=(), labels=None, ax=None, alpha_range=None, log=True,
            title=None, color_by="auto", legend="below"):
    """Real-valued mass-induced frequencies q_M on the instability lines against α (Fig. 8).

    Same arguments as :func:`plot_instability_lines`; the ordinate is the real q of each branch
    point (where a root of π − 2ηM q² K crosses the real axis).  Colours match those of
    :func:`plot_instability_lines` for the same ``lines``.
    """
    fr = _LinesFrame.draw(lines, resonances, pcv, labels, ax, alpha_range, color_by, "q", True)
    if log:
        fr.ax.set_yscale("log")
    _label_lines(fr.ax, fr.marks, fr.lo, fr.hi)
    fr.ax.set_ylabel("real mass-induced frequency q_M" + (" (log scale)" if log else ""))
    fr.finish(legend, "best", title)
    return fr.fig

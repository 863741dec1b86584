"""Dispersion diagram of the long finite beam (Sec. 3.4) with the moving-force resonances (Sec. 3.3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from trackstab_exact import api as ts

__all__ = ["plot_dispersion"]

_BRANCH_COLORS = ("tab:blue", "tab:green", "tab:purple")


@dataclass(frozen=True)
class MarkerStyle:
    """How a resonance of one kind is marked: colour, marker and its face colour."""

    color: str
    marker: str
    mfc: str

    def plot(self, ax, x, y, ms=6, **kw):
        """One marker at (x, y)."""
        return ax.plot([x], [y], ls="none", ms=ms, marker=self.marker, color=self.color, mfc=self.mfc, **kw)


#: CV filled circles, FCV open squares
KIND_STYLE = {"CV": MarkerStyle("tab:red", "o", "tab:red"), "FCV": MarkerStyle("tab:orange", "s", "white")}


def plot_dispersion(params: ts.TrackParams, table: ts.ResonanceTable | None = None, *, p_max=None,
                    n: int = 1200, log: bool | None = None, fig=None, title: str | None = None, scaling=None):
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
    scaling : PhysicalScaling, optional
        The scales of :meth:`~trackstab_exact.params.TrackParams.from_physical`: the opposite axes
        then give the wavenumber pχ in rad/m (top), the frequency ϖχv_ref/2π in Hz (left panel,
        right) and the speed α v_ref in km/h (right panel, right).

    Returns
    -------
    matplotlib.figure.Figure
        Left: ϖ_1, ϖ_2, ϖ_3 against p, each CV (filled circle) and FCV (open square) at its
        tangency point with the line ϖ = α p through the origin.  Right: α_k(p) with the
        stationary points marked (minima CV, maxima FCV) and labelled as in Table 3.
    """
    import matplotlib.pyplot as plt

    if table is None:
        table = ts.critical_velocities(params, digits=15)
    ps_res = [float(r.p) for r in table]
    al_res = [float(r.alpha) for r in table]
    if p_max is None:
        p_max = max(2.0, 1.6 * max(ps_res, default=1.0))
    if log is None:
        log = bool(al_res) and max(al_res) > 4 * min(al_res)
    p = np.geomspace(p_max / 200, p_max, n) if log else np.linspace(p_max / n, p_max, n)
    w = ts.dispersion_branches(params, p)
    a = ts.alpha_branches(params, p)
    if fig is None:
        fig = plt.figure(figsize=(11, 4.4), layout="constrained")
    ax1, ax2 = fig.subplots(1, 2)
    for k in range(3):
        ax1.plot(p, w[:, k], color=_BRANCH_COLORS[k], lw=1.6, label=f"ϖ$_{k + 1}$(p)")
        ax2.plot(p, a[:, k], color=_BRANCH_COLORS[k], lw=1.6, label=f"α$_{k + 1}$(p) = ϖ$_{k + 1}$/p")
    _mark_resonances(ax1, ax2, table, p[0], p_max)
    w_top = 1.35 * max([al * pp for al, pp in zip(al_res, ps_res)] + [float(np.nanmax(w[:, 1]))])
    _dress_frequency_axes(ax1, p[0], p_max, log, max(float(np.nanmin(w[:, 0])), 1e-3 * w_top) / 1.5, w_top)
    _dress_alpha_axes(ax2, p[0], p_max, log, al_res)
    _zoom_closest_pair(ax2, params, table, al_res, ps_res, log)
    if scaling is not None:
        _physical_axes(ax1, ax2, scaling)
    fig.suptitle(title if title is not None else f"Dispersion diagram, {params}", fontsize=9)
    return fig


def _scaled_axis(ax, which: str, factor: float, label: str) -> None:
    """A secondary axis ``which`` ("top" or "right") showing the axis's value times ``factor``."""
    functions = (lambda x: x * factor, lambda x: x / factor)
    if which == "top":
        ax.secondary_xaxis("top", functions=functions).set_xlabel(label)
    else:
        ax.secondary_yaxis("right", functions=functions).set_ylabel(label)


def _physical_axes(ax1, ax2, scaling) -> None:
    """The physical scales of the dispersion diagram on the opposite axes (see plot_dispersion)."""
    units = scaling.unit_conversions()
    per_m = float(1 / units["length"][0].factor)           # p → pχ [rad/m]
    hz = float(units["frequency"][0].factor)              # ϖ → Hz
    kmh = float(units["speed"][1].factor)                 # α → km/h
    for ax in (ax1, ax2):
        _scaled_axis(ax, "top", per_m, "wavenumber pχ [rad/m]")
    _scaled_axis(ax1, "right", hz, "f [Hz]")
    _scaled_axis(ax2, "right", kmh, "v [km/h]")


def _mark_resonances(ax1, ax2, table, p_lo: float, p_max: float) -> None:
    """Each resonance: its tangent line ϖ = α p and tangency point (left), its stationary point of
    α_k(p), labelled as in Table 3 (right); one legend entry per kind."""
    seen = set()
    for i, r in enumerate(table):
        al, pp = float(r.alpha), float(r.p)
        st = KIND_STYLE[r.kind]
        lab = r.kind if r.kind not in seen else None
        seen.add(r.kind)
        ax1.plot([p_lo, p_max], [al * p_lo, al * p_max], color=st.color, lw=0.8, ls="--", alpha=0.8)
        st.plot(ax1, pp, al * pp, label=lab)
        st.plot(ax2, pp, al, label=lab)
        ax2.annotate(f"{r.label} {al:.3f}", (pp, al), textcoords="offset points",
                     xytext=(6, 5 if i % 2 == 0 else -11), fontsize=8, color=st.color)


def _dress_frequency_axes(ax, p_lo, p_max, log, w_lo_log, w_top) -> None:
    """Scales, limits, labels and legend of panel (a), ϖ against p."""
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(p_lo, p_max)
        ax.set_ylim(w_lo_log, w_top)
    else:
        ax.set_xlim(0, p_max)
        ax.set_ylim(0, w_top)
    ax.set_xlabel("wavenumber p")
    ax.set_ylabel("natural frequency ϖ")
    ax.set_title("(a) dispersion branches, tangent lines ϖ = α p")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)


def _dress_alpha_axes(ax, p_lo, p_max, log, al_res) -> None:
    """Scales, limits, labels and legend of panel (b), α_k(p)."""
    if log:
        ax.set_yscale("log")
    ax.set_xlim(0 if not log else p_lo, p_max)
    ax.set_ylim(0 if not log else min(al_res) / 3, 1.6 * max(al_res, default=1.0))
    if log:
        ax.set_xscale("log")
    ax.set_xlabel("wavenumber p")
    ax.set_ylabel("velocity ratio α")
    ax.set_title("(b) α$_k$(p): minima CV, maxima FCV")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)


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
    az = ts.alpha_branches(params, pz)
    for k in range(3):
        ins.plot(pz, az[:, k], color=_BRANCH_COLORS[k], lw=1.2)
    for idx in (i, j):
        KIND_STYLE[table[idx].kind].plot(ins, ps_res[idx], al_res[idx], ms=5)
    ins.set_xlim(pc - dp, pc + dp)
    ins.set_ylim(ac - da, ac + da)
    ins.tick_params(labelsize=6)
    ins.set_title(f"zoom: {table[i].label} / {table[j].label}", fontsize=7)
    ins.grid(alpha=0.3)

"""Instability lines of the moving mass with a contact spring: Case 3 of Table 3 at damping
ηp = ηb = ηf = 0.01, α ∈ [0.3, 1], ηM ≤ 10⁴, for the rigid contact and κc = 94.25049 and 10.

The traced set Im K = 0 does not depend on the contact; a point of it carries the level
1/ηM(κc) = 1/ηM(rigid) + q²/κc (:mod:`~trackstab_exact.instability.contact`), so every line is
lowered, most where ηM q² is large.  Top: the three sets of lines overlaid (one colour and line
style per contact) with the CV/FCV/PCV of Table 3; bottom: how much each spring lowers the
lines, 1 − ηM(κc)/ηM(rigid) = ηM(κc) q²/κc, along its branches (a value above 1 would be a
branch with K < 0, which only a spring brings into the window).

Writes ``contact_lines.png/.pdf`` and every branch sample as ``contact_lines.csv``.
``fast``: slices every 0.01 instead of 0.005.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from trackstab_exact import api as ts
from trackstab_exact.figures.output import save_figure
from trackstab_exact import plotting
from trackstab_exact.results import TableMixin

__all__ = ["ContactLines", "KAPPA_C", "contact_lines", "draw", "PROVIDES", "DESCRIPTIONS", "make"]

#: the contacts of the figure: rigid, then the springs (exact κc)
KAPPA_C = (None, Fraction("94.25049"), Fraction(10))
CASE, DAMPING, WINDOW, TOP = "case3", "0.01", ("0.3", "1"), 1e4
#: the zoom of the top panel (α_lo, α_hi, ηM_lo, ηM_hi): the bottom of the dip near CV2, where the
#: lowering of the lines is visible
INSET = ("0.436", "0.452", "805", "1000")

#: colour and line style of each contact, in the order of :data:`KAPPA_C`
STYLES = (("black", "-"), ("tab:blue", "--"), ("tab:red", ":"))


def _kappa_text(k) -> str:
    return "rigid contact" if k is None else f"κc = {float(k):.10g}"


@dataclass(frozen=True)
class ContactLines(TableMixin):
    """The instability lines of one track for several contacts.

    Attributes
    ----------
    case : str
        The preset name.
    damping : str
        ηp = ηb = ηf.
    window : (str, str)
        The α-window.
    top : float
        The ηM top of the window.
    kappa_c : tuple
        The contacts (None: rigid; else κc as a Fraction), in drawing order.
    lines : tuple of InstabilityLines
        One per contact (each has ``.kappa_c``).
    slice_step : str
    fast : bool
    """

    case: str
    damping: str
    window: tuple
    top: float
    kappa_c: tuple
    lines: tuple
    slice_step: str = "0.005"
    fast: bool = False

    table_title = "Instability lines by contact"

    @property
    def params(self) -> ts.TrackParams:
        return self.lines[0].params

    def lowering(self, index: int):
        """Per branch of contact ``index``: (α, ηM(κc) q²/κc) — the relative lowering
        1 − ηM(κc)/ηM(rigid) of the line at each sample (zeros for the rigid contact)."""
        k = self.kappa_c[index]
        out = []
        for b in self.lines[index].branches:
            r = np.zeros(len(b.alpha)) if k is None else np.asarray(b.eta_M) * np.asarray(b.q) ** 2 / float(k)
            out.append((np.asarray(b.alpha), r))
        return out

    def table_rows(self):
        rows = []
        for i, (k, L) in enumerate(zip(self.kappa_c, self.lines)):
            for j, b in enumerate(L.branches):
                low = self.lowering(i)[j][1]
                rows.append({"contact": _kappa_text(k), "branch": j + 1, "ends": " → ".join(b.ends),
                             "alpha_min": round(b.alpha_min, 6), "alpha_max": round(b.alpha_max, 6),
                             "lowest eta_M": float(np.min(b.eta_M)), "closed": bool(b.closed),
                             "largest lowering": float(np.max(low)) if len(low) else 0.0,
                             "unresolved (contact)": len(L.unresolved)})
            if not L.branches:
                rows.append({"contact": _kappa_text(k), "branch": "none", "unresolved (contact)": len(L.unresolved)})
        return rows


def contact_lines(fast: bool = False, *, case=CASE, damping=DAMPING, window=WINDOW, top=TOP, kappa_c=KAPPA_C,
                  executor=None, use_cache: bool = True) -> ContactLines:
    """The instability lines of ``case`` at ``damping`` in ``window`` × (0, ``top``] for every
    contact of ``kappa_c`` (cached; the slice scans are shared, so each spring costs little
    after the first contact).

    Returns
    -------
    ContactLines
    """
    P = ts.TrackParams.preset(case).with_damping(damping)
    step = "0.01" if fast else "0.005"
    ks = tuple(None if k is None else Fraction(k) for k in kappa_c)
    lines = tuple(ts.cached_call(ts.instability_lines, P, window, top, slice_step=step, kappa_c=k,
                                 executor=executor, progress=False, use_cache=use_cache) for k in ks)
    return ContactLines(case, str(damping), tuple(window), float(top), ks, lines, step, bool(fast))


def draw(result: ContactLines, resonances=None, inset=INSET) -> Figure:
    """The figure of ``result``: the lines of every contact overlaid (top, with a zoom ``inset``
    (α_lo, α_hi, ηM_lo, ηM_hi) or None) and the relative lowering ηM(κc) q²/κc along each
    spring's branches (bottom, log scale).

    ``resonances``: the CV/FCV drawn as vertical lines (default: the undamped case's).
    """
    from trackstab_exact.figures.fig_13_19 import PCV

    P = result.params
    if resonances is None:
        resonances = ts.critical_velocities(P.undamped_copy(), digits=15)
    fig = Figure(figsize=(9.0, 9.6), layout="constrained")
    ax, bx = fig.subplots(2, 1, height_ratios=(2.2, 1), sharex=True)
    colours = [STYLES[i % len(STYLES)][0] for i in range(len(result.lines))]
    styles = [STYLES[i % len(STYLES)][1] for i in range(len(result.lines))]
    labels = [_kappa_text(k) for k in result.kappa_c]
    plotting.plot_instability_lines(list(result.lines), resonances, pcv=PCV.get(result.case, []), labels=labels,
                                    ax=ax, eta_M_max=result.top, alpha_range=tuple(map(float, result.window)),
                                    level_colors=colours, linestyles=styles, legend="inside", inset=inset,
                                    title="instability lines, one colour and line style per contact")
    ax.set_xlabel("")
    for axin in (a for a in ax.child_axes if a.get_gid() == "zoom-inset"):
        # a zoom of less than a decade reads better on a linear ηM axis
        y0, y1 = axin.get_ylim()
        axin.set_yscale("linear")
        axin.set_ylim(y0, y1)
        axin.tick_params(which="both", labelsize=6.5)
        axin.set_ylabel("ηM", fontsize=7)
        axin.grid(True, lw=0.3, alpha=0.5)
    handles = []
    for i, k in enumerate(result.kappa_c):
        if k is None:
            continue
        for a, r in result.lowering(i):
            bx.plot(a, r, color=colours[i], ls=styles[i], lw=1.4)
        handles.append((Line2D([], [], color=colours[i], ls=styles[i], lw=1.4), labels[i]))
    bx.set_yscale("log")
    bx.set_xlabel("velocity ratio α")
    bx.set_ylabel("1 − ηM(κc)/ηM(rigid) = ηM q²/κc\n(log scale)", fontsize=8.5)
    bx.set_title("how much the spring lowers the lines at each point of Im K = 0", fontsize=9)
    bx.grid(True, which="major", lw=0.4, alpha=0.5)
    for r in resonances:
        bx.axvline(float(r.alpha), color="k", lw=0.8, ls="-" if str(r.kind).upper().startswith("CV") else ":",
                   zorder=1)
    for a in PCV.get(result.case, []):
        bx.axvline(float(a), color="0.4", lw=0.8, ls="--", zorder=1)
    if len(result.lines) > 1 and len(result.lines[-1].branches) > 1:
        b2 = result.lines[-1].branches[1]
        bx.annotate("branch 2: the dip near CV2", xy=(float(np.median(b2.alpha)), float(np.max(result.lowering(
                        len(result.lines) - 1)[1][1]))), xytext=(12, 4), textcoords="offset points", fontsize=7,
                    color="0.3")
    if handles:
        bx.legend(*zip(*handles), fontsize=8, loc="best")
    lo, hi = result.window
    mode = f"; fast: slices every {result.slice_step}" if result.fast else ""
    unresolved = sum(len(L.unresolved) for L in result.lines)
    flag = f"; {unresolved} unresolved piece(s) of the lines (see the table)" if unresolved else ""
    fig.suptitle(f"Instability lines with a contact spring: Case {result.case.removeprefix('case')}, "
                 f"{plotting.damping_label(P)}, α ∈ [{lo}, {hi}], ηM ≤ {result.top:g}{mode}{flag}\n"
                 "the same set Im K = 0 at every κc; its level moves: 1/ηM(κc) = 1/ηM(rigid) + q²/κc",
                 fontsize=10)
    return fig


def _write_csv(path: Path, result: ContactLines) -> Path:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["kappa_c", "branch", "alpha", "q", "eta_M", "sign_dImK_dq", "closed", "start", "end"])
        for k, L in zip(result.kappa_c, result.lines):
            kc = "rigid" if k is None else f"{float(k):.10g}"
            for i, b in enumerate(L.branches):
                for a, q, e, s in zip(b.alpha, b.q, b.eta_M, b.sign):
                    w.writerow([kc, i, f"{a:.15g}", f"{q:.15g}", f"{e:.15g}", int(s), b.closed, b.ends[0], b.ends[1]])
    return path


PROVIDES = ("contact_lines",)

DESCRIPTIONS = {"contact_lines": "Instability lines of Case 3 at damping 0.01 (α ∈ [0.3, 1], ηM ≤ 1e4) for the "
                                 "rigid contact and contact springs κc = 94.25049 and 10"}


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    result = contact_lines(fast)
    out = save_figure(draw(result), outdir, "contact_lines")
    out.append(_write_csv(outdir / "contact_lines.csv", result))
    return out


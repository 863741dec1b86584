"""Instability lines of a moving mass: Figs. 6, 7 (track, κp = 0.8 and 8), 8 (real q_M against α,
κp = 8), 13–16 (Cases 1–4 at several damping levels), 17 (Case 1, 1e-4 and 1e-10: the sudden jump
of the critical velocity), 18–19 (Cases 3 and 4 at low damping, one panel per level).

Each figure: PNG + PDF, and a CSV of every branch sample (figure, damping, branch, α, q, ηM,
sign).  The lines are cached (trackstab_exact.cache) — delete ``.trackstab_cache`` to recompute.
The α- and ηM-windows are ours (the paper does not state them); see the report for the branch
counts next to the paper's.  ``fast``: Fig. 19 (1e-4, 1e-6) in α ∈ [0.43, 0.48] and Fig. 8 in a
narrow window only.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

import trackstab_exact as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402
from trackstab_exact.cache import cached_call  # noqa: E402

from trackstab_exact.paper_values import TABLE3_PCV  # noqa: E402

TRACK = ts.TrackParams.preset("track")
TRACK_DAMPINGS = [None, "1e-4", "1e-5", "1e-6"]  # None: the track's own damping

#: name: (params, damping levels, α-window, ηM top, slice step, log axis, one panel per level, q_M plot)
FIGURES = {
    "fig_06": (TRACK, TRACK_DAMPINGS, ("0.3", "2.0"), 1e3, "0.01", False, False, False),
    "fig_07": (TRACK.with_(kappa_p=8), TRACK_DAMPINGS, ("0.3", "2.5"), 1e3, "0.01", True, False, False),
    "fig_08": (TRACK.with_(kappa_p=8), TRACK_DAMPINGS, ("0.3", "2.5"), 1e3, "0.01", True, False, True),
    "fig_13": (ts.TrackParams.preset("case1"), ["0.1", "0.05", "1e-4", "1e-10"], ("0.1", "5.0"), 1e3, "0.01",
               True, False, True),
    "fig_14": (ts.TrackParams.preset("case2"), ["0.1", "0.05", "1e-4", "1e-10"], ("0.1", "3.0"), 1e3, "0.01",
               True, False, True),
    "fig_15": (ts.TrackParams.preset("case3"), ["0.1", "0.05", "0.01", "1e-4", "1e-10"], ("0.3", "0.74"), 1e3,
               "0.005", True, False, False),
    "fig_16": (ts.TrackParams.preset("case4"), ["0.1", "0.05", "0.01", "1e-4", "1e-10"], ("0.25", "0.6"), 1e3,
               "0.005", True, False, False),
    "fig_17": (ts.TrackParams.preset("case1"), ["1e-4", "1e-10"], ("0.14", "0.63"), 1e5, "0.005", True, False,
               False),
    "fig_18": (ts.TrackParams.preset("case3"), ["1e-4", "1e-5", "1e-10"], ("0.25", "0.8"), 1e4, "0.005", True,
               True, False),
    "fig_19": (ts.TrackParams.preset("case4"), ["1e-4", "1e-6", "1e-10"], ("0.25", "0.8"), 1e4, "0.005", True,
               True, False),
}
FAST = {
    "fig_19": (ts.TrackParams.preset("case4"), ["1e-4", "1e-6"], ("0.43", "0.48"), 1e4, "0.005", True, True, False),
    "fig_08": (TRACK.with_(kappa_p=8), [None, "1e-4"], ("0.9", "1.6"), 1e3, "0.02", True, False, True),
}
PCV = {"case2": [TABLE3_PCV["case2"]["PCV1"], TABLE3_PCV["case2"]["PCV2"]],
       "case3": [TABLE3_PCV["case3"]["PCV1"]], "case4": []}


def _lines(P, window, top, step):
    return cached_call(ts.instability_lines, P, window, top, slice_step=step, progress=False)


def _case_name(P):
    for name in ("case1", "case2", "case3", "case4"):
        base = ts.TrackParams.preset(name)
        if P.undamped_copy() == base:
            return name
    return "track"


PROVIDES = (6, 7, 8, 13, 14, 15, 16, 17, 18, 19)


def make(outdir: Path, fast: bool, only=None) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    out = []
    todo = dict(FAST if fast else FIGURES)
    if only:
        todo = {n: (FAST.get(n, FIGURES[n]) if fast else FIGURES[n]) for n in FIGURES if n in only}
    for name, (P0, levels, window, top, step, log, panels, qm) in todo.items():
        res = ts.critical_velocities(P0.undamped_copy(), digits=15)
        pcv = PCV.get(_case_name(P0), [])
        lines = []
        for eta in levels:
            P = P0 if eta is None else P0.with_damping(eta)
            lines.append(_lines(P, window, top, step))
        if panels:
            fig, axs = plt.subplots(1, len(lines), figsize=(5.5 * len(lines), 4.6), layout="constrained",
                                    squeeze=False)
            for ax, L in zip(axs[0], lines):
                plotting.plot_instability_lines(L, res, pcv=pcv, ax=ax, log=log)
                ax.set_title(f"{name}: {L.n_branches} branches, {L.n_closed} closed", fontsize=9, pad=24)
        elif qm:
            fig, axs = plt.subplots(1, 2, figsize=(12, 4.8), layout="constrained")
            plotting.plot_instability_lines(lines, res, pcv=pcv, ax=axs[0], log=log)
            plotting.plot_qm(lines, res, pcv=pcv, ax=axs[1])
        else:
            fig, ax = plt.subplots(figsize=(7.5, 5), layout="constrained")
            plotting.plot_instability_lines(lines, res, pcv=pcv, ax=ax, log=log)
        for ext in ("png", "pdf"):
            p = outdir / f"{name}.{ext}"
            fig.savefig(p, dpi=130)
            out.append(p)
        plt.close(fig)
        p = outdir / f"{name}.csv"
        with p.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["figure", "damping", "branch", "alpha", "q", "eta_M", "sign_dImK_dq", "closed",
                        "start", "end"])
            for L in lines:
                d = "/".join(f"{float(x):g}" for x in L.params.damping)
                for i, b in enumerate(L.branches):
                    for a, q, e, s in zip(b.alpha, b.q, b.eta_M, b.sign):
                        w.writerow([name, d, i, f"{a:.15g}", f"{q:.15g}", f"{e:.15g}", int(s), b.closed,
                                    b.ends[0], b.ends[1]])
        out.append(p)
    return out


if __name__ == "__main__":  # pragma: no cover
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("outdir", nargs="?", default="figures")
    ap.add_argument("--fast", action="store_true")
    a = ap.parse_args()
    for p in make(Path(a.outdir), a.fast):
        print(p)

"""Fig. 5: parametric analysis of the track (Sec. 5.2) with κp = 0.8 j, j = 1..10, undamped.

μs = 3.8, μb = 16, κb = 1.8, ηs = 0.7, ηp = ηb = ηf = 0 (radiation limit).  Panels: max and
min of w̃ over the whole beam and w̃ at the active point against α, one curve per j, with the
exact CV (circle) and the pseudocritical velocities PCV1, PCV2 (triangles; located by the
sweep, or in fast mode at the real part of the exact candidates).  Writes
``fig_05.png/.pdf``, ``fig_05_sweeps.csv`` (all curves) and ``fig_05_pcv.csv`` (CV, PCV1,
PCV2 per j with the exact candidates).
"""

from __future__ import annotations

import csv
from fractions import Fraction
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trackstab_exact import api as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402


PROVIDES = (5,)


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    js = range(1, 11)
    sweeps, labels, markers, rows = [], [], [], []
    step = 0.005 if fast else 0.001
    for j in js:
        P = ts.TrackParams.preset("track").with_(kappa_p=Fraction(4, 5) * j).undamped_copy()
        res = ts.critical_velocities(P, digits=15)
        cv = float(res[-1].alpha)
        grid = np.arange(0.02, 2.0, step)
        grid = grid[np.abs(grid - cv) > 1e-7]
        sweeps.append(ts.parametric_sweep(P, grid, progress=False))
        labels.append(f"κp = {0.8 * j:.1f}")
        cands = ts.pseudocritical_candidates(P)
        mk = [(cv, "CV")]
        if fast:
            pcv = [(c.alpha_re, c.alpha_re, None, None) for c in cands]
        else:
            A = ts.pseudocritical_velocities(P, alpha_range=(0.15, 0.9), step=2e-3)
            pcv = [(it.alpha, it.alpha_max, it.alpha_min, it.alpha_active) for it in A if it.kind == "PCV"]
        for a, *_ in pcv:
            mk.append((a, "PCV"))
        markers.append(mk)
        for k, (c, p) in enumerate(zip(cands, pcv), 1):
            rows.append({"j": j, "kappa_p": 0.8 * j, "CV": cv, "label": f"PCV{k}", "PCV": p[0],
                         "alpha_max": p[1], "alpha_min": p[2], "alpha_active": p[3],
                         "candidate_re": c.alpha_re, "candidate_im": c.alpha_im})
    fig = plotting.plot_parametric_family(
        sweeps, labels, markers=markers,
        title="Fig. 5: μs = 3.8, μb = 16, κp = 0.8 j, κb = 1.8, ηs = 0.7, ηp = ηb = ηf = 0")
    stem = outdir / "fig_05"
    written = []
    for ext in (".png", ".pdf"):
        fig.savefig(stem.with_suffix(ext), dpi=150)
        written.append(stem.with_suffix(ext))
    plt.close(fig)
    path = outdir / "fig_05_sweeps.csv"
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["j", "alpha", "w_max", "w_min", "w_active"])
        for j, S in zip(js, sweeps):
            for r in S.table_rows():
                w.writerow([j, f"{r['alpha']:.6g}", f"{r['w_max']:.10g}", f"{r['w_min']:.10g}",
                            f"{r['w_active']:.10g}"])
    written.append(path)
    path = outdir / "fig_05_pcv.csv"
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    written.append(path)
    return written

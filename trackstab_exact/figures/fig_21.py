"""Fig. 21: time series of the beam at the moving point, Case 3 (η = 0.01, ηM = 60,
α = 0.46369) — Sec. 5.5.

(a) Green's-function method with κc = 94.25049 (unstable: the oscillation grows);
(b) Green's-function method with κc = 9425.049 on top of the semi-analytical series (SAM,
    a = 1e-4, q_r step 5e-5, q_r ≤ 2.5: 50,000 values).  Green's Δτ = 0.0258, comparison on
    τ = 0, 5, …, 5000 (1001 values) with the RMS difference relative to the RMS of SAM (the
    paper: 0.44 %).
Writes ``fig_21.png/.pdf`` and ``fig_21.csv`` (τ, SAM, GFM soft, GFM stiff on the 1001-point
grid), ``fig_21_growth.csv`` (critical root vs κc).  ``fast``: τ ≤ 1000.
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trackstab_exact import api as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402

from trackstab_exact.paper_values import CASE3_STABILITY, FIG21  # noqa: E402


PROVIDES = (21,)


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    P = ts.TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])
    eM, a = CASE3_STABILITY["eta_M"], FIG21["alpha"]
    T = 1000.0 if fast else 5000.0
    taus = np.arange(0.0, T + 1e-9, 5.0)
    dt = float(FIG21["dtau_green"])
    sam = ts.sam_time_series(P, a, eM, taus, FIG21["a"], FIG21["q_max"], FIG21["dq"])
    n = int(np.ceil(T / dt - 1e-9))
    kernel = ts.green_kernel(P, a, dt, n, with_g=False)
    soft = ts.green_time_series(P, a, eM, FIG21["kappa_c_unstable"], T, dt, kernel=kernel)
    stiff = ts.green_time_series(P, a, eM, FIG21["kappa_c_stable"], T, dt, kernel=kernel)
    ws, wk = soft.at(taus), stiff.at(taus)
    rms = float(np.sqrt(np.mean((wk - sam) ** 2)) / np.sqrt(np.mean(sam ** 2)))
    growth = ts.contact_growth_rates(P, a, eM, [FIG21["kappa_c_unstable"], FIG21["kappa_c_stable"]])
    fig, axs = plt.subplots(2, 1, figsize=(9, 6.5), layout="constrained")
    plotting.plot_green_series(soft, axs[0], every=4, labels=[f"GFM κc = {FIG21['kappa_c_unstable']}"],
                               title=f"(a) κc = {FIG21['kappa_c_unstable']}: growth rate "
                                     f"{-growth.roots[1].imag:.3g} (root), {soft.growth_rate():.3g} (fit)")
    plotting.plot_green_series(stiff, axs[1], every=4, labels=[f"GFM κc = {FIG21['kappa_c_stable']}"],
                               sam=(taus, sam),
                               title=f"(b) κc = {FIG21['kappa_c_stable']} and SAM: RMS difference "
                                     f"{100 * rms:.3f} % (paper {FIG21['rms_percent']} %)")
    fig.suptitle(f"Fig. 21 — Case 3, η = 0.01, ηM = 60, α = {float(a)}", fontsize=10)
    written = []
    for ext in (".png", ".pdf"):
        path = outdir / f"fig_21{ext}"
        fig.savefig(path, dpi=150)
        written.append(path)
    plt.close(fig)
    path = outdir / "fig_21.csv"
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["tau", "w_SAM", "w_GFM_kc_94.25049", "w_GFM_kc_9425.049"])
        for row in zip(taus, sam, ws, wk):
            w.writerow([f"{x:.12g}" for x in row])
    written.append(path)
    path = outdir / "fig_21_growth.csv"
    growth.to_csv(path)
    written.append(path)
    return written

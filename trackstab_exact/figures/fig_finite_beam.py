"""Long finite beam (Sec. 3.4) against the infinite beam: steady state, CV and FCV resonance.

(a) Case 2, α = 0.3: deflection at the moving point of a simply supported beam (L̃ = 400, load
    started at x̃0 = 50) oscillates about the infinite-beam steady value w̃(0).
(b) The beam shape around the load at the time the load is at x̃ = 300 against the steady shape.
(c) Case 1: the largest |w̃| at the moving point over the traverse against α near CV2 and the
    FCV, for L̃ = 200 and 400: it grows with the beam length at both (the FCV also induces a
    resonance of the moving force), not in between.
Writes ``fig_finite_beam.png/.pdf`` and the data of each panel as CSV.
"""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from trackstab_exact import api as ts  # noqa: E402
from trackstab_exact import plotting  # noqa: E402


def _write(path, header, cols):
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for row in zip(*cols):
            w.writerow([f"{v:.10g}" for v in row])
    return path


PROVIDES = ("finite_beam",)


def make(outdir: Path, fast: bool) -> list[Path]:
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.0), layout="constrained")
    # (a) moving point vs steady state
    P2 = ts.TrackParams.preset("case2")
    L, a, x0 = 400.0, 0.3, 50.0
    m = ts.finite_beam_modes(P2, L, p_max=15 if fast else 25)
    r = ts.finite_beam_response(P2, a, modes=m, x0=x0, n_tau=400 if fast else 1500)
    ss = ts.steady_deflection(P2, a, 0.0)
    plotting.plot_finite_beam_response(r, ss, ax=axes[0], title=f"(a) case2, α = {a}: moving point")
    written.append(_write(outdir / "fig_finite_beam_a.csv", ["x_load", "w_finite", "w_infinite"],
                          [r.position, r.w, np.full(r.w.size, ss)]))
    # (b) shape around the load
    tau = (300 - x0) / a
    xi = np.linspace(-12, 12, 241 if fast else 961)
    f = ts.finite_beam_field(P2, a, tau, 300 + xi, modes=m, x0=x0)
    sh = ts.steady_deflection(P2, a, xi)
    ax = axes[1]
    ax.plot(xi, f[0], lw=1.0, label="finite beam (load at χx = 300)")
    ax.plot(xi, sh, "--", lw=1.0, color="tab:red", label="infinite beam, steady state")
    ax.set_xlabel("ξ = χ(x − vt)")
    ax.set_ylabel("w̃")
    ax.set_title("(b) beam shape around the load", fontsize=9)
    ax.legend(fontsize=7)
    written.append(_write(outdir / "fig_finite_beam_b.csv", ["xi", "w_finite", "w_infinite"], [xi, f[0], sh]))
    # (c) growth at CV2 and FCV (Case 1)
    P1 = ts.TrackParams.preset("case1")
    res = ts.critical_velocities(P1, digits=15)
    marks = [(float(x.alpha), x.label, x.kind) for x in res]
    cv2 = float(res[2].alpha)
    fcv = float(res[3].alpha)
    n_al = 9 if fast else 31
    alphas = np.unique(np.concatenate([np.linspace(0.55, 0.95, n_al), [cv2, fcv]]))
    peaks = {}
    for Lc in (200.0, 400.0):
        mc = ts.finite_beam_modes(P1, Lc, p_max=10)
        y = []
        for al in alphas:
            rc = ts.finite_beam_response(P1, al, modes=mc, x0=0.1 * Lc, n_tau=600 if fast else 1500)
            sel = (rc.position > 0.3 * Lc) & (rc.position < 0.9 * Lc)
            y.append(np.abs(rc.w[sel]).max())
        peaks[Lc] = np.array(y)
    plotting.plot_finite_beam_growth(alphas, peaks, marks, ax=axes[2],
                                     title="(c) case1: resonance at CV2 and at the FCV")
    written.append(_write(outdir / "fig_finite_beam_c.csv", ["alpha", "peak_L200", "peak_L400"],
                          [alphas, peaks[200.0], peaks[400.0]]))
    stem = outdir / "fig_finite_beam"
    for ext in (".png", ".pdf"):
        fig.savefig(stem.with_suffix(ext), dpi=150)
        written.append(stem.with_suffix(ext))
    plt.close(fig)
    return written

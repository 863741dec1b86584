"""Benchmark of the Green's-function method and the semi-analytical series (Sec. 5.5, Fig. 21).

* Fig. 21b semi-analytical series: 50,000 q_r values (a = 1e-4, dq = 5e-5, q_r ≤ 2.5), 1001 τ
  (τ = 0, 5, …, 5000) — K by residues (:mod:`trackstab_exact.equivalent_flexibility`, the SAM proper) and,
  for comparison, by the Green's route; against the paper's 947 s (MATLAB, laptop i5-8265U);
* Fig. 21 Green's-function series: τ ≤ 5000 at Δτ = 0.0258 (193,799 steps), κc = 9425.049 —
  the kernel g_w (paper: 6610 s) and the stepping with the contact law (paper: 1240 s), total
  against the paper's 7850 s; and the RMS difference to the SAM series (paper 0.44 %);
* the history sum: the relaxed FFT convolution against a direct O(N²) loop (measured at
  N = 20,000 and extrapolated as N²);
* D-decomposition verdicts of Fig. 20 (Case 3, α = 0.46369 / 0.46370).

Wall-clock and CPU (process) times are both reported with the load average: the machine is
shared, so wall times are pessimistic.  Run: ``.venv/bin/python bench/run.py green``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

import trackstab_exact as ts

from trackstab_exact.paper_values import CASE3_STABILITY, FIG21  # noqa: E402


def _timed(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


def _load() -> str:
    try:
        return "%.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        return "?"


def _row(what, wall, cpu, paper=None, note=""):
    r = {"task": what, "wall_s": f"{wall:.2f}", "cpu_s": f"{cpu:.2f}"}
    r["paper_s"] = "" if paper is None else str(paper)
    r["speedup_wall"] = "" if paper is None else f"{paper / wall:.0f}x"
    r["note"] = note
    r["load"] = _load()
    return r


def run():
    P = ts.TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])
    a, eM = FIG21["alpha"], CASE3_STABILITY["eta_M"]
    taus = np.arange(0.0, 5001, 5.0)
    dt = float(FIG21["dtau_green"])
    n = int(np.ceil(5000 / dt - 1e-9))
    rows = []
    # ---- semi-analytical series (Fig. 21b)
    ts.flexibility(P, float(a), np.linspace(0, 1, 64) - 1e-4j)   # warm-up (tables, imports)
    sam, w, c = _timed(lambda: ts.sam_time_series(P, a, eM, taus, FIG21["a"], FIG21["q_max"], FIG21["dq"]))
    rows.append(_row("SAM Fig. 21b: 50,000 q_r (K by residues), 1001 tau", w, c, FIG21["paper_seconds_sam"]))
    _, w2, c2 = _timed(lambda: ts.sam_time_series(P, a, eM, taus, FIG21["a"], FIG21["q_max"], FIG21["dq"],
                                                  method="green"))
    rows.append(_row("SAM Fig. 21b with K by the Green's route", w2, c2, FIG21["paper_seconds_sam"]))
    # ---- Green's-function series (Fig. 21b, kappa_c = 9425.049)
    kern, wk, ck = _timed(lambda: ts.green_kernel(P, a, dt, n, with_g=False))
    rows.append(_row(f"GFM kernel g_w (CQ-BDF2, N_fft = {kern.n_fft}, {kern.evaluations} Green's sums)",
                     wk, ck, 6610))
    ser, ws, cs = _timed(lambda: ts.green_time_series(P, a, eM, FIG21["kappa_c_stable"], 5000, dt, kernel=kern))
    rows.append(_row(f"GFM stepping: {n} steps, contact law, relaxed FFT history", ws, cs, 1240))
    rows.append(_row("GFM Fig. 21 series total (kernel + stepping)", wk + ws, ck + cs, FIG21["paper_seconds_green"]))
    rms = float(np.sqrt(np.mean((ser.at(taus) - sam) ** 2)) / np.sqrt(np.mean(sam ** 2)))
    rows.append({"task": "RMS(GFM - SAM)/RMS(SAM) on 1001 points", "wall_s": "", "cpu_s": "",
                 "paper_s": "", "speedup_wall": "", "note": f"{100 * rms:.4f} % (paper {FIG21['rms_percent']} %)",
                 "load": _load()})
    # ---- history sum: direct O(N²) loop at N = 20,000, extrapolated
    om = kern.omega
    N0 = 20_000
    Pc = np.random.default_rng(0).random(N0)

    def naive():
        acc = 0.0
        for k in range(1, N0):
            acc += float(np.dot(Pc[:k], om[k:0:-1]))
        return acc

    _, wn, cn = _timed(naive)
    rows.append(_row(f"direct O(N^2) history sum, N = {N0} (measured)", wn, cn))
    f = (n / N0) ** 2
    rows.append(_row(f"direct O(N^2) history sum, N = {n} (extrapolated x{f:.0f})", wn * f, cn * f))
    # ---- D-decomposition (Fig. 20)
    ddrows = []
    for key in ("stable", "unstable"):
        d, wd, cd = _timed(lambda: ts.d_decomposition(P, CASE3_STABILITY[key], eM))
        ddrows.append({"alpha": str(CASE3_STABILITY[key]), "verdict": "stable" if d.stable else "unstable",
                       "unstable_roots": d.unstable_roots, "samples": d.q.size,
                       "closest_distance": f"{d.closest_distance:.3g}", "wall_s": f"{wd:.2f}",
                       "cpu_s": f"{cd:.2f}", "load": _load()})
    return [("Fig. 21: semi-analytical and Green's-function series vs the paper (MATLAB, laptop)", rows),
            ("Fig. 20: D-decomposition verdicts (Case 3, eta = 0.01, eta_M = 60)", ddrows)]

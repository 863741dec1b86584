"""Benchmark of trackstab_exact.instability (issue 5).

1. ``mass_critical_velocity`` from scratch (whole α range 0.05–5, no hints) for Case 4,
   η = 1e-6, ηM = 60, to 15 digits (target < 5 s), serial and with a 2-process pool.
2. Instability lines of Case 4 at three damping levels (1e-4, 1e-6, 1e-10), α ∈ [0.25, 0.8],
   ηM ≤ 1e4 (target < 60 s for the three), with branch counts.
3. Scaling with the α-window (0.05, 0.1, 0.3 wide around the CVs; damping: see 2 and 4).
4. One slice scan (``instability_points``) per damping level.

Run alone with ``.venv/bin/python bench/run.py instability``.  Wall-clock numbers on whatever
else the machine is doing: the load average is printed with them.
"""

from __future__ import annotations

import os
import time

import mpmath

import trackstab_exact as ts

CASE4 = ts.TrackParams.preset("case4")


def _load():
    try:
        return "%.2f" % os.getloadavg()[0]
    except OSError:  # pragma: no cover
        return "?"


def _t(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def bench_critical():
    rows = []
    P = CASE4.with_damping("1e-6")
    for ex, label in (("serial", "serial"), (None, "process pool")):
        dt, r = _t(lambda: ts.mass_critical_velocity(P, 60, digits=15, executor=ex))
        rows.append({"case": "case4 η=1e-6 ηM=60", "executor": label, "alpha_cr": mpmath.nstr(r.alpha, 15),
                     "N_above": r.unstable_components, "seconds": f"{dt:.1f}", "load": _load()})
    return rows


def bench_lines():
    rows = []
    total = 0.0
    for eta in ("1e-4", "1e-6", "1e-10"):
        P = CASE4.with_damping(eta)
        dt, L = _t(lambda: ts.instability_lines(P, ("0.25", "0.8"), 1e4, progress=False))
        total += dt
        stalled = sum(1 for b in L for e in b.ends if e == "stalled")
        rows.append({"case": "case4", "damping": eta, "branches": L.n_branches, "closed": L.n_closed,
                     "slices": len(L.slices), "K evals (tracing)": L.n_evaluations,
                     "stalled ends": stalled, "seconds": f"{dt:.1f}", "load": _load()})
    rows.append({"case": "case4", "damping": "all three", "seconds": f"{total:.1f}"})
    return rows


def bench_scaling():
    rows = []
    for eta in ("1e-6",):
        P = CASE4.with_damping(eta)
        for lo, hi in (("0.43", "0.48"), ("0.40", "0.50"), ("0.30", "0.60")):
            dt, L = _t(lambda: ts.instability_lines(P, (lo, hi), 1e4, executor="serial", progress=False))
            rows.append({"damping": eta, "window": f"[{lo}, {hi}]", "branches": L.n_branches,
                         "slices": len(L.slices), "seconds (serial)": f"{dt:.1f}",
                         "s per 0.01 of α": f"{dt / ((float(hi) - float(lo)) / 0.01):.2f}"})
    return rows


def bench_slice():
    rows = []
    for eta in ("1e-2", "1e-4", "1e-6", "1e-10"):
        P = CASE4.with_damping(eta)
        ts.instability_points(P, "0.4517")
        dt, pts = _t(lambda: [ts.instability_points(P, f"0.4{k:03d}") for k in range(500, 520)])
        rows.append({"damping": eta, "slices": 20, "ms per slice": f"{1000 * dt / 20:.0f}",
                     "K samples per slice": pts[0].n_samples})
    return rows


def run():
    return [
        ("mass_critical_velocity, Case 4 η=1e-6 ηM=60, 15 digits, α ∈ [0.05, 5] from scratch (target < 5 s)",
         bench_critical()),
        ("instability lines, Case 4, α ∈ [0.25, 0.8], ηM ≤ 1e4, three damping levels (target < 60 s)",
         bench_lines()),
        ("scaling with the α-window (serial)", bench_scaling()),
        ("one complete slice scan (instability_points) by damping", bench_slice()),
    ]


if __name__ == "__main__":  # pragma: no cover
    import sys

    sys.path.insert(0, os.path.dirname(__file__))
    from run import print_table

    for title, rows in run():
        print_table(title, rows)

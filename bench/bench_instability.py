"""Benchmark of the instability analysis at low damping.

1. ``mass_critical_velocity`` from scratch (α ∈ [0.05, 5], no hints, 15 digits): Case 4 at
   damping 1e-6, ηM = 60 (target < 1.5 s), and every Table 3 case at damping 1e-10 (target
   < 15 s each), with the certified error bound and whether the search is complete; the Case 4
   1e-6 run also in fresh processes (default executor: the pool, the compiled kernels' loading
   and the tables all inside the timing, after ``import trackstab_exact``), three runs.
   Whole processes (``python -c``: import, the call, exit; the pool's CPU included): Case 4 at
   1e-6 ηM 60 (target < 1 s) and every Table 3 case at 1e-10 (target < 5 s each).
2. Instability lines: Case 1 at 1e-10 over α ∈ [0.14, 0.63], ηM ≤ 1e5 (target < 3 min); Case 4
   at 1e-4, 1e-6, 1e-10 over [0.25, 0.8], ηM ≤ 1e4 (target < 10 s together), with branch counts,
   unresolved pieces and what the continuation's values of K cost per tier (float64,
   double-double, ball arithmetic).
3. One complete slice scan (``instability_points``) per damping level.

Run alone with ``.venv/bin/python bench/run.py instability``.  Wall-clock numbers on whatever
else the machine is doing: the load average is printed with them.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import mpmath

import trackstab_exact as ts
from trackstab_exact.equivalent_flexibility import FLEXIBILITY_STATS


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
    runs = [("case4", "1e-6", 60)] + [(c, "1e-10", 60) for c in ("case1", "case2", "case3", "case4")]
    for case, eta, eM in runs:
        P = ts.TrackParams.preset(case).with_damping(eta)
        FLEXIBILITY_STATS.reset()
        dt, r = _t(lambda: ts.mass_critical_velocity(P, eM, digits=15, strict=False))
        rows.append({"case": case, "damping": eta, "eta_M": eM, "alpha_cr": mpmath.nstr(r.alpha, 15),
                     "alpha_err": f"{r.alpha_err:.1e}", "complete": r.complete,
                     "ball K calls": FLEXIBILITY_STATS.precision_calls, "seconds": f"{dt:.1f}",
                     "load": _load()})
    return rows


#: one fresh process: the Case 4 1e-6 mass critical velocity timed after the import
FRESH = r'''
import json, time, trackstab_exact as ts
P = ts.TrackParams.preset("case4").with_damping("1e-6")
t = time.perf_counter()
r = ts.mass_critical_velocity(P, 60, digits=15)
print(json.dumps({"t": time.perf_counter() - t, "alpha": str(r.alpha), "complete": r.complete}))
'''


def bench_fresh(runs=3):
    rows = []
    for k in range(runs):
        p = subprocess.run([sys.executable, "-c", FRESH], capture_output=True, text=True, check=True)
        got = json.loads(p.stdout.strip().splitlines()[-1])
        rows.append({"run": k + 1, "alpha_cr": got["alpha"], "complete": got["complete"],
                     "seconds": f"{got['t']:.2f}", "load": _load()})
    return rows


#: one whole process: import, the call with the default executor, exit (no result cache)
WHOLE = r'''
import sys, trackstab_exact as ts
P = ts.TrackParams.preset(sys.argv[1]).with_damping(sys.argv[2])
r = ts.mass_critical_velocity(P, int(sys.argv[3]))
print(repr(r.alpha), r.alpha_err, r.complete)
'''

#: the whole-process runs: Case 4 at 1e-6 (target < 1 s) and every Table 3 case at 1e-10
#: (target < 5 s each), ηM = 60 and, for Case 1, ηM = 10
WHOLE_RUNS = [("case4", "1e-6", 60)] + [(c, "1e-10", 60) for c in ("case1", "case2", "case3", "case4")] + [
    ("case1", "1e-10", 10)]


def bench_whole_process(runs=WHOLE_RUNS):
    """Wall and CPU seconds (the process and its pool workers, from the OS accounting of
    reaped children) of ``python -c WHOLE case damping ηM``, each run once after one warm-up run
    of the first (the compiled kernels on disk, the byte code cached)."""
    import resource
    subprocess.run([sys.executable, "-c", WHOLE, *map(str, runs[0])], capture_output=True, check=True)
    rows = []
    for case, eta, eM in runs:
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        p = subprocess.run([sys.executable, "-c", WHOLE, case, eta, str(eM)], capture_output=True,
                           text=True, check=True)
        wall = time.perf_counter() - t
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        alpha, err, complete = p.stdout.split()
        rows.append({"case": case, "damping": eta, "eta_M": eM, "alpha_cr": alpha, "alpha_err": err,
                     "complete": complete, "wall s": f"{wall:.2f}", "cpu s": f"{cpu:.2f}", "load": _load()})
    return rows


def _lines_row(case, eta, window, emax):
    P = ts.TrackParams.preset(case).with_damping(eta)
    dt, L = _t(lambda: ts.instability_lines(P, window, emax, executor="serial"))
    t1, t2, t3 = (L.evaluation_tiers + (0, 0, 0))[:3]
    return dt, {"case": case, "damping": eta, "window": f"[{window[0]}, {window[1]}]", "eta_M_max": f"{emax:g}",
                "branches": L.n_branches, "closed": L.n_closed, "unresolved": len(L.unresolved),
                "unmatched": L.unmatched, "slices": len(L.slices), "K float64": t1, "K tier 2": t2,
                "K balls (13 digits)": t3, "seconds": f"{dt:.1f}", "load": _load()}


def bench_lines():
    rows = []
    dt, row = _lines_row("case1", "1e-10", ("0.14", "0.63"), 1e5)
    rows.append(row)
    total = 0.0
    for eta in ("1e-4", "1e-6", "1e-10"):
        dt, row = _lines_row("case4", eta, ("0.25", "0.8"), 1e4)
        total += dt
        rows.append(row)
    rows.append({"case": "case4", "damping": "all three", "seconds": f"{total:.1f}"})
    return rows


def bench_slice():
    rows = []
    P4 = ts.TrackParams.preset("case4")
    for eta in ("1e-2", "1e-4", "1e-6", "1e-10"):
        P = P4.with_damping(eta)
        ts.instability_points(P, "0.4517")
        dt, pts = _t(lambda: [ts.instability_points(P, f"0.4{k:03d}") for k in range(500, 520)])
        rows.append({"damping": eta, "slices": 20, "ms per slice": f"{1000 * dt / 20:.0f}",
                     "K samples per slice": pts[0].n_samples})
    return rows


def run():
    return [
        ("mass_critical_velocity from scratch, α ∈ [0.05, 5], 15 digits (targets: Case 4 1e-6 < 1.5 s, "
         "1e-10 < 15 s)", bench_critical()),
        ("the same, Case 4 1e-6 ηM 60, each run in a fresh process (default executor; target < 1.5 s)",
         bench_fresh()),
        ("whole processes (import + call + exit, default executor; targets: Case 4 1e-6 < 1 s, "
         "1e-10 < 5 s)", bench_whole_process()),
        ("instability lines (targets: Case 1 1e-10 < 3 min; Case 4 three levels < 10 s)", bench_lines()),
        ("one complete slice scan (instability_points) by damping", bench_slice()),
    ]


if __name__ == "__main__":  # pragma: no cover
    import sys

    sys.path.insert(0, os.path.dirname(__file__))
    from run import print_table

    for title, rows in run():
        print_table(title, rows)

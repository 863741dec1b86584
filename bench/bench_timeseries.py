"""Benchmark of the semi-analytical series of Fig. 21b in a fresh process (Sec. 5.5, Eq. 120).

Case 3, η = 0.01, ηM = 60, α = 0.46369, rigid contact; a = 1e-4, q_r ≤ 2.5 at dq = 5e-5 (50,001
nodes), τ = 0, 5, …, 5000 (1001 values) — the call of ``trackstab reproduce 21``.

* whole process: ``python -c`` importing the package and computing the series, timed from
  outside (wall with ``time.perf_counter``, CPU of the child from ``os.wait4``); median of
  ``RUNS`` runs after a warm-up;
* inside a fresh process: the import, the series, and its parts — K(0, q) at the nodes
  (:func:`trackstab_exact.flexibility`, float tier), the sums over the nodes on the τ grid (the
  chirp-z transform) and, for comparison (once), the same sums taken directly (N·M cosines and
  sines).

No compilation is involved: the float tier of K here is numpy (numba is not imported).  Run:
``.venv/bin/python bench/run.py timeseries``.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = 5

_SETUP = """
import time
t0, c0 = time.perf_counter(), time.process_time()
import numpy as np
import trackstab_exact as ts
from trackstab_exact.paper_values import CASE3_STABILITY, FIG21
t1, c1 = time.perf_counter(), time.process_time()
P = ts.TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])
taus = np.arange(0.0, 5001, 5.0)
args = (P, FIG21["alpha"], CASE3_STABILITY["eta_M"], taus, FIG21["a"], FIG21["q_max"], FIG21["dq"])
s = ts.sam_time_series(*args)
t2, c2 = time.perf_counter(), time.process_time()
"""

_PARTS = _SETUP + """
import json
import sys
from trackstab_exact.core.fourier_sums import chirp_sums, direct_sums
dq = float(FIG21["dq"])
qr = np.arange(50001) * dq
t3, c3 = time.perf_counter(), time.process_time()
K = ts.flexibility(P, float(FIG21["alpha"]), qr - 1e-4j)
t4, c4 = time.perf_counter(), time.process_time()
c = np.asarray(K) / (1 + qr)
chirp_sums(c, dq, 0.0, 5.0, taus.size)
t5, c5 = time.perf_counter(), time.process_time()
if sys.argv[1:] == ["direct"]:
    direct_sums(c, dq, taus, real=True)
t6, c6 = time.perf_counter(), time.process_time()
print(json.dumps({"import": t1 - t0, "series": t2 - t1, "K": t4 - t3, "chirp": t5 - t4, "direct": t6 - t5,
                  "import_cpu": c1 - c0, "series_cpu": c2 - c1, "K_cpu": c4 - c3, "chirp_cpu": c5 - c4,
                  "direct_cpu": c6 - c5,
                  "ok": bool(s.ok), "rounding": s.error_rounding, "truncation": s.error_truncation}))
"""


def _child(code: str, *args: str):
    """Run ``code`` in a fresh interpreter: (wall s, CPU s of the child, its stdout)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    w = time.perf_counter()
    p = subprocess.Popen([sys.executable, "-c", code, *args], stdout=subprocess.PIPE, env=env, cwd=ROOT)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - w
    if p.returncode:
        raise RuntimeError(f"the benchmark child failed (exit {p.returncode})")
    return wall, ru.ru_utime + ru.ru_stime, out.decode()


def _load() -> str:
    try:
        return "%.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        return "?"


def run():
    _child(_SETUP)                                              # warm-up (file cache)
    whole = [_child(_SETUP)[:2] for _ in range(RUNS)]
    parts = [json.loads(_child(_PARTS, *(["direct"] if i == 0 else []))[2]) for i in range(RUNS)]

    def med(key):
        return parts[0][key] if key.startswith("direct") else statistics.median(p[key] for p in parts)

    rows = [{"task": f"whole process: import + SAM Fig. 21b (median of {RUNS})",
             "wall_s": f"{statistics.median(w for w, _ in whole):.2f}",
             "cpu_s": f"{statistics.median(c for _, c in whole):.2f}", "load": _load()}]
    for key, what in (("import", "import trackstab_exact"), ("series", "sam_time_series (Fig. 21b), in total"),
                      ("K", "  of which K(0, q) at the 50,001 nodes (float tier)"),
                      ("chirp", "  sums on the 1001-point τ grid: chirp-z transform"),
                      ("direct", "  the same sums directly (not used on a grid; one run)")):
        rows.append({"task": what, "wall_s": f"{med(key):.3f}", "cpu_s": f"{med(key + '_cpu'):.3f}",
                     "load": _load()})
    note = {"task": "stated errors of the series", "wall_s": "", "cpu_s": "",
            "load": f"ok={parts[0]['ok']}, rounding {parts[0]['rounding']:.1e}, "
                    f"truncation {parts[0]['truncation']:.1e}"}
    return [("Fig. 21b semi-analytical series in a fresh process (medians)", rows + [note])]

"""Benchmark of K(ξ, q) (trackstab_exact.equivalent_flexibility): evaluations per second.

* float mode: arrays of 10⁴ and 10⁵ sorted q in [−5, 5] (one call each), per Table 3 case and
  damping 1e-2 / 1e-10, with the tier counts (float64 / tier 2: double-double, or longdouble for ξ ≠ 0 / precision fallback);
* precision mode at 20, 30 and 50 digits: a loop of scalar calls over exact q in [−2.5, 2.5];
* the naive route: mpmath.polyroots (dps = 30) + residues d2/d3' in mpmath, for a ratio;
* values/s at 30 digits: one array call over 2,000 exact q in [−2.5, 2.5] (the poles of all
  points seeded together, float Newton discs) against scalar calls at the same q, each timed in
  a fresh subprocess around the call only; with ``FLEX_BENCH_BASELINE=/path/to/other/checkout``
  the same rows are measured there too (the figure to compare against).

Wall-clock and CPU (process) time are both reported, with the load average: the machine is
shared, so wall numbers are pessimistic.  Run: ``.venv/bin/python bench/run.py flexibility``
(or ``FLEX_BENCH_QUICK=1`` for a short run).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from fractions import Fraction
from pathlib import Path

import mpmath
import numpy as np

from trackstab_exact import TrackParams
from trackstab_exact import polynomials as gen
from trackstab_exact.equivalent_flexibility import FLEXIBILITY_STATS, flexibility, flexibility_point

CASES = {"case1": Fraction("0.5"), "case2": Fraction("0.3"), "case3": Fraction("0.46369"),
         "case4": Fraction("0.4517")}
DAMPINGS = ("1e-2", "1e-10")
QUICK = bool(os.environ.get("FLEX_BENCH_QUICK"))


def _timed(fn):
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


def _load() -> str:
    try:
        return "%.2f %.2f %.2f" % os.getloadavg()
    except OSError:
        return "?"


#: a checkout of the code to compare against (run in a subprocess with it first on the path)
BASELINE = os.environ.get("FLEX_BENCH_BASELINE")
ROOT = str(Path(__file__).resolve().parent.parent)

#: one timed precision-mode workload in a fresh interpreter: prints [wall s, cpu s] of the call
_RATE_SCRIPT = """
import json, sys, time
from fractions import Fraction
import trackstab_exact
assert trackstab_exact.__file__.startswith(sys.path[0] or __import__("os").getcwd())
from trackstab_exact import TrackParams
from trackstab_exact.equivalent_flexibility import flexibility
case, eta, alpha, n, digits, how = sys.argv[1:]
P = TrackParams.preset(case).with_damping(eta)
qs = [Fraction(k, int(n)) * 5 - Fraction(5, 2) for k in range(int(n))]
a, d = Fraction(alpha), int(digits)
flexibility(P, a, qs[:8], digits=d)
w, c = time.perf_counter(), time.process_time()
K = flexibility(P, a, qs, digits=d) if how == "array" else [flexibility(P, a, q, digits=d) for q in qs]
w, c = time.perf_counter() - w, time.process_time() - c
assert len(K) == len(qs) and min(k.rel_accuracy_bits() for k in K) >= 3.32 * d
print(json.dumps([w, c]))
"""


def subprocess_rate(tree, case, eta, alpha, n, digits, how):
    """(values/s wall, values/s cpu) of ``how`` ("array": one call; "scalar": a call per q) with
    the code of checkout ``tree`` (first on the path and the working directory), in a fresh
    subprocess (imports and caches warmed first)."""
    env = dict(os.environ, PYTHONPATH=tree)
    out = subprocess.run([sys.executable, "-c", _RATE_SCRIPT, case, eta, str(alpha), str(n), str(digits), how],
                         env=env, cwd=tree, capture_output=True, text=True, check=True)
    w, c = json.loads(out.stdout.strip().splitlines()[-1])
    return n / w, n / c


def bench_thirty_digits():
    """Values/s at 30 digits, array call and scalar calls, this checkout (and the baseline)."""
    rows = []
    n = 400 if QUICK else 2000
    for case, alpha in CASES.items():
        for eta in DAMPINGS:
            for how in ("array", "scalar"):
                w, c = subprocess_rate(ROOT, case, eta, alpha, n, 30, how)
                row = {"case": case, "damping": eta, "call": how, "N": n, "K/s wall": f"{w:,.0f}",
                       "K/s cpu": f"{c:,.0f}"}
                if BASELINE:
                    bw, bc = subprocess_rate(BASELINE, case, eta, alpha, n, 30, how)
                    row.update({"baseline K/s wall": f"{bw:,.0f}", "baseline K/s cpu": f"{bc:,.0f}",
                                "cpu speed-up": f"{c / bc:.2f}x"})
                rows.append(row)
    return rows


def naive_K(params, alpha, q, dps=30):
    """The naive route: mpmath polyroots of d3 and residues d2/d3' summed over Im p > 0."""
    with mpmath.workdps(dps):
        P = params.as_tuple(lambda f: mpmath.mpf(f.numerator) / f.denominator)
        a = mpmath.mpf(alpha.numerator) / alpha.denominator
        qq = mpmath.mpf(q.numerator) / q.denominator
        c3 = [mpmath.mpc(c) for c in gen.d3(qq, a, *P)]
        c2 = [mpmath.mpc(c) for c in gen.d2(qq, a, *P)]
        while c3[-1] == 0:
            c3.pop()
        d3p = [k * c3[k] for k in range(1, len(c3))]
        roots = mpmath.polyroots(c3[::-1], maxsteps=200, extraprec=2 * dps)
        s = mpmath.mpc(0)
        for p in roots:
            if mpmath.im(p) > 0:
                s += mpmath.polyval(c2[::-1], p) / mpmath.polyval(d3p[::-1], p)
        return 2j * mpmath.pi * s


def bench_point():
    """The single-point path (flexibility_point) as a continuation uses it: a walk along q at a
    new α every step, seeded with the previous poles; tiers as they come, rtol 1e-6 / 1e-10."""
    rows = []
    n = 300 if QUICK else 2000
    for case, alpha in CASES.items():
        for eta in DAMPINGS:
            P = TrackParams.preset(case).with_damping(eta)
            for rtol in (1e-6, 1e-10):
                tiers = [0, 0, 0, 0]
                a0 = float(alpha)

                def walk():
                    v = None
                    for k in range(n):
                        v = flexibility_point(P, a0 * (1 + 1e-7 * k), 0.05 + 1e-4 * k, rtol=rtol,
                                              seeds=None if v is None else v.poles)
                        tiers[v.tier] += 1

                _, w, c = _timed(walk)
                rows.append({"case": case, "damping": eta, "rtol": f"{rtol:g}", "N": n,
                             "K/s wall": f"{n / w:,.0f}", "K/s cpu": f"{n / c:,.0f}", "float64": tiers[1],
                             "tier 2": tiers[2], "balls": tiers[3]})
    return rows


def bench_tiers():
    """The cost of each rung of the ladder (``equivalent_flexibility/tiers.py``): CPU time per
    call of flexibility_point at 200 random (α, q) of Case 4, damping 1e-4 — new points for each
    row, so that no row finds the per-α tables of the ball tier made by the one before — with the
    rtol / ξ / min_tier that send the points to each tier (the tier counts say where they ended),
    and per point of one array call of 2,000 q at one α and at mixed α (float64)."""
    P = TrackParams.preset("case4").with_damping("1e-4")
    rng = np.random.default_rng(1)
    rows = []
    q = np.linspace(0.001, 1.0, 2000)
    for label, alpha in (("array call, one α", 0.45), ("array call, mixed α", np.linspace(0.3, 0.6, 2000))):
        flexibility(P, alpha, q)
        (_, info), _w, c = _timed(lambda: flexibility(P, alpha, q, return_info=True))
        t = np.bincount(info.tier.ravel(), minlength=4)
        rows.append({"path": label, "settings": "rtol 1e-10", "µs per point (cpu)": f"{c / q.size * 1e6:.1f}",
                     "tiers 1/2/3": f"{t[1]}/{t[2]}/{t[3]}"})
    for settings in ({}, {"rtol": 1e-15}, {"xi": 0.1}, {"xi": 0.1, "rtol": 1e-12},
                     {"min_tier": 3}, {"min_tier": 3, "rtol": 1e-17}, {"xi": 0.1, "rtol": 1e-17}):
        A, Q = rng.uniform(0.1, 1, 200), rng.uniform(0.001, 1, 200)
        flexibility_point(P, 0.5, 0.5, **settings)
        t = [0, 0, 0, 0]

        def calls():
            for a, qq in zip(A, Q):
                t[flexibility_point(P, a, qq, **settings).tier] += 1

        _, _w, c = _timed(calls)
        rows.append({"path": "flexibility_point", "settings": ", ".join(f"{k} {v:g}" for k, v in settings.items()) or "rtol 1e-10",
                     "µs per point (cpu)": f"{c / len(A) * 1e6:.0f}", "tiers 1/2/3": f"{t[1]}/{t[2]}/{t[3]}"})
    return rows


def run():
    rows_f, rows_p, rows_n = [], [], []
    sizes = (10_000,) if QUICK else (10_000, 100_000)
    nprec = 30 if QUICK else 200
    nnaive = 5 if QUICK else 20
    load0 = _load()
    for case, alpha in CASES.items():
        for eta in DAMPINGS:
            P = TrackParams.preset(case).with_damping(eta)
            flexibility(P, float(alpha), np.linspace(-5, 5, 50))  # warm the caches
            for n in sizes:
                q = np.linspace(-5, 5, n)
                FLEXIBILITY_STATS.reset()
                (K, info), w, c = _timed(lambda: flexibility(P, float(alpha), q, return_info=True))
                t = np.bincount(info.tier.ravel(), minlength=4)
                rows_f.append({"case": case, "damping": eta, "alpha": str(alpha), "N": n,
                               "K/s wall": f"{n / w:,.0f}", "K/s cpu": f"{n / c:,.0f}",
                               "float64": int(t[1]), "longdouble": int(t[2]),
                               "precision fallback": int(t[3])})
            qs = [Fraction(k, nprec) * 5 - Fraction(5, 2) for k in range(nprec)]
            for digits in (20, 30, 50):
                flexibility(P, alpha, qs[0], digits=digits)
                _, w, c = _timed(lambda: [flexibility(P, alpha, qq, digits=digits) for qq in qs])
                rows_p.append({"case": case, "damping": eta, "digits": digits, "N": nprec,
                               "K/s wall": f"{nprec / w:,.0f}", "K/s cpu": f"{nprec / c:,.0f}"})
            qn = qs[:: max(1, nprec // nnaive)][:nnaive]
            _, w, c = _timed(lambda: [naive_K(P, alpha, qq) for qq in qn])
            naive_rate = len(qn) / w
            prec30 = float(next(r for r in rows_p[::-1] if r["digits"] == 30)["K/s wall"].replace(",", ""))
            # agreement of the naive values with precision mode (30 digits)
            dev = mpmath.mpf(0)
            with mpmath.workdps(40):
                for qq in qn[:3]:
                    kn = naive_K(P, alpha, qq, dps=30)
                    kp = flexibility(P, alpha, qq, digits=35)
                    kpm = mpmath.mpc(kp.real.mid().str(40, radius=False), kp.imag.mid().str(40, radius=False))
                    dev = max(dev, abs(kn - kpm) / abs(kpm))
            dev = float(dev)
            float_rate = float(next(r for r in rows_f[::-1])["K/s wall"].replace(",", ""))
            rows_n.append({"case": case, "damping": eta, "N": len(qn),
                           "naive K/s wall": f"{naive_rate:,.1f}",
                           "precision(30)/naive": f"{prec30 / naive_rate:,.0f}x",
                           "float/naive": f"{float_rate / naive_rate:,.0f}x",
                           "max rel dev naive(dps 30) vs acb(35 digits)": f"{dev:.1e}"})
    note = f"load average before: {load0}, after: {_load()} (2 cores, shared)"
    return [(f"flexibility float mode, q = linspace(-5, 5, N) [{note}]", rows_f),
            ("flexibility precision mode (scalar calls, exact q in [-2.5, 2.5])", rows_p),
            ("naive route: mpmath.polyroots (dps 30) + residues", rows_n),
            ("flexibility_point: one (α, q) per call, seeded walk (the continuation's use)", bench_point()),
            ("the ladder of K: the cost of each tier (Case 4, damping 1e-4)", bench_tiers()),
            ("precision mode at 30 digits: values/s, one array call against scalar calls"
             + (f" (baseline: {BASELINE})" if BASELINE else ""), bench_thirty_digits())]


if __name__ == "__main__":
    import sys

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from run import print_table

    for title, rows in run():
        print_table(title, rows)

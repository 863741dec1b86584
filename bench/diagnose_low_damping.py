"""Diagnostics of the low-damping mass critical velocity (not a benchmark module: ``bench/run.py`` skips it).

    .venv/bin/python bench/diagnose_low_damping.py timeline [CASE DAMPING]   # phases of a mass CV
    .venv/bin/python bench/diagnose_low_damping.py tiers [CASE DAMPING]      # flexibility_point tiers
    .venv/bin/python bench/diagnose_low_damping.py dd-bound [SEED N]         # tier-2 error vs balls

``timeline``: ``mass_critical_velocity(P, 60, digits=15)`` with the default executor in this
(fresh) process, the wall time of each phase (tables and compiled code, slice rounds, argument
counts, tracing, certified crossings).  ``tiers``: the instability lines over [0.25, 0.8]
(ηM ≤ 1e4, serial), how many single-point values of K each tier was asked for and accepted, by
caller and rtol.  ``dd-bound``: N random points (Table 3 cases, damping 1e-10 … 1e-2) where
``flexibility_point`` answers in tier 2, the largest actual error / stated error, the value
compared exactly with 40-digit balls.
"""

from __future__ import annotations

import collections
import functools
import importlib
import random
import sys
import time
import traceback
from fractions import Fraction

T0 = time.perf_counter()

import flint  # noqa: E402

import trackstab_exact as ts  # noqa: E402


def _wrap(mod, name, log, label=None):
    f = getattr(mod, name)

    @functools.wraps(f)
    def g(*a, **k):
        t = time.perf_counter()
        r = f(*a, **k)
        what = f"{a[4]} ({len(a[1])})" if name in ("run_jobs", "_scans") and len(a) > 4 else ""
        log.append((label or name, t - T0, time.perf_counter() - t, what))
        return r

    setattr(mod, name, g)


def timeline(case="case4", damping="1e-6"):
    slices = importlib.import_module("trackstab_exact.instability.slices")
    lines = importlib.import_module("trackstab_exact.instability.lines")
    intervals = importlib.import_module("trackstab_exact.instability.intervals")
    critical = importlib.import_module("trackstab_exact.instability.critical")
    log = []
    _wrap(slices, "prepare_tables", log)
    _wrap(slices, "run_jobs", log, "slice scans")
    _wrap(slices, "_special_points", log)
    _wrap(intervals, "run_jobs", log, "argument counts")
    _wrap(lines, "_lines_from_slices", log, "tracing")
    _wrap(critical, "events_and_intervals", log)
    P = ts.TrackParams.preset(case).with_damping(damping)
    t = time.perf_counter()
    r = ts.mass_critical_velocity(P, 60, digits=15)
    print(f"{case} {damping}: alpha {r.alpha}, complete {r.complete}; "
          f"{time.perf_counter() - t:.3f} s after an import of {t - T0:.3f} s")
    for name, start, dur, what in log:
        if dur >= 0.003:
            print(f"  {name:22s} at {start:6.3f} s  {dur:6.3f} s  {what}")


def tiers(case="case4", damping="1e-10"):
    point = importlib.import_module("trackstab_exact.equivalent_flexibility.point")
    asked, took = collections.Counter(), collections.Counter()

    def wrap(name):
        f = getattr(point, name)

        def g(pt, *a, **k):
            r = f(pt, *a, **k)
            ok = (r.point is not None) if name == "_float64_tier" else (r is not None)
            frames = traceback.extract_stack(limit=6)[:-2]
            caller = next((x.name for x in reversed(frames) if "point.py" not in x.filename), "?")
            asked[(name, caller, pt.rtol)] += 1
            took[(name, caller, pt.rtol)] += int(ok)
            return r

        setattr(point, name, g)

    for name in ("_float64_tier", "_double_double_tier", "_longdouble_tier", "_ball_tier"):
        wrap(name)
    P = ts.TrackParams.preset(case).with_damping(damping)
    ts.instability_lines(P, ("0.25", "0.8"), 1e4, executor="serial", progress=False)
    for key in sorted(asked, key=str):
        print(f"  {key[0]:20s} {key[1]:14s} rtol {key[2]:.0e}: asked {asked[key]:6d}, "
              f"accepted {took[key]:6d}")


def dd_bound(seed=7, n=400):
    random.seed(int(seed))
    worst, count, where = 0.0, 0, None
    for _ in range(int(n)):
        case = random.choice(["case1", "case2", "case3", "case4"])
        eta = random.choice(["1e-10", "1e-8", "1e-6", "1e-4", "1e-2"])
        P = ts.TrackParams.preset(case).with_damping(eta)
        alpha, q = random.uniform(0.05, 3.0), 10 ** random.uniform(-4, 0.7)
        v = ts.flexibility_point(P, alpha, q, rtol=1e-15)
        if v.tier != 2:
            continue
        count += 1
        ref = ts.flexibility(P, Fraction(alpha), Fraction(q), digits=40, derivative="both")
        for x, b in zip((v.K, v.Kq, v.Ka), ref):
            re, im = Fraction(x.real), Fraction(x.imag)
            xa = flint.acb(flint.arb(re.numerator) / re.denominator,
                           flint.arb(im.numerator) / im.denominator)
            r = float((abs(xa - b) / abs(b)).mid()) / v.rel_error
            if r > worst:
                worst, where = r, (case, eta, alpha, q, v.rel_error)
    print(f"tier-2 points {count} of {n}; largest actual/stated error {worst:.3g} at {where}")


if __name__ == "__main__":  # pragma: no cover
    cmd, *args = sys.argv[1:] or ["timeline"]
    {"timeline": timeline, "tiers": tiers, "dd-bound": dd_bound}[cmd](*args)

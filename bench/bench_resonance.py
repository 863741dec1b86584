"""Benchmark of the critical velocities of a moving force (trackstab_exact.resonance).

Time per parameter set, exact route (resultant, certified) vs modal route (Sec. 3.4 scan +
mpmath), at 30 and 100 digits, over the presets, 100 random admissible parameter sets (Table 2
ranges, ηN in [−0.3, 0.3], fixed seed) and two close CV1/FCV pairs.  Run alone with
``.venv/bin/python bench/run.py resonance``.  Numbers are wall-clock on whatever else the
machine is doing: the load average is printed with them.
"""

from __future__ import annotations

import math
import os
import random
import statistics
import time
from collections import Counter
from fractions import Fraction

import trackstab_exact as ts
from trackstab_exact import TrackParams

SEED = 20240279
N_RANDOM = 100
PRESETS = ["track", "case1", "case2", "case3", "case4"]


def _decimal(rng: random.Random, lo: float, hi: float, log: bool = False, sig: int = 4) -> Fraction:
    u = rng.random()
    x = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if log else lo + u * (hi - lo)
    return min(max(Fraction(f"{x:.{sig}g}"), Fraction(repr(lo))), Fraction(repr(hi)))


def random_params(n: int = N_RANDOM, seed: int = SEED) -> tuple[list[TrackParams], int]:
    """n statically stable admissible parameter sets and the number of buckled draws skipped."""
    rng = random.Random(seed)
    out, skipped = [], 0
    while len(out) < n:
        es = Fraction(0) if rng.random() < 0.3 else _decimal(rng, 1e-3, 70, log=True)
        en = Fraction(0) if rng.random() < 0.3 else _decimal(rng, -0.3, 0.3)
        P = TrackParams(_decimal(rng, 1, 6), _decimal(rng, 2, 45), _decimal(rng, 0.03, 42000, log=True),
                        _decimal(rng, 0.04, 6000, log=True), es, en)
        if ts.static_stability_limit_ok(P):
            out.append(P)
        else:
            skipped += 1
    return out, skipped


def _time(fn, repeat: int = 1) -> tuple[float, object]:
    best, res = math.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = fn()
        best = min(best, time.perf_counter() - t0)
    return best, res


def _close_pair(steps: int) -> TrackParams:
    lo, hi = Fraction(5), Fraction(7)
    base = TrackParams.preset("case1")
    for _ in range(steps):
        mid = (lo + hi) / 2
        if len(ts.critical_velocities(base.with_(kappa_b=mid), 10)) == 5:
            hi = mid
        else:
            lo = mid
    return base.with_(kappa_b=hi)


def _row(name: str, P: TrackParams, repeat: int) -> dict:
    t30, e30 = _time(lambda: ts.critical_velocities(P, 30), repeat)
    t100, e100 = _time(lambda: ts.critical_velocities(P, 100), repeat)
    try:
        m30, mo = _time(lambda: ts.modal_critical_velocities(P, 30), 1)
        m100, _ = _time(lambda: ts.modal_critical_velocities(P, 100), 1)
        agree = ts.resonance_agreement(e30, mo)
        ok = agree["labels_agree"]
        agree_s = f"{agree['digits']:.1f}" if ok else "LABELS DIFFER"
    except ArithmeticError:
        m30 = m100 = math.nan
        agree_s = "modal unresolved"
    gap = min((float((b.alpha - a.alpha) / a.alpha) for a, b in zip(e100, e100.resonances[1:])),
              default=float("nan"))  # from the 100-digit values
    return {"set": name, "pairs": len(e30), "labels": " ".join(r.label for r in e30),
            "exact 30 [ms]": f"{1e3 * t30:.1f}", "exact 100 [ms]": f"{1e3 * t100:.1f}",
            "modal 30 [ms]": f"{1e3 * m30:.1f}", "modal 100 [ms]": f"{1e3 * m100:.1f}",
            "prec(30) [bits]": e30.prec, "min rel gap": f"{gap:.2e}",
            "agree [digits]": agree_s}


def _stats(name: str, xs: list[float]) -> dict:
    xs = sorted(xs)
    return {"route": name, "median [ms]": f"{1e3 * statistics.median(xs):.1f}",
            "mean [ms]": f"{1e3 * statistics.fmean(xs):.1f}",
            "p90 [ms]": f"{1e3 * xs[int(0.9 * (len(xs) - 1))]:.1f}", "max [ms]": f"{1e3 * xs[-1]:.1f}",
            "total [s]": f"{sum(xs):.2f}"}


def run() -> list[tuple[str, list[dict]]]:
    load0 = os.getloadavg()
    ts.critical_velocities(TrackParams.preset("case1"), 30)  # warm-up (imports, flint contexts)
    ts.modal_critical_velocities(TrackParams.preset("case1"), 30)
    preset_rows = [_row(n, TrackParams.preset(n), 5) for n in PRESETS]
    close_rows = [_row(f"case1 κb→merge ({s} halvings)", _close_pair(s), 3) for s in (36, 140)]

    sets, skipped = random_params()
    times = {"exact 30": [], "exact 100": [], "modal 30": [], "modal 100": []}
    counts, worst, mismatch = Counter(), math.inf, 0
    for P in sets:
        t, e = _time(lambda: ts.critical_velocities(P, 30))
        times["exact 30"].append(t)
        times["exact 100"].append(_time(lambda: ts.critical_velocities(P, 100))[0])
        t, m = _time(lambda: ts.modal_critical_velocities(P, 30))
        times["modal 30"].append(t)
        times["modal 100"].append(_time(lambda: ts.modal_critical_velocities(P, 100))[0])
        counts[len(e)] += 1
        a = ts.resonance_agreement(e, m)
        if not a["labels_agree"]:
            mismatch += 1
        else:
            worst = min(worst, a["digits"])
    load1 = os.getloadavg()
    stat_rows = [_stats(k, v) for k, v in times.items()]
    info = [{"item": "random sets", "value": f"{len(sets)} (seed {SEED}; {skipped} buckled draws skipped)"},
            {"item": "resonance counts", "value": ", ".join(f"{k}: {v}" for k, v in sorted(counts.items()))},
            {"item": "exact vs modal", "value": f"labels differ in {mismatch} sets; worst agreement "
                                                f"{worst:.1f} digits (30-digit runs)"},
            {"item": "load average (1, 5, 15 min)", "value": f"start {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}; "
                                                             f"end {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}; "
                                                             f"{os.cpu_count()} CPUs"}]
    return [("critical_velocities: presets (best of 5 for exact, 1 run for modal)", preset_rows),
            ("critical_velocities: close CV1/FCV pairs (Case 1 family near the merge)", close_rows),
            (f"critical_velocities: {len(sets)} random admissible parameter sets, time per set", stat_rows),
            ("critical_velocities: benchmark context", info)]


if __name__ == "__main__":  # pragma: no cover
    import sys

    sys.path.insert(0, os.path.dirname(__file__))
    from run import print_table

    for title, rows in run():
        print_table(title, rows)

"""Whether the mass critical velocity answers, complete, on random tracks (not a benchmark module:
``bench/run.py`` skips it).

    .venv/bin/python bench/sweep_tracks.py [--points 80] [--damping 1e-4] [--seed 7]
                                          [--eta 0.7 2.5] [--workers 2]

Each point is one of the four Table 3 cases with κp and κb drawn log-uniformly from
[0.01, 0.3] and [1, 10] (rounded to 4 and 3 digits) and a mass ηM log-uniform over
10^eta[0] … 10^eta[1]; ``mass_critical_velocity(P, ηM, digits=12, executor="serial")`` runs on
a pool of ``--workers`` fresh processes.  Every point prints one line: the case, κp, κb, ηM, the
critical velocity and ``complete`` — or the error it raised — and its CPU seconds.  Exit status
0 when every point is complete, 1 otherwise.  The same seed gives the same points.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing
import sys
import time
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

CASES = ("case1", "case2", "case3", "case4")


@dataclass(frozen=True)
class Point:
    case: str
    kappa_p: str
    kappa_b: str
    damping: str
    eta_M: str


def points(n: int, damping: str, seed: int, eta=(0.7, 2.5)) -> list[Point]:
    """``n`` random points (a function of the seed)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        case = str(rng.choice(CASES))
        kp = str(round(10 ** rng.uniform(-2, math.log10(0.3)), 4))
        kb = str(round(10 ** rng.uniform(0, 1), 3))
        out.append(Point(case, kp, kb, damping, str(round(10 ** rng.uniform(*eta), 1))))
    return out


def solve(p: Point) -> tuple[Point, str, bool, float]:
    """(the point, its answer or error, complete, CPU seconds)."""
    import trackstab_exact as ts

    P = ts.TrackParams.preset(p.case).with_damping(p.damping).with_(
        kappa_p=Fraction(p.kappa_p), kappa_b=Fraction(p.kappa_b))
    t = time.process_time()
    try:
        m = ts.mass_critical_velocity(P, p.eta_M, digits=12, executor="serial")
        answer, ok = f"{float(m.alpha):.12g}", m.complete
    except Exception as err:  # every failure is a finding: reported, never hidden
        answer, ok = f"{type(err).__name__}: {str(err)[:160]}", False
    return p, answer, ok, time.process_time() - t


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=80)
    ap.add_argument("--damping", default="1e-4")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--eta", type=float, nargs=2, default=(0.7, 2.5))
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args(argv)
    bad, cpu = 0, 0.0
    with multiprocessing.get_context("spawn").Pool(a.workers) as pool:
        for p, answer, ok, sec in pool.imap(solve, points(a.points, a.damping, a.seed, a.eta)):
            bad += not ok
            cpu += sec
            print(f"{p.case} κp={p.kappa_p} κb={p.kappa_b} ηM={p.eta_M}: {answer} "
                  f"complete={ok} ({sec:.2f} CPU-s)", flush=True)
    print(f"{a.points - bad} of {a.points} complete; {cpu / a.points:.2f} CPU-s a point")
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

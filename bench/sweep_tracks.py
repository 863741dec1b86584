"""Whether the mass critical velocity answers, complete, on random tracks (not a benchmark module:
``bench/run.py`` skips it).

    .venv/bin/python bench/sweep_tracks.py [--points 80] [--damping 1e-4] [--seed 7]
                                          [--eta 0.7 2.5] [--kappa-c 2 4] [--oscillator]
                                          [--intervals 1] [--table2] [--workers 2]

Each point is one of the four Table 3 cases with κp and κb drawn log-uniformly from
[0.01, 0.3] and [1, 10] (rounded to 4 and 3 digits) — with ``--table2``, Case 3 with μs, μb,
κp, κb, ηs drawn from the whole of Table 2's ranges (μs and ηs uniformly, the others
log-uniformly; 4 significant digits) — and a mass ηM log-uniform over
10^eta[0] … 10^eta[1] (with ``--kappa-c``, on a contact spring κc log-uniform over
10^kappa_c[0] … 10^kappa_c[1], rounded to 4 digits; with ``--oscillator``, a two-mass oscillator
of static mass ηM instead: wheel ηw a share of ηM uniform in [0.1, 0.5], body ηb the rest,
suspension κs log-uniform over [0.01, 1] and ηd uniform in [0, 1]);
``mass_critical_velocity(P, ηM, digits=12, executor="serial", kappa_c=κc)`` runs on
a pool of ``--workers`` fresh processes — or, with ``--intervals HI``,
``unstable_intervals(P, ηM, (0.05, HI), digits=12, executor="serial")`` (its ``checked`` and
``complete`` both required), each through the atlas's record of a point
(:mod:`trackstab_exact.parameter_atlas.point`).  Every point prints one line: the case, κp, κb, ηM, the
critical velocity ("(searched again)" where a chunk of the search was searched again with finer
slices) or the number of intervals — or the atlas's status of the point and its error text
(stable in the whole range, or unstable at its start, are answers) — whether it is an answer,
and its CPU seconds: what an atlas stores for the point.  Exit status
0 when every point is complete, 1 otherwise.  The same seed gives the same points.
"""

from __future__ import annotations

import argparse
import functools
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
    kappa_c: str | None = None
    oscillator: tuple | None = None  # (ηw, ηb, κs, ηd) of a two-mass oscillator
    more: tuple = ()  # other track parameters: (name, value) pairs


def points(n: int, damping: str, seed: int, eta=(0.7, 2.5), kappa_c=None,
           oscillator=False, table2=False) -> list[Point]:
    """``n`` random points (a function of the seed and of the options)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        more = ()
        if table2:
            case, drawn = "case3", dict(_table2_draw(rng))
            kp, kb = drawn.pop("kappa_p"), drawn.pop("kappa_b")
            more = tuple(drawn.items())
        else:
            case = str(rng.choice(CASES))
            kp = str(round(10 ** rng.uniform(-2, math.log10(0.3)), 4))
            kb = str(round(10 ** rng.uniform(0, 1), 3))
        e = str(round(10 ** rng.uniform(*eta), 1))
        kc = None if kappa_c is None else f"{10 ** rng.uniform(*kappa_c):.4g}"
        osc = None
        if oscillator:
            w = Fraction(e) * Fraction(str(round(rng.uniform(0.1, 0.5), 3)))
            osc = (str(w), str(Fraction(e) - w), f"{10 ** rng.uniform(-2, 0):.3g}",
                   str(round(rng.uniform(0, 1), 3)))
        out.append(Point(case, kp, kb, damping, e, kc, osc, more))
    return out


def _table2_draw(rng) -> tuple:
    """(name, value) of μs, μb, κp, κb, ηs drawn from Table 2's ranges (4 significant digits)."""
    from trackstab_exact.params import TABLE2_RANGES

    out = []
    for name, (lo, hi) in TABLE2_RANGES.items():
        lo, hi = float(lo), float(hi)
        x = rng.uniform(lo, hi) if name in ("mu_s", "eta_s") else 10 ** rng.uniform(math.log10(lo), math.log10(hi))
        out.append((name, f"{x:.4g}"))
    return tuple(out)


def solve(p: Point, intervals_hi=None) -> tuple[Point, str, bool, float]:
    """(the point, its answer or what went wrong, whether it is an answer, CPU seconds): the
    atlas's record of the point (:func:`~trackstab_exact.parameter_atlas.point.mass_cv_at`,
    :func:`~trackstab_exact.parameter_atlas.point.intervals_at`)."""
    import trackstab_exact as ts
    from trackstab_exact.parameter_atlas import point as ap

    P = ts.TrackParams.preset(p.case).with_damping(p.damping).with_(
        kappa_p=Fraction(p.kappa_p), kappa_b=Fraction(p.kappa_b), **{k: Fraction(v) for k, v in p.more})
    what, vehicle = Fraction(p.eta_M), ({} if p.kappa_c is None else {"kappa_c": Fraction(p.kappa_c)})
    if p.oscillator is not None:
        w, b, ks, d = p.oscillator
        what = ts.TwoMassOscillator(eta_w=w, eta_b=b, kappa_s=ks, eta_d=d, kappa_c=p.kappa_c)
        vehicle = {}
    t = time.process_time()
    if intervals_hi is None:
        r = ap.mass_cv_at(P, what, (Fraction(1, 20), Fraction(5)), 12, vehicle)
        answer = f"{r.alpha:.12g}" + (" (searched again)" if "searched again" in r.completeness else "")
    else:
        r = ap.intervals_at(P, what, (Fraction(1, 20), Fraction(intervals_hi)), 12, vehicle)
        answer = f"{r.n} interval(s)"
    if r.status != ap.OK:
        answer = f"{ap.STATUS_NAMES[r.status]} {r.error[:160]}".strip()
    ok = r.status in (ap.OK, ap.NO_INSTABILITY, ap.UNSTABLE_AT_START)
    return p, answer, ok, time.process_time() - t


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=80)
    ap.add_argument("--damping", default="1e-4")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--eta", type=float, nargs=2, default=(0.7, 2.5))
    ap.add_argument("--kappa-c", type=float, nargs=2, default=None)
    ap.add_argument("--oscillator", action="store_true")
    ap.add_argument("--intervals", default=None, metavar="HI")
    ap.add_argument("--table2", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args(argv)
    bad, cpu = 0, 0.0
    with multiprocessing.get_context("spawn").Pool(a.workers) as pool:
        pts = points(a.points, a.damping, a.seed, a.eta, a.kappa_c, a.oscillator, a.table2)
        for p, answer, ok, sec in pool.imap(functools.partial(solve, intervals_hi=a.intervals), pts):
            bad += not ok
            cpu += sec
            spring = "" if p.kappa_c is None else f" κc={p.kappa_c}"
            spring += "".join(f" {k}={v}" for k, v in p.more)
            spring += "" if p.oscillator is None else " (ηw, ηb, κs, ηd)=({}, {}, {}, {})".format(*p.oscillator)
            print(f"{p.case} κp={p.kappa_p} κb={p.kappa_b} ηM={p.eta_M}{spring}: {answer} "
                  f"complete={ok} ({sec:.2f} CPU-s)", flush=True)
    print(f"{a.points - bad} of {a.points} complete; {cpu / a.points:.2f} CPU-s a point")
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

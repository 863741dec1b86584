"""The main job (`make demo`): resonance tables, the critical velocity of a mass, Fig. 19.

Uses only the public API.  Results of the long computations are cached in .trackstab_cache/
(delete it to recompute); the figure goes to figures/.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import trackstab_exact as ts

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    t0 = time.perf_counter()
    print(f"trackstab_exact {ts.__version__} — Dimitrovová & Mazilu, Materials 2024, 17, 279\n")
    for name in ts.TrackParams.preset_names():
        P = ts.TrackParams.preset(name)
        print(ts.critical_velocities(P, digits=20))
        print()

    P = ts.TrackParams.preset("case4").with_damping("1e-6")
    print("Critical velocity of a moving mass, Case 4, ηp = ηb = ηf = 1e-6, ηM = 60 (15 digits):")
    cv = ts.cached_call(ts.mass_critical_velocity, P, 60, digits=15)
    print(cv)
    print("  the paper (Sec. 5.5): stable at 0.4517, unstable at 0.4518, limit 0.451710491628607")
    iv = ts.cached_call(ts.unstable_intervals, P, 60, progress=False)
    print(iv)
    print()

    P1 = ts.TrackParams.preset("case1").with_damping("1e-10")
    print("Critical velocity of a moving mass, Case 1, ηp = ηb = ηf = 1e-10, ηM = 60 (15 digits):")
    cv1 = ts.cached_call(ts.mass_critical_velocity, P1, 60, digits=15)
    print(cv1)
    print(f"  {cv1.certificate}")
    print(f"  below it: {cv1.completeness}")
    print(ts.cached_call(ts.unstable_intervals, P1, 60, ("0.15", "0.16"), progress=False))
    print()

    out = ROOT / "figures"
    print(f"Reproducing Fig. 19 into {out}/ …")
    written = ts.reproduce_figure(19, out, fast=False)
    for w in written:
        print(f"  wrote {w}")
    print(f"\ndone in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

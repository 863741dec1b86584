"""Whether two source trees give the same numbers, bit for bit (not a benchmark module:
``bench/run.py`` skips it).

    .venv/bin/python bench/same_results.py OLD_TREE [NEW_TREE]

Each tree (a checkout of the repository; NEW_TREE defaults to this one) runs the same two probes
in a fresh subprocess with ``PYTHONPATH=<tree>``, and their outputs are compared line by line:

* ``instability``: ``repr()`` of the mass critical velocity, the unstable intervals on
  (0.05, 0.6) and the stability verdicts at α = 0.3, 0.45, 0.5 for Case 3 at damping 1e-2
  (ηM 60), Case 4 at 1e-6 (60), Case 3 at 1e-4 (600) and Case 1 at 1e-4 (10);
* ``flexibility``: a SHA-256 over K, ∂K/∂q, ∂K/∂α and every ``FlexibilityInfo`` array of array
  calls (Cases 1 and 4 × damping 1e-2, 1e-6, 1e-10 × rtol 1e-10, 1e-14 × ξ = 0, 0.3, −0.2, 300
  random points each), of one-α calls on 2,000 sorted q (α = 0.3, 0.45, 0.9: the compiled rows,
  roots continued along q) and of 720 ``flexibility_point`` calls (rtol 1e-10, 1e-14, 1e-20; ξ = 0,
  0.25), with the tier counts of each array call.

Exit status 0 when both probes print the same, 1 otherwise (the differing lines are shown).
Lines on stderr (the one-time compilation notice) are not compared.
"""

from __future__ import annotations

import argparse
import difflib
import os
import subprocess
import sys
import tempfile
from pathlib import Path

INSTABILITY = r'''
import trackstab_exact as ts
for case, eta, em in [("case3", "1e-2", 60), ("case4", "1e-6", 60), ("case3", "1e-4", 600), ("case1", "1e-4", 10)]:
    P = ts.TrackParams.preset(case).with_damping(eta)
    print(case, eta, em, "CV", repr(ts.mass_critical_velocity(P, em)))
    print(case, eta, em, "UI", repr(ts.unstable_intervals(P, em, ("0.05", "0.6"))))
    for a in ("0.3", "0.45", "0.5"):
        try:
            print(case, eta, em, "ST", a, repr(ts.stability(P, a, em)))
        except Exception as e:
            print(case, eta, em, "ST", a, type(e).__name__, e)
'''

FLEXIBILITY = r'''
import hashlib
import numpy as np
import trackstab_exact as ts
rng = np.random.default_rng(5)
h = hashlib.sha256()
for case in ("case1", "case4"):
    for eta in ("1e-2", "1e-6", "1e-10"):
        P = ts.TrackParams.preset(case).with_damping(eta)
        a = rng.uniform(0.05, 1.5, 300)
        q = 10 ** rng.uniform(-4, 0.5, 300) + 0j
        for rtol in (1e-10, 1e-14):
            for xi in (0, 0.3, -0.2):
                (K, Kq, Ka), info = ts.flexibility(P, a, q, xi, derivative="both", rtol=rtol, return_info=True)
                for x in (K, Kq, Ka, info.rel_error, info.tier, info.rel_error_float64, info.fallback,
                          info.min_im_margin, info.min_separation, info.cancellation):
                    h.update(np.ascontiguousarray(x).tobytes())
                print(case, eta, rtol, xi, "tiers", np.bincount(info.tier, minlength=4))
        h.update(np.asarray(ts.flexibility(P, 0.45, q[:50], rtol=1e-12).values).tobytes())
        for alpha in (0.3, 0.45, 0.9):  # one α, sorted q: the compiled rows, roots continued along q
            (K, Kq, Ka), info = ts.flexibility(P, alpha, np.linspace(1e-3, 3, 2000), derivative="both",
                                               return_info=True)
            for x in (K, Kq, Ka, info.rel_error, info.tier):
                h.update(np.ascontiguousarray(x).tobytes())
        for i in range(40):
            for rtol in (1e-10, 1e-14, 1e-20):
                for xi in (0, 0.25):
                    v = ts.flexibility_point(P, a[i], q[i], xi, rtol=rtol)
                    h.update(repr((v.K, v.Kq, v.Ka, v.rel_error, v.tier)).encode())
print("sha256", h.hexdigest())
'''

PROBES = {"instability": INSTABILITY, "flexibility": FLEXIBILITY}


def _run(tree: Path, code: str) -> list[str]:
    """The probe's output with the package of ``tree`` (run from an empty directory, so that no
    package in the current directory shadows it; the first line says which was imported)."""
    env = dict(os.environ, PYTHONPATH=str(tree.resolve()))
    head = "import trackstab_exact, sys; print('package', trackstab_exact.__file__, file=sys.stderr)\n"
    with tempfile.TemporaryDirectory() as empty:
        out = subprocess.run([sys.executable, "-c", head + code], env=env, cwd=empty, check=True,
                             capture_output=True, text=True)
    where = next(ln for ln in out.stderr.splitlines() if ln.startswith("package "))
    if not Path(where.split(" ", 1)[1]).resolve().is_relative_to(tree.resolve()):
        raise RuntimeError(f"the probe imported {where.split(' ', 1)[1]}, not the package of {tree}")
    return out.stdout.splitlines()


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path, nargs="?", default=Path(__file__).resolve().parents[1])
    args = ap.parse_args(argv)
    same = True
    for name, code in PROBES.items():
        a, b = _run(args.old, code), _run(args.new, code)
        if a == b:
            print(f"{name}: the same ({len(a)} lines)")
            continue
        same = False
        print(f"{name}: DIFFERENT")
        sys.stdout.writelines(line + "\n" for line in difflib.unified_diff(a, b, str(args.old), str(args.new),
                                                                           lineterm="", n=0))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

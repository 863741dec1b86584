"""Two source trees timed back to back on the mass-critical-velocity and instability-lines
workloads (this VM's speed drifts by up to 1.5× within minutes, so only interleaved runs compare
codes).

    .venv/bin/python bench/ab_instability.py OLD_TREE [NEW_TREE] [--rounds N]

Each tree (a checkout of the repository; NEW_TREE defaults to this one) is imported with
``PYTHONPATH=<tree>``, every workload in a fresh subprocess (from scratch: tables, compiled code
and pools made inside the timing); per round both trees run: the mass critical velocity of
Case 4 at damping 1e-6 (ηM = 60, 15 digits, serial and with the default executor) and the
instability lines of Case 4 over [0.25, 0.8] at 1e-4 / 1e-6 / 1e-10 (serial, then with the
default executor).
Wall seconds are printed per round, with the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

WORK = r'''
import json, sys, time, trackstab_exact as ts
P4 = ts.TrackParams.preset("case4")
name = sys.argv[1]
w = time.perf_counter()
if name.startswith("massCV"):
    ts.mass_critical_velocity(P4.with_damping("1e-6"), 60, digits=15,
                              executor="serial" if name.endswith("serial") else None)
else:
    _, eta, ex = name.split()
    ts.instability_lines(P4.with_damping(eta), ("0.25", "0.8"), 1e4,
                         executor="serial" if ex == "serial" else None, progress=False)
print(json.dumps({"file": ts.__file__, "t": round(time.perf_counter() - w, 2)}))
'''

#: the workloads, each timed in a fresh process (from scratch: no tables, no compiled code loaded)
WORKLOADS = ["massCV 1e-6 serial", "massCV 1e-6 default"] + [
    f"lines {eta} {ex}" for ex in ("serial", "default") for eta in ("1e-4", "1e-6", "1e-10")]


def run(tree: Path, name: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, "-c", WORK, name], env=env, capture_output=True, text=True,
                       cwd=tree, check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path, nargs="?", default=Path(__file__).resolve().parents[1])
    ap.add_argument("--rounds", type=int, default=1)
    a = ap.parse_args(argv)
    for k in range(a.rounds):
        for name, tree in (("old", a.old), ("new", a.new)):
            times = {w: run(tree.resolve(), w) for w in WORKLOADS}
            where = next(iter(times.values()))["file"]
            print(f"round {k + 1} {name} ({where}), load {os.getloadavg()[0]:.2f}: "
                  + ", ".join(f"{w} {r['t']} s" for w, r in times.items()), flush=True)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

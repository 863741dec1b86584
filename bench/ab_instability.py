"""Two source trees timed back to back on the issue-11 workloads (this VM's speed drifts by up
to 1.5× within minutes, so only interleaved runs compare codes).

    .venv/bin/python bench/ab_instability.py OLD_TREE [NEW_TREE] [--rounds N]

Each tree (a checkout of the repository; NEW_TREE defaults to this one) is imported in its own
subprocess with ``PYTHONPATH=<tree>``; per round both trees run: the mass critical velocity of
Case 4 at damping 1e-6 (ηM = 60, 15 digits, serial and with the default executor when the tree
has one) and the instability lines of Case 4 over [0.25, 0.8] at 1e-4 / 1e-6 / 1e-10 (serial, then with
the default executor).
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
import json, time, trackstab_exact as ts
P4 = ts.TrackParams.preset("case4")
out = {"file": ts.__file__}
def t(f):
    w = time.perf_counter(); f(); return round(time.perf_counter() - w, 2)
out["massCV 1e-6 serial"] = t(lambda: ts.mass_critical_velocity(P4.with_damping("1e-6"), 60, digits=15, executor="serial"))
out["massCV 1e-6 default"] = t(lambda: ts.mass_critical_velocity(P4.with_damping("1e-6"), 60, digits=15))
for ex in ("serial", None):
    for eta in ("1e-4", "1e-6", "1e-10"):
        out[f"lines {eta} {ex or 'default'}"] = t(lambda: ts.instability_lines(
            P4.with_damping(eta), ("0.25", "0.8"), 1e4, executor=ex, progress=False))
print(json.dumps(out))
'''


def run(tree: Path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), MPLBACKEND="Agg")
    p = subprocess.run([sys.executable, "-c", WORK], env=env, capture_output=True, text=True, cwd=tree, check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path, nargs="?", default=Path(__file__).resolve().parents[1])
    ap.add_argument("--rounds", type=int, default=1)
    a = ap.parse_args(argv)
    for k in range(a.rounds):
        for name, tree in (("old", a.old), ("new", a.new)):
            r = run(tree.resolve())
            print(f"round {k + 1} {name} ({r.pop('file')}), load {os.getloadavg()[0]:.2f}: "
                  + ", ".join(f"{key} {v} s" for key, v in r.items()))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

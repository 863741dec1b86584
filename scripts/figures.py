"""`make figures`: every reproduced figure (PNG, PDF) and its data (CSV) into figures/.

``python scripts/figures.py [--fast] [FIG ...]`` — all figures, or the named ones (numbers such as
19, or names such as dispersion).  Results are cached (.trackstab_cache/), so a second run is fast.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tqdm import tqdm

import trackstab_exact as ts

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("figs", nargs="*", help="figure numbers or names (default: all)")
    ap.add_argument("--fast", action="store_true", help="reduced resolution")
    ap.add_argument("--out", default=str(ROOT / "figures"))
    a = ap.parse_args(argv)
    ts.set_progress_default(True)  # bars on (on a terminal) for every call that leaves progress=None
    out = Path(a.out)
    if a.figs:
        written = []
        for f in tqdm(a.figs, desc="figures", unit="fig", disable=not ts.progress.resolve(True)):
            written += ts.reproduce_figure(f, out, fast=a.fast)
    else:
        written = ts.reproduce_all(out, fast=a.fast)
    for w in written:
        print(f"wrote {w}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

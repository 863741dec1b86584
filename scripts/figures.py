"""Write every reproduced figure (PNG, PDF) and its data (CSV) into figures/.

Each module scripts/figures/fig_*.py defines ``make(outdir: Path, fast: bool) -> list[Path]``.
``python scripts/figures.py [--fast] [NAME ...]`` runs all (or the named) figure modules.
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
from pathlib import Path

from tqdm import tqdm

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("names", nargs="*", help="figure modules to run (e.g. fig19); default all")
    ap.add_argument("--fast", action="store_true", help="reduced resolution")
    ap.add_argument("--out", default=str(ROOT / "figures"))
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    mods = sorted((HERE / "figures").glob("fig_*.py"))
    if a.names:
        mods = [m for m in mods if m.stem[len("fig_"):] in a.names or m.stem in a.names]
    if not mods:
        print("no figure modules found")
        return 1
    written = []
    for path in tqdm(mods, desc="figures", unit="fig"):
        spec = importlib.util.spec_from_file_location(path.stem, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        written += mod.make(out, a.fast)
    for w in written:
        print(f"wrote {w}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

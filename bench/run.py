"""Run every benchmark module bench/bench_*.py and print its tables.

Each module defines ``run() -> list[tuple[str, list[dict]]]`` (title, rows); this runner
prints the rows as aligned tables.  ``python bench/run.py NAME`` runs only bench_NAME.py.
"""

from __future__ import annotations

import importlib.util
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))


def print_table(title: str, rows: list[dict]) -> None:
    print(f"\n## {title}")
    if not rows:
        print("(no rows)")
        return
    cols = list(rows[0])
    cells = [[str(r.get(c, "")) for c in cols] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(cols)]
    print("  ".join(c.ljust(w) for c, w in zip(cols, widths)))
    print("  ".join("-" * w for w in widths))
    for row in cells:
        print("  ".join(v.ljust(w) for v, w in zip(row, widths)))


def main(argv: list[str]) -> int:
    mods = sorted(HERE.glob("bench_*.py"))
    if argv:
        mods = [m for m in mods if m.stem[len("bench_"):] in argv]
    if not mods:
        print("no benchmark modules found")
        return 1
    for path in mods:
        spec = importlib.util.spec_from_file_location(path.stem, path)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        t0 = time.perf_counter()
        for title, rows in mod.run():
            print_table(title, rows)
        print(f"({path.name}: {time.perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

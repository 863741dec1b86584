"""The ``trackstab`` command line (one console script, subcommands).

Each subcommand lives in its own module ``trackstab_exact/cli/<name>.py`` defining
``register(subparsers)``, which adds the subparser and sets ``func=handler(args) -> int``.
The CLI uses only the public API (``trackstab_exact``'s top-level names).
"""

from __future__ import annotations

import argparse
import importlib
import sys

# subcommand modules, in the order shown by --help
SUBCOMMAND_MODULES = [
    "resonances",
    "flexibility",
    "stability",
    "timeseries",
    "instability",
    "critical",
    "reproduce",
    "atlas",
]


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="trackstab",
        description="Stability of a mass moving on a beam on a three-layer viscoelastic foundation "
                    "(Dimitrovová & Mazilu, Materials 2024).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Examples:\n  trackstab resonances --preset case1 --digits 30\n"
               "  trackstab resonances --mu-s 3.8 --mu-b 16 --kappa-p 0.8 --kappa-b 1.8 --eta-s 0.7\n",
    )
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(f"trackstab_exact.cli.{name}").register(sub)
    return ap


def main(argv=None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    if not getattr(args, "func", None):
        ap.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except ValueError as e:
        print(f"trackstab {args.command}: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

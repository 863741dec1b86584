"""The ``trackstab`` command line (one console script, subcommands).

Each subcommand lives in its own module ``trackstab_exact/cli/<name>.py`` defining ``COMMAND``
(a :class:`~trackstab_exact.cli.common.Command`: its name, the API function it calls, its
aliases) and ``register(subparsers)``, which adds the subparser and sets
``func=handler(args) -> int``.  A subcommand is named with the API's word for what it computes
(``critical-velocities`` calls ``ts.critical_velocities``, ``mass-critical-velocity`` calls
``ts.mass_critical_velocity``, ``d-decomposition`` calls ``ts.d_decomposition``); the aliases
``resonances``, ``critical``, ``stability`` and ``instability`` answer like these commands.
The CLI uses only the public API (``trackstab_exact``'s top-level names).

Every error is one line on stderr, ``trackstab COMMAND: error: …``, naming the options: exit
code 2 for the arguments (an option given twice, two options of which one would be dropped, an
option without effect, a value out of range, an output file that cannot be written), 1 for what
the library could not do (an incomplete search, a missing extra; ``TRACKSTAB_TRACEBACK=1`` shows
the traceback instead), 130 when interrupted (Ctrl-C).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings

from trackstab_exact.version import __version__
from trackstab_exact.cli.common import Parser, check_output_paths, cli_message, library_error_text, one_line

# subcommand modules, in the order shown by --help
SUBCOMMAND_MODULES = [
    "critical_velocities",
    "flexibility",
    "d_decomposition",
    "timeseries",
    "instability_lines",
    "mass_critical_velocity",
    "reproduce",
    "atlas",
]


def commands() -> list:
    """The :class:`~trackstab_exact.cli.common.Command` of every subcommand, in --help order.

    >>> [(c.name, c.aliases) for c in commands() if c.aliases][:2]
    [('critical-velocities', ('resonances',)), ('d-decomposition', ('stability',))]
    """
    return [importlib.import_module(f"trackstab_exact.cli.{name}").COMMAND for name in SUBCOMMAND_MODULES]


def build_parser() -> argparse.ArgumentParser:
    ap = Parser(
        prog="trackstab",
        description="Stability of a mass moving on a beam on a three-layer viscoelastic foundation "
                    "(Dimitrovová & Mazilu, Materials 2024).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="Examples:\n  trackstab critical-velocities --preset case1 --digits 30\n"
               "  trackstab mass-critical-velocity --preset case4 --damping 1e-6 --eta-M 60\n"
               "  trackstab d-decomposition --preset case3 --damping 0.01 --alpha 0.46369 --eta-M 60\n"
               "Aliases: resonances = critical-velocities, critical = "
               "mass-critical-velocity,\n  stability = d-decomposition, instability = instability-lines.\n",
    )
    ap.add_argument("--version", action="version", version=f"trackstab_exact {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(f"trackstab_exact.cli.{name}").register(sub)
    return ap


def main(argv=None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    if not getattr(args, "func", None):
        ap.print_help()
        return 2
    from trackstab_exact.progress import progress_default

    def show(message, category, filename, lineno, file=None, line=None):
        print(f"trackstab {args.command}: warning: {cli_message(str(message), None, _vehicle_si(args))}",
              file=sys.stderr)

    try:
        check_output_paths(args)
        with warnings.catch_warnings(), progress_default(True):
            warnings.showwarning = show
            return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print(f"trackstab {args.command}: interrupted", file=sys.stderr)
        return 130
    except ValueError as e:
        message = cli_message(str(e), getattr(args, "_scaling", None), _vehicle_si(args))
        print(f"trackstab {args.command}: error: {one_line(message)}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader (e.g. `| head`) stopped reading: stop quietly
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except OSError as e:
        where = f": {e.filename}" if getattr(e, "filename", None) else ""
        print(f"trackstab {args.command}: error: {one_line(str(e.strerror or e))}{where}", file=sys.stderr)
        return 2
    except (RuntimeError, ArithmeticError, ImportError, MemoryError) as e:  # the library's errors: one line
        import os

        if os.environ.get("TRACKSTAB_TRACEBACK"):  # (the traceback, for a bug report)
            raise
        print(f"trackstab {args.command}: error: {library_error_text(e, args)}", file=sys.stderr)
        return 1


def _vehicle_si(args):
    """None without the two-mass oscillator, else whether it came in SI units (for the messages)."""
    return getattr(args, "_vehicle_si", None)


if __name__ == "__main__":
    sys.exit(main())

"""Compatibility shim: the exact number conversions live in :mod:`trackstab_exact.core.numbers`,
the digits→bits rule in :mod:`trackstab_exact.core.precision`.

Kept until every importer (instability, flexibility, level_crossing, steady, green, atlas, cli and
the generated polynomials) imports the core modules itself.
"""

from trackstab_exact.core.numbers import *  # noqa: F401,F403
from trackstab_exact.core.numbers import __all__, _fraction_to_arb  # noqa: F401
from trackstab_exact.core.precision import bits_for_digits  # noqa: F401

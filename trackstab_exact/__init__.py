"""trackstab_exact — stability of a mass moving on a beam on a three-layer viscoelastic foundation.

Reference: Z. Dimitrovová, T. Mazilu, *Materials* 2024, 17, 279.  Data flow is one-way:
parameters (:mod:`~trackstab_exact.params`) → generated polynomials
(:mod:`~trackstab_exact._generated`) → numerics → results → plots / CLI.
"""

from trackstab_exact.api import *  # noqa: F401,F403  (every stage's public name)
from trackstab_exact.api import __all__ as _api_names
from trackstab_exact.figures import available_figures, reproduce_all, reproduce_figure
from trackstab_exact.parameter_atlas import (AtlasIncompleteError, AtlasStoreError, atlas, linear_axis, log_axis, open_atlas,
                                   table2_axis)
from trackstab_exact.version import __version__

__all__ = [*_api_names, "__version__",
           "available_figures", "reproduce_all", "reproduce_figure",
           "atlas", "linear_axis", "log_axis", "table2_axis", "open_atlas", "AtlasStoreError", "AtlasIncompleteError"]

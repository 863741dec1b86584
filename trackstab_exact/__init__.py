"""trackstab_exact — stability of a mass moving on a beam on a three-layer viscoelastic foundation.

Reference: Z. Dimitrovová, T. Mazilu, *Materials* 2024, 17, 279.  Data flow is one-way:
parameters (:mod:`~trackstab_exact.params`) → generated polynomials
(:mod:`~trackstab_exact._generated`) → numerics → results → plots / CLI.

The public names are imported from their stage on first use (PEP 562; the stages' names through
:mod:`~trackstab_exact.api`), so that ``import trackstab_exact`` costs a few milliseconds and a
call loads only the stages it runs (a fresh process that computes one critical velocity does not
import the Green's-function, steady-state, atlas or figure code).  ``ts.params`` and the other
stages are the subpackages themselves, imported as usual.

>>> import trackstab_exact as ts
>>> ts.TrackParams is ts.params.TrackParams
True
"""

from __future__ import annotations

import importlib
import importlib.util

from trackstab_exact import api
from trackstab_exact.version import __version__

#: the public names above the stages: module (relative to the package) → the names it provides
SOURCES = {
    ".figures": ("available_figures", "reproduce_all", "reproduce_figure"),
    ".parameter_atlas": ("AtlasIncompleteError", "AtlasStoreError", "atlas", "linear_axis", "log_axis",
            "open_atlas", "table2_axis"),
}

#: public name → its module (the stages' names through api)
_WHERE = {**{name: ".api" for name in api.__all__}, **{name: mod for mod, names in SOURCES.items() for name in names}}

def _public_names() -> list:
    """``api.__all__`` with the figures' names before ``format_table``, the version after it and
    the atlas's names at the end (one list of the stages' names: api's)."""
    names = list(api.__all__)
    at = names.index("format_table")
    names[at:at] = [*SOURCES[".figures"]]
    names.insert(names.index("format_table") + 1, "__version__")
    return names + [*SOURCES[".parameter_atlas"]]


__all__ = _public_names()


def __getattr__(name: str):
    """A public name, imported from its stage at its first use (then bound here)."""
    if name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name], __name__), name)
    elif not name.startswith("__") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f"{__name__}.{name}")  # a stage: ts.green, ts.params, …
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))

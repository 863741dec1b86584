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

__all__ = [
    "clear_caches",
    "process_caches",
    "cached_call",
    "set_progress_default",
    "progress_default",
    "available_figures",
    "reproduce_all",
    "reproduce_figure",
    "format_table",
    "__version__",
    "GaussianRational",
    "PRESETS",
    "PhysicalScaling",
    "TABLE2_RANGES",
    "TrackParams",
    "RigidMass",
    "TwoMassOscillator",
    "as_vehicle",
    "BucklingError",
    "buckling_load",
    "AccuracyWarning",
    "flexibility",
    "flexibility_point",
    "flexibility_box",
    "FlexibilityPoint",
    "residue_integral",
    "PoleOnRealAxisError",
    "polynomials",
    "critical_velocities",
    "modal_critical_velocities",
    "Resonance",
    "ResonanceTable",
    "ResonanceCountError",
    "DegenerateResonanceError",
    "dispersion_branches",
    "alpha_branches",
    "resonance_agreement",
    "static_stability_limit_ok",
    "d_decomposition",
    "DDecomposition",
    "z_function",
    "green_sum",
    "green_flexibility",
    "characteristic_root",
    "contact_growth_rates",
    "GrowthRateTable",
    "green_stability_limit",
    "green_kernel",
    "GreenKernel",
    "green_time_series",
    "GreenTimeSeries",
    "sam_time_series",
    "sam_transform",
    "sam_convergence",
    "SamConvergence",
    "instability_points",
    "InstabilityPoints",
    "InstabilityPoint",
    "instability_lines",
    "InstabilityLines",
    "InstabilityBranch",
    "stability",
    "OnStabilityBoundary",
    "mass_critical_velocity",
    "MassCriticalVelocity",
    "unstable_intervals",
    "UnstableIntervals",
    "IncompleteResultError",
    "UnresolvedPiece",
    "certify_level_crossing",
    "LevelCrossing",
    "CrossingNotCertified",
    "UnstableInterval",
    "classify",
    "Classification",
    "branch_points",
    "singular_frequencies",
    "steady_deflection",
    "steady_shape",
    "SteadyShape",
    "winkler_steady_deflection",
    "parametric_sweep",
    "SteadySweep",
    "pseudocritical_velocities",
    "PseudocriticalVelocity",
    "PseudocriticalAnalysis",
    "pseudocritical_candidates",
    "PseudocriticalCandidate",
    "finite_beam_modes",
    "FiniteBeamModes",
    "finite_beam_response",
    "FiniteBeamResponse",
    "finite_beam_field",
    "atlas",
    "linear_axis",
    "log_axis",
    "table2_axis",
    "open_atlas",
    "AtlasStoreError",
    "AtlasIncompleteError",
]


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

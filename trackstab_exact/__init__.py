"""trackstab_exact — stability of a mass moving on a beam on a three-layer viscoelastic foundation.

Reference: Z. Dimitrovová, T. Mazilu, *Materials* 2024, 17, 279.  Data flow is one-way:
parameters (:mod:`~trackstab_exact.params`) → generated polynomials
(:mod:`~trackstab_exact._generated`) → numerics → results → plots / CLI.

The public names are imported from their stage on first use (PEP 562), so that
``import trackstab_exact`` costs a few milliseconds and a call loads only the stages it runs
(a fresh process that computes one critical velocity does not import the Green's-function,
steady-state, atlas or figure code).  ``ts.params`` and the other stages are the subpackages
themselves, imported as usual.

>>> import trackstab_exact as ts
>>> ts.TrackParams is ts.params.TrackParams
True
"""

from __future__ import annotations

import importlib
import importlib.util

__version__ = "0.1.0"

#: where each public name lives: module (relative to the package) → the names it provides
_SOURCES = {
    ".core.numbers": ("GaussianRational",),
    ".cache": ("cached_call",),
    ".progress": ("progress_default", "set_progress_default"),
    ".figures": ("available_figures", "reproduce_all", "reproduce_figure"),
    ".results": ("format_table",),
    ".params": ("PRESETS", "TABLE2_RANGES", "PhysicalScaling", "TrackParams"),
    ".guards": ("AccuracyWarning", "BucklingError", "buckling_load"),
    ".vehicles": ("RigidMass", "TwoMassOscillator", "as_vehicle"),
    ".equivalent_flexibility": ("FlexibilityPoint", "PoleOnRealAxisError", "flexibility", "flexibility_box",
                                "flexibility_point", "residue_integral"),
    ".resonance": ("DegenerateResonanceError", "Resonance", "ResonanceCountError", "ResonanceTable",
                   "alpha_branches", "critical_velocities", "dispersion_branches",
                   "modal_critical_velocities", "resonance_agreement", "static_stability_limit_ok"),
    ".green": ("DDecomposition", "GreenKernel", "GreenTimeSeries", "GrowthRateTable", "characteristic_root",
               "contact_growth_rates", "d_decomposition", "green_flexibility", "green_kernel",
               "green_stability_limit", "green_sum", "green_time_series", "z_function"),
    ".instability": ("Classification", "IncompleteResultError", "InstabilityBranch", "InstabilityLines",
                     "InstabilityPoint", "InstabilityPoints", "MassCriticalVelocity", "OnStabilityBoundary",
                     "UnresolvedPiece", "UnstableInterval", "UnstableIntervals", "branch_points", "classify",
                     "instability_lines", "instability_points", "mass_critical_velocity",
                     "singular_frequencies", "stability", "unstable_intervals"),
    ".instability.level_crossing": ("CrossingNotCertified", "LevelCrossing", "certify_level_crossing"),
    ".timeseries": ("SamConvergence", "sam_convergence", "sam_time_series", "sam_transform"),
    ".steady": ("PseudocriticalAnalysis", "PseudocriticalCandidate", "PseudocriticalVelocity", "SteadyShape",
                "SteadySweep", "parametric_sweep", "pseudocritical_candidates", "pseudocritical_velocities",
                "steady_deflection", "steady_shape", "winkler_steady_deflection"),
    ".finite_beam": ("FiniteBeamModes", "FiniteBeamResponse", "finite_beam_field", "finite_beam_modes",
                     "finite_beam_response"),
    ".parameter_atlas": ("AtlasIncompleteError", "AtlasStoreError", "atlas", "linear_axis", "log_axis",
                         "open_atlas", "table2_axis"),
}

#: public name → its module (``polynomials`` is the generated-polynomials package itself)
_WHERE = {name: mod for mod, names in _SOURCES.items() for name in names}
_MODULES = {"polynomials": "._generated"}

__all__ = [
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
    if name in _MODULES:
        value = importlib.import_module(_MODULES[name], __name__)
    elif name in _WHERE:
        value = getattr(importlib.import_module(_WHERE[name], __name__), name)
    elif not name.startswith("__") and importlib.util.find_spec(f"{__name__}.{name}") is not None:
        value = importlib.import_module(f"{__name__}.{name}")  # a stage: ts.green, ts.params, …
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))

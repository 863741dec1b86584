"""The library's public names below the atlas, the figures and the command line: the stages'
functions and results (:mod:`trackstab_exact` re-exports every one of them).

The plotting and figure modules read the stages through this module (``from trackstab_exact
import api as ts``), never through the package top, which re-exports them: so the imports run one
way (docs/architecture.md, the layer table).  Each name is imported from its stage at its first
use (PEP 562): a process that computes one critical velocity loads only the stages it runs.

>>> from trackstab_exact import api
>>> api.TrackParams.preset("case1").mu_s
Fraction(6, 1)
"""

from __future__ import annotations

import importlib

#: where each public name lives: module (relative to the package) → the names it provides
SOURCES = {
    ".core.caches": ("clear_caches", "process_caches"),
    ".core.numbers": ("GaussianRational",),
    ".cache": ("cached_call",),
    ".progress": ("progress_default", "set_progress_default"),
    ".results": ("format_table",),
    ".params": ("PRESETS", "TABLE2_RANGES", "PhysicalScaling", "TrackParams"),
    ".guards": ("AccuracyWarning", "BucklingError", "buckling_load"),
    ".vehicles": ("RigidMass", "TwoMassOscillator", "as_vehicle"),
    ".equivalent_flexibility": ("FlexibilityPoint", "PoleOnRealAxisError", "flexibility", "flexibility_box",
            "flexibility_point", "residue_integral"),
    ".resonance": ("DegenerateResonanceError", "Resonance", "ResonanceCountError", "ResonanceTable",
            "alpha_branches", "critical_velocities", "dispersion_branches", "modal_critical_velocities",
            "resonance_agreement", "static_stability_limit_ok"),
    ".green": ("DDecomposition", "GreenKernel", "GreenTimeSeries", "GrowthRateTable", "characteristic_root",
            "contact_growth_rates", "d_decomposition", "green_flexibility", "green_kernel",
            "green_stability_limit", "green_sum", "green_time_series", "z_function"),
    ".instability": ("Classification", "IncompleteResultError", "InstabilityBranch", "InstabilityLines",
            "InstabilityPoint", "InstabilityPoints", "MassCriticalVelocity", "OnStabilityBoundary",
            "UnresolvedPiece", "UnstableInterval", "UnstableIntervals", "branch_points", "classify",
            "instability_lines", "instability_points", "mass_critical_velocity", "singular_frequencies",
            "stability", "unstable_intervals"),
    ".instability.level_crossing": ("CrossingNotCertified", "LevelCrossing", "certify_level_crossing"),
    ".timeseries": ("SamConvergence", "sam_convergence", "sam_time_series", "sam_transform"),
    ".steady": ("PseudocriticalAnalysis", "PseudocriticalCandidate", "PseudocriticalVelocity", "SteadyShape",
            "SteadySweep", "parametric_sweep", "pseudocritical_candidates", "pseudocritical_velocities",
            "steady_deflection", "steady_shape", "winkler_steady_deflection"),
    ".finite_beam": ("FiniteBeamModes", "FiniteBeamResponse", "finite_beam_field", "finite_beam_modes",
            "finite_beam_response"),
}

#: the public names that are modules (the generated polynomials)
MODULES = {"polynomials": "._generated"}

#: public name → its module
WHERE = {name: mod for mod, names in SOURCES.items() for name in names}

__all__ = [
    "clear_caches",
    "process_caches",
    "cached_call",
    "set_progress_default",
    "progress_default",
    "format_table",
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
]


def __getattr__(name: str):
    """A public name, imported from its stage at its first use (then bound here)."""
    if name in MODULES:
        value = importlib.import_module(MODULES[name], "trackstab_exact")
    elif name in WHERE:
        value = getattr(importlib.import_module(WHERE[name], "trackstab_exact"), name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))

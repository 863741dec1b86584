"""The library's public names below the atlas, the figures and the command line: the stages'
functions and results (:mod:`trackstab_exact` re-exports every one of them).

The plotting, figure and atlas modules read the stages through this module (``from
trackstab_exact import api as ts``), never through the package top, which re-exports them: so the
imports run one way (docs/architecture.md, the layer table).
"""

from trackstab_exact import _generated as polynomials
from trackstab_exact.core.caches import clear_caches, process_caches
from trackstab_exact.core.numbers import GaussianRational
from trackstab_exact.cache import cached_call
from trackstab_exact.progress import progress_default, set_progress_default
from trackstab_exact.results import format_table
from trackstab_exact.params import PRESETS, TABLE2_RANGES, PhysicalScaling, TrackParams
from trackstab_exact.guards import AccuracyWarning, BucklingError, buckling_load
from trackstab_exact.vehicles import RigidMass, TwoMassOscillator, as_vehicle
from trackstab_exact.equivalent_flexibility import (FlexibilityPoint, PoleOnRealAxisError, flexibility, flexibility_box,
                                         flexibility_point,
                                         residue_integral)
from trackstab_exact.resonance import (DegenerateResonanceError, Resonance, ResonanceCountError, ResonanceTable,
                                       alpha_branches, critical_velocities, dispersion_branches,
                                       modal_critical_velocities, resonance_agreement, static_stability_limit_ok)
from trackstab_exact.green import (DDecomposition, GreenKernel, GreenTimeSeries, GrowthRateTable, characteristic_root,
                                   contact_growth_rates, d_decomposition, green_flexibility, green_kernel,
                                   green_stability_limit, green_sum, green_time_series, z_function)
from trackstab_exact.instability import (Classification, IncompleteResultError, InstabilityBranch, InstabilityLines,
                                         InstabilityPoint, InstabilityPoints, MassCriticalVelocity,
                                         OnStabilityBoundary, UnresolvedPiece, UnstableInterval, UnstableIntervals,
                                         branch_points, classify, instability_lines, instability_points,
                                         mass_critical_velocity, singular_frequencies, stability, unstable_intervals)
from trackstab_exact.instability.level_crossing import CrossingNotCertified, LevelCrossing, certify_level_crossing
from trackstab_exact.timeseries import SamConvergence, sam_convergence, sam_time_series, sam_transform
from trackstab_exact.steady import (PseudocriticalAnalysis, PseudocriticalCandidate, PseudocriticalVelocity,
                                    SteadyShape, SteadySweep, parametric_sweep, pseudocritical_candidates,
                                    pseudocritical_velocities, steady_deflection, steady_shape,
                                    winkler_steady_deflection)
from trackstab_exact.finite_beam import (FiniteBeamModes, FiniteBeamResponse, finite_beam_field, finite_beam_modes,
                                         finite_beam_response)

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

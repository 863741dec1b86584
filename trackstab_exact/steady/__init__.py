"""Steady state under a moving force, parametric analysis and pseudocritical velocities.

Paper: Secs. 3.3 (end), 5.2, 5.3; Figs. 5, 9–12; Table 3.

The package, one job a module (data flows down the list):

================  ===============================================================================
``arguments``     argument checks of the stage (params, layer, real arrays)
``coefficients``  the generated steady polynomials d3st, d2st, nVst, nUst at α, and the
                  radiation direction ∂d3st/∂t (float and exact)
``deflection``    w̃(ξ), ũ_s(ξ), ũ_b(ξ) by residues (Eqs. 44–58), the Winkler closed form, shapes
``terms``         the deflection as a finite sum of exponentials (poles and residues per side)
``extremes``      global maximum and minimum of such a sum over a half-line and over the beam
``sweep``         the parametric analysis over α (Figs. 5, 9–12)
``candidates``    exact pseudocritical candidates: complex roots of the resonance resultant
``pseudocritical``  CV/FCV/PCV regions of a sweep and their extremes (Table 3)
================  ===============================================================================
"""

from trackstab_exact.steady.candidates import WINDOW_FACTOR, PseudocriticalCandidate, pseudocritical_candidates
from trackstab_exact.steady.deflection import SteadyShape, steady_deflection, steady_shape, winkler_steady_deflection
from trackstab_exact.steady.pseudocritical import (PseudocriticalAnalysis, PseudocriticalVelocity, SweepExtreme,
                                                   pseudocritical_velocities)
from trackstab_exact.steady.sweep import SteadySweep, parametric_sweep

__all__ = [
    "steady_deflection",
    "winkler_steady_deflection",
    "SteadyShape",
    "steady_shape",
    "SteadySweep",
    "parametric_sweep",
    "PseudocriticalVelocity",
    "PseudocriticalAnalysis",
    "SweepExtreme",
    "pseudocritical_velocities",
    "PseudocriticalCandidate",
    "pseudocritical_candidates",
    "WINDOW_FACTOR",
]

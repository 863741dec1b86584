"""Tolerances, sampling factors and the supported range of the instability analysis (one place for
every constant)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from trackstab_exact.core.precision import EPS64  # noqa: F401  (the tiers' epsilon, core/precision's)


GRID_FACTOR = 0.15


#: float-mode error level accepted while scanning (points above it go to ball arithmetic)
SCAN_RTOL = 1e-6


#: error bound of K accepted while tracing (the corrector's tolerances follow the actual bound);
#: slice crossings are re-solved at MATCH_RTOL
TRACE_RTOL = 1e-5


MATCH_RTOL = 1e-10


#: error levels of K in the Newton refinement of the zeros found by a scan: the iteration runs
#: with the first, and finishes with the second once it reaches the first's noise level
ROOT_RTOL = 1e-9


ROOT_RTOL_FINAL = 1e-10


#: error levels of K, in turn, where the argument principle meets a value of f close to 0
#: (float tiers, then ball arithmetic)
ARGUMENT_RTOL = (1e-13, 1e-25)


#: (rtol, min_tier) of K when a trace stalls: float tiers to a tighter bound, then balls only
ESCALATION = ((TRACE_RTOL, 1), (1e-10, 1), (1e-13, 3))


#: accepted steps at a raised accuracy after which the trace steps back down one level
DEESCALATE_AFTER = 25


HERMITE_EPS = 4e-3


#: the largest |Im K| (its analytic extension) on the disc of the scan's Hermite bound, in units
#: of its first-order estimate |Im K| + ρ|Im ∂K/∂q| at an interval's ends: 64 is the ratio of the
#: two for (q − m)⁴, a zero of fourth order in the middle of an interval of the grid (ρ/2 disc,
#: steps 0.15 ρ), the flattest zero a cubic Hermite interpolant does not reproduce
IM_SCALE_FACTOR = 64.0


#: damping ratios ηp, ηb, ηf supported by the instability analysis (bounded time; refused outside)
DAMPING_RANGE = (Fraction(1, 10 ** 12), Fraction(1))


#: largest velocity ratio α supported by the instability analysis
ALPHA_MAX = 20


#: mass ratios ηM (of a vehicle: its static mass) supported by the instability analysis (refused
#: outside).  Measured with mass_critical_velocity on Case 4 over the default α-range: at damping
#: 1e-6 certified in 2–12 s up to ηM = 1e20, incomplete from 1e21; at the lowest supported damping
#: 1e-12 certified at 1e12 (52 s) and 1e16 (66 s), incomplete at 1e20; Cases 1 and 3 certified at
#: 1e20.  The top keeps four decades below the first failure.  Below 1e-3 the search takes over a
#: minute (66 s at 1e-6) for a mass of a few grams per metre of rail.
ETA_M_RANGE = (Fraction(1, 10 ** 3), Fraction(10 ** 12))




VIRTUAL_W = 1e-6  # the origin as a virtual reference: v = asinh(q / 1e-6) ≈ log-scale in q


S_ALPHA = 0.01    # α-scale of the continuation metric


#: a Newton step below this (relative to the coordinate's scale) ends the corrector without one
#: more evaluation: the point is then within 1e-8 ρ of the curve in q (ρ: distance to the
#: reference branch point), far inside the 1e-5 ρ that slice matching allows
STEP_OK = 1e-8


UNRESOLVED_ENDS = ("stalled", "max_steps")


#: how many times a chunk of the mass-CV search is searched again, the slice step halved each time,
#: while what it found at or below its onset rests on a step it could not resolve
CHUNK_REFINEMENTS = 2


#: ratio of consecutive rungs of a ladder (α_c ± w·R^k); the refinement test runs with √R
LADDER_RATIO = 32.0


#: cores wider than this (in α) are not special: the seeding slices resolve them
MAX_CORE_WIDTH = 1e-2


GUARANTEE_INTERVALS = (
    "a-posteriori: the list rests on slice scans and continuation, its ends are certified; "
    "ends: Krawczyk boxes of π − 2ηM q²K(0, q; α) = 0 (ball arithmetic); N: branch formula on the "
    "traced lines = argument principle at each interval's midpoint = sum of the certified "
    "crossing directions; completeness: complete scans on the slices (seeding grid, ladders down "
    "to the cores of singular-frequency crossings, near-miss slices) joined by continuation — "
    "no proof between slices")


ASYMPTOTIC_TOP = ("q->0", "eta_M_max", "K->0")

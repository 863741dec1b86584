"""Instability lines and the critical velocity of a moving mass (Secs. 3.2, 5.2–5.4).

The mass-induced frequencies q_M are the roots of the characteristic equation (Eqs. 38, 41–43)

    f(q) = π − 2 ηM q² K(0, q) = 0,

K the equivalent flexibility (Eq. 37, :func:`trackstab_exact.equivalent_flexibility.flexibility`); the motion
is unstable when some q_M has Im q_M < 0 (time factor e^{iqτ}).  A root crosses the real axis
exactly where K(0, q) is real for a real q, at the mass ratio ηM = π/(2 q² K(0, q)) (Sec. 3.2).
Those points, traced over α, are the *instability lines* of Figs. 6, 7, 13–19.

Contents
--------
* :func:`instability_points` — every real q > 0 with Im K(0, q) = 0 at one α (a complete scan).
* :func:`instability_lines` — the branches in the α–ηM plane (continuation along Im K = 0).
* :func:`stability` — number of mass-induced frequencies with Im q_M < 0 (argument principle).
* :func:`mass_critical_velocity` — the lowest unstable α for a given ηM, to any number of digits,
  with every α-interval of instability.
* :func:`classify` — regular / irregular (Sec. 5.3, properties (i)–(iv)).

Vehicles: one tracer for every vehicle
--------------------------------------
Every function here takes, in place of ηM, a vehicle (:mod:`trackstab_exact.vehicles`): a
:class:`~trackstab_exact.RigidMass` on a rigid or sprung contact, or a
:class:`~trackstab_exact.TwoMassOscillator`.  Its apparent mass η_v = num/den closes the track in
π den + 2q̄² num (K + π/(2κc)) = 0; divided by den this is f = π − 2 η_ref q² Q with the effective
flexibility Q = r(q)(K + c), r = η_v/η_ref (:mod:`~trackstab_exact.instability.problem`).  Q keeps
what the text below uses of K, so the same scans, continuation, Krawczyk boxes and argument
principle run on Im Q = 0: for a rigid mass Q = K + c and the traced set is Im K = 0 (shared with
the rigid contact; a spring moves the levels to 1/ηc = 1/ηM + q²/κc,
:mod:`~trackstab_exact.instability.contact`); for an oscillator with a damped suspension Im Q = 0
is its own set, with the body's resonance as one more singular point.  Below, K stands for Q.

Completeness of the scan at fixed α (why no crossing is missed)
---------------------------------------------------------------
K(0, ·) restricted to real q is the restriction of a function analytic off the points where two
p-poles of d2/d3 collide, i.e. off the zeros q_b of the discriminant Disc_p d3(p; q, α) (a p-pole
crossing the real p-axis only happens at Im q > 0 for a damped model and does not affect the
analytic continuation from the real axis).  The scan therefore:

1. computes every zero of the *undamped* discriminant exactly (python-flint, a polynomial of
   degree ≈ 38 in q) and moves each to its damped position by Newton on d3 = ∂d3/∂p = 0 in (p, q);
   with damping η the near-real ones sit at distance ≈ η from the real axis — these are the
   singular frequencies where K varies on a scale η;
2. samples q from 0 (Im K(0, 0) = 0 by the symmetry K(0, −q) = conj K(0, q), so the scan works with
   g(q) = Im K(0, q)/q, which is analytic at 0 with g(0) = Im ∂K/∂q(0, 0)) with steps
   h ≤ c·ρ(q), ρ(q) the distance to the nearest q_b (c = ``grid_factor``, 0.15);
3. on every interval uses the cubic Hermite interpolant of g (values and analytic ∂K/∂q): g is
   h/q with h = (K(q) − conj K(conj q))/2i analytic (Im K on the real axis), and by the Cauchy
   estimate on a disc of radius ≈ ρ/2 the interpolant's error is below ≈ c⁴·M, M the largest
   |h| there — estimated at the ends by 64·(|Im K| + ρ|Im ∂K/∂q|) (64: a zero of fourth order
   between the ends) plus the float error, and never above |K| + ρ|∂K/∂q| (|h| ≤ |K| on the
   disc); at damping η, where Im K is of order η·K, the first is the smaller; an interval with
   no sign change but whose interpolant comes within that bound of zero is bisected until a
   pair of roots is resolved or excluded;
4. signs of Im K that the float path cannot decide (|Im K| below its error estimate) are
   decided in ball arithmetic;
5. above q_max = max(4 max |q_b|, 2) the flexibility tends to the free-beam value
   K ≈ −(π/2)(1 + i)(2q)^(−3/2) (phase −3π/4): the scan checks on a tail grid up to 30 q_max that
   |K/K_beam − 1| < 1/2 (so Im K < 0, no crossing) and extends q_max if not.
Below any q the value ηM = π/(2q²K) is large for small q, but the scan starts at q = 0 anyway, so
points with huge ηM are found too.

Branches (continuation)
-----------------------
The curve g(α, q) = 0 is traced by pseudo-arclength continuation in coordinates adapted to the
nearest near-real branch point q_b(α) (tracked in α by Newton):  v = asinh((q − Re q_b)/|Im q_b|),
so a branch that runs at a distance 1e-8 from a singular frequency at damping 1e-10 is as smooth in
(α, v) as one far from it.  Derivatives are analytic (∂K/∂q, ∂K/∂α from the residues).  Seeds
come from complete slice scans on an α grid; every slice point must lie on a traced branch, and
near-misses (an extremum of g in q close to zero compared with |∂g/∂α|·Δα) add slices, so closed
branches born between slices are found.

Low damping: cores of crossings, error-bounded values, no bridging
-----------------------------------------------------------------
Where two singular frequencies cross (and where one reaches q = 0, a CV) the zero set of Im K
has structure on the scale of the damping in both α and q: at η = 1e-10 the instability line
of Case 1 folds twice within 1e-12 of the crossing at α ≈ 0.151650023 and dips to ηM ≈ 16
there — an interval of instability 1.5e-8 wide for ηM = 60.  Three things resolve it:

1. *Ladders of slices.*  Every such crossing is predicted from the branch points of the seeding
   slices and refined by Newton on the tracked branch points (:func:`_special_points`); its core
   width w = |Im q_b| / |Re(q_b1' − q_b2')| sets extra complete slices at α_c ± w·R^k (R = ``LADDER_RATIO``, 32), from the
   core out to the seeding step, so a complete scan meets the structure on every scale.
2. *Error-bounded values of K.*  The continuation evaluates K, ∂K/∂q, ∂K/∂α with
   :func:`~trackstab_exact.equivalent_flexibility.flexibility_point` (float64 with a real a-posteriori bound,
   else double-double, else ball arithmetic); the corrector's tolerances follow that bound and the
   resolution of the float coordinates (next to a core K changes by ~1e-6 per ulp of α; one ulp
   of q counts in both coordinates).  A
   trace that stalls is retried with tighter bounds, then with ball arithmetic only
   (``ESCALATION``).
3. *No bridging.*  A trace that still cannot continue ends "stalled"; the end is reported in
   :attr:`InstabilityLines.unresolved` and the lines are not ``complete``.  Results built on
   them say so (``complete`` / ``checked``) or, when asked to be strict, raise
   :class:`IncompleteResultError`.

The ends of intervals of instability are proved by :mod:`trackstab_exact.instability.level_crossing`
(Krawczyk in (α, q) with ball values of K and its Jacobian over the box); the count N on each
interval is the branch formula, checked by the argument principle and by the certified
direction of each crossing.  What is *not* proved is the absence of a component of Im K = 0
that meets no slice: between slices completeness rests on the continuation, the ladders and the
near-miss slices, and is tested by refinement (half the slice step and half the grid factor
give the same answer).

Supported range (bounded time): damping ratios in [1e-12, 1] (``DAMPING_RANGE``) and α ≤ 20
(``ALPHA_MAX``); outside it every public function of this module refuses at once.

Sign convention of the branch count
-----------------------------------
Along the real axis f has Im f = −2ηM q² Im K and, at a crossing q_k, Re f = π(1 − ηM/ηM_k).
f(0) = π and arg f → π/4 as q → +∞ (free beam); with f(−q) = conj f(q) the argument principle on
the lower half plane gives N = −2 w, w the winding of f(q), q ∈ [0, ∞), around 0 counted at the
crossings of the negative real axis.  Those are the crossings with 0 < ηM_k < ηM and each adds
sign(d Im K/dq) to w, so

    N = 2 Σ_{0 < ηM_k < ηM} −sign(d Im K/dq)(q_k)       (checked against the argument principle).
"""

from __future__ import annotations

from .points import InstabilityPoint, InstabilityPoints, instability_points
from .lines import InstabilityBranch, InstabilityLines, UnresolvedPiece, instability_lines
from .argument import OnStabilityBoundary, stability
from .critical import MassCriticalVelocity, mass_critical_velocity
from .intervals import UnstableInterval, UnstableIntervals, unstable_intervals
from trackstab_exact.errors import IncompleteResultError
from .classify import Classification, classify
from .branch_points import branch_points, singular_frequencies
from .level_crossing import CrossingNotCertified, LevelCrossing, certify_level_crossing
from .settings import ALPHA_MAX, DAMPING_RANGE, GRID_FACTOR, LADDER_RATIO

__all__ = [
    "InstabilityPoint",
    "InstabilityPoints",
    "instability_points",
    "InstabilityBranch",
    "InstabilityLines",
    "UnresolvedPiece",
    "instability_lines",
    "OnStabilityBoundary",
    "stability",
    "MassCriticalVelocity",
    "mass_critical_velocity",
    "UnstableInterval",
    "UnstableIntervals",
    "unstable_intervals",
    "IncompleteResultError",
    "Classification",
    "classify",
    "branch_points",
    "singular_frequencies",
    "CrossingNotCertified",
    "LevelCrossing",
    "certify_level_crossing",
    "ALPHA_MAX",
    "DAMPING_RANGE",
    "GRID_FACTOR",
    "LADDER_RATIO",
]

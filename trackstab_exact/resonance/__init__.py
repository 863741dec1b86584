"""Critical velocities of a moving force, exactly (Sec. 3.3), and the finite-beam modal picture (Sec. 3.4).

Modules: :mod:`.algebra` (exact polynomials in p̄ over ℚ[ᾱ]), :mod:`.system` (the resultant and
where each double root comes from), :mod:`.exact` (the certified route), :mod:`.modal` (the
modal route and the dispersion branches), :mod:`.table` (results, the structure check, the
comparison of two tables).

A moving constant force resonates when the undamped steady-state determinant
``d3st(p; α)`` (Eqs. 50–57 with ηp = ηb = ηf = 0) has a double real root ``p > 0``.
Undamped, ``d3st`` is a polynomial ``F(p̄, ᾱ)`` with rational coefficients in
``p̄ = p²`` (degree 4) and ``ᾱ = α²`` (degree 3) — the generated table ``F_undamped`` —
and ``d3st(p; α) = det(S(p) − α²p² M)`` with the finite-beam matrices of Eq. 67.  Two
independent routes compute the resonant pairs ``(α, p)``:

Exact route (:func:`critical_velocities`)
    Eliminate ``p̄`` from ``F = ∂F/∂p̄ = 0`` with an exact resultant (python-flint), factor it
    over ℤ, drop what does not belong to a finite double root, isolate the positive real
    roots ``ᾱ`` with certified enclosures (Arb), recover ``p̄`` from the last polynomial of a
    pseudo-remainder sequence (exact coefficients, ball evaluation), keep ``p̄ > 0`` and
    raise the working precision until every number is certified to the requested digits and
    all enclosures are disjoint.  Kind and branch come from the modal picture evaluated at
    the certified point (below).

Modal route (:func:`modal_critical_velocities`)
    The three dispersion branches ``ϖ_k(p)²`` are the roots of the cubic ``det(S(p) − ϖ²M)``
    (Eq. 68, generated ``modal_cubic``); ``α_k(p) = ϖ_k(p)/p``; the stationary points of
    ``α_k`` over ``p > 0`` are found by a float scan and refined in mpmath; local minima are
    critical velocities (CV), local maxima false critical velocities (FCV).  It shares no
    algebra with the exact route beyond the generated coefficients, so the tests use it as
    the cross-check.

How the count 1, 3, 5 arises
----------------------------
Write ``E(p, λ) = det(S(p) − λM) = e3 Π_k (λ − λ_k(p))`` with ``e3 = −4 μs μb < 0``.

1. *Three positive, distinct branches.*  ``S(p)`` becomes a symmetric tridiagonal (Jacobi)
   matrix after dividing its first row by 4, with the non-zero off-diagonals ``−κp, −κb``;
   so the three roots ``λ_1(p) < λ_2(p) < λ_3(p)`` are real and always distinct: the branches
   never cross.  At ``p = 0`` the quadratic form is ``κp(w−v)² + κb(v−u)² + u²`` > 0, so
   all ``λ_k(0) > 0``.  They stay positive for every ``p`` iff ``det S(p) = E(p, 0)`` has no
   root ``p > 0`` ("statically stable"; with an axial compression ``ηN`` above the buckling
   limit a band of ``p`` has ``λ_1 < 0`` and the moving-force problem is meaningless —
   :func:`critical_velocities` raises ``ValueError`` then).
2. *Ends of the branches.*  As ``p → 0`` every ``α_k = ϖ_k/p → ∞``.  As ``p → ∞`` the beam
   branch ``ϖ_3 ≈ p²/2`` so ``α_3 → ∞``; the sleeper branch tends to a constant so its
   ``α → 0``; the ballast branch tends to a constant too (``ηs = 0``, ``α → 0``) or grows like
   ``√(ηs/μb) p`` with ``α² = ηs/μb + (κb + 1)/(μb p²) + …`` (``ηs > 0``), i.e. ``α`` decreases
   to ``α∞ = √(ηs/μb)`` from above.  Hence (generic, simple stationary points) branch 3
   has an odd number of stationary points, branches 1 and 2 an even number, and on every
   branch they alternate min, max, min, … in increasing ``p`` starting with a minimum.
3. *Counting roots.*  For fixed ``α`` let ``N(α)`` be the number of positive roots ``p̄`` of
   ``F(·, ᾱ)`` (intersections of the line ``ϖ = αp`` with the branches).  ``F`` has degree 4
   in ``p̄``, so ``N ≤ 4``.  ``N(0+) = 2`` (``ηs = 0``: one crossing each on branches 1, 2) or 1
   (``ηs > 0``), ``N(∞) = 4``; ``N`` jumps by +2 as ``α`` passes a local minimum of some
   ``α_k`` (a CV), by −2 at a local maximum (an FCV), and by +1 at ``α∞`` where the leading
   coefficient ``μs ᾱ (μb ᾱ − ηs)`` of ``F`` in ``p̄`` vanishes (a root passes through
   ``p̄ = ∞``).  So ``#CV = #FCV + 1`` and, because ``N`` stays within
   {1, 3} below ``α∞`` and {2, 4} above it, the kinds alternate ``CV, FCV, CV, …`` when sorted
   by ``α``: there is an odd number of resonances, 1, 3, 5, …
4. *At most five.*  The paper states the bound 5 (its Sec. 3.3 argument is for
   ``ηN = ηs = 0``).  The algebra here bounds the count only by the degree of the relevant
   factor of the resultant (10 for ``ηs = 0``, 12 for ``ηs > 0``; the two lines ``ᾱ = 0`` and
   ``μb ᾱ = ηs`` are the leading coefficient, double roots "at infinity"), and some positive
   roots ``ᾱ`` belong to double roots with ``p̄ < 0`` (no resonance).  Over ~2 000 random
   admissible parameter sets (Table 2 ranges, ηN in [−0.3, 0.3]; the benchmark's 100 and the
   hypothesis samples of the tests among them) no count other than 1, 3, 5 occurred; :func:`critical_velocities` checks the count and the alternation
   and raises :class:`ResonanceCountError` with the details if either ever fails.

Kind and branch at a certified point
------------------------------------
At a resonance ``(α, p)`` the value ``λ* = α²p²`` is one root ``λ_k(p)`` of the modal cubic;
``k`` is ``1 +`` the number of the two other roots (from the deflated quadratic, in balls)
below ``λ*``.  With ``φ(p) = α²p² − λ_k(p)``, ``d3st(p) = e3 φ(p) Π_{j≠k}(α²p² − λ_j(p))``; at
a minimum of ``α_k`` (CV) ``φ'' < 0``, so ``sign ∂²F/∂p̄² = sign d3st'' = (−1)^(3−k)`` exactly
at a CV and the opposite sign at an FCV.
"""

from __future__ import annotations


from trackstab_exact.errors import DegenerateResonanceError, ResonanceCountError
from trackstab_exact.resonance.algebra import to_fmpz_poly
from trackstab_exact.guards import static_stability_limit_ok  # the exact test of Eq. 67 (a physics guard)
from trackstab_exact.resonance.exact import critical_velocities
from trackstab_exact.resonance.modal import alpha_branches, dispersion_branches, modal_critical_velocities
from trackstab_exact.resonance.system import (DoubleRoot, FactorInfo, FieldSource, GenericSource, RationalSource,
                                              ResonanceSystem, complex_double_roots, resonance_system)
from trackstab_exact.resonance.table import (Resonance, ResonanceTable, check_resonance_structure,
                                             resonance_agreement)

__all__ = [
    "Resonance",
    "ResonanceTable",
    "ResonanceCountError",
    "DegenerateResonanceError",
    "critical_velocities",
    "modal_critical_velocities",
    "dispersion_branches",
    "alpha_branches",
    "static_stability_limit_ok",
    "resonance_agreement",
    "check_resonance_structure",
    "resonance_system",
    "ResonanceSystem",
    "FactorInfo",
    "GenericSource",
    "FieldSource",
    "RationalSource",
    "DoubleRoot",
    "complex_double_roots",
    "to_fmpz_poly",
]

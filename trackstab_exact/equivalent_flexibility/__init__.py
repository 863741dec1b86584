"""Equivalent flexibility K(ξ, q) by residues (Eqs. 34–43 of the paper).

.. math::

    K(ξ, q) = \\int_{-∞}^{∞} \\frac{d_2(p; q, α)}{d_3(p; q, α)} e^{i p ξ}\\, dp        (Eq. 37)

with d3 the determinant of the transformed system (Eq. 33) and d2 its minor without row and
column 1 (both generated symbolically, :mod:`trackstab_exact._generated`).  The Fourier
convention is ∂/∂ξ → ip, so for ξ ≥ 0 the contour closes in the **upper** half p-plane and

    K(ξ, q) = 2πi Σ_{Im p_k > 0} d2(p_k)/d3'(p_k) e^{i p_k ξ}       (ξ ≥ 0),
    K(ξ, q) = −2πi Σ_{Im p_k < 0} d2(p_k)/d3'(p_k) e^{i p_k ξ}      (ξ < 0),

the p_k being the (simple) zeros of d3.  deg d2 = deg d3 − 4 (also where the degree of d3
drops: α = 0 or μb α² = ηs), so at ξ = 0 both closures are valid and give the same value.

Exact input
-----------
The coefficients of d3, d2 and of their q-, α- and damping-derivatives are built once per
parameter set as exact rational polynomials in (p; q, α) from the generated code (python-flint
``fmpq_mpoly``), and at fixed α as exact polynomials in q; both paths start from these.

Precision mode (``digits=int``)
-------------------------------
Returns python-flint ``acb`` balls whose radius guarantees ``digits`` significant digits.  At a
working precision (raised until everything below holds, restored afterwards):

1. the coefficients of d3 at the exact q are acb balls; the exact degree is found exactly;
2. all roots are enclosed in pairwise disjoint balls: float seeds (numpy companion eigenvalues),
   point Newton steps for the roots that matter, and Newton inclusion discs (a root lies within
   n|d3/d3'| of any point, as den'/den = Σ 1/(z − p_k); n pairwise disjoint such discs hold one
   root each — the test of Arb's acb_poly_validate_roots).  If discs overlap (clustered or badly
   seeded roots):
   python-flint ``acb_poly.roots`` isolation and a Krawczyk-certified refinement in each box;
3. each ball's side of the real axis is decided (else more precision; a real polynomial's
   straddling ball is proved real, then the radiation rule or :class:`PoleOnRealAxisError`);
4. the residues d2/d3' e^{ipξ} on the closing side are summed in ball arithmetic; if the sum's
   relative radius is too large (near-double poles cancel, ∝ 1/separation), the precision is
   raised by the deficit — digits are never lost silently, clustered poles just cost bits.

Float mode (default)
--------------------
Vectorized numpy over arrays of q (and α); the float64 value is accepted only where an
a-posteriori bound says its relative error is below ``rtol`` (default 1e-10).  Tiers (the
ladder of :mod:`.tiers`, which the single point and the array call both climb):

1. float64: coefficients by Horner in q from the exact tables (correctly rounded); roots by
   batched companion eigenvalues at every 64th point of the sorted q and Newton continuation
   from the neighbouring point in between (eigenvalues again where a continued root set fails
   its checks); Newton polish.  Per root: error bound err = (|d3(p)| + 2nε Σ c̄_j|p|^j)/|d3'(p)|,
   side decided only if |Im p| ≥ 4 err, separation ≥ 50 err; per point: the residue terms'
   linearized errors and the cancellation Σ|terms|/|Σ|.  For rows that fail, the same in the
   variable x = p − q/α (the poles that cluster around s = q − αp = 0 are ill-conditioned in
   powers of p and well-conditioned in x), the better basis chosen per root;
2. numpy longdouble (64-bit mantissa on x86) for the rows still failing, seeded by their
   float64 roots;
3. precision mode at ``fallback_digits`` = digits(rtol) + 3.

So a float result is never silently wrong; ``return_info=True`` tells which tier produced each
point and the estimates (:class:`FlexibilityInfo`), ``FLEXIBILITY_STATS`` counts them.  Float
mode reads float α, q as their exact binary values (the fallback evaluates at those); with
damping η, K varies on a q-scale ~η, so the float input itself limits the meaningful digits to
about ε|q|/η (the result is still K at the binary q to ``rtol``).

Identities (tested in ``tests/equivalent_flexibility/test_flexibility.py``)
----------------------------------------------------
* K(0, −q) = conj K(0, q) for real q (d3(−p̄; −q) = conj d3(p; q)).
* q = 0 is the steady state: 4 ηC K(0, 0)/π is the deflection under the moving force; for α → 0,
  no damping, ηs = 0 it equals κ_eff^(−3/4), 1/κ_eff = 1/κp + 1/κb + 1.
* K(0, q) → 0 for |q| → ∞ (like |q|^(−3/2) for the beam term).

Radiation limit
---------------
With ``radiation=True`` a pole on the real axis (undamped model, or damping too small to decide
the side within the enclosure) is assigned to the half plane it moves to under a small positive
increase of the damping: the sign of Im dp/dη, dp/dη = −(∂d3/∂η)/(∂d3/∂p), with all three damping
ratios scaled by η (for an undamped model: ηp = ηb = ηf = η).  ∂d3/∂η is an exact polynomial
(derivative of the generated d3 along the damping direction).
"""

from __future__ import annotations

from .api import flexibility, residue_integral
from .point import flexibility_point
from .ball import flexibility_box
from .values import FLEXIBILITY_STATS, FlexibilityInfo, FlexibilityPoint, FlexibilityValues
from trackstab_exact.errors import PoleOnRealAxisError
from trackstab_exact.core.precision import workprec as working_precision

__all__ = [
    "flexibility",
    "residue_integral",
    "flexibility_point",
    "flexibility_box",
    "FLEXIBILITY_STATS",
    "FlexibilityInfo",
    "FlexibilityPoint",
    "FlexibilityValues",
    "PoleOnRealAxisError",
    "working_precision",
]

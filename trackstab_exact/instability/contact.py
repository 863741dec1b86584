"""The contact between the mass and the rail in the instability analysis: rigid, or a linear
spring κc that adds the constant compliance π/(2κc) to K in the characteristic equation.

With a contact spring (Eqs. 103–107 with the contact law of errata entry 1, bilateral and
linearized) the mass, the spring and the beam under the contact force F give
W̃ = (4/π) K F, Z̃ − W̃ = 2F/κc, −(ηM/2) q² Z̃ = −F, so that

    f(q) = π − 2 ηM q² (K(0, q) + π/(2κc)) = 0.

The track's flexibility K is unchanged; the spring's compliance c = π/(2κc) is real and
positive.  So the traced set Im K = 0 is the same as for the rigid contact, and a point of it
carries the level ηM = π/(2q²(K + c)), i.e. 1/ηM_c = 1/ηM_k + q²/κc with ηM_k the rigid-contact
level.  :class:`Contact` holds κc and its compliance exactly, as a float shift of K and as a
ball; ``Contact(None)`` is the rigid contact (shift 0.0: every float operation of the rigid
analysis is unchanged by it).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from fractions import Fraction
import math

import flint

from trackstab_exact.core.checks import positive
from trackstab_exact.core.numbers import fraction_to_fmpq
from trackstab_exact.vehicles.base import contact_compliance

__all__ = ["Contact", "as_contact"]


@dataclass(frozen=True)
class Contact:
    """The contact of the mass: ``kappa_c`` None (rigid) or the spring stiffness κc > 0 (exact).

    Attributes
    ----------
    kappa_c : Fraction or None
    compliance : Fraction
        1/(2κc) (0 for the rigid contact): the shift of K is π·compliance.
    """

    kappa_c: Fraction | None = None

    @property
    def rigid(self) -> bool:
        return self.kappa_c is None

    @property
    def compliance(self) -> Fraction:
        """1/(2κc), exact (0 for the rigid contact)."""
        return contact_compliance(self.kappa_c)

    @property
    def shift(self) -> float:
        """c = π/(2κc) as a float (0.0 for the rigid contact)."""
        return 0.0 if self.kappa_c is None else math.pi * float(self.compliance)

    def shift_ball(self):
        """c = π/(2κc) as an arb at the working precision (exact zero for the rigid contact)."""
        if self.kappa_c is None:
            return flint.arb(0)
        return flint.arb.pi() * flint.arb(fraction_to_fmpq(self.compliance))

    def add_ball(self, x):
        """``x`` + π/(2κc) for a ball ``x`` (``x`` itself, untouched, for the rigid contact)."""
        return x if self.kappa_c is None else x + self.shift_ball()

    def shifted_slice(self, data):
        """A slice scan's points (ηM and dηM/dα of the rigid contact) moved to this contact:
        1/ηM_c = 1/ηM + q²/κc along the same points of Im K = 0."""
        if self.kappa_c is None:
            return data
        kc = float(self.kappa_c)
        eta, deta = [], []
        for q, e, dq, de in zip(data.q, data.eta_M, data.dq_dalpha, data.deta_dalpha):
            inv = (1.0 / e if e != 0 else math.inf) + q * q / kc
            ec = 1.0 / inv if inv != 0 else math.inf
            # d(1/ηc) = −dη/η² + 2 q dq/κc
            dinv = (-de / (e * e) if math.isfinite(e) and e != 0 else 0.0) + 2 * q * dq / kc
            eta.append(ec)
            deta.append(-ec * ec * dinv if math.isfinite(ec) else math.inf)
        return replace(data, eta_M=tuple(eta), deta_dalpha=tuple(deta))


def as_contact(kappa_c) -> Contact:
    """A :class:`Contact` from ``kappa_c`` (None: rigid; a number κc > 0; a Contact as it is).

    Examples
    --------
    A rigid contact shifts nothing; a spring κc = 500 shifts K by π/(2κc):

    >>> as_contact(None).rigid, as_contact(500).kappa_c, round(as_contact(500).shift, 12)
    (True, Fraction(500, 1), 0.003141592654)
    """
    if isinstance(kappa_c, Contact):
        return kappa_c
    if kappa_c is None:
        return Contact(None)
    return Contact(positive(kappa_c, "kappa_c"))

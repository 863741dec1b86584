"""What the instability analysis traces for one vehicle: the effective flexibility Q(α, q).

A vehicle with apparent mass η_v(q̄) = num(q̄)/den(q̄) at the contact (q̄ = iq,
:mod:`trackstab_exact.vehicles`) and contact compliance c = π/(2κc) closes the track in one
equation (Eq. 38 with the vehicle):

    Φ(q) = π den(q̄) + 2 q̄² num(q̄) (K(0, q) + c) = 0.

K stays the track's property; the vehicle's receptance meets it here.  Divided by den and
written with the vehicle's static mass η_ref = η_v(0) (the sum of its masses),

    f(q) = Φ/den = π − 2 η_ref q² Q(α, q),     Q = r(q) (K(0, q; α) + c),   r = η_v/η_ref,

which is the rigid mass's characteristic function with K replaced by Q.  Q has the properties
the analysis uses of K: analytic in the lower half q-plane (den has its zeros where the body's
own motion decays, Im q > 0, for a damped suspension), Q(−q) = conj Q(q) on the real axis,
Q(0) = K(0, 0) + c, and Q → r(∞)(K_beam + c) as q → ∞ with r(∞) = η_∞/η_ref > 0 (the wheel's
share).  So the slice scans, the continuation of Im Q = 0, the level ηM = π/(2q² Re Q) of its
points, the Krawczyk test of π − 2 η_ref q² Q = 0 and the argument principle all run on Q: one
tracer for every vehicle, three problems:

* the rigid mass in rigid contact: Q = K (the evaluations pass through untouched);
* the rigid mass on a contact spring: Q = K + c.  Im Q = Im K, so the traced set and its slice
  scans are the rigid contact's; the shift is applied where levels are formed
  (:class:`~trackstab_exact.instability.contact.Contact`);
* the two-mass oscillator: r(q) is complex with a suspension damper, and the traced set
  Im Q = 0 is its own.  The zeros of den (the body's resonance on its suspension, at distance
  ηd/ηb above the real axis) are singular points of Q like the track's branch points: the scan's
  grid is refined around them.
* the oscillator without a damper: r is real on the real axis, so Im Q = 0 is Im K = 0 again
  (the rigid contact's scans) and r enters the levels, λ = π/(2q² r (K + c)).  r has real poles,
  the body's resonances q_s, where λ passes through 0: a branch that reaches one leaves the
  window there ("resonance"), and the argument principle runs on den·f, which has no pole.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from fractions import Fraction
import math

import flint
import numpy as np

from trackstab_exact.core.numbers import fraction_to_fmpq
from trackstab_exact.equivalent_flexibility import flexibility, flexibility_box, flexibility_point
from trackstab_exact.vehicles import RigidMass, as_vehicle
from trackstab_exact.vehicles.characteristic import free_beam_flexibility, poly_value_and_derivative

from .contact import Contact, as_contact

__all__ = ["TracedProblem", "problem_for", "problem_for_contact", "RIGID"]

#: smallest suspension damping ratio ζ = ηd/√(κs ηb) the oscillator's analysis accepts: below it
#: the body's resonance lies closer to the real axis than the bounded-time search resolves
SUSPENSION_DAMPING_MIN = Fraction(1, 10 ** 6)

#: largest |q| of the body's resonance the oscillator's analysis accepts: above it the scans must
#: resolve Q where K is free-beam-like and costly to evaluate (≈ 0.3 s a slice at 1e4), while the
#: vehicle differs from the rigid mass ηw + ηb by ≈ (q/q_s)² at the track's frequencies q
VEHICLE_Q_MAX = 10 ** 4


def _scaled(r, dr, G, Kq, Ka):
    """(r G, dr G + r Kq, r Ka): Q = r(q) G and its partials, G = K + c (None partials stay
    None); any number type."""
    return r * G, (None if Kq is None else dr * G + r * Kq), (None if Ka is None else r * Ka)


@dataclass(frozen=True)
class TracedProblem:
    """The effective flexibility Q = r(q)(K + c) of one vehicle (module docstring).

    Attributes
    ----------
    vehicle : RigidMass or TwoMassOscillator
    kind : {"rigid", "real", "complex"}
        "rigid": a rigid mass (r = 1); "real": an oscillator whose r is real on the real axis
        (no damper); "complex": an oscillator with a damper.  For the first two the traced set
        is Im K = 0 and the evaluations of K pass through untouched; r and c enter the levels.
    level : Fraction
        η_ref = η_v(0): the level ηM at which this vehicle's crossings lie (ηM for a rigid mass,
        ηw + ηb for the oscillator).
    shift : float
        The compliance c = π/(2κc) added to K where levels are formed (0.0 when it is inside the
        evaluated Q, "complex").
    """

    vehicle: object

    @property
    def kind(self) -> str:
        if isinstance(self.vehicle, RigidMass):
            return "rigid"
        return "real" if self.vehicle.suspension_real_on_axis else "complex"

    @property
    def passes_through(self) -> bool:
        """True when the traced set is Im K = 0 ("rigid", "real"): the evaluations of K are used
        as they are, and the contact's shift (and a real r) go into the levels."""
        return self.kind != "complex"

    @property
    def level(self) -> Fraction:
        return self.vehicle.static_mass

    @property
    def contact(self) -> Contact:
        """The vehicle's contact (for the levels and the records)."""
        return Contact(self.vehicle.kappa_c)

    @property
    def shift(self) -> float:
        return 0.0 if self.kind == "complex" else self.contact.shift

    @property
    def key(self):
        """A hashable key of what the traced set depends on (() when it is Im K = 0)."""
        if self.passes_through:
            return ()
        v = self.vehicle
        return (tuple(v.den_coeffs), tuple(v.num_coeffs), v.contact_compliance)

    def describe(self) -> str:
        return self.vehicle.describe()

    @property
    def scan_problem(self):
        """The problem whose evaluations the slice scans use: this one for "complex", else the
        rigid mass's (the traced set is Im K = 0: one cache of scans for every such vehicle)."""
        return self if self.kind == "complex" else RIGID

    # ------------------------------------------------------------------ levels on the traced set
    def real_ratio(self, q):
        """r(q) at real q for the kinds whose r is real there (1.0 for a rigid mass)."""
        if self.kind == "rigid":
            return 1.0
        return np.real(self.ratio(q)[0])

    def effective(self, q, K, Kq=None, Ka=None):
        """(E, ∂E/∂q, ∂E/∂α) with f = π − 2 η_ref q² E, from the evaluated K (and partials) at
        real q: E = K + c (rigid), r(K + c) (real r), or the evaluated Q itself (complex)."""
        if self.kind == "complex":
            return K, Kq, Ka
        G = K + self.shift
        if self.kind == "rigid":
            return G, Kq, Ka
        r, dr = self.ratio(q)
        return _scaled(np.real(r), np.real(dr), G, Kq, Ka)

    def effective_ball(self, q, K, Kq=None, Ka=None):
        """The ball twin of :meth:`effective` (q an acb ball)."""
        if self.kind == "complex":
            return K, Kq, Ka
        G = self.contact.add_ball(K)
        if self.kind == "rigid":
            return G, Kq, Ka
        return _scaled(*self._ratio_ball(q), G, Kq, Ka)

    def level_of(self, q: float, K_real: float) -> float:
        """ηM = π/(2 q² Re E) of a point of the traced set (inf where Re E = 0)."""
        E = K_real + self.shift
        if self.kind == "real":
            E = float(self.real_ratio(q)) * E
        return math.pi / (2 * q * q * E) if E != 0 else math.inf

    def inside(self, q: float, K_real: float) -> bool:
        """Re E > 0 at a point of the traced set: its level is positive."""
        E = K_real + self.shift
        if self.kind == "real":
            E = float(self.real_ratio(q)) * E
        return E > 0

    def real_factor_values(self, q):
        """(d, dd/dq, n, dn/dq) at float q (scalar or array) for kind "real": d = den(iq)/den(0)
        and n = num(iq)/(η_ref den(0)), real functions of real q (f̃ = d·f = π d − 2 η_ref q² n
        (K + c) has no pole)."""
        den, num, _c = self._coeffs()
        d0 = den[0]
        qb = 1j * np.asarray(q, dtype=float)
        D, dD = poly_value_and_derivative(den, qb)
        N, dN = poly_value_and_derivative(num, qb)
        # d/dq = i d/dq̄
        return (np.real(D) / d0, np.real(1j * dD) / d0, np.real(N) / d0, np.real(1j * dN) / d0)

    def antiresonances(self) -> list:
        """The positive real zeros of n (kind "real"): where the vehicle's apparent mass is 0."""
        if self.kind != "real":
            return []
        num = [float(c) for c in self.vehicle.num_coeffs]
        return sorted(float((-1j * z).real) for z in np.roots(num[::-1]) if (-1j * z).real > 0
                      and abs((-1j * z).imag) <= 1e-12 * abs(z))

    def resonances(self) -> list:
        """The body's resonances on the positive real axis (kind "real": r is infinite there and
        the level passes through 0), ascending."""
        if self.kind != "real":
            return []
        return sorted(float(z.real) for z in self._all_poles() if z.real > 0)

    def crosses_resonance(self, q0: float, q1: float) -> bool:
        """True when a resonance lies between q0 and q1."""
        lo, hi = min(q0, q1), max(q0, q1)
        return any(lo <= z <= hi for z in self.resonances())

    def shifted_slice(self, data):
        """A slice scan's points with the rigid-contact levels ηM moved to this problem's levels
        (same points of Im K = 0): the contact's 1/ηc = 1/ηM + q²/κc, then for a real r
        λ = ηc/r(q); the scans of "complex" problems already carry their own levels."""
        if self.kind == "complex":
            return data
        data = self.contact.shifted_slice(data)
        if self.kind == "rigid":
            return data
        eta, deta = [], []
        for q, ec, dq, dec in zip(data.q, data.eta_M, data.dq_dalpha, data.deta_dalpha):
            r, dr = (float(np.real(x)) for x in self.ratio(q))
            eta.append(ec / r)
            # dλ/dα = (dηc/dα·r − ηc·dr/dq·dq/dα)/r²
            deta.append((dec * r - ec * dr * dq) / (r * r) if math.isfinite(ec) else math.inf)
        return dataclasses.replace(data, eta_M=tuple(eta), deta_dalpha=tuple(deta))

    # ------------------------------------------------------------------ r(q) and Q
    def _coeffs(self):
        v = self.vehicle
        e = float(self.level)
        return ([float(c) for c in v.den_coeffs], [float(c) / e for c in v.num_coeffs],
                math.pi * float(v.contact_compliance))

    def ratio(self, q):
        """(r, dr/dq) at real or complex q (float): r = η_v(iq)/η_ref."""
        den, num, _c = self._coeffs()
        qb = 1j * np.asarray(q, dtype=complex) if np.ndim(q) else 1j * complex(q)
        D, dD = poly_value_and_derivative(den, qb)
        N, dN = poly_value_and_derivative(num, qb)
        return N / D, 1j * (dN * D - N * dD) / (D * D)

    def map(self, q, K, Kq=None, Ka=None):
        """(Q, ∂Q/∂q, ∂Q/∂α) from K and its partials at q (float; untouched when
        :attr:`passes_through`).  Only the given partials are mapped (None stays None)."""
        if self.passes_through:
            return K, Kq, Ka
        return _scaled(*self.ratio(q), K + self.contact.shift, Kq, Ka)

    def _ratio_ball(self, q):
        """(r, dr/dq) in ball arithmetic at an acb q (exact coefficients rounded once)."""
        v = self.vehicle
        e = flint.arb(fraction_to_fmpq(self.level))
        den = [flint.arb(fraction_to_fmpq(c)) for c in v.den_coeffs]
        num = [flint.arb(fraction_to_fmpq(c)) / e for c in v.num_coeffs]
        qb = flint.acb(0, 1) * q
        D, dD = poly_value_and_derivative(den, qb)
        N, dN = poly_value_and_derivative(num, qb)
        return N / D, flint.acb(0, 1) * (dN * D - N * dD) / (D * D)

    def map_ball(self, q, K, Kq=None, Ka=None):
        """The ball twin of :meth:`map` (q, K, … acb balls at the working precision)."""
        if self.passes_through:
            return K, Kq, Ka
        return _scaled(*self._ratio_ball(q), self.contact.add_ball(K), Kq, Ka)

    def error_factor(self, K):
        """|K|/|K + c|: the relative error of Q over that of K (1 when passing through)."""
        if self.passes_through:
            return 1.0
        c = self.contact.shift
        with np.errstate(all="ignore"):
            f = np.abs(K) / np.abs(K + c)
        return np.where(np.isfinite(f), np.maximum(f, 1.0), np.inf) if np.ndim(f) else (
            max(float(f), 1.0) if math.isfinite(f) else math.inf)

    # ------------------------------------------------------------------ evaluations of Q
    def point(self, params, af, q, **kw):
        """:func:`flexibility_point` mapped to Q (a FlexibilityPoint whose K, Kq, Ka are Q and
        its partials, its relative error bound scaled by :meth:`error_factor`)."""
        v = flexibility_point(params, af, q, **kw)
        if self.passes_through:
            return v
        Q, Qq, Qa = self.map(q, v.K, v.Kq, v.Ka)
        rel = v.rel_error * self.error_factor(v.K) + 4e-16
        return dataclasses.replace(v, K=complex(Q), Kq=complex(Qq), Ka=complex(Qa), rel_error=rel)

    def values(self, params, af, q, *, derivative, rtol, return_info=False):
        """:func:`flexibility` on a float array of q mapped to Q (derivative True or "both");
        with ``return_info`` also the relative errors, scaled as in :meth:`point`."""
        if return_info:
            vals, info = flexibility(params, af, q, derivative=derivative, rtol=rtol, return_info=True)
            rel = np.asarray(info.rel_error, dtype=float)
        else:
            vals = flexibility(params, af, q, derivative=derivative, rtol=rtol)
        if self.passes_through:
            return (vals, rel) if return_info else vals
        K = np.asarray(vals[0], dtype=complex)
        Kq = np.asarray(vals[1], dtype=complex)
        Ka = np.asarray(vals[2], dtype=complex) if derivative == "both" else None
        Q, Qq, Qa = self.map(q, K, Kq, Ka)
        out = (Q, Qq) if Ka is None else (Q, Qq, Qa)
        if return_info:
            return out, rel * self.error_factor(K) + 4e-16
        return out

    def ball(self, params, alpha, q, *, digits, derivative=None):
        """Q (and its partials) in ball arithmetic at exact (α, q), as :func:`flexibility` with
        ``digits`` and ``derivative`` (None, True or "both")."""
        vals = flexibility(params, alpha, q, digits=digits, derivative=derivative) if derivative else \
            flexibility(params, alpha, q, digits=digits)
        if self.passes_through:
            return vals
        qa = flint.acb(flint.arb(fraction_to_fmpq(Fraction(q))))
        if not derivative:
            return self.map_ball(qa, vals)[0]
        if derivative == "both":
            return self.map_ball(qa, *vals)
        return self.map_ball(qa, vals[0], vals[1])[:2]

    def box(self, params, Xa, Xq, *, prec):
        """:func:`flexibility_box` mapped to Q over the box (None where K cannot be enclosed)."""
        box = flexibility_box(params, Xa, Xq, prec=prec)
        if box is None or self.passes_through:
            return box
        return self.map_ball(Xq, *box)

    # ------------------------------------------------------------------ singular points, tail
    def _all_poles(self) -> np.ndarray:
        if self.kind == "rigid":
            return np.zeros(0, dtype=complex)
        den = [float(c) for c in self.vehicle.den_coeffs]
        qb = np.roots(den[::-1])
        return np.asarray(-1j * qb, dtype=complex)

    def poles(self) -> np.ndarray:
        """The zeros of den as points q = −i q̄ (the body's resonances) where they are singular
        points of the evaluated Q (kind "complex"), for the scan's grid and the tracer's
        references; empty when the evaluations are K's."""
        return self._all_poles() if self.kind == "complex" else np.zeros(0, dtype=complex)

    def tail_reference(self, q):
        """Q of the free beam, r(q)(K_beam(q) + c) (K_beam for a rigid mass): the scan's tail
        check compares Q with it."""
        kb = free_beam_flexibility(q)
        if self.passes_through:
            return kb
        return self.map(q, kb)[0]


#: the rigid mass in rigid contact (its level is not used where this default stands)
RIGID = TracedProblem(RigidMass(1))


def problem_for_contact(kappa_c=None) -> TracedProblem:
    """The problem of a rigid mass on the contact ``kappa_c`` (its level is not used: the lines
    and scans of a rigid mass do not depend on ηM).

    Examples
    --------
    >>> problem_for_contact().kind, float(problem_for_contact(500).contact.kappa_c)
    ('rigid', 500.0)
    """
    return RIGID if kappa_c is None else TracedProblem(RigidMass(1, kappa_c=as_contact(kappa_c).kappa_c))


def problem_for(eta_M, kappa_c=None) -> TracedProblem:
    """The traced problem of ``eta_M`` — a mass ratio (with ``kappa_c``) or a vehicle object.

    Raises
    ------
    ValueError
        For an oscillator with a damping ratio above 0 but below :data:`SUSPENSION_DAMPING_MIN`
        (its resonance within rounding of the real axis), or a resonance above
        :data:`VEHICLE_Q_MAX`.

    Examples
    --------
    >>> from trackstab_exact import TwoMassOscillator
    >>> problem_for(60).kind, problem_for(60).level
    ('rigid', Fraction(60, 1))
    >>> p = problem_for(TwoMassOscillator(30, 30, "0.5", "0.2"))
    >>> p.kind, p.level
    ('complex', Fraction(60, 1))
    """
    v = as_vehicle(eta_M, kappa_c)
    p = TracedProblem(v)
    if p.kind != "rigid":
        den = v.den_coeffs
        # den = κs + 2ηd q̄ + ηb q̄²: damping ratio ζ = ηd/√(κs ηb); none is exact (kind "real")
        zeta = float(den[1]) / (2 * math.sqrt(float(den[0]) * float(den[2])))
        if 0 < zeta < float(SUSPENSION_DAMPING_MIN):
            raise ValueError(
                f"the suspension of {v.describe()} has damping ratio ζ = {zeta:.3g} < "
                f"{float(SUSPENSION_DAMPING_MIN):g}: its resonance lies within rounding of the real "
                "q-axis — give eta_d = 0 exactly (an undamped suspension) or a larger eta_d")
        q_s = max([abs(z) for z in p._all_poles() if z.real > 0], default=0.0)  # a resonance
        if q_s > VEHICLE_Q_MAX:
            raise ValueError(
                f"the suspension resonance of {v.describe()} lies at |q| = {q_s:.3g}, above the "
                f"supported {VEHICLE_Q_MAX:g}: there the vehicle is the rigid mass ηw + ηb to within "
                "(q/q_s)² at the track's frequencies q — use RigidMass(eta_w + eta_b) (same kappa_c)")
    return p

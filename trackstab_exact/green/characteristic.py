"""Roots q_M of the characteristic equation Z_c(α, iq) = 1, the stability limit in α, growth rates.

The time factor is e^{iqτ}: Im q_M < 0 grows at the rate −Im q_M.  Everything here uses the
Green's route only (float), independent of :mod:`trackstab_exact.instability`.  A vehicle's
roots are those of Φ = π den (1 − Z_v) (:mod:`trackstab_exact.green.sums`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import ClassVar
from fractions import Fraction

import numpy as np

from trackstab_exact.core.checks import check_alpha, positive
from trackstab_exact.guards import check_params
from trackstab_exact.core.polyroots import companion_roots, horner, horner_derivs, newton_polish
from trackstab_exact.green.arguments import vehicle_argument
from trackstab_exact.green.ddecomposition import d_decomposition
from trackstab_exact.green.model import green_model
from trackstab_exact.green.sums import characteristic_from_sum
from trackstab_exact.vehicles import RigidMass
from trackstab_exact.vehicles.characteristic import poly_value
from trackstab_exact.guards import require_damped
from trackstab_exact.results import TableMixin

__all__ = ["characteristic_root", "green_stability_limit", "StabilityLimit", "contact_growth_rates",
           "GrowthRateTable", "continued_sum"]


def _right_roots(h: np.ndarray):
    """Roots of H (one row) and which of them lie right of the imaginary axis."""
    z = newton_polish(h, companion_roots(h), 6, rtol=1e-12).roots
    return z, z.real > 0


def _follow_roots(model, start: complex, shift: float, z: np.ndarray) -> np.ndarray:
    """The roots z of H at q̄ = start followed to q̄ = start + shift (adaptive steps in t ∈ [0, 1])."""
    t, dt_ = 0.0, 1.0 / 16
    while t < 1.0:
        tn = min(1.0, t + dt_)
        ht = model.h(np.array([start + tn * shift]))
        pol = newton_polish(ht, z, 30, rtol=1e-12)
        zn, conv = pol.roots, pol.converged
        dprev = np.abs(z[0][:, None] - z[0][None, :])
        np.fill_diagonal(dprev, np.inf)
        moved = np.abs(zn[0] - z[0])
        if conv.all() and np.all(moved < 0.3 * dprev.min(axis=1)):
            z, t = zn, tn
            dt_ = min(2 * dt_, 1.0 / 4)
        else:
            dt_ /= 2
            if dt_ < 1e-9:
                raise ValueError("root continuation failed (a branch point of S near the path)")
    return z


def continued_sum(params, a_ex, qbar: complex) -> complex:
    """S at one q̄ (float), continued analytically from the real q axis when Re q̄ < 0.

    For Re q̄ < 0 (Im q > 0, the stable side) the residue-defined S stops being the analytic
    continuation of S from the real axis once a root of H has crossed the imaginary λ axis;
    there the roots are followed from q̄ = i·Im q̄ along a straight path and the set that was
    'right' on the real q axis is kept.
    """
    model = green_model(params, a_ex)
    qb = np.array([complex(qbar)])
    h = model.h(qb)
    r = model.r(qb)
    if qbar.real >= 0:
        z, sel = _right_roots(h)
    else:
        start = 1j * qbar.imag
        z, sel = _right_roots(model.h(np.array([start])))
        z = _follow_roots(model, start, qbar.real, z)
    _, dH = horner_derivs(h, z)
    Rv = horner(r, z)
    return complex(np.where(sel, Rv / dH, 0).sum())


def characteristic_root(params, alpha, eta_M, q0, *, kappa_c=None, tol: float = 1e-12,
                        maxit: int = 80) -> complex:
    """A root q_M of the characteristic equation near ``q0`` (secant iteration): Z_c(α, iq) = 1
    for the rigid mass, Φ(q) = π den(q̄)(1 − Z_v(α, q̄)) = 0 for a vehicle (q̄ = iq).

    The time factor is e^{iqτ}: Im q_M < 0 grows at the rate −Im q_M.  Roots on the stable side
    (Im q_M > 0) are roots of the analytic continuation of Z from the real axis (the roots λ
    are followed, see :func:`continued_sum`).  Uses the Green's route only (float).

    Parameters
    ----------
    params : TrackParams (damped);  alpha : number > 0
    eta_M : number > 0 or Vehicle
        ηM of a rigid mass, or a vehicle (:mod:`trackstab_exact.vehicles`).  For a vehicle the
        iteration runs on the pole-free Φ/π = den − num q̄²(4S − 2c) (Eqs. 95, 98 closed with
        η_v = num/den; c = 1/(2κc)), never on 1 − Z_v, whose poles at the zeros of den are not
        roots.
    q0 : complex
        Start, e.g. the ``closest_q`` of :func:`d_decomposition`.
    kappa_c : number or None
        Contact stiffness of a rigid mass given by ηM (with a vehicle: None or its own).
    tol, maxit :
        Relative step at which the secant stops, and the cap on its iterations; a last value
        ``|Φ/(π den)| = |1 − Z_v| < 1e-9`` is accepted as a root too.

    Examples
    --------
    >>> from trackstab_exact import TrackParams, TwoMassOscillator
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> from trackstab_exact import d_decomposition, z_function
    >>> q0 = d_decomposition(P, "0.4637", 60).closest_q
    >>> q = characteristic_root(P, "0.4637", 60, q0)
    >>> q.imag < 0, bool(abs(1 - z_function(P, "0.4637", 1j * q, 60)) < 1e-10)      # growing, Z_c = 1
    (True, True)
    >>> v = TwoMassOscillator(30, 30, "0.5", "0.2")
    >>> qv = characteristic_root(P, "0.6", v, d_decomposition(P, "0.6", v).closest_q)
    >>> qv.imag < 0, bool(abs(1 - z_function(P, "0.6", 1j * qv, v)) < 1e-9)          # Z_v = 1
    (True, True)
    """
    params = check_params(params)
    require_damped(params, "characteristic_root")
    a = check_alpha(alpha)
    vehicle = vehicle_argument(eta_M, kappa_c)
    den = [float(c) for c in vehicle.den_coeffs]
    num = [float(c) for c in vehicle.num_coeffs]
    kcf = None if vehicle.kappa_c is None else float(vehicle.kappa_c)

    def F(q):
        qb = 1j * q
        D, U = characteristic_from_sum(continued_sum(params, a, qb), qb, den, num, kcf)
        return D - U

    x0 = complex(q0)
    x1 = x0 * (1 + 1e-4) + 1e-7
    f0, f1 = F(x0), F(x1)
    for _ in range(maxit):
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        x0, f0 = x1, f1
        x1, f1 = x2, F(x2)
        if abs(x1 - x0) <= tol * max(1.0, abs(x1)):
            return complex(x1)
    if abs(f1) < 1e-9 * abs(poly_value(den, 1j * x1)):
        return complex(x1)
    raise ValueError(f"characteristic_root: no convergence from q0 = {q0} (last |f| = {abs(f1):.3g})")


@dataclass(frozen=True)
class StabilityLimit(TableMixin):
    """Result of :func:`green_stability_limit`; unpacks as ``alpha, q_M = ...`` (floats).

    Attributes
    ----------
    alpha : float
        The limit (Im q_M(α) = 0), as the float the secant iteration ends on.
    q_M : complex
        The critical root there.
    alpha_err : float
        Estimated |error| of ``alpha``: the last secant step plus the noise of Im q_M (two
        root solves from different starts, plus a few ulps of q_M) over the slope
        dIm q_M/dα.  An estimate (float Green's route), not a certified bound.
    digits : int
        Significant digits of ``alpha`` that this estimate supports (what it prints).
    eta_M, kappa_c : Fraction, Fraction or None
        ηM and κc of the rigid mass; for another vehicle its static mass η_v(0) and its contact.
    vehicle : Vehicle or None
        The vehicle whose root was followed.
    """

    alpha: float
    q_M: complex
    alpha_err: float
    digits: int
    eta_M: Fraction
    kappa_c: Fraction | None = None
    vehicle: object = None

    guarantee: ClassVar[str] = ("convergence check: secant on Im q_M(α) = 0 (Green's route, float); "
                                "alpha_err and digits are an estimate, not a bound")

    table_title = "stability limit (Im q_M = 0), Green's route (float; digits estimated)"

    def __iter__(self):
        return iter((self.alpha, self.q_M))

    def __len__(self):
        return 2

    def __getitem__(self, i):
        return (self.alpha, self.q_M)[i]

    @property
    def alpha_text(self) -> str:
        """α rounded to the digits it has earned."""
        return f"{self.alpha:.{max(1, self.digits)}g}"

    def table_rows(self) -> list[dict]:
        row = {"eta_M": self.eta_M, "alpha_limit": self.alpha_text, "alpha_err": f"{self.alpha_err:.1e}",
               "digits": self.digits, "Re q_M": self.q_M.real, "Im q_M": self.q_M.imag}
        if self.kappa_c is not None:
            row = {"eta_M": self.eta_M, "kappa_c": self.kappa_c, **row}
        if self.vehicle is not None and not isinstance(self.vehicle, RigidMass):
            row = {"vehicle": self.vehicle.describe(), **row}
        return [row]


def green_stability_limit(params, eta_M, alpha_lo, alpha_hi, *, kappa_c=None,
                          tol: float = 1e-15) -> StabilityLimit:
    """The velocity ratio α in [alpha_lo, alpha_hi] where the critical root crosses the real axis.

    Secant iteration on Im q_M(α) = 0, q_M from :func:`characteristic_root` started at the
    D-decomposition's closest approach to (1, 0) at each α (at low damping q_M sits in a
    feature of Z about as wide as the damping, so it is not continued blindly in α).  Green's
    route only: a stability limit independent of the instability lines of
    :mod:`trackstab_exact.instability`.  ``alpha_lo``/``alpha_hi`` must bracket the limit
    (e.g. a stable and an unstable verdict of :func:`d_decomposition`).
    Returns a :class:`StabilityLimit`, which unpacks as (α_limit, q_M) (floats) and says how
    many digits of α_limit are earned (``alpha_err``, ``digits``; printed rounded to them).

    ``eta_M`` is ηM of a rigid mass (on the contact spring ``kappa_c``, None: rigid contact) or a
    vehicle (:mod:`trackstab_exact.vehicles`), as for :func:`d_decomposition`: the root is that
    of the vehicle's characteristic equation.

    Examples
    --------
    Between the two D-decomposition verdicts of Fig. 20, then for the mass on a contact spring
    (a softer contact: a lower limit):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> lim = green_stability_limit(P, 60, "0.46369", "0.4637")
    >>> 0.46369 < lim.alpha < 0.4637 and lim.digits >= 10
    True
    >>> soft = green_stability_limit(P, 60, "0.4630", "0.4637", kappa_c="94.25049")
    >>> soft.alpha < lim.alpha and soft.digits >= 8, soft.kappa_c
    (True, Fraction(9425049, 100000))
    """
    params = check_params(params)
    vehicle = vehicle_argument(eta_M, kappa_c)
    a0 = float(check_alpha(alpha_lo))
    a1 = float(check_alpha(alpha_hi))
    if not a0 < a1:
        raise ValueError(f"need alpha_lo < alpha_hi, got {alpha_lo!r}, {alpha_hi!r}")

    seeds = {}

    def root(a):
        seeds[a] = d_decomposition(params, a, vehicle).closest_q
        return characteristic_root(params, a, vehicle, seeds[a])

    r0, r1 = root(a0), root(a1)
    f0, f1 = r0.imag, r1.imag
    if f0 * f1 > 0:
        raise ValueError(f"Im q_M has the same sign at both ends ({f0:.3g}, {f1:.3g}): not a bracket")
    slope = abs((f1 - f0) / (a1 - a0))  # dIm q_M/dα across the bracket (for the error estimate)
    for _ in range(60):
        a2 = a1 - f1 * (a1 - a0) / (f1 - f0)
        r2 = root(a2)
        a0, f0 = a1, f1
        a1, f1, r1 = a2, r2.imag, r2
        if abs(a1 - a0) <= tol * abs(a1) or f1 == 0:
            return _limit_result(params, vehicle, a0, a1, slope, r1, seeds[a1])
    raise ValueError("green_stability_limit: no convergence")


def _limit_result(params, vehicle, a0, a1, slope, r1, seed) -> StabilityLimit:
    """The limit with its earned digits: noise of Im q_M over the slope, plus the last step."""
    r2 = characteristic_root(params, a1, vehicle, complex(seed) * (1 + 1e-6) + 1e-9j)
    noise = abs(r2.imag - r1.imag) + 4 * 2.2e-16 * abs(r1)  # two solves, plus a few ulps of q_M
    err = abs(a1 - a0) + (noise / slope if slope > 0 else math.inf)
    err = max(err, 2.2e-16 * abs(a1))
    digits = 0 if not math.isfinite(err) else max(0, min(16, int(math.floor(-math.log10(err / abs(a1))))))
    return StabilityLimit(alpha=float(a1), q_M=complex(r1), alpha_err=float(err), digits=digits,
                          eta_M=vehicle.static_mass, kappa_c=vehicle.kappa_c,
                          vehicle=vehicle)


@dataclass(frozen=True)
class GrowthRateTable(TableMixin):
    """Mass-induced root q_M and growth rate −Im q_M versus the contact stiffness κc."""

    alpha: Fraction
    eta_M: Fraction
    kappa_c: tuple
    roots: tuple
    rigid_root: complex
    vehicle: object = None

    guarantee: ClassVar[str] = ("convergence check: float secant roots of the characteristic equation, "
                                "continued in κc; no error bound")

    @property
    def table_title(self) -> str:  # type: ignore[override]
        """The equation whose root is tabulated (the vehicle's, for a vehicle other than a mass)."""
        if self.vehicle is None or isinstance(self.vehicle, RigidMass):
            return "critical root of 1 − Z(α, iq) − ηM q²/κc = 0 (growth e^{−Im q τ})"
        return (f"critical root of Φ = 0 (growth e^{{−Im q τ}}): {self.vehicle.describe()}, "
                f"then on the contact κc of each row")

    @property
    def growth_rates(self) -> np.ndarray:
        return -np.imag(np.array(self.roots))

    def table_rows(self) -> list[dict]:
        rows = [{"kappa_c": float(k), "Re_qM": r.real, "Im_qM": r.imag, "growth_rate": -r.imag,
                 "diff_to_rigid": abs(r - self.rigid_root)} for k, r in zip(self.kappa_c, self.roots)]
        rows.append({"kappa_c": math.inf, "Re_qM": self.rigid_root.real, "Im_qM": self.rigid_root.imag,
                     "growth_rate": -self.rigid_root.imag, "diff_to_rigid": 0.0})
        return rows


def contact_growth_rates(params, alpha, eta_M, kappa_cs, *, q0=None) -> GrowthRateTable:
    """Growth rate of the critical mass-induced root for each contact stiffness in ``kappa_cs``.

    The rigid root (κc = ∞) is found from the D-decomposition's closest approach to (1, 0) (or
    from ``q0``); the spring roots are continued from it in decreasing κc.  Shows how the
    Green's-function model tends to the semi-analytical (rigid-contact) verdict as κc → ∞
    (Sec. 5.5, Fig. 22): the root moves by O(1/κc).  ``eta_M`` is ηM of a rigid mass or a
    vehicle in rigid contact (the two-mass oscillator: its wheel on each κc in turn).

    Examples
    --------
    >>> from trackstab_exact import TrackParams, TwoMassOscillator
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> t = contact_growth_rates(P, "0.4637", 60, [1e4, 1e5])
    >>> d = [abs(r - t.rigid_root) for r in t.roots]          # κc = 1e5, then 1e4
    >>> 9 < d[1] / d[0] < 11                                 # O(1/κc)
    True
    >>> t = contact_growth_rates(P, "0.4637", TwoMassOscillator(30, 30, "0.5", "0.2"), [1e4, 1e5])
    >>> d = [abs(r - t.rigid_root) for r in t.roots]
    >>> 9 < d[1] / d[0] < 11
    True
    """
    params = check_params(params)
    vehicle = vehicle_argument(eta_M, None)
    if vehicle.kappa_c is not None:
        raise ValueError(f"contact_growth_rates: give the vehicle in rigid contact (it has kappa_c = "
                         f"{vehicle.kappa_c}); the contact stiffnesses are kappa_cs")
    if q0 is None:
        q0 = d_decomposition(params, alpha, vehicle).closest_q
    rigid = characteristic_root(params, alpha, vehicle, q0)
    ks = sorted((positive(k, "kappa_c") for k in kappa_cs), reverse=True)
    roots = []
    prev = rigid
    for k in ks:
        prev = characteristic_root(params, alpha, replace(vehicle, kappa_c=k), prev)
        roots.append(prev)
    return GrowthRateTable(alpha=check_alpha(alpha), eta_M=vehicle.static_mass,
                           kappa_c=tuple(ks), roots=tuple(roots), rigid_root=rigid, vehicle=vehicle)

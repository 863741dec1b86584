"""D-decomposition of the moving mass or vehicle (Sec. 4.1, Figs. 3, 4, 20): the curve Z(α, ±iq) and its count."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar
from fractions import Fraction

import numpy as np

from trackstab_exact.core.checks import check_alpha, positive
from trackstab_exact.guards import check_params
from trackstab_exact.core.numbers import to_fraction
from trackstab_exact.core.polyroots import companion_roots, horner, horner_derivs
from trackstab_exact.green.arguments import vehicle_argument
from trackstab_exact.green.model import GreenModel, green_model
from trackstab_exact.green.sums import characteristic_from_sum, float_sums, recompute_doubtful
from trackstab_exact.guards import require_damped
from trackstab_exact.params import TrackParams
from trackstab_exact.progress import resolve as resolve_progress
from trackstab_exact.results import TableMixin
from trackstab_exact.vehicles import RigidMass, Vehicle

__all__ = ["d_decomposition", "DDecomposition", "D_DECOMPOSITION_ALPHA_MAX", "feature_width"]

#: largest α of the D-decomposition: its adaptive sampling of Z(α, iq) grows steeply with α
#: (0.7 s at α = 5, 1.5 s at 10, 46 s at 14 for Case 4 at damping 1e-6), so beyond it the
#: function refuses rather than run unbounded; stability(...) (argument principle on K) covers
#: the instability analysis up to its own limit.
D_DECOMPOSITION_ALPHA_MAX = 10

#: largest q to which the samples are extended in search of the asymptotic regime of Φ/π
#: (the float Green's sums stay accurate to about 1e10; a vehicle's own frequencies, √(κs/ηb)
#: and ηd/ηb, must lie well below it)
Q_TAIL_MAX = 1e10


@dataclass(frozen=True)
class DDecomposition(TableMixin):
    """Result of :func:`d_decomposition` (Sec. 4.1, Figs. 3, 4, 20).

    Attributes
    ----------
    q, z : arrays
        Adaptive samples q ≥ 0 (ascending, q[0] = 0) and Z_c(α, iq) there (Z_c = Z without a
        contact spring); for a vehicle, Z_v(α, iq) = η_v(iq) q̄² (4S − 2c) (infinite at a zero
        of den: without a damper the curve passes through ∞ at the body's frequency, see
        :func:`d_decomposition`).  The other half of the curve, Z(α, −iq) = conj Z(α, iq), is
        in :attr:`curve`.
    zeta, z_shifted :
        Z_c(α, ζ + iq) (Z_v for a vehicle) at the same q for a small ζ > 0: the curve drawn
        inside the unstable side (the paper's second curve in Figs. 3, 4, 20).
    unstable_roots : int
        Number of roots of the characteristic equation with Re q̄ > 0, i.e. Im q < 0 (growth
        e^{iqτ}): of Z_c(α, q̄) = 1, or of Φ = π den (1 − Z_v) = 0 for a vehicle.
    phase_inf : float
        Unwrapped arg Φ(iq)/π — 1 − Z_c for the rigid mass, den (1 − Z_v) for a vehicle —
        continued from q = 0 to q = ∞.
    closest_q, closest_distance : float
        Where the curve passes nearest to the point (1, 0), and that distance.
    asymptotic_ratio : complex
        (Φ/π)/(C (iq)^β) at the last sample (→ 1; see the Notes of :func:`d_decomposition`).
    eta_M, kappa_c :
        ηM and κc of the rigid mass; for another vehicle its static mass η_v(0) (for the
        two-mass oscillator ηw + ηb) and its contact stiffness.
    vehicle : Vehicle
        The vehicle (a :class:`~trackstab_exact.vehicles.RigidMass` when ηM was given; filled
        in from ``eta_M`` and ``kappa_c`` when left at None).
    """

    params: TrackParams
    alpha: Fraction
    eta_M: Fraction
    kappa_c: Fraction | None
    q: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    zeta: float
    z_shifted: np.ndarray = field(repr=False)
    unstable_roots: int
    phase_inf: float
    q_tail: float
    closest_q: float
    closest_distance: float
    asymptotic_ratio: complex
    vehicle: Vehicle | None = field(default=None, repr=False)

    guarantee: ClassVar[str] = ("convergence check: unstable_roots counts the winding of adaptive samples "
                                "of Z (each a-posteriori to rtol); right when the resolution conditions "
                                "of d_decomposition hold")

    table_title = "D-decomposition (Eq. 98): roots of Z(α, q̄) = 1 with Re q̄ > 0"

    def __post_init__(self):
        if self.vehicle is None:
            object.__setattr__(self, "vehicle", RigidMass(self.eta_M, self.kappa_c))

    @property
    def stable(self) -> bool:
        return self.unstable_roots == 0

    @property
    def curve(self):
        """(q, Z) over −Q ≤ q ≤ Q: the closed D-decomposition curve Z(α, ±iq)."""
        q = np.concatenate([-self.q[:0:-1], self.q])
        z = np.concatenate([np.conj(self.z[:0:-1]), self.z])
        return q, z

    @property
    def resonances(self) -> np.ndarray:
        """The vehicle's resonances: q = −i q̄ at the zeros q̄ of den (empty for a rigid mass).

        Real (±√(κs/ηb)) for a suspension without damper — there Z_v is infinite and the curve
        passes through ∞ — and with Im q = ηd/ηb > 0 (the stable side) with a damper.
        """
        return -1j * _VehicleFloats.of(self.vehicle).den_zeros

    def table_rows(self) -> list[dict]:
        row = {
            "alpha": float(self.alpha), "eta_M": float(self.eta_M),
            "kappa_c": "rigid" if self.kappa_c is None else float(self.kappa_c),
            "unstable_roots": self.unstable_roots, "stable": self.stable,
            "closest_q": self.closest_q, "closest_distance": self.closest_distance,
            "samples": int(self.q.size), "q_tail": self.q_tail,
        }
        if not isinstance(self.vehicle, RigidMass):
            row = {"vehicle": self.vehicle.describe(), **row}
        return [row]


# =============================================================================== sampling Z(α, iq)
def feature_width(model: GreenModel, q: np.ndarray, lam: np.ndarray, terms=None, S=None) -> np.ndarray:
    """Local feature width of Z(α, iq) in q.

    Z(α, iq) has narrow features where a root of H from the right half λ-plane and one from
    the left half pinch the imaginary axis (a nearly undamped wave of the track; the feature is
    about as wide as the damping, and both roots' terms R/H' grow like the inverse of their
    distance).  Roots on the same side may approach each other freely (their terms in S combine
    into a symmetric, analytic function).  The estimate is the minimum over right roots i and
    left roots k of |λ_i − λ_k| / (|dλ_i/dq| + |dλ_k/dq|), with |dλ/dq| = |H_q̄(λ)/H_λ(λ)|
    (exact derivative of the h_j in q̄); pairs whose terms are both below 1e-6 |S| cannot move
    Z visibly and are skipped (given ``terms`` and ``S``) — far out in q the foundation roots
    near λ ≈ iq/α have terms ~1e-9 |S| and float positions too rough to estimate a width; where
    the curve comes close to (1, 0) the |ΔZ| < 0.2 |1 − Z| rule resolves it anyway.
    """
    qb = 1j * q
    h = model.h(qb)
    hq = model.h_q(qb)
    Hq = horner(hq, lam)
    _, Hl = horner_derivs(h, lam)
    with np.errstate(all="ignore"):
        dl = np.abs(Hq / Hl)
        right = lam.real > 0
        pair = right[:, :, None] & ~right[:, None, :]
        if terms is not None:
            big = np.abs(terms) >= 1e-6 * np.abs(S)[:, None]
            pair &= big[:, :, None] | big[:, None, :]
        dist = np.abs(lam[:, :, None] - lam[:, None, :])
        w = dist / (dl[:, :, None] + dl[:, None, :])
    w = np.where(pair & np.isfinite(w), w, np.inf)
    return w.min(axis=(1, 2))


@dataclass(frozen=True)
class _VehicleFloats:
    """A vehicle in float64 for the sampler: den, num (ascending in q̄), κc and the zeros of den."""

    den: list
    num: list
    kappa_c: float | None
    den_zeros: np.ndarray      # zeros of den in q̄: the vehicle's resonances
    undamped: bool             # den even in q̄: its zeros lie on the imaginary axis

    @classmethod
    def of(cls, vehicle: Vehicle) -> "_VehicleFloats":
        den = [float(c) for c in vehicle.den_coeffs]
        zeros = companion_roots(np.array(den)) if len(den) > 1 else np.zeros(0, dtype=complex)
        return cls(den=den, num=[float(c) for c in vehicle.num_coeffs],
                   kappa_c=None if vehicle.kappa_c is None else float(vehicle.kappa_c),
                   den_zeros=zeros, undamped=vehicle.suspension_real_on_axis)

    def terms(self, S, qb):
        """(den(q̄), den(q̄)·Z_v(q̄)) as arrays of the shape of ``S``."""
        D, U = characteristic_from_sum(S, qb, self.den, self.num, self.kappa_c)
        return np.broadcast_to(np.asarray(D, dtype=complex), np.shape(U)).copy(), U

    def curve(self, D, U):
        """Z_v = (den·Z_v)/den (∞ at a zero of den); Z_c itself when den = 1 (the rigid mass)."""
        if self.den == [1.0]:
            return U
        with np.errstate(divide="ignore", invalid="ignore"):
            return U / D

    def width(self, q: np.ndarray) -> np.ndarray:
        """Feature width of Z_v(α, iq) from the vehicle: the distance from iq to the nearest zero
        of den (ηd/ηb at a damped resonance); without a damper the zeros lie on the axis and the
        distance is floored at 1e-6 of the resonance frequency (Z_v passes through ∞ there; the
        samples approach it to that relative distance).  Infinite for a rigid mass."""
        if not self.den_zeros.size:
            return np.full(np.shape(q), np.inf)
        d = np.abs(1j * np.asarray(q)[:, None] - self.den_zeros[None, :])
        if self.undamped:
            d = np.maximum(d, 1e-6 * np.abs(self.den_zeros)[None, :])
        return d.min(axis=1)


@dataclass(frozen=True)
class _CurveSampler:
    """den(iq), den·Z_v(α, iq) and the local feature width at real q ≥ 0, for one (params, α,
    vehicle); for the rigid mass den = 1 and den·Z_v = Z_c."""

    params: TrackParams
    alpha: Fraction
    model: GreenModel
    vehicle: _VehicleFloats
    rtol: float

    def __call__(self, q: np.ndarray):
        """Float first; a point is recomputed in ball arithmetic only if its error estimate exceeds
        max(rtol, 1e-3 |Φ/π|/|den·Z_v|) (|1 − Z|/|Z| for the rigid mass): the verdict needs Z
        accurately only where the curve comes near the point (1, 0) (far out in q,
        |1 − Z| ≈ |Z| is large and 1e-3 is plenty)."""
        qb = 1j * q
        fs = float_sums(self.model, qb)
        D, U = self.vehicle.terms(fs.S, qb)
        with np.errstate(all="ignore"):
            tol = np.maximum(self.rtol, 1e-3 * np.abs(D - U) / np.abs(U))
        tol = np.where(np.isfinite(tol), tol, self.rtol)
        if np.any(~(fs.err <= tol)):
            recompute_doubtful(self.params, self.alpha, qb, fs.S, fs.err, tol)
            D, U = self.vehicle.terms(fs.S, qb)
        width = np.minimum(feature_width(self.model, q, fs.lam, fs.terms, fs.S), self.vehicle.width(q))
        return D, U, width


@dataclass(frozen=True)
class _Asymptote:
    """Φ/π ~ C q̄^β as |q| → ∞ (q̄ = iq), the leading term of :meth:`Vehicle.asymptote`/π.

    β = ν = :attr:`~trackstab_exact.vehicles.Vehicle.asymptotic_exponent` = d + 1/2 in rigid
    contact, d + 2 on a contact spring (d = deg den); C = lc(den) η_∞/2, resp. lc(den) η_∞/κc,
    with η_∞ the high-frequency mass (ηM, or the wheel ηw).  For the rigid mass (d = 0,
    lc = 1) this is 1 − Z_c ~ (ηM/2) q̄^{1/2}, resp. ηM q̄²/κc.
    """

    eta_M: float
    kappa_c: float | None
    lead: float = 1.0
    degree: int = 0

    @classmethod
    def of(cls, vehicle: Vehicle) -> "_Asymptote":
        den = vehicle.den_coeffs
        out = cls(eta_M=float(vehicle.high_frequency_mass),
                  kappa_c=None if vehicle.kappa_c is None else float(vehicle.kappa_c),
                  lead=float(den[-1]), degree=len(den) - 1)
        if out.beta != float(vehicle.asymptotic_exponent):   # pragma: no cover - the models' ν
            raise ValueError(f"asymptotic exponent {vehicle.asymptotic_exponent} of {vehicle} is not "
                             "deg den + 1/2 (rigid contact) or deg den + 2 (contact spring)")
        return out

    @property
    def beta(self) -> float:
        return (0.5 if self.kappa_c is None else 2.0) + self.degree

    def __call__(self, qq):
        qb = 1j * np.asarray(qq)
        if self.kappa_c is None:
            out = (self.eta_M / 2) * np.sqrt(qb)
        else:
            out = self.eta_M * qb * qb / self.kappa_c
        if self.degree:
            out = out * (self.lead * qb ** self.degree)
        return out


def _initial_grid(params: TrackParams, alpha: float, q_max) -> np.ndarray:
    """Dense samples up to 4× the track's frequency scale, geometric beyond, to q_max (or 20×)."""
    # frequency scale of the track: local natural frequencies and the beam's cut-on
    om2 = [float((params.kappa_p + params.kappa_b) / params.mu_s), float((params.kappa_b + 1) / params.mu_b),
           float(params.kappa_p), 1.0]
    q_scale = math.sqrt(max(om2)) * (1 + alpha) + 1.0
    q_hi = 20.0 * q_scale if q_max is None else float(positive(q_max, "q_max"))
    q_dense = min(4.0 * q_scale, q_hi)
    base = np.linspace(0.0, q_dense, 801)
    if q_hi > q_dense:
        base = np.concatenate([base, np.geomspace(q_dense, q_hi, 200)[1:]])
    return np.unique(base)


def _sample_curve(sample: _CurveSampler, asym: _Asymptote, q: np.ndarray, extend: bool,
                  max_points: int, bar):
    """Adaptive samples (q, den, den·Z_v) that resolve every phase increment of
    Φ/π = den − den·Z_v (1 − Z_c for the rigid mass; Notes of :func:`d_decomposition`); the range
    is extended until the asymptotic regime if ``extend``."""
    D, U, wid = sample(q)
    bar.update(q.size)
    for _round in range(400):
        if extend:
            rat = (D[-3:] - U[-3:]) / asym(q[-3:])
            if not np.all(np.abs(rat - 1) < 0.3):
                if q[-1] > Q_TAIL_MAX:
                    raise ValueError(f"d_decomposition: no asymptotic regime of Z up to q = {Q_TAIL_MAX:.0e}")
                new = np.geomspace(q[-1], 4 * q[-1], 40)[1:]
                Dn, Un, wn = sample(new)
                q, D, U, wid = (np.concatenate([q, new]), np.concatenate([D, Dn]), np.concatenate([U, Un]),
                                np.concatenate([wid, wn]))
                bar.update(new.size)
                continue
        dqs = np.diff(q)
        w_int = np.minimum(wid[:-1], wid[1:])
        f = np.abs(D - U)
        dist = np.minimum(f[:-1], f[1:])
        need = (dqs > w_int / 3) | (np.abs(np.diff(D) - np.diff(U)) > 0.2 * dist)
        need &= dqs > 1e-13 * np.maximum(1.0, q[1:])
        if not need.any():
            return q, D, U
        mids = 0.5 * (q[:-1][need] + q[1:][need])
        if q.size + mids.size > max_points:
            raise ValueError(f"d_decomposition: more than max_points={max_points} samples needed "
                             "(damping too small for the resolution requested?)")
        Dm, Um, wm = sample(mids)
        q, D, U, wid = (np.concatenate([q, mids]), np.concatenate([D, Dm]), np.concatenate([U, Um]),
                        np.concatenate([wid, wm]))
        o = np.argsort(q, kind="stable")
        q, D, U, wid = q[o], D[o], U[o], wid[o]
        bar.update(mids.size)
    raise ValueError("d_decomposition: adaptive sampling did not settle")


def _wrap(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


def _count(q, f, asym: _Asymptote):
    """(unstable roots N, φ(∞), asymptotic ratio) from the unwrapped phase of f = Φ/π on q ≥ 0."""
    phi = np.unwrap(np.angle(f))
    phi -= phi[0]  # f(0) = den(0) > 0
    ratio = complex(f[-1] / asym(q[-1]))
    phase_inf = float(phi[-1] + _wrap(asym.beta * np.pi / 2 - phi[-1]))
    m = (phase_inf - asym.beta * np.pi / 2) / (2 * np.pi)
    N = -2 * int(round(m))
    if N < 0:
        raise ValueError("d_decomposition: negative root count — the sampling did not resolve the curve")
    return N, phase_inf, ratio


def _default_zeta(q, z, d1, k, eta_max) -> float:
    """Shift of the second curve: about half the closest distance near the point (1, 0)."""
    kk = min(max(k, 1), q.size - 2)
    dz = abs((z[kk + 1] - z[kk - 1]) / (q[kk + 1] - q[kk - 1]))
    zeta = 0.5 * d1[k] / dz if dz > 0 else 1e-4
    return float(min(max(zeta, 1e-12), max(1e-4, 0.02 * eta_max)))


def d_decomposition(params, alpha, eta_M, *, kappa_c=None, q_max=None, zeta=None,
                    max_points: int = 400_000, rtol: float = 1e-9, progress=None) -> DDecomposition:
    """D-decomposition of the moving mass or vehicle (Sec. 4.1): the curve Z(α, ±iq) and the verdict.

    Parameters
    ----------
    params : TrackParams (damped)
    alpha : number > 0
    eta_M : number > 0 (ηM = Mχ/m) or Vehicle
        The rigid mass ηM, or a vehicle of :mod:`trackstab_exact.vehicles`
        (:class:`~trackstab_exact.vehicles.RigidMass`,
        :class:`~trackstab_exact.vehicles.TwoMassOscillator`), its contact included.
    kappa_c : number or None
        Contact-spring stiffness κc (Eq. 104); None is the rigid contact of the semi-analytical
        method.  With a vehicle: None, or equal to the vehicle's own κc.
    q_max : float or None
        Upper end of the sampled range; None chooses it from the track's frequencies and
        extends it until the asymptotic regime is reached.
    zeta : float or None
        Shift of the second, 'unstable-side' curve Z(α, ζ + iq) (default: such that it passes
        about half the closest distance from the first one near the point (1, 0)).
    max_points : cap on the number of samples (ValueError beyond).
    rtol : relative accuracy of Z at the samples (float path; doubtful points are recomputed in
        ball arithmetic).
    progress : tqdm bar over the samples (None: the session default, :mod:`trackstab_exact.progress`).

    Returns
    -------
    DDecomposition
        ``.stable``, ``.unstable_roots``, the sampled curve and the plot data
        (:func:`trackstab_exact.plotting.plot_d_decomposition`); ``.vehicle`` the vehicle.

    Notes
    -----
    **The function counted.**  For the rigid mass f(q̄) = 1 − Z_c(α, q̄) (Eqs. 95, 98).  For a
    vehicle of apparent mass η_v = num/den (:mod:`trackstab_exact.vehicles`) the characteristic
    function Φ(q) = π den(q̄) + 2 q̄² num(q̄)(K(0, q) + π c) becomes, with K = −2πS,
    Φ/(π den) = 1 − Z_v, Z_v = η_v q̄² (4S − 2c) (:mod:`trackstab_exact.green.sums`); the curve
    drawn is Z_v(α, ±iq), and the function counted is the pole-free f = Φ/π = den (1 − Z_v),
    evaluated as den − num q̄²(4S − 2c).  The zeros of den (the body on its suspension) are not
    roots of Φ; with a damper they lie at distance ηd/ηb left of the imaginary axis, without one
    on it, at q = ±√(κs/ηb), where Z_v is infinite and the curve passes through ∞ — so the
    count is never taken on 1 − Z_v alone.  For the rigid mass den = 1 and f = 1 − Z_c.

    **Counting.**  f(q̄) is analytic in Re q̄ > 0 (the damped beam alone has no growing free
    waves, so no root λ of H crosses the imaginary axis there; den and num are polynomials)
    and its zeros there are the unstable roots.  The argument principle on the boundary of the
    right half plane — the imaginary axis q̄ = iq run from q = +∞ to −∞, then the half circle at
    infinity — counts them: N = (Δ_axis arg f + Δ_arc arg f)/(2π).

    * **q → 0.**  Z(α, 0) = 0 (the factor q̄²; S is finite for a damped model), so
      f(0) = den(0) > 0 (1 for the rigid mass, κs for the two-mass oscillator) and the phase
      φ(q) = arg f(iq) starts at 0.  By the symmetry f(−iq) = conj f(iq) (real coefficients),
      φ(−q) = −φ(q) and Δ_axis = −2 φ(+∞): only q ≥ 0 is sampled.
    * **|q| → ∞.**  K(0, q) → π/(4 q̄^{3/2}) (the beam term p⁴ + 4q̄² dominates d3/d2), so
      Z → −(ηM/2) q̄^{1/2} and f ~ C q̄^β with C = ηM/2, β = 1/2; with a contact spring the term
      ηM q̄²/κc takes over (C = ηM/κc, β = 2).  For a vehicle den and num tend to their leading
      terms and f ~ C q̄^β with β = ν = deg den + 1/2 (deg den + 2 on a spring,
      :attr:`~trackstab_exact.vehicles.Vehicle.asymptotic_exponent`) and C = lc(den) η_∞/2
      (lc(den) η_∞/κc), η_∞ the high-frequency mass — the leading term of
      :meth:`~trackstab_exact.vehicles.Vehicle.asymptote`/π.  The arc then contributes βπ
      (q̄^β is continuous on Re q̄ ≥ 0) and φ(+∞) = βπ/2 + 2πm, so
      N = (βπ − 2φ(∞))/(2π) = **−2m** with m = (φ(∞) − βπ/2)/(2π).  (N is even: a real root
      q̄ > 0 comes with a second one, since f(0) > 0 and f(+∞) > 0.)  The samples are extended
      in q until ``|f/(C (iq)^β) − 1| < 0.3`` at the last three (for a vehicle this needs q well
      above its own frequencies √(κs/ηb) and 2ηd/ηb, up to q = 1e10); φ(∞) is the last
      unwrapped phase plus the wrapped difference to βπ/2.
    * **In between** the samples are adaptive: every interval is shorter than a third of the
      local feature width (:func:`feature_width`: narrow features are about as wide as the
      damping; for a vehicle also the distance to the zeros of den, the width of its resonance,
      ηd/ηb) and ``|Δf| < 0.2 |f|`` across it, so every phase increment is resolved and no chord
      passes on the wrong side of 0 (for the rigid mass: of the point 1 for Z).

    The verdict is correct when these resolution conditions hold.

    Examples
    --------
    Fig. 20 (Case 3, damping 0.01, ηM = 60): stable at α = 0.46369, two unstable roots at 0.4637.

    >>> from trackstab_exact import TrackParams, TwoMassOscillator
    >>> P = TrackParams.preset("case3").with_damping("0.01")
    >>> d_decomposition(P, "0.46369", 60).stable, d_decomposition(P, "0.4637", 60).unstable_roots
    (True, 2)

    A wheel of ηw = 30 with a body of ηb = 30 on a suspension κs = 0.5, ηd = 0.2:

    >>> d = d_decomposition(P, "0.6", TwoMassOscillator(30, 30, "0.5", "0.2"))
    >>> d.unstable_roots, float(d.eta_M)
    (2, 60.0)
    """
    params = check_params(params)
    require_damped(params, "d_decomposition")
    a_ex = check_alpha(alpha, maximum=D_DECOMPOSITION_ALPHA_MAX, where="the D-decomposition",
                       hint="it answers in bounded time only there; use stability(params, alpha, eta_M) "
                            "(argument principle on K) for the verdict")
    vehicle = vehicle_argument(eta_M, kappa_c)
    model = green_model(params, a_ex)
    if zeta is not None:
        zeta = float(to_fraction(zeta, "zeta"))
        if zeta <= 0:
            raise ValueError(f"zeta must be > 0, got {zeta}")
    vf = _VehicleFloats.of(vehicle)
    sample = _CurveSampler(params, a_ex, model, vf, rtol)
    asym = _Asymptote.of(vehicle)
    from tqdm import tqdm
    bar = tqdm(desc="D-decomposition", unit="pt", disable=not resolve_progress(progress), leave=False)
    q, D, U = _sample_curve(sample, asym, _initial_grid(params, float(a_ex), q_max), q_max is None,
                            max_points, bar)
    bar.close()
    N, phase_inf, ratio = _count(q, D - U, asym)
    z = vf.curve(D, U)
    d1 = np.abs(1 - z)
    k = int(np.argmin(d1))
    if zeta is None:
        zeta = _default_zeta(q, z, d1, k, float(max(params.damping)))
    qb = zeta + 1j * q
    Ds, Us = vf.terms(float_sums(model, qb).S, qb)    # for the picture only: float, no fallback
    z_sh = vf.curve(Ds, Us)
    return DDecomposition(params=params, alpha=a_ex, eta_M=vehicle.static_mass, kappa_c=vehicle.kappa_c, q=q, z=z,
                          zeta=zeta, z_shifted=z_sh, unstable_roots=N, phase_inf=phase_inf, q_tail=float(q[-1]),
                          closest_q=float(q[k]), closest_distance=float(d1[k]), asymptotic_ratio=ratio,
                          vehicle=vehicle)

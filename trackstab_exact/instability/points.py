"""Instability points of one slice as results (InstabilityPoint(s), instability_points), optionally
polished in ball arithmetic."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar
from fractions import Fraction
import math

import flint
import mpmath
import numpy as np

from trackstab_exact.core.numbers import arb_mid_fraction as _arb_to_fraction
from trackstab_exact.core.precision import bits_for_digits as _bits
from trackstab_exact.core.precision import workprec
from trackstab_exact.core.numbers import fraction_to_fmpq as _fmpq
from trackstab_exact.core.numbers import acb_mid_mpc, arb_mid_mpf, real_arg
from trackstab_exact.params import TrackParams
from trackstab_exact.results import SequenceResult, TableMixin

from .problem import RIGID, problem_for, problem_for_contact
from .checks import DIGITS_CAP, check_alpha, check_digits, check_params
from .scan import SliceScan, refine_roots, scan_slice, sign_certain
from .settings import GRID_FACTOR, SCAN_RTOL


@dataclass(frozen=True)
class InstabilityPoint:
    """One real q > 0 with Im K(0, q) = 0 at a given α (a point of an instability line).

    Attributes
    ----------
    alpha : Fraction
        The velocity ratio α (exact, as given).
    q : float or mpmath.mpf
        The real mass-induced frequency at this point.
    K : complex or mpmath.mpc
        K(0, q) (real up to rounding).
    eta_M : float or mpmath.mpf
        ηM = π/(2 q² K(0, q)) (Sec. 3.2); ``eta_M <= 0`` points are kept and flagged
        (``physical`` is False).
    sign : int
        sign of d Im K/dq at the point; a root of f crosses into the lower half plane (unstable)
        when ηM grows past ``eta_M`` if sign = −1 (see :func:`stability`).
    dq_dalpha, deta_M_dalpha : float
        Slopes along the branch through the point (implicit differentiation of Im K = 0).
    """

    alpha: Fraction
    q: object
    K: object
    eta_M: object
    sign: int
    dq_dalpha: float
    deta_M_dalpha: float

    guarantee: ClassVar[str] = ("convergence check: q from Newton on error-bounded K (float, ~1e-12; with "
                                "digits, ball Newton to a step ≤ 10^-(digits+4)); no enclosure")

    @property
    def physical(self) -> bool:
        return self.eta_M > 0


def _point_from_values(alpha, q, K, Kq, Ka, problem=RIGID) -> InstabilityPoint:
    """Point with slopes from float values (q float, K, Kq, Ka complex: the evaluations of the
    traced function); its level is that of ``problem``, ηM = π/(2q² Re E) with E the
    problem's :meth:`~trackstab_exact.instability.problem.TracedProblem.effective` (K + c for
    a rigid mass on a contact c)."""
    E, Eq, Ea = problem.effective(q, K, Kq, Ka)
    Er = E.real
    eta = math.pi / (2 * q * q * Er) if Er != 0 else math.inf
    sgn = int(np.sign(Kq.imag))
    with np.errstate(all="ignore"):
        dq = -Ka.imag / Kq.imag if Kq.imag != 0 else math.inf
        dK = Eq.real * dq + Ea.real
        de = -eta * (2 * dq / q + dK / Er)
    return InstabilityPoint(alpha, float(q), complex(K), float(eta), sgn, float(dq), float(de))


def polish_point(params, alpha: Fraction, q0: float, digits: int, problem=RIGID) -> InstabilityPoint:
    """Newton on the traced function (Im K, or Im Q of a damped oscillator) = 0 in ball
    arithmetic at ``digits`` + 10 digits; the level is that of ``problem``
    (:mod:`~trackstab_exact.instability.problem`).

    Examples
    --------
    The point of Im K = 0 near q = 0.0587 at α = 1/2 (Case 4, damping 0.01), to 20 digits:

    >>> from fractions import Fraction
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> p = polish_point(P, Fraction(1, 2), 0.0587, 20)
    >>> mpmath.nstr(p.q, 15), mpmath.nstr(p.eta_M, 15), p.sign
    ('0.0586657653377805', '49.4769469553818', -1)
    """
    ev = problem.scan_problem

    wd = digits + 10
    q = Fraction(q0)
    tol = Fraction(1, 10 ** (digits + 4))
    with workprec(_bits(wd)):
        for _ in range(40):
            K, Kq = ev.ball(params, alpha, q, digits=wd, derivative=True)
            step = K.imag / Kq.imag
            qn = _arb_to_fraction(flint.arb(_fmpq(q)) - step)
            done = abs(qn - q) <= tol * abs(q)
            q = qn
            if done:
                break
        K, Kq, Ka = ev.ball(params, alpha, q, digits=wd, derivative="both")
        qa = flint.arb(_fmpq(q))
        eta = flint.arb.pi() / (2 * qa * qa * problem.effective_ball(flint.acb(qa), K)[0].real)
        with mpmath.workdps(wd):
            qm = mpmath.mpf(q.numerator) / q.denominator
            em = arb_mid_mpf(eta)
            Km = acb_mid_mpc(K)
    pf = _point_from_values(alpha, float(q), complex(K.mid()), complex(Kq.mid()), complex(Ka.mid()),
                            problem)
    sgn = 1 if Kq.imag > 0 else (-1 if Kq.imag < 0 else 0)
    return InstabilityPoint(alpha, qm, Km, em, sgn, pf.dq_dalpha, pf.deta_M_dalpha)


@dataclass(frozen=True)
class InstabilityPoints(SequenceResult, TableMixin):
    """All real q > 0 with Im K(0, q) = 0 at one α (result of :func:`instability_points`).

    Iterate over it (or index it) for the :class:`InstabilityPoint` s, sorted by q.
    ``q_max`` is the bound above which the scan proved K close to the free beam (no crossing),
    ``n_samples`` the number of q at which K was evaluated, ``near_misses`` the interior extrema
    of Im K/q that came close to zero without a crossing (q, value, scale).
    """

    params: TrackParams
    alpha: Fraction
    points: tuple
    q_max: float
    n_samples: int
    near_misses: tuple = ()
    digits: int | None = None
    kappa_c: Fraction | None = None
    problem: object = field(default=RIGID, repr=False, compare=False)

    guarantee: ClassVar[str] = ("a-posteriori: every crossing, by the scan's completeness argument "
                                "(error-bounded K on an adapted grid, Hermite bound, undecided signs in "
                                "balls, free-beam tail above q_max); each point a convergence check")

    table_title = "instability points (Im K(0, q) = 0)"

    items_field = "points"

    def unstable_count(self, eta_M) -> int:
        """N = 2 Σ_{0<ηM_k<ηM} −sign(d Im K/dq): unstable mass-induced frequencies at this ηM
        (for an undamped oscillator :func:`undamped_branch_count`).

        Examples
        --------
        >>> from trackstab_exact import TrackParams
        >>> P = TrackParams.preset("case4").with_damping("1e-2")
        >>> pts = instability_points(P, "0.5", digits=10)
        >>> [pts.unstable_count(e) for e in (10, 49, 50, 600)]
        [0, 0, 2, 2]
        """
        e = float(real_arg(eta_M, "eta_M", positive=True))
        if self.problem.kind == "real":
            return undamped_branch_count(self.params, self.alpha, self.points, e, self.problem)
        return int(sum(-2 * p.sign for p in self.points if 0 < float(p.eta_M) < e))

    def table_rows(self):
        rows = []
        for p in self.points:
            rows.append({"alpha": float(self.alpha), "q": p.q, "eta_M": p.eta_M, "K": p.K.real,
                         "sign_dImK_dq": p.sign, "physical": p.physical,
                         "dq_dalpha": p.dq_dalpha, "deta_M_dalpha": p.deta_M_dalpha})
        return rows


def undamped_branch_count(params, alpha: Fraction, points, e: float, problem) -> int:
    """N at the level e of an undamped oscillator from every point of Im K = 0 at α.

    The argument principle runs on f̃ = d·f = π d(q) − 2e q² n(q)(K + c) (d = den/den(0),
    n = num/(η_ref den(0)), real polynomials in q²; f̃ has no pole where f has one, at the body's
    resonance).  Along q ∈ [0, ∞) it starts at π and ends in the third quadrant (rigid contact)
    or just below the positive real axis (spring), so N = 2 − 2 n, n the net counter-clockwise
    crossings of the negative real axis: Im f̃ = −2e q² n(q) Im K vanishes at the points q_k of
    Im K = 0, where Re f̃ = π d (1 − e/λ_k), and at the zero q_a of n, where Re f̃ = π d(q_a) < 0;
    each crossing counts −sign(d Im f̃/dq)."""
    net = 0
    for p in points:
        q, lam = float(p.q), float(p.eta_M)
        d, _dd, n, _dn = problem.real_factor_values(q)
        if d * (1 - e / lam) < 0:
            net += int(np.sign(n)) * p.sign
    for qa in problem.antiresonances():
        if problem.real_factor_values(qa)[0] < 0:  # n' < 0 at its zero: the crossing counts −sign(n' Im K) = sign(Im K)·…
            s = sign_certain(params, alpha, qa)
            if s == 0:  # pragma: no cover - Im K vanishing at the antiresonance exactly
                raise ValueError(f"Im K(0, q) vanishes at the antiresonance q = {qa:.12g} (α = {float(alpha)})")
            net -= s
    return 2 - 2 * net


def points_from_scan(params, alpha: Fraction, scan: SliceScan, digits=None, problem=None):
    """The points of the traced set found by ``scan`` (evaluated by ``scan.problem``), with the
    levels of ``problem`` (default: the scan's own)."""
    problem = scan.problem if problem is None else problem
    af = float(alpha)
    roots = refine_roots(params, af, scan)
    pts = []
    if roots.size:
        K, Kq, Ka = scan.problem.values(params, af, roots, derivative="both", rtol=SCAN_RTOL)
        K, Kq, Ka = (np.atleast_1d(np.asarray(x, dtype=complex)) for x in (K, Kq, Ka))
        for i, q in enumerate(roots):
            if digits is None:
                pts.append(_point_from_values(alpha, float(q), K[i], Kq[i], Ka[i], problem))
            else:
                pts.append(polish_point(params, alpha, float(q), digits, problem))
    return pts


def instability_points(params, alpha, *, digits=None, grid_factor=GRID_FACTOR,
                       kappa_c=None, vehicle=None) -> InstabilityPoints:
    """Every real q > 0 with Im K(0, q) = 0 at velocity ratio α (Sec. 3.2).

    Parameters
    ----------
    params : TrackParams
        A damped parameter set (ηp, ηb, ηf > 0).
    alpha : number
        Velocity ratio α > 0 (Eq. 11); exact inputs are used exactly.
    digits : int or None
        None: float results (q to ~1e-12 relative, less next to branch points at very low
        damping); an int: each point polished by Newton in ball arithmetic to ``digits`` digits
        (mpmath numbers).
    grid_factor : float
        Step of the scan relative to the distance to the nearest branch point (default 0.15).
    kappa_c : number or None
        Contact-spring stiffness κc (None: rigid contact).  The points are the same (Im K = 0);
        their level is ηM = π/(2q²(K + π/(2κc))) (:mod:`~trackstab_exact.instability.contact`).
    vehicle : TwoMassOscillator or None
        A vehicle other than a rigid mass: the points of Im Q = 0, Q = r(q)(K + c) its effective
        flexibility, with levels π/(2q² Re Q) in units of its static mass
        (:mod:`~trackstab_exact.instability.problem`).

    Returns
    -------
    InstabilityPoints
        Points sorted by q, each with K, ηM = π/(2q²K) (ηM ≤ 0 kept, ``physical`` False),
        sign(d Im K/dq) and slopes along the branch.  The completeness argument is in the module
        docstring: the scan starts at q = 0, is refined near every branch point, checks Hermite
        interpolants for near-double roots and proves the free-beam tail above ``q_max``.

    Examples
    --------
    Case 4 at damping 0.01, α = 0.5: one point of Im K = 0, at the level ηM ≈ 49.48, with
    d Im K/dq < 0 there — a mass above that level has two unstable frequencies:

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> pts = instability_points(P, "0.5", digits=10)
    >>> [(round(float(p.q), 10), round(float(p.eta_M), 8), p.sign) for p in pts.points]
    [(0.0586657653, 49.47694696, -1)]
    >>> pts.unstable_count(10), pts.unstable_count(60)
    (0, 2)
    """
    params = check_params(params)
    a = check_alpha(alpha)
    digits = check_digits(digits, allow_none=True, cap=DIGITS_CAP - 10)  # polished at digits + 10
    gf = float(grid_factor)
    if not 0 < gf <= 0.5:
        raise ValueError(f"grid_factor must be in (0, 0.5], got {grid_factor!r}")
    problem = problem_for_contact(kappa_c) if vehicle is None else problem_for(vehicle, kappa_c)
    scan = scan_slice(params, a, grid_factor=gf, problem=problem.scan_problem)
    pts = points_from_scan(params, a, scan, digits, problem)
    return InstabilityPoints(params, a, tuple(pts), float(scan.q_max), int(len(scan.samples.q)),
                             tuple(scan.near_misses), digits, problem.contact.kappa_c, problem)

"""The number of unstable mass-induced frequencies by the argument principle (stability)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from trackstab_exact.errors import OnStabilityBoundary
from .verdict import StabilityVerdict

from .branch_points import bp_distance
from .problem import problem_for, problem_for_contact
from .checks import check_alpha, check_level, check_params
from .points import instability_points
from .scan import carry_signs, evaluate_samples, merge_samples, replace_samples, scan_slice
from .settings import ARGUMENT_RTOL, GRID_FACTOR, HERMITE_EPS, SCAN_RTOL



def stability_by_argument(params, alpha: Fraction, eta_M: float, *, grid_factor=GRID_FACTOR,
                          rtol=SCAN_RTOL, max_rounds=80, kappa_c=None, problem=None, scan=None) -> int:
    """N from the argument principle on the lower half q-plane (see :func:`stability`), for
    f = π − 2ηM q² E, E the effective flexibility of ``problem``
    (:mod:`~trackstab_exact.instability.problem`; default the rigid mass on ``kappa_c``:
    E = K + π/(2κc)), ηM its level; for an undamped oscillator on f̃ = d·f (no pole).
    ``scan``: the slice scan of Im E = 0 at this α (``scan_slice`` with the same ``grid_factor``,
    ``rtol`` and ``problem.scan_problem``) when it is made already; None: it is made here.

    Examples
    --------
    The bare count behind :func:`stability`:

    >>> from fractions import Fraction
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> stability_by_argument(P, Fraction(1, 2), 10.0), stability_by_argument(P, Fraction(1, 2), 100.0)
    (0, 2)
    """
    problem = problem_for_contact(kappa_c) if problem is None else problem
    spring = problem.vehicle.kappa_c is not None
    af = float(alpha)
    ev = problem.scan_problem
    if scan is None:
        scan = scan_slice(params, alpha, grid_factor=grid_factor, rtol=rtol, problem=ev)
    s = scan.samples
    q_end = max([scan.q_max] + [4 * z for z in problem.resonances()])
    if q_end > scan.q_max:  # an undamped body's resonance beyond the scan: f̃ out to 4 q_s
        s = merge_samples(s, evaluate_samples(params, af, np.geomspace(scan.q_max, q_end, 60)[1:], rtol, ev))
    tail = q_end * np.geomspace(1.25, 30, 10)
    s = merge_samples(s, evaluate_samples(params, af, tail, rtol, ev))
    bps = scan.bps
    two = 2.0 * eta_M

    tightened = np.zeros(s.q.size, int)  # how many times each value was re-evaluated tighter
    for _ in range(max_rounds):
        q = s.q
        f, fp, errf = _f_terms(problem, q, s, two)
        af_ = np.abs(f)
        # f must be known much better than its size (the refinement compares neighbours to
        # 50 %): values within 1000 error bounds of 0 are re-evaluated to 1e-13, and a point
        # still within 8 bounds of 0 is on the boundary as far as K can tell
        weak = af_ <= 8 * errf
        redo = np.nonzero((af_ <= 1000 * errf) & (tightened < len(ARGUMENT_RTOL)))[0]
        if redo.size:
            level = int(tightened[redo].max())
            s = replace_samples(s, evaluate_samples(params, af, q[redo], ARGUMENT_RTOL[level], ev))
            tightened[redo] = level + 1
            continue
        if np.any(weak | (af_ <= 1e-12 * np.pi)):
            i = int(np.argmin(af_))
            raise OnStabilityBoundary(
                f"π − 2ηM q² K(0, q) vanishes at q ≈ {q[i]:.15g} (α = {af}, ηM = {eta_M}) to within "
                "the accuracy of K: the point is on (or within rounding of) an instability line")
        rho = bp_distance(q, bps)
        rho = np.where(np.isfinite(rho), rho, np.maximum(q, 1.0))
        Mf = np.abs(f - np.pi) + rho * np.abs(fp)
        h = np.diff(q)
        rho_i = np.maximum(np.minimum(rho[:-1], rho[1:]), 1e-300)
        ratio = np.minimum(h / (grid_factor * rho_i), 4.0)
        bound = HERMITE_EPS * ratio ** 4 * np.maximum(Mf[:-1], Mf[1:])
        fmin = np.minimum(af_[:-1], af_[1:])
        rel = np.abs(f[1:] - f[:-1]) / fmin
        # next to a root just off the axis f is a straight line in q over many samples: there
        # the chord is exact up to the curvature, and it decides the winding however fast |f|
        # changes, as long as it passes 0 at a distance well above the curvature and the noise
        df = f[1:] - f[:-1]
        with np.errstate(all="ignore"):
            t = np.clip(-(f[:-1] * np.conj(df)).real / np.abs(df) ** 2, 0, 1)
        dchord = np.abs(f[:-1] + t * df)
        curv = np.maximum(np.abs(df - fp[:-1] * h), np.abs(df - fp[1:] * h))
        linear = (curv <= 0.1 * dchord) & (dchord >= 8 * np.maximum(errf[:-1], errf[1:]))
        open_ = ((rel > 0.5) | (bound > 0.25 * fmin)) & ~linear
        sus = open_ & (h > 1e-14 * q[1:])
        if not sus.any():
            if open_.any():  # unresolved at the float resolution of q
                i = int(np.nonzero(open_)[0][0])
                raise OnStabilityBoundary(
                    f"the argument of π − 2ηM q² K(0, q) is not resolved near q ≈ {q[i]:.15g} at the "
                    f"resolution of q (α = {af}, ηM = {eta_M}): the point is within rounding of an "
                    "instability line")
            break
        j = np.nonzero(sus)[0]
        s = merge_samples(s, evaluate_samples(params, af, 0.5 * (q[j] + q[j + 1]), rtol, ev))
        tightened = carry_signs(q, tightened, s.q)
    else:
        raise OnStabilityBoundary(f"the argument of π − 2ηM q² K(0, q) is not resolved in {max_rounds} "
                                  f"refinement rounds (α = {af}, ηM = {eta_M})")
    return _winding_count(s.q, _f_terms(problem, s.q, s, two)[0], spring, problem.kind == "real", af, eta_M)


def _f_terms(problem, q, s, two):
    """(f, ∂f/∂q, error bound of f) at the samples: f = π − 2ηM q² E, or for an undamped
    oscillator f̃ = d·f = π d − 2ηM q² n (K + c), computed without its pole."""
    if problem.kind == "real":
        d, dd, n, dn = problem.real_factor_values(q)
        G = s.K + problem.shift
        f = np.pi * d - two * q * q * n * G
        fp = np.pi * dd - two * ((2 * q * n + q * q * dn) * G + q * q * n * s.Kq)
        return f, fp, two * q * q * np.abs(n) * np.abs(s.K) * s.rel
    E, Eq, _ = problem.effective(q, s.K, s.Kq)
    f = np.pi - two * q * q * E
    fp = -two * (2 * q * E + q * q * Eq)
    return f, fp, two * q * q * np.abs(s.K) * s.rel


def _winding_count(q, f, spring, flipped, af, eta_M) -> int:
    """N = −2m from the samples f(q) on [0, q_end]: arg f(∞) = π/4 + 2πm (rigid contact) or
    π + 2πm (a contact spring, the rest of the change from :func:`_spring_tail`); one π more
    for f̃ = d·f of an undamped oscillator (d < 0 beyond its resonance: ``flipped``)."""
    dtheta = np.angle(f[1:] / f[:-1])
    theta = float(np.sum(dtheta))  # arg f(q_end) − arg f(0), arg f(0) = 0
    target = np.pi / 4
    if spring:
        target = np.pi
        theta = _spring_tail(theta, f[-1], q[-1], af, eta_M, flipped)
    target += np.pi if flipped else 0.0
    m = round((theta - target) / (2 * np.pi))
    if abs(theta - target - 2 * np.pi * m) > np.pi / 3:  # pragma: no cover - tail check failed
        raise RuntimeError(f"arg f does not approach {target:.4g} at q = {q[-1]:g} (α = {af}, ηM = {eta_M})")
    return int(-2 * m)


def _spring_tail(theta, f_end, q_end, af, eta_M, flipped=False):
    """arg f(∞) − arg f(0) with a contact spring, from its value at the last sample q_end.

    Beyond the scan's tail K is free-beam-like with Im K < 0 (checked on the tail grid by the
    scan), so Im f = −2ηM q² Im K > 0 there: arg f stays in (0, π) and tends to π (the spring
    term −2ηM q² c dominates, Eq. of :mod:`~trackstab_exact.instability.contact`); the rest of
    the change is π − Arg f(q_end) exactly.  For f̃ = d·f with d < 0 (``flipped``) the same
    holds with Im f̃ < 0, Arg f̃ in (−π, 0) tending to 0: the rest is −Arg f̃(q_end)."""
    if flipped:
        if not f_end.imag < 0:  # pragma: no cover - the scan's tail check guarantees Im K < 0
            raise RuntimeError(f"Im f̃ ≥ 0 at the last sample q = {q_end:g} (α = {af}, ηM = {eta_M})")
        return theta - float(np.angle(f_end))
    if not f_end.imag > 0:  # pragma: no cover - the scan's tail check guarantees Im K < 0
        raise RuntimeError(f"Im f ≤ 0 at the last sample q = {q_end:g} (α = {af}, ηM = {eta_M})")
    return theta + (np.pi - float(np.angle(f_end)))


def stability(params, alpha, eta_M, *, method="argument", grid_factor=GRID_FACTOR,
              kappa_c=None) -> StabilityVerdict:
    """Number of mass-induced frequencies q_M with Im q_M < 0 (0: stable), Secs. 3.1–3.2.

    Returns a :class:`~trackstab_exact.instability.verdict.StabilityVerdict`: an ``int`` (N; ``== 0``,
    ``int(...)`` work as for a bare count) that prints N, the verdict and, after
    ``.locate_roots()``, the unstable roots; ``.crossings`` lists the branch crossings below ηM
    (method "branches").

    Parameters
    ----------
    params : TrackParams (damped)
    alpha : number
        Velocity ratio α > 0.
    eta_M : number or vehicle
        Mass ratio ηM = Mχ/m > 0 (Eq. 14), or a vehicle (:class:`~trackstab_exact.RigidMass`,
        :class:`~trackstab_exact.TwoMassOscillator`): then f = π − 2 η_ref q² Q with Q its
        effective flexibility and η_ref its static mass
        (:mod:`~trackstab_exact.instability.problem`); Q has K's analyticity, symmetry and
        free-beam tail, so both methods hold as written.
    kappa_c : number or None
        Stiffness κc of a linear contact spring between the mass and the rail (None: rigid
        contact).  The characteristic function becomes f(q) = π − 2ηM q²(K + π/(2κc))
        (:mod:`~trackstab_exact.instability.contact`); f → −2ηM q² π/(2κc), arg f → π as q → ∞,
        and with the same symmetry N = −2m, arg f(∞) = π + 2πm.
    method : {"argument", "branches"}
        "argument": the argument principle for f(q) = π − 2ηM q² K(0, q) on the lower half
        q-plane (K is analytic there for positive damping): along the real axis, sampled on the
        branch-point-adapted grid of :func:`instability_points` and refined until the relative
        change of f between neighbours is below 1/2 and its Hermite error bound is below ``|f|/4``;
        f(0) = π, arg f → π/4 as q → ∞ (free beam), and f(−q) = conj f(q), so
        N = −(arg f(∞) − arg f(0) − π/4)/π·… = −2 m with arg f(∞) = π/4 + 2πm.
        "branches": N = 2 Σ_{0<ηM_k<ηM} −sign(d Im K/dq) over the instability points at α.

    Raises
    ------
    OnStabilityBoundary
        When f vanishes on the real axis (ηM exactly on an instability line).

    Examples
    --------
    Case 4 at damping 0.01, α = 0.5: a mass ηM = 10 is stable, ηM = 100 has two unstable
    frequencies (the level ≈ 49.48 of :func:`instability_points` lies between them):

    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> stability(P, "0.5", 10)
    StabilityVerdict(N=0, stable, alpha=0.5, eta_M=10, method='argument')
    >>> N = stability(P, "0.5", 100)
    >>> N == 2, N.stable
    (True, False)
    """
    params = check_params(params)
    a = check_alpha(alpha)
    problem = check_level(problem_for(eta_M, kappa_c))
    e_ex = problem.level
    e = float(e_ex)
    contact = problem.contact
    vehicle = None if problem.kind == "rigid" else problem.vehicle
    info = dict(params=params, alpha=a, eta_M=e_ex, method=method, kappa_c=contact.kappa_c, vehicle=vehicle)
    if method == "argument":
        return StabilityVerdict(stability_by_argument(params, a, e, grid_factor=float(grid_factor),
                                                      kappa_c=contact, problem=problem), **info)
    if method == "branches":
        pts = instability_points(params, a, grid_factor=grid_factor, kappa_c=contact.kappa_c, vehicle=vehicle)
        return StabilityVerdict(pts.unstable_count(e), crossings=[p for p in pts if 0 < float(p.eta_M) < e],
                                **info)
    raise ValueError(f"method must be 'argument' or 'branches', got {method!r}")

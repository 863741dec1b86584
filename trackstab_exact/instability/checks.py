"""Argument checks of the instability analysis, on top of :mod:`trackstab_exact.core.checks` and
:func:`trackstab_exact.guards.check_params`:
damped parameters inside the supported damping range (``DAMPING_RANGE``), α up to ``ALPHA_MAX``,
ηM inside ``ETA_M_RANGE``."""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

from trackstab_exact import guards
from trackstab_exact.core import checks as core_checks
from trackstab_exact.core.numbers import real_range
from trackstab_exact.params import TrackParams

from .problem import problem_for
from .settings import ALPHA_MAX, DAMPING_RANGE, ETA_M_RANGE

#: the digits rule is the core's (an integer in [1, DIGITS_CAP])
check_digits = core_checks.check_digits
DIGITS_CAP = core_checks.DIGITS_CAP

_WHERE = "the instability analysis"


def check_params(params) -> TrackParams:
    """A damped, statically stable TrackParams whose damping ratios lie in ``DAMPING_RANGE``.

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> check_params(TrackParams.preset("case4").with_damping("1e-2")).eta_p
    Fraction(1, 100)
    >>> check_params(TrackParams.preset("case4"))
    Traceback (most recent call last):
        ...
    ValueError: ...
    """
    params = guards.check_params(params, stable=False)
    if params.eta_p <= 0 or params.eta_b <= 0 or params.eta_f <= 0:
        raise ValueError(
            "params must be damped (eta_p, eta_b, eta_f > 0): K(0, q) has poles on the real p-axis "
            f"otherwise; got damping {tuple(str(d) for d in params.damping)} — use "
            "params.with_damping(eta)")
    lo, hi = DAMPING_RANGE
    for name, d in (("eta_p", params.eta_p), ("eta_b", params.eta_b), ("eta_f", params.eta_f)):
        if not lo <= d <= hi:
            raise ValueError(
                f"{name} = {float(d):.3g} is outside the supported damping range [{float(lo):g}, "
                f"{float(hi):g}] of {_WHERE} (below it the singular structure of K "
                "is finer than the bounded-time search resolves) — use params.with_damping(eta)")
    return guards.check_params(params)


def check_alpha(alpha, name="alpha") -> Fraction:
    """α > 0 as an exact Fraction, at most ``ALPHA_MAX``.

    Examples
    --------
    >>> check_alpha("0.46369"), check_alpha(0.5)
    (Fraction(46369, 100000), Fraction(1, 2))
    """
    return core_checks.check_alpha(alpha, name, maximum=ALPHA_MAX, where=_WHERE)


def check_alpha_range(lo, hi):
    """Refuse an α-range that ends above ``ALPHA_MAX`` (its ends are checked by ``real_range``).

    Examples
    --------
    >>> check_alpha_range(Fraction(1, 2), Fraction(3, 5)) is None
    True
    """
    if hi > ALPHA_MAX:
        raise ValueError(f"alpha_range ends at {float(hi):g}, above the supported α ≤ {ALPHA_MAX} of "
                         f"{_WHERE}")


def check_level(problem):
    """The traced ``problem`` (:func:`~trackstab_exact.instability.problem.problem_for`) when its level
    ηM (a vehicle's static mass) lies in ``ETA_M_RANGE``; else a one-line ValueError naming eta_M
    and the range.

    Examples
    --------
    >>> from trackstab_exact.instability.problem import problem_for
    >>> check_level(problem_for(60)).level
    Fraction(60, 1)
    """
    lo, hi = ETA_M_RANGE
    if not lo <= problem.level <= hi:
        what = "eta_M" if problem.kind == "rigid" else "eta_M (the vehicle's static mass)"
        raise ValueError(f"{what} = {float(problem.level):.6g} is outside the supported range [{float(lo):g}, "
                         f"{float(hi):g}] of {_WHERE} (bounded time and certified answers)")
    return problem


@dataclass(frozen=True)
class MassSearch:
    """The checked arguments of a search for the instability of a mass ηM in an α-range."""

    params: TrackParams
    eta_M: Fraction
    lo: Fraction
    hi: Fraction
    digits: int
    problem: object = None  # the traced problem (TracedProblem) of the vehicle


def check_mass_search(params, eta_M, alpha_range, digits, kappa_c=None) -> MassSearch:
    """The arguments of :func:`mass_critical_velocity` / :func:`unstable_intervals`, checked;
    ``eta_M`` a mass ratio (with ``kappa_c``) or a vehicle object, whose level ηM is its static
    mass (:func:`~trackstab_exact.instability.problem.problem_for`).

    Examples
    --------
    >>> from trackstab_exact import TrackParams
    >>> P = TrackParams.preset("case4").with_damping("1e-2")
    >>> s = check_mass_search(P, 60, ("0.4", "0.5"), 12)
    >>> s.eta_M, s.lo, s.hi, s.digits
    (Fraction(60, 1), Fraction(2, 5), Fraction(1, 2), 12)
    """
    params = check_params(params)
    problem = check_level(problem_for(eta_M, kappa_c))
    lo, hi = real_range(alpha_range, "alpha_range", positive=True)
    check_alpha_range(lo, hi)
    return MassSearch(params, problem.level, lo, hi, check_digits(digits), problem)

"""What the atlas computes at one grid point, and the status of each answer.

Each quantity calls the package's public function for it and turns its answer — or its
refusal — into a small frozen record; a failure is recorded with the error text and never
stops the atlas.  Nothing here is computed by another route than the public one.

* force CV: :func:`~trackstab_exact.resonance.critical_velocities` (exact resultant route, every
  α certified to ``digits`` by an Arb enclosure); the lowest pair is a CV by construction
  (the kinds alternate CV, FCV, CV, … in α), stored with its branch (the paper's CV1/2/3).
* mass CV: :func:`~trackstab_exact.instability.mass_critical_velocity` for each ηM.
* intervals: :func:`~trackstab_exact.instability.unstable_intervals`, the number of α-intervals
  of instability in the searched range (by default up to α = 5).

The mass computations get the point's vehicle-side keywords (``kappa_c``, the contact spring;
:func:`~trackstab_exact.parameter_atlas.axes.point_vehicle`); the force CV does not depend on them.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction

from trackstab_exact.instability import IncompleteResultError, mass_critical_velocity, unstable_intervals
from trackstab_exact.params import TrackParams, exact_text
from trackstab_exact.resonance import critical_velocities, static_stability_limit_ok

__all__ = ["STATUS_NAMES", "OK", "NO_INSTABILITY", "UNSTABLE_AT_START", "PAST_BUCKLING", "INCOMPLETE", "FAILED",
           "NOT_COMPUTED", "QUANTITIES", "ForceCV", "MassCV", "IntervalCount", "PointResult",
           "compute_point"]

#: Status codes (CF ``flag_values`` 0…6, ``flag_meanings`` these names).  A point's overall
#: status is the largest code of its answers, so the order is also one of severity.
#: ``incomplete``: the function answered but says its answer rests on a piece it could not
#: resolve (an unresolved trace below the mass CV, counts that disagree); the value is stored
#: where there is one, and must not be read as complete.
STATUS_NAMES = ("not_computed", "ok", "no_instability_in_range", "unstable_at_range_start",
                "past_static_buckling", "incomplete", "failed")
NOT_COMPUTED, OK, NO_INSTABILITY, UNSTABLE_AT_START, PAST_BUCKLING, INCOMPLETE, FAILED = range(7)

#: The quantities an atlas can compute.
QUANTITIES = ("force_cv", "mass_cv", "intervals")

# the public functions' refusals that are answers, not failures (matched on their messages;
# a changed message degrades to "failed" with the text, never to a wrong status)
_NO_INSTABILITY_TEXT = "no instability"
_UNSTABLE_AT_START_TEXT = "already unstable at the lower end"


def _error_text(e: BaseException) -> str:
    return f"{type(e).__name__}: {e}"


def _f(x) -> float:
    """An optional stored float (an error bound): NaN for None or for a value that is not a
    real number, so that a new kind of field in a result never makes a finished point fail."""
    if x is None:
        return math.nan
    try:
        return float(x)
    except (TypeError, ValueError, OverflowError):
        return math.nan


@dataclass(frozen=True)
class ForceCV:
    """Lowest moving-force critical velocity at a point (``alpha`` NaN unless status is OK)."""

    status: int
    alpha: float = math.nan
    alpha_err: float = math.nan
    p: float = math.nan
    branch: int = 0
    label: str = ""
    n_resonances: int = 0
    error: str = ""


@dataclass(frozen=True)
class MassCV:
    """Mass critical velocity at a point for one ηM."""

    status: int
    alpha: float = math.nan
    alpha_err: float = math.nan
    q: float = math.nan
    N: int = -1
    guarantee: str = ""
    completeness: str = ""
    error: str = ""


@dataclass(frozen=True)
class IntervalCount:
    """Number of unstable α-intervals in the searched range for one ηM."""

    status: int
    n: int = -1
    checked: bool = False
    error: str = ""


@dataclass(frozen=True)
class PointResult:
    """Every answer at one grid point (``mass`` and ``intervals``: one entry per ηM)."""

    force: ForceCV | None
    mass: tuple
    intervals: tuple
    seconds: float
    cpu_seconds: float = math.nan

    @property
    def status(self) -> int:
        codes = [r.status for r in self._answers()]
        return max(codes) if codes else OK

    @property
    def error(self) -> str:
        return " | ".join(msg for msg in self._messages() if msg)

    def _answers(self):
        return ([self.force] if self.force is not None else []) + list(self.mass) + list(self.intervals)

    def _messages(self):
        if self.force is not None and self.force.error:
            yield f"force_cv: {self.force.error}"
        for r in self.mass:
            if r.error:
                yield f"mass_cv: {r.error}"
        for r in self.intervals:
            if r.error:
                yield f"intervals: {r.error}"


def force_cv_at(params: TrackParams, digits: int) -> ForceCV:
    try:
        table = critical_velocities(params, digits=digits)
    except Exception as e:  # a failed point never stops the atlas
        return ForceCV(FAILED, error=_error_text(e))
    r = table[0]
    return ForceCV(OK, float(r.alpha), _f(r.alpha_err), float(r.p), int(r.branch), r.label, len(table))


def _text(result, *names) -> str:
    """The first of these text fields the result has (older versions have none: "")."""
    for name in names:
        g = getattr(result, name, None)
        if g is not None:
            return str(g)
    return ""


def _mass_record(status: int, m, error: str = "") -> MassCV:
    try:
        alpha, q, n = float(m.alpha), float(m.q), int(m.unstable_components)
    except (TypeError, ValueError, AttributeError) as e:  # a result this code cannot read
        return MassCV(FAILED, error=f"{error} unreadable result: {_error_text(e)}".strip())
    return MassCV(status, alpha, _f(getattr(m, "alpha_err", None)), q, n,
                  _text(m, "certificate", "guarantee"), _text(m, "completeness"), error)


def _tag(eta_M, vehicle: dict) -> str:
    """``[eta_M=60]`` or ``[eta_M=60, kappa_c=100]``: where an error text comes from (a vehicle
    given as ``eta_M`` named by its description)."""
    def text(v):
        return v.describe() if hasattr(v, "describe") else exact_text(v)

    return "[" + ", ".join(f"{k}={text(v)}" for k, v in {"eta_M": eta_M, **vehicle}.items()) + "]"


def mass_cv_at(params: TrackParams, eta_M: Fraction, alpha_range: tuple, digits: int,
               vehicle: dict | None = None) -> MassCV:
    """The mass CV at ``params`` for ``eta_M`` (``vehicle``: keywords such as ``kappa_c``)."""
    vehicle = vehicle or {}
    tag = _tag(eta_M, vehicle)
    try:
        m = mass_critical_velocity(params, eta_M, alpha_range, digits=digits, executor="serial",
                                   progress=False, **vehicle)
    except IncompleteResultError as e:  # an answer that rests on an unresolved piece: kept, marked
        text = f"{tag} {_error_text(e)}"
        return _mass_record(INCOMPLETE, e.partial, text) if e.partial is not None else MassCV(INCOMPLETE, error=text)
    except ValueError as e:
        text = str(e)
        if text.startswith(_NO_INSTABILITY_TEXT):
            return MassCV(NO_INSTABILITY)
        if _UNSTABLE_AT_START_TEXT in text:
            return MassCV(UNSTABLE_AT_START)
        return MassCV(FAILED, error=f"{tag} {_error_text(e)}")
    except Exception as e:
        return MassCV(FAILED, error=f"{tag} {_error_text(e)}")
    if getattr(m, "complete", True) is False:
        return _mass_record(INCOMPLETE, m, f"{tag} the result says it is not complete: {_text(m, 'completeness')}")
    return _mass_record(OK, m)


def intervals_at(params: TrackParams, eta_M: Fraction, alpha_range: tuple, digits: int,
                 vehicle: dict | None = None) -> IntervalCount:
    """The number of unstable α-intervals at ``params`` for ``eta_M`` (``vehicle``: keywords such
    as ``kappa_c``)."""
    vehicle = vehicle or {}
    tag = _tag(eta_M, vehicle)
    try:
        iv = unstable_intervals(params, eta_M, alpha_range, digits=digits, executor="serial", progress=False,
                                **vehicle)
    except Exception as e:
        return IntervalCount(FAILED, error=f"{tag} {_error_text(e)}")
    complete = getattr(iv, "complete", True)
    if iv.checked and complete:
        return IntervalCount(OK, len(iv), True)
    why = []
    if not iv.checked:
        why.append("the argument principle or the crossing directions disagree with the branch count")
    if not complete:
        why.append(f"{len(getattr(iv, 'unresolved', ()))} unresolved trace(s)")
    return IntervalCount(INCOMPLETE, len(iv), bool(iv.checked), f"{tag} not complete: {'; '.join(why)}")


def compute_point(params: TrackParams, quantities: tuple, eta_M: tuple, alpha_range: tuple,
                  digits: int, vehicle: dict | None = None) -> PointResult:
    """Every requested quantity at one parameter set; never raises for a bad point.

    ``vehicle`` holds the keywords of the mass computations at the point (``{"kappa_c": κc}``
    for a contact spring; None or empty: rigid contact).

    Past the static buckling limit (ηN too large: :func:`static_stability_limit_ok` is False)
    neither a moving force nor a moving mass has a steady state to lose stability from, and
    every answer gets the status ``past_static_buckling`` without further work.  (The exact
    test is made first, or — when the force CV is asked for, which makes it itself — only when
    the force CV failed, to tell buckling from a failure.)
    """
    t0, c0 = time.perf_counter(), time.process_time()
    force = force_cv_at(params, digits) if "force_cv" in quantities else None
    if force is None or force.status == FAILED:
        try:
            stable, why = static_stability_limit_ok(params), ""
        except Exception as e:
            stable, why = None, _error_text(e)
        if stable is not True:
            status = PAST_BUCKLING if stable is False else FAILED
            force = ForceCV(status, error=why) if "force_cv" in quantities else None
            mass = tuple(MassCV(status, error=why) for _ in eta_M) if "mass_cv" in quantities else ()
            ivs = tuple(IntervalCount(status, error=why) for _ in eta_M) if "intervals" in quantities else ()
            return PointResult(force, mass, ivs, time.perf_counter() - t0, time.process_time() - c0)
    mass = tuple(mass_cv_at(params, e, alpha_range, digits, vehicle) for e in eta_M) \
        if "mass_cv" in quantities else ()
    ivs = tuple(intervals_at(params, e, alpha_range, digits, vehicle) for e in eta_M) \
        if "intervals" in quantities else ()
    return PointResult(force, mass, ivs, time.perf_counter() - t0, time.process_time() - c0)

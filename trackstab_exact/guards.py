"""Guards for invalid physics, shared by every public function: static buckling, missing damping.

Static buckling
---------------
With an axial compression ηN (Eq. 14, compression positive) the static stiffness matrix of the
track (Eq. 67) is S(p) = [[p⁴ − 4ηN p² + 4κp, −4κp, 0], [−κp, κb + κp, −κb], [0, −κb, c(p)]]
with c(p) = ηs p² + κb + 1, so with u = p²

    det S(p) = B(u) (u² − 4 ηN u + 4 κp) − 4 κp² c(u),    B(u) = (κb + κp) c(u) − κb² > 0,

and det S(p) > 0 for every p > 0 exactly when ηN < ηN,cr with the **static buckling load**

    ηN,cr = min_{u>0} h(u),    h(u) = u/4 + κp κb (c(u) − κb) / (u B(u))

(h → ∞ at both ends).  Without ballast shear (ηs = 0) this is ηN,cr = √κ_eff with
1/κ_eff = 1/κp + 1/κb + 1, the classical N_cr = 2√(k_eff EI) of a beam on a Winkler
foundation.  At or above ηN,cr the lowest branch ϖ_1(p)² of Eq. 68 is ≤ 0 on a band of p: the
track buckles under the axial force and no moving-load result (flexibility, stability,
instability lines, critical velocities, time series, steady state) has a meaning, so every
public function refuses such parameters at once with :class:`BucklingError`.

The decision uses the exact test :func:`static_stability_limit_ok` (certified real-root isolation
of det S over the rationals, from the generated F of Eq. 33 at α = 0); ηN,cr in the message is
the minimum of h in mpmath (30 digits).  :func:`check_params` is the argument check of every
public function: a TrackParams, statically stable unless asked otherwise.
"""

from __future__ import annotations

from fractions import Fraction

import flint
import mpmath

from trackstab_exact import _generated as gen
from trackstab_exact.core.numbers import fraction_to_fmpq
from trackstab_exact.core.polyroots import positive_real_roots
from trackstab_exact.core.precision import PRECISION_CAP, escalate
from trackstab_exact.errors import AccuracyWarning, BucklingError
from trackstab_exact.params import TrackParams, short_text
from trackstab_exact.core.caches import memoized, register

__all__ = ["BucklingError", "AccuracyWarning", "check_params", "buckling_load", "static_stability_limit_ok",
           "require_static_stability", "require_damped", "buckling_message"]


def check_params(params, *, stable: bool = True) -> TrackParams:
    """``params`` if it is a TrackParams (ValueError naming ``params`` otherwise).

    With ``stable`` (default) also refuse buckled parameters (:func:`require_static_stability`,
    a ``BucklingError``).

    >>> check_params(TrackParams.preset("case1")).mu_s
    Fraction(6, 1)
    """
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
    if stable:
        require_static_stability(params)
    return params


def static_stability_limit_ok(params: TrackParams) -> bool:
    """True when det S(p) > 0 for every p ≥ 0, i.e. all three branches ϖ_k(p)² > 0 (Eq. 67).

    False when the axial compression ηN exceeds the static buckling limit of the beam on its
    foundation for some wavenumber (the moving-force problem then has no meaning).  det S(p̄)
    is F(p̄, ᾱ = 0) of the generated undamped F (Eq. 33); the test isolates its positive real
    roots exactly (certified, escalating from 64 bits).

    >>> static_stability_limit_ok(TrackParams.preset("case1")), static_stability_limit_ok(
    ...     TrackParams.preset("case1").with_(eta_N=5))
    (True, False)
    """
    params = check_params(params, stable=False)
    rows = gen.F_undamped(*params.as_tuple())            # row j: the coefficients in ᾱ of p̄^j
    e0 = flint.fmpq_poly([fraction_to_fmpq(Fraction(row[0])) if len(row) else 0 for row in rows])  # det S(p̄)
    if e0.degree() <= 0:
        return True
    sqf = e0 / e0.gcd(e0.derivative())
    # 0 is never a root (det S(0) = 4κpκb), so 64 bits decide at once in practice
    return escalate(lambda bits: not positive_real_roots(sqf), None, start_bits=64, cap=PRECISION_CAP,
                    what="static_stability_limit_ok")


def _h(P, u):
    kp, kb, es = (mpmath.mpf(x.numerator) / x.denominator for x in (P.kappa_p, P.kappa_b, P.eta_s))
    c = es * u + kb + 1
    B = (kb + kp) * c - kb * kb
    return u / 4 + kp * kb * (c - kb) / (u * B)


@memoized("guards: buckling load", maxsize=256)
def _buckling_point(params: TrackParams) -> tuple:
    """(ηN,cr, p*) as mpf at 30 digits: the minimum of h over u = p² > 0 and where it is."""
    with mpmath.workdps(40):
        # coarse scan in log u, then golden-section search on the bracket around the minimum
        grid = [mpmath.mpf(10) ** (k / mpmath.mpf(20)) for k in range(-240, 241)]
        vals = [_h(params, u) for u in grid]
        i = min(range(len(vals)), key=vals.__getitem__)
        lo, hi = mpmath.log(grid[max(i - 1, 0)]), mpmath.log(grid[min(i + 1, len(grid) - 1)])
        g = (mpmath.sqrt(5) - 1) / 2
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        fa, fb = _h(params, mpmath.exp(a)), _h(params, mpmath.exp(b))
        for _ in range(200):
            if fa < fb:
                hi, b, fb = b, a, fa
                a = hi - g * (hi - lo)
                fa = _h(params, mpmath.exp(a))
            else:
                lo, a, fa = a, b, fb
                b = lo + g * (hi - lo)
                fb = _h(params, mpmath.exp(b))
            if hi - lo < mpmath.mpf(10) ** -32:
                break
        u = mpmath.exp((lo + hi) / 2)
        return +_h(params, u), mpmath.sqrt(u)


def buckling_load(params: TrackParams) -> float:
    """The static buckling load ηN,cr of the track (module docstring), as a float.

    ``params.eta_N`` itself does not enter: ηN,cr depends on κp, κb, ηs only.  The track is
    statically stable exactly when ``params.eta_N < buckling_load(params)``.

    >>> from trackstab_exact import TrackParams
    >>> round(buckling_load(TrackParams.preset("case4")), 6)   # √κ_eff, κ_eff = 3/133
    0.150188
    """
    params = check_params(params, stable=False)
    return float(_buckling_point(params.with_(eta_N=0))[0])


def buckling_message(params: TrackParams) -> str:
    """The one message every public function gives for buckled parameters."""
    ecr, pstar = _buckling_point(params.with_(eta_N=0))
    return (f"the axial force ratio ηN = {short_text(params.eta_N)} (eta_N) is at or beyond the static "
            f"buckling load of this track, ηN,cr = {mpmath.nstr(ecr, 8)} (det S(p) ≤ 0 near "
            f"p ≈ {mpmath.nstr(pstar, 4)}: the compressed rail buckles on its foundation, so a "
            f"moving load on it has no meaning); use eta_N < {mpmath.nstr(ecr, 6)}")


@memoized("guards: static stability", maxsize=1024)
def _statically_stable(params: TrackParams) -> bool:
    if params.eta_N <= 0:
        return True
    return static_stability_limit_ok(params)


def require_static_stability(params: TrackParams) -> TrackParams:
    """Return ``params`` or raise :class:`BucklingError` when ηN ≥ ηN,cr (det S(p) ≤ 0, some p > 0).

    Cached per parameter set (TrackParams is hashable), so calling it on every public entry
    costs a dictionary look-up.
    """
    if params is _LAST_STABLE[0]:  # (the single-point calls of a continuation: no hashing)
        return params
    if not _statically_stable(params):
        raise BucklingError(buckling_message(params))
    _LAST_STABLE[0] = params
    return params


#: the parameter set last found statically stable, by identity
_LAST_STABLE = [None]
register("guards: last statically stable parameters", lambda: _LAST_STABLE.__setitem__(0, None),
         lambda: int(_LAST_STABLE[0] is not None))


def require_damped(params: TrackParams, what: str) -> None:
    """Refuse an undamped model where the result needs damping (Green's route, time series)."""
    if params.undamped:
        raise ValueError(
            f"{what} needs a damped model (eta_p, eta_b, eta_f not all 0): without damping the "
            "roots of H sit on the imaginary axis for real q and Z(α, iq) is singular; use "
            "params.with_damping(small) (the paper's limit of vanishing damping)")


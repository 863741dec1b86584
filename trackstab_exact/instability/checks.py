"""Argument checks of the instability analysis: damped, statically stable parameters in the supported damping range; α in the supported range; digits."""

from __future__ import annotations

from fractions import Fraction

from trackstab_exact._numbers import real_arg
from trackstab_exact.guards import require_static_stability
from trackstab_exact.params import TrackParams

from .settings import ALPHA_MAX, DAMPING_RANGE


def check_params(params) -> TrackParams:
    if not isinstance(params, TrackParams):
        raise ValueError(f"params must be a TrackParams, got {type(params).__name__}")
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
                f"{float(hi):g}] of the instability analysis (below it the singular structure of K "
                "is finer than the bounded-time search resolves) — use params.with_damping(eta)")
    return require_static_stability(params)


def check_alpha(alpha, name="alpha") -> Fraction:
    a = real_arg(alpha, name, positive=True)
    if a > ALPHA_MAX:
        raise ValueError(f"{name} = {float(a):g} is above the supported α ≤ {ALPHA_MAX} of the "
                         "instability analysis")
    return a


def check_alpha_range(lo, hi):
    if hi > ALPHA_MAX:
        raise ValueError(f"alpha_range ends at {float(hi):g}, above the supported α ≤ {ALPHA_MAX} of "
                         "the instability analysis")


def check_digits(digits):
    try:
        d = int(digits)
    except (TypeError, ValueError):
        raise ValueError(f"digits must be a positive integer, got {digits!r}") from None
    if d < 1 or d != digits:
        raise ValueError(f"digits must be a positive integer, got {digits!r}")
    return d

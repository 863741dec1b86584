"""Hypothesis strategies shared by the test modules (the paper's Table 2 ranges)."""

from __future__ import annotations

import math
from fractions import Fraction

from hypothesis import assume, strategies as st

from trackstab_exact import TrackParams, static_stability_limit_ok


def _decimal(lo: float, hi: float, *, log: bool = False, sig: int = 4):
    """A short decimal in [lo, hi] as an exact Fraction (log-uniform if ``log``)."""

    def make(u: float) -> Fraction:
        x = math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo))) if log else lo + u * (hi - lo)
        f = Fraction(f"{x:.{sig}g}")
        return min(max(f, Fraction(repr(lo))), Fraction(repr(hi)))

    return st.floats(0, 1, allow_nan=False).map(make)


@st.composite
def track_params(draw, damping=(0.0, 0.1), eta_N=(-0.3, 0.3), eta_s=(0.0, 70.0), allow_buckled=True):
    """TrackParams inside Table 2 (μs 1–6, μb 2–45, κp 0.03–42000, κb 0.04–6000, ηs 0–70).

    ``allow_buckled=False`` keeps only statically stable sets (ηN below the buckling load): the
    moving-load functions refuse the others (trackstab_exact.guards).
    """
    mu_s = draw(_decimal(1, 6))
    mu_b = draw(_decimal(2, 45))
    kappa_p = draw(_decimal(0.03, 42000, log=True))
    kappa_b = draw(_decimal(0.04, 6000, log=True))
    es = draw(st.one_of(st.just(Fraction(0)), _decimal(max(eta_s[0], 1e-3), eta_s[1], log=True))) \
        if eta_s[1] > 0 else Fraction(0)
    eN = draw(st.one_of(st.just(Fraction(0)), _decimal(*eta_N))) if eta_N != (0, 0) else Fraction(0)
    if damping is None or damping[1] == 0:
        dp = db = df = Fraction(0)
    else:
        d = _decimal(max(damping[0], 1e-10), damping[1], log=True)
        dp, db, df = draw(d), draw(d), draw(d)
    P = TrackParams(mu_s, mu_b, kappa_p, kappa_b, es, eN, dp, db, df)
    if not allow_buckled:
        assume(static_stability_limit_ok(P))
    return P


def small_rationals(lo=-5, hi=5, sig=4):
    return _decimal_signed(lo, hi, sig)


def _decimal_signed(lo, hi, sig):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False).map(lambda x: Fraction(f"{x:.{sig}g}"))

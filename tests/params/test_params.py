"""TrackParams: exact storage, validation, presets, physical conversion (Eqs. 10–15)."""

from __future__ import annotations

import math
from fractions import Fraction

import flint
import mpmath
import pytest
from hypothesis import given

from strategies import track_params
from trackstab_exact import PRESETS, TrackParams


@pytest.mark.parametrize("value", ["0.8", 0.8, "4/5", Fraction(4, 5), mpmath.mpf("0.8"), flint.fmpq(4, 5)])
def test_inputs_are_exact(value):
    P = TrackParams(mu_s=1, mu_b=2, kappa_p=value, kappa_b=1)
    assert P.kappa_p == Fraction(4, 5)
    assert isinstance(P.kappa_p, Fraction)


@pytest.mark.parametrize("name,bad", [
    ("mu_s", 0), ("mu_s", -1), ("mu_b", "-2"), ("kappa_p", 0), ("kappa_b", -0.5),
    ("eta_s", -0.1), ("eta_p", -1e-6), ("eta_b", "-1/3"), ("eta_f", -2),
    ("mu_s", float("nan")), ("kappa_b", float("inf")), ("eta_N", float("-inf")),
    ("eta_p", "abc"), ("mu_b", True), ("eta_N", complex(0, 1)),
])
def test_invalid_parameter_names_itself(name, bad):
    kw = dict(mu_s=1, mu_b=2, kappa_p=1, kappa_b=1)
    kw[name] = bad
    with pytest.raises(ValueError, match=name):
        TrackParams(**kw)


def test_eta_N_any_sign():
    assert TrackParams(1, 2, 1, 1, eta_N="-0.3").eta_N == Fraction(-3, 10)


def test_presets_match_paper():
    t = TrackParams.preset("track")
    assert (t.mu_s, t.mu_b, t.kappa_p, t.kappa_b, t.eta_s) == (Fraction(19, 5), 16, Fraction(4, 5), Fraction(9, 5), Fraction(7, 10))
    assert t.damping == (Fraction(22, 10000), Fraction(18, 10000), Fraction(9, 10000))
    table3 = {1: (6, 35, 300, 7, 0), 2: (6, 35, 30, 7, 0), 3: (6, 5, Fraction(3, 100), 3, 0),
              4: (3, 10, Fraction(3, 100), Fraction(1, 10), 0)}
    for k, vals in table3.items():
        P = TrackParams.preset(f"case{k}")
        assert (P.mu_s, P.mu_b, P.kappa_p, P.kappa_b, P.eta_s) == vals
        assert P.undamped
    assert set(PRESETS) == {"track", "case1", "case2", "case3", "case4"}
    with pytest.raises(ValueError, match="unknown preset"):
        TrackParams.preset("case9")


def test_with_damping_and_with_():
    P = TrackParams.preset("case4").with_damping("1e-6")
    assert P.damping == (Fraction(1, 10**6),) * 3
    assert P.with_(kappa_p=8).kappa_p == 8
    with pytest.raises(ValueError, match="eta"):
        P.with_damping(-1)
    with pytest.raises(ValueError, match="unknown parameter"):
        P.with_(kappa=1)
    with pytest.raises(ValueError, match="kappa_p"):
        P.with_(kappa_p=-1)


@given(track_params())
def test_frozen_hashable_roundtrip(P):
    assert TrackParams(**P.as_dict()) == P
    assert hash(P) == hash(TrackParams(**P.as_dict()))
    assert eval(repr(P), {"TrackParams": TrackParams}) == P
    with pytest.raises(Exception):
        P.mu_s = 1  # frozen


def test_from_physical_inverts_eqs_10_15():
    EI, m, kf = 6.4e6, 60, 50e6
    res = TrackParams.from_physical(EI=EI, m=m, m_s=228, m_b=960, k_p=40e6, k_b=90e6, k_f=kf,
                                    k_s=2 * 0.7 * math.sqrt(kf * EI), c_p=2.2e-3 * 2 * math.sqrt(m * kf),
                                    c_b=0, c_f=0, N=0)
    P, chi, v_ref = res
    assert P.mu_s == Fraction(228, 60) and P.kappa_p == Fraction(4, 5)
    assert abs(float(P.eta_s) - 0.7) < 1e-12 and abs(float(P.eta_p) - 2.2e-3) < 1e-12
    assert abs(float(chi) - (kf / (4 * EI)) ** 0.25) < 1e-12
    assert abs(float(v_ref) - (4 * kf * EI / m**2) ** 0.25) < 1e-9
    assert abs(float(res.velocity_kmh(1)) - 3.6 * float(v_ref)) < 1e-9
    assert abs(float(res.alpha_of(float(v_ref))) - 1) < 1e-12
    with pytest.raises(ValueError, match="k_f"):
        TrackParams.from_physical(EI=EI, m=m, m_s=1, m_b=1, k_p=1, k_b=1, k_f=0)
    with pytest.raises(ValueError, match="c_b"):
        TrackParams.from_physical(EI=EI, m=m, m_s=1, m_b=1, k_p=1, k_b=1, k_f=1, c_b=-1)


def test_kappa_eff_and_ranges():
    P = TrackParams(1, 2, 1, 1)
    assert P.kappa_eff == Fraction(1, 3)
    assert TrackParams.preset("track").in_table2()


def test_numpy_scalars_are_read_like_floats():
    import numpy as np

    from trackstab_exact.core.numbers import to_fraction

    assert to_fraction(np.float64(0.8)) == Fraction(4, 5)
    assert to_fraction(np.float32(0.5)) == Fraction(1, 2)
    assert TrackParams(mu_s=np.float64(3.8), mu_b=2, kappa_p=1, kappa_b=1).mu_s == Fraction(19, 5)

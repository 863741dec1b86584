"""Physical units on every output: the scales of PhysicalScaling (time, frequency, length,
deflection, force, mass, stiffness) against hand-computed values for the Table 1 track of the
README's example, their round trips and exactness, and the physical columns of every result's
to_physical (one helper, results.physical_records, names carrying their unit)."""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest

import trackstab_exact as ts
from trackstab_exact import TrackParams
from trackstab_exact.instability.lines import InstabilityBranch
from trackstab_exact.params import GRAVITY, UnitConversion, exact_root, velocity_conversions
from trackstab_exact.results import PHYSICAL_COLUMNS, physical_records

# the README's physical-units example (Table 1 ranges): EI, m, m_s, m_b, k_p, k_b, k_f in SI
PHYS = dict(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6", k_f="60e6")
DAMPED = dict(PHYS, c_p=2000, c_b=2000, c_f=2000)

# by hand, from the definitions (the paper's Eqs. 10–15)
CHI = (60e6 / (4 * 6.4e6)) ** 0.25                 # χ = (k_f/4EI)^(1/4) = (75/32)^(1/4) 1/m
V_REF = (4 * 60e6 * 6.4e6 / 60 ** 2) ** 0.25       # v_ref = (4 k_f EI/m²)^(1/4) m/s
RATE = math.sqrt(60e6 / 60)                        # χ v_ref = √(k_f/m) = 1000 1/s
P_10T = 10000 * 9.81                               # the weight of 10 t, N


@pytest.fixture(scope="module")
def sc():
    return TrackParams.from_physical(**DAMPED)


# ------------------------------------------------------------------------------ the scales
def test_scales_by_hand(sc):
    assert CHI * V_REF == pytest.approx(1000, rel=1e-14)
    assert sc.time_scale == Fraction(1, 1000)                          # √(m/k_f), exact
    assert sc.frequency_scale == 1000                                  # √(k_f/m), exact
    assert float(sc.length_scale) == pytest.approx(1 / CHI, rel=1e-15)
    assert float(sc.mass_scale) == pytest.approx(60 / CHI, rel=1e-15)  # 48.49 kg per unit ηM
    assert float(sc.stiffness_scale) == pytest.approx(60e6 / CHI, rel=1e-15)
    assert float(sc.deflection_scale(P_10T)) == pytest.approx(P_10T * CHI / (2 * 60e6), rel=1e-15)


def test_conversions_by_hand(sc):
    assert sc.time_s(250) == Fraction(1, 4) and sc.time_s("0.001") == Fraction(1, 10 ** 6)
    assert sc.tau_of("0.25") == 250
    assert sc.frequency_rad_s("0.5") == 500
    assert float(sc.frequency_hz(1)) == pytest.approx(RATE / (2 * math.pi), rel=1e-15)   # 159.15 Hz
    assert float(sc.q_of_hz(50)) == pytest.approx(2 * math.pi * 50 / RATE, rel=1e-15)
    assert float(sc.length_m(2)) == pytest.approx(2 / CHI, rel=1e-15)
    assert float(sc.wavelength_m("1.456")) == pytest.approx(2 * math.pi / (1.456 * CHI), rel=1e-15)
    assert sc.weight_of(10000) == Fraction(98100) and GRAVITY == Fraction("9.81")
    assert float(sc.deflection_mm(1, P_10T)) == pytest.approx(1000 * P_10T * CHI / 1.2e8, rel=1e-15)  # 1.01 mm
    assert sc.force_n("0.5", 98100) == 49050                          # exact
    assert float(sc.mass_of_eta_M(60)) == pytest.approx(60 * 60 / CHI, rel=1e-15)
    assert float(sc.weight_of_eta_M(60)) == pytest.approx(60 * 60 / CHI * 9.81, rel=1e-15)
    assert float(sc.alpha_of_kmh(200)) == pytest.approx(200 / 3.6 / V_REF, rel=1e-15)
    assert float(sc.velocity_kmh("0.5")) == pytest.approx(1.8 * V_REF, rel=1e-15)


def test_conversions_are_exact_or_at_the_scalings_digits():
    """Rational scales stay Fractions; irrational ones are mpmath values good to digits + 10."""
    sc = TrackParams.from_physical(**dict(PHYS, k_f="50e6"), digits=40)    # √(m/k_f) irrational
    assert isinstance(sc.time_scale, mpmath.mpf)
    with mpmath.workdps(80):
        t_exact = 3 * mpmath.sqrt(mpmath.mpf(60) / 50e6)
        assert abs(sc.time_s(3) - t_exact) < mpmath.mpf(10) ** -48 * t_exact
        w_exact = 98100 * mpmath.root(mpmath.mpf(50e6) / (4 * mpmath.mpf(6.4e6)), 4) / (2 * 50e6)
        assert abs(sc.deflection_mm("0.3", 98100) - 300 * w_exact) < mpmath.mpf(10) ** -48 * 300 * w_exact
        f_exact = mpmath.sqrt(mpmath.mpf(50e6) / 60) / (2 * mpmath.pi)
        assert abs(sc.frequency_hz("0.7") - f_exact * mpmath.mpf("0.7")) < mpmath.mpf(10) ** -48 * f_exact
    sc2 = TrackParams.from_physical(EI=1, m=1, m_s=1, m_b=1, k_p=1, k_b=1, k_f=4)   # χ = 1 exactly
    assert sc2.length_scale == 1 and sc2.mass_scale == 1 and sc2.deflection_scale(8) == 1
    assert exact_root(Fraction(16, 81), 4) == Fraction(2, 3) and exact_root(Fraction(3), 4) is None
    assert exact_root(Fraction(10 ** 40 + 1) ** 2, 2) == 10 ** 40 + 1


def test_arrays_give_float_arrays(sc):
    t = sc.time_s(np.array([0.0, 500.0, 1000.0]))
    assert t.dtype == float and np.array_equal(t, [0, 0.5, 1])
    np.testing.assert_allclose(sc.deflection_mm([0.5, 1.0], P_10T), np.array([0.5, 1]) * 1000 * P_10T * CHI / 1.2e8,
                               rtol=1e-15)


def _close(a, b, rel=mpmath.mpf(10) ** -35) -> bool:
    """|a − b| ≤ rel |b| in mpmath at 60 digits (pytest.approx reads mpf values as floats)."""
    with mpmath.workdps(60):
        a, b = mpmath.mpf(a) if not isinstance(a, Fraction) else mpmath.mpf(a.numerator) / a.denominator, \
            mpmath.mpf(b)
        return abs(a - b) <= rel * abs(b)


def test_round_trips(sc):
    assert sc.tau_of(sc.time_s("123.4")) == Fraction("123.4")
    assert _close(sc.xi_of(sc.length_m("0.7")), "0.7")
    assert _close(sc.q_of_hz(sc.frequency_hz("0.03")), "0.03")
    assert _close(sc.w_of_mm(sc.deflection_mm("1.25", 5e4), 5e4), "1.25")
    assert _close(sc.mass_of_eta_M(sc.eta_M_of_mass(1000)), 1000)
    assert _close(sc.alpha_of_kmh(sc.velocity_kmh("0.25")), "0.25")
    assert _close(sc.alpha_of(sc.velocity_mps("0.25")), "0.25")
    assert _close(sc.k_c_of(sc.kappa_c_of("1e9")), "1e9")
    assert _close(sc.c_s_of(sc.eta_d_of("2e4")), "2e4")


def test_bad_inputs_are_refused(sc):
    with pytest.raises(ValueError, match="load"):
        sc.deflection_mm(1, 0)
    with pytest.raises(ValueError, match="mass"):
        sc.weight_of(-5)
    with pytest.raises(ValueError, match="nonzero"):
        sc.wavelength_m(0)
    bare = ts.PhysicalScaling(sc.params, sc.chi, sc.v_ref)          # no inputs: χ, v_ref only
    assert float(bare.time_s(1000)) == pytest.approx(1.0, rel=1e-14)
    with pytest.raises(ValueError, match="does not hold m"):
        bare.mass_of_eta_M(60)


# ------------------------------------------------------------------------------ the helper
def test_physical_records_is_one_helper():
    conv = {"time": (UnitConversion("s", Fraction(1, 1000)),), "deflection": (UnitConversion("mm", 2),),
            **velocity_conversions(Fraction(800))}
    rows = physical_records([{"tau": 10.0, "w": Fraction(1, 2), "alpha": "0.25", "N": 2}, None], conv,
                            [{"alpha": Fraction(1, 4)}, None])
    assert rows[1] is None
    assert list(rows[0]) == ["tau", "t_s", "w", "w_mm", "alpha", "speed_mps", "speed_kmh", "N"]
    assert rows[0]["t_s"] == 0.01 and rows[0]["w_mm"] == 1                   # float; exact Fraction
    assert rows[0]["speed_mps"] == Fraction(200) and rows[0]["speed_kmh"] == Fraction(720)
    assert all(name.rsplit("_", 1)[0] for name, _ in PHYSICAL_COLUMNS.values())


# ------------------------------------------------------------------------------ every result
def _cols(view) -> list:
    return list(view.to_records()[0])


def _after(cols, first, *then):
    i = cols.index(first)
    return cols[i + 1:i + 1 + len(then)] == list(then)


def test_mass_critical_velocity_and_intervals(sc):
    P = sc.params
    mc = ts.MassCriticalVelocity(P, Fraction(60), mpmath.mpf("0.447082277833485"),
                                 mpmath.mpf("0.00676871462559844"), 15, 2, 1e-20, (Fraction(1, 20), Fraction(5)))
    view = mc.to_physical(sc)
    cols = _cols(view)
    assert _after(cols, "alpha", "speed_mps", "speed_kmh") and _after(cols, "eta_M", "mass_kg")
    assert _after(cols, "q", "f_Hz")
    r = view.to_records()[0]
    assert float(r["speed_kmh"]) == pytest.approx(0.447082277833485 * V_REF * 3.6, rel=1e-14)
    assert float(r["mass_kg"]) == pytest.approx(60 * 60 / CHI, rel=1e-14)
    assert float(r["f_Hz"]) == pytest.approx(0.00676871462559844 * RATE / (2 * math.pi), rel=1e-14)
    assert "kg" in view.table_title
    ends = mpmath.mpf("0.447082277833485"), mpmath.mpf("0.447102440003711")
    iv = ts.UnstableIntervals(P, Fraction(60), (Fraction(1, 20), Fraction(5)), (ts.UnstableInterval(*ends, 2),),
                              15, True)
    cols = _cols(iv.to_physical(sc))
    assert _after(cols, "alpha_lo", "speed_lo_mps", "speed_lo_kmh")
    assert _after(cols, "alpha_hi", "speed_hi_mps", "speed_hi_kmh")
    assert iv.to_physical(sc).table_rows()[0]["speed_lo_mps"] == mpmath.nstr(
        mpmath.mpf("0.447082277833485") * sc.v_ref, 15)
    assert iv.to_physical(sc).to_records()[0]["speed_lo_mps"] == float(mpmath.nstr(mpmath.mpf("0.447082277833485") * sc.v_ref, 15))


def test_instability_lines(sc):
    b = InstabilityBranch(alpha=np.array([0.4, 0.45, 0.5]), q=np.array([0.01, 0.02, 0.03]),
                          eta_M=np.array([100.0, 60.0, 80.0]), sign=np.array([-1, -1, -1]), closed=False,
                          ends=("alpha_min", "alpha_max"), end_alpha=(0.4, 0.5))
    lines = ts.InstabilityLines(sc.params, (Fraction(2, 5), Fraction(1, 2)), 1000.0, (b,), (0.4, 0.5))
    cols = _cols(lines.to_physical(sc))
    assert _after(cols, "alpha_min", "speed_min_mps", "speed_min_kmh") and _after(cols, "eta_M_min", "mass_min_kg")
    assert _after(cols, "start_alpha", "start_speed_mps", "start_speed_kmh")
    samples = lines.to_physical(sc, samples=True)
    r = samples.to_records()[1]
    assert r["speed_kmh"] == pytest.approx(0.45 * V_REF * 3.6, rel=1e-14)
    assert r["mass_kg"] == pytest.approx(60 * 60 / CHI, rel=1e-14)
    assert r["f_Hz"] == pytest.approx(0.02 * RATE / (2 * math.pi), rel=1e-14)
    assert len(samples.to_records()) == 3


def test_resonance_table(sc):
    view = ts.critical_velocities(sc.params, digits=15).to_physical(sc)
    cols = _cols(view)
    assert _after(cols, "alpha", "speed_mps", "speed_kmh") and _after(cols, "p", "wavelength_m")
    r, res = view.to_records()[0], view.resonances[0]
    assert float(r["wavelength_m"]) == pytest.approx(2 * math.pi / (float(res.p) * CHI), rel=1e-14)
    head = view.to_csv().splitlines()[0]
    assert "speed_kmh" in head and "wavelength_m" in head


def test_time_series_in_seconds_and_millimetres(sc):
    P = sc.params
    taus = np.linspace(0, 40, 9)
    s = ts.sam_time_series(P, "0.5", 60, taus, "1e-2", "5", "5e-3")
    view = s.to_physical(sc)                             # load: the weight of the mass
    cols = _cols(view)
    assert cols == ["tau", "t_s", "w", "w_mm"]
    weight = 60 * 60 / CHI * 9.81
    rows = view.to_records()
    assert [r["t_s"] for r in rows] == pytest.approx(taus / 1000, rel=1e-15)
    w_st_mm = 1000 * weight * CHI / (2 * 60e6)
    assert [r["w_mm"] for r in rows] == pytest.approx(np.asarray(s) * w_st_mm, rel=1e-14)
    assert float(view.load) == pytest.approx(weight, rel=1e-14) and "w_st" in view.table_title
    # an explicit load, and a series computed for ηC = 2: the load is ηC times the unit force
    two = ts.sam_time_series(P, "0.5", 60, taus, "1e-2", "5", "5e-3", eta_C=2)
    r2 = two.to_physical(sc, load=2e5).to_records()
    assert [r["w_mm"] for r in r2] == pytest.approx(np.asarray(two) * 1000 * 1e5 * CHI / 1.2e8, rel=1e-14)
    head = view.to_csv().splitlines()[0]
    assert head == "tau,t_s,w,w_mm"


def test_green_time_series(sc):
    g = ts.green_time_series(sc.params, "0.5", 60, 500, 5, 0.025)
    view = g.to_physical(sc, load=P_10T)
    assert _cols(view) == ["tau", "t_s", "w", "w_mm", "z", "z_mm", "contact_force", "contact_force_N"]
    r = view.to_records()[-1]
    assert r["contact_force_N"] == pytest.approx(g.contact_force[-1] * P_10T, rel=1e-14)
    assert r["z_mm"] == pytest.approx(g.z[-1] * 1000 * P_10T * CHI / 1.2e8, rel=1e-14)
    assert r["t_s"] == pytest.approx(5 / 1000, rel=1e-15)


def test_d_decomposition_and_stability(sc):
    d = ts.d_decomposition(sc.params, "0.5", 60)
    cols = _cols(d.to_physical(sc))
    assert _after(cols, "alpha", "speed_mps", "speed_kmh") and _after(cols, "eta_M", "mass_kg")
    assert _after(cols, "closest_q", "closest_f_Hz") and _after(cols, "kappa_c", "k_c_N_per_m")
    n = ts.stability(sc.params, "0.5", 60)
    cols = _cols(n.to_physical(sc))
    assert _after(cols, "alpha", "speed_mps", "speed_kmh") and _after(cols, "eta_M", "mass_kg")


def test_steady_results_need_a_load(sc):
    shape = ts.steady_shape(sc.params, 0.5, np.linspace(-4, 4, 5))
    with pytest.raises(ValueError, match="load="):
        shape.to_physical(sc)
    view = shape.to_physical(sc, load=P_10T)
    assert _cols(view) == ["xi", "x_m", "w", "w_mm", "u_s", "u_s_mm", "u_b", "u_b_mm"]
    r = view.to_records()[0]
    assert r["x_m"] == pytest.approx(-4 / CHI, rel=1e-14)
    assert r["w_mm"] == pytest.approx(shape.w[0] * 1000 * P_10T * CHI / 1.2e8, rel=1e-14)


def test_a_bare_v_ref_converts_speeds_only(sc):
    n = ts.stability(sc.params, "0.5", 60)
    assert _cols(n.to_physical(808)) == ["alpha", "speed_mps", "speed_kmh", "eta_M", "N", "verdict", "method"]
    assert n.to_physical(808).table_rows()[0]["speed_kmh"] == "1454.4"
    assert n.to_physical(808).to_records()[0]["speed_kmh"] == 1454.4
    with pytest.raises(ValueError, match="no velocity ratio"):
        ts.finite_beam_modes(TrackParams.preset("case1"), 20, n_modes=2).to_physical(808)


def test_the_other_results(sc):
    """Every result with a dimensional column converts it, through the same helper."""
    P = sc.params
    flex = ts.flexibility(P, 0.5, np.array([0.1, 0.2])).to_physical(sc)
    assert _after(_cols(flex), "alpha", "speed_mps", "speed_kmh") and _after(_cols(flex), "q", "f_Hz")
    sweep = ts.parametric_sweep(P, [0.3, 0.5], verify=False).to_physical(sc, load=P_10T)
    assert _after(_cols(sweep), "w_max", "w_max_mm") and _after(_cols(sweep), "xi_max", "x_max_m")
    beam = ts.finite_beam_response(P.undamped_copy(), 0.5, length=40, n_modes=5).to_physical(sc, load=P_10T)
    assert _cols(beam) == ["tau", "t_s", "x", "x_m", "w", "w_mm", "u_s", "u_s_mm", "u_b", "u_b_mm"]
    modes = ts.finite_beam_modes(P.undamped_copy(), 40, n_modes=2).to_physical(sc)
    assert _after(_cols(modes), "p", "wavelength_m") and _after(_cols(modes), "omega_1", "f_1_Hz")
    r = modes.to_records()[0]
    assert r["wavelength_m"] == pytest.approx(2 * 40 / CHI, rel=1e-12)        # p = π/L̃: the half-wave 2L
    growth = ts.contact_growth_rates(P, "0.5", 60, [1000]).to_physical(sc)
    assert _after(_cols(growth), "growth_rate", "growth_rate_1_per_s")
    assert _after(_cols(growth), "kappa_c", "k_c_N_per_m")

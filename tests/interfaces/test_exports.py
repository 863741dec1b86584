"""Results users can keep (issue 12): numeric frames, decimal CSVs that load back as numbers."""

from __future__ import annotations

import io
from fractions import Fraction

import mpmath
import numpy as np
import pytest

import trackstab_exact as ts
from trackstab_exact import TrackParams

pd = pytest.importorskip("pandas")

CASE4 = TrackParams.preset("case4").with_damping("1e-6")


def _mass_cv(eta_M=Fraction(3, 5)):
    """A MassCriticalVelocity as mass_critical_velocity returns it (built directly: no tracing)."""
    with mpmath.workdps(30):
        a = mpmath.mpf("0.447082277833484866122309474511")
        q = mpmath.mpf("0.00676871462559844122")
    return ts.MassCriticalVelocity(CASE4, eta_M, a, q, 25, 2, 1e-30, (Fraction(1, 20), Fraction(5)))


def test_resonance_frame_is_numeric_with_exact_strings():
    t = ts.critical_velocities(TrackParams.preset("case4"), digits=30)
    df = t.to_frame()
    assert df["alpha"].dtype == np.float64 and df["p"].dtype == np.float64
    assert df["branch"].dtype == np.int64 and df["#"].dtype == np.int64
    assert df["alpha"].iloc[0] == pytest.approx(float(t[0].alpha), rel=1e-15)
    assert df["alpha_exact"].iloc[0] == t.to_records()[0]["alpha"] and len(df["alpha_exact"].iloc[0]) == 32
    with mpmath.workdps(40):
        assert abs(mpmath.mpf(df["alpha_exact"].iloc[0]) - t[0].alpha) < mpmath.mpf(10) ** -30


def test_mass_critical_velocity_frame_and_csv():
    r = _mass_cv()
    df = r.to_frame()
    assert df["eta_M"].dtype == np.float64 and df["eta_M"].iloc[0] == 0.6
    assert df["alpha"].dtype == np.float64 and df["alpha_exact"].iloc[0].startswith("0.4470822778334848661223")
    text = r.to_csv()
    assert "3/5" not in text and text.splitlines()[1].startswith("0.6,")
    back = pd.read_csv(io.StringIO(text))
    assert all(back[c].dtype.kind in "fib" for c in back.columns)  # numbers and the `complete` flag


def test_csv_never_writes_fractions(tmp_path):
    """Exact inputs (Fractions) are written as decimals; non-terminating ones to 30 digits."""
    iv = ts.UnstableIntervals(CASE4, Fraction(1, 3), (Fraction(1, 20), Fraction(5)),
                              (ts.UnstableInterval(mpmath.mpf("0.4517"), Fraction(5), 2),), 15, True)
    f = tmp_path / "iv.csv"
    text = iv.to_csv(f)
    assert f.read_text() == text and "/" not in text
    assert text.splitlines()[0] == "alpha_lo,lo_err,alpha_hi,hi_err,N"
    assert text.splitlines()[1] == "0.4517,0.0,5,0.0,2"
    assert _mass_cv(Fraction(1, 3)).to_csv().splitlines()[1].startswith("0.333333333333333333333333333333,")
    P = TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6", k_f="60e6",
                                  c_p=50000).params
    df = pd.DataFrame(P.to_records())
    assert df["value"].dtype == np.float64 and not any("/" in v for v in df["exact"])


def test_float_columns_round_trip_through_csv():
    P = TrackParams.preset("case3").with_damping("0.01")
    d = ts.d_decomposition(P, "0.46369", 60)
    df = pd.read_csv(io.StringIO(d.to_csv()))
    assert df["closest_distance"].iloc[0] == d.closest_distance          # repr: every bit
    assert df["closest_q"].iloc[0] == d.closest_q
    g = ts.green_time_series(P, "0.46369", 60, None, 20, 0.05)
    back = pd.read_csv(io.StringIO(g.to_csv()))
    assert np.array_equal(back["w"].to_numpy(), g.w) and len(back) == g.tau.size


def test_frames_of_time_series_and_arrays_are_numeric():
    P = TrackParams.preset("case3").with_damping("0.01")
    g = ts.green_time_series(P, "0.46369", 60, 94, 20, 0.05).to_frame()
    assert list(g.dtypes.unique()) == [np.dtype("float64")]
    s = ts.sam_time_series(P, "0.46369", 60, np.arange(0.0, 50, 5.0)).to_frame()
    assert list(s.columns) == ["tau", "w"] and list(s.dtypes.unique()) == [np.dtype("float64")]
    K = ts.flexibility(P, 0.46, np.linspace(0.1, 1, 5)).to_frame()
    assert list(K.columns) == ["alpha", "q", "Re K", "Im K"] and list(K.dtypes.unique()) == [np.dtype("float64")]
    n = ts.stability(P, "0.46369", 60).to_frame()
    assert n["N"].dtype == np.int64 and n["alpha"].dtype == np.float64

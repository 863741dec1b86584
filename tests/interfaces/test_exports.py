"""Results users can keep: numeric records and frames, decimal CSVs that load back as numbers."""

from __future__ import annotations

import io
from fractions import Fraction

import mpmath
import numpy as np
import pytest

import trackstab_exact as ts
from trackstab_exact import TrackParams
from trackstab_exact.records import numeric_cell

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
    assert df["alpha_exact"].iloc[0] == t.to_records()[0]["alpha_exact"] == t.table_rows()[0]["alpha"] and len(df["alpha_exact"].iloc[0]) == 32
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
    assert text.splitlines()[0] == "alpha_lo,lo_err,alpha_hi,hi_err,N,lo_is_range_start,hi_is_range_end"
    assert text.splitlines()[1] == "0.4517,0.0,5,0.0,2,False,True"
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


def _intervals():
    ends = mpmath.mpf("0.447082277833485"), mpmath.mpf("0.447102440003711")
    return ts.UnstableIntervals(CASE4, Fraction(60), (Fraction(1, 20), Fraction(5)),
                                (ts.UnstableInterval(*ends, 2, 1e-20, 1e-20),
                                 ts.UnstableInterval(mpmath.mpf("0.451710491628608"), Fraction(5), 2, 1e-20, 0.0)),
                                15, True)


@pytest.mark.parametrize("make", [
    lambda: ts.critical_velocities(TrackParams.preset("case4"), digits=30),
    _mass_cv,
    _intervals,
    lambda: ts.stability(CASE4, "0.5", 60),
    lambda: ts.stability(CASE4, "0.5", 60).to_physical(808),
], ids=["resonances", "mass_cv", "intervals", "stability", "physical"])
def test_records_are_numbers_and_equal_the_frame(make):
    """to_records() gives numbers (arithmetic works on every numeric column) and the exact text of
    a value a float does not hold in ``<name>_exact``; it equals the frame's rows."""
    res = make()
    recs, rows = res.to_records(), res.table_rows()
    assert len(recs) == len(rows) > 0
    for rec, row in zip(recs, rows):
        for k, v in row.items():
            kind = numeric_cell(v)[0]
            if kind in ("real", "int"):
                assert isinstance(rec[k], (int, float)) and not isinstance(rec[k], bool)
                assert rec[k] * 2 == 2 * float(rec[k]) or rec[k] != rec[k]        # numbers, not text
                if f"{k}_exact" in rec:
                    assert float(mpmath.mpf(rec[f"{k}_exact"])) == pytest.approx(rec[k], rel=1e-15, abs=0)
            elif kind is None:
                assert rec[k] == v                                             # text passes through
    frame = res.to_frame()
    assert list(frame.columns) == list(recs[0])
    for rec, frow in zip(recs, frame.to_dict("records")):
        assert all(rec[k] == frow[k] or (rec[k] != rec[k] and frow[k] != frow[k]) for k in rec)


def test_long_alpha_keeps_its_digits_in_exact():
    rec = _mass_cv().to_records()[0]
    assert rec["alpha"] == float(mpmath.mpf("0.447082277833484866122309474511"))
    assert rec["alpha_exact"].startswith("0.4470822778334848661223") and rec["alpha"] * 2 > 0.89


def test_interval_ends_at_the_range_end_are_marked():
    """An end of the searched range (exact, error 0) is not a crossing: the records say so."""
    recs = _intervals().to_records()
    assert [r["hi_is_range_end"] for r in recs] == [False, True]
    assert [r["lo_is_range_start"] for r in recs] == [False, False]
    assert recs[1]["alpha_hi"] == 5.0 and recs[0]["alpha_lo"] * 2 == pytest.approx(0.89416455566697)
    whole = ts.UnstableIntervals(CASE4, Fraction(60), (Fraction(1, 20), Fraction(5)),
                                 (ts.UnstableInterval(Fraction(1, 20), Fraction(5), 2),), 15, True)
    assert whole.to_records()[0]["lo_is_range_start"] and whole.to_records()[0]["hi_is_range_end"]

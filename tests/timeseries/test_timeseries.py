"""Tests of trackstab_exact.timeseries: the semi-analytical series of Eq. 120 (Sec. 5.5).

Checks named by the paper: w̃(0, 0) ≈ 0, independence of a, q_max and dq, the long-time value
4 ηC K(0, 0)/π of a stable motion; plus the symmetry that turns the Bromwich integral into the
half-line form of Eq. 120, and the agreement of the residue and Green's routes for K.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from reference_values import CASE3_STABILITY, FIG21
import trackstab_exact as ts
from trackstab_exact import TrackParams, flexibility

CASE3 = TrackParams.preset("case3").with_damping(CASE3_STABILITY["damping"])
A3 = CASE3_STABILITY["stable"]
EM = CASE3_STABILITY["eta_M"]


def test_zero_at_tau_zero_and_convergence_table():
    taus = np.arange(0.0, 501, 5.0)
    settings = [("1e-3", "2.5", "1e-4"), ("2e-3", "2.5", "1e-4"), ("5e-4", "2.5", "1e-4"),
                ("1e-3", "5", "1e-4"), ("1e-3", "2.5", "5e-5")]
    c = ts.sam_convergence(CASE3, A3, EM, taus, settings)
    rows = c.to_records()
    assert len(rows) == len(settings)
    for r in rows:
        assert abs(r["w(0)"]) < 1e-4 * c.final_value           # w̃(0, 0) ≈ 0
        assert r["rms_diff_rel"] < 1e-5                          # independent of a, q_max, dq
    # the truncation at q_max is the main error at τ = 0 (tail W ~ 2i/(ηM q³) is oscillatory)
    assert abs(rows[3]["w(0)"]) < abs(rows[0]["w(0)"])
    assert "rms_diff_rel" in str(c)


def test_long_time_value_of_a_stable_motion():
    """Final-value theorem: w̃(0, τ → ∞) = 4 ηC K(0, 0)/π (strongly damped, stable case)."""
    P = TrackParams.preset("case3").with_damping("0.1")
    assert ts.d_decomposition(P, "0.3", 5).stable
    w = ts.sam_time_series(P, "0.3", 5, [1500.0, 2000.0], "1e-3", "5", "1e-4")
    final = 4 * flexibility(P, 0.3, 0.0).real / math.pi
    assert np.all(np.abs(w - final) < 1e-5 * final)
    # ηC scales the response linearly
    w2 = ts.sam_time_series(P, "0.3", 5, [2000.0], "1e-3", "5", "1e-4", eta_C="2")
    assert abs(w2[0] - 2 * w[1]) < 1e-9 * abs(w2[0])


def test_half_line_form_equals_bromwich_integral():
    """Eq. 120's half-line form = the full Bromwich integral (W(−ia − q_r) = conj W(−ia + q_r))."""
    a, dq, qm = 1e-3, 2e-4, 2.5
    qr = np.arange(-int(round(qm / dq)), int(round(qm / dq)) + 1) * dq
    W = ts.sam_transform(CASE3, A3, EM, qr - 1j * a)
    m = qr.size // 2
    assert np.allclose(W[:m][::-1], np.conj(W[m + 1:]), rtol=1e-10, atol=0)
    wts = np.full(qr.size, dq)
    wts[0] = wts[-1] = dq / 2
    for tau in [0.0, 37.0, 400.0]:
        full = (np.exp(a * tau) / (2 * np.pi) * np.sum(wts * W * np.exp(1j * qr * tau))).real
        half = ts.sam_time_series(CASE3, A3, EM, [tau], a, qm, dq)[0]
        assert abs(full - half) < 1e-10 * max(1.0, abs(half))


def test_residue_and_green_routes_agree():
    taus = np.array([0.0, 10.0, 123.4, 500.0])
    w1 = ts.sam_time_series(CASE3, A3, EM, taus, "1e-3", "2.5", "2e-4")
    w2 = ts.sam_time_series(CASE3, A3, EM, taus, "1e-3", "2.5", "2e-4", method="green")
    assert np.abs(w1 - w2).max() < 1e-9 * np.abs(w1).max()


def test_transform_is_eq38():
    q = np.array([0.3 - 1e-3j, 1.7 - 0.2j])
    K = flexibility(CASE3, float(A3), q)
    W = ts.sam_transform(CASE3, A3, EM, q)
    assert np.allclose(W, 4 * K / (1j * q * (np.pi - 2 * EM * q * q * K)), rtol=1e-13)


def test_shapes_and_order_independence():
    taus = np.array([[50.0, 5.0], [0.0, 250.0]])
    w = ts.sam_time_series(CASE3, A3, EM, taus, "1e-3", "2.5", "2e-4")
    assert w.shape == taus.shape
    w1 = ts.sam_time_series(CASE3, A3, EM, taus.ravel()[::-1], "1e-3", "2.5", "2e-4", chunk=5000)
    assert np.allclose(w.ravel()[::-1], w1, rtol=1e-12, atol=1e-12)


@pytest.mark.slow
def test_paper_settings_fig21b():
    """The paper's settings for Fig. 21b (a = 1e-4, dq = 5e-5, q_r ≤ 2.5: 50,000 values)."""
    taus = np.arange(0.0, 5001, 5.0)
    w = ts.sam_time_series(CASE3, FIG21["alpha"], EM, taus, FIG21["a"], FIG21["q_max"], FIG21["dq"])
    assert abs(w[0]) < 1e-4
    w2 = ts.sam_time_series(CASE3, FIG21["alpha"], EM, taus, "2e-4", "5", "2.5e-5")
    assert np.sqrt(np.mean((w - w2) ** 2)) / np.sqrt(np.mean(w ** 2)) < 1e-5


@pytest.mark.parametrize("kw", [dict(a=0), dict(a=-1e-3), dict(q_max=0), dict(dq=0), dict(dq=10),
                                dict(taus=[-1.0]), dict(taus=[float("nan")]), dict(method="x"),
                                dict(alpha=0), dict(eta_M=-1)])
def test_bad_arguments(kw):
    args = dict(params=CASE3, alpha=A3, eta_M=EM, taus=[0.0, 1.0], a="1e-3", q_max="2.5", dq="1e-3")
    method = kw.pop("method", "residue")
    args.update(kw)
    with pytest.raises(ValueError):
        ts.sam_time_series(args["params"], args["alpha"], args["eta_M"], args["taus"], args["a"],
                           args["q_max"], args["dq"], method=method)


def test_cli_timeseries(tmp_path, capsys):
    from trackstab_exact.cli import main

    f, png = tmp_path / "w.csv", tmp_path / "w.png"
    assert main(["timeseries", "--preset", "case3", "--damping", "0.01", "--alpha", "0.46369", "--eta-M", "60",
                 "--tau-max", "100", "--green", "9425.049", "rigid", "--sam", "--a", "1e-3", "--dq", "2e-4",
                 "--csv", str(f), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "rms_diff_vs_SAM_%" in out and f.exists() and png.exists()
    lines = f.read_text().strip().splitlines()
    assert lines[0] == "tau,SAM,GFM_kc_9425.049,GFM_kc_rigid" and len(lines) == 22
    assert main(["timeseries", "--preset", "case3", "--damping", "0.01", "--alpha", "0.46369", "--eta-M", "60",
                 "--tau-max", "100"]) == 2

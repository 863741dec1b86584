"""Guards for invalid physics and bad input: static buckling refused at once by every
public function with one message, errors in the caller's words, time-series steps checked."""

from __future__ import annotations

import math
import re
import warnings
from fractions import Fraction

import mpmath
import numpy as np
import pytest

import trackstab_exact as ts
from trackstab_exact import TrackParams
from trackstab_exact.cli import main

BUCKLED = TrackParams.preset("case4").with_damping("1e-3").with_(eta_N=5)
CASE3 = TrackParams.preset("case3").with_damping("0.01")

PUBLIC = {
    "flexibility": lambda P: ts.flexibility(P, 0.45, 0.05),
    "flexibility digits": lambda P: ts.flexibility(P, "0.45", "0.05", digits=20),
    "stability": lambda P: ts.stability(P, "0.45", 60),
    "instability_points": lambda P: ts.instability_points(P, "0.45"),
    "instability_lines": lambda P: ts.instability_lines(P, ("0.4", "0.5"), 100),
    "mass_critical_velocity": lambda P: ts.mass_critical_velocity(P, 60),
    "unstable_intervals": lambda P: ts.unstable_intervals(P, 60),
    "branch_points": lambda P: ts.branch_points(P, "0.45"),
    "d_decomposition": lambda P: ts.d_decomposition(P, "0.45", 60),
    "green_sum": lambda P: ts.green_sum(P, "0.45", 1j),
    "green_flexibility": lambda P: ts.green_flexibility(P, "0.45", 0.1),
    "z_function": lambda P: ts.z_function(P, "0.45", 1j, 60),
    "green_kernel": lambda P: ts.green_kernel(P, "0.45", 0.1, 10),
    "green_time_series": lambda P: ts.green_time_series(P, "0.45", 60, None, 10, 0.1),
    "green_stability_limit": lambda P: ts.green_stability_limit(P, 60, "0.4", "0.5"),
    "contact_growth_rates": lambda P: ts.contact_growth_rates(P, "0.45", 60, [100], q0=0.1),
    "sam_transform": lambda P: ts.sam_transform(P, "0.45", 60, [0.1 - 1e-3j]),
    "sam_time_series": lambda P: ts.sam_time_series(P, "0.45", 60, [0.0, 1.0]),
    "steady_deflection": lambda P: ts.steady_deflection(P, 0.45),
    "steady_shape": lambda P: ts.steady_shape(P, 0.45, [0.0, 1.0]),
    "parametric_sweep": lambda P: ts.parametric_sweep(P, [0.3, 0.4]),
    "pseudocritical_velocities": lambda P: ts.pseudocritical_velocities(P),
    "pseudocritical_candidates": lambda P: ts.pseudocritical_candidates(P),
    "critical_velocities": lambda P: ts.critical_velocities(P),
    "modal_critical_velocities": lambda P: ts.modal_critical_velocities(P),
    "finite_beam_modes": lambda P: ts.finite_beam_modes(P.undamped_copy(), 50),
}


# ------------------------------------------------------------------------------ buckling
def test_buckling_load_is_sqrt_kappa_eff_without_shear():
    for name in ("case1", "case2", "case3", "case4"):
        P = TrackParams.preset(name)
        assert ts.buckling_load(P) == pytest.approx(math.sqrt(P.kappa_eff), rel=1e-14)
    # just below it everything still computes
    P = TrackParams.preset("case4").with_damping("1e-3").with_(eta_N="0.15")   # ηN,cr = 0.150188
    assert np.isfinite(ts.flexibility(P, 0.45, 0.05))


@pytest.mark.parametrize("name", ["case3", "track"])
def test_buckling_load_agrees_with_the_exact_test(name):
    """Just below ηN,cr det S(p) > 0 for all p > 0 (exact test), just above it is not (ηs > 0 too)."""
    P = TrackParams.preset(name).with_(eta_s="0.7")
    from trackstab_exact.guards import _buckling_point

    ecr = _buckling_point(P)[0]
    with mpmath.workdps(40):
        lo, hi = (Fraction(mpmath.nstr(ecr * (1 + s * mpmath.mpf(10) ** -25), 38)) for s in (-1, 1))
    assert ts.static_stability_limit_ok(P.with_(eta_N=lo))
    assert not ts.static_stability_limit_ok(P.with_(eta_N=hi))


@pytest.mark.parametrize("name", sorted(PUBLIC))
def test_every_public_function_refuses_buckled_params(name):
    with pytest.raises(ts.BucklingError) as e:
        PUBLIC[name](BUCKLED)
    msg = str(e.value)
    assert "ηN = 5" in msg and "ηN,cr = 0.15018785" in msg and "buckl" in msg


def test_one_message_for_all():
    msgs = set()
    for name, f in PUBLIC.items():
        if name == "finite_beam_modes":
            continue
        try:
            f(BUCKLED)
        except ts.BucklingError as e:
            msgs.add(str(e))
    assert len(msgs) == 1


# ------------------------------------------------------------------------------ caller's language
def test_api_and_cli_words_for_missing_damping(capsys):
    P = TrackParams.preset("case4")
    with pytest.raises(ValueError, match=r"with_damping\("):
        ts.stability(P, "0.45", 60)
    assert main(["critical", "--preset", "case4", "--eta-M", "60"]) == 2
    err = capsys.readouterr().err
    assert "--damping" in err and "with_damping" not in err and len(err.strip().splitlines()) == 1


def test_api_and_cli_words_for_radiation(capsys):
    P = TrackParams.preset("case4")
    with pytest.raises(ts.PoleOnRealAxisError, match="radiation=True"):
        ts.flexibility(P, "0.45", "0.1", digits=15)
    assert main(["flexibility", "--preset", "case4", "--alpha", "0.45", "--q", "0.1", "--digits", "15"]) == 2
    err = capsys.readouterr().err
    assert "--radiation" in err and "radiation=True" not in err


def test_cli_buckling_in_its_words(capsys):
    assert main(["flexibility", "--preset", "case4", "--damping", "1e-3", "--eta-N", "5", "--alpha", "0.45",
                 "--q", "0.05"]) == 2
    err = capsys.readouterr().err
    assert "use --eta-N < 0.150188" in err


def test_bad_values_are_named(capsys):
    assert main(["flexibility", "--preset", "case4", "--damping", "1e-3", "--alpha", "0.45", "--q", "abc"]) == 2
    assert "--q" in capsys.readouterr().err
    assert main(["flexibility", "--preset", "case4", "--damping", "1e-3", "--alpha", "x", "--q", "0.1"]) == 2
    assert "--alpha" in capsys.readouterr().err
    P = TrackParams.preset("case4").with_damping("1e-3")
    for f in (lambda: ts.flexibility(P, "abc", 0.1), lambda: ts.flexibility(P, 0.4, ["abc", 0.1]),
              lambda: ts.stability(P, np.float64(-1), 60), lambda: ts.d_decomposition(P, np.str_("x"), 60)):
        with pytest.raises(ValueError) as e:
            f()
        assert "np." not in str(e.value) and ("'abc'" in str(e.value) or "-1.0" in str(e.value)
                                              or "'x'" in str(e.value))


def test_unwritable_outputs_are_one_line_errors(tmp_path, capsys):
    base = ["flexibility", "--preset", "case4", "--damping", "1e-3", "--alpha", "0.45", "--q", "0.1"]
    for opt in ("--csv", "--plot"):
        assert main(base + [opt, str(tmp_path / "missing" / "out.png")]) == 2
        err = capsys.readouterr().err
        assert opt in err and "does not exist" in err and "Traceback" not in err
    assert main(base + ["--csv", str(tmp_path)]) == 2          # a folder
    assert "folder" in capsys.readouterr().err


# ------------------------------------------------------------------------------ time steps
def test_coarse_green_step_warns_with_the_step_needed():
    """Δτ = 5 at κc = 94 (one step per contact period): far off, and the warning says so."""
    with pytest.warns(ts.AccuracyWarning, match=r"use dtau ≤ 0\.\d+") as w:
        r = ts.green_time_series(CASE3, "0.46369", 60, 94, 1000, 5)
    assert r.dtau_error > r.rtol and 0 < r.dtau_needed < 1
    assert "Δτ error" in str(r)
    need = float(re.search(r"use dtau ≤ ([0-9.e-]+)", str(w[0].message)).group(1))
    assert need == pytest.approx(r.dtau_needed, rel=1e-2)


def test_fine_green_step_is_quiet_and_the_estimate_is_honest():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ts.AccuracyWarning)
        fine = ts.green_time_series(CASE3, "0.46369", 60, 94, 400, 0.05)
    ref = ts.green_time_series(CASE3, "0.46369", 60, 94, 400, 0.0125, check=False)
    true = np.max(np.abs(fine.w - ref.at(fine.tau))) / np.max(np.abs(ref.w))
    assert fine.dtau_error <= fine.rtol
    assert true <= 2 * fine.dtau_error        # the estimate does not hide the error


def test_coarse_sam_step_warns_with_the_step_needed():
    taus = np.arange(0.0, 3001, 50.0)
    with pytest.warns(ts.AccuracyWarning, match=r"dq = 0\.005 .*use dq ≤ 0\.000\d+"):
        s = ts.sam_time_series(CASE3, "0.46369", 60, taus, "1e-3", "2.5", "5e-3")
    assert not s.ok and s.dq_needed < 2 * math.pi / 3000
    with warnings.catch_warnings():
        warnings.simplefilter("error", ts.AccuracyWarning)
        good = ts.sam_time_series(CASE3, "0.46369", 60, taus, "1e-3", "2.5", s.dq_needed)
    ref = ts.sam_time_series(CASE3, "0.46369", 60, taus, "1e-3", "2.5", "5e-5")
    assert np.max(np.abs(good - ref)) / np.max(np.abs(ref)) < 1e-3 < np.max(np.abs(s - ref)) / np.max(np.abs(ref))


def test_short_q_max_warns():
    with pytest.warns(ts.AccuracyWarning, match="q_max"):
        ts.sam_time_series(CASE3, "0.46369", 60, [0.0, 10.0], "1e-3", "0.3", "1e-4")


def test_undamped_sam_refused_like_green():
    P = TrackParams.preset("case3")
    with pytest.raises(ValueError) as g:
        ts.green_time_series(P, "0.46369", 60, None, 10, 0.1)
    with pytest.raises(ValueError) as s:
        ts.sam_time_series(P, "0.46369", 60, [0.0, 10.0])
    assert str(s.value).replace("sam_time_series", "X") == str(g.value).replace("green_kernel", "X")


def test_cli_timeseries_warning(capsys):
    assert main(["timeseries", "--preset", "case3", "--damping", "0.01", "--alpha", "0.46369", "--eta-M", "60",
                 "--tau-max", "500", "--green", "94", "--dtau", "5"]) == 0
    err = capsys.readouterr().err
    assert "warning" in err and "--dtau ≤" in err

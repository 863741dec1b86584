"""``trackstab timeseries`` with a contact spring in the semi-analytical series (``--sam KC ...``)."""

from __future__ import annotations

import csv

import pytest

from trackstab_exact.cli import main

CASE3 = ["timeseries", "--preset", "case3", "--damping", "0.01", "--eta-M", "60"]


def _table(out: str) -> dict:
    """Rows of the printed summary by their first cell (columns split on runs of two spaces)."""
    lines = out.splitlines()
    head = next(i for i, ln in enumerate(lines) if ln.startswith("kappa_c"))
    names = lines[head].split()
    rows = {}
    for ln in lines[head + 2:]:
        if not ln.strip() or ln.startswith("wrote"):
            break
        cells = [c.strip() for c in ln.split("  ") if c.strip()]
        rows[cells[0]] = cells
    return {"names": names, **rows}


def test_sam_with_a_spring_matches_the_bilateral_green_run(tmp_path, capsys):
    f = tmp_path / "w.csv"
    assert main([*CASE3, "--alpha", "0.46369", "--tau-max", "100", "--green", "94.25049", "--bilateral",
                 "--sam", "94.25049", "rigid", "--a", "1e-3", "--dq", "2e-4", "--csv", str(f)]) == 0
    cap = capsys.readouterr()
    assert "warning" not in cap.err
    t = _table(cap.out)
    assert t["names"][-2:] == ["rms_diff_vs_SAM_%", "SAM_ref"]
    green = t["94.25049"]
    assert green[-1] == "94.25049" and float(green[-2]) < 0.01          # compared with the same κc: 5e-4 %
    assert len(green) == len(t["names"]) - 1                             # contact_lost_steps empty (linear spring)
    assert "SAM (κc = 94.25049)" in t and "SAM (rigid)" in t
    rows = list(csv.reader(f.open()))
    assert rows[0] == ["tau", "SAM_kc_94.25049", "SAM", "GFM_kc_94.25049"] and len(rows) == 22
    last = [float(x) for x in rows[-1]]
    assert abs(last[1] - last[3]) < 1e-4 * abs(last[1]) and abs(last[1] - last[2]) > 1e-3 * abs(last[1])


def test_green_run_without_a_matching_sam_is_compared_with_the_rigid_one(capsys):
    assert main([*CASE3, "--alpha", "0.46369", "--tau-max", "50", "--green", "9425.049",
                 "--sam", "rigid", "94.25049", "--a", "1e-3", "--dq", "2e-4"]) == 0
    t = _table(capsys.readouterr().out)
    assert t["9425.049"][-1] == "rigid"
    assert t["SAM (rigid)"][-1] == "0" and t["SAM (κc = 94.25049)"][-1] != "0"   # only the reference is 0


def test_loss_of_contact_against_the_linear_spring_is_reported(capsys):
    """α = 0.5 grows at 7.2e-3 and the mass lifts off (τ ≈ 92): the unilateral run is another model."""
    argv = [*CASE3, "--alpha", "0.5", "--tau-max", "150", "--green", "2000", "--dtau", "0.05",
            "--sam", "2000", "--a", "0.02", "--dq", "0.01"]
    assert main(argv) == 0
    cap = capsys.readouterr()
    assert "loses contact on" in cap.err and "--bilateral" in cap.err and len(cap.err.splitlines()) == 1
    assert main([*argv, "--bilateral"]) == 0
    cap = capsys.readouterr()
    assert cap.err == ""
    assert float(_table(cap.out)["2000"][-2]) < 0.1                     # 0.03 %: the same model


def test_abscissa_below_the_growth_rate_warns(capsys):
    """κc = 5 grows at 2.2e-4 > the default a = 1e-4."""
    assert main([*CASE3, "--alpha", "0.46369", "--tau-max", "20", "--sam", "5"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("trackstab timeseries: warning: sam_time_series:") and "right of the contour" in err


@pytest.mark.parametrize("extra, message", [
    (["--sam", "94", "94.0"], "--sam lists the contact '94.0' twice (as '94')"),
    (["--sam", "rigid", "RIGID"], "--sam lists the contact 'RIGID' twice"),
    (["--green", "5", "5"], "--green lists the contact '5' twice"),
    (["--sam", "0"], "--sam: '0' is not a contact stiffness: give κc > 0 or 'rigid'"),
    (["--sam", "soft"], "--sam: 'soft' is not a contact stiffness"),
    (["--green", "-5"], "--green: '-5' is not a contact stiffness"),
    (["--green", "5", "--a", "1e-3"], "--a is an option of --sam, which is not given"),
    (["--green", "5", "--dq", "1e-3"], "--dq is an option of --sam"),
    (["--sam", "--dtau", "0.01"], "--dtau is an option of --green KC ..., which is not given"),
    (["--sam", "5", "--bilateral"], "--bilateral is an option of --green"),
    ([], "give --green KC ... and/or --sam [KC ...]"),
])
def test_conflicting_or_bad_options_are_refused(extra, message, capsys):
    assert main([*CASE3, "--alpha", "0.46369", "--tau-max", "10", *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("trackstab timeseries: error: ") and message in err and len(err.splitlines()) == 1


def test_help_documents_the_rule(capsys):
    with pytest.raises(SystemExit):
        main(["timeseries", "--help"])
    out = " ".join(capsys.readouterr().out.split())
    assert "--sam [KC ...]" in out and "the semi-analytical series of the same κc if there is one" in out
    assert "linear (bilateral) model" in out


PHYS = ["--EI", "6.4e6", "--m", "60", "--m_s", "228", "--m_b", "960", "--k_p", "48e6", "--k_b", "108e6",
        "--k_f", "60e6", "--c_p", "2000", "--c_b", "2000", "--c_f", "2000"]


def test_physical_input_gives_seconds_and_millimetres(tmp_path, capsys):
    """With physical track data the series carry t in s and w in mm (the weight M g of the mass)
    next to τ and w̃: the CSV columns, the summary table and the plot's opposite axes."""
    import trackstab_exact as ts

    sc = ts.TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6", k_f="60e6",
                                      c_p=2000, c_b=2000, c_f=2000)
    f, png = tmp_path / "w.csv", tmp_path / "w.png"
    assert main(["timeseries", *PHYS, "--speed-kmh", "1400", "--mass", "3000", "--tau-max", "20", "--green", "rigid",
                 "--sam", "--a", "1e-2", "--csv", str(f), "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    t = _table(out)
    assert "w(last)_mm" in t["names"] and "static_mm" in t["names"] and " s; w in mm" in out
    rows = list(csv.DictReader(f.open()))
    assert list(rows[0])[:2] == ["tau", "t_s"] and "SAM_mm" in rows[0] and "GFM_kc_rigid_mm" in rows[0]
    eta_M = sc.eta_M_of_mass(3000)
    w_mm = float(sc.deflection_mm(1, sc.weight_of_eta_M(eta_M)))
    for r in rows[1:4]:
        assert float(r["t_s"]) == pytest.approx(float(sc.time_s(float(r["tau"]))), rel=1e-11)
        assert float(r["SAM_mm"]) == pytest.approx(float(r["SAM"]) * w_mm, rel=1e-11)
        assert float(r["GFM_kc_rigid_mm"]) == pytest.approx(float(r["GFM_kc_rigid"]) * w_mm, rel=1e-11)
    assert png.stat().st_size > 0


def test_dimensionless_input_has_no_physical_columns(tmp_path, capsys):
    f = tmp_path / "w.csv"
    assert main([*CASE3, "--alpha", "0.46369", "--tau-max", "10", "--sam", "--a", "1e-2", "--csv", str(f)]) == 0
    assert "_mm" not in capsys.readouterr().out and next(csv.reader(f.open())) == ["tau", "SAM"]

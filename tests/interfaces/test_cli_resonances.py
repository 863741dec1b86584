"""Tests of the ``trackstab critical-velocities`` subcommand (alias: ``resonances``)."""

from __future__ import annotations

import csv

from reference_values import TABLE3_LABELS, TABLE3_RESONANCES

from trackstab_exact.cli import main


def test_preset_table_csv_plot(tmp_path, capsys):
    out_csv, out_png = tmp_path / "r.csv", tmp_path / "r.png"
    rc = main(["critical-velocities", "--preset", "case3", "--digits", "20", "--csv", str(out_csv),
               "--plot", str(out_png), "--modal"])
    assert rc == 0
    text = capsys.readouterr().out
    for lab in TABLE3_LABELS["case3"]:
        assert lab in text
    assert "agree" in text and "DIFFER" not in text
    rows = list(csv.DictReader(out_csv.open()))
    assert [r["label"] for r in rows] == TABLE3_LABELS["case3"]
    assert [round(float(r["alpha"]), 3) for r in rows] == [a for a, _ in TABLE3_RESONANCES["case3"]]
    assert all(len(r["alpha"].replace("0.", "", 1)) == 20 for r in rows)
    assert out_png.stat().st_size > 10_000


def test_dimensionless_options(capsys):
    rc = main(["critical-velocities", "--mu-s", "3.8", "--mu-b", "16", "--kappa-p", "0.8", "--kappa-b", "1.8",
               "--eta-s", "0.7", "--digits", "12"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "0.983280637796" in out and "1.45580134328" in out


def test_physical_units_print_speeds(capsys):
    rc = main(["resonances", "--EI", "6.4e6", "--m", "60", "--m_s", "228", "--m_b", "960", "--k_p", "48e6",
               "--k_b", "108e6", "--k_f", "60e6", "--digits", "12"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "speed_mps" in out and "speed_kmh" in out and "v_ref" in out


def test_errors(capsys):
    assert main(["resonances", "--mu-s", "3"]) == 2
    assert "missing" in capsys.readouterr().err
    assert main(["resonances", "--preset", "case4", "--eta-N", "0.3"]) == 2
    assert "buckling" in capsys.readouterr().err
    assert main(["resonances", "--preset", "case4", "--digits", "0"]) == 2

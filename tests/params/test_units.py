"""Physical units through the whole question: the scaling, results in m/s and km/h,
the moving mass in kg, and the command line with physical input."""

from __future__ import annotations

import math
import re
from fractions import Fraction
from pathlib import Path

import mpmath
import pytest

import trackstab_exact as ts
from trackstab_exact import TrackParams
from trackstab_exact.cli import main

PHYS = dict(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6", k_f="60e6")
PHYS_CLI = ["--EI", "6.4e6", "--m", "60", "--m_s", "228", "--m_b", "960", "--k_p", "48e6", "--k_b", "108e6",
            "--k_f", "60e6"]
V_REF = (4 * 60e6 * 6.4e6 / 60 ** 2) ** 0.25      # Eq. 10, m/s
CHI = (60e6 / (4 * 6.4e6)) ** 0.25                 # 1/m


# ------------------------------------------------------------------------------ the scaling
def test_scaling_unpacks_and_converts():
    sc = TrackParams.from_physical(**PHYS)
    params, chi, v_ref = sc                        # unpacks as a 3-tuple
    assert params is sc.params and len(sc) == 3 and sc[2] is sc.v_ref
    assert float(v_ref) == pytest.approx(V_REF, rel=1e-14) and float(chi) == pytest.approx(CHI, rel=1e-14)
    assert float(sc.eta_M_of_mass(12000)) == pytest.approx(12000 * CHI / 60, rel=1e-14)   # ηM = Mχ/m
    assert float(sc.mass_of_eta_M(sc.eta_M_of_mass(12000))) == pytest.approx(12000, rel=1e-14)
    assert float(sc.axial_force_of("0.1")) == pytest.approx(0.2 * math.sqrt(60e6 * 6.4e6), rel=1e-14)
    assert float(sc.velocity_kmh("0.5")) == pytest.approx(1.8 * V_REF, rel=1e-14)
    with pytest.raises(ValueError, match="mass"):
        sc.eta_M_of_mass(-1)


def test_parameters_print_as_short_decimals():
    """The 30-digit ratios of from_physical print short (≈ marks a rounded value), repr stays exact."""
    sc = TrackParams.from_physical(**PHYS, c_p=50000)      # ηp = 50000/(2√(60·60e6)) irrational
    text = str(sc.params)
    assert "/" not in text and re.search(r"ηp≈0\.4166667\b", text)
    assert len(text) < 120
    assert eval(repr(sc.params), {"TrackParams": TrackParams}) == sc.params


# ------------------------------------------------------------------------------ results in m/s
def test_resonance_table_to_physical():
    sc = TrackParams.from_physical(**PHYS)
    view = ts.critical_velocities(sc.params, digits=20).to_physical(sc)
    rec = view.table_rows()[0]
    v = mpmath.mpf(rec["alpha"]) * sc.v_ref
    # from the exact α of the table: v to 15 digits
    assert float(rec["speed_mps"]) == pytest.approx(float(v), rel=1e-14) and len(rec["speed_mps"]) == 16
    assert float(rec["speed_kmh"]) == pytest.approx(3.6 * float(v), rel=1e-13)
    assert "speed_kmh" in str(view) and "m/s" in view.table_title
    assert view.resonances is view.result.resonances          # attributes fall through


def test_interval_and_critical_results_to_physical():
    """to_physical reads alpha / alpha_lo / alpha_hi generically (no new fields needed)."""
    P = TrackParams.preset("case4").with_damping("1e-6")
    iv = ts.UnstableIntervals(P, Fraction(60), (Fraction(1, 20), Fraction(5)),
                              (ts.UnstableInterval(mpmath.mpf("0.447082277833485"), mpmath.mpf("0.447102440003711"), 2),
                               ts.UnstableInterval(mpmath.mpf("0.451710491628608"), Fraction(5), 2)), 15, True)
    rows = iv.to_physical(100).table_rows()
    assert rows[0]["speed_lo_mps"].startswith("44.708227783348") and rows[1]["speed_hi_mps"] == "500.0"
    assert rows[0]["speed_hi_kmh"].startswith("160.9568784")
    mc = ts.MassCriticalVelocity(P, Fraction(60), mpmath.mpf("0.447082277833485"), mpmath.mpf("0.00676871462559844"),
                                 15, 2, 1e-20, (Fraction(1, 20), Fraction(5)))
    view = mc.to_physical(100)
    assert float(view.velocity) == pytest.approx(44.7082277833485, rel=1e-15)
    assert float(view.velocity_kmh) == pytest.approx(160.9496200200546, rel=1e-15)
    assert view.table_rows()[0]["speed_mps"] == "44.7082277833485"      # all 15 digits: α is known
    assert view.to_records()[0]["speed_mps"] == 44.7082277833485
    with pytest.raises(ValueError, match="no velocity"):
        ts.finite_beam_modes(TrackParams.preset("case1"), 20, n_modes=2).to_physical(100)


def test_stability_and_d_decomposition_to_physical():
    sc = TrackParams.from_physical(**PHYS, c_p=2000, c_b=2000, c_f=2000)
    n = ts.stability(sc.params, "1.06", sc.eta_M_of_mass(3000))
    r = n.to_physical(sc).to_records()[0]
    assert float(r["speed_mps"]) == pytest.approx(1.06 * V_REF, rel=1e-9) and int(n) == r["N"]


def test_readme_physical_units_block_runs():
    """The README's physical-units example runs as printed."""
    text = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    block = next(b for b in re.findall(r"```python\n(.*?)```", text, re.S) if "from_physical" in b)
    exec(compile("import trackstab_exact as ts\n" + block, "README.md", "exec"), {})


# ------------------------------------------------------------------------------ command line
def _run(capsys, argv):
    rc = main(argv)
    out = capsys.readouterr()
    return rc, out.out, out.err


@pytest.mark.parametrize("argv", [
    ["flexibility", "--alpha", "0.45", "--q", "0.1"],
    ["stability", "--alpha", "0.5", "--eta-M", "60"],
    ["timeseries", "--alpha", "0.5", "--eta-M", "60", "--tau-max", "20", "--green", "100", "--dtau", "0.05"],
    ["critical", "--eta-M", "60", "--alpha", "1", "1.1", "--digits", "10"],
    ["instability", "--alpha", "1", "1.1", "--eta-max", "100", "--serial", "--quiet", "--slice-step", "0.02"],
])
def test_cli_prints_velocities_with_physical_input(capsys, argv):
    rc, out, err = _run(capsys, argv[:1] + PHYS_CLI + ["--damping", "0.01"] + argv[1:])
    assert rc == 0, err
    assert "m/s" in out and "km/h" in out and "v_ref = 808.206" in out


def test_cli_mass_in_kg(capsys):
    rc, out, err = _run(capsys, ["stability"] + PHYS_CLI + ["--damping", "0.01", "--alpha", "0.5", "--mass", "3000"])
    assert rc == 0, err
    m = re.search(r"ηM = M·χ/m = .* = ([0-9.]+)", out)
    assert m and float(m.group(1)) == pytest.approx(3000 * CHI / 60, rel=1e-9)
    # needs physical units; excludes --eta-M
    rc, _, err = _run(capsys, ["stability", "--preset", "case3", "--damping", "0.01", "--alpha", "0.5",
                               "--mass", "3000"])
    assert rc == 2 and "--mass" in err and "physical units" in err
    with pytest.raises(SystemExit):
        main(["stability", "--preset", "case3", "--alpha", "0.5", "--mass", "3000", "--eta-M", "60"])


def test_cli_preset_and_physical_units_conflict(capsys):
    rc, _, err = _run(capsys, ["flexibility", "--preset", "case4"] + PHYS_CLI + ["--alpha", "0.4", "--q", "0.1"])
    assert rc == 2 and "--preset" in err and "exclude" in err
    rc, _, err = _run(capsys, ["flexibility", "--mu-s", "3"] + PHYS_CLI + ["--alpha", "0.4", "--q", "0.1"])
    assert rc == 2 and "--mu-s" in err
    rc, _, err = _run(capsys, ["flexibility", "--c_p", "100", "--damping", "0.01"] + PHYS_CLI
                      + ["--alpha", "0.4", "--q", "0.1"])
    assert rc == 2 and "--c_p" in err


def test_cli_negative_scientific_numbers(capsys):
    rc, out, err = _run(capsys, ["flexibility", "--preset", "case4", "--damping", "1e-3", "--eta-N", "-1e-3",
                                 "--alpha", "0.45", "--q", "-2.5E-2"])
    assert rc == 0, err
    assert "ηN=-0.001" in out and "-0.025" in out


def test_cli_csv_in_physical_units(tmp_path, capsys):
    f = tmp_path / "c.csv"
    rc, _, err = _run(capsys, ["critical"] + PHYS_CLI + ["--damping", "0.01", "--mass", "3000", "--alpha", "1",
                                                        "1.1", "--digits", "10", "--csv", str(f)])
    assert rc == 0, err
    head, row = f.read_text().splitlines()[:2]
    assert "speed_mps" in head and "speed_kmh" in head and "/" not in row


def test_cli_speed_in_kmh_is_the_converted_alpha(capsys):
    """`--speed-kmh LO HI` on the README's physical track (its damping c_p = c_b = c_f = 2000) is
    the run with `--alpha` at the converted values: the same α_cr, the conversion printed once."""
    track = PHYS_CLI + ["--c_p", "2000", "--c_b", "2000", "--c_f", "2000", "--mass", "12000", "--digits", "10"]
    rc, out, err = _run(capsys, ["mass-critical-velocity"] + track + ["--speed-kmh", "100", "3000"])
    assert rc == 0, err
    m = re.search(r"^speed range \[100, 3000\] km/h = \[27\.7+8, 833\.3+\] m/s → α = v/v_ref ∈ \[(\S+), (\S+)\]$",
                  out, re.M)
    assert m and out.count("speed range") == 1, out
    sc = TrackParams.from_physical(**PHYS, c_p=2000, c_b=2000, c_f=2000)
    lo, hi = m.groups()
    assert float(lo) == pytest.approx(float(sc.alpha_of_kmh(100)), rel=1e-14)
    assert float(hi) == pytest.approx(float(sc.alpha_of_kmh(3000)), rel=1e-14)
    rc, ref, err = _run(capsys, ["mass-critical-velocity"] + track + ["--alpha", lo, hi])
    assert rc == 0, err
    alpha_cr = re.search(r"^alpha_cr = .*$", out, re.M).group(0)
    assert alpha_cr == re.search(r"^alpha_cr = .*$", ref, re.M).group(0) and "2955.44" in alpha_cr, alpha_cr
    assert out.replace(m.group(0) + "\n", "") == ref  # everything else as with --alpha

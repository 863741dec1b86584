"""The `trackstab` console script: help, parameter handling, the flexibility subcommand."""

import subprocess
import sys

import pytest

from trackstab_exact.cli import build_parser, main


def test_help_lists_subcommands(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for name in ("resonances", "flexibility"):
        assert name in out


def test_no_command_prints_help(capsys):
    assert main([]) == 2


def test_bad_parameters_are_reported(capsys):
    assert main(["flexibility", "--preset", "nope", "--alpha", "0.4", "--q", "0.1"]) == 2
    assert "unknown preset" in capsys.readouterr().err
    assert main(["flexibility", "--preset", "case4", "--mu-s", "-1", "--alpha", "0.4", "--q", "0.1"]) == 2
    assert "mu_s" in capsys.readouterr().err
    assert main(["flexibility", "--mu-s", "3", "--alpha", "0.4", "--q", "0.1"]) == 2
    assert "--mu-b" in capsys.readouterr().err


def test_flexibility_precision_and_csv(tmp_path, capsys):
    f = tmp_path / "k.csv"
    assert main(["flexibility", "--preset", "case4", "--damping", "1e-3", "--alpha", "0.45",
                 "--q", "0.05", "0.3", "--digits", "25", "--csv", str(f)]) == 0
    out = capsys.readouterr().out
    assert "Re K" in out and f.exists()
    assert len(f.read_text().strip().splitlines()) == 3


def test_console_script_entry_point():
    r = subprocess.run([sys.executable, "-m", "trackstab_exact.cli", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "trackstab" in r.stdout

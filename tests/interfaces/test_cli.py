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


# ------------------------------------------------------------------ names: the CLI speaks the API's words
import trackstab_exact as ts  # noqa: E402
from trackstab_exact.cli import commands  # noqa: E402

#: the former names and the subcommand each is now an alias of
FORMER_NAMES = {"resonances": "critical-velocities", "critical": "mass-critical-velocity",
                "stability": "d-decomposition", "instability": "instability-lines"}


def test_command_names_are_the_api_functions_they_call():
    """A subcommand named like a public function calls that function (and the API it names exists)."""
    seen = set()
    for c in commands():
        apis = [a.strip().removeprefix("ts.") for a in c.api.split(",")]
        assert all(callable(getattr(ts, a)) for a in apis), c
        word = c.name.replace("-", "_")
        if callable(getattr(ts, word, None)):  # (ts.timeseries is a module, not a function)
            assert apis[0] == word, c
            seen.add(c.name)
    assert {"critical-velocities", "mass-critical-velocity", "d-decomposition", "instability-lines",
            "flexibility", "atlas"} <= seen


def test_former_names_are_aliases_of_the_new_ones(capsys):
    """The same parser answers to both names: ``OLD --help`` prints exactly ``NEW --help``."""
    declared = {a: c.name for c in commands() for a in c.aliases}
    assert declared == FORMER_NAMES
    for old, new in FORMER_NAMES.items():
        helps = []
        for name in (old, new):
            with pytest.raises(SystemExit):
                main([name, "--help"])
            helps.append(capsys.readouterr().out)
        assert helps[0] == helps[1] and helps[0].startswith(f"usage: trackstab {new} "), old


def test_help_names_each_alias_as_the_former_name(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = " ".join(capsys.readouterr().out.split())
    for old, new in FORMER_NAMES.items():
        assert f"{new} ({old})" in out
        assert f"alias: {old}, the former name" in out
    for old, new in FORMER_NAMES.items():
        with pytest.raises(SystemExit):
            main([old, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert f"`trackstab {old}` (its former name) still works" in text and f"trackstab {new} " in text


@pytest.mark.parametrize("argv", [
    ["--preset", "case1", "--digits", "12"],
])
def test_force_cvs_same_under_both_names(argv, capsys):
    assert main(["critical-velocities", *argv]) == 0
    new = capsys.readouterr().out
    assert main(["resonances", *argv]) == 0
    assert capsys.readouterr().out == new and "CV1" in new


def test_mass_cv_same_under_both_names(capsys):
    argv = ["--preset", "case4", "--damping", "1e-3", "--eta-M", "60", "--digits", "8", "--alpha", "0.3", "0.6"]
    assert main(["mass-critical-velocity", *argv]) == 0
    new = capsys.readouterr().out
    assert main(["critical", *argv]) == 0
    assert capsys.readouterr().out == new and "alpha_cr = 0.4858986" in new


def test_d_decomposition_same_under_both_names(tmp_path, capsys):
    argv = ["--preset", "case3", "--damping", "0.01", "--alpha", "0.46369", "--eta-M", "60"]
    assert main(["d-decomposition", *argv, "--csv", str(tmp_path / "new.csv")]) == 0
    new = capsys.readouterr().out
    assert main(["stability", *argv, "--csv", str(tmp_path / "old.csv")]) == 0
    assert capsys.readouterr().out.replace("old.csv", "new.csv") == new and "verdict: STABLE" in new
    text = (tmp_path / "new.csv").read_text()
    assert text == (tmp_path / "old.csv").read_text() and text.startswith("q,Re_Z,Im_Z\n")
    assert len(text.splitlines()) > 100


def test_error_names_the_spelling_typed(capsys):
    for name in ("d-decomposition", "stability"):
        assert main([name, "--preset", "case3", "--alpha", "0.46369", "--eta-M", "60"]) == 2
        assert capsys.readouterr().err.startswith(f"trackstab {name}: error:")


def test_cli_doctests():
    import doctest

    import trackstab_exact.cli as cli

    res = doctest.testmod(cli)
    assert res.attempted > 0 and res.failed == 0


def test_record_table_csv_has_every_digit_and_a_header_when_empty(tmp_path, capsys):
    from fractions import Fraction

    from trackstab_exact.cli.common import RecordTable

    RecordTable(({"q": 0.1, "K": Fraction(1, 3)},)).write_csv(tmp_path / "a.csv")
    assert (tmp_path / "a.csv").read_text().splitlines() == ["q,K", "0.1,0." + "3" * 30]
    RecordTable((), ("q", "K")).write_csv(tmp_path / "b.csv")
    assert (tmp_path / "b.csv").read_text() == "q,K\n"
    assert capsys.readouterr().out.count("wrote") == 2

"""The `trackstab` console script: help, parameter handling, the flexibility subcommand."""

import csv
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

#: the aliases and the subcommand each answers like
ALIASES = {"resonances": "critical-velocities", "critical": "mass-critical-velocity",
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


def test_aliases_answer_like_their_commands(capsys):
    """The same parser answers to both names: ``OLD --help`` prints exactly ``NEW --help``."""
    declared = {a: c.name for c in commands() for a in c.aliases}
    assert declared == ALIASES
    for old, new in ALIASES.items():
        helps = []
        for name in (old, new):
            with pytest.raises(SystemExit):
                main([name, "--help"])
            helps.append(capsys.readouterr().out)
        assert helps[0] == helps[1] and helps[0].startswith(f"usage: trackstab {new} "), old


def test_help_names_each_alias(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = " ".join(capsys.readouterr().out.split())
    for old, new in ALIASES.items():
        assert f"{new} ({old})" in out
        assert f"; alias: {old}]" in out
    for old, new in ALIASES.items():
        with pytest.raises(SystemExit):
            main([old, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert f"`trackstab {old}` is an alias of this command" in text and f"trackstab {new} " in text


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


def test_record_table_csv_has_every_digit_and_a_header_when_empty(tmp_path, capsys):
    from fractions import Fraction

    from trackstab_exact.cli.common import RecordTable

    RecordTable(({"q": 0.1, "K": Fraction(1, 3)},)).write_csv(tmp_path / "a.csv")
    assert (tmp_path / "a.csv").read_text().splitlines() == ["q,K", "0.1,0." + "3" * 30]
    RecordTable((), empty_columns=("q", "K")).write_csv(tmp_path / "b.csv")
    assert (tmp_path / "b.csv").read_text() == "q,K\n"
    assert capsys.readouterr().out.count("wrote") == 2


# ------------------------------------------------------------------ the contact spring: --kappa-c, --k-c
import mpmath  # noqa: E402

#: physical track data (a Case 3 track: μs = 3.8, μb = 16, κp = 0.8, κb = 1.8)
PHYS = ["--EI", "6.4e6", "--m", "60", "--m_s", "228", "--m_b", "960", "--k_p", "48e6", "--k_b", "108e6",
        "--k_f", "60e6"]
SCALING = ts.TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6", k_f="60e6")
K_C = "1e8"                                   # N/m
KAPPA_FROM_K_C = float(SCALING.kappa_c_of(K_C))  # κc = k_c χ/k_f ≈ 2.062

#: an α-window of the physical track with its mass CV at damping 0.1, ηM = 10 (rigid, κc = 10, κc ≈ 2.06)
PHYS_WINDOW = ["1.1", "1.3"]
#: id → (argv, {P}: the parameter options, {A}: an α-window with a mass CV, {store}: a store path;
#: the public functions that must receive κc, in the order the subcommand calls them)
MASS_COMMANDS = {
    "mass-critical-velocity": (["mass-critical-velocity", "{P}", "--damping", "0.1", "--eta-M", "10", "--alpha",
                                "{A}", "--digits", "8"], ("mass_critical_velocity",)),
    "mass-critical-velocity --intervals": (["mass-critical-velocity", "{P}", "--damping", "0.1", "--eta-M", "10",
                                            "--alpha", "{A}", "--digits", "8", "--intervals"],
                                           ("mass_critical_velocity", "unstable_intervals")),
    "instability-lines": (["instability-lines", "{P}", "--damping", "0.1", "--alpha", "{A}", "--eta-max", "100",
                           "--serial", "--quiet"], ("instability_lines",)),
    "d-decomposition": (["d-decomposition", "{P}", "--damping", "0.01", "--alpha", "0.5", "--eta-M", "60"],
                        ("d_decomposition",)),
    "stability (alias)": (["stability", "{P}", "--damping", "0.01", "--alpha", "0.5", "--eta-M", "60"],
                          ("d_decomposition",)),
    "atlas run": (["atlas", "run", "{P}", "--damping", "0.1", "--eta-M", "10", "--axis", "kappa_b", "values", "1",
                   "--store", "{store}", "--workers", "1", "--quiet"], ("atlas",)),
}


class _Reached(Exception):
    """Raised by a watched API function: the command got there (its keywords are recorded)."""


def _argv(command, spring, tmp_path, physical):
    fill = {"{P}": PHYS if physical else ["--preset", "case4"], "{A}": PHYS_WINDOW if physical else ["0.6", "0.8"],
            "{store}": [str(tmp_path / "a.zarr")]}
    return [v for w in MASS_COMMANDS[command][0] for v in fill.get(w, [w])] + spring


@pytest.fixture
def watched(monkeypatch):
    """Replace the mass computations of ``ts`` by recorders: ``watched[name]`` holds the keywords
    of the call; the function named in ``watched.stop`` raises :class:`_Reached`, the others run."""

    class Calls(dict):
        stop = None
        positional = {}  # name → the positional arguments of the call

    calls = Calls()

    def recorder(name, real):
        def f(*args, **kw):
            calls[name] = kw
            calls.positional[name] = args
            if name == calls.stop:
                raise _Reached(name)
            return real(*args, **kw)
        return f

    for name in ("mass_critical_velocity", "unstable_intervals", "instability_lines", "d_decomposition", "atlas"):
        monkeypatch.setattr(ts, name, recorder(name, getattr(ts, name)))
    return calls


@pytest.mark.parametrize("command", list(MASS_COMMANDS))
@pytest.mark.parametrize("spring, physical, expected", [
    ([], False, None),
    (["--kappa-c", "10"], False, "10"),
    ([], True, None),
    (["--kappa-c", "10"], True, "10"),
    (["--k-c", K_C], True, KAPPA_FROM_K_C),
], ids=["rigid", "kappa-c", "physical-rigid", "physical-kappa-c", "physical-k-c"])
def test_contact_spring_reaches_every_mass_computation(command, spring, physical, expected, watched, tmp_path,
                                                       capsys):
    """No option is dropped on the way: each API call of the subcommand gets κc (None without a
    spring), from --kappa-c as given and from --k-c as k_c·χ/k_f; the conversion is printed."""
    names = MASS_COMMANDS[command][1]
    watched.stop = names[-1]
    with pytest.raises(_Reached):
        main(_argv(command, spring, tmp_path, physical))
    out = capsys.readouterr().out
    for name in names:
        got = watched[name].get("kappa_c")
        if expected is None or isinstance(expected, str):
            assert got == expected, name
        else:
            assert float(got) == pytest.approx(expected, rel=1e-14), name
    if "--k-c" in spring:
        assert f"contact spring k_c = {K_C} N/m → κc = k_c·χ/k_f" in out
        assert f"= {mpmath.nstr(SCALING.kappa_c_of(K_C), 10)}" in out
    elif physical and spring:  # κc with physical units: also in N/m
        assert f"k_c = κc·k_f/χ = {mpmath.nstr(SCALING.k_c_of(10), 10)} N/m" in out
    else:
        assert "contact spring" not in out
    if command == "atlas run":  # the recorded command reruns the same atlas
        assert all(w in watched["atlas"]["_command"].split() for w in spring)


#: (argv, the names the one-line refusal must contain)
REFUSALS = [
    (["mass-critical-velocity", *PHYS, "--damping", "0.1", "--eta-M", "10", "--kappa-c", "2", "--k-c", K_C],
     ("--kappa-c", "--k-c")),
    (["mass-critical-velocity", "--preset", "case4", "--damping", "0.1", "--eta-M", "10", "--k-c", K_C],
     ("--k-c", "physical units", "--kappa-c")),
    (["mass-critical-velocity", "--preset", "case4", "--damping", "0.1", "--eta-M", "10", "--kappa-c", "-1"],
     ("--kappa-c", "> 0")),
    (["mass-critical-velocity", *PHYS, "--damping", "0.1", "--eta-M", "10", "--k-c", "stiff"], ("--k-c",)),
    (["instability-lines", *PHYS, "--damping", "0.1", "--kappa-c", "2", "--k-c", K_C], ("--kappa-c", "--k-c")),
    (["instability-lines", "--preset", "case4", "--damping", "0.1", "--k-c", K_C], ("--k-c", "physical units")),
    (["d-decomposition", *PHYS, "--damping", "0.01", "--alpha", "0.5", "--eta-M", "60", "--kappa-c", "2",
      "--k-c", K_C], ("--kappa-c", "--k-c")),
    (["stability", "--preset", "case3", "--damping", "0.01", "--alpha", "0.5", "--eta-M", "60", "--k-c", K_C],
     ("--k-c", "physical units")),
    (["atlas", "run", *PHYS, "--damping", "0.1", "--eta-M", "10", "--axis", "kappa_b", "values", "1",
      "--kappa-c", "2", "--k-c", K_C, "--store", "{store}"], ("--kappa-c", "--k-c")),
    (["atlas", "run", "--preset", "case4", "--damping", "0.1", "--eta-M", "10", "--axis", "kappa_b", "values", "1",
      "--k-c", K_C, "--store", "{store}"], ("--k-c", "physical units")),
    (["atlas", "run", "--preset", "case4", "--damping", "0.1", "--eta-M", "10", "--axis", "kappa_c", "values",
      "1,2", "--kappa-c", "2", "--store", "{store}"], ("--kappa-c", "--axis kappa_c")),
    (["atlas", "run", "--preset", "case4", "--axis", "kappa_b", "values", "1", "--kappa-c", "2",
      "--store", "{store}"], ("--kappa-c", "--eta-M")),
    (["atlas", "run", "--preset", "case4", "--axis", "kappa_c", "values", "1,2", "--store", "{store}"],
     ("--axis kappa_c", "--eta-M")),
]


@pytest.mark.parametrize("argv, names", REFUSALS, ids=[f"{a[0]}: {' '.join(n)}" for a, n in REFUSALS])
def test_conflicting_contact_options_are_refused_in_one_line(argv, names, watched, tmp_path, capsys):
    """Each conflict is refused before any computation, in one line naming the options."""
    argv = [w.replace("{store}", str(tmp_path / "a.zarr")) for w in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"trackstab {argv[0]}: error: "), err
    for name in names:
        assert name in err, (name, err)
    assert not dict(watched) and not (tmp_path / "a.zarr").exists()


def test_contact_spring_results_name_kappa_c(tmp_path, capsys):
    """End to end, cheap: the printed mass CV and intervals are those of the direct calls with κc,
    and every output (tables, summary line, CSV) names κc; without it nothing changes."""
    P = ts.TrackParams.preset("case4").with_damping("0.1")
    window = ("0.6", "0.8")
    direct = ts.mass_critical_velocity(P, 10, window, digits=10, kappa_c=10)
    rigid = ts.mass_critical_velocity(P, 10, window, digits=10)
    assert abs(float(direct.alpha) - float(rigid.alpha)) > 1e-3  # the spring matters here
    f = tmp_path / "iv.csv"
    assert main(["mass-critical-velocity", "--preset", "case4", "--damping", "0.1", "--eta-M", "10", "--alpha",
                 *window, "--digits", "10", "--kappa-c", "10", "--intervals", "--csv", str(f)]) == 0
    out = capsys.readouterr().out
    assert f"alpha_cr = {mpmath.nstr(direct.alpha, 10)}" in out and "kappa_c" in out
    header, row = f.read_text().splitlines()
    assert header.endswith(",kappa_c") and row.endswith(",10")
    lines_csv = tmp_path / "lines.csv"
    assert main(["instability-lines", "--preset", "case4", "--damping", "0.1", "--alpha", *window, "--eta-max", "100",
                 "--serial", "--quiet", "--slice-step", "0.02", "--kappa-c", "10", "--csv", str(lines_csv)]) == 0
    assert "contact spring κc = 10" in capsys.readouterr().out
    text = lines_csv.read_text().splitlines()
    assert text[0] == "branch,alpha,q,eta_M,sign_dImK_dq,kappa_c" and text[1].endswith(",10")
    lines = ts.instability_lines(P, window, 100, executor="serial", slice_step="0.02", kappa_c=10)
    assert float(text[1].split(",")[3]) == pytest.approx(lines.sample_records()[0]["eta_M"], rel=1e-12)


# ------------------------------------------------------------------ the two-mass oscillator: --eta-w, --wheel-mass
import dataclasses  # noqa: E402

#: the oscillator as ratios (a Case 3 window with its CV: α_cr ≈ 0.6773)
OSC = ["--eta-w", "5", "--eta-body", "5", "--kappa-s", "0.5", "--eta-d", "0.2"]
OSC_VEHICLE = ts.TwoMassOscillator("5", "5", "0.5", "0.2")
#: the oscillator in SI units on the physical track (α_cr ≈ 1.119 with --k-c 1e8 in PHYS_WINDOW)
OSC_SI = ["--wheel-mass", "1000", "--body-mass", "8000", "--k-s", "1.2e6", "--c-s", "2e4"]
OSC_SI_VEHICLE = ts.TwoMassOscillator.from_physical(SCALING, "1000", "8000", "1.2e6", "2e4")
#: about the SI oscillator as ratios, on the physical track
OSC_ON_PHYS = ["--eta-w", "20", "--eta-body", "160", "--kappa-s", "0.025", "--eta-d", "0.2"]

#: id → (argv with {P} the parameter options, {V} the vehicle options, {A} an α-window; the public
#: functions that must receive the vehicle, in the order the subcommand calls them)
VEHICLE_COMMANDS = {
    "mass-critical-velocity": (["mass-critical-velocity", "{P}", "--damping", "0.1", "{V}", "--alpha", "{A}",
                                "--digits", "8"], ("mass_critical_velocity",)),
    "mass-critical-velocity --intervals": (["mass-critical-velocity", "{P}", "--damping", "0.1", "{V}", "--alpha",
                                            "{A}", "--digits", "8", "--intervals"],
                                           ("mass_critical_velocity", "unstable_intervals")),
    "instability-lines": (["instability-lines", "{P}", "--damping", "0.1", "{V}", "--alpha", "{A}", "--eta-max",
                           "100", "--serial", "--quiet"], ("instability_lines",)),
    "d-decomposition": (["d-decomposition", "{P}", "--damping", "0.1", "--alpha", "0.7", "{V}"],
                        ("d_decomposition",)),
    "stability (alias)": (["stability", "{P}", "--damping", "0.1", "--alpha", "0.7", "{V}"], ("d_decomposition",)),
}
#: id → (the vehicle options, physical track data?, the vehicle every API call must receive)
VEHICLES = {
    "ratios": (OSC, False, OSC_VEHICLE),
    "ratios --kappa-c": (OSC + ["--kappa-c", "10"], False, dataclasses.replace(OSC_VEHICLE, kappa_c=10)),
    "undamped (the library decides)": (OSC[:-1] + ["0"], False, dataclasses.replace(OSC_VEHICLE, eta_d=0)),
    "ratios, physical track, --k-c": (OSC_ON_PHYS + ["--k-c", K_C], True, ts.TwoMassOscillator(
        "20", "160", "0.025", "0.2", kappa_c=mpmath.nstr(SCALING.kappa_c_of(K_C), 15))),
    "SI": (OSC_SI, True, OSC_SI_VEHICLE),
    "SI --k-c": (OSC_SI + ["--k-c", K_C], True,
                 ts.TwoMassOscillator.from_physical(SCALING, "1000", "8000", "1.2e6", "2e4", k_c=K_C)),
    "SI --kappa-c": (OSC_SI + ["--kappa-c", "2"], True, dataclasses.replace(OSC_SI_VEHICLE, kappa_c=2)),
}
#: --intervals runs the mass CV for real first: two vehicles with a CV in the window are enough
INTERVAL_VEHICLES = ("ratios", "SI --k-c")


def _vehicle_argv(command, options, physical):
    fill = {"{P}": PHYS if physical else ["--preset", "case3"], "{V}": options,
            "{A}": PHYS_WINDOW if physical else ["0.6", "0.9"]}
    return [v for w in VEHICLE_COMMANDS[command][0] for v in fill.get(w, [w])]


def _received(watched, name):
    """The vehicle the public function ``name`` was given (as eta_M, or as vehicle=) and its kappa_c."""
    if name == "instability_lines":
        return watched[name]["vehicle"], watched[name].get("kappa_c")
    position = {"mass_critical_velocity": 1, "unstable_intervals": 1, "d_decomposition": 2}[name]
    return watched.positional[name][position], watched[name].get("kappa_c")


@pytest.mark.parametrize("command, vehicle", [
    (c, v) for c in VEHICLE_COMMANDS for v in VEHICLES if "--intervals" not in c or v in INTERVAL_VEHICLES])
def test_oscillator_reaches_every_computation_intact(command, vehicle, watched, capsys):
    """Each API call of the subcommand gets the oscillator itself: the exact ratios given, or
    TwoMassOscillator.from_physical of the SI values, on the contact given (and kappa_c=None
    beside it); the vehicle is printed, with physical units also in kg, N/m and N s/m."""
    options, physical, expected = VEHICLES[vehicle]
    names = VEHICLE_COMMANDS[command][1]
    watched.stop = names[-1]
    with pytest.raises(_Reached):
        main(_vehicle_argv(command, options, physical))
    out = capsys.readouterr().out
    for name in names:
        got, kappa_c = _received(watched, name)
        assert type(got) is ts.TwoMassOscillator and got == expected and kappa_c is None, (name, got)
    assert f"vehicle: {expected.describe()}\n" in out
    if physical:
        assert "vehicle in physical units: wheel M_w = " in out
    if vehicle.startswith("SI"):
        assert "M_w = 1000 kg, body M_b = 8000 kg, k_s = 1200000 N/m, c_s = 20000 N s/m" in out
    if "--k-c" in options:
        assert "contact k_c = 100000000 N/m" in out and "contact spring k_c = 1e8 N/m → κc" in out


#: (argv, the names the one-line refusal must contain); {P}: physical track data
_MCV = ["mass-critical-velocity", "--preset", "case3", "--damping", "0.1", "--alpha", "0.6", "0.9"]
_MCV_PHYS = ["mass-critical-velocity", "{P}", "--damping", "0.1", "--alpha", *PHYS_WINDOW]
_IL = ["instability-lines", "--preset", "case3", "--damping", "0.1", "--serial", "--quiet"]
_DD = ["d-decomposition", "--preset", "case3", "--damping", "0.1", "--alpha", "0.7"]
VEHICLE_REFUSALS = [
    (_MCV + ["--eta-w", "5", "--eta-body", "5"], ("two-mass oscillator needs", "--kappa-s", "--eta-d")),
    (_MCV + ["--eta-w", "5", "--eta-b", "5", "--kappa-s", "0.5", "--eta-d", "0.2"],
     ("needs --eta-body", "--eta-b is the ballast damping")),
    (_MCV_PHYS + ["--wheel-mass", "1000", "--k-s", "1.2e6"], ("needs --body-mass, --c-s", "--wheel-mass")),
    (_MCV_PHYS + ["--wheel-mass", "1000", "--body-mass", "8000", "--k_s", "1.2e6", "--c-s", "2e4"],
     ("needs --k-s", "--k_s is the ballast shear stiffness")),
    (_MCV + OSC + ["--eta-M", "10"], ("--eta-M 10", "--eta-w", "exclude each other")),
    (_MCV_PHYS + OSC_SI + ["--mass", "485"], ("--mass 485", "--wheel-mass", "exclude each other")),
    (_MCV + OSC + ["--wheel-mass", "1000"], ("--eta-w", "--wheel-mass", "exclude each other")),
    (_MCV + OSC_SI, ("--wheel-mass", "--c-s", "physical units", "--eta-w")),
    (_MCV_PHYS + OSC_SI + ["--kappa-c", "2", "--k-c", K_C], ("--kappa-c", "--k-c")),
    (_MCV + OSC + ["--k-c", K_C], ("--k-c", "physical units")),
    (_MCV + OSC[:3] + ["-5"] + OSC[4:], ("--eta-body", "> 0")),
    (_MCV_PHYS + OSC_SI[:-1] + ["soft"], ("--c-s", "soft")),
    (_MCV + OSC[:-1] + ["-0.1"], ("--eta-d", ">= 0")),
    (_MCV[:-3], ("give the moving mass", "--eta-M", "--mass", "--eta-w", "--wheel-mass")),
    (_IL + OSC[:4], ("instability-lines", "--kappa-s", "--eta-d")),
    (_IL + OSC_SI, ("--wheel-mass", "physical units")),
    (_IL + OSC + ["--kappa-c", "0"], ("--kappa-c", "> 0")),
    (_DD + OSC + ["--eta-M", "60"], ("--eta-M 60", "--eta-w")),
    (_DD, ("give the moving mass", "--eta-M", "--eta-w")),
    (["stability", "--preset", "case3", "--damping", "0.1", "--alpha", "0.7"] + OSC_SI,
     ("stability", "--wheel-mass", "physical units")),
]
#: refused by the library (its message, one line, in the options' words): the call is made
LIBRARY_REFUSALS = [
    (_MCV + OSC[:-1] + ["1e-9"], ("damping ratio", "--eta-d")),
    (_MCV_PHYS + OSC_SI[:-1] + ["1e-4"], ("damping ratio", "--c-s")),
    (_IL + OSC[:-1] + ["1e-9"], ("damping ratio", "--eta-d")),
    (_MCV + ["--eta-w", "5", "--eta-body", "5", "--kappa-s", "1e10", "--eta-d", "1"],
     ("suspension resonance", "--eta-M")),
]


@pytest.mark.parametrize("argv, names, library", [(a, n, False) for a, n in VEHICLE_REFUSALS]
                         + [(a, n, True) for a, n in LIBRARY_REFUSALS],
                         ids=[f"{a[0]}: {' '.join(n)}" for a, n in VEHICLE_REFUSALS + LIBRARY_REFUSALS])
def test_oscillator_options_are_refused_in_one_line(argv, names, library, watched, capsys):
    """Each wrong use of the oscillator options is refused in one line naming the options, exit 2,
    before any computation (the library's own refusals when it is called, nothing computed)."""
    argv = [v for w in argv for v in (PHYS if w == "{P}" else [w])]
    assert main(argv) == 2
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and err.startswith(f"trackstab {argv[0]}: error: "), err
    for name in names:
        assert name in err, (name, err)
    assert not any(w in err for w in ("eta_d", "eta_w", "kappa_s", "RigidMass(")), err
    if library:
        assert set(watched) <= {"mass_critical_velocity", "instability_lines"} and len(watched) == 1
    else:
        assert not dict(watched)
    assert "alpha_cr" not in out and "branches" not in out and "verdict" not in out


def test_oscillator_critical_velocity_end_to_end(tmp_path, capsys):
    """The printed α_cr and interval are those of ts.mass_critical_velocity and ts.unstable_intervals
    called with the oscillator; the vehicle is printed above, and the interval CSV names it."""
    P = ts.TrackParams.preset("case3").with_damping("0.1")
    window = ("0.6", "0.9")
    direct = ts.mass_critical_velocity(P, OSC_VEHICLE, window, digits=12)
    assert direct.vehicle == OSC_VEHICLE and window[0] < mpmath.nstr(direct.alpha, 12) < window[1]
    f = tmp_path / "iv.csv"
    assert main(["mass-critical-velocity", "--preset", "case3", "--damping", "0.1", *OSC, "--alpha", *window,
                 "--digits", "12", "--intervals", "--csv", str(f)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f"vehicle: {OSC_VEHICLE.describe()}\n")
    assert f"alpha_cr = {mpmath.nstr(direct.alpha, 12)}\n" in out
    assert any(line.startswith(OSC_VEHICLE.describe()) for line in out.splitlines()[1:])  # the result's row
    header, row = f.read_text().splitlines()
    assert header == "alpha_lo,lo_err,alpha_hi,hi_err,N,lo_is_range_start,hi_is_range_end,vehicle"
    assert row.startswith(f"{mpmath.nstr(direct.alpha, 12)},") and row.endswith(f',"{OSC_VEHICLE.describe()}"')


def test_physical_tables_carry_hz_kg_and_speeds(tmp_path, capsys):
    """With physical track data the flexibility table gives q in Hz (float and certified rows) and
    the instability lines' CSV gives the speeds, f in Hz and the masses in kg next to α, q, ηM."""
    damped = [*PHYS, "--c_p", "2000", "--c_b", "2000", "--c_f", "2000"]
    f = tmp_path / "k.csv"
    assert main(["flexibility", *damped, "--speed-kmh", "1400", "--q", "0.1", "--csv", str(f)]) == 0
    row = next(csv.DictReader(f.open()))
    hz = float(SCALING.frequency_hz(mpmath.mpf("0.1")))
    assert float(row["f_Hz"]) == pytest.approx(hz, rel=1e-14) and float(row["q"]) == 0.1
    assert main(["flexibility", *damped, "--speed-kmh", "1400", "--q", "1/3", "--digits", "20"]) == 0
    assert mpmath.nstr(SCALING.frequency_hz(mpmath.mpf(1) / 3), 15) in capsys.readouterr().out
    g = tmp_path / "lines.csv"
    assert main(["instability-lines", *PHYS, "--damping", "0.1", "--alpha", "1.1", "1.3", "--eta-max", "100",
                 "--csv", str(g)]) == 0
    rows = list(csv.DictReader(g.open()))
    assert list(rows[0])[:8] == ["branch", "alpha", "speed_mps", "speed_kmh", "q", "f_Hz", "eta_M", "mass_kg"]
    r = rows[len(rows) // 2]
    assert float(r["mass_kg"]) == pytest.approx(float(SCALING.mass_of_eta_M(float(r["eta_M"]))), rel=1e-12)
    assert float(r["f_Hz"]) == pytest.approx(float(SCALING.frequency_hz(float(r["q"]))), rel=1e-12)


@pytest.mark.parametrize("mass", [["--eta-M", "60", "--kappa-c", "94.25049"],
                                  ["--eta-w", "30", "--eta-body", "30", "--kappa-s", "0.5", "--eta-d", "0.2"]],
                         ids=["contact spring", "two-mass oscillator"])
def test_limit_of_a_vehicle(mass, capsys):
    """``d-decomposition --limit`` answers for the mass on a contact spring and for the two-mass
    oscillator: the limit printed is the library's for that vehicle (and ``--growth`` tabulates
    the oscillator's roots on each κc)."""
    argv = ["d-decomposition", "--preset", "case3", "--damping", "0.01", "--alpha", "0.4610", *mass,
            "--limit", "0.4640"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    line = next(ln for ln in out.splitlines() if ln.startswith("alpha_limit = "))
    P = ts.TrackParams.preset("case3").with_damping("0.01")
    v = ts.RigidMass(60, kappa_c="94.25049") if "--kappa-c" in mass else ts.TwoMassOscillator(30, 30, "0.5", "0.2")
    assert line.split()[2] == ts.green_stability_limit(P, v, "0.4610", "0.4640").alpha_text
    if "--eta-w" in mass:
        assert main(argv[:-2] + ["--growth", "1e4", "1e5"]) == 0
        table = ts.contact_growth_rates(P, "0.4610", v, [1e4, 1e5])
        assert str(table).splitlines()[0] in capsys.readouterr().out

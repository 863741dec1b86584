"""What a careless user types: every option pair whose one value would be dropped (or an option
without effect) is refused in one line naming both; out-of-range values, library errors, an
interruption and a missing extra end in one line with the right exit code; nothing computes.

Every row runs `trackstab` in this process (``main``) and checks the exit code, that stderr is
exactly one line, and that the line matches the row's pattern.
"""

from __future__ import annotations

import re
import subprocess
import sys
from fractions import Fraction

import mpmath
import pytest

import trackstab_exact as ts
from trackstab_exact.cli import main

#: physical track data (a Case 3 track)
PHYS = ["--EI", "6.4e6", "--m", "60", "--m_s", "228", "--m_b", "960", "--k_p", "48e6", "--k_b", "108e6",
        "--k_f", "60e6"]
#: a valid command of each subcommand that takes the track's parameters ({P}: the parameter options)
BASE = {
    "critical-velocities": ["critical-velocities", "{P}"],
    "flexibility": ["flexibility", "{P}", "--alpha", "0.4", "--q", "0.05"],
    "d-decomposition": ["d-decomposition", "{P}", "--alpha", "0.5", "--eta-M", "60"],
    "timeseries": ["timeseries", "{P}", "--alpha", "0.5", "--eta-M", "60", "--tau-max", "10", "--sam"],
    "instability-lines": ["instability-lines", "{P}", "--serial", "--quiet"],
    "mass-critical-velocity": ["mass-critical-velocity", "{P}", "--eta-M", "60"],
    "atlas run": ["atlas", "run", "{P}", "--axis", "kappa_b", "values", "1", "--store", "{store}"],
}
#: the track's parameters ({P}) with a pair that every subcommand above refuses, and the two
#: options the one-line refusal names
TRACK_PAIRS = [
    (["--preset", "case3", "--damping", "1e-6", "--eta-p", "1e-4"], ("--damping 1e-6", "--eta-p 1e-4")),
    (["--preset", "case3", "--eta-p", "1e-4", "--damping", "1e-6"], ("--damping 1e-6", "--eta-p 1e-4")),
    (["--preset", "case3", "--damping", "1e-6", "--eta-b", "1e-4"], ("--damping 1e-6", "--eta-b 1e-4")),
    (["--preset", "case3", "--damping", "1e-6", "--eta-f", "1e-4"], ("--damping 1e-6", "--eta-f 1e-4")),
    (["--preset", "case3", *PHYS], ("--preset case3", "physical units (--EI")),
    (["--mu-s", "4", *PHYS], ("--mu-s", "physical units")),
    (["--kappa-p", "4", *PHYS], ("--kappa-p", "physical units")),
    (["--eta-N", "0.1", *PHYS], ("--eta-N", "physical units")),
    ([*PHYS, "--c_p", "2000", "--damping", "0.01"], ("--c_p", "--damping")),
    ([*PHYS, "--c_b", "2000", "--eta-b", "0.01"], ("--c_b", "--eta-p/b/f")),
    (["--preset", "case3", "--mu-s", "4", "--mu-s", "5"], ("--mu-s 4", "--mu-s 5")),
    (["--preset", "case3", "--damping", "0.01", "--damping", "0.02"], ("--damping 0.01", "--damping 0.02")),
    (["--preset", "case3", "--preset", "case4"], ("--preset case3", "--preset case4")),
    ([*PHYS, "--EI", "7e6"], ("--EI 6.4e6", "--EI 7e6")),
]
#: the damping options of critical-velocities (no effect on the undamped resonances)
NO_DAMPING = [["--damping", "0.01"], ["--eta-p", "0.01"], ["--eta-b", "0.01"], ["--eta-f", "0.01"],
              ["--c_p", "2000"], ["--c_b", "2000"], ["--c_f", "2000"]]

_MCV = ["mass-critical-velocity", "--preset", "case4", "--damping", "0.1", "--alpha", "0.6", "0.8"]
_DD = ["d-decomposition", "--preset", "case3", "--damping", "0.01", "--alpha", "0.5"]
_TS = ["timeseries", "--preset", "case3", "--damping", "0.01", "--alpha", "0.5", "--eta-M", "60", "--tau-max", "10"]
_IL = ["instability-lines", "--preset", "case4", "--damping", "0.1", "--serial", "--quiet"]
_RUN = ["atlas", "run", "--preset", "case3", "--axis", "kappa_b", "values", "1,2", "--store", "{store}"]
_PLOT = ["atlas", "plot", "atlas.zarr", "--x", "kappa_b"]
#: (argv, the two options the one-line refusal names) of the pairs of one subcommand
COMMAND_PAIRS = [
    (_MCV + ["--eta-M", "60", "--mass", "3000"], ("--eta-M", "--mass")),
    (_MCV + ["--eta-M", "60", "--eta-M", "70"], ("--eta-M 60", "--eta-M 70")),
    (_MCV + ["--eta-M", "60", "--digits", "8", "--digits", "9"], ("--digits 8", "--digits 9")),
    (_MCV + ["--eta-M", "60", "--kappa-c", "10", "--kappa-c", "20"], ("--kappa-c 10", "--kappa-c 20")),
    (_MCV + ["--eta-w", "5", "--eta-body", "5", "--kappa-s", "0.5", "--eta-d", "0.2", "--eta-M", "60"],
     ("--eta-M", "--eta-w")),
    (["flexibility", "--preset", "case4", "--damping", "0.1", "--alpha", "0.4", "--q", "0.05", "--q-range", "0.1",
      "1", "10"], ("--q-range", "--q")),
    (["flexibility", "--preset", "case4", "--damping", "0.1", "--alpha", "0.4", "--alpha", "0.5", "--q", "0.05"],
     ("--alpha 0.4", "--alpha 0.5")),
    (_TS + ["--sam", "--dtau", "0.01"], ("--dtau", "--green")),
    (_TS + ["--sam", "--weights", "exact"], ("--weights", "--green")),
    (_TS + ["--green", "100", "--dq", "0.01"], ("--dq", "--sam")),
    (_TS + ["--green", "rigid", "--bilateral"], ("--bilateral", "--green rigid")),
    (_TS + ["--eta-M", "70", "--sam"], ("--eta-M 60", "--eta-M 70")),
    (_IL + ["--no-resonances"], ("--no-resonances", "--plot")),
    (["reproduce", "19", "--list"], ("--list", "FIG 19")),
    (["reproduce", "--fast"], ("--fast", "FIG")),
    (["reproduce", "--out", "figs"], ("--out", "FIG")),
    (_RUN + ["--mu-s", "4", "--axis", "mu_s", "values", "3,4"], ("--mu-s 4", "--axis mu_s")),
    (_RUN + ["--damping", "0.01", "--axis", "damping", "values", "0.01,0.1"], ("--damping 0.01", "--axis damping")),
    (_RUN + ["--eta-p", "0.01", "--axis", "damping", "values", "0.01,0.1"], ("--eta-p 0.01", "--axis damping")),
    (["atlas", "run", *PHYS, "--c_p", "2000", "--axis", "damping", "values", "0.01,0.1", "--store", "{store}"],
     ("--c_p 2000", "--axis damping")),
    (["atlas", "run", *PHYS, "--k_s", "1e6", "--axis", "eta_s", "values", "0,1", "--store", "{store}"],
     ("--k_s 1e6", "--axis eta_s")),
    (_RUN + ["--eta-M", "60", "--quantities", "force_cv"], ("--eta-M 60", "--quantities force_cv")),
    (_RUN + ["--alpha", "0.1", "1"], ("--alpha 0.1 1", "--quantities force_cv")),
    (_RUN + ["--quantities", "force_cv,mass_cv"], ("--quantities force_cv,mass_cv", "--eta-M")),
    (_RUN + ["--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"], ("--workers 2", "--scheduler")),
    (_RUN + ["--kappa-c", "10"], ("--kappa-c", "--eta-M")),
    (_PLOT + ["--no-contours"], ("--no-contours", "--y")),
    (_PLOT + ["--sel", "kappa_b=2"], ("--sel kappa_b=2", "--x kappa_b")),
    (_PLOT + ["--y", "kappa_p", "--sel", "kappa_p=2"], ("--sel kappa_p=2", "--y kappa_p")),
]

#: the speed in km/h or m/s in place of α (physical units): a typed --alpha, the two units, no
#: physical units (the α-range commands have an --alpha default: a speed replaces it)
_SPEED_BASE = {"flexibility": (["flexibility", "{P}", "--q", "0.05"], ["--alpha", "0.4"], ["1000"]),
               "d-decomposition": (["d-decomposition", "{P}", "--eta-M", "60"], ["--alpha", "0.5"], ["1000"]),
               "timeseries": (["timeseries", "{P}", "--eta-M", "60", "--tau-max", "10", "--sam"], ["--alpha", "0.5"],
                              ["1000"]),
               "instability-lines": (["instability-lines", "{P}", "--serial", "--quiet"], ["--alpha", "1.1", "1.3"],
                                     ["3200", "3700"]),
               "mass-critical-velocity": (["mass-critical-velocity", "{P}", "--eta-M", "60"], ["--alpha", "1.1", "1.3"],
                                          ["3200", "3700"]),
               "atlas run": (["atlas", "run", "{P}", "--eta-M", "60", "--axis", "kappa_b", "values", "1", "--store",
                              "{store}"], ["--alpha", "1.1", "1.3"], ["3200", "3700"])}
for _base, _alpha, _v in _SPEED_BASE.values():
    _phys = [w for x in _base for w in (PHYS + ["--damping", "0.1"] if x == "{P}" else [x])]
    _preset = [w for x in _base for w in (["--preset", "case3", "--damping", "0.1"] if x == "{P}" else [x])]
    _kmh, _mps = " ".join(["--speed-kmh", *_v]), " ".join(["--speed-mps", *_v])
    COMMAND_PAIRS += [
        (_phys + _alpha + ["--speed-kmh", *_v], (" ".join(_alpha), _kmh)),
        (_phys + ["--speed-mps", *_v] + _alpha, (" ".join(_alpha), _mps)),
        (_phys + ["--speed-kmh", *_v, "--speed-mps", *_v], (_kmh, _mps)),
        (_preset + ["--speed-kmh", *_v], (_kmh, "physical units")),
        (_preset + ["--speed-mps", *_v], (_mps, "physical units")),
    ]
COMMAND_PAIRS += [  # a speed no requested quantity uses
    (_RUN + ["--speed-kmh", "300", "3000"], ("--speed-kmh 300 3000", "--quantities force_cv"))]


def _pair_rows():
    rows = []
    for command, base in BASE.items():
        for track, names in TRACK_PAIRS:
            if command == "critical-velocities" and any(o in track for o in ("--damping", "--c_p", "--c_b")):
                continue  # a damping option is refused there alone (below)
            rows.append(([v for w in base for v in (track if w == "{P}" else [w])], names))
    for option in NO_DAMPING:
        rows.append((["critical-velocities", "--preset", "case3", *option], (" ".join(option), "no effect")))
    rows.append((["critical-velocities", "--preset", "case3", "--damping", "0.01", "--eta-p", "0.01"],
                 ("--damping 0.01, --eta-p 0.01", "no effect")))
    return rows + COMMAND_PAIRS


PAIRS = _pair_rows()


class _Computed(Exception):
    """A library function was called: the refusal came too late."""


@pytest.fixture
def nothing_computes(monkeypatch):
    """Every public function of ``ts`` raises :class:`_Computed` (and the plots, the reproduction)."""
    from trackstab_exact import plotting

    def blocked(name):
        def f(*args, **kwargs):
            raise _Computed(name)
        return f

    for name in ts.__all__:
        if callable(getattr(ts, name)) and name[0].islower() and name not in ("progress_default",):
            monkeypatch.setattr(ts, name, blocked(name))
    for name in plotting.__all__:
        monkeypatch.setattr(plotting, name, blocked(name))


def _run(argv, tmp_path, capsys):
    argv = [w.replace("{store}", str(tmp_path / "a.zarr")) for w in argv]
    try:
        code = main(argv)
    except SystemExit as e:  # argparse
        code = e.code
    out, err = capsys.readouterr()
    return code, out, err


def _one_line(err: str) -> str:
    assert err.count("\n") == 1 and err.endswith("\n"), f"stderr is not one line: {err!r}"
    return err[:-1]


@pytest.mark.parametrize("argv, names", PAIRS, ids=[" ".join(a[:1] + list(n)) for a, n in PAIRS])
def test_a_dropped_option_is_refused_in_one_line(argv, names, nothing_computes, tmp_path, capsys):
    """Exit code 2, one line naming both options, before any computation (no store is made)."""
    code, out, err = _run(argv, tmp_path, capsys)
    line = _one_line(err)
    assert code == 2, line
    assert line.startswith("trackstab "), line
    for name in names:
        assert name in line, (name, line)
    assert not (tmp_path / "a.zarr").exists()


# ------------------------------------------------------------------------------ the other careless inputs
@pytest.fixture
def incomplete(monkeypatch):
    """mass_critical_velocity as on an unresolved search: strict raises IncompleteResultError with
    the partial result, strict=False returns it (complete=False)."""
    P = ts.TrackParams.preset("case4").with_damping("1e-6")
    partial = ts.MassCriticalVelocity(P, Fraction(60), mpmath.mpf("0.447082"), mpmath.mpf("0.00677"), 6, 2, 1e-6,
                                      (Fraction(1, 20), Fraction(5)), complete=False,
                                      completeness="1 trace stalled even in ball arithmetic")

    def f(params, eta_M, alpha_range, *, digits, kappa_c=None, strict=True):
        if strict:
            raise ts.IncompleteResultError("the onset α = 0.447082 was found, but the search below it is not "
                                           "complete: 1 trace(s) stalled even in ball arithmetic; pass "
                                           "strict=False to get the result marked incomplete", partial)
        return partial

    monkeypatch.setattr(ts, "mass_critical_velocity", f)


def _raises(exc):
    def f(*args, **kwargs):
        raise exc
    return f


@pytest.fixture
def interrupted(monkeypatch):
    """Ctrl-C during the computation of reproduce and atlas run."""
    monkeypatch.setattr(ts, "reproduce_figure", _raises(KeyboardInterrupt()))
    monkeypatch.setattr(ts, "atlas", _raises(KeyboardInterrupt()))


@pytest.fixture
def library_error(monkeypatch):
    """A library error with a message of several lines."""
    monkeypatch.setattr(ts, "d_decomposition", _raises(ts.ResonanceCountError("found 2 resonances\n(expected 1, "
                                                                              "3 or 5)", {})))


@pytest.fixture
def no_atlas_extra(monkeypatch):
    """dask cannot be imported (the atlas extra is not installed)."""
    monkeypatch.setitem(sys.modules, "dask", None)


@pytest.fixture
def library(monkeypatch):
    """The library runs (its own refusal is checked, before any computation)."""


#: (argv, exit code, the pattern the one line of stderr matches, how the library behaves)
CARELESS = [
    (_MCV + ["--eta-M", "1e300"], 2, r"error: --eta-M 1e300 is outside the supported range of the mass ratio ηM "
                                     r"\(eta_M\): \[0\.001, 1e\+12\]$", "nothing_computes"),
    (["mass-critical-velocity", *PHYS, "--damping", "0.1", "--mass", "1e30"], 2,
     r"--mass 1e30 \(ηM = 2\.06218e28\) is outside the supported range .*eta_M.*\[0\.001, 1e\+12\]", "nothing_computes"),
    (_MCV + ["--eta-w", "5e12", "--eta-body", "5", "--kappa-s", "0.5", "--eta-d", "0.2"], 2,
     r"eta_M \(the vehicle's static mass\) = 5e\+12 is outside the supported range \[0\.001, 1e\+12\]", "library"),
    (_RUN + ["--eta-M", "60", "1e13"], 2, r"--eta-M 1e13 is outside the supported range", "nothing_computes"),
    (_MCV + ["--eta-M", "60"], 1, r"^trackstab mass-critical-velocity: error: the onset .* not complete: .*; "
                                  r"--allow-incomplete prints the result marked complete=False$", "incomplete"),
    (_MCV + ["--eta-M", "60", "--allow-incomplete"], 0, r"warning: the result is incomplete \(complete=False\): "
                                                        r"1 trace stalled", "incomplete"),
    (["reproduce", "17"], 130, r"^trackstab reproduce: interrupted$", "interrupted"),
    (_RUN, 130, r"^trackstab atlas: interrupted$", "interrupted"),
    (_DD + ["--eta-M", "60"], 1, r"error: ResonanceCountError: found 2 resonances \(expected 1, 3 or 5\)$",
     "library_error"),
    (_RUN, 1, r"error: the atlas needs dask\.distributed, xarray and zarr \(dask cannot be imported\): "
              r"pip install 'trackstab_exact\[atlas\]'$", "no_atlas_extra"),
    (_PLOT, 1, r"pip install 'trackstab_exact\[atlas\]'$", "no_atlas_extra"),
    (_IL + ["--plot", "lines.xyz"], 2, r"--plot lines\.xyz: unknown image format 'xyz'; give one of .*\.png",
     "nothing_computes"),
    (_IL + ["--plot", "lines"], 2, r"--plot lines: no file extension; give one of", "nothing_computes"),
    (_PLOT + ["--out", "map.xyz"], 2, r"--out map\.xyz: unknown image format", "nothing_computes"),
    (_IL + ["--csv", "/proc/lines.csv"], 2, r"--csv /proc/lines\.csv: cannot be written", "nothing_computes"),
    (_IL + ["--csv", "/no/such/folder/lines.csv"], 2, r"--csv .*: the folder /no/such/folder does not exist",
     "nothing_computes"),
    (["reproduce", "19", "--out", "/proc/figs"], 2, r"--out /proc/figs: cannot be written", "nothing_computes"),
    (_MCV[:3] + ["--damping", "abc", "--eta-M", "60"], 2, r"error: --damping: cannot read 'abc' as a real number$",
     "nothing_computes"),
    (["mass-critical-velocity", *PHYS, "--eta-M", "60"], 2,
     r"params must be damped .* use --c_p, --c_b, --c_f \(N s/m²\) or --damping ETA$", "library"),
    (["mass-critical-velocity", "--preset", "case3", "--eta-M", "60"], 2, r"use --damping ETA$", "library"),
    (["critical-velocities", "--preset", "case4", "--mu-s", "1e300"], 2,
     r"--mu-s 1e300 is more than 1000 times outside Table 2's admissible range \[1, 6\] of μs", "nothing_computes"),
    (["critical-velocities", *PHYS[:4], "--m_s", "1e9", *PHYS[6:]], 2,
     r"μs = 1\.666667e7 \(from the physical units\) is more than 1000 times outside Table 2", "nothing_computes"),
    (["flexibility", "--preset", "case4", "--damping", "1e-6", "--alpha", "1e9", "--q", "0.05"], 2,
     r"--alpha 1e9 is above the supported α ≤ 20", "nothing_computes"),
]


@pytest.mark.parametrize("argv, code, pattern, behaviour", CARELESS,
                         ids=[f"{a[0]} {code} {b}" for a, code, _, b in CARELESS])
def test_careless_input_ends_in_one_line(argv, code, pattern, behaviour, request, tmp_path, capsys, monkeypatch):
    """The exit code (2: the arguments, 1: the library, 130: interrupted), one line on stderr."""
    monkeypatch.chdir(tmp_path)
    request.getfixturevalue(behaviour)
    got, out, err = _run(argv, tmp_path, capsys)
    line = _one_line(err)
    assert got == code, line
    assert re.search(pattern, line), line
    if got == 0:  # the partial result is printed, marked
        assert "alpha_cr = 0.447082" in out and "False" in out


def test_atlas_store_mismatch_shows_where_the_settings_differ():
    """The differing part of a long setting is shown (not the common start of both)."""
    from trackstab_exact.parameter_atlas.store import AtlasStoreError, check_settings

    P = ts.TrackParams.preset("case3")
    stored, wanted = {"base": repr(P.with_damping("1e-4"))}, {"base": repr(P.with_damping("1e-6"))}
    with pytest.raises(AtlasStoreError) as e:
        check_settings("a.zarr", stored, wanted, chunks_given=True)
    text = str(e.value)
    assert "0.0001" in text and "1e-06" in text and "\n" not in text, text


def test_atlas_library_call_draws_no_progress_by_default(monkeypatch):
    """ts.atlas leaves progress to the session default (off in library calls, and never into a file)."""
    from trackstab_exact.parameter_atlas import run

    seen = {}
    monkeypatch.setattr(run, "_compute_atlas", lambda plan, store, cluster, command, **kw: seen.update(bar=cluster.progress))
    ts.atlas(ts.TrackParams.preset("case3"), {"kappa_b": [2, 3]}, damping=0, quantities=("force_cv",), workers=1)
    assert seen == {"bar": False}
    with ts.progress_default(True):  # the command line's default: still no bar into a non-terminal
        ts.atlas(ts.TrackParams.preset("case3"), {"kappa_b": [2, 3]}, damping=0, quantities=("force_cv",), workers=1)
    assert seen == {"bar": False}


def test_atlas_in_an_unguarded_script_is_refused_before_the_cluster_starts(tmp_path):
    """A script that calls ts.atlas at its top level would run again in every spawned worker: one
    clear error saying what to write, nothing started, no store; under the guard it passes."""
    call = ('ts.atlas(ts.TrackParams.preset("case3"), {"kappa_b": [2, 3]}, damping=0, quantities=("force_cv",), '
            'workers=1, store="s.zarr")')
    (tmp_path / "unguarded.py").write_text(
        "import trackstab_exact as ts\n"
        "from trackstab_exact.parameter_atlas.processes import unguarded_main_line\n"
        "print('unguarded line', unguarded_main_line())\n"
        f"{call}\n")
    (tmp_path / "guarded.py").write_text(
        "import trackstab_exact as ts\n"
        "from trackstab_exact.parameter_atlas.processes import unguarded_main_line\n"
        "def main():\n"
        "    print('unguarded line', unguarded_main_line())\n"
        "if __name__ == '__main__':\n"
        "    main()\n")
    r = subprocess.run([sys.executable, "unguarded.py"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "unguarded line 3" in r.stdout
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("RuntimeError: atlas(...) is called at the top level of ") and "(line 4)" in last
    assert "'if __name__ == \"__main__\":'" in last and r.stderr.count("Traceback") == 1
    assert not (tmp_path / "s.zarr").exists()
    r = subprocess.run([sys.executable, "-"], input=f"import trackstab_exact as ts\n{call}\n", cwd=tmp_path,
                       capture_output=True, text=True, timeout=120)  # read from stdin: cannot be imported again
    assert r.returncode == 1 and r.stderr.strip().splitlines()[-1].startswith("RuntimeError: atlas(...) starts "
                                                                               "worker processes"), r.stderr
    assert not (tmp_path / "s.zarr").exists()
    r = subprocess.run([sys.executable, "guarded.py"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and r.stdout == "unguarded line None\n", r.stderr


def test_every_subcommand_refuses_an_option_given_twice(capsys):
    """The first value of a repeated option would be dropped silently: refused in one line."""
    for argv in (["critical-velocities", "--digits", "8", "--digits", "9"], ["reproduce", "--out", "a", "--out", "b"],
                 ["atlas", "plot", "s", "--x", "a", "--x", "b"]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        line = _one_line(capsys.readouterr().err)
        assert e.value.code == 2 and "given twice" in line, line

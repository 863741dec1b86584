"""Results that print, convert and plot , with the bare values still reachable."""

from __future__ import annotations

import pickle
import re

import flint
import numpy as np
import pytest

import trackstab_exact as ts
from trackstab_exact import TrackParams
from trackstab_exact.cli import main

CASE3 = TrackParams.preset("case3").with_damping("0.01")
CASE4 = TrackParams.preset("case4").with_damping("1e-6")


def test_long_results_print_head_tail_and_count():
    g = ts.green_time_series(CASE3, "0.46369", 60, None, 500, 0.0258)
    text = str(g)
    lines = text.splitlines()
    assert len(lines) < 20 and f"[{g.tau.size} rows x 4 columns]" in text and "..." in text
    assert lines[3].split()[0] == "0" and lines[-2].split()[0] == f"{g.tau[-1]:.10g}"   # first and last rows
    assert len(g.to_records()) == g.tau.size                                             # all rows still there


def test_stability_prints_and_stays_an_int():
    n = ts.stability(CASE4, "0.4518", 60)
    assert isinstance(n, int) and n == 2 and int(n) == 2 and n > 0 and f"{n}" == "2" and n + 1 == 3
    assert n.N == 2 and n.verdict == "unstable" and not n.stable
    text = str(n)
    assert "unstable" in text and re.search(r"\b2\b", text) and "0.4518" in text
    assert repr(pickle.loads(pickle.dumps(n))) == repr(n)
    r = n.locate_roots()                       # the unstable root(s), Green's route
    assert r == 2 and r.roots and all(z.imag < 0 for z in r.roots) and "unstable_roots" in str(r)
    assert abs(r.roots[0].real - 0.00995) < 1e-4
    s = ts.stability(CASE4, "0.4517", 60, method="branches")
    assert s == 0 and s.stable and "stable" in str(s)
    assert s.plot() is not None


def test_flexibility_arrays_print_convert_and_stay_arrays():
    q = np.linspace(0.01, 2, 200)
    K = ts.flexibility(CASE3, 0.46, q)
    assert isinstance(K, np.ndarray) and K.shape == (200,) and K.dtype == complex
    assert type(K.values) is np.ndarray and type(K + 1) is np.ndarray and type(np.abs(K)) is np.ndarray
    assert type(K[3:]) is np.ndarray and isinstance(K[0], complex)
    text = str(K)
    assert "Re K" in text and "[200 rows x 4 columns]" in text and len(text.splitlines()) < 20
    assert "ηp=0.01" in text
    fig = K.plot()
    assert len(fig.axes) == 2
    assert type(pickle.loads(pickle.dumps(K))) is type(K)


def test_sam_series_defaults_print_and_stay_an_array():
    taus = np.arange(0.0, 101, 5.0)
    s = ts.sam_time_series(CASE3, "0.46369", 60, taus)                    # the CLI's a, q_max, dq
    explicit = ts.sam_time_series(CASE3, "0.46369", 60, taus, "1e-4", "2.5", "5e-5")
    assert np.array_equal(s, explicit) and (s.a, s.q_max, s.dq) == (1e-4, 2.5, 5e-5)
    assert isinstance(s, np.ndarray) and type(s - explicit) is np.ndarray and s.shape == taus.shape
    assert "a = 0.0001, q_max = 2.5, dq = 5e-05" in str(s) and "tau" in str(s)
    assert s.ok and s.error_alias < 1e-5
    assert s.plot() is not None


def test_ball_prints_the_digits_it_certifies():
    K = ts.flexibility(CASE4, "0.4517", "0.05", digits=40)
    text = str(K)
    assert re.match(r"\[8\.\d{39} \+/- ", text)              # 40 significant digits (15 before)
    assert isinstance(K, flint.acb) and isinstance(K * 2, flint.acb)     # still an acb
    assert K.real.str(40, radius=False).startswith("8.287767544124422808555884708831126364")
    assert float(K.rad()) < 1e-38
    Kq = ts.flexibility(CASE4, "0.4517", "0.05", digits=20, derivative=True)[1]
    assert re.match(r"\[-25\.\d{18} \+/- ", str(Kq))


def test_cli_stability_limit_prints_earned_digits(capsys):
    """The Green's limit agrees with the certified 0.451710491628607 to ~14 digits; it prints 13."""
    assert main(["stability", "--preset", "case4", "--damping", "1e-6", "--alpha", "0.4517", "--eta-M", "60",
                 "--limit", "0.4518"]) == 0
    out = capsys.readouterr().out
    m = re.search(r"alpha_limit = ([0-9.]+)\s+\((\d+) digits earned", out)
    assert m
    text, digits = m.group(1), int(m.group(2))
    assert len(text.replace("0.", "", 1)) == digits <= 14
    assert abs(float(text) - 0.451710491628607) <= 10 ** (-digits) * 0.4518      # the digits are right


def test_library_calls_draw_no_progress_bars(capsys):
    ts.parametric_sweep(CASE3, np.linspace(0.3, 0.4, 3))       # library calls default to no progress bar
    ts.d_decomposition(CASE3, "0.46369", 60)
    assert capsys.readouterr().err == ""
    from trackstab_exact.progress import progress_default, resolve

    assert resolve(None) is False and resolve(True) is False   # stderr is not a terminal here
    with progress_default(True):
        ts.parametric_sweep(CASE3, np.linspace(0.3, 0.4, 3))
    assert capsys.readouterr().err == ""

"""The slice scan's refinement tests each interval once per change, the argument-principle
counts of a mass search are made on the slice scans it has, and ``import trackstab_exact``
loads a stage at its first use: each gives what the plain route gives."""

from __future__ import annotations

import importlib
import pickle
import subprocess
import sys
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import trackstab_exact as ts

scan = importlib.import_module("trackstab_exact.instability.scan")
slices = importlib.import_module("trackstab_exact.instability.slices")
argument = importlib.import_module("trackstab_exact.instability.argument")
intervals = importlib.import_module("trackstab_exact.instability.intervals")

CASE1 = ts.TrackParams.preset("case1").with_damping("1e-10")
CASE4 = ts.TrackParams.preset("case4").with_damping("1e-6")


def _refine_every_interval(params, alpha, s, sg, bps, gf, rtol, max_rounds, problem):
    """The refinement as first written: every same-sign interval tested in every round, every
    sign certified again."""
    af = float(alpha)
    for _ in range(max_rounds):
        same = (sg[:-1] == sg[1:]) & (sg[:-1] != 0)
        idx = np.nonzero(same)[0]
        if idx.size == 0:
            break
        q = s.q
        bound, _Mg = scan._interval_bounds(s, bps, gf)  # every interval, ρ anew
        H, _t = scan._hermite_min(q[idx], q[idx + 1], s.g[idx], s.g[idx + 1], s.gp[idx], s.gp[idx + 1])
        m = (H * sg[idx][:, None]).min(axis=1)
        sus = (m < bound[idx]) & ((q[idx + 1] - q[idx]) > 1e-13 * np.maximum(q[idx + 1], 1e-300))
        if not sus.any():
            break
        j = idx[sus]
        s = scan.merge_samples(s, scan.evaluate_samples(params, af, 0.5 * (q[j] + q[j + 1]), rtol, problem))
        sg = scan._certified_signs(params, alpha, s, problem)
    return s, sg


@pytest.mark.parametrize("params, alpha", [(CASE1, "0.1535"), (CASE4, "0.4471"), (CASE4, "0.2")])
def test_incremental_refinement_is_the_full_one(params, alpha):
    a = Fraction(alpha)
    bps = np.array(scan.branch_points_cached(params, a), dtype=complex)
    q_hi = scan.q_max(bps)
    s0 = scan.evaluate_samples(params, float(a), scan._scan_grid(bps, q_hi, 0.15))
    s0, _q = scan._with_tail(params, float(a), s0, bps, q_hi, 0.15, scan.SCAN_RTOL, scan.RIGID)
    sg0 = scan._certified_signs(params, a, s0)
    s1, sg1, rho1 = scan._refine(params, a, s0, sg0, bps, 0.15, scan.SCAN_RTOL, 60, scan.RIGID)
    s2, sg2 = _refine_every_interval(params, a, s0, sg0, bps, 0.15, scan.SCAN_RTOL, 60, scan.RIGID)
    assert s1.q.size > s0.q.size  # the refinement did something
    for x, y in ((s1.q, s2.q), (s1.K, s2.K), (s1.Kq, s2.Kq), (s1.rel, s2.rel), (sg1, sg2),
                 (rho1, scan.sample_rho(s2.q, bps))):
        assert x.shape == y.shape and x.tobytes() == y.tobytes()
    brackets = [(j, j + 1) if sg2[j] * sg2[j + 1] < 0 else (j + 1, j + 1) for j in range(len(s2.q) - 1)
                if s2.q[j + 1] > 0 and (sg2[j] * sg2[j + 1] < 0 or (sg2[j + 1] == 0 and j + 1 < len(s2.q) - 1))]
    assert scan._brackets(s1, sg1) == brackets


@pytest.mark.parametrize("params, alpha", [(CASE1, "0.1535"), (CASE1, "0.06"), (CASE4, "0.4471"), (CASE4, "2")])
def test_the_tail_evaluated_with_the_grid_leaves_the_grid_as_it_is(params, alpha):
    a = Fraction(alpha)
    bps = np.array(scan.branch_points_cached(params, a), dtype=complex)
    q_hi = scan.q_max(bps)
    grid = scan._scan_grid(bps, q_hi, 0.15)
    tail = scan._tail_points(q_hi)
    alone = scan.evaluate_samples(params, float(a), grid)
    with_grid, t = scan._grid_and_tail(params, float(a), grid, tail, scan.SCAN_RTOL, scan.RIGID)
    for x, y in ((alone.q, with_grid.q), (alone.K, with_grid.K), (alone.Kq, with_grid.Kq), (alone.rel, with_grid.rel)):
        assert x.tobytes() == y.tobytes()
    sep = scan.evaluate_samples(params, float(a), tail)
    assert np.array_equal(t.q, tail)
    assert np.allclose(t.K, sep.K, rtol=10 * scan.SCAN_RTOL, atol=0)  # within the values' stated error


@pytest.mark.parametrize("params, alpha, eta_M, kappa_c",
                         [(CASE4, Fraction(9, 20), 60.0, None), (CASE4, Fraction(2, 5), 600.0, Fraction(50)),
                          (CASE1, Fraction(9, 20), 10.0, None)])
def test_counts_on_slice_scans_are_the_argument_principle(params, alpha, eta_M, kappa_c):
    slices._SCANNED.clear()
    level = (eta_M, kappa_c)
    lo, hi = alpha - Fraction(1, 20), alpha + Fraction(1, 20)
    slices.prefetch(params, lo, hi, Fraction(1, 100), 0.15, "serial", counts={alpha: (level,), hi: (level,)})
    assert set(k[1] for k in slices._SCANNED) == {alpha, hi}  # serial: the counted slices only
    for a in (alpha, hi):
        n = slices.slice_count(params, a, 0.15, level)
        assert n == argument.stability_by_argument(params, a, eta_M, kappa_c=kappa_c)
        assert n == ts.stability(params, a, eta_M, kappa_c=kappa_c)
    # a level the job did not count: counted on the scan kept in this process, the same N
    other = (eta_M + 1, kappa_c)
    assert slices.slice_count(params, alpha, 0.15, other) == argument.stability_by_argument(
        params, alpha, eta_M + 1, kappa_c=kappa_c)
    slices._COUNTING_SCANS.clear()
    assert slices.slice_count(params, alpha, 0.15, other) is None  # neither counted nor kept
    # a process pool's worker gets the work item pickled: the same counts
    item = pickle.loads(pickle.dumps((params, hi, 0.15, slices.RIGID, (level,))))
    assert slices._slice_job(item).counts == ((level, slices.slice_count(params, hi, 0.15, level)),)
    assert slices.slice_count(params, lo, 0.15, level) is None  # not scanned
    slices._SCANNED.clear()


def test_a_second_level_counts_on_the_slice_scans_of_the_first(monkeypatch):
    """The mass CV of another contact spring on a track searched already: no slice of the search
    is scanned again (its counts are made on the kept scans), and the answer is that of a
    process that has computed nothing before."""
    P = ts.TrackParams.preset("case4").with_damping("1e-2")
    rng = (Fraction(2, 5), Fraction(3, 5))
    ts.clear_caches()
    ts.mass_critical_velocity(P, 15, rng, digits=10, executor="serial")
    made = []
    real = scan.scan_slice
    monkeypatch.setattr(slices, "scan_slice", lambda p, a, **kw: made.append(a) or real(p, a, **kw))
    monkeypatch.setattr(argument, "scan_slice", lambda p, a, **kw: made.append(a) or real(p, a, **kw))
    warm = ts.mass_critical_velocity(P, 15, rng, digits=10, executor="serial", kappa_c=200)
    seeding = np.array([float(a) for a in slices._slice_alphas(rng[0], rng[1], Fraction(1, 100))])
    again = [a for a in made if np.min(np.abs(seeding - float(a))) < 1e-13]
    assert made and not again  # scanned: only count points off the slices (the level's own cuts)
    monkeypatch.undo()
    ts.clear_caches()
    cold = ts.mass_critical_velocity(P, 15, rng, digits=10, executor="serial", kappa_c=200)
    assert repr(warm) == repr(cold)


@given(st.lists(st.floats(0.0, 1.0), max_size=4, unique=True), st.booleans())
@settings(max_examples=60, deadline=None)
def test_the_middle_count_stands_for_the_span_that_holds_it(fracs, with_lo):
    lo, hi = 0.4, 0.5
    cuts = [lo] + sorted(lo + f * (hi - lo) for f in fracs if 0 < f < 1) + [hi]
    spans = list(zip(cuts[:-1], cuts[1:]))
    out = intervals._stand_ins({"mid": 7, "lo": 1, "hi": 3}, (lo, hi), spans, with_lo)
    mids = [k for k, v in out.items() if v == 7]
    assert len(mids) <= 1
    for k in mids:  # the span holds the middle, away from its crossings
        assert spans[k][0] + 1e-10 < 0.45 < spans[k][1] - 1e-10
    if not mids:
        assert any(abs(c - 0.45) <= 1e-9 * (hi - lo) + 1e-15 for c in cuts)
    assert out[len(spans) + int(with_lo)] == 3 and (out.get(len(spans)) == 1) == with_lo


def test_the_kept_scans_stay_within_their_budget(monkeypatch):
    from types import SimpleNamespace
    monkeypatch.setattr(slices, "_COUNTING_SAMPLES_MAX", 250)
    monkeypatch.setattr(slices, "_COUNTING_SCANS", type(slices._COUNTING_SCANS)())
    fake = [SimpleNamespace(samples=SimpleNamespace(q=np.zeros(n))) for n in (100, 100, 100, 400)]
    for k, f in enumerate(fake[:3]):
        slices._keep_counting_scan(k, f)
    assert list(slices._COUNTING_SCANS) == [1, 2]  # the least recent dropped
    slices._COUNTING_SCANS.move_to_end(1)  # a count made on it: recent again
    slices._keep_counting_scan(0, fake[0])
    assert list(slices._COUNTING_SCANS) == [1, 0]
    slices._keep_counting_scan(3, fake[3])  # one scan over the budget alone is still kept
    assert list(slices._COUNTING_SCANS) == [3]


def test_the_package_imports_a_stage_at_its_first_use():
    code = ("import sys, trackstab_exact as ts\n"
            "eager = {m for m in sys.modules if m.startswith('trackstab_exact.')}\n"
            "assert eager <= {'trackstab_exact.api', 'trackstab_exact.version'}, eager\n"
            "f = ts.mass_critical_velocity\n"
            "heavy = [m for m in ('green', 'steady', 'parameter_atlas', 'figures', 'finite_beam', 'timeseries',"
            " 'resonance') if 'trackstab_exact.' + m in sys.modules]\n"
            "assert not heavy, heavy\n"
            "assert all(hasattr(ts, n) for n in ts.__all__) and set(ts.__all__) <= set(dir(ts))\n"
            "assert ts.polynomials is sys.modules['trackstab_exact._generated'] and ts.green.green_sum is ts.green_sum\n"
            "try:\n    ts.no_such_name\nexcept AttributeError:\n    pass\nelse:\n    raise SystemExit('no error')\n")
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)

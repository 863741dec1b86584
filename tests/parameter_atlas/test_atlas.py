"""The critical-velocity atlas: dask.distributed, Zarr region writes, resumption,
fault tolerance, refusals, the stored layout, the CLI.

Clusters here have at most 2 worker processes and are always closed by the test that made
them.  Mass-CV tests use damping 0.1 and a narrow α-range (cheap points).
"""

import json
import math
import os
import signal
import subprocess
import sys
import time
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("distributed")
xr = pytest.importorskip("xarray")
zarr = pytest.importorskip("zarr")

from distributed import Client, LocalCluster  # noqa: E402

import trackstab_exact as ts  # noqa: E402
from trackstab_exact.parameter_atlas import (STATUS_NAMES, AtlasStoreError, linear_axis, log_axis,  # noqa: E402
                                             table2_axis)
from trackstab_exact.parameter_atlas import axes as axes_mod  # noqa: E402
from trackstab_exact.parameter_atlas import point as point_mod  # noqa: E402
from trackstab_exact.parameter_atlas.layout import variables_for  # noqa: E402
from trackstab_exact.parameter_atlas.plan import AtlasPlan, auto_chunks, compute_chunk, point_order, snake  # noqa: E402
from trackstab_exact.parameter_atlas.point import (FAILED, INCOMPLETE, NO_INSTABILITY, OK,  # noqa: E402
                                                   PAST_BUCKLING, UNSTABLE_AT_START, compute_point)
from trackstab_exact.cli import main  # noqa: E402

CASE4 = ts.TrackParams.preset("case4")
MASS_AXES = {"kappa_b": ["0.1", "0.12", "0.15"], "mu_s": [F(5, 2), 3, F(7, 2)]}
MASS_RANGE = (F(3, 5), F(4, 5))  # every mass CV of MASS_AXES at ηM = 10, damping 0.1 lies in it


def _cluster(n=2, processes=True):
    return LocalCluster(n_workers=n, threads_per_worker=1, processes=processes, dashboard_address=":0",
                        silence_logs=40)


@pytest.fixture(scope="module")
def client():
    cluster = _cluster()
    c = Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def _force_only(store, client, **kw):
    axes = kw.pop("axes", {"kappa_p": log_axis("0.03", 30, 6), "kappa_b": linear_axis(1, 5, 5)})
    return ts.atlas(ts.TrackParams.preset("case3"), axes, damping=0, quantities=("force_cv",), store=store,
                    client=client, progress=False, **kw)


def _same(a, b, names):
    for n in names:
        x, y = a[n].values, b[n].values
        if x.dtype.kind == "f":
            np.testing.assert_array_equal(x, y, err_msg=n)
        else:
            assert x.tolist() == y.tolist(), n


# --------------------------------------------------------------------------- helpers, plan
def test_no_function_shadows_the_package():
    """``ts.atlas`` is the function; its package is ``trackstab_exact.parameter_atlas``."""
    import importlib
    import inspect

    pkg = importlib.import_module("trackstab_exact.parameter_atlas")
    assert inspect.isfunction(ts.atlas) and ts.atlas is pkg.atlas
    for name in ("open_atlas", "linear_axis", "log_axis", "table2_axis", "AtlasStoreError", "AtlasIncompleteError"):
        assert getattr(ts, name) is getattr(pkg, name), name
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("trackstab_exact.atlas")


def test_run_record_is_what_the_store_keeps():
    from trackstab_exact.parameter_atlas.run import AtlasRun

    r = AtlasRun(start="t0", command="c", chunks_skipped=2)
    r.lost.append(((0, 0), RuntimeError("gone")))
    rec = r.record()
    assert list(rec) == ["start", "command", "chunks_skipped", "chunks_computed", "chunks_lost", "scheduler",
                         "workers", "end"]
    assert rec["chunks_skipped"] == 2 and "lost" not in rec and json.loads(json.dumps(rec)) == rec


def test_axis_helpers():
    assert linear_axis(0, 70, 3) == (0, 35, 70)
    v = log_axis("0.03", 42000, 7)
    assert v[0] == F(3, 100) and v[-1] == 42000 and all(isinstance(x, F) for x in v)
    r = [math.log(float(b) / float(a)) for a, b in zip(v, v[1:])]
    assert max(r) - min(r) < 1e-10
    assert table2_axis("kappa_p", 5)[0] == ts.TABLE2_RANGES["kappa_p"][0]
    assert table2_axis("eta_s", 3) == (0, 35, 70)  # starts at 0: linear
    with pytest.raises(ValueError, match="lo, hi > 0"):
        log_axis(0, 1, 3)
    with pytest.raises(ValueError, match="no Table 2 range"):
        table2_axis("damping", 3)


@given(st.lists(st.integers(1, 5), min_size=1, max_size=4))
def test_snake_visits_every_index_once_by_neighbour_steps(shape):
    path = snake(tuple(shape))
    assert len(path) == math.prod(shape) == len(set(path))
    for a, b in zip(path, path[1:]):
        assert sum(abs(i - j) for i, j in zip(a, b)) == 1


@settings(max_examples=30)
@given(st.lists(st.tuples(st.integers(1, 9), st.integers(1, 9)), min_size=1, max_size=3))
def test_chunks_partition_the_grid(dims):
    shape = tuple(n for n, _ in dims)
    chunks = tuple(min(c, n) for n, c in dims)
    names = ("mu_s", "mu_b", "kappa_p")[:len(shape)]
    axes = tuple(axes_mod.Axis(nm, tuple(F(k + 1) for k in range(n))) for nm, n in zip(names, shape))
    plan = AtlasPlan(CASE4, axes, (), ("force_cv",), 12, (F(1, 20), F(5)), chunks)
    seen = np.zeros(shape, int)
    for cid in plan.chunk_ids():
        seen[plan.region(cid)] += 1
    assert (seen == 1).all() and len(plan.chunk_ids()) == plan.n_chunks


def test_auto_chunks_depend_only_on_the_grid():
    c = auto_chunks((24, 24), ("force_cv",), 0)
    assert math.prod(c) <= 576 / 16 and all(1 <= x <= 24 for x in c)
    c = auto_chunks((24, 24), ("force_cv", "mass_cv"), 2)  # ~6 s a point: a few points per task
    assert 1 <= math.prod(c) <= 4
    assert auto_chunks((3,), ("force_cv",), 0) == (1,)


@given(st.lists(st.integers(1, 4), min_size=1, max_size=4), st.data())
@settings(max_examples=40, deadline=None)
def test_vehicle_axes_are_innermost_and_split_last(shape, data):
    shape = tuple(shape)
    vdims = tuple(sorted(data.draw(st.sets(st.integers(0, len(shape) - 1)))))
    order = point_order(shape, vdims)
    assert sorted(order) == sorted(np.ndindex(*shape))  # every point once
    track = [k for k in range(len(shape)) if k not in vdims]
    runs = [tuple(j[k] for k in track) for j in order]
    # the points of one track follow each other (each track point is one run)
    assert len([r for i, r in enumerate(runs) if i == 0 or r != runs[i - 1]]) == math.prod(shape[k] for k in track)
    c = auto_chunks(shape, ("mass_cv",), 1, vdims)
    assert all(1 <= x <= n for x, n in zip(c, shape))
    if any(c[k] < shape[k] for k in vdims):  # a vehicle axis split: every track axis is at 1
        assert all(c[k] == 1 for k in track)


def test_points_sharing_a_track_are_the_points_computed_alone():
    """An atlas chunk over a track axis and the contact spring (the spring innermost: each
    track's scans serve its springs) gives, bit for bit, what each point gives in a process
    that has computed nothing before it."""
    P = CASE4.with_damping("0.1")
    ax = axes_mod.check_axes(P, {"kappa_b": ["0.1", "0.12"], "kappa_c": [10, 30, 1000]})
    plan = AtlasPlan(P, ax, (F(10),), ("mass_cv",), 12, MASS_RANGE, (2, 3))
    ts.clear_caches()
    shared = compute_chunk(plan, (0, 0)).arrays
    for j in np.ndindex(2, 3):
        ts.clear_caches()
        alone = compute_point(plan.params_at(j), plan.quantities, plan.eta_M, plan.alpha_range, plan.digits,
                              plan.vehicle_at(j))
        m = alone.mass[0]
        assert m.status == OK and shared["mass_cv_status"][j + (0,)] == OK
        assert (shared["mass_cv"][j + (0,)], shared["mass_cv_err"][j + (0,)], shared["mass_cv_q"][j + (0,)]) \
            == (m.alpha, m.alpha_err, m.q)
        assert shared["mass_cv_completeness"][j + (0,)] == m.completeness


# --------------------------------------------------------------------------- one point
def test_point_statuses():
    P = CASE4.with_damping("0.1")
    r = compute_point(P.with_(eta_N=3), ("force_cv", "mass_cv"), (F(10),), MASS_RANGE, 12)
    assert r.status == PAST_BUCKLING and r.force.status == PAST_BUCKLING and r.mass[0].status == PAST_BUCKLING
    assert compute_point(P.with_(eta_N=3), ("mass_cv",), (F(10),), MASS_RANGE, 12).status == PAST_BUCKLING
    r = compute_point(P, ("mass_cv",), (F(10),), (F(1, 2), F(3, 5)), 12)  # the CV 0.6729 lies above
    assert r.mass[0].status == NO_INSTABILITY and math.isnan(r.mass[0].alpha)
    r = compute_point(P, ("mass_cv",), (F(10),), (F(7, 10), F(4, 5)), 12)  # unstable from 0.7 on
    assert r.mass[0].status == UNSTABLE_AT_START
    r = compute_point(P, ("force_cv",), (), MASS_RANGE, 12)
    assert r.status == OK and r.force.label == "CV2" and r.error == ""


def test_failure_is_recorded_not_raised(monkeypatch):
    def boom(params, digits):
        raise ArithmeticError("enclosure too wide (test)")
    monkeypatch.setattr(point_mod, "critical_velocities", boom)
    r = compute_point(CASE4, ("force_cv",), (), MASS_RANGE, 12)
    assert r.status == FAILED and r.error == "force_cv: ArithmeticError: enclosure too wide (test)"


def test_incomplete_answers_are_kept_and_marked(monkeypatch):
    P = CASE4.with_damping("0.1")
    whole = ts.mass_critical_velocity(P, 10, MASS_RANGE, digits=12)
    r = compute_point(P, ("mass_cv", "intervals"), (F(10),), MASS_RANGE, 12)
    assert r.status == OK and "Krawczyk" in r.mass[0].guarantee and r.mass[0].completeness
    assert 0 < r.mass[0].alpha_err < 1e-20 and r.intervals[0].n == 1

    def stalled(*a, **k):
        raise ts.IncompleteResultError("the onset was found, but a trace stalled (test)", whole)
    monkeypatch.setattr(point_mod, "mass_critical_velocity", stalled)
    m = compute_point(P, ("mass_cv",), (F(10),), MASS_RANGE, 12).mass[0]
    assert m.status == INCOMPLETE and m.alpha == float(whole.alpha) and "a trace stalled (test)" in m.error

    def stalled_no_onset(*a, **k):
        raise ts.IncompleteResultError("no instability found, but a trace stalled (test)")
    monkeypatch.setattr(point_mod, "mass_critical_velocity", stalled_no_onset)
    r = compute_point(P, ("force_cv", "mass_cv"), (F(10),), MASS_RANGE, 12)
    assert r.mass[0].status == INCOMPLETE and math.isnan(r.mass[0].alpha) and r.status == INCOMPLETE
    assert r.force.status == OK


def test_failed_point_does_not_stop_the_atlas(monkeypatch):
    real = point_mod.critical_velocities

    def flaky(params, digits):
        if params.kappa_b == 2:
            raise ArithmeticError("enclosure too wide (test)")
        return real(params, digits=digits)
    monkeypatch.setattr(point_mod, "critical_velocities", flaky)
    cluster = _cluster(1, processes=False)  # in this process, so the patch reaches the worker
    try:
        with Client(cluster) as c:
            ds = ts.atlas(CASE4, {"kappa_b": [1, 2, 3]}, damping=None, quantities=("force_cv",), client=c,
                          chunks=1, progress=False)
    finally:
        cluster.close()
    assert ds.status.values.tolist() == [OK, FAILED, OK]
    assert ds.error.values[1] == "force_cv: ArithmeticError: enclosure too wide (test)"
    assert math.isnan(ds.force_cv.values[1]) and ds.force_cv.values[2] > 0
    assert ds.attrs["complete"]


# --------------------------------------------------------------------------- the cluster
def test_3x3_atlas_on_2_workers_equals_serial(client, tmp_path):
    P = CASE4.with_damping("0.1")
    ds = ts.atlas(CASE4, MASS_AXES, damping="0.1", eta_M=(10,), store=tmp_path / "a.zarr", client=client,
                  chunks=(2, 2), alpha_range=MASS_RANGE, progress=False)
    assert ds.status.shape == (3, 3) and (ds.status.values == OK).all()
    for i, kb in enumerate(MASS_AXES["kappa_b"]):
        for j, ms in enumerate(MASS_AXES["mu_s"]):
            p = P.with_(kappa_b=kb, mu_s=ms)
            r = ts.critical_velocities(p, digits=12)[0]
            m = ts.mass_critical_velocity(p, 10, MASS_RANGE, digits=12)
            pt = ds.isel(kappa_b=i, mu_s=j, eta_M=0)
            assert float(pt.force_cv) == pytest.approx(float(r.alpha), rel=1e-12, abs=0)
            assert (int(pt.force_cv_branch), str(pt.force_cv_label.values)) == (r.branch, r.label)
            assert float(pt.mass_cv) == pytest.approx(float(m.alpha), rel=1e-12, abs=0)
            assert float(pt.mass_cv_q) == pytest.approx(float(m.q), rel=1e-12, abs=0)
            assert int(pt.mass_cv_N) == m.unstable_components


class _Stop(Exception):
    pass


def test_resume_computes_only_the_missing_chunks(client, tmp_path):
    full = _force_only(tmp_path / "full.zarr", client, chunks=(2, 2))
    first = []

    def stop_after_3(cid, _client):
        first.append(cid)
        if len(first) == 3:
            raise _Stop
    with pytest.raises(_Stop):
        _force_only(tmp_path / "r.zarr", client, chunks=(2, 2), _on_chunk=stop_after_3)
    part = xr.open_zarr(tmp_path / "r.zarr")
    assert not part.attrs["complete"]
    assert int((part.status.values != 0).sum()) == sum(np.prod([s.stop - s.start for s in _region(c)]) for c in first)
    secs = part.compute_seconds.values.copy()
    second = []
    ds = _force_only(tmp_path / "r.zarr", client, chunks=(2, 2), _on_chunk=lambda cid, _c: second.append(cid))
    n_chunks = 3 * 3
    assert sorted(second) == sorted(set(snake((3, 3))) - set(first)) and len(second) == n_chunks - 3
    assert ds.attrs["last_run_chunks_skipped"] == 3 and ds.attrs["last_run_chunks_computed"] == n_chunks - 3
    assert ds.attrs["complete"]
    done = ~np.isnan(secs)  # the first run's points keep their stored timings: not recomputed
    np.testing.assert_array_equal(ds.compute_seconds.values[done], secs[done])
    _same(ds, full, ["force_cv", "force_cv_err", "force_cv_p", "force_cv_branch", "force_cv_label", "status"])
    assert len(json.loads(ds.attrs["runs"])) == 2


def _region(cid, chunks=(2, 2), shape=(6, 5)):
    return tuple(slice(i * c, min((i + 1) * c, n)) for i, c, n in zip(cid, chunks, shape))


def test_chunk_without_status_is_recomputed(client, tmp_path):
    """A writer killed between a chunk's data and its status leaves the chunk to be redone."""
    store = tmp_path / "w.zarr"
    full = _force_only(store, client, chunks=(2, 2))
    status = zarr.open_group(store, mode="r+")["status"]
    status[2:4, 2:4] = 0  # chunk (1, 1): data written, commit mark not
    seen = []
    ds = _force_only(store, client, chunks=(2, 2), _on_chunk=lambda cid, _c: seen.append(cid))
    assert seen == [(1, 1)]
    _same(ds, full, ["force_cv", "status"])


def test_damaged_status_chunks_are_recomputed(client, tmp_path):
    """A status chunk whose file was cut short (a write stopped on a store that does not write
    files whole) fails its checksum; one holding a value that is no status code is not trusted
    either: both chunks are computed and written again, the others kept."""
    store = tmp_path / "d.zarr"
    full = _force_only(store, client, chunks=(2, 2))
    f = store / "status" / "1.1"
    f.write_bytes(f.read_bytes()[: f.stat().st_size // 2])  # chunk (1, 1) cut short
    with pytest.raises(RuntimeError):
        zarr.open_group(store, mode="r")["status"][2:4, 2:4]
    zarr.open_group(store, mode="r+")["status"][0:2, 0:2] = 49  # chunk (0, 0): no status code
    seen = []
    ds = _force_only(store, client, chunks=(2, 2), _on_chunk=lambda cid, _c: seen.append(cid))
    assert sorted(seen) == [(0, 0), (1, 1)] and ds.attrs["complete"]
    _same(ds, full, ["force_cv", "force_cv_err", "force_cv_label", "status"])


def test_killed_worker_loses_nothing(tmp_path):
    axes = {"kappa_p": log_axis("0.03", 30, 20), "kappa_b": linear_axis(1, 5, 30)}
    killed = []

    def kill_one(cid, client):
        if killed:
            return
        busy = [w for w, keys in client.processing().items() if keys]
        victim = busy[0] if busy else next(iter(client.nthreads()))
        pid = client.run(os.getpid, workers=[victim])[victim]
        os.kill(pid, signal.SIGKILL)
        killed.append(victim)
    cluster = _cluster()
    try:
        with Client(cluster) as c:
            ds = _force_only(tmp_path / "k.zarr", c, axes=axes, chunks=(10, 10), _on_chunk=kill_one)
            assert killed and killed[0] not in c.nthreads()  # the victim really died
    finally:
        cluster.close()
    assert ds.attrs["complete"] and (ds.status.values == OK).all()
    base = ts.TrackParams.preset("case3")
    for i, kp in enumerate(axes["kappa_p"]):
        for j, kb in enumerate(axes["kappa_b"]):
            a = ts.critical_velocities(base.with_(kappa_p=kp, kappa_b=kb), digits=12)[0].alpha
            assert float(ds.force_cv.values[i, j]) == pytest.approx(float(a), rel=1e-12, abs=0)


def test_killed_only_worker_loses_nothing(tmp_path):
    """A one-worker cluster whose worker is killed (its nanny starts another): the chunks still to
    run need the plan, which must be recomputed, not lost with the worker that held it."""
    axes = {"kappa_p": log_axis("0.03", 30, 10), "kappa_b": linear_axis(1, 5, 30)}  # 3 chunks
    killed = []

    def kill_it(cid, client):
        if not killed:
            (victim,) = client.nthreads()
            os.kill(client.run(os.getpid)[victim], signal.SIGKILL)
            killed.append(victim)
    cluster = _cluster(n=1)
    try:
        with Client(cluster) as c:
            ds = _force_only(tmp_path / "k1.zarr", c, axes=axes, chunks=(10, 10), _on_chunk=kill_it)
            assert killed and killed[0] not in c.nthreads()  # the victim died; another took its place
    finally:
        cluster.close()
    assert ds.attrs["complete"] and (ds.status.values == OK).all()
    runs = json.loads(ds.attrs["runs"])
    assert [(r["chunks_computed"], r["chunks_lost"]) for r in runs] == [(3, 0)]
    base = ts.TrackParams.preset("case3")
    for i, j in ((0, 0), (4, 17), (9, 29)):
        a = ts.critical_velocities(base.with_(kappa_p=axes["kappa_p"][i], kappa_b=axes["kappa_b"][j]), digits=12)[0]
        assert float(ds.force_cv.values[i, j]) == pytest.approx(float(a.alpha), rel=1e-12, abs=0)


def _stored_points(store) -> int:
    try:
        return int((zarr.open_group(store, mode="r")["status"][...] != 0).sum())
    except Exception:  # not created yet, or a chunk being written right now
        return -1


@pytest.mark.slow  # a whole CLI atlas run killed and resumed (~15 s)
def test_killed_client_process_resumes(tmp_path):
    psutil = pytest.importorskip("psutil")
    store = tmp_path / "kc.zarr"
    args = ["atlas", "run", "--preset", "case3", "--axis", "kappa_p", "log", "0.03", "30", "40",
            "--axis", "kappa_b", "lin", "1", "5", "40", "--chunks", "5", "--store", str(store),
            "--workers", "1", "--quiet"]
    proc = subprocess.Popen([sys.executable, "-m", "trackstab_exact.cli", *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        t0 = time.monotonic()
        while _stored_points(store) <= 0 and proc.poll() is None and time.monotonic() - t0 < 120:
            time.sleep(0.1)
        kids = psutil.Process(proc.pid).children(recursive=True)
        proc.kill()  # SIGKILL: no clean-up in the client
        proc.wait(30)
    finally:
        if proc.poll() is None:  # pragma: no cover
            proc.kill()
    _, alive = psutil.wait_procs(kids, timeout=60)  # its workers notice and exit
    for k in alive:  # pragma: no cover - never seen; do not leave them running
        k.kill()
    done = _stored_points(store)
    assert 0 < done < 1600
    assert main(args) == 0
    ds = xr.open_zarr(store)
    assert ds.attrs["complete"] and ds.attrs["last_run_chunks_skipped"] * 25 == done
    base = ts.TrackParams.preset("case3")
    for i, j in ((0, 0), (17, 33), (39, 39)):
        kp, kb = ds.kappa_p.attrs["exact_values"][i], ds.kappa_b.attrs["exact_values"][j]
        a = ts.critical_velocities(base.with_(kappa_p=kp, kappa_b=kb), digits=12)[0].alpha
        assert float(ds.force_cv.values[i, j]) == pytest.approx(float(a), rel=1e-12, abs=0)


# --------------------------------------------------------------------------- refusals
@pytest.mark.parametrize("axes, kw, message", [
    ({"kappa_q": [1, 2]}, {}, "unknown axis name 'kappa_q'"),
    ({"kappa_p": []}, {}, "axis 'kappa_p' is empty"),
    ({"kappa_p": [-1, 2]}, {}, "axis 'kappa_p': value -1 is outside the physical domain"),
    ({"kappa_b": [3, 2]}, {}, "strictly increasing"),
    ({"kappa_b": [2, 3]}, {"quantities": ("force_cv", "mass_cv")}, "need the mass ratio"),
    ({"kappa_b": [2, 3]}, {"quantities": ("mass_cv",), "eta_M": 60, "damping": 0}, "need damping > 0"),
    ({"kappa_b": [2, 3]}, {"quantities": ("speed",)}, "unknown quantity 'speed'"),
    ({}, {}, "axes is empty"),
    ({"kappa_b": [2, 3]}, {"workers": 0}, "workers must be an integer >= 1"),
    ({"kappa_b": [2, 3]}, {"workers": None, "client": 42}, "client must be None, a scheduler address"),
    ({"kappa_c": [0, 1]}, {"quantities": ("mass_cv",), "eta_M": 10}, "axis 'kappa_c': value 0 is outside"),
    ({"kappa_c": [1, 2]}, {}, "kappa_c .* needs a mass quantity"),
    ({"kappa_b": [2, 3]}, {"kappa_c": 10}, "kappa_c .* needs a mass quantity"),
    ({"kappa_b": [2, 3]}, {"quantities": ("mass_cv",), "eta_M": 10, "kappa_c": -1}, "kappa_c must be > 0"),
    ({"kappa_c": [1, 2]}, {"quantities": ("mass_cv",), "eta_M": 10, "kappa_c": 5},
     "kappa_c= and a kappa_c axis exclude each other"),
])
def test_bad_input_is_refused_in_one_line_and_nothing_written(tmp_path, axes, kw, message):
    store = tmp_path / "bad.zarr"
    kw = {"damping": "0.1", "quantities": ("force_cv",), "workers": 1, **kw}
    with pytest.raises(ValueError, match=message) as e:
        ts.atlas(CASE4, axes, store=store, progress=False, **kw)
    assert "\n" not in str(e.value)
    assert not store.exists()


def test_contact_spring_axis_equals_direct_calls(client, tmp_path):
    """κc (a vehicle-side axis, not a TrackParams field) on a tiny grid: every point is the direct
    mass CV with that κc; the store names κc and resumes; the force CV does not depend on it."""
    P = CASE4.with_damping("0.1").with_(kappa_b="0.1")
    axes = {"kappa_b": ["0.1"], "kappa_c": [10, 1000]}
    store = tmp_path / "kc.zarr"
    ds = ts.atlas(CASE4, axes, damping="0.1", eta_M=(10,), store=store, client=client, chunks=1,
                  alpha_range=MASS_RANGE, progress=False)
    assert ds.status.dims == ("kappa_b", "kappa_c") and (ds.status.values == OK).all()
    assert ds.kappa_c.attrs["exact_values"] == ["10", "1000"] and ds.kappa_c.attrs["long_name"] == "κc"
    assert "κc = k_c χ/k_f" in ds.kappa_c.attrs["description"] and "kappa_c" in ds.attrs["method"]
    for j, kc in enumerate(axes["kappa_c"]):
        m = ts.mass_critical_velocity(P, 10, MASS_RANGE, digits=12, kappa_c=kc, executor="serial")
        pt = ds.isel(kappa_b=0, kappa_c=j, eta_M=0)
        assert float(pt.mass_cv) == pytest.approx(float(m.alpha), rel=1e-12, abs=0)
        assert float(pt.mass_cv_q) == pytest.approx(float(m.q), rel=1e-12, abs=0)
        assert int(pt.mass_cv_N) == m.unstable_components
    rigid = ts.mass_critical_velocity(P, 10, MASS_RANGE, digits=12, executor="serial")
    assert abs(float(ds.mass_cv[0, 0, 0]) - float(rigid.alpha)) > 1e-3  # κc = 10 reached the computation
    assert ds.force_cv.values[0, 0] == ds.force_cv.values[0, 1]
    again = ts.atlas(CASE4, axes, damping="0.1", eta_M=(10,), store=store, client=client, alpha_range=MASS_RANGE,
                     progress=False)
    assert again.attrs["last_run_chunks_computed"] == 0 and again.attrs["last_run_chunks_skipped"] == 2
    with pytest.raises(AtlasStoreError, match="other settings"):
        ts.atlas(CASE4, {"kappa_b": ["0.1"]}, damping="0.1", eta_M=(10,), store=store, client=client,
                 alpha_range=MASS_RANGE, progress=False, kappa_c=10)
    from trackstab_exact import plotting

    fig = plotting.plot_atlas(ds, "kappa_c", None, sel={"kappa_b": 0.1})
    assert fig.axes[0].get_xlabel() == "contact spring κc"


def test_fixed_contact_spring_is_recorded_and_rigid_settings_are_unchanged(client):
    """``atlas(..., kappa_c=K)``: the same numbers as the axis value K, κc in the attributes, a
    scalar coordinate and the settings; an atlas without κc has the settings of one made before κc
    existed (no new key), so its stores open and resume as they are."""
    P = CASE4.with_damping("0.1").with_(kappa_b="0.1")
    ds = ts.atlas(CASE4, {"kappa_b": ["0.1"]}, damping="0.1", eta_M=(10,), client=client, kappa_c=10,
                  alpha_range=MASS_RANGE, progress=False)
    m = ts.mass_critical_velocity(P, 10, MASS_RANGE, digits=12, kappa_c=10, executor="serial")
    assert float(ds.mass_cv[0, 0]) == pytest.approx(float(m.alpha), rel=1e-12, abs=0)
    assert ds.attrs["kappa_c"] == "10" and float(ds.kappa_c) == 10 and ds.kappa_c.dims == ()
    assert json.loads(ds.attrs["trackstab_atlas_settings"])["kappa_c"] == "10"
    assert "kappa_c='10'" in ds.attrs["command"]
    from trackstab_exact import plotting

    assert "contact spring κc = 10" in plotting.plot_atlas(ds, "kappa_b", None).axes[0].get_title()
    rigid = AtlasPlan(CASE4, (axes_mod.Axis("kappa_b", (F(1, 10),)),), (F(10),), ("mass_cv",), 12, MASS_RANGE, (1,))
    assert set(rigid.settings()) == {"base", "axes", "eta_M", "quantities", "digits", "alpha_range", "chunks",
                                     "v_ref_mps"}
    assert rigid.vehicle_at((0,)) == {}


def test_store_made_with_other_settings_is_refused(client, tmp_path):
    store = tmp_path / "s.zarr"
    _force_only(store, client, chunks=(2, 2))
    before = {p: p.stat().st_mtime_ns for p in store.rglob("*")}
    for kw in ({"digits": 15}, {"axes": {"kappa_p": log_axis("0.03", 30, 7), "kappa_b": linear_axis(1, 5, 5)}},
               {"chunks": (3, 3)}):
        with pytest.raises(AtlasStoreError, match="was made with other settings") as e:
            _force_only(store, client, **kw)
        assert "\n" not in str(e.value)
    assert {p: p.stat().st_mtime_ns for p in store.rglob("*")} == before  # nothing written
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("not a store")
    with pytest.raises(AtlasStoreError, match="not a Zarr group"):
        _force_only(tmp_path / "other", client)
    ds = _force_only(store, client)  # no chunks given: the store's are used, nothing recomputed
    assert ds.attrs["last_run_chunks_computed"] == 0


def test_store_reopens_with_plain_open_zarr(client, tmp_path):
    store = tmp_path / "o.zarr"
    phys = ts.TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="4.8e7", k_b="1.08e8",
                                        k_f="6e7", c_p=0)
    ts.atlas(phys, {"kappa_b": [1, 2, 3]}, damping=None, quantities=("force_cv",), store=store,
             client=client, progress=False)
    ds = xr.open_zarr(store)
    expected = {v.name for v in variables_for(("force_cv",), physical=True)}
    assert set(ds.data_vars) == expected
    assert ds.kappa_b.attrs["exact_values"] == ["1", "2", "3"]
    assert ds.status.attrs["flag_meanings"].split() == list(STATUS_NAMES)
    for key in ("trackstab_exact_version", "digits", "damping", "method", "start_time", "end_time", "command"):
        assert ds.attrs[key] != "", key
    v_ref = float(phys.v_ref)
    np.testing.assert_allclose(ds.force_cv_kmh.values, ds.force_cv.values * v_ref * 3.6, rtol=1e-15)
    assert ds.attrs["v_ref_mps"] == pytest.approx(v_ref)


def test_multi_threaded_workers_are_refused():
    cluster = LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=":0",
                           silence_logs=40)
    try:
        with Client(cluster) as c:
            with pytest.raises(ValueError, match="one thread per worker process"):
                ts.atlas(CASE4, {"kappa_b": [1, 2]}, damping=0, quantities=("force_cv",), client=c,
                         progress=False)
    finally:
        cluster.close()


def test_own_cluster_workers_run_without_dask_malloc_trim_and_profiler():
    seen = []

    def look(cid, client):
        if not seen:
            seen.extend(client.run(lambda: (os.environ.get("MALLOC_TRIM_THRESHOLD_"),
                                            __import__("dask").config.get("distributed.worker.profile.enabled")))
                        .values())
    ts.atlas(CASE4, {"kappa_b": [1, 2]}, damping=None, quantities=("force_cv",), workers=1, chunks=1,
             progress=False, _on_chunk=look)
    assert seen == [(None, False)]


# --------------------------------------------------------------------------- CLI and plots
def test_cli_run_resume_and_plot(tmp_path, capsys):
    store = str(tmp_path / "cli.zarr")
    argv = ["atlas", "run", "--preset", "case3", "--axis", "kappa_p", "log", "0.03", "3", "4",
            "--axis", "kappa_b", "values", "1,3", "--store", store, "--workers", "1", "--quiet"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "8 points" in out and "ok 8" in out
    assert main(argv) == 0
    assert "0 chunks computed" in capsys.readouterr().out
    ds = xr.open_zarr(store)
    assert ds.attrs["command"].startswith("trackstab atlas run --preset case3 --axis kappa_p log 0.03 3 4")
    assert main(["atlas", "plot", store, "--x", "kappa_p", "--y", "kappa_b", "--var", "force_cv",
                 "--out", str(tmp_path / "h.png")]) == 0
    assert main(["atlas", "plot", store, "--x", "kappa_p", "--var", "force_cv", "--sel", "kappa_b=3",
                 "--out", str(tmp_path / "l.png")]) == 0
    assert (tmp_path / "h.png").stat().st_size > 10_000 and (tmp_path / "l.png").stat().st_size > 10_000
    assert main(["atlas", "plot", store, "--x", "kappa_p", "--var", "force_cv"]) == 2
    assert "choose one with" in capsys.readouterr().err


def test_cli_bad_axis_is_one_line(tmp_path, capsys):
    store = tmp_path / "x.zarr"
    assert main(["atlas", "run", "--preset", "case3", "--axis", "kappa_p", "cubic", "1", "2", "3",
                 "--store", str(store)]) == 2
    err = capsys.readouterr().err
    assert "unknown spacing 'cubic'" in err and err.count("\n") == 1 and not store.exists()
    assert main(["atlas", "run", "--preset", "case3", "--axis", "kappa_p", "values", "-1,2", "--store", str(store)]) == 2
    err = capsys.readouterr().err
    assert "axis 'kappa_p': value -1 is outside the physical domain" in err and not store.exists()

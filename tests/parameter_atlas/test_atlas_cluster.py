"""The atlas on a real dask cluster: a ``dask scheduler`` and two ``dask worker`` processes (each a
nanny and its worker process, one thread) on localhost, ``trackstab atlas run --scheduler`` as a
subprocess, and one worker SIGKILLed (nanny and worker at once: a lost node) in the middle of the
run, once a chunk is stored and more remain.  The run must finish on the other worker, the store
be complete and equal, point by point (every value, every status), a serial run of the same
command (``--workers 1``); the victim's chunks are computed again.  The peak resident memory of
the worker processes (the kernel's high-water mark VmHWM; elsewhere psutil's RSS, sampled) is
read during the run and printed.

The subprocesses get this checkout first on ``PYTHONPATH`` and the default numba cache (warmed by
the serial run, which goes first); the dask settings are the README's (``DASK_CONFIG``: no
``MALLOC_TRIM_THRESHOLD_`` from the nanny, no profiler).  Ports are chosen by the scheduler
(``--port 0``, read back from its ``--scheduler-file``); every wait is a bounded poll; every
process started here is killed in a ``finally``.  Run by ``make test-cluster`` (and ``make
test-slow``).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")
psutil = pytest.importorskip("psutil")
xr = pytest.importorskip("xarray")
zarr = pytest.importorskip("zarr")

from distributed import Client  # noqa: E402

from trackstab_exact.cli import main  # noqa: E402
from trackstab_exact.parameter_atlas import STATUS_NAMES  # noqa: E402

pytestmark = pytest.mark.slow  # two clusters and two atlas runs (~40 s)

ROOT = Path(__file__).resolve().parents[2]
#: 36 mass-CV points (~0.25 s each) in 18 chunks of 2; the narrow α-range gives three statuses
#: (ok, no_instability_in_range, unstable_at_range_start)
ARGS = ["atlas", "run", "--preset", "case4", "--damping", "0.1", "--eta-M", "10", "--alpha", "0.66", "0.68",
        "--axis", "kappa_b", "lin", "0.05", "0.3", "6", "--axis", "mu_s", "lin", "2", "4", "6",
        "--chunks", "kappa_b=1,mu_s=2", "--quiet"]
N_POINTS, N_CHUNKS, CHUNK_POINTS = 36, 18, 2
TIMINGS = ("compute_seconds", "cpu_seconds")  # the only variables that differ between two runs
#: the README's settings for the workers of an atlas cluster ("The same call on many machines")
DASK_YAML = """distributed:
  nanny:
    pre-spawn-environ:
      MALLOC_TRIM_THRESHOLD_: null
  worker:
    profile:
      enabled: false
"""
START_TIMEOUT, RUN_TIMEOUT = 120, 300


def _env(tmp_path) -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    if env.get("MALLOC_TRIM_THRESHOLD_") == "65536":  # left here by an earlier LocalCluster's nanny
        del env["MALLOC_TRIM_THRESHOLD_"]
    (tmp_path / "dask").mkdir()
    (tmp_path / "dask" / "trackstab-atlas.yaml").write_text(DASK_YAML)
    env["DASK_CONFIG"] = str(tmp_path / "dask")
    return env


def _start(cmd, log: Path, env) -> subprocess.Popen:
    """A process in a session of its own (its whole group can be killed), output into ``log``."""
    with open(log, "wb") as fh:
        return subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=fh, stderr=subprocess.STDOUT, env=env,
                                start_new_session=True)


def _kill_group(p: subprocess.Popen) -> None:
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    try:
        p.wait(30)
    except subprocess.TimeoutExpired:  # pragma: no cover
        pass


def _tail(log: Path, n=1500) -> str:
    try:
        return f"--- {log.name}:\n" + log.read_text(errors="replace")[-n:]
    except OSError:
        return f"--- {log.name}: (none)"


def _wait(what: str, ok, procs, timeout: float, logs) -> None:
    """Poll ``ok()`` every 0.1 s until it is true; fail after ``timeout`` s or when a process died."""
    t0 = time.monotonic()
    while not ok():
        dead = [p.args for p in procs if p.poll() is not None]
        if dead or time.monotonic() - t0 > timeout:
            pytest.fail(f"{what}: {'exited: ' + str(dead[0]) if dead else f'not within {timeout} s'}\n"
                        + "\n".join(_tail(x) for x in logs))
        time.sleep(0.1)


def _stored_points(store: Path) -> int:
    """Points of the store with a status (-1: no store yet, or a chunk being written)."""
    try:
        return int((zarr.open_group(store, mode="r")["status"][...] != 0).sum())
    except Exception:
        return -1


def _peak_rss(pid: int) -> int:
    """The process' peak resident set so far (Linux: VmHWM), else its resident set now."""
    try:
        with open(f"/proc/{pid}/status") as fh:
            return next(int(line.split()[1]) * 1024 for line in fh if line.startswith("VmHWM:"))
    except (OSError, StopIteration, ValueError, IndexError):
        return psutil.Process(pid).memory_info().rss


class MemorySampler:
    """Peak RSS of the processes of each ``dask worker``: its nanny and its worker process
    (the kernel's high-water mark where it keeps one, so nothing between two samples is missed)."""

    def __init__(self, pids: dict):
        self.pids = pids  # (name, "nanny" | "worker") -> pid
        self.peak = {}    # the same keys -> bytes

    def sample(self) -> None:
        for who, pid in self.pids.items():
            try:
                rss = _peak_rss(pid)
            except psutil.Error:  # the killed worker
                continue
            self.peak[who] = max(self.peak.get(who, 0), rss)

    def report(self) -> str:
        return ", ".join(f"{n} {r} {b / 2**20:.0f} MiB" for (n, r), b in sorted(self.peak.items()))


def _same_store(a, b) -> None:
    assert a.attrs["trackstab_atlas_settings"] == b.attrs["trackstab_atlas_settings"]
    assert set(a.data_vars) == set(b.data_vars) and list(a.coords) == list(b.coords)
    for c in a.coords:
        np.testing.assert_array_equal(a[c].values, b[c].values, err_msg=c)
    for v in a.data_vars:
        if v in TIMINGS:
            assert np.isfinite(a[v].values).all() and np.isfinite(b[v].values).all(), v
            continue
        x, y = a[v].values, b[v].values
        assert x.dtype == y.dtype, v
        if x.dtype.kind == "f":
            np.testing.assert_array_equal(x, y, err_msg=v)  # bit for bit; NaN where NaN
        else:
            assert x.tolist() == y.tolist(), v


def _worker_pids(c: Client, workers: dict) -> tuple:
    """(name, role) -> pid of every nanny and worker process, and worker address -> name."""
    pids, names = {}, {}
    for addr, pid in c.run(os.getpid).items():
        name = next(n for n, p in workers.items() if psutil.Process(pid).ppid() == p.pid)
        pids[name, "nanny"], pids[name, "worker"], names[addr] = workers[name].pid, pid, name
    return pids, names


def _victim(c: Client, store: Path):
    """(address, keys in flight) of a worker computing atlas chunks, once a chunk is stored and
    at least four remain; None while that is not yet so."""
    done = _stored_points(store)
    if not CHUNK_POINTS <= done <= N_POINTS - 4 * CHUNK_POINTS:
        assert done <= N_POINTS - 4 * CHUNK_POINTS, f"the run got to {done} points before a worker could be killed"
        return None
    for addr, keys in c.processing().items():
        keys = [k for k in keys if not str(k).endswith("-plan")]
        if keys:
            return addr, keys
    return None


def _processing_runs(c: Client, key: str) -> list:
    """(timestamp, start, finish) of every transition of ``key`` in the scheduler's log."""
    def story(dask_scheduler, key=key):
        return [(float(t[5]), t[1], t[2]) for t in dask_scheduler.story(key)]
    return c.run_on_scheduler(story)


def _alive(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def _scheduler_address(path: Path):
    try:
        return json.loads(path.read_text())["address"]
    except (OSError, ValueError, KeyError):  # not written yet, or being written
        return None


def test_killed_worker_on_a_real_cluster(tmp_path, capsys):
    env = _env(tmp_path)
    # ---- a serial run of the same command: one worker process (it also warms the numba cache)
    serial_store = tmp_path / "serial.zarr"
    assert main(ARGS + ["--store", str(serial_store), "--workers", "1"]) == 0
    capsys.readouterr()
    serial = xr.open_zarr(serial_store, chunks=None)
    statuses = set(serial.status.values.ravel().tolist())
    assert len(statuses) == 3 and 0 not in statuses, statuses  # the comparison covers three statuses

    store = tmp_path / "cluster.zarr"
    sched_file = tmp_path / "scheduler.json"
    logs = [tmp_path / n for n in ("scheduler.log", "w0.log", "w1.log", "run.log")]
    procs, workers, pids = [], {}, {}
    c = None
    try:
        procs.append(_start([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                             "--port", "0", "--no-dashboard", "--idle-timeout", "600",
                             "--scheduler-file", str(sched_file)], logs[0], env))
        _wait("the scheduler", lambda: _scheduler_address(sched_file) is not None, procs, START_TIMEOUT, logs)
        addr = _scheduler_address(sched_file)
        for i, name in enumerate(("w0", "w1")):
            workers[name] = _start([sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file",
                                    str(sched_file), "--nthreads", "1", "--name", name, "--host", "127.0.0.1",
                                    "--no-dashboard", "--death-timeout", "120"], logs[1 + i], env)
            procs.append(workers[name])
        c = Client(addr, timeout="60s")
        c.wait_for_workers(2, timeout=START_TIMEOUT)
        _check_workers(c)
        pids, names = _worker_pids(c, workers)
        memory = MemorySampler(pids)

        run = _start([sys.executable, "-m", "trackstab_exact.cli", *ARGS, "--store", str(store),
                      "--scheduler", addr], logs[3], env)
        procs.append(run)
        found = []

        def ready():
            memory.sample()
            found.append(_victim(c, store))
            return found[-1] is not None
        _wait("a chunk stored with more to come", ready, procs, RUN_TIMEOUT, logs)
        victim_addr, in_flight = found[-1]
        name = names[victim_addr]
        t_kill = time.time()
        _kill_group(workers[name])  # the nanny and its worker process at once: a lost node
        _wait("the victim's worker process to die", lambda: not _alive(pids[name, "worker"]), [], 30, logs)
        _wait("the end of the run", lambda: (memory.sample(), run.poll() is not None)[1],
              [p for p in procs if p is not workers[name] and p is not run], RUN_TIMEOUT, logs)
        assert run.returncode == 0, _tail(logs[3])
        out = logs[3].read_text()
        assert f"{N_POINTS} points" in out and f"{N_CHUNKS} chunks computed, 0 skipped" in out, out
        assert victim_addr not in c.nthreads() and len(c.nthreads()) == 1
        rerun = 0
        for key in in_flight:  # the victim's chunks: every one stored, and sent to processing again
            story = _processing_runs(c, key)
            assert any((start, finish) == ("processing", "memory") for _, start, finish in story), story
            rerun += any(ts > t_kill and finish == "processing" for ts, _, finish in story)
        assert rerun >= 1, [_processing_runs(c, k) for k in in_flight]
    finally:
        if c is not None:
            c.close()
        for p in reversed(procs):
            _kill_group(p)
        for (_, role), pid in pids.items():  # a worker process that outlived its nanny's group
            if role == "worker" and _alive(pid):
                os.kill(pid, signal.SIGKILL)

    ds = xr.open_zarr(store, chunks=None)
    assert ds.attrs["complete"] and (ds.status.values != 0).all()
    (rec,) = json.loads(ds.attrs["runs"])
    assert (rec["scheduler"], rec["workers"], rec["chunks_computed"], rec["chunks_lost"]) == (addr, 2, N_CHUNKS, 0)
    _same_store(ds, serial)
    counts = {STATUS_NAMES[s]: int((ds.status.values == s).sum()) for s in sorted(statuses)}
    with capsys.disabled():
        print(f"\natlas on a real cluster: worker {name} killed with {len(in_flight)} chunk(s) assigned to it "
              f"({rerun} sent to the other worker after the kill); statuses {counts}; peak RSS: {memory.report()}")
    worker_peaks = [b for (_, role), b in memory.peak.items() if role == "worker"]
    assert len(worker_peaks) == 2 and max(worker_peaks) < 2 * 2**30, memory.report()


def _check_workers(c: Client) -> None:
    """The workers run this checkout's code, one thread each, with the README's dask settings."""
    files = c.run(lambda: __import__("trackstab_exact").__file__)
    assert all(Path(f).resolve().is_relative_to(ROOT) for f in files.values()), files
    assert set(c.nthreads().values()) == {1}
    assert set(c.run(os.getenv, "MALLOC_TRIM_THRESHOLD_").values()) == {None}
    profile = c.run(lambda: __import__("dask").config.get("distributed.worker.profile.enabled"))
    assert set(profile.values()) == {False}

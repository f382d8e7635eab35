"""Backends of the atlas: a local dask cluster gives the in-process answers; lost workers and schedulers stop
the run within a bounded time with ClusterLostError; a replacement worker lets it go on."""

from __future__ import annotations

import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import dask
import pytest
from distributed import Client, LocalCluster

from atlas import backends
from atlas.backends import ClusterLostError, DistributedBackend, InProcessBackend
from atlas.cache import ChunkCache
from atlas.result import AtlasResult
from atlas.sweep import run_sweep
from cuspidal import cli
from kinematics import CuspidalError

from ._grids import assert_same_fields, small_spec

#: Seconds a test waits beyond the configured worker timeout before it calls the run hung.
SLACK = 15.0


def _sleepy(seconds: float, i: int) -> int:
    time.sleep(seconds)
    return i


def _cluster(n: int = 1) -> LocalCluster:
    return LocalCluster(n_workers=n, threads_per_worker=1, processes=False, dashboard_address=None)


def test_in_process_backend_runs_every_task_in_order():
    got = list(InProcessBackend().map_unordered(_sleepy, [(0.0, i) for i in range(5)]))
    assert got == [((0.0, i), i) for i in range(5)]


def test_distributed_local_cluster_with_two_workers_matches_in_process(tmp_path):
    spec = small_spec()
    reference = run_sweep(spec, None, InProcessBackend())
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        res = run_sweep(spec, ChunkCache(tmp_path / "lib", spec), DistributedBackend(client))
        assert sorted(res.stats.computed) == list(range(spec.n_chunks))
        assert_same_fields(res, reference)
        # the CLI sends the same work to the running cluster with --scheduler ADDRESS
        out = tmp_path / "cli"
        rc = cli.main(["atlas", "--d3", "0.05:4:24", "--d4", "0.05:5:10", "--r2", "0.5:2:3", "--chunk", "60",
                       "--scheduler", cluster.scheduler_address, "--out", str(out), "--no-rerun", "--slices", "2",
                       "--no-progress"])
        assert rc == 0
        assert len(client.scheduler_info()["workers"]) == 2  # the cluster was left running
    assert_same_fields(AtlasResult.load(out / "atlas.npz"), reference)


def _drain(it) -> dict:
    """Consume ``it`` in a thread (so a hang fails the test instead of blocking it); returns what happened."""
    outcome: dict = {"results": []}

    def run():
        try:
            for _, r in it:
                outcome["results"].append(r)
        except Exception as exc:  # the outcome under test
            outcome["error"] = exc

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    outcome["thread"] = thread
    return outcome


def test_the_only_worker_dying_stops_the_run_within_the_timeout():
    with _cluster() as cluster, Client(cluster) as client:
        backend = DistributedBackend(client, worker_timeout=1.0)
        it = backend.map_unordered(_sleepy, [(0.05, i) for i in range(60)])
        next(it)
        cluster.scale(0)
        outcome = _drain(it)
        outcome["thread"].join(backend.worker_timeout + SLACK)
        assert not outcome["thread"].is_alive(), "the run hangs with no worker"
        assert isinstance(outcome.get("error"), ClusterLostError)
        assert len(outcome["results"]) < 59


def test_a_replacement_worker_within_the_timeout_lets_the_run_go_on():
    with _cluster() as cluster, Client(cluster) as client:
        backend = DistributedBackend(client, worker_timeout=20.0)
        it = backend.map_unordered(_sleepy, [(0.02, i) for i in range(30)])
        got = [next(it)[1]]
        cluster.scale(0)
        deadline = time.monotonic() + 10
        while client.nthreads() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not client.nthreads()  # the cluster really had no worker for a while
        cluster.scale(1)
        got += [r for _, r in it]
    assert sorted(got) == list(range(30))


def test_the_scheduler_going_away_is_a_cluster_lost_error_and_keeps_the_finished_chunks(tmp_path):
    # a real scheduler and worker in their own processes; the scheduler is killed mid-sweep
    dask_cli = str(Path(sys.executable).with_name("dask"))
    info = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen([dask_cli, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(info)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = None
    try:
        deadline = time.monotonic() + 30
        while not info.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        worker = subprocess.Popen([dask_cli, "worker", "--scheduler-file", str(info), "--nthreads", "1",
                                   "--no-nanny", "--no-dashboard"], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL)
        spec = small_spec(chunk=20)
        cache = ChunkCache(tmp_path / "cache", spec)
        with dask.config.set({"distributed.comm.timeouts.connect": "3s"}):
            client = Client(scheduler_file=str(info), timeout=30)
            client.wait_for_workers(1, timeout=30)

            def kill_scheduler(stage, done, total):
                if done == 3:
                    scheduler.kill()

            t0 = time.monotonic()
            try:
                with pytest.raises(ClusterLostError):
                    run_sweep(spec, cache, DistributedBackend(client, worker_timeout=30.0), progress=kill_scheduler)
                assert time.monotonic() - t0 < 30.0 + SLACK
            finally:
                client.close(timeout=3)
    finally:
        for p in (worker, scheduler):
            if p is not None:
                p.kill()
                p.wait()
    kept = len(cache.present())
    assert kept >= 3
    resumed = run_sweep(spec, ChunkCache(tmp_path / "cache", spec), InProcessBackend())
    assert len(resumed.stats.reused) == kept
    assert_same_fields(resumed, run_sweep(spec, None, InProcessBackend()))


def test_worker_timeout_must_be_positive():
    with pytest.raises(CuspidalError):
        DistributedBackend(client=None, worker_timeout=0)


@pytest.mark.parametrize("reply", [None, b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n"])
def test_scheduler_that_is_not_dask_is_one_clear_error(reply, capsys, tmp_path, monkeypatch):
    # a peer that accepts and stays silent (would block dask's handshake for ever), or that
    # answers something else (made dask allocate 3 EiB): one line, exit 2, within the timeout
    monkeypatch.setattr(backends, "CONNECT_TIMEOUT", 2.0)
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    conns = []

    def serve():
        while True:
            try:
                c, _ = server.accept()
            except OSError:
                return
            conns.append(c)
            if reply:
                c.sendall(reply)

    threading.Thread(target=serve, daemon=True).start()
    address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
    try:
        t0 = time.perf_counter()
        rc = cli.main(["atlas", "--d3", "0.05:4:5", "--d4", "0.05:5:5", "--scheduler", address,
                       "--out", str(tmp_path / "out"), "--no-progress"])
        elapsed = time.perf_counter() - t0
    finally:
        server.close()
        for c in conns:
            c.close()
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and elapsed < 30
    assert err[-1].startswith("cuspidal: error: ") and address in err[-1] and "Traceback" not in err[-1]

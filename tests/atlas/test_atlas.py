"""The parameter-space atlas (issue 5): chunked sweep, dask backends, resume, outputs, CLI errors."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from atlas import sweep as atlas_mod
from cuspidal import cli
from cuspidal.cli._progress import ProgressBar
from atlas.sweep import FIELDS, AtlasResult, SweepSpec, parse_axis, run_sweep, surface_distance
from atlas.backends import DistributedBackend, InProcessBackend
from atlas.cache import ChunkCache
from atlas.analysis import summarize, transitions
from atlas.oracle_sample import run_oracle, sample_designs
from kinematics import CuspidalError
from kinematics.classification import classify_batch
from kinematics.surfaces import c2, c3

ROOT = Path(__file__).resolve().parents[2]


def small_spec(**kw) -> SweepSpec:
    """720 designs across all five domains, r2 in {0.5, 1.25, 2}, 12 chunks of 60."""
    base = dict(d3=parse_axis("d3", "0.05:4:24"), d4=parse_axis("d4", "0.05:5:10"),
                r2=parse_axis("r2", "0.5:2:3"), chunk=60)
    base.update(kw)
    return SweepSpec(**base)


def assert_same_fields(a: AtlasResult, b: AtlasResult) -> None:
    for k in FIELDS:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


# ----------------------------------------------------------------------------- axes, spec, distance


def test_parse_axis_ranges_and_single_values():
    ax = parse_axis("d3", "0.05:4:400")
    assert (ax.lo, ax.hi, ax.n) == (0.05, 4.0, 400)
    assert ax.values[0] == 0.05 and ax.values[-1] == 4.0 and ax.values.size == 400
    one = parse_axis("r2", "1")
    assert one.n == 1 and one.values.tolist() == [1.0]
    with pytest.raises(CuspidalError, match="LO:HI:N"):
        parse_axis("d3", "1", allow_single=False)


@pytest.mark.parametrize("text, message", [
    ("4:0.05:400", "LO must be < HI"),
    ("1:2:0", "N must be >= 2"),
    ("1:2:1", "N must be >= 2"),
    ("1:2:2.5", "N must be an integer"),
    ("a:2:3", "LO must be a number"),
    ("1:2", "expected LO:HI:N"),
    ("nan:2:3", "finite"),
    ("-1:2:10", "lengths must be > 0"),
])
def test_parse_axis_rejects_malformed_ranges(text, message):
    with pytest.raises(CuspidalError, match=message):
        parse_axis("d3", text)


def test_grid_order_and_chunks_cover_every_design_once():
    spec = small_spec(chunk=7)
    seen = np.concatenate([np.arange(spec.size)[spec.chunk_slice(i)] for i in range(spec.n_chunks)])
    assert seen.tolist() == list(range(spec.size))
    d3, d4, r2 = spec.designs(np.array([0, 1, spec.r2.n, spec.size - 1]))
    assert r2[1] == spec.r2.values[1] and d4[2] == spec.d4.values[1] and d3[3] == spec.d3.values[-1]


def test_surface_distance_is_relative_along_d4():
    d3, r2 = np.array([2.5, 2.5, 0.5]), np.array([1.0, 1.0, 1.0])
    C2 = c2(1.0, d3, r2)
    d4 = np.array([1.02 * C2[0], 0.97 * c3(1.0, 2.5, 1.0), C2[2] * 1.5])
    dist, nearest = surface_distance(1.0, d3, d4, r2)
    assert dist[0] == pytest.approx(0.02, rel=1e-9) and nearest[0] == 2
    assert dist[1] == pytest.approx(0.03, rel=1e-9) and nearest[1] == 3
    assert nearest[2] in (2, 4) and dist[2] > 0.01  # d3 < d2: no C3, C4 exists


def test_cache_key_depends_on_every_sweep_parameter():
    spec = small_spec()
    keys = {spec.key(), replace(spec, samples=64).key(), replace(spec, chunk=61).key(), replace(spec, d2=2.0).key(),
            replace(spec, d4=parse_axis("d4", "0.05:5:11")).key(), replace(spec, r2=parse_axis("r2", "0.5")).key()}
    assert len(keys) == 6
    assert spec.key() == small_spec().key()
    assert spec.key("other-code") != spec.key()


# ----------------------------------------------------------------------------- sweep, backends, resume


def test_in_process_sweep_matches_classify_batch():
    spec = small_spec()
    res = run_sweep(spec, None, InProcessBackend())
    D3, D4, R2 = spec.grid()
    b = classify_batch(1.0, D3.ravel(), D4.ravel(), R2.ravel(), samples=spec.samples, workers=1)
    np.testing.assert_array_equal(res["numeric_domain"].ravel(), b.numeric_domain)
    np.testing.assert_array_equal(res["analytic_domain"].ravel(), b.analytic_domain)
    assert set(np.unique(res["numeric_domain"])) == {1, 2, 3, 4, 5}
    assert res.stats.computed == list(range(spec.n_chunks)) and res.stats.reused == []


def test_distributed_local_cluster_with_two_workers_matches_in_process(tmp_path):
    from distributed import Client, LocalCluster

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


def test_interrupted_sweep_resumes_without_recomputing_finished_chunks(tmp_path, monkeypatch):
    spec = small_spec()
    cache = ChunkCache(tmp_path, spec)

    def stop_after(k):
        def on_chunk(index):
            stop_after.count += 1
            if stop_after.count == k:
                raise KeyboardInterrupt

        stop_after.count = 0
        return on_chunk

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, cache, InProcessBackend(), on_chunk=stop_after(5))
    finished = cache.present()
    assert finished == [0, 1, 2, 3, 4]
    stamps = {i: cache.path(i).stat().st_mtime_ns for i in finished}

    calls = []
    real = atlas_mod.compute_chunk

    def counting(spec_, index):
        calls.append(index)
        return real(spec_, index)

    monkeypatch.setattr(atlas_mod, "compute_chunk", counting)
    resumed = run_sweep(spec, ChunkCache(tmp_path, spec), InProcessBackend())
    assert sorted(calls) == list(range(5, spec.n_chunks))          # only the missing chunks ran
    assert resumed.stats.reused == finished and sorted(resumed.stats.computed) == sorted(calls)
    assert {i: cache.path(i).stat().st_mtime_ns for i in finished} == stamps  # finished chunks untouched
    assert_same_fields(resumed, run_sweep(spec, None, InProcessBackend()))

    # a second run computes nothing; a different sweep reuses nothing
    calls.clear()
    again = run_sweep(spec, ChunkCache(tmp_path, spec), InProcessBackend())
    assert calls == [] and len(again.stats.reused) == spec.n_chunks
    other = replace(spec, samples=96)
    run_sweep(other, ChunkCache(tmp_path, other), InProcessBackend())
    assert sorted(calls) == list(range(other.n_chunks))


def test_unreadable_chunk_is_recomputed(tmp_path, caplog):
    spec = small_spec()
    cache = ChunkCache(tmp_path, spec)
    full = run_sweep(spec, cache, InProcessBackend())
    cache.path(3).write_bytes(b"not an npz")
    again = run_sweep(spec, ChunkCache(tmp_path, spec), InProcessBackend())
    assert again.stats.computed == [3]
    assert "unreadable" in caplog.text
    assert_same_fields(again, full)


def test_cli_sigint_then_resume(tmp_path):
    """The real command, interrupted by SIGINT mid-sweep, resumes from its cache."""
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "cuspidal.cli", "atlas", "--d3", "0.05:4:120", "--d4", "0.05:5:100", "--r2", "1",
            "--chunk", "200", "--scheduler", "in-process", "--out", str(out), "--no-rerun"]
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    chunks = None
    for _ in range(3000):  # wait (up to ~30 s) for the first two chunks on disk
        found = list(out.glob("cache/*/chunk-*.npz"))
        if len(found) >= 2:
            chunks = found
            break
        if proc.poll() is not None:
            break
        time.sleep(0.01)
    assert chunks is not None, proc.communicate()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "run the same command again to resume" in err
    kept = len(list(out.glob("cache/*/chunk-*.npz")))
    assert 2 <= kept < 60
    done = subprocess.run(argv + ["--json"], capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["sweep"]["reused"] == kept and summary["sweep"]["computed"] == 60 - kept
    assert summary["agreement"]["far_disagree"] == 0


# ----------------------------------------------------------------------------- analysis


def test_summary_confirms_the_paper_on_a_small_grid():
    res = run_sweep(small_spec(), None, InProcessBackend())
    s = summarize(res)
    for k, c in s["surfaces"].items():
        assert c["crossings_alone"] > 0, k
        assert c["crossings_with_expected_pair"] == c["crossings_alone"], (k, c)
        assert c["expected_changes_not_across_it_alone"] == 0
    assert s["surfaces"]["C4"]["crossings_with_paper_pair"] == 0  # C4 separates 3|5, not 4|5
    assert s["transitions_4_5"] == 0 and s["changes_without_surface"] == 0
    assert s["agreement"]["far_disagree"] == 0
    c7 = s["condition7"]
    assert c7["condition_only"] == 0 and c7["numeric_only"] == 0


def test_transitions_catch_a_domain_change_across_no_surface():
    res = run_sweep(small_spec(), None, InProcessBackend())
    dom = res.fields["numeric_domain"]
    i3, i4, ir = np.argwhere(dom == 2)[len(np.argwhere(dom == 2)) // 2]
    dom[i3, i4, ir] = 4  # a wrong label inside domain 2
    s = summarize(res)
    assert s["changes_without_surface"] > 0
    assert s["agreement"]["far_disagree"] >= 1
    assert any(t["domains"] == "2|4" and t["surfaces"] == "" for t in transitions(res))


def test_oracle_sample_is_seeded_and_stratified():
    res = run_sweep(small_spec(), None, InProcessBackend())
    a = sample_designs(res, 20, seed=3)
    assert np.array_equal(a, sample_designs(res, 20, seed=3))
    assert not np.array_equal(a, sample_designs(res, 20, seed=4))
    assert len(set(a.tolist())) == 20
    doms = res.fields["analytic_domain"].ravel()[a]
    assert {int(d): int(np.sum(doms == d)) for d in range(1, 6)} == {1: 4, 2: 4, 3: 4, 4: 4, 5: 4}


def test_oracle_runs_are_reproducible_and_cached(tmp_path, monkeypatch):
    from atlas import oracle_sample as atlas_oracle

    res = run_sweep(small_spec(), None, InProcessBackend())
    first, rec1 = run_oracle(res, 4, seed=7, backend=InProcessBackend(), cache_root=tmp_path)
    second, rec2 = run_oracle(res, 4, seed=7, backend=InProcessBackend(), cache_root=None)
    assert rec1 == rec2
    np.testing.assert_array_equal(first["verdict"], second["verdict"])
    assert (first["verdict"] != "inconclusive").all()
    decided_cusp = first["verdict"] == "cuspidal"
    np.testing.assert_array_equal(decided_cusp, first["condition7"])  # the oracle agrees with condition (7)

    def must_not_run(*args):
        raise AssertionError("the cached oracle results were not used")

    monkeypatch.setattr(atlas_oracle, "oracle_task", must_not_run)
    third, rec3 = run_oracle(res, 4, seed=7, backend=InProcessBackend(), cache_root=tmp_path)
    assert rec3 == rec1


# ----------------------------------------------------------------------------- outputs


def test_cli_section_writes_npz_figure_recording(tmp_path, capfd):
    # capfd, not capsys: cuspidal._io.dump_json binds sys.stdout when it is imported
    out = tmp_path / "o"
    fig = tmp_path / "fig7.png"
    rc = cli.main(["atlas", "--d3", "0.05:4:40", "--d4", "0.05:5:30", "--r2", "1", "--chunk", "300",
                   "--scheduler", "in-process", "--out", str(out), "--figure", str(fig), "--oracle", "5",
                   "--seed", "1", "--json"])
    captured = capfd.readouterr()
    assert rc == 0, captured.err
    summary = json.loads(captured.out)
    res = AtlasResult.load(out / "atlas.npz")
    assert res.spec.shape == (40, 30, 1) and res.spec.d3.text() == "0.05:4:40"
    assert summary["agreement"]["agree"] == int(res.agree.sum())
    assert summary["designs"] == 1200 and "ETA" in captured.err
    o = res.oracle
    assert o["verdict"].size == 5 and set(o["verdict"]) <= {"cuspidal", "noncuspidal", "inconclusive"}
    records = json.loads((out / "oracle.json").read_text())
    assert [r["verdict"] for r in records] == o["verdict"].tolist()
    import matplotlib.image

    img = matplotlib.image.imread(fig)
    assert img.ndim == 3 and img.shape[0] > 300 and fig.stat().st_size < 500_000
    from rerun.chunk import RrdReader

    reader = RrdReader(str(out / "atlas.rrd"))
    assert len(reader.blueprints()) == 1
    entities = {c.entity_path for c in reader.stream()}
    assert {"/section/domains", "/section/curves/C1", "/section/curves/C4", "/section/oracle", "/notes"} <= entities


def test_cli_volume_writes_slices_and_volume(tmp_path, capsys):
    out = tmp_path / "v"
    rc = cli.main(["atlas", "--d3", "0.05:4:12", "--d4", "0.05:5:12", "--r2", "0.2:3:5", "--chunk", "200",
                   "--scheduler", "in-process", "--out", str(out), "--slices", "3", "--no-progress"])
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert "agreement" in captured.out and captured.err.count("ETA") == 0
    assert sorted(p.name for p in (out / "slices").iterdir()) == ["r2-0000.png", "r2-0002.png", "r2-0004.png"]
    assert (out / "slices.png").stat().st_size > 0
    res = AtlasResult.load(out / "atlas.npz")
    assert res["numeric_domain"].shape == (12, 12, 5)
    from rerun.chunk import RrdReader

    chunks = list(RrdReader(str(out / "atlas.rrd")).stream())
    entities = {c.entity_path for c in chunks}
    assert {"/volume/domains/domain_2", "/volume/interfaces/domain_2", "/volume/slice", "/section/domains"} <= entities
    assert any("r2_index" in c.timeline_names for c in chunks if c.entity_path == "/section/domains")


@pytest.mark.parametrize("argv, message", [
    (["--d3", "4:0.05:400"], "--d3: LO must be < HI"),
    (["--d4", "1:2:0"], "--d4: N must be >= 2"),
    (["--d3=-1:2:10"], "--d3: lengths must be > 0"),
    (["--d3", "-1:2:10"], "argument --d3: expected one argument (a value starting with '-' is written --d3=VALUE)"),
    (["--r2", "-1"], "--r2: lengths must be > 0"),
    (["--r2", "0:1:5"], "--r2: lengths must be > 0"),
    (["--d3", "2"], "--d3: expected a range"),
    (["--d2", "0"], "--d2 must be a finite number > 0"),
    (["--oracle", "-3"], "--oracle must be >= 0"),
    (["--chunk", "0"], "--chunk must be >= 1"),
    (["--samples", "8"], "--samples must be >= 16"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"], "do not go with --scheduler"),
    (["--d3", "0.05:4:10", "--d4", "0.05:5:10", "--oracle", "1000"], "--oracle 1000: the grid has only 100 designs"),
    (["--d3", "0.05:4:1000000", "--d4", "0.05:5:1000000"], "more than 200,000,000"),
    (["--bogus"], "unrecognized arguments: --bogus"),
])
def test_cli_bad_input_is_one_line_and_exit_2(argv, message, capsys, tmp_path):
    try:
        rc = cli.main(["atlas", "--out", str(tmp_path / "never"), *argv])
    except SystemExit as exc:  # argparse's own errors
        rc = exc.code
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("cuspidal: error: ") and message in err, err
    assert not (tmp_path / "never").exists()


@pytest.mark.parametrize("reply", [None, b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n"])
def test_scheduler_that_is_not_dask_is_one_clear_error(reply, capsys, tmp_path, monkeypatch):
    # a peer that accepts and stays silent (would block dask's handshake for ever), or that
    # answers something else (made dask allocate 3 EiB): one line, exit 2, within the timeout
    import socket
    import threading

    from atlas import backends as atlas_backends

    monkeypatch.setattr(atlas_backends, "CONNECT_TIMEOUT", 2.0)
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
    assert err[-1].startswith("cuspidal: error: cannot connect to the dask scheduler") and "Traceback" not in err[-1]


def test_progress_bar_counts_and_eta():
    buf = io.StringIO()
    bar = ProgressBar("atlas", total=10, done=2, stream=buf)
    for _ in range(8):
        bar.advance()
    bar.close()
    lines = buf.getvalue().splitlines()
    assert lines[0].startswith("atlas |") and "2/10 chunks" in lines[0] and "ETA ?" in lines[0]
    assert "10/10 chunks" in lines[-1] and "ETA 0:00" in lines[-1]
    assert any("ETA" in ln and "/10 chunks" in ln for ln in lines[1:-1])

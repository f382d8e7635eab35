"""``cuspidal atlas``: outputs, bad input and faults as one line with an exit status, progress, resume."""

from __future__ import annotations

import errno
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from atlas.outputs import TEMPORARY_SUFFIX, OutputLock
from atlas.result import AtlasResult
from cuspidal import cli
from cuspidal.cli.atlas import TqdmProgress

ROOT = Path(__file__).resolve().parents[2]
SMALL = ["--d3", "0.05:4:12", "--d4", "0.05:5:10", "--r2", "1", "--chunk", "20", "--scheduler", "in-process"]


def _main(argv):
    try:
        return cli.main(["atlas", *argv])
    except SystemExit as exc:  # argparse's own errors
        return exc.code


def test_section_writes_npz_figure_recording(tmp_path, capfd):
    out = tmp_path / "o"
    fig = tmp_path / "fig7.png"
    rc = _main(["--d3", "0.05:4:40", "--d4", "0.05:5:30", "--r2", "1", "--chunk", "300", "--scheduler",
                "in-process", "--out", str(out), "--figure", str(fig), "--oracle", "5", "--seed", "1", "--json"])
    captured = capfd.readouterr()
    assert rc == 0, captured.err
    summary = json.loads(captured.out)
    res = AtlasResult.load(out / "atlas.npz")
    assert res.spec.shape == (40, 30, 1) and res.spec.d3.text() == "0.05:4:40"
    assert summary["agreement"]["agree"] == int(res.agree.sum()) and summary["designs"] == 1200
    assert "4/4" in captured.err  # tqdm's bar of the sweep reached the last chunk
    o = res.oracle
    assert o["verdict"].size == 5
    records = json.loads((out / "oracle.json").read_text())
    assert [r["verdict"] for r in records] == o["verdict"].tolist()
    assert fig.stat().st_size > 10_000 and not (out / "figure7.png").exists()
    assert res.meta["command"].startswith("cuspidal atlas --d2 1 --d3 0.05:4:40")


def test_volume_writes_slices(tmp_path, capsys):
    out = tmp_path / "v"
    rc = _main(["--d3", "0.05:4:12", "--d4", "0.05:5:12", "--r2", "0.2:3:5", "--chunk", "200",
                "--scheduler", "in-process", "--out", str(out), "--slices", "3", "--no-progress"])
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert "agreement" in captured.out and "chunk/s" not in captured.err
    assert sorted(p.name for p in (out / "slices").iterdir()) == ["r2-0000.png", "r2-0002.png", "r2-0004.png"]
    assert AtlasResult.load(out / "atlas.npz")["numeric_domain"].shape == (12, 12, 5)


@pytest.mark.parametrize("argv, option", [
    (["--d3", "4:0.05:400"], "--d3"),
    (["--d4", "1:2:0"], "--d4"),
    (["--d3=-1:2:10"], "--d3"),
    (["--d3", "-1:2:10"], "--d3"),
    (["--r2", "-1"], "--r2"),
    (["--r2", "0:1:5"], "--r2"),
    (["--d3", "2"], "--d3"),
    (["--d2", "0"], "--d2"),
    (["--oracle", "-3"], "--oracle"),
    (["--oracle", "2.5"], "--oracle"),
    (["--seed", "99999999999999999999999", "--oracle", "2"], "--seed"),
    (["--seed", "-1"], "--seed"),
    (["--chunk", "0"], "--chunk"),
    (["--samples", "8"], "--samples"),
    (["--worker-timeout", "0"], "--worker-timeout"),
    (["--worker-timeout", "nan"], "--worker-timeout"),
    (["--workers", "0"], "--workers"),
    (["--slices", "0"], "--slices"),
    (["--oracle-time", "-1"], "--oracle-time"),
    (["--workers", "2", "--scheduler", "tcp://127.0.0.1:8786"], "--scheduler"),
    (["--d3", "0.05:4:10", "--d4", "0.05:5:10", "--oracle", "1000"], "--oracle"),
    (["--d3", "0.05:4:1000000", "--d4", "0.05:5:1000000"], "200,000,000"),
    (["--bogus"], "--bogus"),
])
def test_bad_input_is_one_line_exit_2_and_no_work(argv, option, capsys, tmp_path):
    t0 = time.perf_counter()
    rc = _main(["--out", str(tmp_path / "never"), *argv])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("cuspidal: error: ") and option in err, err
    assert not (tmp_path / "never").exists() and time.perf_counter() - t0 < 5


def test_a_second_run_into_a_locked_output_fails_at_once(tmp_path, capsys):
    out = tmp_path / "o"
    with OutputLock(out):
        t0 = time.perf_counter()
        rc = _main([*SMALL, "--out", str(out), "--no-progress"])
        elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and elapsed < 5
    assert err[-1].startswith("cuspidal: error: ") and str(out) in err[-1]
    assert sorted(p.name for p in out.iterdir()) == [".atlas.lock"]


def test_disk_full_is_one_line_and_leaves_no_temporary(tmp_path, capsys, monkeypatch):
    real = np.savez_compressed

    def disk_full(file, **arrays):
        if isinstance(file, io.BytesIO):
            return real(file, **arrays)
        file.write(b"x" * 200_000)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez_compressed", disk_full)
    rc = _main([*SMALL, "--out", str(tmp_path / "o"), "--no-progress"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and err[-1].startswith("cuspidal: error: ") and "Traceback" not in "".join(err)
    assert not list((tmp_path / "o").rglob(f"*{TEMPORARY_SUFFIX}")) and not (tmp_path / "o" / "atlas.npz").exists()


def test_swapped_cache_chunks_are_recomputed_with_one_warning_line(tmp_path, capfd):
    out = tmp_path / "o"
    assert _main([*SMALL, "--out", str(out), "--no-progress", "--no-rerun"]) == 0
    first = AtlasResult.load(out / "atlas.npz")
    (cache,) = (out / "cache").iterdir()
    a, b = cache / "chunk-000002.npz", cache / "chunk-000003.npz"
    data_a, data_b = a.read_bytes(), b.read_bytes()
    a.write_bytes(data_b)
    b.write_bytes(data_a)
    capfd.readouterr()
    assert _main([*SMALL, "--out", str(out), "--no-progress", "--no-rerun", "--json"]) == 0
    captured = capfd.readouterr()
    summary = json.loads(captured.out)
    assert summary["sweep"]["rejected"] == 2 and summary["sweep"]["computed"] == 2
    warnings = [ln for ln in captured.err.splitlines() if "chunk" in ln and "atlas: d2=" not in ln]
    assert len(warnings) == 1, captured.err
    again = AtlasResult.load(out / "atlas.npz")
    for k in first.fields:
        np.testing.assert_array_equal(again[k], first[k])


def test_tqdm_progress_follows_the_library_callback():
    buf = io.StringIO()
    progress = TqdmProgress()
    progress("sweep", 2, 10)
    progress.bar.fp = buf  # type: ignore[union-attr]
    for k in range(3, 11):
        progress("sweep", k, 10)
    assert progress.bar.n == 10 and progress.bar.total == 10
    progress("oracle", 0, 4)
    assert progress.stage == "oracle" and progress.bar.n == 0 and progress.bar.total == 4
    progress.close()
    assert progress.bar is None
    silent = TqdmProgress(enabled=False)
    silent("sweep", 0, 3)
    assert silent.bar is None


def test_sigint_then_resume(tmp_path):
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
    assert err.strip().splitlines()[-1].startswith("cuspidal: error: ") and "Traceback" not in err
    kept = len(list(out.glob("cache/*/chunk-*.npz")))
    assert 2 <= kept < 60
    assert not list(out.rglob(f"*{TEMPORARY_SUFFIX}"))
    done = subprocess.run(argv + ["--json"], capture_output=True, text=True, env=env, timeout=120)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["sweep"]["reused"] == kept and summary["sweep"]["computed"] == 60 - kept
    assert summary["agreement"]["far_disagree"] == 0


def test_topology_option_adds_the_topology_arrays_summary_and_figure(tmp_path, capfd):
    out = tmp_path / "t"
    rc = _main([*SMALL, "--topology", "--out", str(out), "--no-progress", "--json"])
    captured = capfd.readouterr()
    assert rc == 0, captured.err
    t = json.loads(captured.out)["topology"]
    res = AtlasResult.load(out / "atlas.npz")
    assert res.spec.topology and res.meta["command"].endswith("--topology")
    num, ana = res["numeric_topology"], res["analytic_topology"]
    assert num.shape == ana.shape == res["numeric_domain"].shape == (12, 10, 1)
    assert set(np.unique(num)) <= set(range(10)) and len(np.unique(num[num > 0])) >= 5
    assert t["compared"] == int((ana > 0).sum()) and t["agree"] == int(((num == ana) & (ana > 0)).sum())
    assert (out / "topology.png").stat().st_size > 10_000
    plain = tmp_path / "p"
    assert _main([*SMALL, "--out", str(plain), "--no-progress", "--no-rerun"]) == 0
    with np.load(plain / "atlas.npz") as z:
        assert "numeric_topology" not in z.files
    assert not (plain / "topology.png").exists()

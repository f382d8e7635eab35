"""Outputs appear whole or not at all: atomic files, whole-recording checks, interrupted runs."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from kinematics import Design
from atlas.outputs import (TEMPORARY_SUFFIX, atomic_output, remove_stale_temporaries, remove_temporaries,
                           temporary_path)
from scenarios.bodies import body_of
from scenarios.readback import IncompleteRecordingError, read_recording
from scenarios.recording import ScenarioRecorder, Sink

from .conftest import SMALL

#: Seconds after SIGINT within which the whole suite (parent and workers) must have exited.
STOP_WITHIN = 10.0
#: Seed of the moments at which the suite is interrupted.
FAULT_SEED = 20241215


def test_atomic_output_renames_only_a_finished_file(tmp_path):
    final = tmp_path / "sub" / "a.bin"
    with atomic_output(final, "tok") as tmp:
        tmp.write_bytes(b"x" * 10)
        assert not final.exists() and tmp.name.startswith(".a.bin.tok")
    assert final.read_bytes() == b"x" * 10 and sorted(final.parent.iterdir()) == [final]
    with pytest.raises(KeyboardInterrupt), atomic_output(final, "tok") as tmp:
        tmp.write_bytes(b"half")
        raise KeyboardInterrupt
    assert final.read_bytes() == b"x" * 10 and sorted(final.parent.iterdir()) == [final]


def test_remove_temporaries_takes_only_the_run_token(tmp_path):
    mine, other = temporary_path(tmp_path / "f" / "a.rrd", "111x1"), temporary_path(tmp_path / "b.rrd", "222x2")
    for p in (mine, other):
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(b"")
    assert remove_temporaries(tmp_path, "111x1") == [mine]
    assert other.exists() and not mine.exists()


def test_remove_stale_temporaries_takes_only_those_of_dead_processes(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    stale = temporary_path(tmp_path / "a.rrd", f"{dead}x0a0b0c")
    live = temporary_path(tmp_path / "b.rrd", f"{os.getpid()}x0a0b0c")
    for p in (stale, live):
        p.write_bytes(b"")
    assert remove_stale_temporaries(tmp_path) == [stale]
    assert live.exists()


def _record(tmp_path: Path, fail: bool) -> Path:
    design = Design(d3=2.0, d4=1.5, r2=1.0)
    final = tmp_path / "r.rrd"
    motion = np.linspace([0.0, 0.1, 0.2], [0.5, 0.6, 0.7], 5)
    with ScenarioRecorder(Sink(final, token="t"), "r", body_of(design), 0, "title", 0.0, motion) as rec:
        rec.log_ik_solutions(motion[[0, -1]], ["q1", "q2"])
        rec.log_motion("a test motion")
        if fail:
            raise KeyboardInterrupt
        rec.log_info("# test")
    return final


def test_recorder_writes_a_whole_file_or_none(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        _record(tmp_path, fail=True)
    assert not list(tmp_path.iterdir())
    final = _record(tmp_path, fail=False)
    assert "/joint/plane/ik_solutions/label" in read_recording(final).entities
    assert sorted(tmp_path.iterdir()) == [final]


@pytest.mark.parametrize("keep", [0.3, 0.7, 0.97])
def test_readback_refuses_a_cut_recording(tmp_path, keep):
    data = _record(tmp_path, fail=False).read_bytes()
    cut = tmp_path / "cut.rrd"
    cut.write_bytes(data[: int(keep * len(data))])
    with pytest.raises(IncompleteRecordingError):
        read_recording(cut)


def test_readback_refuses_a_recording_without_the_marker(tmp_path):
    import rerun as rr

    rec = rr.RecordingStream("cuspidal3r", recording_id="x")
    rec.save(str(tmp_path / "m.rrd"))
    rec.log("info", rr.TextDocument("no marker"), static=True)
    rec.flush()
    rec.disconnect()
    with pytest.raises(IncompleteRecordingError):
        read_recording(tmp_path / "m.rrd")


def _group_gone(pgid: int, deadline: float) -> bool:
    """True once no process of the group is left (multiprocessing's resource tracker exits just after)."""
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def _whole(path: Path) -> bool:
    if path.suffix == ".rrd":
        read_recording(path)
        return True
    data = path.read_bytes()
    return data[:8] == b"\x89PNG\r\n\x1a\n" and data[-8:-4] == b"IEND"


def _first_output(out: Path, proc: subprocess.Popen, limit: float) -> None:
    """Wait until a file (temporary or final) appears under ``out``, or the process ends, or ``limit`` s."""
    end = time.monotonic() + limit
    while time.monotonic() < end and proc.poll() is None:
        if out.exists() and any(p.is_file() for p in out.rglob("*")):
            return
        time.sleep(0.01)


def test_interrupted_suite_leaves_only_whole_files(tmp_path):
    """SIGINT to the process group (as Ctrl-C sends it), then SIGTERM to the parent alone, each at a seeded
    moment after the first output file appears: every process stops at once, every file at a final name
    is whole, no temporary is left."""
    offsets = np.random.default_rng(FAULT_SEED).uniform(0.0, 1.5, size=2)
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    kills = [lambda pid: os.killpg(pid, signal.SIGINT), lambda pid: os.kill(pid, signal.SIGTERM)]
    for k, (offset, kill) in enumerate(zip(offsets, kills, strict=True)):
        out = tmp_path / f"run{k}"
        proc = subprocess.Popen([sys.executable, "-m", "scenarios", "--out", str(out), "--jobs", "2", *SMALL[:-1],
                                 "--grid", "240"], start_new_session=True, env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _first_output(out, proc, 120.0)
        time.sleep(offset)
        sent = time.monotonic()
        if proc.poll() is None:
            kill(proc.pid)
        try:
            code = proc.wait(timeout=STOP_WITHIN)
        finally:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGKILL)
        err = proc.stderr.read().decode()
        assert code in (0, 130), err
        assert _group_gone(proc.pid, sent + STOP_WITHIN), "a worker outlived the interrupted suite"
        files = [p for p in out.rglob("*") if p.is_file()]
        assert not [p for p in files if p.name.endswith(TEMPORARY_SUFFIX)], f"temporaries left ({offset:.2f} s)"
        assert all(_whole(p) for p in files)


#: A --stdout run must end this soon after its reader goes away or it gets SIGTERM (s).
STDOUT_STOP_WITHIN = 60.0


def _script(*argv: str, name: str = "domain2_posture_change") -> list[str]:
    return [sys.executable, "-m", f"scenarios.{name}", *argv, *SMALL]


@pytest.mark.parametrize("name", ["domain2_posture_change", "skew_chain_posture_change"])
def test_stdout_into_a_reader_that_goes_away_ends_quietly(tmp_path, name):
    """``--stdout | head -c 100``: the run ends (it hung, deaf to SIGTERM, in rerun's stdout sink; the chain
    script printed rerun's RuntimeError) with the status of a broken pipe (141, as the cuspidal commands)
    and no traceback; no temporary is left."""
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    proc = subprocess.Popen(_script("--stdout", "--out", str(tmp_path), name=name), env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, start_new_session=True)
    try:
        head = proc.stdout.read(100)
        proc.stdout.close()
        code = proc.wait(timeout=STDOUT_STOP_WITHIN)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    err = proc.stderr.read().decode()
    assert len(head) == 100 and code == 141 and "Traceback" not in err and "Error" not in err, err
    assert not [p for p in tmp_path.rglob("*") if p.name.endswith(TEMPORARY_SUFFIX)]


def test_stdout_writes_a_whole_recording_and_sigterm_ends_a_run(tmp_path):
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    whole = tmp_path / "stream.rrd"
    with open(whole, "wb") as sink:
        done = subprocess.run(_script("--stdout", "--out", str(tmp_path)), env=env, stdout=sink,
                              stderr=subprocess.PIPE, timeout=STDOUT_STOP_WITHIN * 3)
    assert done.returncode == 0, done.stderr.decode()
    read_recording(whole)  # the marker of a whole recording is there
    proc = subprocess.Popen(_script("--stdout", "--out", str(tmp_path)), env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, start_new_session=True)  # stdout never read
    try:
        time.sleep(3.0)
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=STDOUT_STOP_WITHIN)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    err = proc.stderr.read().decode()
    assert code == 130 and "Traceback" not in err, err

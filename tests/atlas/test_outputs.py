"""The output directory: one run at a time (a lock that dies with its process); files whole or absent."""

from __future__ import annotations

import os
import errno
import subprocess
import sys
import time

import pytest

from atlas.outputs import LOCK_NAME, OutputLock, OutputLockedError, atomic_output


def test_a_second_lock_on_the_same_directory_fails_at_once_and_works_after_release(tmp_path):
    with OutputLock(tmp_path / "out"):
        t0 = time.monotonic()
        with pytest.raises(OutputLockedError):
            OutputLock(tmp_path / "out").acquire()
        assert time.monotonic() - t0 < 5.0  # at once: no waiting for the holder
        with OutputLock(tmp_path / "elsewhere"):
            pass  # another directory is free
    with OutputLock(tmp_path / "out"):
        pass


def test_the_lock_of_another_process_is_seen_and_dies_with_it(tmp_path):
    out = tmp_path / "out"
    holder = subprocess.Popen([sys.executable, "-c", (
        "import sys, time; from atlas.outputs import OutputLock; l = OutputLock(sys.argv[1]); l.acquire(); "
        "print('held', flush=True); time.sleep(60)"), str(out)], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(OutputLockedError) as info:
            OutputLock(out).acquire()
        assert str(holder.pid) in str(info.value)
    finally:
        holder.kill()
        holder.wait()
    with OutputLock(out):  # a killed run leaves no stale lock
        assert (out / LOCK_NAME).exists()


def test_atomic_output_renames_when_complete(tmp_path):
    target = tmp_path / "a.json"
    with atomic_output(target) as tmp:
        assert tmp.parent == tmp_path and tmp != target
        tmp.write_text("{}")
        assert not target.exists()
    assert target.read_text() == "{}" and sorted(p.name for p in tmp_path.iterdir()) == ["a.json"]


def test_disk_full_mid_write_leaves_neither_the_file_nor_a_temporary(tmp_path):
    target = tmp_path / "atlas.npz"
    target.write_text("old, whole")
    with pytest.raises(OSError) as info:
        with atomic_output(target) as tmp:
            tmp.write_bytes(b"x" * 200_000)
            raise OSError(errno.ENOSPC, "No space left on device")
    assert info.value.errno == errno.ENOSPC
    assert sorted(p.name for p in tmp_path.iterdir()) == ["atlas.npz"]
    assert target.read_text() == "old, whole"


def test_finished_files_get_the_umask_mode_not_a_private_one(tmp_path):
    # a user's recordings and figures must be readable like any file they write (mkstemp would give 0600)
    umask = os.umask(0o022)
    os.umask(umask)
    target = tmp_path / "figure.png"
    with atomic_output(target) as tmp:
        tmp.write_bytes(b"png")
    assert target.stat().st_mode & 0o777 == 0o666 & ~umask


def test_two_writers_of_one_file_in_one_process_get_distinct_temporaries(tmp_path):
    target = tmp_path / "meta.json"
    with atomic_output(target) as a, atomic_output(target) as b:
        assert a != b
        a.write_text("a")
        b.write_text("b")
    assert target.read_text() in ("a", "b") and sorted(p.name for p in tmp_path.iterdir()) == ["meta.json"]

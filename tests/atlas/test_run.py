"""run_atlas, the whole pipeline in one call: outputs, checks before any work, a locked directory, disk full."""

from __future__ import annotations

import errno
import io
import json

import numpy as np
import pytest

from ._grids import run_with
from atlas.outputs import TEMPORARY_SUFFIX, OutputLock, OutputLockedError
from atlas.result import AtlasResult
from atlas.spec import SweepSpec, orthogonal_grid, parse_axis
from atlas.sweep import run_sweep
from kinematics import CuspidalError

from ._grids import assert_same_fields


def tiny() -> SweepSpec:
    return orthogonal_grid(d3=parse_axis("d3", "0.05:4:12"), d4=parse_axis("d4", "0.05:5:10"), r2=parse_axis("r2", "1"),
                     chunk=40)


def test_run_atlas_writes_every_output_and_resumes(tmp_path):
    spec = tiny()
    seen = []
    run = run_with(spec, tmp_path / "o", scheduler="in-process", progress=lambda *a: seen.append(a))
    names = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert names == [".atlas.lock", "atlas.npz", "atlas.rrd", "cache", "figure7.png", "summary.json"]
    assert [p.name for p in run.written] == ["atlas.npz", "figure7.png", "atlas.rrd", "summary.json"]
    assert seen[0] == ("sweep", 0, 3) and seen[-1] == ("sweep", 3, 3)
    saved = AtlasResult.load(tmp_path / "o" / "atlas.npz")
    assert_same_fields(saved, run_sweep(spec))
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["designs"] == 120
    again = run_with(spec, tmp_path / "o", scheduler="in-process", recording=False)
    assert again.summary["sweep"]["reused"] == 3 and again.summary["sweep"]["designs_per_second"] is None


@pytest.mark.parametrize("kw", [dict(seed=99999999999999999999999), dict(seed=-1), dict(oracle=121),
                                dict(oracle=-1), dict(oracle_time=0.0), dict(worker_timeout=0), dict(slices=0),
                                dict(workers=0), dict(workers=2, scheduler="tcp://127.0.0.1:1"), dict(recording=1)])
def test_bad_arguments_fail_before_any_work(tmp_path, kw, monkeypatch):
    from atlas import run as run_module

    monkeypatch.setattr(run_module, "run_sweep", lambda *a, **k: pytest.fail("the sweep ran"))
    with pytest.raises(CuspidalError) as info:
        run_with(tiny(), tmp_path / "never", scheduler=kw.pop("scheduler", "in-process"), **kw)
    assert "--" not in str(info.value)
    assert not (tmp_path / "never").exists()


def test_a_locked_output_directory_fails_at_once_and_writes_nothing(tmp_path):
    out = tmp_path / "o"
    with OutputLock(out):
        with pytest.raises(OutputLockedError):
            run_with(tiny(), out, scheduler="in-process")
    assert sorted(p.name for p in out.iterdir()) == [".atlas.lock"]


def test_disk_full_while_writing_the_npz_leaves_no_temporary(tmp_path, monkeypatch):
    real = np.savez_compressed

    def disk_full(file, **arrays):
        if isinstance(file, io.BytesIO):  # the chunk cache's in-memory buffers
            return real(file, **arrays)
        file.write(b"x" * 200_000)
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez_compressed", disk_full)
    with pytest.raises(OSError) as info:
        run_with(tiny(), tmp_path / "o", scheduler="in-process")
    assert info.value.errno == errno.ENOSPC
    left = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert left == [".atlas.lock", "cache"]
    assert not list((tmp_path / "o").rglob(f"*{TEMPORARY_SUFFIX}"))
    monkeypatch.undo()
    run_with(tiny(), tmp_path / "o", scheduler="in-process", recording=False)  # the lock was released

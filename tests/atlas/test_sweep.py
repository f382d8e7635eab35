"""The sweep: per-chunk classification, distance to the surfaces, progress, interruption and resume."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from atlas import sweep
from atlas.backends import InProcessBackend
from atlas.cache import ChunkCache
from atlas.surfaces import surface_distance
from atlas.sweep import compute_chunk, run_sweep
from kinematics import CuspidalError
from kinematics.classification import classify_batch
from kinematics.surfaces import c2, c3, c4

from ._grids import assert_same_fields, small_spec


def test_surface_distance_is_relative_along_d4():
    d3, r2 = np.array([2.5, 2.5, 0.5, 0.5]), np.ones(4)
    C2 = c2(1.0, d3, r2)
    d4 = np.array([1.02 * C2[0], 0.97 * c3(1.0, 2.5, 1.0), C2[2] * 1.5, 1.004 * c4(1.0, 0.5, 1.0)])
    dist, nearest = surface_distance(1.0, d3, d4, r2)
    assert dist[0] == pytest.approx(0.02, rel=1e-9) and nearest[0] == 2
    assert dist[1] == pytest.approx(0.03, rel=1e-9) and nearest[1] == 3
    assert nearest[2] in (2, 4) and dist[2] > 0.01  # d3 < d2: no C3, C4 exists
    assert dist[3] == pytest.approx(0.004, rel=1e-6) and nearest[3] == 4


def test_in_process_sweep_matches_classify_batch():
    spec = small_spec()
    res = run_sweep(spec, None, InProcessBackend())
    D3, D4, R2 = spec.grid()
    b = classify_batch(1.0, D3.ravel(), D4.ravel(), R2.ravel(), samples=spec.samples, workers=1)
    for name in ("numeric_domain", "analytic_domain", "inner", "outer", "max_iks"):
        np.testing.assert_array_equal(res[name].ravel(), getattr(b, name), err_msg=name)
    assert set(np.unique(res["numeric_domain"])) == {1, 2, 3, 4, 5}
    assert res.stats.computed == list(range(spec.n_chunks)) and res.stats.reused == []
    assert res["numeric_domain"].shape == spec.shape


def test_compute_chunk_covers_its_slice():
    spec = small_spec(chunk=50)
    last = spec.n_chunks - 1
    part = compute_chunk(spec, last)
    assert part["index"] == last and part["numeric_domain"].shape == (spec.size - 50 * last,)
    d3, d4, r2 = spec.designs(spec.chunk_slice(last))
    np.testing.assert_array_equal(part["surface_distance"], surface_distance(1.0, d3, d4, r2)[0])


def test_progress_reports_every_chunk_and_its_exception_stops_the_sweep_keeping_finished_chunks(tmp_path, monkeypatch):
    spec = small_spec()
    cache = ChunkCache(tmp_path, spec)
    seen = []

    def stop_after_five(stage, done, total):
        seen.append((stage, done, total))
        if done == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, cache, InProcessBackend(), progress=stop_after_five)
    assert seen == [("sweep", k, spec.n_chunks) for k in range(6)]
    finished = cache.present()
    assert finished == [0, 1, 2, 3, 4]
    stamps = {i: cache.path(i).stat().st_mtime_ns for i in finished}

    calls = []
    real = sweep.compute_chunk

    def counting(spec_, index):
        calls.append(index)
        return real(spec_, index)

    monkeypatch.setattr(sweep, "compute_chunk", counting)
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


def test_a_worker_running_other_code_is_refused(monkeypatch):
    spec = small_spec()
    real = sweep.compute_chunk

    def other_code(spec_, index):
        return {**real(spec_, index), "fingerprint": "0" * 16}

    monkeypatch.setattr(sweep, "compute_chunk", other_code)
    with pytest.raises(CuspidalError):
        run_sweep(spec, None, InProcessBackend())


def test_a_cache_of_another_sweep_is_refused(tmp_path):
    spec = small_spec()
    with pytest.raises(CuspidalError):
        run_sweep(spec, ChunkCache(tmp_path, replace(spec, samples=64)), InProcessBackend())

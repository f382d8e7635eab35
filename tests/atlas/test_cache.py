"""The chunk cache: each chunk names its sweep and index; swapped, foreign, truncated and corrupt files are
recomputed (with one warning), never used."""

from __future__ import annotations

import logging
import os
import shutil
from dataclasses import replace

import numpy as np
import pytest

from atlas.backends import InProcessBackend
from atlas.cache import ChunkCache
from atlas.sweep import run_sweep

from ._grids import assert_same_fields, small_spec


@pytest.fixture
def filled(tmp_path):
    spec = small_spec()
    full = run_sweep(spec, ChunkCache(tmp_path, spec), InProcessBackend())
    return spec, ChunkCache(tmp_path, spec), full


def _rerun(tmp_path, spec, caplog):
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="atlas.sweep"):
        res = run_sweep(spec, ChunkCache(tmp_path, spec), InProcessBackend())
    warnings = [r for r in caplog.records if r.levelno >= logging.WARNING]
    return res, warnings


def test_a_chunk_file_names_its_sweep_and_index(filled):
    spec, cache, _ = filled
    with np.load(cache.path(7)) as z:
        assert int(z["index"]) == 7 and str(z["key"]) == cache.key
    part, why = cache.load(7)
    assert why is None and part["numeric_domain"].shape == (spec.chunk_rows(7),)
    assert cache.load(0) != (None, None)
    os.unlink(cache.path(0))
    assert cache.load(0) == (None, None)  # no file: nothing to say


def test_swapped_chunk_files_are_recomputed_with_one_warning(filled, tmp_path, caplog):
    spec, cache, full = filled
    a, b = cache.path(5), cache.path(6)
    tmp = a.with_suffix(".swap")
    os.rename(a, tmp)
    os.rename(b, a)
    os.rename(tmp, b)
    res, warnings = _rerun(tmp_path, spec, caplog)
    assert sorted(res.stats.computed) == [5, 6] and sorted(res.stats.rejected) == [5, 6]
    assert len(warnings) == 1
    assert_same_fields(res, full)
    assert not np.array_equal(full["numeric_domain"].ravel()[spec.chunk_slice(5)],
                              full["numeric_domain"].ravel()[spec.chunk_slice(6)])  # the swap mattered


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty", "other_sweep"])
def test_a_damaged_or_foreign_chunk_is_recomputed(filled, tmp_path, caplog, damage):
    spec, cache, full = filled
    p = cache.path(3)
    if damage == "truncate":
        data = p.read_bytes()
        p.write_bytes(data[: len(data) // 2])
    elif damage == "garbage":
        p.write_bytes(b"not an npz")
    elif damage == "empty":
        p.write_bytes(b"")
    else:
        other = replace(spec, samples=64)
        other_cache = ChunkCache(tmp_path / "other", other)
        run_sweep(other, other_cache, InProcessBackend())
        shutil.copy(other_cache.path(3), p)
    res, warnings = _rerun(tmp_path, spec, caplog)
    assert res.stats.computed == [3] and list(res.stats.rejected) == [3]
    assert len(warnings) == 1
    assert_same_fields(res, full)
    assert cache.load(3)[1] is None  # the recomputed chunk is whole again


def test_a_chunk_with_the_wrong_number_of_rows_is_refused(filled):
    spec, cache, _ = filled
    part, _ = cache.load(2)
    cache.save(2, {k: v[:-1] for k, v in part.items()})
    assert cache.load(2)[0] is None and not cache.path(2).exists()

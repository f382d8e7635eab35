"""The certified oracle on chains sampled across a chain atlas: seeded, stratified by cusp count, cached, and
checked against the numeric verdict."""

from __future__ import annotations

import math

import numpy as np
import pytest

from atlas import oracle_sample
from atlas.analysis import chain_oracle_summary
from atlas.backends import InProcessBackend
from atlas.oracle_sample import ERROR_VERDICT, oracle_task, run_oracle, sample_points
from atlas.sweep import run_sweep
from kinematics import CuspidalError

from ._grids import alpha3_d4_spec


@pytest.fixture(scope="module")
def result():
    return run_sweep(alpha3_d4_spec())


def test_the_sample_is_seeded_and_stratified_by_cusp_count(result):
    a = sample_points(result, 9, seed=3)
    assert np.array_equal(a, sample_points(result, 9, seed=3))
    assert not np.array_equal(a, sample_points(result, 9, seed=4))
    assert len(set(a.tolist())) == 9
    cusps = result["cusps"].ravel()
    present = np.unique(cusps)
    assert 0 in present and len(present) >= 2
    got = {int(k): int(np.sum(cusps[a] == k)) for k in present}
    # each count present is drawn in turn (a group smaller than its share gives way to the others)
    share = 9 // len(present)
    assert all(got[k] >= min(share, int(np.sum(cusps == k))) for k in got)


@pytest.mark.parametrize("n, seed", [(-1, 0), (10_000, 0), (3, -1), (3, 2**32), (2.0, 0)])
def test_bad_sample_sizes_and_seeds_are_refused(result, n, seed):
    with pytest.raises(CuspidalError):
        sample_points(result, n, seed)


def test_runs_agree_with_the_numeric_verdict_are_reproducible_and_cached(result, tmp_path, monkeypatch):
    first, rec1 = run_oracle(result, 4, seed=5, backend=InProcessBackend(), cache_root=tmp_path)
    second, rec2 = run_oracle(result, 4, seed=5, backend=InProcessBackend(), cache_root=None)
    assert [r["verdict"] for r in rec1] == [r["verdict"] for r in rec2]
    # the planner's verdict (certified witness or evidence) against the batch analysis' cusps
    assert set(first["verdict"]) <= {"cuspidal", "noncuspidal"}
    np.testing.assert_array_equal(first["verdict"] == "cuspidal", first["cusps"] > 0)
    assert not first["numeric_cuspidal"].all() and first["numeric_cuspidal"].any()

    def must_not_run(*args):
        raise AssertionError("the cached oracle results were not used")

    monkeypatch.setattr(oracle_sample, "oracle_task", must_not_run)
    third, rec3 = run_oracle(result, 4, seed=5, backend=InProcessBackend(), cache_root=tmp_path)
    assert rec3 == rec1


def test_a_chain_the_oracle_refuses_is_an_error_verdict_not_a_crash():
    parallel = (0.0, 1.0, 1.0, math.pi / 2, 2.0, 0.0, 1.5, 0.0)  # alpha2 = 0: axes 1 and 2 parallel
    out = oracle_task("chains", parallel, 0, None, "code")
    assert out["verdict"] == ERROR_VERDICT and out["record"]["error"]


def test_the_summary_counts_a_planted_disagreement():
    oracle = {"index": np.arange(4), "verdict": np.array(["cuspidal", "noncuspidal", "inconclusive", "cuspidal"]),
              "numeric_cuspidal": np.array([True, False, True, False]), "cusps": np.array([4, 0, 2, 0]),
              "generic": np.ones(4, dtype=bool),
              **{k: np.zeros(4) for k in ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")}}
    s = chain_oracle_summary(oracle)
    assert (s["agree"], s["disagree"], s["inconclusive"], s["decided"]) == (2, 1, 1, 3)
    assert [d["index"] for d in s["disagreements"]] == [3]
    assert s["numeric -> oracle"]["noncuspidal -> cuspidal"] == 1

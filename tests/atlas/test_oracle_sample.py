"""The oracle on sampled atlas designs: a seeded, stratified sample; reproducible, cached runs."""

from __future__ import annotations

import numpy as np
import pytest

from atlas import oracle_sample
from atlas.backends import InProcessBackend
from atlas.oracle_sample import MAX_SEED, run_oracle
from atlas.oracle_sample import sample_points
from atlas.sweep import run_sweep
from atlas.verdicts import CUSPIDAL, INCONCLUSIVE, VERDICTS
from kinematics import CuspidalError
from kinematics.surfaces import condition7

from ._grids import small_spec


@pytest.fixture(scope="module")
def result():
    return run_sweep(small_spec(), None, InProcessBackend())


def test_oracle_sample_is_seeded_and_stratified(result):
    a = sample_points(result, 20, seed=3)
    assert np.array_equal(a, sample_points(result, 20, seed=3))
    assert not np.array_equal(a, sample_points(result, 20, seed=4))
    assert len(set(a.tolist())) == 20
    doms = result.fields["analytic_domain"].ravel()[a]
    assert {int(d): int(np.sum(doms == d)) for d in range(1, 6)} == {1: 4, 2: 4, 3: 4, 4: 4, 5: 4}


@pytest.mark.parametrize("n, seed", [(-1, 0), (10_000, 0), (3, -1), (3, MAX_SEED + 1), (3, 99999999999999999999999),
                                     (2.0, 0), (3, 1.5)])
def test_oracle_sample_refuses_bad_sizes_and_seeds(result, n, seed):
    with pytest.raises(CuspidalError) as info:
        sample_points(result, n, seed)
    assert "--" not in str(info.value)


def test_oracle_runs_are_reproducible_and_cached(result, tmp_path, monkeypatch):
    first, rec1 = run_oracle(result, 4, seed=7, backend=InProcessBackend(), cache_root=tmp_path)
    second, rec2 = run_oracle(result, 4, seed=7, backend=InProcessBackend(), cache_root=None)
    assert rec1 == rec2
    np.testing.assert_array_equal(first["verdict"], second["verdict"])
    assert set(first["verdict"]) <= set(VERDICTS) and (first["verdict"] != INCONCLUSIVE).all()
    # the oracle (planning) agrees with condition (7) (the surfaces), computed independently here
    cond = condition7(1.0, first["d3"], first["d4"], first["r2"])
    np.testing.assert_array_equal(first["verdict"] == CUSPIDAL, cond)

    def must_not_run(*args):
        raise AssertionError("the cached oracle results were not used")

    monkeypatch.setattr(oracle_sample, "oracle_task", must_not_run)
    third, rec3 = run_oracle(result, 4, seed=7, backend=InProcessBackend(), cache_root=tmp_path)
    assert rec3 == rec1


def test_oracle_progress_counts_runs(result):
    seen = []
    run_oracle(result, 2, seed=1, backend=InProcessBackend(), progress=lambda *a: seen.append(a))
    assert seen == [("oracle", 0, 2), ("oracle", 1, 2), ("oracle", 2, 2)]

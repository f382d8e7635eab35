"""The chain sweep: counts per chain from the batch analysis, checked against the single-chain analysis and,
on the seed's orthogonal family, against the five-domain atlas; cache, resume, refused rows, dask."""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from atlas.backends import InProcessBackend, open_backend
from atlas.cache import ChunkCache
from atlas.oracle_sample import chain_from_columns
from atlas.seed_family import compare_with_seed, seed_family_mask
from atlas.mdh import CHAIN_FIELDS, CHAIN_PARAMETERS
from atlas.mdh import ERROR_CODES
from kinematics.chains.batch import RowError
from atlas.result import AtlasResult
from atlas.sweep import compute_chunk
from atlas.spec import orthogonal_grid, parse_axis
from atlas.sweep import run_sweep
from kinematics.chains import analyse_chain

from ._grids import alpha3_d4_spec, chain_axis, chain_spec


@pytest.fixture(scope="module")
def generic_result():
    spec = chain_spec(axes=(chain_axis("alpha3", "50:130:6", degrees=True),
                                chain_axis("r3", "-0.8:0.8:5")), base={"d4": 1.5, "r4": 0.3}, chunk=12)
    return run_sweep(spec)


def _same(a: dict, b: dict) -> None:
    for k in CHAIN_FIELDS:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def test_counts_equal_the_single_chain_analysis_on_a_seeded_sample(generic_result):
    spec = generic_result.spec
    rng = np.random.default_rng(11)
    flat = rng.choice(spec.size, size=5, replace=False)
    cols = spec.columns(flat)
    f = {k: v.ravel()[flat] for k, v in generic_result.fields.items()}
    for j in range(flat.size):
        single = analyse_chain(chain_from_columns(*(cols[k][j] for k in CHAIN_PARAMETERS)))
        assert f["cusps"][j] == len(single.cusps), j
        assert f["max_iks"][j] == single.max_iks, j
        assert f["cuspidal"][j] == single.cuspidal, j
        assert f["aspects"][j] == single.aspects, j


def test_the_orthogonal_slice_equals_the_five_domain_atlas():
    d3, d4 = "0.2:3.8:8", "0.2:4.8:10"
    chains = run_sweep(chain_spec(axes=(chain_axis("d3", d3), chain_axis("d4", d4)),
                                            base={"r2": 1.0}, chunk=40))
    assert seed_family_mask(chains.columns()).all()
    seed = run_sweep(orthogonal_grid(d3=parse_axis("d3", d3), d4=parse_axis("d4", d4), r2=parse_axis("r2", "1"), chunk=40))
    numeric = seed["numeric_domain"][..., 0]
    assert set(np.unique(numeric)) == {1, 2, 3, 4, 5}  # every domain of the seed is met
    np.testing.assert_array_equal(chains["cusps"], (seed["inner"] + seed["outer"])[..., 0].astype(int))
    np.testing.assert_array_equal(chains["max_iks"], seed["max_iks"][..., 0])
    np.testing.assert_array_equal(chains["cuspidal"], np.isin(numeric, (2, 3, 4)))
    # the summary's check (classify_batch and topology_batch on those designs) sees the same
    check = compare_with_seed(chains.columns(), chains.fields)
    assert check["designs"] == 80
    assert all(check["counts"][k]["disagree"] == 0 for k in ("cusps", "max_iks", "cuspidal"))


def test_an_alpha3_line_at_90_deg_is_recognised_as_the_seed_family():
    res = run_sweep(alpha3_d4_spec())
    mask = seed_family_mask(res.columns())
    assert np.array_equal(np.flatnonzero(mask.any(axis=1)), [4])  # alpha3 = 90 deg only
    check = compare_with_seed(res.columns(), res.fields)
    assert check["designs"] == 12 and check["counts"]["cusps"]["disagree"] == 0


def test_a_design_on_a_node_transition_is_not_a_count_to_compare():
    # d4 = d3 is the transition WT3|WT4 (the point meets axis 2 on the line q3 = pi): nodes and aspects are not
    # defined there, neither by the seed's records (null) nor by the chain batch (-1 and 0); the comparison
    # must say so instead of comparing topology_batch's raw arrays (which carry numbers beside on_surface)
    from kinematics import Design
    from kinematics.topology import topology

    spec = chain_spec(axes=(chain_axis("d4", "1.5:2.5:3"), chain_axis("r2", "0.5:1:2")), base={"d3": 2.0}, chunk=6)
    res = run_sweep(spec)
    assert topology(Design(d2=1.0, d3=2.0, d4=2.0, r2=1.0)).as_dict()["numeric"]["aspects"] is None
    check = compare_with_seed(res.columns(), res.fields)
    assert check["designs"] == 6
    assert check["counts"]["nodes"]["disagree"] == 0 and check["counts"]["aspects"]["disagree"] == 0
    assert check["all_agree"]


def test_refused_chains_do_not_disturb_the_others():
    spec = chain_spec(axes=(chain_axis("alpha2", "-90:0:4", degrees=True), chain_axis("d4", "1:3:3")),
                          chunk=12)
    res = run_sweep(spec)
    assert np.all(res["error"][-1] == ERROR_CODES[RowError.AXES_12_PARALLEL])
    assert np.all(res["error"][:-1] == 0) and np.all(res["cusps"][-1] == 0)
    alone = chain_spec(axes=(chain_axis("alpha2", "-90:-30:3", degrees=True), chain_axis("d4", "1:3:3")))
    np.testing.assert_array_equal(run_sweep(alone)["cusps"], res["cusps"][:-1])


def test_an_interrupted_sweep_resumes_and_a_moved_chunk_is_recomputed(tmp_path, generic_result):
    spec = generic_result.spec
    cache = ChunkCache(tmp_path, spec)
    for i in (0, 2):
        cache.save(i, compute_chunk(spec, i))
    shutil.copy(cache.path(0), cache.path(1))  # chunk 0's file under chunk 1's name
    res = run_sweep(spec, ChunkCache(tmp_path, spec), InProcessBackend())
    assert sorted(res.stats.reused) == [0, 2] and sorted(res.stats.computed) == [1]
    assert list(res.stats.rejected) == [1]
    _same(res.fields, generic_result.fields)
    again = run_sweep(spec, ChunkCache(tmp_path, spec), InProcessBackend())
    assert again.stats.computed == [] and len(again.stats.reused) == spec.n_chunks


def test_the_dask_cluster_gives_the_in_process_result(generic_result):
    with open_backend(None, workers=2, processes=False) as backend:
        res = run_sweep(generic_result.spec, None, backend)
    _same(res.fields, generic_result.fields)


def test_npz_round_trip(tmp_path, generic_result):
    generic_result.meta = {"command": "test"}
    path = generic_result.save(tmp_path / "c.npz")
    back = AtlasResult.load(path)
    assert back.spec == generic_result.spec and back.meta == {"command": "test"}
    _same(back.fields, generic_result.fields)
    with np.load(path, allow_pickle=False) as z:
        assert z["axis_alpha3"][0] == pytest.approx(math.radians(50))

"""A sweep with topology: its arrays against the one-design topology, the cache keyed on it, the summary,
the figure's labels and the recording's topology layer."""

from __future__ import annotations

import os
import shutil

import numpy as np
import pytest

from atlas.analysis import summarize
from atlas.backends import InProcessBackend
from atlas.cache import ChunkCache
from atlas.figures import label_positions
from atlas.recording import write_recording
from atlas.orthogonal import FIELDS, TOPOLOGY_FIELDS
from atlas.result import AtlasResult
from atlas.spec import orthogonal_grid, parse_axis
from atlas.sweep import run_sweep
from atlas.topology import TOPOLOGY_SURFACES, summarize_topology, topology_surface_distance
from atlas.topology_figures import topology_figure, topology_section_of
from kinematics.design import Design
from kinematics.topology import topology

from ._grids import small_spec
from .test_recording import _columns

#: Topology -> the domain it refines (the WT table).
DOMAIN_OF = {1: 1, 2: 2, 3: 2, 4: 2, 5: 3, 6: 3, 7: 4, 8: 5, 9: 5}


@pytest.fixture(scope="module")
def swept():
    spec = small_spec(topology=True)
    return run_sweep(spec, None, InProcessBackend())


@pytest.fixture(scope="module")
def section():
    """A section at r2 = 1 fine enough for a labelled region of every topology but WT4's thin band."""
    spec = orthogonal_grid(d3=parse_axis("d3", "0.05:4:48"), d4=parse_axis("d4", "0.05:5:48"), r2=parse_axis("r2", "1"),
                     chunk=800, topology=True)
    return run_sweep(spec, None, InProcessBackend())


def test_topology_arrays_equal_the_one_design_topology_on_a_seeded_sample(swept):
    spec = swept.spec
    flat = np.random.default_rng(20261215).choice(spec.size, 10, replace=False)
    d3, d4, r2 = spec.designs(flat)
    idx = np.unravel_index(flat, spec.shape)
    for k, (a, b, c) in enumerate(zip(d3, d4, r2)):
        t = topology(Design(d2=spec.d2, d3=float(a), d4=float(b), r2=float(c)))
        at = tuple(i[k] for i in idx)
        assert swept["numeric_topology"][at] == t.numeric, (a, b, c)
        assert swept["analytic_topology"][at] == t.analytic, (a, b, c)
        assert swept["nodes"][at] == len(t.nodes) and swept["aspects"][at] == t.aspects


def test_every_topology_refines_the_numeric_domain_of_the_cusp_classification(swept):
    num = swept["numeric_topology"].astype(int)
    known = num > 0
    assert known.mean() > 0.99 and set(np.unique(num[known])) >= {1, 2, 3, 5, 6, 7, 8, 9}
    expected = np.vectorize(DOMAIN_OF.get)(num[known])
    np.testing.assert_array_equal(expected, swept["numeric_domain"][known])  # classify_batch, another code path
    ana = swept["analytic_topology"].astype(int)
    assert np.all(swept["topology_on_surface"][ana == 0] != "")


def test_surface_distance_names_the_node_surface_a_design_sits_next_to():
    # d4 = d3 is the WT3|WT4 surface; (A + B)/2 at d3 = 3, r2 = 1 is the WT5|WT6 surface
    A, B = np.hypot(4.0, 1.0), np.hypot(2.0, 1.0)
    dist, near = topology_surface_distance(1.0, np.array([2.0, 3.0]), np.array([2.0 * 1.001, (A + B) / 2 * 0.999]),
                                           np.array([1.0, 1.0]))
    assert [TOPOLOGY_SURFACES[k - 1] for k in near] == ["WT3|WT4", "WT5|WT6"]
    np.testing.assert_allclose(dist, [1e-3, 1e-3], rtol=1e-6)


def test_summary_counts_and_locates_disagreements(swept):
    res = AtlasResult(spec=swept.spec, fields={k: v.copy() for k, v in swept.fields.items()})
    clean = summarize_topology(res)
    assert clean["disagree"] == 0 and clean["agree"] == clean["compared"]
    assert clean["compared"] + sum(clean["on_surface"].values()) == res.spec.size
    at = (5, 7, 1)
    was = int(res["numeric_topology"][at])
    assert res["analytic_topology"][at] > 0
    res.fields["numeric_topology"][at] = 9 if was != 9 else 8
    s = summarize_topology(res)
    assert s["disagree"] == 1 and s["agree"] == clean["agree"] - 1
    d3, d4, r2, *_ = s["disagreements"][0]
    assert (d3, d4, r2) == (res.spec.d3.values[5], res.spec.d4.values[7], res.spec.r2.values[1])


def test_cache_keys_on_topology(tmp_path):
    plain, topo = small_spec(), small_spec(topology=True)
    assert plain.key() != topo.key()
    run_sweep(plain, ChunkCache(tmp_path, plain), InProcessBackend())
    first = run_sweep(topo, ChunkCache(tmp_path, topo), InProcessBackend())
    assert first.stats.reused == [] and len(first.stats.computed) == topo.n_chunks  # nothing reused without topology
    again = run_sweep(topo, ChunkCache(tmp_path, topo), InProcessBackend())
    assert len(again.stats.reused) == topo.n_chunks
    for k in TOPOLOGY_FIELDS:
        np.testing.assert_array_equal(again[k], first[k], err_msg=k)
    # a chunk without the topology fields, even labelled with the topology sweep's key, is refused
    cache = ChunkCache(tmp_path, topo)
    part, _ = cache.load(3)
    np.savez_compressed(cache.path(3), key=np.array(cache.key), index=np.array(3, dtype=np.int64),
                        **{k: part[k] for k in FIELDS})
    assert cache.load(3)[0] is None and not cache.path(3).exists()
    # a plain chunk copied into the topology sweep's directory is refused too (another sweep's key)
    shutil.copy(ChunkCache(tmp_path, plain).path(4), cache.path(4))
    res = run_sweep(topo, ChunkCache(tmp_path, topo), InProcessBackend())
    assert sorted(res.stats.computed) == [3, 4] and sorted(res.stats.rejected) == [4]


def test_npz_round_trip_keeps_the_topology(swept, tmp_path):
    back = AtlasResult.load(swept.save(tmp_path / "a.npz"))
    assert back.spec.topology
    for k in TOPOLOGY_FIELDS:
        np.testing.assert_array_equal(back[k], swept[k], err_msg=k)
    assert back["numeric_topology"].shape == swept.spec.shape


def test_figure_labels_name_the_topology_of_the_labelled_design(section, tmp_path):
    sec = topology_section_of(section)
    labels = label_positions(sec, classes=range(1, 10))
    assert set(labels) >= {1, 2, 3, 5, 6, 7, 8, 9}
    for k, (d3, d4, _) in labels.items():
        assert topology(Design(d2=1, d3=d3, d4=d4, r2=1)).numeric == k, (k, d3, d4)
    path = topology_figure(section, tmp_path / "t.png")
    assert path.stat().st_size > 20_000 and not [p for p in os.listdir(tmp_path) if p != "t.png"]


def test_recording_has_the_topology_layer_in_data_coordinates(section, tmp_path):
    res = AtlasResult(spec=section.spec, fields={k: v.copy() for k, v in section.fields.items()})
    at = (10, 20, 0)
    res.fields["numeric_topology"][at] = 0  # one disagreement to show
    path = write_recording(res, tmp_path / "t.rrd", {**summarize(res), "topology": summarize_topology(res)})
    img = _columns(path, "/section/plane/topology")
    assert "SegmentationImage:buffer" in img and "Transform3D:scale" in img
    strips = _columns(path, "/section/plane/topology_curves/WT3-WT4")["LineStrips2D:strips"][0]
    pts = np.array([p for strip in strips for p in strip], dtype=float)
    np.testing.assert_allclose(pts[:, 1], pts[:, 0], rtol=1e-6)  # WT3|WT4 is d4 = d3
    dis = np.array(_columns(path, "/section/plane/topology_disagreements")["Points2D:positions"][0])
    np.testing.assert_allclose(dis, [[res.spec.d3.values[10], res.spec.d4.values[20]]], rtol=1e-6)

"""The section topology of any 3R chain (kinematics.chains.topology, kinematics.chains.faces) against independent truth.

* Orthogonal chains (chain_from_design of seeded designs of all nine topologies and of every domain): nodes, node
  points, aspects, holes, axis voids, tree code and WT label equal the design path's (kinematics.topology,
  kinematics.regions: closed forms and a sweep over the exact curves, a different code path).
* One chain in three conventions (MDH, DH, POE) gives one record.
* Non-orthogonal generic chains: the holes (and, where a raster resolves the section, the whole code) equal the
  connected components of an IK-count raster of the section (kinematics.chains.inverse, another IK solver).
* The IK count of the sweep equals the IK solver's on random points.
* Non-generic chains (decided from the parameters): every section field null with a reason.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage
from scipy.spatial import cKDTree

from kinematics import Design
from kinematics.chains import MDHChain, analyse_chain, chain_from_design, chain_inverse, to_dh, to_poe
from kinematics.chains.faces import ik_counts
from kinematics.chains.structure import TOL_STRUCTURE, chain_structure
from kinematics.chains.topology import chain_topology
from kinematics.classification import classify
from kinematics.regions import tree_code
from kinematics.topology import topology
from tests._designs import random_design
from tests._topology_designs import WT_EXAMPLES

#: Node points of two code paths agree to this (relative to the reach): both are polished by Newton's method.
TOL_POINT = 1e-7
#: Raster components smaller than this many pixels are rasterisation noise along the curves.
MIN_PIXELS = 12


def _design_path(d: Design) -> tuple[dict, object]:
    """(the design path's numeric topology fields, its TreeCode) of one design."""
    return topology(d, numeric_domain=classify(d).numeric_domain).as_dict()["numeric"], tree_code(d)


def _same_points(a, b, scale: float) -> bool:
    a, b = np.asarray(a, dtype=float).reshape(-1, 2), np.asarray(b, dtype=float).reshape(-1, 2)
    if a.shape != b.shape:
        return False
    if not len(a):
        return True
    d = np.abs(a[:, None, :] - b[None, :, :]).max(axis=-1)
    return bool(np.all(d.min(axis=1) <= TOL_POINT * scale) and np.all(d.min(axis=0) <= TOL_POINT * scale))


def _orthogonal_designs(rng) -> list[Design]:
    out = []
    for d3, d4, r2 in WT_EXAMPLES.values():
        f = rng.uniform(0.99, 1.01, 3)
        out.append(Design(d2=1.0, d3=d3 * f[0], d4=d4 * f[1], r2=r2 * f[2] * rng.choice([-1.0, 1.0])))
    out += [random_design(rng, domain) for domain in (1, 2, 3, 4, 5) for _ in range(2)]
    scale = rng.uniform(0.2, 5.0, len(out))
    return [Design(d2=s * d.d2, d3=s * d.d3, d4=s * d.d4, r2=s * d.r2) for s, d in zip(scale, out)]


def test_orthogonal_chains_have_the_design_paths_topology(rng):
    compared = set()
    for d in _orthogonal_designs(rng):
        num, tc = _design_path(d)
        t = chain_topology(chain_from_design(d), d)
        assert t.section_reason is None, d
        assert t.nodes == num["nodes"] and t.aspects == num["aspects"], d
        assert _same_points(t.node_points, num["node_points"], d.reach), d
        assert (t.faces.holes, t.faces.regions2, t.faces.regions4, t.faces.axis_voids) == (
            tc.holes, tc.regions2, tc.regions4, tc.axis_voids), d
        assert list(t.faces.code) == num["tree_code"], d
        assert (None if t.wt is None else f"WT{t.wt}") == num["topology"], d
        assert (t.wt is None) == (t.wt_reason is not None)
        compared.add(num["topology"])
    assert compared >= {f"WT{k}" for k in range(1, 10)}  # every class met


def _generic_chains(rng, n: int) -> list[MDHChain]:
    """Seeded non-orthogonal chains (joint 1 on the base z axis, the frame of a --chains-csv row)."""
    out = []
    for _ in range(n):
        al = rng.uniform(0.3, 2.8, 2) * rng.choice([-1.0, 1.0], 2)
        d2, d3 = rng.uniform(0.3, 2.0, 2)
        r2, r3 = rng.uniform(-1.0, 1.0, 2)
        out.append(MDHChain(alpha=[0.0, al[0], al[1]], d=[0.0, d2, d3], r=[0.0, r2, r3],
                            point=[rng.uniform(0.2, 2.0), 0.0, rng.uniform(-1.0, 1.0)]))
    return out


def _record(t) -> tuple:
    f = t.faces
    return t.nodes, t.aspects, None if f is None else (f.holes, f.regions2, f.regions4, f.axis_voids), t.section_reason


def test_one_chain_in_three_conventions_gives_one_record(rng):
    chains = _generic_chains(rng, 3) + [chain_from_design(Design(d2=1.0, d3=3.0, d4=4.0, r2=2.0))]
    for c in chains:
        ref = chain_topology(c)
        assert ref.faces is not None
        for other in (to_dh(c), to_poe(c)):
            t = chain_topology(other)
            assert _record(t) == _record(ref)
            assert _same_points(t.node_points, ref.node_points, c.length_scale)


def _raster(c: MDHChain, n: int) -> tuple[int, int, int, int]:
    """(holes, regions2, regions4, axis voids) from the connected components of an n x 2n raster of IK counts
    (kinematics.chains.chain_inverse) over the section's bounding box."""
    a = analyse_chain(c)
    b = np.concatenate([im for im, point in zip(a.boundary, a.point_image) if not point])
    R, (z0, z1) = 1.02 * b[:, 0].max(), (b[:, 1].min(), b[:, 1].max())
    pad = 0.02 * (z1 - z0)
    RR, ZZ = np.meshgrid((np.arange(n) + 0.5) * R / n, np.linspace(z0 - pad, z1 + pad, 2 * n), indexing="ij")
    count = chain_inverse(c, np.stack([RR, np.zeros_like(RR), ZZ], axis=-1)).count
    tally = {}
    for k in (0, 2, 4):
        lab, m = ndimage.label(count == k)
        big = np.flatnonzero(np.bincount(lab.ravel(), minlength=m + 1)[1:] >= MIN_PIXELS) + 1
        if k:
            tally[k] = big.size
            continue
        outer = np.union1d(np.union1d(lab[-1], lab[:, 0]), lab[:, -1])  # labels on the far side, bottom, top
        inner = np.setdiff1d(big, outer)
        tally["axis"] = np.isin(inner, lab[0]).sum()  # labels on the axis column
        tally["holes"] = inner.size - tally["axis"]
    return int(tally["holes"]), int(tally[2]), int(tally[4]), int(tally["axis"])


def _separation(c: MDHChain, n: int) -> float:
    """The smallest distance, in pixels of the n x 2n raster, between the images of two distinct singular loops
    and between two cusps (where a raster cannot see a sliver or a swallowtail, it is below a pixel)."""
    a = analyse_chain(c)
    loops = [im for im, point in zip(a.boundary, a.point_image) if not point]
    pixel = 1.02 * np.concatenate(loops)[:, 0].max() / n
    d = [cKDTree(loops[j]).query(loops[i])[0].min() for i in range(len(loops)) for j in range(i + 1, len(loops))]
    cusps = np.array([[x.rho, x.z] for x in a.cusps]).reshape(-1, 2)
    gaps = np.abs(cusps[:, None] - cusps[None]).max(axis=-1)[np.triu_indices(len(cusps), 1)]
    return float(min(d + gaps.tolist(), default=np.inf)) / pixel


#: Raster size of the oracle, and the separation (pixels) above which it resolves regions (not only holes).
RASTER, RESOLVED_PIXELS = 160, 5.0


def test_holes_of_generic_chains_equal_a_raster_of_the_ik():
    """Holes against the raster on every chain; holes, 2-IKS and 4-IKS regions where the raster resolves the
    section (:func:`_separation`). Axis voids are not compared: the wedges of the workspace that reach the axis
    between them are thinner than a pixel next to it."""
    rng = np.random.default_rng(7)
    resolved, with_hole = 0, 0
    for c in _generic_chains(rng, 8):
        t = chain_topology(c)
        assert t.faces is not None and t.wt is None
        raster = _raster(c, RASTER)
        assert t.faces.holes == raster[0]
        with_hole += t.faces.holes > 0
        if _separation(c, RASTER) >= RESOLVED_PIXELS:
            resolved += 1
            assert t.faces.code == raster[:3]
    assert resolved >= 3 and with_hole >= 1  # the comparison is not vacuous


def test_ik_count_of_the_sweep_equals_the_ik_solver(rng):
    for c in _generic_chains(rng, 3):
        p = rng.uniform(-1.0, 1.0, (400, 2)) * c.length_scale
        p[:, 0] = np.abs(p[:, 0])
        got = ik_counts(c, p[:, 0], p[:, 1])
        want = chain_inverse(c, np.stack([p[:, 0], np.zeros(len(p)), p[:, 1]], axis=-1)).count
        assert np.array_equal(got, want)


@pytest.mark.parametrize("alpha3", [0.5 * TOL_STRUCTURE, 0.0, np.pi])
def test_axes_2_and_3_parallel_give_null_section_fields(alpha3):
    t = chain_topology(_near_parallel(alpha3))
    assert t.faces is None and t.node_points is None and t.section_reason is not None


def _near_parallel(alpha3: float) -> MDHChain:
    return MDHChain(alpha=[0.0, -1.2, alpha3], d=[0.0, 0.4, 1.0], r=[0.0, 0.3, 0.0], point=[0.8, 0.0, 0.1])


def test_outside_the_parallel_tolerance_the_structure_does_not_decide():
    """alpha3 = 2 TOL_STRUCTURE: the parameters do not make the axes parallel; the section is null only for a
    degeneracy the analysis met (sampled), and at alpha3 = 1e-3 it is resolved."""
    c = _near_parallel(2 * TOL_STRUCTURE)
    assert chain_structure(c).reasons == ()
    t = chain_topology(c)
    assert t.faces is not None or analyse_chain(c).non_generic
    assert chain_topology(_near_parallel(1e-3)).faces is not None


def test_orthogonal_r2_zero_is_non_generic():
    d = Design(d2=1.0, d3=2.0, d4=1.5, r2=0.0)
    t = chain_topology(chain_from_design(d), d)
    assert t.faces is None and t.section_reason is not None
    assert t.wt is None and t.wt_reason is not None


def test_batch_is_the_single_chain_on_shuffled_rows(rng):
    from kinematics.chains.topology import chain_topologies

    chains = _generic_chains(rng, 3) + [chain_from_design(Design(d2=1.0, d3=2.0, d4=6.0, r2=1.0))]
    designs = [None, None, None, Design(d2=1.0, d3=2.0, d4=6.0, r2=1.0)]
    single = [_record(chain_topology(c, d)) for c, d in zip(chains, designs)]
    order = rng.permutation(len(chains))
    batch = chain_topologies([chains[i] for i in order], [designs[i] for i in order])
    for i, t in zip(order, batch):
        assert _record(t) == single[i]


def test_the_sweep_refuses_a_section_whose_nodes_are_not_given():
    """Without the node configurations the pieces of a chain with nodes cross inside a slab: the sweep gives no
    count (its order check), and a break off every loop is refused too."""
    from kinematics.chains.faces import section_faces

    chains = [chain_from_design(WT) for WT in (Design(d2=1.0, d3=3.0, d4=4.0, r2=2.0),
                                                Design(d2=1.0, d3=1.5, d4=0.7, r2=0.5))]
    chains += _generic_chains(np.random.default_rng(7), 5)
    met = 0
    for c in chains:
        a = analyse_chain(c)
        loops = [comp.q for comp, point in zip(a.components, a.point_image) if not point]
        cusps = np.array([x.q[1:] for x in a.cusps]).reshape(-1, 2)
        nodes = np.array([n.qa[1:] for n in a.nodes] + [n.qb[1:] for n in a.nodes]).reshape(-1, 2)
        full = np.concatenate([nodes, cusps])
        assert section_faces(c, loops, full)[0] is not None
        if len(nodes):
            met += 1
            faces, reason = section_faces(c, loops, cusps)
            assert faces is None and reason is not None
        faces, reason = section_faces(c, loops, np.concatenate([full, full[:1] + 0.3]))
        assert faces is None and reason is not None
    assert met >= 3

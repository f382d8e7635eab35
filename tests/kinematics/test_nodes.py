"""Nodes of the image curves: counts, locations, the two configurations, symmetry, scale, transitions."""

import numpy as np
import pytest

from kinematics import Design, forward_kinematics, inverse_kinematics
from kinematics.errors import DegenerateDesignError, InvalidInputError
from kinematics.nodes import count_nodes, find_nodes
from kinematics.topology import SIGNATURES
from tests._topology_designs import NEAR, TRANSITIONS, WT_EXAMPLES, surface_value

#: |FK(q_a) - FK(q_b)| of a node, relative to the reach.
TOL_NODE_FK = 1e-12
#: Two IK roots closer than this (rad) are one.
TOL_DISTINCT = 1e-6

_EXPECTED_KINDS = {wt: sig[1:] for sig, wt in SIGNATURES.items()}


@pytest.mark.parametrize("wt", sorted(WT_EXAMPLES))
def test_paper_examples_have_the_nodes_of_their_topology(wt):
    d3, d4, r2 = WT_EXAMPLES[wt]
    c = count_nodes(1.0, [d3], [d4], [r2])
    assert (c.ws1[0], c.ws2[0], c.ws1_ws2[0], c.line[0]) == _EXPECTED_KINDS[wt]
    assert c.consistent[0]
    assert len(find_nodes(Design(d3=d3, d4=d4, r2=r2))) == c.total[0]


@pytest.mark.parametrize("wt", [2, 4, 6, 7, 9])
def test_node_configurations_reach_the_node_point(wt):
    d3, d4, r2 = WT_EXAMPLES[wt]
    design = Design(d3=d3, d4=d4, r2=r2)
    for node in find_nodes(design):
        pa, pb = forward_kinematics(design, node.q_a), forward_kinematics(design, node.q_b)
        assert np.linalg.norm(pa - pb) <= TOL_NODE_FK * design.reach
        assert np.hypot(pa[0], pa[1]) == pytest.approx(node.rho, abs=1e-12) and pa[2] == pytest.approx(node.z)
        assert not np.allclose(node.q_a[1:], node.q_b[1:], atol=1e-6)


@pytest.mark.parametrize("wt", [2, 6, 7, 9])
def test_generic_node_is_a_point_with_two_distinct_double_roots(wt):
    d3, d4, r2 = WT_EXAMPLES[wt]
    design = Design(d3=d3, d4=d4, r2=r2)
    for node in (n for n in find_nodes(design) if n.kind == "generic"):
        sol = inverse_kinematics(design, [node.rho, 0.0, node.z])
        doubles = sol.q[sol.multiplicity >= 2]
        assert len(doubles) == 2
        assert np.ptp(doubles[:, 2]) > TOL_DISTINCT or np.ptp(doubles[:, 1]) > TOL_DISTINCT


def test_nodes_are_symmetric_under_z_mirror():
    for wt in (2, 6, 7, 9):
        d3, d4, r2 = WT_EXAMPLES[wt]
        pts = np.array([[n.rho, n.z] for n in find_nodes(Design(d3=d3, d4=d4, r2=r2))])
        mirrored = pts * [1.0, -1.0]
        for p in mirrored:
            assert np.min(np.linalg.norm(pts - p, axis=1)) < 1e-10


def test_line_nodes_lie_on_z0_at_the_image_of_a_singular_line():
    design = Design(d3=2.0, d4=6.0, r2=1.0)
    a = np.arccos(-design.d3 / design.d4)
    lines = {round(float(np.hypot(1.0, design.r2 + s * design.d4 * np.sin(a))), 9) for s in (-1, 1)}
    line_nodes = [n for n in find_nodes(design) if n.kind == "line"]
    assert len(line_nodes) == 2
    assert all(n.z == 0.0 and round(n.rho, 9) in lines for n in line_nodes)


def test_counts_are_invariant_under_scaling_all_lengths():
    rng = np.random.default_rng(5)
    d3, d4, r2 = rng.uniform(0.1, 4, 400), rng.uniform(0.1, 6, 400), rng.uniform(0.05, 3, 400)
    k = 10 ** rng.uniform(-3, 3, 400)
    a, b = count_nodes(1.0, d3, d4, r2), count_nodes(k, k * d3, k * d4, k * r2)
    assert np.array_equal(a.total, b.total) and np.array_equal(a.ws1_ws2, b.ws1_ws2)
    design = Design(d3=3.0, d4=4.0, r2=2.0)
    big = design.scaled(7.5)
    p, q = ([(n.rho, n.z) for n in find_nodes(d)] for d in (design, big))
    assert np.allclose(np.array(q), 7.5 * np.array(p), rtol=1e-10)


def test_node_counts_do_not_depend_on_sampling():
    rng = np.random.default_rng(11)
    d3, d4, r2 = rng.uniform(0.05, 5, 3000), rng.uniform(0.05, 6, 3000), rng.uniform(0.02, 3, 3000)
    coarse, fine = count_nodes(1.0, d3, d4, r2, samples=32), count_nodes(1.0, d3, d4, r2, samples=512)
    assert np.array_equal(coarse.total, fine.total)


@pytest.mark.parametrize("surface,d3,r2", TRANSITIONS)
def test_node_counts_near_every_transition(surface, d3, r2):
    """0.3 % on either side of each surface, the node kinds are those of the topologies on either side."""
    from kinematics.topology import analytic_topology

    S = surface_value(surface, d3, r2)
    d4 = np.array([S * (1 - NEAR), S * (1 + NEAR)])
    topo, _ = analytic_topology(1.0, d3, d4, r2)
    assert topo[0] != topo[1]
    c = count_nodes(1.0, [d3, d3], d4, [r2, r2])
    for i in range(2):
        assert (c.ws1[i], c.ws2[i], c.ws1_ws2[i], c.line[i]) == _EXPECTED_KINDS[int(topo[i])]
    # two nodes closer than the sampling step (1e-6 beyond a node transition) are still found
    if surface.startswith("WT") and surface != "WT3|WT4":
        just = count_nodes(1.0, d3, S * (1 + 1e-6), r2, samples=32)
        assert just.total[0] == _EXPECTED_KINDS[int(topo[1])][0] + sum(_EXPECTED_KINDS[int(topo[1])][1:])


def test_bad_input():
    with pytest.raises(DegenerateDesignError):
        count_nodes(1.0, [2.0], [1.0], [0.0])
    with pytest.raises(InvalidInputError):
        count_nodes(1.0, [np.nan], [1.0], [1.0])
    with pytest.raises(InvalidInputError):
        count_nodes(1.0, [2.0], [1.0], [1.0], samples=3)
    with pytest.raises(InvalidInputError):
        find_nodes("not a design")

"""Batch counts against the single-chain analysis, nodes against the WT table and identities, closed forms."""

import numpy as np

from kinematics import Design
from kinematics.chains import MDHChain, analyse_chain, chain_forward, chain_from_design, chain_jacobian
from kinematics.chains.batch import analyse_chains, analyse_mdh_columns
from kinematics.chains.boundary import det_coefficients, det_value, ik_maps, kappa_gradient, shoulder_parameters
from kinematics.chains.polynomials import ik_polynomial_map
from kinematics.cusps import count_cusps

from tests._designs import random_design
from tests.kinematics.chains._chains import random_mdh

TOL_NODE_IMAGE = 1e-9  # |(rho, z)(a) - (rho, z)(b)| relative to the length scale
TOL_DET = 1e-10        # |det(J)| at a node configuration, relative to length scale^3
#: (d2, d3, d4, r2) -> nodes, the WT table (/work/shared/seed/workspace-topologies-WT1-WT9.md), measured equal
WT_NODES = {(1, 0.7, 0.3, 0.2): 0, (1, 1.5, 0.7, 0.5): 2, (1, 2, 1.5, 1): 0, (1, 3, 4, 9): 2, (1, 3, 4, 3): 1,
            (1, 3, 4, 2): 3, (1, 2, 6, 1): 4, (1, 0.5, 0.8, 0.2): 0, (1, 0.5, 1.3, 0.2): 2}
WT_ASPECTS = {(1, 0.7, 0.3, 0.2): 2, (1, 1.5, 0.7, 0.5): 2, (1, 2, 1.5, 1): 2, (1, 3, 4, 9): 6, (1, 3, 4, 3): 5,
              (1, 3, 4, 2): 5, (1, 2, 6, 1): 6, (1, 0.5, 0.8, 0.2): 4, (1, 0.5, 1.3, 0.2): 4}


def _generic_chains(seed, n):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        c = random_mdh(rng)
        if abs(np.sin(c.alpha[1])) > 0.05:
            out.append(c)
    return out


def test_closed_forms_match_the_jacobian_and_finite_differences():
    for c in _generic_chains(41, 5):
        p, off = shoulder_parameters(c)
        q = np.random.default_rng(0).uniform(-4, 4, (1, 50, 2))
        t2, t3 = q[..., 0] + off[0], q[..., 1] + off[1]
        det = np.linalg.det(chain_jacobian(c, np.concatenate([np.zeros((50, 1)), q[0]], axis=1)))
        assert np.abs(det_value(det_coefficients(p), t2, t3)[0] - det).max() <= 1e-12 * c.length_scale**3
        assert np.abs(ik_maps(p)[0] - ik_polynomial_map(c)).max() <= 1e-12 * np.abs(ik_polynomial_map(c)).max()
        M, h = ik_maps(p), 1e-6
        k, k2, k3 = kappa_gradient(p, M, t2, t3)
        fd2 = (kappa_gradient(p, M, t2 + h, t3)[0] - kappa_gradient(p, M, t2 - h, t3)[0]) / (2 * h)
        fd3 = (kappa_gradient(p, M, t2, t3 + h)[0] - kappa_gradient(p, M, t2, t3 - h)[0]) / (2 * h)
        scale = np.abs(k).max()
        assert np.abs(k2 - fd2).max() <= 1e-6 * scale and np.abs(k3 - fd3).max() <= 1e-6 * scale


def test_batch_counts_equal_the_single_chain_analysis():
    chains = _generic_chains(42, 40)
    batch = analyse_chains(chains)
    nodes_equal = 0
    for i, c in enumerate(chains):
        a = analyse_chain(c)
        assert (int(batch.cusps[i]), int(batch.max_iks[i]), int(batch.aspects[i])) == (len(a.cusps), a.max_iks,
                                                                                          a.aspects)
        nodes_equal += int(batch.nodes[i]) == len(a.nodes)
    # the batch can miss two nodes closer than one sample (benchmark: 2 chains in 200); these seeds: none
    assert nodes_equal == len(chains)


def test_batch_orthogonal_family_matches_the_seed_counts():
    rng = np.random.default_rng(43)
    designs = [random_design(rng, domain) for domain in range(1, 6) for _ in range(6)]
    b = analyse_chains([chain_from_design(d) for d in designs])
    seed = count_cusps([d.d3 / d.d2 for d in designs], [d.d4 / d.d2 for d in designs], [d.r2 / d.d2 for d in designs])
    assert np.array_equal(b.cusps, seed.inner + seed.outer)
    assert np.array_equal(b.max_iks, seed.max_iks)


def test_nodes_of_the_wt_examples_are_mirror_symmetric_pairs_of_singular_configurations():
    for (d2, d3, d4, r2), claimed in WT_NODES.items():
        chain = chain_from_design(Design(d2=d2, d3=d3, d4=d4, r2=r2))
        nodes = analyse_chain(chain).nodes
        assert len(nodes) == claimed == int(analyse_chains([chain]).nodes[0])
        # aspects of the same designs (WT table); four of them have singular lines: the arrangement path
        assert int(analyse_chains([chain]).aspects[0]) == WT_ASPECTS[(d2, d3, d4, r2)]
        L = chain.length_scale
        for n in nodes:
            pa, pb = chain_forward(chain, n.qa), chain_forward(chain, n.qb)
            assert abs(np.hypot(pa[0], pa[1]) - np.hypot(pb[0], pb[1])) <= TOL_NODE_IMAGE * L
            assert abs(pa[2] - pb[2]) <= TOL_NODE_IMAGE * L
            assert np.abs(np.linalg.det(chain_jacobian(chain, np.stack([n.qa, n.qb])))).max() <= TOL_DET * L**3
            assert np.abs(np.angle(np.exp(1j * (n.qa - n.qb)))).max() > 1e-3
            # mirror z -> -z of the orthogonal family: a node off z = 0 has its mirror image among the nodes
            if abs(n.z) > 1e-9 * L:
                assert any(abs(m.rho - n.rho) <= 1e-9 * L and abs(m.z + n.z) <= 1e-9 * L for m in nodes)


def test_bad_rows_get_an_error_and_do_not_change_the_good_rows():
    rng = np.random.default_rng(44)
    n = 12
    cols = [rng.uniform(0.3, 2.8, n), rng.uniform(0.2, 2, n), rng.uniform(-1, 1, n), rng.uniform(-3, 3, n),
            rng.uniform(0.2, 2, n), rng.uniform(-1, 1, n), rng.uniform(0.2, 2, n), rng.uniform(-1, 1, n)]
    clean = analyse_mdh_columns(*cols)
    bad = [c.copy() for c in cols]
    bad[0][3], bad[4][7], bad[6][9] = 0.0, np.nan, 0.0  # axes 1, 2 parallel; not finite; the point on axis 3
    bad[1][5] = 0.0  # axes 1 and 2 meeting: answered by the theorem (kinematics.chains.meeting), not an error
    out = analyse_mdh_columns(*bad)
    assert [i for i, e in enumerate(out.error) if e is not None] == [3, 7, 9]
    assert out.cusps[5] == 0 and out.max_iks[5] == 4
    good = [i for i in range(n) if i not in (3, 5, 7, 9)]
    for name in ("cusps", "nodes", "max_iks", "aspects"):
        assert np.array_equal(getattr(out, name)[good], getattr(clean, name)[good])
    # a column chain is the MDH chain with joint 1 on the base z axis and the point (d4, 0, r4)
    i = good[0]
    chain = MDHChain(alpha=[0.0, cols[0][i], cols[3][i]], d=[0.0, cols[1][i], cols[4][i]],
                     r=[0.0, cols[2][i], cols[5][i]], point=[cols[6][i], 0.0, cols[7][i]])
    assert len(analyse_chain(chain).cusps) == int(clean.cusps[i])


def test_orthogonal_family_nodes_and_aspects_match_the_topology_modules():
    # kinematics.nodes / kinematics.arrangement (branch topology): closed forms of the orthogonal family
    from kinematics.arrangement import count_aspects as orthogonal_aspects
    from kinematics.nodes import count_nodes
    rng = np.random.default_rng(45)
    designs = [random_design(rng, domain) for domain in range(1, 6) for _ in range(24)]
    d2, d3, d4, r2 = (np.array([getattr(d, f) for d in designs]) for f in ("d2", "d3", "d4", "r2"))
    b = analyse_chains([chain_from_design(d) for d in designs])
    assert np.array_equal(b.nodes, count_nodes(d2, d3, d4, r2).total)
    assert np.array_equal(b.aspects, orthogonal_aspects(d3 / d2, d4 / d2, r2 / d2))
    for d in designs[::12]:
        a = analyse_chain(chain_from_design(d))
        assert len(a.nodes) == int(count_nodes([d.d2], [d.d3], [d.d4], [d.r2]).total[0])

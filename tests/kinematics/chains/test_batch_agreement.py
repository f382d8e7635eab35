"""Batch counts and single-chain analysis on the chains where they once disagreed, with independent evidence.

The chains are rows of ``benchmarks/bench_chains.py``'s seeded set (seed 0, n = 2000), in the
``--chains-csv`` columns (alpha2, d2, r2, alpha3, d3, r3, d4, r4). Before the fix:

* 749, 1225, 1407, 1684: ``analyse_chain`` found 3 cusps (an odd number on closed loops) where the
  batch found 4: a cusp next to a near-crossing of the singular set (|grad det(J)| a few thousandths
  of its median) was taken for a crossing and dropped;
* 1286: the batch found 6 cusps and 1 node, 4 and 0 being right, and 44, 915, 1026, 1800: the batch
  missed nodes; all next to a near-line (a, b, c almost vanishing together), where the singular
  set turns faster than the grid follows.

The expected counts are those of ``analyse_chain`` at 2048, 8192 and 32768 samples (all equal),
and of the batch at 4096 and 16384 samples; the tests also check what makes a cusp a cusp (a
triple IK root) and a node a node (two singular configurations with one image).
"""

import numpy as np
import pytest

from kinematics.chains import MDHChain, analyse_chain, chain_forward, chain_inverse
from kinematics.chains.batch import analyse_chains, analyse_mdh_columns
from kinematics.chains.boundary import shoulder_parameters
from kinematics.chains.cusps import at_crossing
from kinematics.chains.polynomials import ik_coefficients, ik_polynomial_map, joint1_coordinates
from kinematics.ik_roots import trig2

#: row -> (columns, (cusps, max IKS, nodes, aspects))
CHAINS = {
    749: ((0.6003888599666451, 0.25441993127711143, 0.9284745103547729, 2.7069336501610817, 1.816060545070803,
           -0.11513535343452186, 1.798473726376941, 0.7120624103286357), (4, 4, 1, 2)),
    1225: ((1.2481306153099645, 0.36902123001082376, -0.8356112537238389, -2.65994112717, 1.675592044355345,
            -0.8081921316449057, 1.7805512156578458, -0.5036257698103468), (4, 4, 1, 2)),
    1407: ((-2.248011378467567, 1.895315275233278, 0.23443011016922188, -0.8814064383946909, 1.5613520602292315,
            0.5203434398885474, 1.630452042170972, 0.10846567403145513), (4, 4, 2, 2)),
    1684: ((-0.9259793474695304, 1.2638303752266318, 0.8054496963271325, -2.4077231219992954, 1.5782233983240956,
            0.11074467491665185, 1.447476941266512, 0.2543817453952124), (4, 4, 1, 2)),
    44: ((-1.714319399486589, 1.6979845810311045, -0.07328976681154953, 0.06540683001506853, 1.85540931831385,
          0.6141068026333527, 1.635148241938161, 0.2562563985129125), (2, 4, 2, 3)),
    915: ((-0.8995149271374148, 1.6738245715847213, 0.36814061619006266, 0.003035725008315282, 1.7138809490276474,
           -0.37905068043725265, 1.4230762654105555, 0.24782369670295568), (2, 4, 3, 2)),
    1026: ((-1.6567461326428403, 1.8746202836228247, 0.15038925964464922, -3.074671418255101, 1.9953895920198066,
            -0.08180831477644035, 1.7952292976796962, 0.5728122032732692), (2, 4, 2, 3)),
    1286: ((-1.6013044364429494, 0.23772241385410553, 0.057138513078322406, 0.005113310934932613, 1.1260350278934408,
            0.8207728107995818, 1.5092936520977058, 0.7447227667455472), (4, 4, 0, 2)),
    1800: ((-1.2772785247967484, 1.8667132330707092, -0.7601317405660091, 3.032775651558434, 1.8875654969768363,
            0.2407702853235636, 1.1850930626840779, -0.15599844480615066), (2, 4, 2, 3)),
}
#: At a cusp f, f', f'' vanish to this times |f|_1 (rounding) while f''' is at least TOL_THIRD times |f|_1.
TOL_TRIPLE, TOL_THIRD = 1e-12, 1e-3
#: The IK solutions of a cusp's image within this (rad) in theta3 of the cusp count 3 with multiplicity
#: (a triple root is ill-conditioned: rounding splits it by ~1e-5 rad).
TOL_TRIPLE_SPREAD = 1e-3
TOL_POINT = 1e-9  # cusp points of the batch and of analyse_chain, relative to the length scale
#: Cusp points of the chain batch and of the seed's classifier (independent samplers and refinements; a cusp
#: 1e-5 rad from a crossing is ill-conditioned: measured 7e-7 apart in z there).
TOL_SEED_POINT = 1e-5


def _chain(v) -> MDHChain:
    a2, d2, r2, a3, d3, r3, d4, r4 = v
    return MDHChain(alpha=[0.0, a2, a3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4])


def _counts(b, i):
    return int(b.cusps[i]), int(b.max_iks[i]), int(b.nodes[i]), int(b.aspects[i])


def test_batch_counts_are_the_resolved_counts():
    cols = np.array([v for v, _ in CHAINS.values()]).T
    for b in (analyse_mdh_columns(*cols), analyse_chains([_chain(v) for v, _ in CHAINS.values()])):
        assert b.error == (None,) * len(CHAINS)
        assert [_counts(b, i) for i in range(len(CHAINS))] == [e for _, e in CHAINS.values()]
        assert np.all(b.generic)


@pytest.mark.parametrize("row", sorted(CHAINS))
def test_single_chain_counts_cusps_are_triple_roots_and_batch_points_agree(row):
    v, expected = CHAINS[row]
    c = _chain(v)
    a = analyse_chain(c)
    assert (len(a.cusps), a.max_iks, len(a.nodes), a.aspects) == expected
    M = ik_polynomial_map(c)
    for cusp in a.cusps:
        p = chain_forward(c, cusp.q)
        g = joint1_coordinates(c, p)
        coef = ik_coefficients(M, np.sum(g**2), g[2])
        scale = np.abs(coef).sum()
        derivatives = [abs(float(trig2(coef, cusp.q[2], order))) / scale for order in range(4)]
        assert max(derivatives[:3]) <= TOL_TRIPLE and derivatives[3] >= TOL_THIRD
        ik = chain_inverse(c, p)
        near = np.abs(np.angle(np.exp(1j * (ik.q[:, 2] - cusp.q[2])))) <= TOL_TRIPLE_SPREAD
        assert int(ik.multiplicity[near].sum()) == 3
    for node in a.nodes:  # two distinct singular configurations, one image
        ga, gb = (joint1_coordinates(c, chain_forward(c, q)) for q in (node.qa, node.qb))
        assert np.abs(ga - gb)[2] <= TOL_POINT * c.length_scale
        assert abs(np.hypot(*ga[:2]) - np.hypot(*gb[:2])) <= TOL_POINT * c.length_scale
    batch = analyse_mdh_columns(*np.array(v)[:, None])
    got = batch.cusp_points[0]
    want = np.array([[cu.rho, cu.z] for cu in a.cusps])
    assert got.shape == want.shape and np.all(np.diff(got[:, 1]) >= 0)  # by increasing z
    assert np.abs(got[:, None] - want[None]).max(axis=-1).min(axis=1).max() <= TOL_POINT * c.length_scale


def test_a_cusp_beside_a_near_crossing_is_not_a_crossing():
    # chain 749: its cusp at (q2, q3) ~ (-0.7048, -3.0193) has |grad det(J)| ~ 0.005 x its median: once
    # dropped as a crossing; a true crossing (a shoulder curve crossing an elbow line) stays one
    c = _chain(CHAINS[749][0])
    cusp = min(analyse_chain(c).cusps, key=lambda k: np.hypot(k.q[1] + 0.7048, k.q[2] + 3.0193))
    p, off = shoulder_parameters(c)
    assert not at_crossing(p, cusp.q[1:2] + off[0], cusp.q[2:3] + off[1])[0]
    puma = MDHChain(alpha=[0.0, -1.2, 0.0], d=[0.0, 0.7, 1.3], r=[0.0, 0.2, 0.0], point=[0.9, 0.0, 0.1])
    a = analyse_chain(puma)
    line = next(comp for comp in a.components if comp.kind == "line" and abs(comp.q[0, 1]) < 1e-6)
    loop = next(comp for comp in a.components if comp.kind == "loop" and np.any(np.abs(comp.q[:, 1]) < 0.05))
    k = np.argmin(np.abs(loop.q[:, 1] - line.q[0, 1]))
    p, _ = shoulder_parameters(puma)
    assert at_crossing(p, loop.q[k:k + 1, 0], loop.q[k:k + 1, 1])[0]
    assert a.cusps == [] and not a.generic


def test_orthogonal_family_cusps_beside_a_singular_line_are_counted():
    # helper A's orthogonal grid (d2 = r2 = 1): at d3 = 0.369, d4 = 0.65 a sign change of kappa in a sample
    # interval holding a singular line was dropped (0 cusps instead of 2); at d3 = 0.68838, d4 = 0.8 (8e-5
    # below C2) two cusps lie 1e-5 rad from a line crossing and were taken for it (2 instead of 4); the
    # seed's own classification (kinematics.classification, WS1 cusps) is the reference
    from kinematics import Design
    from kinematics.classification import classify

    d3 = np.array([0.369, 0.6883838383838384])
    d4 = np.array([0.65, 0.8])
    one = np.ones(2)
    b = analyse_mdh_columns(-np.pi / 2 * one, one, one, np.pi / 2 * one, d3, 0 * one, d4, 0 * one)
    for i in range(2):
        seed = classify(Design(d2=1.0, d3=float(d3[i]), d4=float(d4[i]), r2=1.0))
        a = analyse_chain(MDHChain(alpha=[0.0, -np.pi / 2, np.pi / 2], d=[0.0, 1.0, d3[i]], r=[0.0, 1.0, 0.0],
                                   point=[d4[i], 0.0, 0.0]))
        assert int(b.cusps[i]) == len(a.cusps) == seed.inner + seed.outer
        want = np.array([(cp.rho, cp.z) for cp in seed.cusps])
        gap = np.abs(b.cusp_points[i][:, None] - want[None]).max(axis=-1)  # each point's nearest seed cusp
        assert gap.min(axis=1).max() <= TOL_SEED_POINT and gap.min(axis=0).max() <= TOL_SEED_POINT


def test_aspects_of_chains_with_crossed_singular_lines_equal_the_seed_arrangement():
    # orthogonal designs whose singular lines are crossed by the loops: the bands count (batch) against the
    # seed's exact arrangement; the last two have two turning points 3 samples apart, where count_aspects at
    # 2048 samples said 7 (it says 6 at 8192)
    from kinematics.arrangement import count_aspects as seed_aspects

    rng = np.random.default_rng(5)
    d3 = np.r_[rng.uniform(0.05, 4, 30), 2.8425121278397127, 1.9447514978734861]
    d4 = np.r_[rng.uniform(0.05, 5, 30), 4.186512667560371, 4.024320837501213]
    r2 = np.r_[rng.uniform(0.02, 3, 30), 0.042050276076112, 0.05041630877288261]
    one = np.ones(d3.size)
    b = analyse_mdh_columns(-np.pi / 2 * one, one, r2, np.pi / 2 * one, d3, 0 * one, d4, 0 * one)
    lines = d4 > d3  # d3 + cos(theta3) d4 = 0 has solutions: the singular lines of the family
    assert np.count_nonzero(lines) >= 10
    np.testing.assert_array_equal(b.aspects, seed_aspects(d3, d4, r2))

"""Exact aspect counts of chains against a periodic grid labelling, the planning labeller and the WT table."""

import numpy as np
from scipy import ndimage
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from kinematics import Design
from kinematics.chains import MDHChain, analyse_chains, chain_from_design, det_polynomial, singular_components
from kinematics.chains.aspects import count_aspects, singular_crossings
from planning.aspects import label_aspects

from tests._designs import random_design
from tests.kinematics.chains._chains import random_mdh

#: (d2, d3, d4, r2) -> aspects of the WT table (/work/shared/seed/workspace-topologies-WT1-WT9.md)
WT_ASPECTS = {(1, 0.7, 0.3, 0.2): 2, (1, 1.5, 0.7, 0.5): 2, (1, 2, 1.5, 1): 2, (1, 3, 4, 9): 6, (1, 3, 4, 3): 5,
              (1, 3, 4, 2): 5, (1, 2, 6, 1): 6, (1, 0.5, 0.8, 0.2): 4, (1, 0.5, 1.3, 0.2): 4}


def grid_aspects(chain, n):
    """Components of sign(det J) on an n x n grid of the torus (4-connected, wrapped at both seams)."""
    P = det_polynomial(chain)
    t = -np.pi + 2 * np.pi * (np.arange(n) + 0.37) / n  # offset: no grid point on a symmetry line
    S = np.sign(P(t[:, None], t[None, :]))
    labels = np.zeros((n, n), dtype=int)
    count = 0
    for s in (1, -1):
        lab, k = ndimage.label(S == s)
        labels[lab > 0] = lab[lab > 0] + count
        count += k
    a = np.concatenate([labels[0], labels[:, 0]])
    b = np.concatenate([labels[-1], labels[:, -1]])
    same = (a > 0) & (b > 0) & (np.concatenate([S[0] == S[-1], S[:, 0] == S[:, -1]]))
    graph = coo_matrix((np.ones(same.sum()), (a[same] - 1, b[same] - 1)), shape=(count, count))
    return connected_components(graph, directed=False)[0]


def test_exact_count_equals_the_grid_where_the_grid_resolves_every_aspect():
    rng = np.random.default_rng(51)
    seen = set()
    for _ in range(24):
        chain = random_mdh(rng)
        coarse, fine = grid_aspects(chain, 192), grid_aspects(chain, 384)
        if coarse == fine:  # the grid is resolved for this chain
            assert count_aspects(chain) == fine
            seen.add(fine)
    assert len(seen) >= 2  # the seeds cover more than one aspect count (2, 3 and 4 occur)


def test_orthogonal_family_matches_the_planning_labeller_and_the_wt_table():
    rng = np.random.default_rng(52)
    for domain in range(1, 6):
        for _ in range(2):
            design = random_design(rng, domain)
            assert count_aspects(chain_from_design(design)) == label_aspects(design).count
    for (d2, d3, d4, r2), claimed in WT_ASPECTS.items():
        design = Design(d2=d2, d3=d3, d4=d4, r2=r2)
        assert count_aspects(chain_from_design(design)) == claimed == label_aspects(design).count


def test_crossings_are_singular_critical_points():
    # seed-like design with the singular lines (d3 < d4): every line crosses S1 or S2 twice
    chain = chain_from_design(Design(d2=1, d3=2, d4=6, r2=1))
    X = singular_crossings(chain)
    assert len(X) == 4
    P = det_polynomial(chain)
    L3 = chain.length_scale**3
    assert np.abs(P(X[:, 0], X[:, 1])).max() <= 1e-9 * L3
    assert np.abs(P(X[:, 0], X[:, 1], d2=1)).max() <= 1e-9 * L3 and np.abs(P(X[:, 0], X[:, 1], d3=1)).max() <= 1e-9 * L3
    # a generic chain has no crossing
    assert len(singular_crossings(random_mdh(np.random.default_rng(53)))) == 0


def test_a_loop_thinner_than_the_uniform_step_next_to_a_near_line_is_found():
    # axes 2 and 3 nearly parallel (alpha3 = -179 deg): a singular loop thinner than 2 pi / 2048 in q3 lies
    # next to a near-singular line; 2048 uniform samples saw one essential loop (impossible: det(J) changes
    # sign across it, which the parity check of count_aspects catches); the samples clustered at the
    # near-line (kinematics.chains.sampled.near_line_grid) see both loops at any sample count
    chain = MDHChain(alpha=[0.0, 0.67001234, -3.12500051], d=[0.0, 1.47833314, 1.62811431],
                     r=[0.0, 0.25832541, -0.72818919], point=[1.59239115, 0.0, -0.6448268])
    assert [len(singular_components(chain, m)) for m in (256, 2048, 8192)] == [2, 2, 2]
    assert count_aspects(chain) == grid_aspects(chain, 256) == grid_aspects(chain, 1024) == 2
    assert int(analyse_chains([chain]).aspects[0]) == 2

"""Singular components, cusps and max IKS of chains, against det(J), the IK and the orthogonal family."""

import numpy as np

from kinematics.chains import CATALOGUE, analyse_chain, chain_forward, chain_from_design, chain_inverse, \
    chain_jacobian, singular_components
from kinematics.chains.polynomials import ik_coefficients, ik_polynomial_map, joint1_coordinates
from kinematics.ik_roots import trig2
from kinematics.cusps import count_cusps

from tests._designs import random_design
from tests.kinematics.chains._chains import random_mdh

TOL_DET = 1e-12  # relative to length scale^3


def test_components_are_singular_and_closed():
    rng = np.random.default_rng(31)
    for _ in range(8):
        chain = random_mdh(rng)
        for comp in singular_components(chain, 512):
            q = np.concatenate([np.zeros((len(comp.q), 1)), comp.q], axis=1)
            assert np.abs(np.linalg.det(chain_jacobian(chain, q))).max() <= TOL_DET * chain.length_scale**3
            step = np.abs(np.angle(np.exp(1j * (np.roll(comp.q, -1, axis=0) - comp.q)))).max()
            assert step < 0.5  # consecutive samples (and last to first) are neighbours: a closed curve


def test_orthogonal_family_cusps_and_max_iks_match_the_seed_counts():
    rng = np.random.default_rng(32)
    for domain in range(1, 6):
        for _ in range(2):
            design = random_design(rng, domain)
            a = analyse_chain(chain_from_design(design))
            seed = count_cusps([design.d3], [design.d4], [design.r2])
            assert len(a.cusps) == int(seed.inner[0] + seed.outer[0])
            assert a.max_iks == int(seed.max_iks[0])
            assert a.cuspidal == (domain in (2, 3, 4))


#: f, f', f'' at a cusp, relative to |f|_1 (the cusp is located by Newton's method on exact derivatives)
TOL_TRIPLE = 1e-12
#: the IK resolves a triple root to ~eps^(1/3) of the angle (the merged representative's distance)
TOL_TRIPLE_Q = 1e-4


def test_cusps_are_triple_ik_roots():
    for name in ("seed-fig2a", "orthogonal-twist-80"):
        chain = CATALOGUE[name].chain
        M = ik_polynomial_map(chain)
        cusps = analyse_chain(chain).cusps
        assert len(cusps) == 4
        for cusp in cusps:
            p = chain_forward(chain, cusp.q)
            assert np.isclose(np.hypot(p[0], p[1]), cusp.rho, atol=1e-12) and np.isclose(p[2], cusp.z, atol=1e-12)
            g1 = joint1_coordinates(chain, p)
            coef = ik_coefficients(M, np.sum(g1**2), g1[2])
            t = cusp.q[2] + chain.theta_offset[2]
            assert max(abs(trig2(coef, t, order)) for order in range(3)) <= TOL_TRIPLE * np.abs(coef).sum()
            sol = chain_inverse(chain, p)
            # ONE solution of multiplicity 3 at the cusp configuration (not 2 + 1)
            near = np.abs(np.angle(np.exp(1j * (sol.q - cusp.q)))).max(axis=-1) <= TOL_TRIPLE_Q
            assert np.count_nonzero(near) == 1 and int(sol.multiplicity[near][0]) == 3


def test_catalogue_statements_hold():
    for entry in CATALOGUE.values():
        a = analyse_chain(entry.chain)
        if entry.cuspidal is not None:
            assert a.cuspidal == entry.cuspidal, entry.name
    assert len(analyse_chain(CATALOGUE["seed-fig2a"].chain).cusps) == 4  # "four cusp points" (seed, Sec. II)
    assert len(analyse_chain(CATALOGUE["seed-fig2b"].chain).cusps) == 2  # case 3 (seed, Sec. III)
    assert analyse_chain(CATALOGUE["puma-like-offset"].chain).max_iks == 4  # "four IKS" (seed, Sec. I)

"""Singular components, cusps and max IKS of chains, against det(J), the IK and the orthogonal family."""

import numpy as np

from kinematics.chains import CATALOGUE, analyse_chain, chain_forward, chain_from_design, chain_inverse, \
    chain_jacobian, singular_components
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


def test_cusps_are_triple_ik_roots():
    for name in ("seed-fig2a", "orthogonal-twist-80"):
        chain = CATALOGUE[name].chain
        for cusp in analyse_chain(chain).cusps:
            p = chain_forward(chain, cusp.q)
            assert np.isclose(np.hypot(p[0], p[1]), cusp.rho, atol=1e-12) and np.isclose(p[2], cusp.z, atol=1e-12)
            sol = chain_inverse(chain, p)
            # three IK solutions (counted with multiplicity) cluster at the cusp configuration; the cusp is
            # located by Newton steps with a finite-difference kappa, so the cluster may be split by ~1e-3 rad
            near = np.abs(np.angle(np.exp(1j * (sol.q - cusp.q)))).max(axis=-1) <= 2e-3
            assert int(sol.multiplicity[near].sum()) == 3


def test_catalogue_statements_hold():
    for entry in CATALOGUE.values():
        a = analyse_chain(entry.chain)
        if entry.cuspidal is not None:
            assert a.cuspidal == entry.cuspidal, entry.name
    assert len(analyse_chain(CATALOGUE["seed-fig2a"].chain).cusps) == 4  # "four cusp points" (seed, Sec. II)
    assert len(analyse_chain(CATALOGUE["seed-fig2b"].chain).cusps) == 2  # case 3 (seed, Sec. III)
    assert analyse_chain(CATALOGUE["puma-like-offset"].chain).max_iks == 4  # "four IKS" (seed, Sec. I)

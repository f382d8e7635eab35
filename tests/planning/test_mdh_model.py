"""planning.mdh_model (the generic chain's planning model) against independent evaluations.

det(J) terms (60-digit DFT) vs np.linalg.det of kinematics.chains' Jacobian and vs H's float
DFT; the scalar callbacks and the CasADi expression vs the vectorised det; the Lipschitz constant
vs finite differences; the 60-digit FK vs an independent mpmath product of 4x4 MDH matrices;
exact scaling; the point just inside a cusp; the cusps analyse_chain sets aside as crossings.
"""

import math
from dataclasses import replace

import mpmath
import numpy as np
import pytest

from kinematics import Design, InvalidInputError
from kinematics.chains import (CATALOGUE, MDHChain, analyse_chain, chain_forward, chain_from_design, chain_inverse,
                               chain_jacobian, det_polynomial, to_dh, to_poe)
from kinematics.cusps import find_cusps
from kinematics.surfaces import c4
from planning.mdh_model import ChainModel
from planning.model import DesignModel, as_model

from tests.kinematics.chains._chains import random_dh, random_mdh, random_poe

#: det(J) from the terms vs float64 determinants: relative to length scale^3.
TOL_DET = 1e-12
#: The 60-digit FK vs the independent 80-digit product: relative to the length scale.
TOL_DIGITS = 1e-50


def _chains(seed: int, n: int = 4):
    rng = np.random.default_rng(seed)
    return [gen(rng) for gen in (random_mdh, random_dh, random_poe) for _ in range(n)]


@pytest.mark.parametrize("seed", [0, 1])
def test_det_terms_equal_the_determinant_of_the_jacobian(seed):
    rng = np.random.default_rng(100 + seed)
    for chain in _chains(seed):
        m = as_model(chain)
        assert isinstance(m, ChainModel)
        q = rng.uniform(-7, 7, (50, 3))
        L3 = m.chain.length_scale**3
        assert np.abs(m.det(q) - np.linalg.det(chain_jacobian(chain, q))).max() <= TOL_DET * L3
        # H's float64 DFT (kinematics.chains.polynomials), another route to the same polynomial
        assert np.abs(m.det(q) - det_polynomial(chain)(q[:, 1], q[:, 2])).max() <= TOL_DET * L3


def test_scalar_callbacks_and_casadi_expression_equal_the_vectorised_det():
    import casadi as ca

    rng = np.random.default_rng(3)
    for chain in _chains(3, 2):
        m = as_model(chain)
        q = rng.uniform(-4, 4, (20, 3))
        d = m.det(q)
        f, g = m.scalar_det(), m.scalar_det_and_gradient()
        scale = m.terms.amplitude.sum()
        h = 1e-6
        for qi, di in zip(q, d):
            v, g2, g3 = g(qi[1], qi[2])
            assert abs(f(qi[1], qi[2]) - di) <= 1e-12 * scale and abs(v - di) <= 1e-12 * scale
            fd2 = (m.det(qi + [0, h, 0]) - m.det(qi - [0, h, 0])) / (2 * h)
            fd3 = (m.det(qi + [0, 0, h]) - m.det(qi - [0, 0, h])) / (2 * h)
            assert abs(g2 - fd2) <= 1e-6 * scale and abs(g3 - fd3) <= 1e-6 * scale
        X = ca.DM(q)
        prm = ca.DM(list(m.det_parameters))
        assert np.abs(np.asarray(ca.evalf(ChainModel.casadi_det(prm, X))).ravel() - d).max() <= 1e-12 * scale


def test_jacobian_lipschitz_bounds_the_second_derivative():
    rng = np.random.default_rng(4)
    for chain in _chains(4, 3):
        m = as_model(chain)
        L = m.jacobian_lipschitz()
        q = rng.uniform(-np.pi, np.pi, (200, 3))
        h = rng.normal(size=(200, 3))
        h /= np.linalg.norm(h, axis=1, keepdims=True)
        e = 1e-5
        dJ = (chain_jacobian(chain, q + e * h) - chain_jacobian(chain, q - e * h)) / (2 * e)
        assert np.linalg.norm(dJ, ord=2, axis=(1, 2)).max() <= L * (1 + 1e-6)


def _fk_mdh_80(chain: MDHChain, q) -> list:
    """The point from 4x4 mpmath MDH matrices at 80 digits (no code shared with planning.mp_kinematics)."""
    mp = mpmath.MPContext()
    mp.dps = 80
    T = mp.matrix([[mp.mpf(float(x)) for x in row] for row in chain.base])
    for a, d, r, off, qj in zip(chain.alpha, chain.d, chain.r, chain.theta_offset, q):
        ca, sa = mp.cos(mp.mpf(float(a))), mp.sin(mp.mpf(float(a)))
        t = mp.mpf(float(qj)) + mp.mpf(float(off))
        ct, st = mp.cos(t), mp.sin(t)
        d, r = mp.mpf(float(d)), mp.mpf(float(r))
        T = T * mp.matrix([[ct, -st, 0, d], [ca * st, ca * ct, -sa, -r * sa], [sa * st, sa * ct, ca, r * ca],
                           [0, 0, 0, 1]])
    p = T * mp.matrix([[mp.mpf(float(x))] for x in chain.point] + [[1]])
    return [p[0], p[1], p[2]], mp


def test_fk_mp_matches_an_independent_80_digit_product():
    from planning.exact import fk_exact

    rng = np.random.default_rng(5)
    for chain in _chains(5, 2):
        m = as_model(chain)
        q = rng.uniform(-7, 7, 3)
        ref, mp = _fk_mdh_80(m.chain, q)
        got = fk_exact(chain, q)
        for a, b in zip(got, ref):
            assert abs(mp.mpf(a) - b) <= TOL_DIGITS * m.chain.length_scale
        assert np.allclose([float(x) for x in got], chain_forward(chain, q), rtol=0, atol=1e-12 * m.chain.length_scale)


def test_proof_jacobians_round_the_exact_jacobian():
    rng = np.random.default_rng(6)
    chain = _chains(6, 1)[0]
    m = as_model(chain)
    q = rng.uniform(-3, 3, (3, 3))
    J, J_ext = m.proof_jacobians(q)
    assert J.dtype == np.float64 and J_ext.dtype == np.longdouble
    assert np.abs(J - chain_jacobian(chain, q)).max() <= 1e-13 * m.chain.length_scale
    assert np.array_equal(J_ext.astype(float), J)


def test_normalisation_is_an_exact_power_of_two():
    chain = _chains(7, 1)[0]
    m = as_model(chain)
    norm, unit = m.normalized()
    assert math.frexp(unit)[0] == 0.5 and 0.5 <= norm.chain.length_scale < 1.0
    assert norm.normalized() == (norm, 1.0)
    big = as_model(MDHChain(alpha=m.chain.alpha, d=m.chain.d * 2.0**40, r=m.chain.r * 2.0**40,
                            theta_offset=m.chain.theta_offset, point=m.chain.point * 2.0**40))
    big_norm, big_unit = big.normalized()
    assert big_unit == unit * 2.0**40
    assert np.array_equal(big_norm.terms.amplitude, norm.terms.amplitude)
    assert np.array_equal(big_norm.terms.phase, norm.terms.phase)


def test_point_inside_a_cusp_has_three_solutions_near_it():
    chain = CATALOGUE["orthogonal-twist-80"].chain
    m = as_model(chain)
    cusps = m.cusps()
    assert cusps
    for cusp in cusps:
        for tau in (1e-2, 1e-3):
            ik = chain_inverse(chain, m.point_inside(cusp, tau))
            assert int(ik.count) == 4
            Q = ik.q[: int(ik.count)]
            dist = np.linalg.norm((Q[:, 1:] - cusp.q[1:] + np.pi) % (2 * np.pi) - np.pi, axis=1)
            assert np.sort(dist)[2] <= 10 * tau  # three of them within the cusp's neighbourhood


def test_cusps_beside_a_singular_line_are_kept():
    """Just below C4 the lens cusps sit next to crossings of S1 with the line A = 0: the model's cusps are the
    Design's; and if the analysis drops them as crossings (as analyse_chain once did), planning.hidden_cusps finds them."""
    design = Design(d3=0.7, d4=float(c4(1.0, 0.7, 0.5)) * 0.999, r2=0.5)
    expected = np.array([c.q[1:] for c in find_cusps(design, samples=512)])
    chain = chain_from_design(design)
    blind = ChainModel(chain)  # not the cached model: its analysis is replaced by one without cusps
    blind.__dict__["analysis"] = replace(analyse_chain(chain), cusps=[])
    for m in (as_model(chain), blind):
        found = np.array([c.q[1:] for c in m.cusps()])
        assert len(found) == len(expected) == 2
        for x in expected:
            assert np.min(np.linalg.norm(found - x, axis=1)) <= 1e-6
    assert len(blind.set_aside_cusps) == 2


def test_crossings_of_the_puma_like_chain_are_not_cusps():
    m = as_model(CATALOGUE["puma-like-offset"].chain)
    assert not analyse_chain(m.chain).generic
    assert m.cusps() == [] and m.set_aside_cusps == []


def test_as_model_accepts_designs_chains_and_models_only():
    d = Design(d3=2.0, d4=1.5, r2=1.0)
    assert isinstance(as_model(d), DesignModel) and as_model(as_model(d)) is as_model(d)
    chain = chain_from_design(d)
    assert as_model(to_poe(chain)).chain == as_model(to_dh(chain)).chain
    with pytest.raises(InvalidInputError):
        as_model("fig2a")


def test_grid_aspects_of_chains_equal_the_exact_count():
    """The certified grid labelling on a chain's det(J) terms vs kinematics.chains.count_aspects (no grid)."""
    from kinematics.chains import count_aspects
    from planning.aspects import label_aspects

    # accuracy-maker-noncuspidal-3r: two singular lines merge at theta3 = pi, count_aspects raises (explicitly); so
    # do the Staubli TX40 and TX90 (c2 = c3: the wrist centre reaches axis 2, their aspects are not counted)
    undefined = ("accuracy-maker-noncuspidal-3r", "staubli-tx40", "staubli-tx90")
    chains = [e.chain for e in CATALOGUE.values() if e.name not in undefined] + _chains(8, 1)
    counts = []
    for chain in chains:
        counts.append(label_aspects(chain).count)
        assert counts[-1] == count_aspects(chain)
    assert len(set(counts)) >= 3  # 2, 4 (Puma-like) and 5 (seed Fig. 2b): the check discriminates

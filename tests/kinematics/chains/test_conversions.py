"""The three chain conventions describe the same chain: FK identical, round trips exact."""

import numpy as np
import pytest

from kinematics import Design, InvalidDesignError, forward_kinematics
from kinematics.chains import MDHChain, POEChain, chain_forward, chain_from_design, to_dh, to_mdh, to_poe

from tests._designs import random_design
from tests.kinematics.chains._chains import random_dh, random_mdh, random_poe

TOL_FK = 1e-12  # relative to the length scale
TOL_PARAM = 1e-12


def _scale(chain):
    return to_mdh(chain).length_scale


@pytest.mark.parametrize("make", [random_mdh, random_dh, random_poe])
def test_every_conversion_keeps_the_forward_kinematics(make):
    rng = np.random.default_rng(11)
    for _ in range(20):
        chain = make(rng)
        q = rng.uniform(-4.0, 4.0, (50, 3))
        p = chain_forward(chain, q)
        L = _scale(chain)
        for other in (to_poe(chain), to_mdh(chain), to_dh(chain), to_mdh(to_dh(chain)), to_dh(to_mdh(chain))):
            assert np.abs(chain_forward(other, q) - p).max() <= TOL_FK * L


def test_canonical_mdh_round_trip_returns_the_parameters():
    rng = np.random.default_rng(12)
    for _ in range(30):
        chain = random_mdh(rng, canonical=True)
        while np.abs(np.sin(chain.alpha[1:])).min() < 0.1:  # r_j is ill-conditioned (1 / sin alpha) near parallel axes
            chain = random_mdh(rng, canonical=True)
        back = to_mdh(to_poe(chain))
        for name in ("alpha", "d", "r", "point"):
            assert np.abs(getattr(back, name) - getattr(chain, name)).max() <= TOL_PARAM * chain.length_scale
        assert np.abs(np.angle(np.exp(1j * (back.theta_offset - chain.theta_offset)))).max() <= TOL_PARAM
        assert np.array_equal(back.base, np.eye(4))


@pytest.mark.parametrize("make", [random_mdh, random_dh, random_poe])
def test_canonical_forms_are_fixed_points(make):
    rng = np.random.default_rng(13)
    for _ in range(10):
        chain = make(rng)
        m, dh = to_mdh(chain), to_dh(chain)
        m2, dh2 = to_mdh(to_poe(m)), to_dh(to_poe(dh))
        for a, b in ((m, m2), (dh, dh2)):
            for x, y in zip(a._key(), b._key()):
                diff = np.angle(np.exp(1j * (np.array(x) - np.array(y))))  # angles and lengths alike, small here
                assert np.abs(diff).max() <= 1e-10


def test_negative_d_converts_to_the_canonical_sign():
    chain = MDHChain(alpha=[0.3, -1.0, 0.7], d=[0.5, -1.2, -0.8], r=[0.1, 0.4, 0.3], point=[1.0, 0.2, -0.3])
    m = to_mdh(chain)
    assert m.d[1] > 0 and m.d[2] > 0 and m.r[2] == 0.0 and m.theta_offset[2] == 0.0


def test_orthogonal_design_as_a_chain_has_the_same_fk():
    rng = np.random.default_rng(14)
    for domain in range(1, 6):
        design = random_design(rng, domain)
        q = rng.uniform(-4.0, 4.0, (100, 3))
        chain = chain_from_design(design)
        assert np.abs(chain_forward(chain, q) - forward_kinematics(design, q)).max() <= 1e-15 * design.reach
        assert np.abs(chain_forward(to_poe(chain), q) - forward_kinematics(design, q)).max() <= TOL_FK * design.reach


def test_poe_matches_ik_geo_forward_kinematics_written_out():
    # p = p01 + R1 (p12 + R2 (p23 + R3 p3T)), R_j = rot(h_j, q_j) (IK-Geo fwdkin)
    h = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    P = np.array([[0.0, 0.0, 0.5], [1.0, 0.0, 0.0], [0.0, 0.0, 2.0], [0.0, 0.3, 0.0]])
    q = np.array([np.pi / 2, np.pi / 2, np.pi / 2])
    # rot(z, 90) rot(y, 90) rot(x, 90) applied by hand
    Rz = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    Ry = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    expected = P[0] + Rz @ (P[1] + Ry @ (P[2] + Rx @ P[3]))
    assert np.allclose(chain_forward(POEChain(H=h, P=P), q), expected, atol=1e-15)


@pytest.mark.parametrize("kwargs", [
    dict(alpha=[0, 0], d=[0, 1, 2], r=[0, 0, 0], point=[1, 0, 0]),
    dict(alpha=[0, 0, np.nan], d=[0, 1, 2], r=[0, 0, 0], point=[1, 0, 0]),
    dict(alpha=[0, 0, 0], d=[0, 1, 2], r=[0, 0, 0], point="x"),
    dict(alpha=[0, 0, 0], d=[0, 1, 2], r=[0, 0, 0], point=[1, 0, 0], base=np.diag([2.0, 1, 1, 1])),
])
def test_bad_mdh_parameters_are_refused(kwargs):
    with pytest.raises(InvalidDesignError):
        MDHChain(**kwargs)


def test_poe_axes_must_be_unit_vectors():
    with pytest.raises(InvalidDesignError):
        POEChain(H=np.eye(3) * 2.0, P=np.zeros((4, 3)))
    with pytest.raises(InvalidDesignError):
        POEChain(H=np.eye(3), P=np.zeros((3, 3)))

"""The two implementations of kinematics.manipulator.Manipulator agree: the orthogonal design's closed forms and
the same design as a generic chain (kinematics.chains.chain_from_design) give the same FK, Jacobian, det(J) and its
trigonometric polynomial, IK solution sets, singular set, cusps, nodes and aspects on seeded designs."""

import numpy as np
import pytest

from kinematics import Design
from kinematics.errors import InvalidDesignError, InvalidInputError
from kinematics.manipulator import (ChainManipulator, JointLimits, Manipulator, OrthogonalManipulator,
                                    as_manipulator, limits_pairs)

#: FK, Jacobian and det agree to this relative to the reach (powers of it): the same products, other order.
TOL_KIN = 1e-12
#: IK solutions of the two paths agree to this (rad): both are polished on the full FK to ~1e-15 relative.
TOL_IK = 1e-7
#: Cusp and node locations agree to this relative to the reach (both are polished roots of smooth systems).
TOL_POINT = 1e-6


def _designs(n, seed):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        d3, d4 = rng.uniform(0.3, 4.0, 2)
        r2 = rng.uniform(0.2, 3.0) * rng.choice([-1.0, 1.0])
        out.append(Design(d3=d3, d4=d4, r2=r2, d2=rng.uniform(0.5, 2.0)))
    return out


DESIGNS = _designs(12, 20261222)


def _pair(design):
    m = OrthogonalManipulator(design=design)
    return m, ChainManipulator(chain=m.as_chain())


@pytest.mark.parametrize("design", DESIGNS)
def test_fk_jacobian_det_agree(design):
    a, b = _pair(design)
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (200, 3))
    L = design.reach
    assert np.abs(a.forward(q) - b.forward(q)).max() <= TOL_KIN * L
    assert np.abs(a.jacobian(q) - b.jacobian(q)).max() <= TOL_KIN * L
    assert np.abs(a.det(q) - b.det(q)).max() <= TOL_KIN * L**3
    Pa, Pb = a.det_polynomial(), b.det_polynomial()
    assert np.abs(Pa.C - Pb.C).max() <= TOL_KIN * L**3
    assert np.abs(Pa(q[:, 1], q[:, 2]) - a.det(q)).max() <= TOL_KIN * L**3


@pytest.mark.parametrize("design", DESIGNS)
def test_ik_sets_agree(design):
    a, b = _pair(design)
    q = np.random.default_rng(2).uniform(-np.pi, np.pi, (300, 3))
    p = a.forward(q)
    sa, sb = a.inverse(p), b.inverse(p)
    assert np.array_equal(sa.count, sb.count)
    assert np.array_equal(sa.multiplicity, sb.multiplicity)
    used = sa.multiplicity > 0
    diff = np.angle(np.exp(1j * (sa.q - sb.q)))
    assert np.abs(diff[used]).max() <= TOL_IK
    # every generic point has the configuration it came from among its solutions
    assert np.all(np.min(np.abs(np.angle(np.exp(1j * (sa.q - q[:, None, :])))).max(axis=-1), axis=-1,
                         initial=np.inf, where=used) <= TOL_IK)


def _set_gap(a, b):
    """Largest distance from a point of one set of (rho, z) to the nearest of the other (both ways)."""
    A = np.array([(p.rho, p.z) for p in a]).reshape(-1, 2)
    B = np.array([(p.rho, p.z) for p in b]).reshape(-1, 2)
    if not len(A) or not len(B):
        return 0.0 if len(A) == len(B) else np.inf
    D = np.linalg.norm(A[:, None] - B[None], axis=-1)
    return max(D.min(axis=0).max(), D.min(axis=1).max())


@pytest.mark.parametrize("design", DESIGNS)
def test_cusps_nodes_aspects_agree(design):
    a, b = _pair(design)
    assert len(a.cusps()) == len(b.cusps())
    assert _set_gap(a.cusps(), b.cusps()) <= TOL_POINT * design.reach
    na, nb = a.nodes(), b.nodes()
    assert nb is not None and len(na) == len(nb)
    assert _set_gap(na, nb) <= TOL_POINT * design.reach
    assert a.aspects() == b.aspects()


@pytest.mark.parametrize("design", DESIGNS[:4])
def test_singular_set_is_singular(design):
    for m in _pair(design):
        for branch in m.singular_set(257):
            q = np.concatenate([np.zeros((len(branch.q), 1)), branch.q], axis=-1)
            assert np.abs(m.det(q)).max() <= 1e-9 * design.reach**3
            rho_z = m.forward(q)
            assert np.abs(np.hypot(rho_z[:, 0], rho_z[:, 1]) - branch.section[:, 0]).max() <= TOL_KIN * design.reach


def test_r2_zero_design_answers_as_its_chain():
    a, b = _pair(Design(d3=2.0, d4=1.5, r2=0.0))
    assert a.cusps() == [] and b.cusps() == []
    assert a.aspects() == b.aspects() and a.nodes() == b.nodes()


def test_protocol_and_factory():
    d = DESIGNS[0]
    assert isinstance(as_manipulator(d), OrthogonalManipulator)
    assert isinstance(as_manipulator(d), Manipulator) and isinstance(as_manipulator(d).as_chain(), object)
    assert isinstance(as_manipulator(OrthogonalManipulator(design=d).as_chain()), ChainManipulator)
    assert isinstance(ChainManipulator(chain=OrthogonalManipulator(design=d).as_chain()), Manipulator)
    with pytest.raises(InvalidInputError):
        as_manipulator("not a chain")


def test_descriptions_are_the_cli_ones():
    d = DESIGNS[0]
    a, b = _pair(d)
    assert a.as_dict() == d.as_dict()
    assert b.as_dict()["convention"] == "mdh"
    named = OrthogonalManipulator(design=d, name="seed", source="paper", limits=JointLimits([-1, -2, -3], [1, 2, 3]))
    assert named.as_dict() == {**d.as_dict(), "name": "seed", "source": "paper",
                               "limits": [[-1.0, 1.0], [-2.0, 2.0], [-3.0, 3.0]]}
    free = JointLimits([-1.0, -np.inf, 0.0], [1.0, np.inf, 0.5])
    assert free.as_dict() == limits_pairs(free) == [[-1.0, 1.0], None, [0.0, 0.5]]


def test_joint_limits():
    lim = JointLimits([-1.0, -np.inf, 0.0], [1.0, np.inf, 0.5])
    assert lim.contains([[0.0, 5.0, 0.25], [1.0, -9.0, 0.5], [1.0 + 1e-12, 0.0, 0.1]]).tolist() == [True, True, False]
    with pytest.raises(InvalidDesignError):
        JointLimits([1.0, 0.0, 0.0], [0.0, 1.0, 1.0])


def test_placement_moves_the_world_frame_only():
    d = DESIGNS[1]
    c, s = np.cos(0.3), np.sin(0.3)
    T = np.array([[c, -s, 0, 1.0], [s, c, 0, -2.0], [0, 0, 1, 0.5], [0, 0, 0, 1]])
    placed, plain = OrthogonalManipulator(design=d, placement=T), OrthogonalManipulator(design=d)
    chain = ChainManipulator(chain=placed.as_chain())
    q = np.random.default_rng(3).uniform(-np.pi, np.pi, (50, 3))
    assert np.abs(placed.forward(q) - chain.forward(q)).max() <= TOL_KIN * d.reach
    assert np.abs(placed.forward(q) - (plain.forward(q) @ T[:3, :3].T + T[:3, 3])).max() <= TOL_KIN * d.reach
    assert np.abs(placed.det(q) - chain.det(q)).max() <= TOL_KIN * d.reach**3
    sol = placed.inverse(placed.forward(q))
    assert np.array_equal(sol.count, plain.inverse(plain.forward(q)).count)
    norm, unit = placed.normalized()
    assert unit == d.d2 and np.abs(norm.forward(q) * unit - placed.forward(q)).max() <= TOL_KIN * d.reach


def test_placed_chain_is_described_by_its_poe_form():
    from kinematics.chains import to_poe

    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 1.0]
    m = OrthogonalManipulator(design=DESIGNS[2], placement=T)
    doc = ChainManipulator(chain=m.as_chain()).as_dict()
    assert doc["convention"] == "poe"
    assert np.allclose(doc["P"], to_poe(m.as_chain()).P)


def test_labels_are_checked():
    with pytest.raises(InvalidDesignError):
        OrthogonalManipulator(design=DESIGNS[0], name=3)
    with pytest.raises(InvalidDesignError):
        ChainManipulator(chain=OrthogonalManipulator(design=DESIGNS[0]).as_chain(), limits=[(-1, 1)] * 3)
    with pytest.raises(InvalidInputError):
        OrthogonalManipulator(design=(2.0, 1.5, 1.0))

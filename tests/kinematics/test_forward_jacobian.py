"""FK against the product of modified DH matrices; J and det(J) against finite differences."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinematics import (
    Design,
    InvalidInputError,
    det_eq1,
    det_gradient,
    det_jacobian,
    dh_transforms,
    forward_kinematics,
    half_section,
    jacobian,
    joint_positions,
)

from tests._designs import designs

TOL_FK = 1e-12  # relative to the reach
TOL_FD = 1e-7  # central differences with step 1e-5
STEP = 1e-5

joint_angles = st.tuples(*[st.floats(-10.0, 10.0)] * 3).map(np.array)


@given(designs(), joint_angles)
def test_closed_form_fk_equals_dh_product(design, q):
    T = dh_transforms(design, q)
    p = forward_kinematics(design, q)
    assert np.allclose(T[3, :3, 3], p, atol=TOL_FK * design.reach)
    assert np.allclose(joint_positions(design, q)[-1], p, atol=TOL_FK * design.reach)
    # joint axes: z1 vertical, z2 perpendicular to z1 (alpha2 = -90 deg), z3 perpendicular to z2
    assert np.allclose(T[0, :3, 2], [0, 0, 1])
    assert abs(T[0, :3, 2] @ T[1, :3, 2]) < 1e-12
    assert abs(T[1, :3, 2] @ T[2, :3, 2]) < 1e-12


@given(designs(), joint_angles)
def test_half_section_is_rho_z(design, q):
    p = forward_kinematics(design, q)
    rz = half_section(design, q)
    assert np.allclose(rz, [np.hypot(p[0], p[1]), p[2]], atol=TOL_FK * design.reach)


def _fd_jacobian(design, q):
    J = np.empty((3, 3))
    for j in range(3):
        e = np.zeros(3)
        e[j] = STEP
        J[:, j] = (forward_kinematics(design, q + e) - forward_kinematics(design, q - e)) / (2 * STEP)
    return J


@given(designs(), joint_angles)
def test_jacobian_matches_finite_differences(design, q):
    J = jacobian(design, q)
    assert np.allclose(J, _fd_jacobian(design, q), atol=TOL_FD * design.reach)


@given(designs(), joint_angles)
def test_det_is_d4_times_eq1(design, q):
    """The exact constant factor between det(J) and the paper's eq. (1) is d4."""
    fd = np.linalg.det(_fd_jacobian(design, q))
    scale = design.reach**3
    assert abs(det_jacobian(design, q) - fd) <= 1e-6 * scale
    assert np.isclose(det_jacobian(design, q), design.d4 * det_eq1(design, q[1], q[2]), atol=1e-12 * scale)
    assert np.isclose(np.linalg.det(jacobian(design, q)), det_jacobian(design, q), atol=1e-12 * scale)


@given(designs(), joint_angles)
def test_det_gradient_matches_finite_differences(design, q):
    g = det_gradient(design, q[1], q[2])
    fd = []
    for j in (1, 2):
        e = np.zeros(3)
        e[j] = STEP
        fd.append((det_jacobian(design, q + e) - det_jacobian(design, q - e)) / (2 * STEP))
    assert np.allclose(g, fd, atol=1e-6 * design.reach**3)


def test_det_independent_of_theta1(rng):
    d = Design(d3=2, d4=1.5, r2=1)
    q = rng.uniform(-np.pi, np.pi, (100, 3))
    q2 = q.copy()
    q2[:, 0] = rng.uniform(-np.pi, np.pi, 100)
    assert np.allclose(det_jacobian(d, q), det_jacobian(d, q2))


def test_batch_shapes():
    d = Design(d3=2, d4=1.5, r2=1)
    q = np.zeros((4, 5, 3))
    assert forward_kinematics(d, q).shape == (4, 5, 3)
    assert jacobian(d, q).shape == (4, 5, 3, 3)
    assert det_jacobian(d, q).shape == (4, 5)
    assert half_section(d, q).shape == (4, 5, 2)


@pytest.mark.parametrize("q", [[0.0, 1.0], [[np.nan, 0, 0]], "abc", [0, 0, np.inf]])
def test_bad_joint_arrays(q):
    with pytest.raises(InvalidInputError):
        forward_kinematics(Design(d3=2, d4=1.5, r2=1), q)

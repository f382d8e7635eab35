"""kinematics.det_form: every form of det(J) equals det_jacobian (eq. (1) times d4); the bounds hold."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import det_jacobian
from kinematics.det_form import (
    certified_step,
    det_from_trig,
    det_terms,
    gradient_constant,
    rounding_allowance,
    scalar_det,
    scalar_det_and_gradient,
    second_derivative_constant,
)
from kinematics.jacobian import det_gradient

from tests._designs import designs


@settings(max_examples=30, deadline=None)
@given(designs(), st.integers(0, 2**32 - 1))
def test_every_form_equals_det_jacobian(design, seed):
    q = np.random.default_rng(seed).uniform(-10, 10, size=(40, 3))
    want = det_jacobian(design, q)
    scale = det_terms(design)[0].sum()
    got = det_from_trig(*design.lengths, np.cos(q[:, 1]), np.cos(q[:, 2]), np.sin(q[:, 2]))
    assert np.allclose(got, want, rtol=0, atol=1e-12 * scale)
    det = scalar_det(design)
    both = scalar_det_and_gradient(design)
    grad = det_gradient(design, q[:, 1], q[:, 2])
    for k in range(len(q)):
        assert det(q[k, 1], q[k, 2]) == pytest.approx(want[k], abs=1e-12 * scale)
        value, g2, g3 = both(q[k, 1], q[k, 2])
        assert value == pytest.approx(want[k], abs=1e-12 * scale)
        assert np.allclose([g2, g3], grad[k], rtol=0, atol=1e-11 * scale)


@settings(max_examples=20, deadline=None)
@given(designs(), st.integers(0, 2**32 - 1))
def test_gradient_and_second_derivative_constants_bound_finite_differences(design, seed):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, size=(300, 3))
    h = rng.normal(size=(300, 3))
    h[:, 0] = 0.0
    h /= np.linalg.norm(h, axis=1)[:, None]
    e = 1e-4
    f0, fp, fm = (det_jacobian(design, q + s * e * h) for s in (0, 1, -1))
    slack = 1e-6 * det_terms(design)[0].sum()
    assert np.max(np.abs(fp - fm) / (2 * e)) <= gradient_constant(design) + slack
    assert np.max(np.abs(fp - 2 * f0 + fm) / e**2) <= second_derivative_constant(design) + slack


def test_casadi_expression_equals_the_numeric_form():
    import casadi as ca

    from kinematics import Design

    design = Design(d3=2.0, d4=1.5, r2=1.0)
    t2, t3, L = ca.SX.sym("t2"), ca.SX.sym("t3"), ca.SX.sym("L", 4)
    f = ca.Function("det", [t2, t3, L], [det_from_trig(L[0], L[1], L[2], L[3], ca.cos(t2), ca.cos(t3), ca.sin(t3))])
    q = np.random.default_rng(1).uniform(-4, 4, size=(20, 3))
    got = np.array([float(f(a, b, list(design.lengths))) for a, b in q[:, 1:]])
    assert np.allclose(got, det_jacobian(design, q), rtol=0, atol=1e-12)


def test_certified_step_and_allowance_scale_as_claimed():
    from kinematics import Design

    d = Design(d3=2.0, d4=1.5, r2=1.0)
    # det scales with the cube of the lengths, angles not at all
    assert second_derivative_constant(d.scaled(2.0)) == pytest.approx(8 * second_derivative_constant(d))
    assert certified_step(d, 0.05) == pytest.approx(np.sqrt(8 * 0.05 / second_derivative_constant(d)))
    assert certified_step(d.scaled(2.0), 8 * 0.05) == pytest.approx(certified_step(d, 0.05))
    assert rounding_allowance(d, 10.0) > rounding_allowance(d, 1.0) > 0


@pytest.mark.parametrize("k", [1e120, 1e-120])
def test_a_design_whose_det_leaves_float64_is_refused(k):
    from kinematics import Design, InvalidDesignError

    d = Design(d3=2.0, d4=1.5, r2=1.0).scaled(k)
    with pytest.raises(InvalidDesignError):
        det_terms(d)
    assert np.all(np.isfinite(det_terms(d.normalized())[0]))

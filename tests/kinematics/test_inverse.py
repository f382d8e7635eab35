"""Inverse kinematics: round trip, completeness, multiplicities, brute-force counts."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage
from scipy.optimize import least_squares

from kinematics import (
    Design,
    UnreachablePointError,
    det_jacobian,
    forward_kinematics,
    half_section,
    inverse_kinematics,
    solve_point,
)
from kinematics.cusps import find_cusps
from kinematics.inverse import TOL_FK
from kinematics.singularities import branch_theta3

from tests._designs import TOL_ROUND_TRIP, designs

TOL_SAME_Q = 1e-6  # rad, recovering the configuration a point came from


def _angle_diff(a, b):
    return np.abs((a - b + np.pi) % (2 * np.pi) - np.pi)


@given(designs(), st.integers(0, 2**32 - 1))
def test_round_trip_and_completeness(design, seed):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-np.pi, np.pi, (200, 3))
    q[:50, 2] = np.pi - rng.uniform(0.0, 1e-6, 50) * rng.choice([-1, 1], 50)  # theta3 near pi
    p = forward_kinematics(design, q)
    sol = inverse_kinematics(design, p)
    # every returned solution maps back to its point
    used = sol.multiplicity > 0
    err = np.linalg.norm(forward_kinematics(design, np.nan_to_num(sol.q)) - p[:, None, :], axis=-1)
    assert np.all(err[used] <= TOL_ROUND_TRIP * design.reach)
    # the configuration the point came from is among the solutions (unless nearly singular)
    regular = np.abs(det_jacobian(design, q)) > 1e-6 * design.reach**3
    dq = np.nanmin(_angle_diff(sol.q, q[:, None, :]).max(axis=-1), axis=-1)
    assert np.all(dq[regular] < TOL_SAME_Q)
    assert set(np.unique(sol.count[regular])) <= {2, 4}


def test_solutions_are_distinct_and_sorted():
    d = Design(d3=2, d4=1.5, r2=1)
    p = forward_kinematics(d, [0.3, -2.0, 0.7])
    qs = solve_point(d, p)
    assert qs.shape[1] == 3 and qs.shape[0] in (2, 4)
    assert np.all(np.diff(qs[:, 2]) > 0)


def test_unreachable_point():
    d = Design(d3=2, d4=1.5, r2=1)
    far = np.array([10.0, 0.0, 0.0])
    assert inverse_kinematics(d, far).count == 0
    with pytest.raises(UnreachablePointError, match="not reachable"):
        solve_point(d, far)


def test_double_root_on_singular_curve():
    d = Design(d3=2, d4=1.5, r2=1)
    for branch in ("S1", "S2"):
        t2 = 0.8
        q = np.array([0.1, t2, float(branch_theta3(d, t2, branch))])
        sol = inverse_kinematics(d, forward_kinematics(d, q))
        k = int(np.nanargmin(_angle_diff(sol.q, q).max(axis=-1)))
        assert sol.multiplicity[k] == 2
        assert _angle_diff(sol.q[k], q).max() < 1e-5


def test_points_on_the_boundaries_are_reachable():
    # FK of configurations on S1 and S2 lies on WS1 / WS2 up to rounding: the IK must find it
    # (a double root that rounding may split into a complex pair), with residual within TOL_FK
    rng = np.random.default_rng(11)
    for _ in range(40):
        d = Design(d3=rng.uniform(0.05, 5), d4=rng.uniform(0.05, 6), r2=rng.uniform(0.02, 3) * rng.choice([-1, 1]))
        t2 = rng.uniform(-np.pi, np.pi, 100)
        for branch in ("S1", "S2"):
            q = np.stack([rng.uniform(-np.pi, np.pi, 100), t2, branch_theta3(d, t2, branch)], axis=-1)
            p = forward_kinematics(d, q)
            sol = inverse_kinematics(d, p)
            assert np.all(sol.count >= 1), (d, branch, q[sol.count == 0])
            used = sol.multiplicity > 0
            res = np.linalg.norm(forward_kinematics(d, np.nan_to_num(sol.q)) - p[:, None, :], axis=-1)
            assert np.all(res[used] <= TOL_FK * d.reach)


def test_triple_root_at_cusp():
    d = Design(d3=2, d4=1.5, r2=1)
    for cusp in find_cusps(d):
        sol = inverse_kinematics(d, forward_kinematics(d, cusp.q))
        assert 3 in sol.multiplicity.tolist(), sol.multiplicity


def test_far_points_do_not_spoil_the_batch():
    d = Design(d3=2, d4=1.5, r2=1)
    sol = inverse_kinematics(d, [[2.5, 0.3, 0.1], [1e4, 0.0, 0.0], [1e12, 5.0, -3.0]])
    assert sol.count.tolist()[1:] == [0, 0] and sol.count[0] in (2, 4)


def test_continuum_on_joint_axes():
    d = Design(d3=2, d4=1.5, r2=1)
    # on the axis of joint 1 (u = v = 0: s3 = -r2 / d4, c2 = -d2 / A): theta1 is free
    t3 = float(np.arcsin(-1.0 / 1.5))
    t2 = float(np.arccos(-1.0 / (2.0 + np.cos(t3) * 1.5)))
    on_axis = forward_kinematics(d, [0.0, t2, t3])
    assert np.hypot(on_axis[0], on_axis[1]) < 1e-12
    sol = inverse_kinematics(d, on_axis)
    assert sol.continuum and sol.count >= 1
    res = np.linalg.norm(forward_kinematics(d, sol.q[: int(sol.count)]) - on_axis, axis=-1)
    assert np.all(res <= TOL_FK * d.reach)
    # an unreachable point of the axis has no solution at all, hence no continuum
    far = inverse_kinematics(d, [0.0, 0.0, 0.5])
    assert far.count == 0 and not far.continuum
    # d3 <= d4: on the axis of joint 2 (A = 0), theta2 is free
    d2 = Design(d3=3, d4=4, r2=3)
    q = np.array([0.0, 0.7, np.arccos(-3 / 4)])
    sol = inverse_kinematics(d2, forward_kinematics(d2, q))
    assert sol.continuum


def brute_force_count(design, target, n=600):
    """Number of distinct preimages of target = (rho, z), by brute force.

    Every local minimum of |(rho, z)(theta2, theta3) - target| on an n x n grid
    of the torus seeds a least-squares solve (scipy); the distinct converged
    configurations with zero residual are counted.
    """
    t = np.linspace(-np.pi, np.pi, n, endpoint=False)
    T2, T3 = np.meshgrid(t, t, indexing="ij")
    rz = half_section(design, np.stack([np.zeros_like(T2), T2, T3], axis=-1))
    dist = np.linalg.norm(rz - target, axis=-1)
    is_min = dist == ndimage.minimum_filter(dist, size=3, mode="wrap")
    found = []
    for a, b in zip(*np.nonzero(is_min)):
        fun = lambda x: half_section(design, [0.0, x[0], x[1]]) - target  # noqa: E731
        sol = least_squares(fun, [t[a], t[b]], xtol=1e-15, ftol=1e-15, gtol=1e-15)
        if np.linalg.norm(sol.fun) < 1e-9 * design.reach:
            x = (sol.x + np.pi) % (2 * np.pi) - np.pi
            if all(np.abs((x - y + np.pi) % (2 * np.pi) - np.pi).max() > 1e-6 for y in found):
                found.append(x)
    return len(found)


@pytest.mark.parametrize("design", [Design(d3=2, d4=1.5, r2=1), Design(d3=3, d4=4, r2=3), Design(d3=0.5, d4=0.3, r2=1), Design(d3=0.4, d4=3, r2=1)])
def test_iks_count_matches_brute_force(design, rng):
    grid = rng.uniform(-np.pi, np.pi, (4000, 3))
    det_max = np.abs(det_jacobian(design, grid)).max()
    counts = []
    for q in rng.uniform(-np.pi, np.pi, (200, 3)):
        sol = inverse_kinematics(design, forward_kinematics(design, q))
        qs = sol.q[: sol.count]
        # well-separated generic points only (clean preimage blobs)
        if np.min(np.abs(det_jacobian(design, qs))) < 0.1 * det_max:
            continue
        assert brute_force_count(design, half_section(design, qs[0])) == sol.count
        counts.append(int(sol.count))
        if len(counts) == 6:
            break
    assert len(counts) == 6


@settings(max_examples=300, deadline=None)
@given(st.floats(min_value=5e-324, max_value=1.7e308), st.floats(min_value=5e-324, max_value=1.7e308),
       st.floats(min_value=5e-324, max_value=1.7e308), st.floats(allow_nan=False, allow_infinity=False),
       st.lists(st.floats(allow_nan=False, allow_infinity=False), min_size=3, max_size=3))
def test_any_finite_design_and_point_give_solutions_or_a_toolkit_error(d2, d3, d4, r2, point):
    """Whatever the magnitudes: a result (no warning) or a CuspidalError, never an overflow or a numpy error."""
    import warnings

    from kinematics.errors import CuspidalError

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            ik = inverse_kinematics(Design(d2=d2, d3=d3, d4=d4, r2=r2), point)
        except CuspidalError:
            return
    assert int(ik.count) in (0, 1, 2, 3, 4)

"""Certification: the trigonometric bound, segment proofs, rejection of hidden crossings, endpoint checks."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import Design, InvalidInputError, det_jacobian, forward_kinematics, jacobian, solve_point
from kinematics.singularities import branch_theta3
from planning.exact import snap
from kinematics.det_form import certified_step, derivative_bound, det_terms
from planning.certify import certify_path, certify_segments
from planning.endpoints import end_radius, jacobian_lipschitz

from tests._designs import designs

FIG2A = Design(d3=2.0, d4=1.5, r2=1.0)


@settings(max_examples=40, deadline=None)
@given(designs(), st.integers(0, 2**32 - 1))
def test_trigonometric_form_equals_det(design, seed):
    q = np.random.default_rng(seed).uniform(-10, 10, size=(50, 3))
    amp, freq, phase = det_terms(design)
    assert np.all(amp >= 0) and freq.shape == (8, 2)
    rebuilt = (amp * np.cos(q[:, 1:] @ freq.T - phase)).sum(axis=1)
    scale = amp.sum()
    assert np.allclose(rebuilt, det_jacobian(design, q), rtol=0, atol=1e-12 * scale)


@settings(max_examples=40, deadline=None)
@given(designs(), st.integers(0, 2**32 - 1))
def test_derivative_bounds_hold_along_segments(design, seed):
    rng = np.random.default_rng(seed)
    a = rng.uniform(-4, 4, 3)
    delta = rng.normal(size=3) * rng.choice([0.01, 0.3, 2.0])
    t = np.linspace(0, 1, 4001)
    f = det_jacobian(design, a + t[:, None] * delta)
    h = t[1] - t[0]
    d1 = np.abs(np.gradient(f, h))
    d2 = np.abs(np.diff(f, 2)) / h**2
    tol = 1e-6 * det_terms(design)[0].sum() * (1 + np.abs(delta).sum()) ** 2
    assert d1.max() <= derivative_bound(design, delta, 1) + tol
    assert d2.max() <= derivative_bound(design, delta, 2) + tol


@settings(max_examples=40, deadline=None)
@given(designs(), st.integers(0, 2**32 - 1))
def test_certified_segments_are_sign_definite(design, seed):
    """Soundness: wherever the certifier says 'certified', dense sampling never sees another sign."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-np.pi, np.pi, (40, 3))
    b = a + rng.normal(size=(40, 3)) * 0.4
    s = np.sign(det_jacobian(design, a))
    s[s == 0] = 1
    cert = certify_segments(design, a, b, s)
    t = np.linspace(0, 1, 801)
    for i in np.flatnonzero(cert.certified):
        sd = s[i] * det_jacobian(design, a[i] + t[:, None] * (b[i] - a[i]))
        assert sd.min() > 0
        assert sd.min() >= cert.lower_bound[i] - 1e-12
    # completeness for visible crossings: where dense sampling sees the other sign, bisection must find it
    for i in range(len(a)):
        sd = s[i] * det_jacobian(design, a[i] + t[:, None] * (b[i] - a[i]))
        if sd.min() < -1e-9 * det_terms(design)[0].sum():
            assert cert.crossing[i] and not cert.certified[i]


def test_a_segment_whose_ends_straddle_det_zero_is_a_crossing():
    """Ends of opposite signs: whatever sign is claimed, the segment is refused as a proven crossing."""
    rng = np.random.default_rng(11)
    a = rng.uniform(-np.pi, np.pi, (400, 3))
    b = a + rng.normal(size=(400, 3)) * 0.3
    da, db = det_jacobian(FIG2A, a), det_jacobian(FIG2A, b)
    straddle = np.sign(da) * np.sign(db) < 0
    assert straddle.sum() > 20
    for s in (1, -1):
        cert = certify_segments(FIG2A, a[straddle], b[straddle], s)
        assert np.all(cert.crossing) and not np.any(cert.certified)
        assert np.all(cert.lower_bound == -np.inf)


def _band_crossing_path():
    """Both waypoints in the band (psi - pi, psi) below S2, the straight segment goes up through S2,
    the band (psi, psi + pi) of the other sign and S1 (theta3 = psi + pi) back into the first band."""
    t2 = 0.3
    psi = float(branch_theta3(FIG2A, t2, "S2"))
    return np.array([[0.0, t2, psi - 0.2], [0.0, t2, psi + np.pi + 0.2]])


def test_rejects_crossing_between_valid_waypoints():
    path = _band_crossing_path()
    d = det_jacobian(FIG2A, path)
    assert np.sign(d[0]) == np.sign(d[1]) != 0  # every waypoint is valid, with one sign
    cert = certify_path(FIG2A, path)
    assert not cert.certified
    assert cert.crossing_segments == [0]
    assert "changes sign" in cert.reason


def test_rejects_a_thin_sliver_that_sampling_misses():
    """A horizontal segment just below the maximum of S2 crosses it twice within 0.03 rad; a sampler
    with 11 evenly spaced points sees one sign everywhere, the certifier does not certify."""
    psi0 = float(branch_theta3(FIG2A, 0.0, "S2"))  # S2 has a horizontal tangent at theta2 = 0
    t3 = psi0 - 2e-5
    path = np.array([[0.0, -1.05, t3], [0.0, 0.95, t3]])
    t = np.linspace(0, 1, 11)
    samples = det_jacobian(FIG2A, path[0] + t[:, None] * (path[1] - path[0]))
    assert np.all(np.sign(samples) == np.sign(samples[0]))
    zero_set = det_jacobian(FIG2A, np.array([[0.0, 0.0, t3], [0.0, 0.01, t3], [0.0, -0.01, t3]]))
    assert np.sign(zero_set[0]) != np.sign(samples[0])  # the sliver is really there
    cert = certify_path(FIG2A, path)
    assert not cert.certified
    assert cert.crossing_segments == [0]


def _posture_pair():
    point = np.array([2.51853, 0.0, 1.70936])
    Q = solve_point(FIG2A, point)
    d = det_jacobian(FIG2A, Q)
    i, j = [k for k in range(len(Q)) if d[k] > 0][:2]
    return point, Q[i], Q[j]


def test_accepts_an_optimised_witness_and_checks_the_ends():
    from planning.optimize import optimize_path
    from planning.search import search_path

    point, a, b = _posture_pair()
    r = search_path(FIG2A, a, b, margin=0.1, seed=1)
    assert r.success
    o = optimize_path(FIG2A, r.path)
    cert = certify_path(FIG2A, o.path, point=point, max_step=0.1)
    assert cert.certified, cert.reason
    assert cert.endpoints_ok and cert.distinct and cert.same_point and cert.point_ok and cert.sign == 1
    assert 0 < cert.min_abs_det_lower_bound <= cert.min_abs_det_sampled
    # same path, wrong claims
    assert not certify_path(FIG2A, o.path, sign=-1).certified
    assert not certify_path(FIG2A, o.path, point=point + 0.01).certified
    assert not certify_path(FIG2A, o.path, max_step=0.01).certified
    # a closed loop is not a posture change; nor are two ends at different points
    loop = np.vstack([o.path, o.path[::-1][1:]])
    c_loop = certify_path(FIG2A, loop)
    assert not c_loop.certified and not c_loop.distinct
    c_half = certify_path(FIG2A, o.path[: len(o.path) // 2])
    assert not c_half.certified and not c_half.same_point
    # 2 pi shifts of an end are the same configuration: still certified
    shifted = o.path + np.array([2 * np.pi, -2 * np.pi, 4 * np.pi])
    assert certify_path(FIG2A, shifted, point=point).certified


def test_certified_step_needs_no_bisection():
    eps = 0.05
    h = certified_step(FIG2A, eps)
    rng = np.random.default_rng(3)
    a = rng.uniform(-np.pi, np.pi, (400, 3))
    u = rng.normal(size=(400, 3))
    u[:, 0] = 0
    b = a + 0.99 * h * u / np.linalg.norm(u, axis=1, keepdims=True)
    s = np.sign(det_jacobian(FIG2A, a))
    ok = (s * det_jacobian(FIG2A, a) >= eps) & (s * det_jacobian(FIG2A, b) >= eps)
    cert = certify_segments(FIG2A, a[ok], b[ok], s[ok])
    assert ok.sum() > 100
    assert np.all(cert.certified) and np.all(cert.intervals == 1)


@pytest.mark.parametrize("bad", [[[0, 0, 0]], [[0, 0], [1, 1]], [[0, 0, np.nan], [0, 1, 1]], "abc", None])
def test_bad_paths(bad):
    with pytest.raises(InvalidInputError):
        certify_path(FIG2A, bad)


def test_bad_arguments():
    path = np.zeros((2, 3))
    for kwargs in (dict(sign=2), dict(point=[1, 2]), dict(point="xyz"), dict(max_step=float("nan")),
                   dict(max_step=-1.0)):
        with pytest.raises(InvalidInputError):
            certify_path(FIG2A, path, **kwargs)
    with pytest.raises(InvalidInputError):
        certify_path(None, path)
    with pytest.raises(InvalidInputError):
        certify_segments(FIG2A, np.zeros((2, 3)), np.zeros((3, 3)), 1)
    for kwargs in (dict(max_depth=-1), dict(max_depth=2.5), dict(max_work=0)):
        with pytest.raises(InvalidInputError):
            certify_segments(FIG2A, np.zeros((1, 3)), np.ones((1, 3)), 1, **kwargs)


def test_rejects_one_solution_moved_along_the_null_direction():
    # near det = 0 a configuration moved 3e-6 rad along the null vector of J reaches the same
    # point to 2e-11 (within the same-point tolerance) and det keeps its sign: it is not a
    # second IK solution, and the Newton-Kantorovich radius of the moved end says so
    q0 = np.array([0.3, -2.3985602956058827, 1.0])
    v = np.linalg.svd(jacobian(FIG2A, q0))[2][-1]
    path = np.stack([q0, q0 + 3e-6 * v / np.max(np.abs(v))])
    gap = np.linalg.norm(np.diff(forward_kinematics(FIG2A, path), axis=0))
    assert gap < 1e-9 * FIG2A.reach and abs(det_jacobian(FIG2A, q0)) < 1e-4
    cert = certify_path(FIG2A, path)
    assert not cert.certified and not cert.distinct and cert.same_point
    assert "not proven to be two distinct IK solutions" in cert.reason


@settings(max_examples=30, deadline=None)
@given(designs(), st.integers(0, 2**32 - 1))
def test_jacobian_lipschitz_bounds_the_second_derivative(design, seed):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-4, 4, size=(200, 3))
    h = rng.normal(size=(200, 3))
    h /= np.linalg.norm(h, axis=1)[:, None]
    e = 1e-5
    second = (jacobian(design, q + e * h) - jacobian(design, q - e * h)) / (2 * e)  # D2 FK[h, .]
    assert np.linalg.norm(second, ord=2, axis=(1, 2)).max() <= jacobian_lipschitz(design) * (1 + 1e-6)


def test_end_radius_is_small_for_ik_solutions_and_infinite_near_singular_ones():
    Q = solve_point(FIG2A, np.array([2.5, 0.3, 0.1]))
    assert end_radius(FIG2A, Q[0], Q[0]) < 1e-30  # the reference solves its own point exactly
    r = end_radius(FIG2A, Q, Q[0])
    assert np.all(r < 1e-12)
    g = snap(FIG2A, Q[1], Q[0])  # snapped onto the exact point of Q[0]: eta ~ the rounding of g
    assert end_radius(FIG2A, g, Q[0]) < 1e-14
    q = np.array([0.0, 0.8, float(branch_theta3(FIG2A, 0.8, "S1"))])  # on S1: J singular
    assert np.isinf(end_radius(FIG2A, q + [0.0, 0.0, 1e-9], q))

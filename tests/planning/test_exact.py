"""planning.exact against an independent mpmath evaluation: the product of modified-DH 4x4 transforms.

The reference builds the Khalil-Kleinfinger table of kinematics.design (alpha = 0, -90, +90, 0 deg)
as mpmath matrices at 80 digits, with alpha = +-pi/2 taken exactly (cos 0, sin +-1), and multiplies
them: no code shared with exact.py's closed form.
"""

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import Design, det_jacobian, forward_kinematics, jacobian, solve_point
from planning.exact import fk_exact, residual_exact, snap

from tests._designs import designs

FIG2A = Design(d3=2.0, d4=1.5, r2=1.0)
#: fk_exact promises 1e-50 relative to the lengths; the check asks for 50 digits.
TOL_DIGITS = 1e-50


def _mdh(mp, ca, sa, d, theta, r):
    ct, st = mp.cos(theta), mp.sin(theta)
    return mp.matrix([[ct, -st, 0, d], [ca * st, ca * ct, -sa, -r * sa], [sa * st, sa * ct, ca, r * ca], [0, 0, 0, 1]])


def fk_dh(design, q):
    """Operation point from the product of modified-DH transforms, 80-digit mpmath (an independent path)."""
    mp = mpmath.MPContext()
    mp.dps = 80
    d2, d3, d4, r2 = (mp.mpf(float(x)) for x in design.lengths)
    t1, t2, t3 = (mp.mpf(float(x)) for x in q)
    T = (_mdh(mp, 1, 0, 0, t1, 0) * _mdh(mp, 0, -1, d2, t2, r2) * _mdh(mp, 0, 1, d3, t3, 0)
         * _mdh(mp, 1, 0, d4, 0, 0))
    return [T[0, 3], T[1, 3], T[2, 3]], mp


@settings(max_examples=25, deadline=None)
@given(designs(), st.integers(0, 2**32 - 1))
def test_fk_exact_matches_the_dh_product_to_50_digits(design, seed):
    q = np.random.default_rng(seed).uniform(-7, 7, 3)
    ref, mp = fk_dh(design, q)
    got = fk_exact(design, q)
    size = sum(abs(x) for x in design.lengths)
    for a, b in zip(got, ref):
        assert abs(mp.mpf(a) - b) <= TOL_DIGITS * size
    # and float64 FK agrees to rounding (a sanity check of the reference itself)
    assert np.allclose([float(x) for x in ref], forward_kinematics(design, q), rtol=0, atol=1e-13 * size)


def test_residual_exact_matches_the_independent_residual():
    rng = np.random.default_rng(5)
    q, r = rng.uniform(-np.pi, np.pi, (2, 3))
    # a tiny offset: float64 FK cannot resolve this residual, 50 digits can
    q2 = q + np.array([3e-14, -1e-14, 2e-14])
    for a, b in ((q, r), (q2, q)):
        ref_a, mp = fk_dh(FIG2A, a)
        ref_b, _ = fk_dh(FIG2A, b)
        want = np.array([float(x - y) for x, y in zip(ref_a, ref_b)])
        got = residual_exact(FIG2A, a, b)
        assert np.allclose(got, want, rtol=1e-15, atol=1e-45)
    assert np.linalg.norm(residual_exact(FIG2A, q2, q)) > 0
    assert residual_exact(FIG2A, np.stack([q, q2]), q).shape == (2, 3)


def test_snap_lands_on_the_exact_point_of_the_reference():
    point = np.array([2.51853, 0.0, 1.70936])
    Q = solve_point(FIG2A, point)
    a, b = Q[0], Q[1]
    g = snap(FIG2A, b, a)
    assert np.max(np.abs(g - b)) < 1e-12  # still the same solution
    ref_a, _ = fk_dh(FIG2A, a)
    ref_g, _ = fk_dh(FIG2A, g)
    gap_snapped = max(abs(x - y) for x, y in zip(ref_a, ref_g))
    ref_b, _ = fk_dh(FIG2A, b)
    gap_before = max(abs(x - y) for x, y in zip(ref_a, ref_b))
    # the best float64 configuration: its residual is the float64 rounding of g times |J| at most
    bound = 4 * np.finfo(float).eps * np.abs(g).max() * np.linalg.norm(jacobian(FIG2A, g), 2)
    assert float(gap_snapped) <= bound
    assert gap_snapped <= gap_before


def test_snap_near_a_singularity_reduces_the_weak_residual():
    """Next to det = 0 the weak direction needs the exact residual; snap must still not move the solution."""
    q0 = np.array([0.3, -2.3985602956058827, 1.0])
    assert abs(det_jacobian(FIG2A, q0)) < 1e-4
    q = q0 + 1e-9
    g = snap(FIG2A, q, q0)
    ref0, _ = fk_dh(FIG2A, q0)
    refg, _ = fk_dh(FIG2A, g)
    refq, _ = fk_dh(FIG2A, q)
    assert max(abs(x - y) for x, y in zip(ref0, refg)) < max(abs(x - y) for x, y in zip(ref0, refq))


@pytest.mark.parametrize("q", [[0.0, 0.0, 0.0], [np.pi, -np.pi / 2, 3.0], [1e3, -2e3, 5e2]])
def test_fk_exact_at_special_and_large_angles(q):
    ref, mp = fk_dh(FIG2A, q)
    assert all(abs(mp.mpf(a) - b) <= TOL_DIGITS * 5.5 for a, b in zip(fk_exact(FIG2A, q), ref))

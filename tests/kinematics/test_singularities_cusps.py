"""Singular curves and numeric cusp detection, checked against independent identities."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kinematics import (Design, DegenerateDesignError, InvalidInputError, det_jacobian, forward_kinematics,
                        inverse_kinematics)
from kinematics.curve_roots import theta2_grid as _grid
from kinematics.cusps import _kappa_f2, count_cusps, find_cusps, kappa
from kinematics.ik_roots import trig2 as _f
from kinematics.inverse import ik_coefficients
from kinematics.singularities import branch_theta3, singular_curves
from kinematics.surfaces import c1, c2

from tests._designs import designs

TOL_DET = 1e-12  # relative to reach^3


@given(designs())
def test_curves_are_singular(design):
    sc = singular_curves(design, n=257)
    for name in ("S1", "S2"):
        t2, t3 = sc.joint[name].T
        q = np.stack([np.zeros_like(t2), t2, t3], axis=-1)
        assert np.abs(det_jacobian(design, q)).max() <= TOL_DET * design.reach**3
        ends = sc.joint[name][-1] - sc.joint[name][0]
        assert np.allclose((ends + np.pi) % (2 * np.pi) - np.pi, 0.0, atol=1e-12)  # closed curve
    for t3 in sc.line_theta3:
        q = np.array([0.0, 0.4, t3])
        assert abs(det_jacobian(design, q)) <= TOL_DET * design.reach**3


@given(designs())
def test_external_boundary_holds_the_farthest_point(design):
    sc = singular_curves(design, n=1025)
    r_ws2 = np.hypot(*sc.section["WS2"].T).max()
    assert np.isclose(r_ws2, design.reach, rtol=1e-9)
    assert np.hypot(*sc.section["WS1"].T).max() < r_ws2


def test_singular_lines_exist_only_when_d3_le_d4():
    assert singular_curves(Design(d3=2, d4=1.5, r2=1)).line_theta3.size == 0
    sc = singular_curves(Design(d3=3, d4=4, r2=3))
    assert np.allclose(sc.line_theta3, [-np.arccos(-0.75), np.arccos(-0.75)])
    assert np.allclose(sc.line_points[:, 1], 0.0)


def test_degenerate_r2_zero():
    with pytest.raises(DegenerateDesignError, match="r2 = 0"):
        branch_theta3(Design(d3=2, d4=1.5, r2=0), 0.3, "S1")
    with pytest.raises(DegenerateDesignError):
        find_cusps(Design(d3=2, d4=1.5, r2=0))


@pytest.mark.parametrize("design, inner, outer", [(Design(d3=2, d4=1.5, r2=1), 4, 0), (Design(d3=3, d4=4, r2=3), 2, 0)])
def test_paper_examples(design, inner, outer):
    """Fig. 2a: four cusps on the internal boundary; Fig. 2b: two."""
    cusps = find_cusps(design)
    assert sum(c.boundary == "WS1" for c in cusps) == inner
    assert sum(c.boundary == "WS2" for c in cusps) == outer
    n = count_cusps([design.d3], [design.d4], [design.r2])
    assert (n.inner[0], n.outer[0], n.max_iks[0]) == (inner, outer, 4)


@given(designs())
def test_kappa_is_n2_f2_over_8d4(design):
    """The division-free cusp function equals N^2 f''/(8 d4), f'' taken from (c3, s3) directly."""
    nd = design.normalized()
    d3, d4, r2 = np.array([nd.d3]), np.array([nd.d4]), np.array([nd.r2])
    c2 = np.cos(_grid(d3, r2, 64))
    N2 = (1 + c2 * d3) ** 2 + (c2 * r2) ** 2
    for sigma in (-1.0, 1.0):
        k = kappa(c2, d3, d4, r2, sigma)
        assert np.allclose(k, N2 * _kappa_f2(c2, d3, d4, r2, sigma) / 2, atol=1e-12 * np.abs(k).max())


@given(designs())
def test_every_cusp_is_a_triple_root(design):
    """At each detected cusp, f, f' and f'' vanish at the cusp's theta3 (three equal IK solutions)."""
    for cusp in find_cusps(design, samples=512):
        p = forward_kinematics(design, cusp.q)
        c = ik_coefficients(design, p @ p, p[2])
        size = np.abs(c).sum()
        for order in (0, 1, 2):
            assert abs(_f(c, cusp.q[2], order)) <= 1e-8 * size


@given(designs())
def test_cusps_come_in_mirror_pairs_and_counts_agree(design):
    cusps = find_cusps(design, samples=512)
    z = sorted(round(c.z, 6) for c in cusps)
    assert z == sorted(-v for v in z)
    nd = design.normalized()
    n = count_cusps([nd.d3], [nd.d4], [nd.r2])
    assert n.inner[0] == sum(c.boundary == "WS1" for c in cusps)
    assert n.outer[0] == sum(c.boundary == "WS2" for c in cusps)


def test_corner_at_rho_zero_is_not_a_cusp():
    """WS2 of Fig. 2a passes through the axis rho = 0 (P on axis 1: s3 = -r2/d4, c2 = -d2/A).

    The half-section shows a corner there (the polyline turns back), which a
    detector looking for reversals of the drawn curve would take for a cusp;
    the paper (and this detector) give WS2 no cusp.
    """
    d = Design(d3=2, d4=1.5, r2=1)
    sc = singular_curves(d, n=20001)
    rho = sc.section["WS2"][:, 0]
    k = int(np.argmin(rho))
    assert rho[k] < 1e-3 * d.reach  # the curve does reach the axis
    v_in = sc.section["WS2"][k] - sc.section["WS2"][k - 5]
    v_out = sc.section["WS2"][k + 5] - sc.section["WS2"][k]
    assert v_in[0] * v_out[0] < 0  # the drawn curve turns back at the axis
    cusps = find_cusps(d)
    assert [c.boundary for c in cusps] == ["WS1"] * 4
    assert min(c.rho for c in cusps) > 0.1


@pytest.mark.parametrize("rel", [1e-3, 1e-5])
@pytest.mark.parametrize("d3, r2", [(2.0, 1.0), (0.6, 0.5), (3.5, 2.0), (1.2, 0.05)])
def test_close_cusps_just_above_c1(d3, r2, rel):
    """Just above C1 the four cusps are very close in pairs; they are all found."""
    C1 = float(c1(1.0, d3, r2))
    above = count_cusps([d3], [C1 * (1 + rel)], [r2], samples=64)
    below = count_cusps([d3], [C1 * (1 - rel)], [r2], samples=64)
    assert (above.inner[0], above.outer[0]) == (4, 0)
    assert (below.inner[0], below.outer[0], below.max_iks[0]) == (0, 0, 2)
    cusps = find_cusps(Design(d3=d3, d4=C1 * (1 + rel), r2=r2))
    assert len(cusps) == 4
    gaps = [np.hypot(a.rho - b.rho, a.z - b.z) for a in cusps for b in cusps if a is not b]
    assert min(gaps) < 0.1  # they really are close together


def test_cusps_vanish_across_c2():
    d3, r2 = 2.0, 1.0
    C2 = float(c2(1.0, d3, r2))
    assert count_cusps([d3], [C2 * 0.999], [r2]).inner[0] == 4
    assert count_cusps([d3], [C2 * 1.001], [r2]).inner[0] == 2


def test_counts_do_not_depend_on_sampling(rng):
    n = 3000
    d3, d4, r2 = rng.uniform(0.05, 5, n), rng.uniform(0.05, 6, n), rng.uniform(0.01, 3, n)
    a = count_cusps(d3, d4, r2, samples=48)
    b = count_cusps(d3, d4, r2, samples=1024)
    assert np.array_equal(a.inner, b.inner)
    assert np.array_equal(a.outer, b.outer)
    assert np.array_equal(a.max_iks, b.max_iks)


@pytest.mark.parametrize("design", [Design(d3=2, d4=1.5, r2=1), Design(d3=3, d4=4, r2=3), Design(d3=0.5, d4=0.1, r2=1), Design(d3=0.4, d4=3.0, r2=1)])
def test_max_iks_matches_brute_force_sampling(design, rng):
    """Sampling configurations and counting the IK solutions of their points finds the same maximum."""
    q = rng.uniform(-np.pi, np.pi, (20000, 3))
    sampled = inverse_kinematics(design, forward_kinematics(design, q)).count.max()
    nd = design.normalized()
    assert count_cusps([nd.d3], [nd.d4], [nd.r2]).max_iks[0] == sampled


# -- density of the polylines (tiny r2, d3 near d2) ----------------------------------------


@st.composite
def near_degenerate_designs(draw) -> Design:
    """Designs with |r2| / d2 down to 1e-6 (log-uniform), d3 / d2 anywhere or within 1e-12..1e-1 of 1."""
    d2 = draw(st.floats(0.2, 5.0))
    if draw(st.booleans()):
        d3 = draw(st.floats(0.05, 5.0))
    else:
        d3 = 1.0 + draw(st.sampled_from([-1.0, 1.0])) * 10.0 ** draw(st.floats(-12.0, -1.0))
    d4 = draw(st.floats(0.05, 6.0))
    r2 = 10.0 ** draw(st.floats(-6.0, 0.5)) * draw(st.sampled_from([-1.0, 1.0]))
    return Design(d3=d3 * d2, d4=d4 * d2, r2=r2 * d2, d2=d2)


#: Relative slack on the documented step bounds (rounding of theta2, see singular_curves).
_STEP_SLACK = 1e-3
TINY_R2 = [Design(d3=2, d4=1.5, r2=0.01), Design(d3=2, d4=1.5, r2=0.001), Design(d3=2, d4=1.5, r2=1e-6), Design(d3=1, d4=1.5, r2=1e-6),
           Design(d3=1 + 1e-9, d4=0.5, r2=-1e-6), Design(d3=0.999, d4=1.5, r2=1e-6), Design(d3=5, d4=6, r2=2e-7, d2=0.2)]


def _wrapped_steps(joint):
    d = np.diff(joint, axis=0)
    d[:, 1] = (d[:, 1] + np.pi) % (2 * np.pi) - np.pi
    return d


def _check_density(design, n):
    sc = singular_curves(design, n=n)
    bound = 4 * np.pi / (n - 1) * (1 + _STEP_SLACK)
    for name in ("S1", "S2"):
        joint, section = sc.joint[name], sc.section["W" + name]
        assert joint.shape == (n, 2) and section.shape == (n, 2)
        d = _wrapped_steps(joint)
        assert np.all(d[:, 0] > 0)  # theta2 strictly increasing
        assert (joint[0, 0], joint[-1, 0]) == (-np.pi, np.pi)
        assert np.abs(d).sum(axis=1).max() <= bound  # L1, hence also Euclidean, joint-space step
        assert np.hypot(*np.diff(section, axis=0).T).max() <= bound * design.reach
        assert np.allclose(section[0], section[-1], rtol=0, atol=1e-12 * design.reach)  # closed image
    assert np.array_equal(sc.joint["S1"][:, 0], sc.joint["S2"][:, 0])


@given(near_degenerate_designs(), st.sampled_from([16, 17, 256, 257, 2049]))
def test_polyline_steps_are_bounded(design, n):
    _check_density(design, n)


@pytest.mark.parametrize("design", TINY_R2)
@pytest.mark.parametrize("n", [16, 1025, 2049, 20001])
def test_polyline_steps_are_bounded_for_tiny_r2(design, n):
    _check_density(design, n)


@pytest.mark.parametrize("design", TINY_R2[:3])
def test_tiny_r2_regression(design):
    """Uniform theta2 sampling gave WS1 steps of 0.26 (r2 = 0.01) and 0.56 (r2 <= 0.001) x reach at n = 2049."""
    sc = singular_curves(design)
    for name in ("S1", "S2"):
        assert np.abs(_wrapped_steps(sc.joint[name])[:, 1]).max() < 0.01
        assert np.hypot(*np.diff(sc.section["W" + name], axis=0).T).max() < 0.01 * design.reach


@given(near_degenerate_designs(), st.sampled_from([17, 256, 1025]))
def test_near_degenerate_curves_are_singular_and_closed(design, n):
    """det(J) vanishes at every sample, relative to its scale d4 (d3 + d4) hypot(d2 + d3, r2) >= max |det J|."""
    sc = singular_curves(design, n=n)
    scale = design.d4 * (design.d3 + design.d4) * np.hypot(design.d2 + design.d3, design.r2)
    for name in ("S1", "S2"):
        t2, t3 = sc.joint[name].T
        q = np.stack([np.zeros_like(t2), t2, t3], axis=-1)
        assert np.abs(det_jacobian(design, q)).max() <= 1e-12 * scale
        assert t3[0] == t3[-1]  # theta2 = -pi and pi: the same configuration


def test_theta2_grid_is_symmetric():
    """theta2 samples are exactly mirror symmetric; theta2 = 0 (|OP| = reach on WS2) is one for odd n."""
    for n in (16, 17, 1025):
        t2 = singular_curves(Design(d3=2, d4=1.5, r2=1e-3), n=n).joint["S2"][:, 0]
        assert np.array_equal(t2, -t2[::-1])
        assert (0.0 in t2) == (n % 2 == 1)


def test_singular_curves_validation():
    with pytest.raises(InvalidInputError, match="n must be >= 16"):
        singular_curves(Design(d3=2, d4=1.5, r2=1), n=15)
    with pytest.raises(DegenerateDesignError):
        singular_curves(Design(d3=2, d4=1.5, r2=0), n=64)


@pytest.mark.parametrize("samples", [0, -3, 15])
def test_find_cusps_validates_samples(samples):
    with pytest.raises(InvalidInputError, match="samples must be >= 16"):
        find_cusps(Design(d3=2, d4=1.5, r2=1), samples=samples)
    with pytest.raises(InvalidInputError, match="samples must be >= 16"):
        count_cusps([2.0], [1.5], [1.0], samples=samples)

"""Aspects: counts, periodic wrap-around, resolution independence, classification of configurations."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import DegenerateDesignError, Design, InvalidInputError, det_jacobian
from kinematics.singularities import branch_theta3
from planning.aspects import label_aspects

from tests._designs import HARD, random_design

FIG2A = Design(d3=2.0, d4=1.5, r2=1.0)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.3, 4.0), st.floats(0.05, 0.95), st.floats(0.05, 3.0), st.sampled_from([-1.0, 1.0]))
def test_two_aspects_when_d3_exceeds_d4(d3, ratio, r2, sign):
    """d3 > d4: det's first factor never vanishes, S1 and S2 are two disjoint closed curves winding
    once around theta2: the torus minus them is two annuli (this needs the wrap-around merge)."""
    design = Design(d3=d3, d4=ratio * d3, r2=sign * r2)
    am = label_aspects(design, resolution=128)
    assert am.count == 2
    assert sorted(am.signs[1:].tolist()) == [-1, 1]
    assert am.sizes[1:].sum() + am.sizes[0] == pytest.approx(1.0)


@pytest.mark.parametrize("domain", [1, 2, 3, 4, 5])
def test_count_does_not_depend_on_resolution(domain):
    rng = np.random.default_rng(100 + domain)
    for design in [random_design(rng, domain) for _ in range(3)]:
        counts = {n: label_aspects(design, resolution=n).count for n in (128, 256, 512)}
        assert len(set(counts.values())) == 1, (design, counts)


def test_hard_designs_resolution_independent():
    for design in HARD[:8]:
        counts = {n: label_aspects(design, resolution=n).count for n in (256, 512)}
        assert len(set(counts.values())) == 1, (design, counts)


def test_labels_are_consistent_with_the_sign_of_det():
    am = label_aspects(FIG2A)
    q = np.stack(np.meshgrid([0.0], am.theta, am.theta, indexing="ij"), axis=-1).reshape(-1, 3)
    # reorder to the (theta2, theta3) grid: axis 0 theta2, axis 1 theta3
    q = q.reshape(len(am.theta), len(am.theta), 3)
    sign = np.sign(det_jacobian(FIG2A, q)).astype(int)
    labelled = am.labels > 0
    assert np.array_equal(am.signs[am.labels][labelled], sign[labelled])
    assert am.unresolved == np.count_nonzero(~labelled) and am.unresolved < 0.001 * am.labels.size
    assert not am.labels.flags.writeable


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_aspect_of_is_periodic_and_sign_consistent(seed):
    rng = np.random.default_rng(seed)
    design = random_design(rng, int(rng.integers(1, 6)))
    am = label_aspects(design)
    q = rng.uniform(-np.pi, np.pi, (200, 3))
    lab = am.aspect_of(q)
    assert lab.shape == (200,)
    shifted = q + 2 * np.pi * rng.integers(-3, 4, size=q.shape)
    assert np.array_equal(am.aspect_of(shifted), lab)
    ok = lab > 0
    assert ok.mean() > 0.97
    assert np.array_equal(am.signs[lab[ok]], np.sign(det_jacobian(design, q[ok])).astype(int))


def test_points_a_hair_from_the_singular_curve_are_classified():
    """1e-9 rad from S1 on either side: the exact sign decides, the label matches far points of that side."""
    am = label_aspects(FIG2A)
    t2 = np.linspace(-3, 3, 13)
    t3 = branch_theta3(FIG2A, t2, "S1")
    for off in (1e-9, -1e-9):
        near = np.stack([np.zeros_like(t2), t2, t3 + off], axis=-1)
        far = np.stack([np.zeros_like(t2), t2, t3 + np.sign(off) * 0.5], axis=-1)
        ln, lf = am.aspect_of(near), am.aspect_of(far)
        assert np.all(ln > 0) and np.array_equal(ln, lf)


def test_noncuspidal_aspects_hold_one_solution_per_point():
    """Domains 1 and 5: for sampled points, the IK solutions lie in pairwise different aspects."""
    from kinematics import forward_kinematics, inverse_kinematics

    rng = np.random.default_rng(7)
    for domain in (1, 5):
        design = random_design(rng, domain)
        am = label_aspects(design)
        ik = inverse_kinematics(design, forward_kinematics(design, rng.uniform(-np.pi, np.pi, (100, 3))))
        for i in range(100):
            lab = am.aspect_of(ik.q[i, : ik.count[i]])
            lab = lab[lab > 0]
            assert lab.size == np.unique(lab).size


def test_bad_inputs():
    with pytest.raises(DegenerateDesignError):
        label_aspects(Design(d3=2.0, d4=1.0, r2=0.0))
    for bad in (3, 2.5, True, "256"):
        with pytest.raises(InvalidInputError):
            label_aspects(FIG2A, resolution=bad)
    with pytest.raises(InvalidInputError):
        label_aspects((2.0, 1.5, 1.0))
    with pytest.raises(InvalidInputError):
        label_aspects(FIG2A).aspect_of([[0.0, 1.0]])

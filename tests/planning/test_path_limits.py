"""The certificate's joint-limit check (planning.limits, certify_path(limits=...)): a path stays inside a box iff
every waypoint does (straight segments, a convex box), checked here against dense samples of every segment; limits
that the witness path does not touch change nothing in its certificate."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from kinematics import Design
from kinematics.manipulator import TOL_LIMITS, JointLimits
from planning.certify import certify_path
from planning.limits import path_outside_limits
from planning.posture import posture_change

#: Samples per segment of the independent check (the box is convex: any number gives the same answer; many make
#: the check independent of the convexity argument it tests).
SAMPLES = 64
FIG2A = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)


@pytest.fixture(scope="module")
def witness():
    res = posture_change(FIG2A, seed=0)
    assert res.success and res.certificate.certified
    return res


def _sampled_inside(path: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> bool:
    t = np.linspace(0.0, 1.0, SAMPLES)[:, None, None]
    q = path[:-1][None] + t * (path[1:] - path[:-1])[None]
    return bool(np.all((q >= lo - TOL_LIMITS) & (q <= hi + TOL_LIMITS)))


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-4.0, 4.0), min_size=12, max_size=12), st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6))
def test_outside_iff_some_segment_point_outside(values, box):
    path = np.array(values).reshape(4, 3)
    lo = np.array(box[:3])
    hi = lo + np.abs(np.array(box[3:])) + 0.1
    where = path_outside_limits(path, JointLimits(lower=lo, upper=hi))
    assert (where is None) == _sampled_inside(path, lo, hi)
    if where is not None:
        k, j = where
        assert path[k, j] < lo[j] - TOL_LIMITS or path[k, j] > hi[j] + TOL_LIMITS
        assert np.all((path[:k] >= lo - TOL_LIMITS) & (path[:k] <= hi + TOL_LIMITS))  # the first one outside


@settings(max_examples=20, deadline=None)
@given(st.lists(st.floats(0.0, 2.0), min_size=6, max_size=6), st.lists(st.booleans(), min_size=3, max_size=3))
def test_untouched_limits_change_nothing(witness, margins, free):
    """Limits the witness path does not touch (each limited joint's interval contains the path's values, by a
    margin >= 0) give the same certificate as no limits, field by field."""
    path = witness.path
    lo = np.where(free, -np.inf, path.min(axis=0) - np.array(margins[:3]))
    hi = np.where(free, np.inf, path.max(axis=0) + np.array(margins[3:]))
    plain = certify_path(FIG2A, path)
    limited = certify_path(FIG2A, path, limits=JointLimits(lower=lo, upper=hi))
    assert limited.as_dict() == plain.as_dict()


def test_a_limit_the_path_crosses_refuses_the_certificate(witness):
    path = witness.path
    j = int(np.argmax(np.ptp(path, axis=0)))  # the joint that moves most
    lo, hi = np.full(3, -np.inf), np.full(3, np.inf)
    hi[j] = 0.5 * (path[:, j].min() + path[:, j].max())
    cert = certify_path(FIG2A, path, limits=JointLimits(lower=lo, upper=hi))
    assert not cert.certified
    assert not _sampled_inside(path, lo, hi)
    assert certify_path(FIG2A, path).certified

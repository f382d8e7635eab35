"""Normalisation of the planning entry points: scaled designs, extreme ratios, far points (no warning escapes)."""

import json
import warnings

import numpy as np
import pytest

from kinematics import Design, InvalidDesignError, UnreachablePointError, inverse_kinematics, solve_point
from kinematics.errors import CuspidalError
from planning.certify import certify_path
from planning.oracle import OracleBudget, cuspidality_oracle
from planning.posture import posture_change
from planning.scale import MAX_LENGTH_RATIO, normalize, scale_det

FIG2A = Design(d3=2.0, d4=1.5, r2=1.0)


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        yield


def test_a_design_scaled_to_1e300_gives_the_unscaled_answer_scaled():
    k = 1e300
    r1 = cuspidality_oracle(FIG2A)
    rk = cuspidality_oracle(FIG2A.scaled(k))
    assert rk.verdict == r1.verdict == "cuspidal"
    assert np.allclose(rk.witness.point, r1.witness.point * k, rtol=1e-12)
    assert np.allclose(rk.witness.path, r1.witness.path, atol=1e-12)
    assert rk.witness.min_abs_det is None  # 1e900 is beyond float64
    assert np.allclose(np.array(rk.evidence["cusp_points"]), np.array(r1.evidence["cusp_points"]) * k, rtol=1e-12)
    json.dumps(rk.as_dict(), allow_nan=False)


def test_all_four_lengths_at_1e308():
    d = Design(d2=1e308, d3=1e308, d4=1e308, r2=1e308)
    r = cuspidality_oracle(d, budget=OracleBudget(time_limit=10))
    assert r.verdict == cuspidality_oracle(Design(d3=1.0, d4=1.0, r2=1.0)).verdict
    out = json.loads(json.dumps(r.as_dict(), allow_nan=False))
    assert all(p is None or all(np.isfinite(p)) for p in out["evidence"]["cusp_points"])
    pc = posture_change(d, time_limit=2.0)
    json.dumps(pc.as_dict(), allow_nan=False)
    if pc.success:
        # the path is a certified posture change of the unscaled design, at the scaled point
        assert certify_path(d.normalized(), pc.path, point=pc.point / 1e308).certified


@pytest.mark.parametrize("lengths", [dict(d3=1e308, d4=1.5, r2=1.0), dict(d3=2.0, d4=1e-308, r2=1.0),
                                     dict(d3=2.0, d4=1.5, r2=1e-300), dict(d3=1e-6, d4=1e6, r2=1e6),
                                     dict(d2=1e-300, d3=1e300, d4=1.0, r2=1.0), dict(d3=1e4, d4=1.5, r2=1.0),
                                     dict(d3=2.0, d4=1.5, r2=1e-7), dict(d3=1e-3, d4=1e4, r2=1.0)])
def test_ratios_beyond_the_supported_range_are_refused(lengths):
    d = Design(**lengths)
    for run in (lambda: cuspidality_oracle(d), lambda: posture_change(d), lambda: normalize(d)):
        with pytest.raises(InvalidDesignError):
            run()


@pytest.mark.parametrize("lengths", [dict(d3=1e3, d4=1.5, r2=1.0), dict(d3=1e-6, d4=1.0, r2=1.0),
                                     dict(d3=2.0, d4=1e6, r2=1.0), dict(d3=2.0, d4=1.5, r2=1e3),
                                     dict(d3=1.0, d4=1.0, r2=1e-6), dict(d3=1e3, d4=1e-3, r2=1.0)])
def test_the_ends_of_the_supported_range_answer_without_warnings(lengths):
    d = Design(**lengths)
    r = cuspidality_oracle(d, budget=OracleBudget(time_limit=3))
    assert r.verdict in ("cuspidal", "noncuspidal", "inconclusive")
    json.dumps(r.as_dict(), allow_nan=False)
    assert normalize(d)[0].d2 == 1.0 and max(d.d3, d.d4, abs(d.r2)) <= MAX_LENGTH_RATIO


@pytest.mark.parametrize("point", [[1e308, 1e308, 1e308], [1e200, 0.0, 0.0], [-1e160, 1e160, 0.0], [7.0, 0.0, 0.0]])
def test_far_points_are_unreachable(point):
    with pytest.raises(UnreachablePointError):
        posture_change(FIG2A, point)
    with pytest.raises(UnreachablePointError):
        solve_point(FIG2A, point)
    assert int(inverse_kinematics(FIG2A, point).count) == 0


def test_far_points_do_not_spoil_a_batch():
    pts = np.array([[2.51853, 0.0, 1.70936], [1e308, -1e308, 1e308], [2.51853, 0.0, 1.70936]])
    ik = inverse_kinematics(FIG2A, pts)
    assert ik.count.tolist() == [4, 0, 4]
    assert np.array_equal(ik.q[0], ik.q[2], equal_nan=True)


def test_ik_is_scale_invariant_and_refuses_overflowing_ratios():
    p = np.array([2.51853, 0.0, 1.70936])
    a = inverse_kinematics(FIG2A, p)
    b = inverse_kinematics(FIG2A.scaled(1e250), p * 1e250)
    assert a.count == b.count and np.allclose(a.q, b.q, atol=1e-9, equal_nan=True)
    with pytest.raises(InvalidDesignError):
        inverse_kinematics(Design(d3=1e100, d4=1.0, r2=1.0), p)


def test_scale_det():
    assert scale_det(2.0, 3.0) == pytest.approx(54.0)
    assert scale_det(1.0, 1e200) is None and scale_det(1.0, 1e-200) is None
    assert scale_det(0.0, 1e-200) == 0.0


def test_library_errors_are_toolkit_errors():
    """A batch caller catches CuspidalError: nothing else escapes for a bad design."""
    for d in (Design(d3=1e308, d4=1.5, r2=1.0), Design(d2=1e308, d3=1e308, d4=1e-308, r2=1.0)):
        with pytest.raises(CuspidalError):
            cuspidality_oracle(d)

"""The tracker within joint limits, against independent truth: dense closed-form IK along the path (followed by
nearest neighbour, shifted into the box), an arc about axis 1 (q1 = q1(0) + angle s exactly), and the property
that limits no branch touches change nothing."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import Design, forward_kinematics, inverse_kinematics
from kinematics.angles import wrap_angle
from kinematics.manipulator import TOL_LIMITS, OrthogonalManipulator, ik_within_limits, limits_from_pairs
from planning.task_paths import arc_path, line_path
from planning.tracking import TrackOptions, track_path

FIG2A = Design(d2=1, d3=2, d4=1.5, r2=1)
LINE = line_path((2, 0, 0), (1, 0, 0))
#: The dense truth: closed-form IK at N_DENSE samples; s* is its crossing of the bound, linearly interpolated
#: between two samples 5e-5 apart (the interpolation error is ~ q'' h^2 / |q'|, far below TOL_S_EXIT).
N_DENSE = 20_000
TOL_S_EXIT = 1e-6
#: |FK(q*) - p(s*)| of the located exit, relative to the reach; |q*_j - bound| in rad.
TOL_EXIT_FK = 1e-9
TOL_EXIT_Q = 1e-9
#: A dense-truth step above this (rad) is a jump to another branch (the branch died first).
JUMP = 0.25


def _dense_exits(design, path, limits):
    """Per start inside the box (in slot order): the s where the dense-truth branch (continuous angles from the
    start's representative in the box) first leaves the box, or None where it stays inside while it lives,
    with the joint that leaves."""
    s = np.linspace(0.0, 1.0, N_DENSE)
    sol = inverse_kinematics(design, path.point(s))
    Q = np.asarray(sol.q, dtype=float)
    lim = ik_within_limits(OrthogonalManipulator(design=design), path.point(s[:1]), limits)
    out = []
    for q0 in lim.solutions.q[0, : int(lim.solutions.count[0])]:
        x = int(np.argmin(np.linalg.norm(wrap_angle(Q[0] - q0), axis=-1)))
        q, res = q0.copy(), None
        for k in range(1, N_DENSE):
            d = wrap_angle(Q[k] - q)
            dist = np.where(np.isnan(d).any(axis=-1), np.inf, np.linalg.norm(d, axis=-1))
            x = int(np.argmin(dist))
            if dist[x] > JUMP:
                break
            q_new = q + d[x]
            out_lo, out_hi = q_new < limits.lower, q_new > limits.upper
            if np.any(out_lo | out_hi):
                j = int(np.flatnonzero(out_lo | out_hi)[0])
                b = limits.lower[j] if out_lo[j] else limits.upper[j]
                t = (b - q[j]) / (q_new[j] - q[j])
                res = (float(s[k - 1] + t * (s[k] - s[k - 1])), j)
                break
            q = q_new
        out.append(res)
    return out


def test_line_crossing_a_limit_stops_where_the_dense_truth_leaves_the_box():
    limits = limits_from_pairs([None, None, [-1.25, 3.2]])
    r = track_path(FIG2A, LINE, TrackOptions(limits=limits))
    truth = _dense_exits(FIG2A, LINE, limits)
    n_all = int(inverse_kinematics(FIG2A, np.array([[2.0, 0, 0]])).count[0])
    assert len(r.starts) == len(truth) and r.cut[0] == n_all - len(truth)
    assert all(t is not None for t in truth)  # every start meets the limit (before any fold)
    for b, (s_true, j) in zip(r.starts, truth):
        assert b.stop == "joint_limit" and not b.feasible and not b.certified
        assert abs(b.s_fail - s_true) <= TOL_S_EXIT
        assert b.limit[0] == j
        bound = limits.lower[j] if b.limit[1] == "lower" else limits.upper[j]
        assert abs(b.q_fail[j] - bound) <= TOL_EXIT_Q
        p_star = LINE.point([b.s_fail])[0]
        assert np.linalg.norm(forward_kinematics(FIG2A, b.q_fail) - p_star) <= TOL_EXIT_FK * FIG2A.reach
        # the certified part is inside the box at every node (straight segments, convex box: everywhere)
        assert np.all(b.q >= limits.lower - TOL_LIMITS) and np.all(b.q <= limits.upper + TOL_LIMITS)
        assert b.s[-1] <= b.s_fail


def test_limit_on_joint_1_alone_along_an_arc_about_axis_1():
    """An arc about the base z axis (joint 1's axis) turns q1 by angle * s and leaves q2, q3 unchanged: a start
    with q1(0) in [lo, hi] leaves the box at s* = (hi - q1(0)) / angle when that is below 1."""
    angle, hi = 1.0, 0.6
    path = arc_path((0, 0, 0), (2, 0, 0), (0, 0, 1), angle)
    q_all = inverse_kinematics(FIG2A, np.array([[2.0, 0, 0]]))
    q_all = q_all.q[0, : int(q_all.count[0])]
    for q in q_all:  # the truth's premise, checked: FK(q + (angle s, 0, 0)) = p(s)
        for s in (0.3, 0.9):
            assert np.linalg.norm(forward_kinematics(FIG2A, q + [angle * s, 0, 0]) - path.point([s])[0]) < 1e-12
    limits = limits_from_pairs([[-2.0, hi], None, None])
    r = track_path(FIG2A, path, TrackOptions(limits=limits))
    inside = [q for q in q_all if -2.0 <= q[0] <= hi]
    assert len(r.starts) == len(inside) and r.cut == (len(q_all) - len(inside), r.cut[1])
    for b, q0 in zip(r.starts, inside):
        assert np.allclose(b.q0, q0, atol=1e-12)
        s_true = (hi - q0[0]) / angle
        if s_true < 1.0:
            assert b.stop == "joint_limit" and b.limit == (0, "upper", hi)
            assert abs(b.s_fail - s_true) <= TOL_S_EXIT
        else:
            assert b.feasible and b.certified and b.stop is None
            assert b.end_q[0] <= hi + TOL_LIMITS


def _branch_box(result):
    """The smallest box holding every node of every branch (and each fold point)."""
    pts = [b.q for b in result.starts] + [b.q_fail[None] for b in result.starts if b.q_fail is not None]
    pts = np.concatenate(pts)
    return pts.min(axis=0), pts.max(axis=0)


_UNLIMITED = {}


@settings(max_examples=12, deadline=None)
@given(which=st.sampled_from(["anchor", "arc"]), limited=st.lists(st.booleans(), min_size=3, max_size=3),
       margin_lo=st.floats(1e-3, 2.0), margin_hi=st.floats(1e-3, 2.0))
def test_limits_the_branches_never_touch_change_nothing(which, limited, margin_lo, margin_hi):
    path = LINE if which == "anchor" else arc_path((0, 0, 0), (2, 0, 0), (0, 0, 1), 1.0)
    if which not in _UNLIMITED:
        _UNLIMITED[which] = track_path(FIG2A, path, TrackOptions(samples=300))
    r0 = _UNLIMITED[which]
    lo, hi = _branch_box(r0)
    pairs = [[float(lo[j] - margin_lo), float(hi[j] + margin_hi)] if limited[j] else None for j in range(3)]
    r = track_path(FIG2A, path, TrackOptions(samples=300, limits=pairs if any(limited) else None))
    assert r.cut in (None, (0, 0))
    assert len(r.starts) == len(r0.starts) and r.best == r0.best
    for a, b in zip(r0.starts, r.starts):
        assert np.array_equal(a.s, b.s) and np.array_equal(a.q, b.q) and np.array_equal(a.q0, b.q0)
        assert (a.feasible, a.certified, a.end_index, a.s_fail, a.stop, a.merges_with) == \
            (b.feasible, b.certified, b.end_index, b.s_fail, b.stop, b.merges_with)
    assert np.allclose(wrap_angle(r.ends - r0.ends), 0.0, atol=1e-12)


def test_the_manipulators_own_limits_and_the_option():
    limits = limits_from_pairs([None, None, [-1.25, 3.2]])
    own = track_path(OrthogonalManipulator(design=FIG2A, limits=limits), LINE)
    opt = track_path(FIG2A, LINE, TrackOptions(limits=[None, None, [-1.25, 3.2]]))
    assert [b.s_fail for b in own.starts] == [b.s_fail for b in opt.starts] and own.cut == opt.cut
    # the option overrides the manipulator's own limits
    wide = track_path(OrthogonalManipulator(design=FIG2A, limits=limits), LINE,
                      TrackOptions(limits=[[-10, 10], [-10, 10], [-10, 10]]))
    assert sum(b.feasible for b in wide.starts) == 2 and wide.cut == (0, 0)


def test_every_start_cut_is_an_explicit_verdict():
    r = track_path(FIG2A, LINE, TrackOptions(limits=[[1.0, 2.0], None, None]))
    assert r.starts == () and r.best is None and r.cut[0] == 4
    assert r.to_json()["limits"] == [[1.0, 2.0], None, None]


@pytest.mark.parametrize("bad", [[[2.0, 1.0], None, None], [None, None], "wide", [[0, float("nan")], None, None]])
def test_bad_limits_are_one_clear_error(bad):
    from kinematics.errors import InvalidInputError

    with pytest.raises(InvalidInputError):
        track_path(FIG2A, LINE, TrackOptions(limits=bad))


def test_the_graph_baseline_refuses_limits():
    from kinematics.errors import InvalidInputError

    with pytest.raises(InvalidInputError):
        track_path(FIG2A, LINE, TrackOptions(method="graph", limits=[None, None, [-1.25, 3.2]]))

"""Certified task-path tracking against independent truth: dense closed-form IK branches, the anchor's
published verdicts, joint paths whose image is tracked, and a dense check of every returned branch."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import Design, det_jacobian, forward_kinematics, inverse_kinematics
from kinematics.angles import wrap_angle
from kinematics.chains import chain_from_design
from planning.task_paths import PathError, UnreachablePathError, arc_path, line_path, sampled_path
from planning.tracking import TOL_TRACK, TrackOptions, track_path
from tests._designs import random_design

from ._tracking_truth import dense_check, true_branches

FIG2A = Design(d2=1, d3=2, d4=1.5, r2=1)
#: s of a located singular crossing against the dense truth (20,000 samples; the fold's sqrt shape).
TOL_S = 1e-3
#: Two configurations are one IK solution within this (rad, modulo 2 pi).
TOL_SAME = 1e-6


def _assert_dense(system, path, result):
    """Every returned branch (the certified part of a failing one too): FK(q(s)) = p(s) within the
    tolerance and det J of one strict sign, checked 20 times more densely than the nodes."""
    reach = system.reach if isinstance(system, Design) else None
    for b in result.starts:
        if len(b.s) < 2:
            continue
        err, sign_ok = dense_check(system, path, b, 0.0)
        if reach is not None:
            assert err <= TOL_TRACK * reach
        assert sign_ok


def _assert_matches_truth(system, path, result):
    truth = true_branches(system, path)
    assert len(truth) == len(result.starts)
    for b, (dead, q_last) in zip(result.starts, truth):
        if dead is None:
            assert b.feasible and b.certified
            assert np.linalg.norm(wrap_angle(b.end_q - q_last)) < TOL_SAME
        else:
            assert not b.feasible and not b.certified
            assert abs(b.s_fail - dead) <= TOL_S


@pytest.mark.parametrize("ends, feasible", [(((2, 0, 0), (1, 0, 0)), 2), (((1, 0, 0), (4, 0, 0)), 0)])
def test_anchor_example_lines(ends, feasible):
    """The anchor's find_feasible_moveL_graph.m: '2 feasible' and '0 feasible'; and the dense truth."""
    path = line_path(*ends)
    r = track_path(FIG2A, path)
    assert sum(b.feasible for b in r.starts) == feasible
    _assert_matches_truth(FIG2A, path, r)
    _assert_dense(FIG2A, path, r)


def test_noncuspidal_crossing_into_the_two_solution_region():
    """Domain 5 (noncuspidal): a line from the 4- into the 2-solution region; the two branches that meet
    det J = 0 fail at the crossing located by the dense IK, the other two end where the dense IK ends."""
    d = random_design(np.random.default_rng(0), 5)
    z = 0.3 * d.reach
    path = line_path((0.4 * d.reach, 0, z), (0.85 * d.reach, 0, z))
    assert inverse_kinematics(d, path.point(np.array([0.0, 1.0]))).count.tolist() == [4, 2]
    r = track_path(d, path)
    assert sum(not b.feasible for b in r.starts) == 2
    i, j = [k for k, b in enumerate(r.starts) if not b.feasible]
    assert r.starts[i].merges_with == j and r.starts[j].merges_with == i
    _assert_matches_truth(d, path, r)
    _assert_dense(d, path, r)


def test_noncuspidal_crossing_into_the_four_solution_region_keeps_both():
    d = random_design(np.random.default_rng(0), 5)
    z = 0.3 * d.reach
    path = line_path((0.7 * d.reach, 0, z), (0.35 * d.reach, 0, z))
    assert inverse_kinematics(d, path.point(np.array([0.0, 1.0]))).count.tolist() == [2, 4]
    r = track_path(d, path)
    assert len(r.starts) == 2 and all(b.feasible and b.certified for b in r.starts)
    _assert_matches_truth(d, path, r)


@pytest.mark.parametrize("which", ["domain1-void", "fig2a-axis-void"])
def test_path_leaving_the_workspace_fails_every_branch(which):
    if which == "domain1-void":
        d = random_design(np.random.default_rng(25), 1)
        path = line_path((0.1 * d.reach, 0, 0), (0.9 * d.reach, 0, 0))
    else:
        d = FIG2A
        path = line_path((-0.8 * d.reach, 0, 1), (0.8 * d.reach, 0, 1))
    r = track_path(d, path)
    assert r.starts and not any(b.feasible for b in r.starts) and r.best is None
    _assert_matches_truth(d, path, r)
    for b in r.starts:  # the located crossing is a point of the singular set on the path
        assert np.linalg.norm(forward_kinematics(d, b.q_fail) - b.p_fail) <= 1e-9 * d.reach
        assert np.linalg.norm(b.p_fail - path.point(np.array([b.s_fail]))[0]) <= 1e-12 * d.reach


def test_image_of_a_nonsingular_joint_segment_is_followed_by_it():
    """A path inside one aspect's image: FK of a straight joint segment with det J of one sign (checked
    densely here); the branch from its first configuration ends at its last one."""
    qa, qb = np.array([0.2, -0.6, 0.4]), np.array([0.9, 0.3, 1.1])
    t = np.linspace(0, 1, 401)
    qs = qa + t[:, None] * (qb - qa)
    det = np.sign(det_jacobian(FIG2A, qs))
    assert det[0] != 0 and np.all(det == det[0])
    path = sampled_path(forward_kinematics(FIG2A, qs[::4]))
    r = track_path(FIG2A, path)
    i = int(np.argmin([np.linalg.norm(wrap_angle(b.q0 - qa)) for b in r.starts]))
    b = r.starts[i]
    assert b.feasible and b.certified
    assert np.linalg.norm(wrap_angle(b.end_q - qb)) < 1e-6
    _assert_dense(FIG2A, path, r)


def test_cuspidal_closed_path_changes_posture():
    """Fig. 2a (cuspidal): a circle in the section around the cusp near (1.3555, 0.5047); one certified
    branch returns to p(0) in another IK solution of the same det J sign (a posture change)."""
    c = np.array([1.3555, 0.0, 0.50467])
    path = arc_path(c, c + [0.4, 0, 0], (0, 1, 0), 2 * np.pi)
    assert path.closed
    r = track_path(FIG2A, path)
    changed = [b for b in r.starts if b.posture_changed]
    assert len(changed) == 1 and changed[0].certified
    b = changed[0]
    assert np.linalg.norm(forward_kinematics(FIG2A, b.end_q) - path.point(np.array([0.0]))[0]) <= 1e-9
    assert np.linalg.norm(wrap_angle(b.end_q - b.q0)) > 0.1
    assert np.sign(b.det[0]) == np.sign(b.det[-1])
    _assert_dense(FIG2A, path, r)
    _assert_matches_truth(FIG2A, path, r)


def test_chain_gives_the_design_verdict():
    path = line_path((2, 0, 0), (1, 0, 0))
    a, b = track_path(FIG2A, path), track_path(chain_from_design(FIG2A), path)
    assert [x.feasible for x in a.starts] == [x.feasible for x in b.starts]
    for x, y in zip(a.starts, b.starts):
        if x.feasible:
            assert np.linalg.norm(wrap_angle(x.end_q - y.end_q)) < 1e-6
        else:
            assert abs(x.s_fail - y.s_fail) < 1e-6


def test_json_has_the_issue_fields():
    r = track_path(FIG2A, line_path((2, 0, 0), (1, 0, 0)), TrackOptions(samples=200))
    doc = json.loads(json.dumps(r.to_json()))
    assert set(doc) == {"path", "starts", "ends", "best", "placement", "limits", "cut"}
    assert set(doc["starts"][0]) == {"q", "feasible", "certified", "end_q", "end_index", "posture_changed",
                                     "s_fail", "min_det", "rms_speed", "stop", "p_fail", "q_fail", "limit"}
    best = doc["starts"][doc["best"]]
    assert best["feasible"] and best["rms_speed"] == min(s["rms_speed"] for s in doc["starts"] if s["feasible"])


def test_bad_input():
    with pytest.raises(UnreachablePathError):
        track_path(FIG2A, line_path((100, 0, 0), (1, 0, 0)))
    with pytest.raises(UnreachablePathError):
        track_path(FIG2A, line_path((2, 0, 0), (0, 0, 100)))
    with pytest.raises(PathError):
        track_path(FIG2A, [(2, 0, 0), (1, 0, 0)])
    with pytest.raises(ValueError):
        track_path(FIG2A, line_path((2, 0, 0), (1, 0, 0)), TrackOptions(samples=1))
    with pytest.raises(ValueError):
        track_path(FIG2A, line_path((2, 0, 0), (1, 0, 0)), TrackOptions(method="magic"))


def _q_strategy():
    return st.tuples(*[st.floats(-np.pi, np.pi, allow_nan=False)] * 3)


@settings(max_examples=12, deadline=None)
@given(_q_strategy(), _q_strategy())
def test_random_lines_dense_identities(qa, qb):
    """Seeded random lines between two reachable points: every branch passes the dense check, a
    feasible branch ends on an IK solution of p(1), a failing one stops on det J = 0 or the boundary."""
    pa, pb = forward_kinematics(FIG2A, np.array([qa, qb]))
    if np.linalg.norm(pa - pb) < 1e-2 or min(np.hypot(*pa[:2]), np.hypot(*pb[:2])) < 1e-2:
        return
    path = line_path(pa, pb)
    r = track_path(FIG2A, path, TrackOptions(samples=300))
    _assert_dense(FIG2A, path, r)
    for b in r.starts:
        if b.feasible:
            assert np.linalg.norm(forward_kinematics(FIG2A, b.end_q) - pb) <= 1e-9 * FIG2A.reach
        else:
            assert 0.0 <= b.s_fail <= 1.0
            assert np.linalg.norm(forward_kinematics(FIG2A, b.q_fail) - b.p_fail) <= 1e-6 * FIG2A.reach

"""The oracle within joint limits (issue 17, planning.within_limits): narrow limits make the seed's cuspidal Fig. 2a
design noncuspidal within them, wide limits give a certified witness inside the box (checked here independently:
dense samples of every segment inside the box and of one det sign, the ends at one point), and limits that the
witness path does not touch change nothing."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from kinematics import Design
from kinematics.manipulator import TOL_LIMITS, as_manipulator, ik_within_limits, limits_from_pairs
from planning.oracle import OracleBudget, cuspidality_oracle

FIG2A = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)
#: Each joint within +-0.3 rad: the design's configurations there are far from its other IK solutions.
NARROW = [[-0.3, 0.3], [-0.3, 0.3], [-0.3, 0.3]]
WIDE = [[-3.2, 3.2], None, [-3.0, 3.0]]
#: Samples per segment of the independent path checks.
SAMPLES = 64
#: |FK(start) - FK(goal)| of a witness, relative to the reach (the certificate's TOL_SAME_POINT is 1e-9).
TOL_POINT = 1e-8
NO_OPT = OracleBudget(optimize=False)


def _dense(path: np.ndarray) -> np.ndarray:
    t = np.linspace(0.0, 1.0, SAMPLES)[:, None, None]
    return (path[:-1][None] + t * (path[1:] - path[:-1])[None]).reshape(-1, 3)


def _box(pairs):
    lo = np.array([-np.inf if p is None else p[0] for p in pairs])
    hi = np.array([np.inf if p is None else p[1] for p in pairs])
    return lo, hi


def test_narrow_limits_at_most_one_solution_in_the_box():
    """The premise, independently: configurations drawn in the narrow box have exactly one IK solution inside."""
    m = as_manipulator(FIG2A)
    lo, hi = _box(NARROW)
    q = np.random.default_rng(7).uniform(lo, hi, (2000, 3))
    ik = ik_within_limits(m, m.forward(q), limits_from_pairs(NARROW))
    assert np.all(ik.solutions.count == 1)
    assert np.all(ik.cut == m.inverse(m.forward(q)).count - 1)


def test_narrow_limits_noncuspidal_within_them():
    plain = cuspidality_oracle(FIG2A)
    r = cuspidality_oracle(FIG2A, limits=NARROW)
    assert plain.verdict == "cuspidal"
    assert r.verdict == "noncuspidal" and r.witness is None
    ev = r.evidence
    assert ev["limits"]["cusps_inside"] == 0
    assert ev["sample"]["points_with_two_solutions_in_one_aspect"] == 0
    assert ev["sample"]["solutions_examined"] == ev["sample"]["points_examined"]  # one each, inside the box
    assert ev["limits"]["solutions_cut"] > 0


@pytest.mark.parametrize("optimize", [True, False])
def test_wide_limits_witness_inside_the_box(optimize):
    r = cuspidality_oracle(FIG2A, limits=WIDE, budget=OracleBudget(optimize=optimize))
    assert r.verdict == "cuspidal" and r.witness.certified
    w, m = r.witness, as_manipulator(FIG2A)
    lo, hi = _box(WIDE)
    dense = _dense(w.path)
    assert np.all((dense >= lo - TOL_LIMITS) & (dense <= hi + TOL_LIMITS))
    np.testing.assert_array_equal(w.start, w.path[0])
    np.testing.assert_array_equal(w.goal, w.path[-1])
    assert np.linalg.norm(m.forward(w.start) - m.forward(w.goal)) <= TOL_POINT * FIG2A.reach
    np.testing.assert_allclose(m.forward(w.start), w.point, atol=TOL_POINT * FIG2A.reach)
    assert np.all(np.sign(m.det(dense)) == w.det_sign)
    assert np.max(np.abs(np.cos(w.start) - np.cos(w.goal)) + np.abs(np.sin(w.start) - np.sin(w.goal))) > 1e-3


@settings(max_examples=6, deadline=None)
@given(st.lists(st.floats(0.0, 1.5), min_size=6, max_size=6), st.lists(st.booleans(), min_size=3, max_size=3))
def test_untouched_limits_change_nothing(margins, free):
    """Limits that the (unoptimised) witness path does not touch give the same verdict and the same path; the goal
    is the path's end inside the box (the same configuration modulo 2 pi)."""
    plain = cuspidality_oracle(FIG2A, budget=NO_OPT)
    path = plain.witness.path
    pairs = [None if f else [float(path[:, j].min() - margins[j]), float(path[:, j].max() + margins[3 + j])]
             for j, f in enumerate(free)]
    if all(free):
        pairs[0] = [float(path[:, 0].min() - 1.0), float(path[:, 0].max() + 1.0)]
    r = cuspidality_oracle(FIG2A, budget=NO_OPT, limits=pairs)
    assert r.verdict == plain.verdict == "cuspidal"
    np.testing.assert_array_equal(r.witness.path, path)
    np.testing.assert_array_equal(r.witness.start, plain.witness.start)
    np.testing.assert_allclose(np.exp(1j * r.witness.goal), np.exp(1j * plain.witness.goal), atol=1e-12)
    assert r.witness.certificate.as_dict() == plain.witness.certificate.as_dict()


def test_free_limits_are_todays_answer():
    a = cuspidality_oracle(FIG2A).as_dict()
    b = cuspidality_oracle(FIG2A, limits=[None, None, None]).as_dict()
    assert a == b


def test_bounded_search_stays_inside_the_box():
    """planning.box_search: the OMPL space bounded on the limited joints; its path checked on dense samples and
    certified inside the box (the certificate's own check)."""
    from kinematics.manipulator import JointLimits
    from planning.box_search import search_in_box
    from planning.certify import certify_path
    from planning.model import as_model

    w = cuspidality_oracle(FIG2A, budget=NO_OPT).witness
    model = as_model(FIG2A)
    ends = np.stack([w.start, w.goal])
    lo, hi = ends.min(axis=0) - 0.4, ends.max(axis=0) + 0.4
    limits = JointLimits(lower=lo, upper=hi)
    margin = 0.3 * float(np.min(np.abs(model.det(ends))))
    r = search_in_box(model, w.start, w.goal, limits, margin=margin, planner="RRTConnect", time_limit=5.0, seed=0,
                      max_iterations=20_000, range=None, simplify_steps=50, max_step=0.05)
    assert r.success
    dense = _dense(r.path)
    assert np.all((dense >= lo - TOL_LIMITS) & (dense <= hi + TOL_LIMITS))
    assert np.all(np.sign(model.det(dense)) == r.sign)
    assert certify_path(model, r.path, limits=limits, point=w.point).certified
    outside = JointLimits(lower=hi + 0.1, upper=hi + 0.2)
    miss = search_in_box(model, w.start, w.goal, outside, margin=margin, planner="RRTConnect", time_limit=1.0, seed=0,
                         max_iterations=100, range=None, simplify_steps=0, max_step=0.05)
    assert not miss.success and miss.path is None


def test_optimised_path_within_limits():
    """CasADi with bounds (planning.optimize, limits=): the interior waypoints stay inside a box as tight as the
    warm start's own span (plus 1e-3 rad), checked on dense samples; the result certifies inside the box."""
    from kinematics.manipulator import JointLimits
    from planning.certify import certify_path
    from planning.model import as_model
    from planning.optimize import optimize_path

    w = cuspidality_oracle(FIG2A, budget=NO_OPT).witness
    lo, hi = w.path.min(axis=0) - 1e-3, w.path.max(axis=0) + 1e-3
    limits = JointLimits(lower=lo, upper=hi)
    free = optimize_path(FIG2A, w.path, objective="clearance")
    assert free.success and np.any((free.path < lo) | (free.path > hi))  # without bounds it leaves the box
    o = optimize_path(FIG2A, w.path, objective="clearance", limits=limits)
    assert o.success
    dense = _dense(o.path)
    assert np.all((dense >= lo - TOL_LIMITS) & (dense <= hi + TOL_LIMITS))
    assert certify_path(as_model(FIG2A), o.path, limits=limits, point=w.point).certified


def test_a_limit_on_joint_1_alone_is_never_noncuspidal():
    """det(J) does not depend on q1: with joint 1 limited alone every cusp is inside the box (its (q2, q3) is), and
    the design turned about axis 1 still changes posture, so the answer is never 'noncuspidal'; a witness, where
    found, stays inside the box."""
    r = cuspidality_oracle(FIG2A, limits=[[1.0, 1.5], None, None])
    assert r.verdict != "noncuspidal"
    assert r.evidence["limits"]["cusps_inside"] == r.evidence["cusps"]
    if r.witness is not None:
        assert np.all((r.witness.path[:, 0] >= 1.0 - TOL_LIMITS) & (r.witness.path[:, 0] <= 1.5 + TOL_LIMITS))

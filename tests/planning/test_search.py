"""OMPL search: success, path convention, wrap-around, reproducibility, typed failures, bad inputs."""

import numpy as np
import pytest

from kinematics import Design, InvalidInputError, det_jacobian, forward_kinematics, solve_point
from planning.aspects import label_aspects
from kinematics.angles import wrap_angle
from planning.certify import certify_path
from planning.paths import densify
from planning.search import PLANNERS, search_path

FIG2A = Design(d3=2.0, d4=1.5, r2=1.0)
POINT = np.array([2.51853, 0.0, 1.70936])


def _pairs():
    Q = solve_point(FIG2A, POINT)
    d = det_jacobian(FIG2A, Q)
    lab = label_aspects(FIG2A).aspect_of(Q)
    same = [(i, j) for i in range(4) for j in range(i + 1, 4) if lab[i] == lab[j]]
    return Q, d, same, None


def test_finds_a_certified_path_between_two_solutions_of_one_aspect():
    Q, d, same, _ = _pairs()
    assert len(same) == 2
    for i, j in same:
        margin = 0.3 * min(abs(d[i]), abs(d[j]))
        r = search_path(FIG2A, Q[i], Q[j], margin=margin, seed=4)
        assert r.success and r.status == "EXACT_SOLUTION" and r.reason
        assert r.sign == np.sign(d[i])
        p = r.path
        assert np.array_equal(p[0], Q[i])
        assert np.allclose(wrap_angle(p[-1] - Q[j]), 0, atol=1e-12)
        assert np.linalg.norm(np.diff(p, axis=0), axis=1).max() <= 0.1 + 1e-12
        dense = densify(p, 0.002)
        assert (r.sign * det_jacobian(FIG2A, dense)).min() >= margin / 2
        assert certify_path(FIG2A, p, point=POINT, max_step=0.1).certified


def test_same_seed_same_path_and_interleaving_does_not_matter():
    Q, d, same, _ = _pairs()
    i, j = same[0]
    m = 0.3 * min(abs(d[i]), abs(d[j]))
    kw = dict(margin=m, seed=11, range=0.3)
    first = search_path(FIG2A, Q[i], Q[j], **kw)
    other = search_path(FIG2A, Q[j], Q[i], margin=m, seed=12, range=0.2)
    again = search_path(FIG2A, Q[i], Q[j], **kw)
    assert first.success and other.success and again.success
    assert first.iterations > 1  # a real search, not the direct motion
    assert np.array_equal(first.path, again.path)
    assert first.iterations == again.iterations


def test_failure_is_a_typed_result():
    """Domain 5 (4 aspects): two same-sign solutions of one point in different aspects cannot be joined."""
    design = Design(d3=0.5, d4=2.0, r2=0.5)
    am = label_aspects(design)
    rng = np.random.default_rng(0)
    pts = forward_kinematics(design, rng.uniform(-np.pi, np.pi, (50, 3)))
    pair = None
    for p in pts:
        Q = solve_point(design, p)
        d, lab = det_jacobian(design, Q), am.aspect_of(Q)
        pair = next(((Q[i], Q[j], min(abs(d[i]), abs(d[j]))) for i in range(len(Q)) for j in range(i + 1, len(Q))
                     if d[i] * d[j] > 0 and lab[i] != lab[j]), None)
        if pair:
            break
    a, b, m = pair
    r = search_path(design, a, b, margin=0.3 * m, seed=0, max_iterations=300)
    assert not r.success and r.path is None
    assert r.status in ("APPROXIMATE_SOLUTION", "TIMEOUT") and "300 iterations" in r.reason
    Q, d, _, _ = _pairs()
    i = 0
    k = next(k for k in range(4) if d[k] * d[i] < 0)
    r = search_path(FIG2A, Q[i], Q[k], margin=0.01)
    assert not r.success and r.status == "SIGN_MISMATCH"
    j = next(j for j in range(1, 4) if d[j] * d[i] > 0)
    r = search_path(FIG2A, Q[i], Q[j], margin=10 * abs(d[i]))
    assert not r.success and r.status == "INVALID_START"


def test_wrap_around_gives_continuous_angles():
    """Start just below theta2 = pi, goal just above -pi: a short motion across the seam."""
    start = np.array([0.3, np.pi - 0.05, 1.0])
    goal = np.array([0.3 + 2 * np.pi, -np.pi + 0.05, 1.0])
    d = det_jacobian(FIG2A, np.stack([start, goal]))
    assert d[0] * d[1] > 0
    r = search_path(FIG2A, start, goal, margin=0.3 * abs(d).min())
    assert r.success
    assert r.path[-1, 1] == pytest.approx(np.pi + 0.05)  # continuous: pi - 0.05 -> pi + 0.05
    assert r.path[-1, 0] == pytest.approx(0.3)  # theta1: the nearest copy of the goal's theta1
    assert len(r.waypoints) == 2  # the direct motion across the seam is valid


@pytest.mark.parametrize("planner", PLANNERS)
def test_every_planner_solves_an_easy_problem(planner):
    Q, d, same, _ = _pairs()
    i, j = same[0]
    r = search_path(FIG2A, Q[i], Q[j], margin=0.3 * min(abs(d[i]), abs(d[j])), planner=planner, seed=2,
                    max_iterations=3000, time_limit=5.0)
    assert r.success, r.reason
    assert certify_path(FIG2A, r.path, point=forward_kinematics(FIG2A, Q[i])).certified


@pytest.mark.parametrize("kwargs", [dict(margin=0.0), dict(margin=-1.0), dict(margin=np.nan), dict(margin=True),
                                    dict(margin=0.1, planner="KPIECE1"), dict(margin=0.1, planner="PRM"),
                                    dict(margin=0.1, seed=-1),
                                    dict(margin=0.1, seed=1.5), dict(margin=0.1, time_limit=0),
                                    dict(margin=0.1, max_iterations=0), dict(margin=0.1, range=-1.0),
                                    dict(margin=0.1, range="a"), dict(margin=0.1, simplify_steps=-1),
                                    dict(margin=0.1, simplify_steps="x")])
def test_bad_arguments(kwargs):
    Q, *_ = _pairs()
    with pytest.raises(InvalidInputError):
        search_path(FIG2A, Q[0], Q[1], **kwargs)


@pytest.mark.parametrize("bad", [[0.0, 1.0], [0.0, np.inf, 1.0], "q", [[0, 0, 0]]])
def test_bad_configurations(bad):
    with pytest.raises(InvalidInputError):
        search_path(FIG2A, bad, [0.0, 1.0, 1.0], margin=0.1)


def test_same_seed_same_path_in_a_fresh_process():
    import json
    import subprocess
    import sys

    Q, d, same, _ = _pairs()
    i, j = same[0]
    m = float(0.3 * min(abs(d[i]), abs(d[j])))
    here = search_path(FIG2A, Q[i], Q[j], margin=m, seed=11, range=0.3)
    assert here.iterations > 1
    code = ("import json, numpy as np; from kinematics import Design; from planning.search import search_path; "
            f"r = search_path(Design(d3=2.0, d4=1.5, r2=1.0), np.array({Q[i].tolist()}), np.array({Q[j].tolist()}), "
            f"margin={m!r}, seed=11, range=0.3); print(json.dumps(r.path.tolist()))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert np.array_equal(np.array(json.loads(out)), here.path)

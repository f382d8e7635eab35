"""CasADi optimisation: objectives, constraints, certifiability, typed failures, bad inputs."""

import numpy as np
import pytest

from kinematics import Design, InvalidInputError, det_jacobian, solve_point
from planning.certify import certify_path
from planning.optimize import optimize_path
from planning.search import search_path

from tests._designs import HARD

FIG2A = Design(d3=2.0, d4=1.5, r2=1.0)
POINT = np.array([2.51853, 0.0, 1.70936])


@pytest.fixture(scope="module")
def planned():
    Q = solve_point(FIG2A, POINT)
    d = det_jacobian(FIG2A, Q)
    i, j = [k for k in range(4) if d[k] > 0]
    r = search_path(FIG2A, Q[i], Q[j], margin=0.3 * min(d[i], d[j]), seed=5, range=0.4)
    assert r.success
    return r


def _check(o, path0):
    assert o.success, o.status
    assert np.array_equal(o.path[0], path0[0]) and np.array_equal(o.path[-1], path0[-1])
    steps = np.linalg.norm(np.diff(o.path, axis=0), axis=1)
    assert steps.max() <= o.max_step <= 0.1
    assert (o.sign * det_jacobian(FIG2A, o.path[1:-1])).min() >= o.eps * (1 - 1e-6)
    cert = certify_path(FIG2A, o.path, point=POINT, max_step=0.1)
    assert cert.certified, cert.reason
    assert cert.intervals == cert.segments  # the step bound makes bisection unnecessary


def test_length_objective_shortens_and_stays_certifiable(planned):
    o = optimize_path(FIG2A, planned.path, objective="length")
    _check(o, planned.path)
    assert o.length < o.initial_length
    assert o.iterations > 0 and o.solve_time > 0 and o.status == "Solve_Succeeded"
    assert o.initial_path.shape == o.path.shape == (o.n_waypoints, 3)


def test_clearance_objective_moves_away_from_the_singular_set(planned):
    ol = optimize_path(FIG2A, planned.path, objective="length", n_waypoints=48)
    oc = optimize_path(FIG2A, planned.path, objective="clearance", n_waypoints=48)
    _check(oc, planned.path)
    inner = lambda o: (o.sign * det_jacobian(FIG2A, o.path[1:-1])).min()  # noqa: E731
    assert inner(oc) > inner(ol)


def test_near_a_cusp_tiny_eps_is_handled_by_scaling():
    from kinematics.cusps import find_cusps
    from planning.aspects import label_aspects
    from planning.oracle import OracleBudget, find_witness

    design = HARD[2]  # d3 = 3, just above C1: |det| ~ 1e-8 at the ends
    w = find_witness(design, find_cusps(design), label_aspects(design), budget=OracleBudget(optimize=False))
    o = optimize_path(design, w.path)
    assert o.success and o.eps < 1e-7
    assert certify_path(design, o.path, point=w.point, max_step=0.1).certified


def test_automatic_waypoints_are_capped_near_a_cusp():
    # a planner path of 2 mrad, 1.2e-5 below C4, whose ends have |det| ~ 1e-12 (too close to
    # the singular set for the ends to be proven exact solutions, but det keeps its sign along
    # it): the certifiable-step metric asks for ~1855 waypoints; beyond 1024 IPOPT's
    # iterations took seconds each (250 s for 50), so the automatic N stops at the largest
    # cached size
    from planning.certify import certify_segments

    design = Design(d3=0.7175938526256714, d4=1.0843029541896019, r2=0.3199120349359847)
    path = np.array([[-0.8475824251944246, -3.1386179780705987, 2.2940120661693335],
                     [-0.8475888404719316, -3.14064774460863, 2.2940031261619556]])
    assert certify_segments(design, path[:-1], path[1:], 1).certified.all()
    o = optimize_path(design, path, time_limit=5.0)
    assert o.n_waypoints == 1024
    if o.success:
        assert certify_segments(design, o.path[:-1], o.path[1:], o.sign).certified.all()
    else:
        assert np.array_equal(o.path, o.initial_path)


def test_wall_time_cap_is_a_typed_failure(planned):
    o = optimize_path(FIG2A, planned.path, n_waypoints=1024, time_limit=1e-6)
    assert not o.success and "WallTime" in o.status
    assert np.array_equal(o.path, o.initial_path)


def test_failures_keep_the_unoptimised_path(planned):
    o = optimize_path(FIG2A, planned.path, n_waypoints=3)
    assert not o.success and o.status == "STEP_BOUND_INFEASIBLE"
    assert o.path is o.initial_path and len(o.path) == 3
    o = optimize_path(FIG2A, planned.path, max_iter=1)
    assert not o.success and "Maximum_Iterations" in o.status
    assert np.array_equal(o.path, o.initial_path)
    crossing = np.array([[0.0, 0.3, -1.0], [0.0, 0.3, 2.5]])
    o = optimize_path(FIG2A, crossing)
    assert not o.success and o.status == "SIGN_MISMATCH"


def test_same_input_same_output(planned):
    a = optimize_path(FIG2A, planned.path, objective="clearance")
    b = optimize_path(FIG2A, planned.path, objective="clearance")
    assert np.array_equal(a.path, b.path) and a.iterations == b.iterations


@pytest.mark.parametrize("kwargs", [dict(objective="fastest"), dict(eps=0.0), dict(eps=-1.0), dict(max_step=0.0),
                                    dict(n_waypoints=2), dict(n_waypoints=10.5), dict(max_iter=0),
                                    dict(eps=True), dict(time_limit=0.0), dict(time_limit=float("nan"))])
def test_bad_arguments(planned, kwargs):
    with pytest.raises(InvalidInputError):
        optimize_path(FIG2A, planned.path, **kwargs)


def test_bad_path():
    with pytest.raises(InvalidInputError):
        optimize_path(FIG2A, [[0.0, 0.0, 0.0]])

"""planning.placement: the placed branch is checked densely with numpy FK and det J (not by the tracker's word),
and the optimum against the tracker on perturbed placements."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Design
from kinematics.chains import MDHChain
from kinematics.errors import InvalidInputError
from planning.model import as_model
from planning.placement import PlacementOptions, _casadi_fk_det, optimize_placement, swing_axes, swing_rotation
from planning.task_paths import PathError, line_path
from planning.tracking import TrackOptions, track_path

SEED = Design(d3=2.0, d4=1.5, r2=1.0)
SKEW = MDHChain(alpha=[0.0, np.deg2rad(-80.0), np.deg2rad(65.0)], d=[0.0, 1.0, 2.0], r=[0.0, 1.0, 0.4],
                point=[1.5, 0.0, 0.3], base=np.array([[0.0, -1.0, 0.0, 0.2], [0.6, 0.0, 0.8, -0.1],
                                                      [-0.8, 0.0, 0.6, 0.3], [0.0, 0.0, 0.0, 1.0]]))
#: |FK(q(s)) - R p(s) - o| allowed on the dense check, relative to the reach (the tracker's tolerance is 1e-5).
TOL_FK = 1e-4
#: Points checked between consecutive nodes of a branch.
DENSE = 20


def _dense_check(model, path, R, o, branch):
    """Between the nodes of the branch, joint interpolation stays on R p + o and det J keeps one strict sign."""
    t = np.linspace(0.0, 1.0, DENSE, endpoint=False)
    s = np.concatenate([branch.s[:-1, None] + t * np.diff(branch.s)[:, None]]).ravel()
    q = np.concatenate([branch.q[:-1, None, :] + t[:, None] * np.diff(branch.q, axis=0)[:, None, :]]).reshape(-1, 3)
    err = np.linalg.norm(model.forward(q) - (path.point(s) @ R.T + o), axis=1)
    det = model.det(q)
    assert err.max() <= TOL_FK * model.reach
    assert np.all(det > 0) or np.all(det < 0)
    return float(np.min(np.abs(det)))


@pytest.mark.parametrize("system", [SEED, SKEW], ids=["design", "skew chain with a base"])
def test_casadi_fk_and_det_equal_the_numpy_kinematics(system):
    model = as_model(system)
    fn = _casadi_fk_det(model)
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, (50, 3))
    out = np.asarray(fn.map(50)(q.T)).T
    assert np.allclose(out[:, :3], model.forward(q), atol=1e-12)
    assert np.allclose(out[:, 3], model.det(q), atol=1e-12)


@pytest.mark.parametrize("system", [SEED, SKEW], ids=["design", "skew chain with a base"])
def test_swing_axes_span_the_plane_normal_to_joint_axis_1(system):
    """dFK/dq1 is normal to axis 1 everywhere (finite differences, not the frames)."""
    model = as_model(system)
    e1, e2 = swing_axes(model)
    q = np.random.default_rng(2).uniform(-np.pi, np.pi, (2, 3))
    h = 1e-6
    d = [(model.forward(qq + [h, 0, 0]) - model.forward(qq - [h, 0, 0])) / (2 * h) for qq in q]
    axis = np.cross(d[0], d[1])
    axis /= np.linalg.norm(axis)
    assert abs(e1 @ e2) < 1e-12 and abs(np.linalg.norm(e1) - 1) < 1e-12 and abs(np.linalg.norm(e2) - 1) < 1e-12
    assert abs(e1 @ axis) < 1e-6 and abs(e2 @ axis) < 1e-6


def test_swing_rotation_is_a_rotation_about_an_axis_in_the_plane():
    e1, e2 = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])
    g = np.array([0.3, -0.5, 0.8])
    R = swing_rotation(g, e1, e2)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-14) and abs(np.linalg.det(R) - 1) < 1e-14
    axis = g[1] * e1 + g[2] * e2
    assert np.allclose(R @ axis, axis, atol=1e-14)
    angle = 2 * np.arctan2(np.linalg.norm(g[1:]), g[0])
    assert abs(np.arccos((np.trace(R) - 1) / 2) - angle) < 1e-12


def test_det_placement_improves_min_det_and_is_a_local_optimum():
    path = line_path([2.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    r = optimize_placement(SEED, path, PlacementOptions(objective="det", starts=3, samples=60))
    assert r.success and r.before is not None and np.array_equal(r.rotation, np.eye(3))
    assert r.after > r.before * 1.5
    model = as_model(SEED)
    branch = r.track.starts[r.branch]
    assert _dense_check(model, path, r.rotation, r.offset, branch) >= 0.99 * r.after
    # the tracker on perturbed offsets finds no branch with a clearly larger min |det J|
    for d in np.vstack([np.eye(3), -np.eye(3)]) * 0.02:
        tr = track_path(SEED, path.transformed(np.eye(3), r.offset + d), TrackOptions(samples=1000))
        best = max((b.min_det for b in tr.starts if b.feasible), default=0.0)
        assert best <= r.after * (1 + 1e-2)


def test_a_line_no_start_follows_is_placed_where_one_does():
    """The anchor's (1,0,0) -> (4,0,0): '0 feasible' as given (find_feasible_moveL_graph.m)."""
    path = line_path([1.0, 0.0, 0.0], [4.0, 0.0, 0.0])
    r = optimize_placement(SEED, path, PlacementOptions(objective="det", starts=8, samples=60))
    assert r.before is None
    assert r.success and r.after > 0
    _dense_check(as_model(SEED), path, r.rotation, r.offset, r.track.starts[r.branch])


def test_speed_placement_lowers_the_rms_joint_speed_with_a_rotation():
    path = line_path([2.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    r = optimize_placement(SEED, path, PlacementOptions(objective="speed", rotation=True, starts=2, samples=60))
    assert r.success and r.after < r.before
    R = r.rotation
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12) and abs(np.linalg.det(R) - 1) < 1e-12
    branch = r.track.starts[r.branch]
    _dense_check(as_model(SEED), path, R, r.offset, branch)
    # rms_speed from the branch itself: sqrt(sum |dq|^2 / ds) / length (the anchor's formula)
    rms = np.sqrt(np.sum(np.sum(np.diff(branch.q, axis=0) ** 2, axis=1) / np.diff(branch.s))) / path.length
    assert abs(rms - r.after) <= 1e-9 * max(1.0, rms)


def test_joint_limits_hold_on_the_placed_branch():
    path = line_path([2.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    free = optimize_placement(SEED, path, PlacementOptions(objective="det", starts=1, samples=40))
    q = free.track.starts[free.branch].q
    # a box around the free optimum's q1 range, shifted so that the free branch leaves it
    lo, hi = q[:, 0].min(), q[:, 0].max()
    limits = ((lo + 0.3, hi + 1.0), (-10.0, 10.0), (-10.0, 10.0))
    r = optimize_placement(SEED, path, PlacementOptions(objective="det", starts=1, samples=40, limits=limits))
    assert r.success
    qb = r.track.starts[r.branch].q
    inside = [np.all((qb[:, 0] + 2 * np.pi * k >= limits[0][0] - 1e-9) & (qb[:, 0] + 2 * np.pi * k <= limits[0][1] + 1e-9))
              for k in range(-3, 4)]
    assert any(inside)


@pytest.mark.parametrize("options", [dict(objective="clearance"), dict(starts=0), dict(margin=0.0),
                                     dict(margin=1.0), dict(samples=2), dict(limits=((1, 0), (0, 1), (0, 1)))])
def test_bad_options_are_refused(options):
    with pytest.raises(InvalidInputError):
        PlacementOptions(**options)


def test_a_path_that_is_not_a_task_path_is_refused():
    with pytest.raises(PathError):
        optimize_placement(SEED, np.zeros((3, 3)))

"""Task paths: the points, tangents, curvature bounds and lengths against finite differences and quadrature."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from planning.task_paths import (PathError, arc_path, helix_path, line_path, polyline_path, sampled_path)

#: Finite-difference tolerances (relative to the path's size).
TOL_FD = 1e-5
TOL_LENGTH = 1e-6


def _paths():
    rng = np.random.default_rng(3)
    pts = rng.normal(size=(7, 3))
    loop = np.vstack([pts[:5], pts[:1]])
    return [
        line_path((2, 0, 0), (1, 0.5, -1)),
        arc_path((1, 0, 0.5), (1.4, 0, 0.5), (0, 1, 0), 2 * np.pi),
        arc_path((0, 0, 0), (1, 0, 1), (0, 0, 2), -1.0),
        helix_path((0, 0, 0), (0.4, 0, 0), (0, 0, 1), 4 * np.pi, 0.3),
        polyline_path(pts),
        sampled_path(pts),
        sampled_path(loop),
    ]


def _numeric_length(path, n=20001):
    p = path.point(np.union1d(np.linspace(0, 1, n), path.breaks))  # corners included
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


@pytest.mark.parametrize("path", _paths(), ids=lambda p: p.kind)
def test_tangent_is_the_derivative(path):
    s = np.linspace(0.013, 0.987, 37)
    s = s[np.min(np.abs(s[:, None] - np.asarray(path.breaks)[None, :]), axis=1, initial=1.0) > 1e-3]
    h = 1e-6
    fd = (path.point(s + h) - path.point(s - h)) / (2 * h)
    assert np.max(np.abs(fd - path.tangent(s))) <= TOL_FD * max(1.0, path.length)


@pytest.mark.parametrize("path", _paths(), ids=lambda p: p.kind)
def test_accel_bound_dominates_the_second_difference(path):
    grid = np.union1d(np.linspace(0, 1, 41), path.breaks)
    for a, b in zip(grid[:-1], grid[1:]):
        s = np.linspace(a, b, 9)[1:-1]
        h = min(1e-4, (b - a) / 20)
        fd = (path.point(s + h) - 2 * path.point(s) + path.point(s - h)) / h**2
        bound = path.accel_bound(np.array([a]), np.array([b]))[0]
        assert np.max(np.linalg.norm(fd, axis=1)) <= bound * (1 + 1e-3) + 1e-3 * max(1.0, path.length)


@pytest.mark.parametrize("path", _paths(), ids=lambda p: p.kind)
def test_length_by_quadrature_and_json(path):
    assert abs(path.length - _numeric_length(path)) <= TOL_LENGTH * path.length + 1e-7
    d = json.loads(json.dumps(path.describe()))
    assert d["kind"] == path.kind and d["length"] == path.length


def test_closed_flags():
    assert arc_path((1, 0, 0.5), (1.4, 0, 0.5), (0, 1, 0), 2 * np.pi).closed
    assert not arc_path((1, 0, 0.5), (1.4, 0, 0.5), (0, 1, 0), 2 * np.pi - 1e-3).closed
    assert not line_path((0, 0, 0), (1, 0, 0)).closed
    assert not helix_path((0, 0, 0), (0.4, 0, 0), (0, 0, 1), 2 * np.pi, 0.3).closed
    assert sampled_path([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 0, 0)]).closed


@pytest.mark.parametrize("path", _paths(), ids=lambda p: p.kind)
def test_transformed_is_the_rigid_motion(path):
    th = 0.7
    R = np.array([[np.cos(th), -np.sin(th), 0], [np.sin(th), np.cos(th), 0], [0, 0, 1]])
    o = np.array([0.3, -1.0, 2.0])
    moved = path.transformed(R, o)
    s = np.linspace(0, 1, 25)
    assert np.allclose(moved.point(s), path.point(s) @ R.T + o, atol=1e-12 * (1 + path.length))
    assert moved.kind == path.kind and abs(moved.length - path.length) <= 1e-9 * path.length


@pytest.mark.parametrize("make", [
    lambda: line_path((1, 0, 0), (1, 0, 0)),
    lambda: line_path((1, np.nan, 0), (1, 0, 0)),
    lambda: line_path((1, 0), (1, 0, 0)),
    lambda: arc_path((0, 0, 0), (0, 0, 1), (0, 0, 1), 1.0),
    lambda: arc_path((0, 0, 0), (1, 0, 0), (0, 0, 0), 1.0),
    lambda: arc_path((0, 0, 0), (1, 0, 0), (0, 0, 1), 0.0),
    lambda: helix_path((0, 0, 0), (1, 0, 0), (0, 0, 1), 1.0, 0.0),
    lambda: polyline_path([(0, 0, 0)]),
    lambda: polyline_path([(0, 0, 0), (0, 0, 0), (1, 0, 0)]),
    lambda: sampled_path([(0, 0, 0), (np.inf, 0, 0)]),
    lambda: line_path((0, 0, 0), (1, 0, 0)).transformed(np.eye(3) * 2, (0, 0, 0)),
])
def test_bad_paths_raise_path_error(make):
    with pytest.raises(PathError):
        make()


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(*[st.floats(-3, 3)] * 3), min_size=2, max_size=8))
def test_polyline_and_spline_interpolate_their_points(points):
    P = np.array(points, dtype=float)
    assume(np.min(np.linalg.norm(np.diff(P, axis=0), axis=1)) > 1e-3)
    for path in (polyline_path(P), sampled_path(P)):
        knots = np.concatenate([[0.0], path.breaks, [1.0]])
        assert np.allclose(path.point(knots), P, atol=1e-9 * (1 + np.abs(P).max()))

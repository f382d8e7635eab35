"""Path conventions (planning.paths): validation, unwrapping, densifying, resampling, lengths."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import InvalidInputError
from kinematics.angles import wrap_angle
from planning.paths import (MAX_STEP, as_configuration, as_path, densify, path_length, resample, theta1_along,
                            unwrap_short)


def _polyline(seed, k=6):
    return np.cumsum(np.random.default_rng(seed).normal(size=(k, 3)), axis=0)


@pytest.mark.parametrize("bad", [[[0, 0, 0]], [[0, 0], [1, 1]], [[0, 0, np.inf], [0, 1, 1]], "abc", None,
                                 np.zeros((2, 3, 1))])
def test_as_path_refuses_malformed_paths(bad):
    with pytest.raises(InvalidInputError):
        as_path(bad)


def test_as_path_and_as_configuration_accept_lists():
    assert as_path([[0, 0, 0], [1, 2, 3]]).dtype == float
    assert as_configuration("q", [1, 2, 3]).shape == (3,)
    for bad in ([1, 2], [1, 2, np.nan], "x"):
        with pytest.raises(InvalidInputError):
            as_configuration("q", bad)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.01, 0.1, 0.7]))
def test_densify_keeps_the_polyline_and_bounds_the_steps(seed, step):
    p = _polyline(seed)
    d = densify(p, step)
    steps = np.linalg.norm(np.diff(d, axis=0), axis=1)
    assert steps.max() <= step * (1 + 1e-9)
    assert path_length(d) == pytest.approx(path_length(p), rel=1e-12)
    # every original waypoint is kept, in order
    idx = [int(np.argmin(np.linalg.norm(d - w, axis=1))) for w in p]
    assert idx == sorted(idx) and np.allclose(d[idx], p, atol=1e-12)
    assert np.array_equal(d[0], p[0]) and np.array_equal(d[-1], p[-1])


def test_densify_default_is_the_path_convention():
    d = densify(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]))
    assert np.linalg.norm(np.diff(d, axis=0), axis=1).max() <= MAX_STEP * (1 + 1e-12)
    with pytest.raises(InvalidInputError):
        densify(d, 0.0)


def test_resample_is_uniform_in_arc_length():
    p = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 3.0, 0.0]])
    r = resample(p, 5)
    assert np.allclose(np.linalg.norm(np.diff(r, axis=0), axis=1), 1.0)
    assert np.array_equal(r[0], p[0]) and np.array_equal(r[-1], p[-1])
    assert np.allclose(resample(np.zeros((3, 3)), 4), 0.0)
    with pytest.raises(InvalidInputError):
        resample(p, 1)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_unwrap_short_takes_each_step_the_short_way(seed):
    rng = np.random.default_rng(seed)
    true = np.cumsum(rng.uniform(-3.0, 3.0, size=(20, 2)), axis=0)  # steps shorter than pi
    states = wrap_angle(true)
    out = unwrap_short(true[0] + 2 * np.pi, states)
    assert np.allclose(out - 2 * np.pi, true, atol=1e-9)


def test_theta1_along_is_linear_in_the_arc_length():
    p23 = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0]])
    t1 = theta1_along(p23, 1.0, 5.0)
    assert np.allclose(t1, [1.0, 4.0, 5.0])
    assert np.allclose(theta1_along(np.zeros((3, 2)), 0.0, 1.0), [0.0, 0.5, 1.0])


def test_path_length():
    assert path_length(np.array([[0.0, 0.0, 0.0], [3.0, 4.0, 0.0], [3.0, 4.0, 1.0]])) == pytest.approx(6.0)

"""Shared fixtures and strategies of the test suite."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from kinematics import Design

# Under CI (CI=true) the examples are derandomised, so a run is reproducible;
# locally each run explores new examples (``--hypothesis-seed=N`` to replay one).
settings.register_profile(
    "project",
    max_examples=100,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=bool(os.environ.get("CI")),
)
settings.load_profile("project")

#: Relative tolerance of FK(IK(p)) = p (issue 2).
TOL_ROUND_TRIP = 1e-9


@st.composite
def designs(draw, min_r2: float = 0.02) -> Design:
    """Designs over the issue's sweep ranges, any d2, r2 of either sign away from 0."""
    d2 = draw(st.floats(0.2, 5.0))
    d3 = draw(st.floats(0.05, 5.0))
    d4 = draw(st.floats(0.05, 6.0))
    r2 = draw(st.floats(min_r2, 3.0)) * draw(st.sampled_from([-1.0, 1.0]))
    return Design(d3=d3 * d2, d4=d4 * d2, r2=r2 * d2, d2=d2)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20040701)

"""Shared fixtures and strategies of the test suite."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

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

@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20040701)

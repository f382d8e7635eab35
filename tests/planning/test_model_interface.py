"""The one planning model (planning.base.PlanningModel) and the oracle's typed evidence and options.

Independent truths: det(J) on a grid equals det(J) at each grid point (bit for bit: the grid form only
shares the cosines of each axis); the motion check's bound is sum_j A_j (k_j . D)^2 written out; the
evidence's JSON is what the typed record holds; options refuse bad values at the boundary.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from kinematics import Design
from kinematics.chains import MDHChain
from kinematics.errors import InvalidInputError
from planning.base import PlanningModel
from planning.model import as_model
from planning.options import OptimizationOptions, SearchOptions
from planning.oracle import OracleBudget, cuspidality_oracle
from planning.search import _second_derivative_bound

DESIGN = Design(d3=2.0, d4=1.5, r2=1.0)
CHAIN = MDHChain(alpha=[0.0, -1.2, 0.7], d=[0.0, 1.0, 0.8], r=[0.0, 0.3, -0.2], point=[0.9, 0.0, 0.4])
FAST = OracleBudget(sample_points=8, planner_attempts=1, optimize=False)


@pytest.mark.parametrize("system", [DESIGN, CHAIN], ids=["design", "chain"])
def test_det_grid_is_det_at_every_grid_point(system):
    model = as_model(system)
    assert isinstance(model, PlanningModel)
    theta = -np.pi + 2 * np.pi / 64 * np.arange(64)
    T2, T3 = np.meshgrid(theta, theta, indexing="ij")
    pointwise = model.det(np.stack([np.zeros_like(T2), T2, T3], axis=-1))
    assert np.array_equal(model.det_grid(theta), pointwise)


@pytest.mark.parametrize("system", [DESIGN, CHAIN], ids=["design", "chain"])
def test_motion_bound_is_the_sum_over_the_terms(system):
    amp, freq, _ = as_model(system).terms
    bound = _second_derivative_bound(as_model(system))
    rng = np.random.default_rng(3)
    for D2, D3 in rng.uniform(-np.pi, np.pi, (50, 2)):
        expected = sum(float(A) * (float(k[0]) * D2 + float(k[1]) * D3) ** 2 for A, k in zip(amp, freq))
        assert bound(D2, D3) == expected * (1 + 1e-12)


@pytest.mark.parametrize("system", [DESIGN, CHAIN], ids=["design", "chain"])
def test_evidence_reads_as_its_json(system):
    r = cuspidality_oracle(system, seed=1, budget=FAST)
    ev = r.evidence
    doc = r.as_dict()["evidence"]
    assert json.loads(json.dumps(doc)) == doc
    assert dict(ev) == doc and list(ev) == list(doc)
    assert ev.cusps == doc["cusps"] == len(doc["cusp_points"])
    assert (ev.facts is None) == isinstance(system, Design)
    assert ("design" in r.as_dict()) == isinstance(system, Design) and (r.chain is None) == isinstance(system, Design)
    if r.verdict == "cuspidal":
        assert ev.reason is None and "reason" not in doc and doc["witness_source"] == r.witness.source
    else:
        assert doc["reason"] == ev.reason and r.witness is None


def test_options_refuse_bad_values():
    with pytest.raises(InvalidInputError):
        SearchOptions(planner="PRM")
    with pytest.raises(InvalidInputError):
        SearchOptions(time_limit=0.0)
    with pytest.raises(InvalidInputError):
        SearchOptions(seed=-1)
    with pytest.raises(InvalidInputError):
        OptimizationOptions(objective="speed")
    with pytest.raises(InvalidInputError):
        OptimizationOptions(n_waypoints=2)
    assert OptimizationOptions(n_waypoints=3).n_waypoints == 3 and SearchOptions(seed=4).seed == 4

"""The joint-limits scenario (issue 17): its statements hold, checked independently of the library's limit code
(the closed-form IK and det(J) of kinematics, the box and the turns reduced here), and the recording has its
entities."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from kinematics import det_jacobian, forward_kinematics, inverse_kinematics
from kinematics.chains import CATALOGUE
from scenarios.limits_posture_change import (ARM_ENTRY, DESIGN, NAME, compute, consistent, flat, leaves_box,
                                             run_scenario)
from scenarios.readback import read_recording

#: Configurations drawn in the narrow box here (the scenario's own check draws its own, with another rng).
SAMPLES = 3000
#: Samples per segment of the dense path checks.
DENSE = 64
#: A joint value this close to a limit is on it (the library's TOL_LIMITS is 1e-9 rad).
TOL_BOX = 1e-9
#: |FK(q) - p| allowed, relative to the reach.
TOL_POINT = 1e-8


@pytest.fixture(scope="module")
def computed():
    return compute(seed=0, box_samples=500)


def _box(limits):
    return np.array([lo for lo, _ in limits]), np.array([hi for _, hi in limits])


def _dense(path: np.ndarray) -> np.ndarray:
    t = np.linspace(0.0, 1.0, DENSE)[:, None, None]
    return (path[:-1][None] + t * (path[1:] - path[:-1])[None]).reshape(-1, 3)


def _in_box(q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Whether some representative q + 2 pi k (per joint) lies in [lo, hi] (the boxes here are < 2 pi wide)."""
    r = lo + np.mod(q - lo, 2 * np.pi)
    return np.all(r <= hi + TOL_BOX, axis=-1)


def test_the_statements_hold(computed):
    assert flat(consistent(computed)) == []


def test_narrow_box_has_no_two_same_sign_solutions(computed):
    """Independently: points of configurations drawn in the narrow box never have two IK solutions of one sign of
    det(J) inside the box, so no nonsingular posture change exists within it (it would join two)."""
    narrow = computed.boxes[0]
    assert narrow.oracle.verdict == "noncuspidal" and narrow.oracle.witness is None
    lo, hi = _box(narrow.limits)
    q = np.random.default_rng(11).uniform(lo, hi, (SAMPLES, 3))
    ik = inverse_kinematics(DESIGN, forward_kinematics(DESIGN, q))
    valid = np.arange(ik.q.shape[-2])[None, :] < ik.count[:, None]
    sol = np.where(valid[..., None], ik.q, 0.0)
    inside = valid & _in_box(sol, lo, hi)
    sign = np.sign(det_jacobian(DESIGN, sol.reshape(-1, 3))).reshape(valid.shape)
    assert np.all(np.sum(inside & (sign > 0), axis=1) <= 1) and np.all(np.sum(inside & (sign < 0), axis=1) <= 1)
    assert np.all(np.sum(inside, axis=1) >= 1)  # each drawn configuration is one of its point's solutions


def test_the_witness_starts_inside_the_narrow_box_and_leaves_it(computed):
    w, narrow = computed.free.witness, computed.boxes[0]
    lo, hi = _box(narrow.limits)
    assert _in_box(w.start, lo, hi) and not _in_box(w.goal, lo, hi)
    e = computed.exit
    j = e["joint"] - 1
    assert abs(e["q"][j] - e["limit"]) <= TOL_BOX and e["limit"] == (lo[j] if e["side"] == "lower" else hi[j])
    assert np.all(np.abs(np.cos(e["path"] - w.path) - 1.0) < 1e-12)  # the same path, shifted by whole turns
    assert np.linalg.norm(forward_kinematics(DESIGN, w.start) - w.point) <= TOL_POINT * DESIGN.reach
    assert np.linalg.norm(forward_kinematics(DESIGN, w.goal) - w.point) <= TOL_POINT * DESIGN.reach


def test_leaves_box_on_a_straight_path():
    limits = [[-1.0, 1.0], [-0.5, 0.5], [0.0, 2.0]]
    out = leaves_box(np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 1.0]]), limits)
    assert out["joint"] == 2 and out["side"] == "upper" and out["limit"] == 0.5
    np.testing.assert_allclose(out["q"], [0.0, 0.5, 1.0], atol=1e-15)
    assert leaves_box(np.array([[0.0, 0.0, 1.0], [0.5, 0.2, 1.5]]), limits) is None
    assert leaves_box(np.array([[0.0, 0.0, 1.0 + 2 * np.pi], [0.0, 0.0, 2.5 + 2 * np.pi]]), limits)["side"] == "upper"


@pytest.mark.parametrize("which", ["oracle", "posture change"])
def test_wide_limits_path_inside_the_box_with_one_sign(computed, which):
    """The wide box's witness and its posture change: dense samples of every segment inside the box (no turn
    added), det(J) of one strict sign, both ends IK solutions of one point."""
    wide = computed.boxes[1]
    assert wide.oracle.verdict == "cuspidal"
    path = wide.oracle.witness.path if which == "oracle" else wide.change.path
    lo, hi = _box(wide.limits)
    dense = _dense(path)
    assert np.all((dense >= lo - TOL_BOX) & (dense <= hi + TOL_BOX))
    det = det_jacobian(DESIGN, dense)
    assert np.all(det > 0) or np.all(det < 0)
    ends = forward_kinematics(DESIGN, path[[0, -1]])
    assert np.linalg.norm(ends[0] - ends[1]) <= TOL_POINT * DESIGN.reach
    assert np.max(np.abs(np.angle(np.exp(1j * (path[-1] - path[0]))))) > 1e-3  # two distinct solutions


def test_a_contradiction_is_reported_in_its_part(computed):
    assert consistent(replace(computed, max_same_sign=2))["narrow"]
    arm = replace(computed.arm, stated_cuspidal=True)
    found = consistent(replace(computed, arm=arm))
    assert found["arm"] and not found["narrow"] and not found["wide"]
    assert computed.arm.stated_cuspidal is CATALOGUE[ARM_ENTRY].cuspidal is False


def test_the_recording_and_the_rows(tmp_path):
    rows, problems = run_scenario(tmp_path, seed=0, box_samples=500, figure=False)
    assert flat(problems) == [] and [r.consistent for r in rows] == [True, True, True]
    assert [r.verdict for r in rows] == ["noncuspidal", "cuspidal", "noncuspidal"]
    rec = read_recording(tmp_path / f"{NAME}.rrd")
    for entity in ("/joint/plane/narrow_box", "/joint/plane/wide_box", "/joint/plane/ik_solutions",
                   "/joint/plane/witness_path", "/joint/plane/exit", "/joint/plane/aspects", "/world/robot/links",
                   "/series/det/det", "/series/limits/q3_limits", "/arm/robot/links", "/arm/arc_2", "/arm/limits_3",
                   "/series/arm/J1_limits", "/info"):
        assert entity in rec.entities, entity


def test_leaves_box_from_a_waypoint_on_the_limit():
    """A path whose last inside waypoint lies on the limit (within the tolerance) leaves the box there."""
    limits = [[-1.0, 1.0], [-0.5, 0.5], [0.0, 2.0]]
    out = leaves_box(np.array([[0.0, 0.0, 1.0], [0.0, 0.5 + 5e-10, 1.0], [0.0, 0.9, 1.0]]), limits)
    assert out["joint"] == 2 and out["side"] == "upper"
    np.testing.assert_allclose(out["q"], [0.0, 0.5 + 5e-10, 1.0], atol=1e-15)
    out = leaves_box(np.array([[0.0, 0.0, 1.0], [0.0, -0.2, -1.0]]), limits)  # q3 crosses 0 first (t = 1/2)
    assert out["joint"] == 3 and out["side"] == "lower" and out["q"][2] == 0.0

"""The tracking scenario: its statements hold, checked on the recording and with the kinematics."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import forward_kinematics
from scenarios.readback import read_recording, scalar_series
from scenarios.track_posture_change import DESIGN, FRAMES, compute, consistent, run_scenario

#: |FK(q) - p| allowed for a reported configuration, relative to the reach (the tracker's tolerance is 1e-5).
TOL_POINT = 1e-4


@pytest.fixture(scope="module")
def computed():
    return compute(samples=400, starts=4, seed=0)


def test_the_statements_hold(computed):
    parts, placed = computed
    assert consistent(parts, placed) == []


def test_the_circle_changes_posture_by_the_kinematics(computed):
    loop = computed[0][1]
    p0 = loop.path.point([0.0])[0]
    changed = [b for b in loop.track.starts if b.feasible and b.posture_changed]
    assert changed and loop.path.closed
    for b in changed:
        assert np.linalg.norm(forward_kinematics(DESIGN, b.end_q) - p0) < TOL_POINT * DESIGN.reach
        assert np.linalg.norm(np.angle(np.exp(1j * (b.end_q - b.q0)))) > 1e-2


def test_the_recording_shows_each_branch(tmp_path):
    assert run_scenario(tmp_path, samples=400, starts=4, seed=0) == 0
    path = tmp_path / "track_posture_change-samples_400-starts_4-seed_0.rrd"
    rec = read_recording(path)
    for key in ("line", "loop", "placement"):
        assert f"/{key}/world/robot_0" in rec.entities and f"/{key}/section/plane/WS1" in rec.entities
    assert "/placement/world/before" in rec.entities and "/line/det/fail_0" in rec.entities
    parts, _ = compute(samples=400, starts=4, seed=0)
    for i, b in enumerate(parts[0].track.starts):
        steps, det = scalar_series(path, f"/line/det/start_{i}")
        if b.feasible:  # one sign along the whole path
            assert steps[-1] == FRAMES and (np.all(det > 0) or np.all(det < 0))
        else:  # stops at s*, where |det J| has fallen to a small fraction of its start
            assert abs(steps[-1] - b.s_fail * FRAMES) <= 1
            assert abs(det[-1, 0]) < 0.15 * abs(det[0, 0])

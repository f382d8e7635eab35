"""Numeric helpers of the recordings and the figures (scenarios.analysis, scenarios.figures)."""

from __future__ import annotations

import numpy as np
import pytest

from kinematics import Design
from kinematics.angles import wrap_angle
from kinematics.classification import classify
from kinematics.singularities import singular_curves
from scenarios import analysis, figures

#: A change of IK count between two neighbouring pixels lies within this many pixels of WS1 or WS2.
BOUNDARY_PIXELS = 1.5


@pytest.mark.parametrize("design", [Design(d3=2.0, d4=1.5, r2=1.0), Design(d3=0.5, d4=2.0, r2=0.5)],
                         ids=["domain2", "domain5"])
def test_ik_count_changes_only_across_the_singular_curves(design):
    """The counts (from the IK) change only where the singular curves (from det(J) = 0) pass."""
    g = analysis.ik_count_grid(design, 48)
    assert set(np.unique(g.counts)) == {0, 2, 4}
    curves = np.concatenate([singular_curves(design, 2049).section[n] for n in ("WS1", "WS2")])
    rho0, _, _, z1 = g.extent
    centre = lambda r, c: np.stack([rho0 + g.pixel * (c + 0.5), z1 - g.pixel * (r + 0.5)], axis=-1)  # noqa: E731
    for axis in (0, 1):
        diff = np.diff(g.counts, axis=axis) != 0
        r, c = np.nonzero(diff)
        mid = 0.5 * (centre(r, c) + centre(r + (axis == 0), c + (axis == 1)))
        dist = np.min(np.linalg.norm(mid[:, None, :] - curves[None, :, :], axis=-1), axis=1)
        assert len(dist) > 10 and np.max(dist) <= BOUNDARY_PIXELS * g.pixel


def test_ik_count_grid_refuses_a_tiny_grid():
    with pytest.raises(Exception) as exc:
        analysis.ik_count_grid(Design(d3=2.0, d4=1.5, r2=1.0), 4)
    assert type(exc.value).__name__ == "InvalidInputError"


def test_split_wrapped_and_straight_path():
    pts = np.array([[0.0, 3.0], [0.1, 3.1], [0.2, -3.1], [0.3, -3.0]])
    assert [len(p) for p in analysis.split_wrapped(pts)] == [2, 2]
    a, b = np.array([0.0, 3.0, -3.0]), np.array([0.5, -3.0, 3.0])
    path = analysis.straight_joint_path(a, b, max_step=0.05)
    np.testing.assert_allclose(path[0], a)
    np.testing.assert_allclose(wrap_angle(path[-1] - b), 0.0, atol=1e-12)
    assert np.max(np.abs(np.diff(path, axis=0))) <= 0.05 + 1e-12
    assert np.max(np.abs(path[-1] - a)) < np.pi  # the short way round
    assert analysis.sign_changes([1.0, 0.0, 2.0, -1.0, -3.0, 4.0]) == 2
    assert analysis.path_length(np.array([[0.0, 0, 0], [3.0, 4.0, 0]])) == 5.0


@pytest.mark.parametrize("item", figures.PAPER_FIGURES, ids=lambda f: f.name)
def test_paper_figure_designs(item):
    c = classify(item.design)
    assert c.agree
    assert f"domain {c.analytic_domain}" in item.caption


def test_write_paper_figures(tmp_path):
    paths = figures.write_paper_figures(tmp_path, n_rho=48)
    assert [p.name for p in paths] == [f"{f.name}.png" for f in figures.PAPER_FIGURES] + ["fig7_parameter_section.png"]
    for p in paths:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[-8:-4] == b"IEND" and len(data) > 10_000
    assert sorted(q.name for q in tmp_path.iterdir()) == sorted(p.name for p in paths)  # no temporary left

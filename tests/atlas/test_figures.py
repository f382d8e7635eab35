"""The one Figure 7 drawing: labels inside their domains (checked by classifying the labelled designs), one
colour scheme, and the scenario figure drawn by the same function."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest

from atlas.outputs import TEMPORARY_SUFFIX
from atlas.backends import InProcessBackend
from atlas.figures import (DOMAIN_COLORS, Section, figure7, figure7_figure, label_positions,
                           section_of, slices_figure)
from atlas.spec import SweepSpec, parse_axis
from atlas.sweep import run_sweep
from kinematics import Design
from kinematics.classification import classify

from ._grids import small_spec


@pytest.fixture(scope="module")
def section_result():
    spec = SweepSpec(d3=parse_axis("d3", "0.05:4:60"), d4=parse_axis("d4", "0.05:6:60"), r2=parse_axis("r2", "1"),
                     chunk=1200)
    return run_sweep(spec, None, InProcessBackend())


def test_each_label_lies_in_its_domain_by_an_independent_classification(section_result):
    labels = label_positions(section_of(section_result))
    assert set(labels) == {1, 2, 3, 4, 5}
    for k, (d3, d4, depth) in labels.items():
        assert classify(Design(d3=d3, d4=d4, r2=1.0)).numeric_domain == k, (k, d3, d4)
        assert depth > 0
    # domain 4 lies at d3 > d2 (C3 bounds it), domain 5 at d3 < d2 (C4 bounds it)
    assert labels[4][0] > 1.0 and labels[5][0] < 1.0


def test_a_label_lies_inside_a_non_convex_region_whose_centroid_is_outside():
    d3 = np.linspace(0.1, 1.0, 40)
    d4 = np.linspace(0.1, 1.0, 40)
    dom = np.full((40, 40), 2)
    dom[:8, :] = 4   # an L: a vertical bar and a horizontal bar of domain 4
    dom[:, :8] = 4
    section = Section(d2=1.0, r2=1.0, d3=d3, d4=d4, numeric=dom)
    i = lambda v, axis: int(np.argmin(np.abs(axis - v)))  # noqa: E731
    x, y, _ = label_positions(section)[4]
    assert dom[i(x, d3), i(y, d4)] == 4
    centroid = np.argwhere(dom == 4).mean(axis=0).round().astype(int)
    assert dom[tuple(centroid)] != 4  # the test's point: a centroid would have missed the region


def test_figure7_png_shows_the_domain_colours(section_result, tmp_path):
    path = figure7(section_result, tmp_path / "f.png")
    img = (matplotlib.image.imread(path)[..., :3] * 255).round().astype(int)
    assert img.shape[0] > 300
    present = {tuple(c) for c in img.reshape(-1, 3)[:: 7].tolist()}
    for k in range(1, 6):
        assert tuple(int(v) for v in DOMAIN_COLORS[k]) in present, k
    assert not list(tmp_path.glob(f"*{TEMPORARY_SUFFIX}"))


def test_disagreements_and_oracle_verdicts_are_drawn(section_result):
    s = section_of(section_result)
    s.analytic = s.numeric.copy()
    s.analytic[10, 10] = 0
    s.oracle = {"d3": np.array([0.5, 2.0]), "d4": np.array([4.0, 4.0]), "verdict": np.array(["noncuspidal",
                "noncuspidal"]), "condition7": np.array([False, True])}
    fig = figure7_figure(s)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert "numeric != analytic (1)" in labels
    assert "oracle: noncuspidal (1)" in labels and "oracle: noncuspidal (contradicts (7)) (1)" in labels


def test_slices_figure_draws_one_panel_per_section(tmp_path):
    res = run_sweep(small_spec(), None, InProcessBackend())
    path = slices_figure(res, tmp_path / "s.png", [0, 2])
    assert matplotlib.image.imread(path).shape[1] > 400


def test_the_scenario_figure_is_drawn_by_the_same_function(monkeypatch):
    from atlas import figures
    from scenarios import figures as scenario_figures

    calls = []
    real = figures.draw_figure7

    def spy(ax, section, **kw):
        calls.append(section)
        return real(ax, section, **kw)

    monkeypatch.setattr(figures, "draw_figure7", spy)
    fig = scenario_figures.parameter_section_figure(n=60)
    assert len(calls) == 1 and calls[0].numeric.shape == (60, 60)
    # its domain-4 label lies in domain 4 (the old figure put it in domain 3, at d3 ~ 1.2, d4 ~ 4.8)
    texts = {t.get_text(): t.get_position() for t in fig.axes[0].texts}
    x, y = texts["4"]
    assert classify(Design(d3=x, d4=y, r2=1.0)).numeric_domain == 4

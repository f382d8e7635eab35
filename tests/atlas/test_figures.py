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
from atlas.spec import orthogonal_grid, parse_axis
from atlas.sweep import run_sweep
from kinematics import Design
from kinematics.classification import classify

from ._grids import small_spec


@pytest.fixture(scope="module")
def section_result():
    spec = orthogonal_grid(d3=parse_axis("d3", "0.05:4:60"), d4=parse_axis("d4", "0.05:6:60"), r2=parse_axis("r2", "1"),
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


def test_domains_along_d4_has_d4_on_x_and_never_draws_a_skipped_domain():
    """x is d4 (limited near the surfaces, not 12), y the domain; at d3 < d2 the step 3 -> 5 crosses no row 4:
    every bar is horizontal, on the row of the independently classified domain of its samples."""
    from atlas.figures import domains_along_d4_figure
    from kinematics.classification import classify_batch
    from kinematics.surfaces import surfaces

    d3, r2 = 0.5, 1.0
    d4 = np.linspace(1e-3, 12.0, 1500)
    dom = classify_batch(1.0, np.full_like(d4, d3), d4, r2).numeric_domain.astype(int)
    assert {3, 5} <= set(dom.tolist()) and 4 not in set(dom.tolist())
    S = {k: float(np.ravel(v)[0]) for k, v in surfaces(1.0, np.array([d3]), r2).items()}
    fig = domains_along_d4_figure([dict(d3=d3, r2=r2, d4=d4, domain=dom, surfaces=S)])
    ax = fig.axes[0]
    assert "d_4" in ax.get_xlabel() and "d_2" in ax.get_xlabel()
    last = max([v for v in S.values() if np.isfinite(v) and v < 12] + d4[np.flatnonzero(np.diff(dom)) + 1].tolist())
    assert last < ax.get_xlim()[1] <= 1.3 * last + 1e-9 < 2.0  # the last step (C4 = 1.12) is not squashed
    bars = [ln for ln in ax.lines if ln.get_color() == "black"]
    assert bars
    for ln in bars:
        x, y = ln.get_xdata(), ln.get_ydata()
        assert y[0] == y[1]  # horizontal: no vertical connector between rows
        inside = (d4 > x[0]) & (d4 < x[1])
        assert set(dom[inside].tolist()) <= {int(y[0])}


def test_the_slices_legend_lists_every_marker_kind_drawn_in_any_panel():
    """Panels with different oracle verdicts: the merged legend names each kind once, with the summed count."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from atlas.figures import draw_figure7, merged_legend

    d3, d4 = np.linspace(0.1, 4, 30), np.linspace(0.1, 5, 30)
    dom = np.full((30, 30), 2)
    dom[:, 15:] = 3
    sections = [Section(d2=1.0, r2=1.0, d3=d3, d4=d4, numeric=dom, oracle={
        "d3": np.array([1.0, 2.0]), "d4": np.array([1.0, 4.0]), "verdict": np.array([v, v]),
        "condition7": np.array([v == "cuspidal"] * 2)}) for v in ("cuspidal", "noncuspidal", "cuspidal")]
    fig = Figure()
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 3)
    for ax, sec in zip(axes, sections):
        draw_figure7(ax, sec, legend=True, marker_scale=0.8)
    _, labels = merged_legend(axes)
    assert "oracle: cuspidal (4)" in labels and "oracle: noncuspidal (2)" in labels
    assert len(labels) == len(set(labels))


def test_a_domain_label_keeps_clear_of_the_oracle_markers():
    """With a marker at the deepest cell of a region, the label moves to a cell LABEL_CLEARANCE away."""
    from atlas.figures import LABEL_CLEARANCE

    d3, d4 = np.linspace(0.1, 1.0, 40), np.linspace(0.1, 1.0, 40)
    section = Section(d2=1.0, r2=1.0, d3=d3, d4=d4, numeric=np.full((40, 40), 3))
    x, y, _ = label_positions(section)[3]
    x2, y2, _ = label_positions(section, avoid=np.array([[x, y]]))[3]
    span = d3[-1] - d3[0]
    assert np.hypot(x2 - x, y2 - y) / span > LABEL_CLEARANCE

"""The chain atlas figure: the classes, the cuspidal boundary, and the seed's surfaces where the counts change."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from atlas.cusp_figures import (CLASS_COLORS, cusp_map_figure, cusp_classes, cusp_section_of,
                                 draw_cusp_section)
from atlas.sweep import run_sweep

from ._grids import alpha3_d4_spec, chain_axis, chain_spec


@pytest.fixture(scope="module")
def result():
    spec = chain_spec(axes=(chain_axis("alpha3", "80:100:5", degrees=True),
                                chain_axis("d4", "0.05:3.5:70")), chunk=350)
    return run_sweep(spec)


def test_classes():
    cls = cusp_classes(np.array([0, 0, 2, 4, 6, 8, 12, 3, 4]), np.array([2, 4, 4, 4, 4, 4, 4, 4, 4]),
                        np.array([0, 0, 0, 0, 0, 0, 0, 0, 2]))
    assert cls.tolist() == [1, 2, 3, 4, 5, 6, 6, 7, 0]


def _panel(sec):
    fig = Figure()
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_cusp_section(ax, sec)
    return ax


def test_the_seed_surfaces_marked_on_the_90_deg_line_lie_where_the_counts_change(result):
    sec = cusp_section_of(result)
    ax = _panel(sec)
    assert sec.x[2] == 90.0
    column = cusp_classes(sec.cusps, sec.max_iks, sec.error)[2]
    change = sec.y[:-1][np.diff(column) != 0], sec.y[1:][np.diff(column) != 0]
    step = sec.y[1] - sec.y[0]
    # the short horizontal marks on the 90 deg line (two points, same y)
    marks = [ln.get_ydata()[0] for ln in ax.lines if len(ln.get_xdata()) == 2 and ln.get_ydata()[0] == ln.get_ydata()[1]
             and abs(np.mean(ln.get_xdata()) - 90.0) < 1e-9]
    assert len(marks) >= 2  # C1 and C2 (C3 too) lie in 0.05..3.5 at d3 = 2, r2 = 1
    for y in marks:
        assert np.any((change[0] - step <= y) & (y <= change[1] + step)), y


def test_the_boundary_is_drawn_and_the_png_is_written(result, tmp_path):
    ax = _panel(cusp_section_of(result))
    assert ax.collections  # the contour cuspidal | noncuspidal
    path = cusp_map_figure(result, tmp_path / "c.png")
    img = matplotlib.image.imread(path)
    assert img.shape[0] > 400 and img.shape[1] > 600
    rgb = (img[..., :3] * 255).round().astype(int).reshape(-1, 3)
    # the noncuspidal (0 cusps, 2 IKS) and the 4-cusp colours are both on the picture
    for k in (1, 4):
        assert np.any(np.all(np.abs(rgb - CLASS_COLORS[k].astype(int)) <= 2, axis=1)), k


def test_three_axes_give_one_panel_per_slice(tmp_path):
    spec = alpha3_d4_spec(axes=alpha3_d4_spec().axes + (chain_axis("r3", "-0.2:0.2:3"),), chunk=400)
    res = run_sweep(spec)
    path = cusp_map_figure(res, tmp_path / "s.png", slices=3)
    assert matplotlib.image.imread(path).shape[1] > 1000
    assert cusp_section_of(res, 2).fixed == ("r3", pytest.approx(0.2))


def test_each_seed_mark_has_a_legend_entry_of_its_own_colour_and_its_label_hides_no_oracle_marker(result):
    """The legend draws C1..C4 in the colours of their marks (not one black line), and a mark's label keeps
    clear of every oracle marker (synthetic markers put right where a label would go beside each mark)."""
    from matplotlib.colors import to_hex

    from atlas.figures import SURFACE_STYLES

    sec = cusp_section_of(result)
    marks = {}
    probe = _panel(sec)
    for ln in probe.lines:
        x, y = ln.get_xdata(), ln.get_ydata()
        if len(x) == 2 and y[0] == y[1] and abs(np.mean(x) - 90.0) < 1e-9:
            marks[to_hex(ln.get_color())] = (float(np.max(x)), float(y[0]))
    assert len(marks) >= 2
    width = 0.025 * (sec.x[-1] - sec.x[0])
    # an oracle marker just right of every mark, where a label would go without the placement
    sec.oracle = {"x": np.array([x + 1.5 * width for x, _ in marks.values()]),
                  "y": np.array([y for _, y in marks.values()]),
                  "verdict": np.array(["cuspidal"] * len(marks)), "numeric_cuspidal": np.ones(len(marks), bool)}
    ax = _panel(sec)
    legend = {t.get_text(): to_hex(h.get_color()) for t, h in zip(ax.get_legend().get_texts(),
                                                                 ax.get_legend().legend_handles)
              if t.get_text().startswith("seed's C")}
    drawn = {name for name in SURFACE_STYLES if any(name in t for t in legend)}
    assert len(drawn) == len(marks)
    for text, color in legend.items():
        name = text.split()[1]
        assert color == to_hex(SURFACE_STYLES[name][0]), text
    fig = ax.figure
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    pts = ax.transData.transform(np.column_stack([sec.oracle["x"], sec.oracle["y"]]))
    for t in ax.texts:
        if t.get_text() in SURFACE_STYLES:
            box = t.get_window_extent(renderer)
            assert not np.any((pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1) & (pts[:, 1] >= box.y0)
                              & (pts[:, 1] <= box.y1)), t.get_text()


def test_a_band_thinner_than_the_grid_is_drawn_as_a_line():
    """Isolated cells of '8 or more cusps' along a curve become one legend line (not scattered dots)."""
    from atlas.cusp_figures import CLASS_NAMES, CuspSection

    nx, ny = 60, 50
    cusps = np.full((nx, ny), 4)
    j = (10 + 0.3 * np.arange(nx)).astype(int)
    cusps[np.arange(0, nx, 2), j[::2]] = 8  # every other column: isolated cells
    cols = {k: np.ones((nx, ny)) for k in ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")}
    cols["alpha3"] = np.full((nx, ny), 1.0)  # not the orthogonal family: no seed overlay
    sec = CuspSection("alpha3", "d4", np.linspace(60, 120, nx), np.linspace(0.1, 5, ny), cusps,
                       np.full((nx, ny), 4), np.zeros((nx, ny), int), np.ones((nx, ny), bool), cols)
    ax = _panel(sec)
    band = [ln for ln in ax.lines if ln.get_label().startswith(CLASS_NAMES[6])]
    assert band and sum(len(ln.get_xdata()) for ln in band) == nx // 2
    assert not any(t.get_text() == CLASS_NAMES[6] for t in ax.get_legend().get_texts())

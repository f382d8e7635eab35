"""The chain atlas figure: the classes, the cuspidal boundary, and the seed's surfaces where the counts change."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from atlas.chain_figures import (CLASS_COLORS, chain_atlas_figure, chain_classes, chain_section_of,
                                 draw_chain_section)
from atlas.chain_spec import ChainSweepSpec, parse_chain_axis
from atlas.chain_sweep import run_chain_sweep

from ._chain_grids import alpha3_d4_spec


@pytest.fixture(scope="module")
def result():
    spec = ChainSweepSpec(axes=(parse_chain_axis("alpha3", "80:100:5", degrees=True),
                                parse_chain_axis("d4", "0.05:3.5:70")), chunk=350)
    return run_chain_sweep(spec)


def test_classes():
    cls = chain_classes(np.array([0, 0, 2, 4, 6, 8, 12, 3, 4]), np.array([2, 4, 4, 4, 4, 4, 4, 4, 4]),
                        np.array([0, 0, 0, 0, 0, 0, 0, 0, 2]))
    assert cls.tolist() == [1, 2, 3, 4, 5, 6, 6, 7, 0]


def _panel(sec):
    fig = Figure()
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_chain_section(ax, sec)
    return ax


def test_the_seed_surfaces_marked_on_the_90_deg_line_lie_where_the_counts_change(result):
    sec = chain_section_of(result)
    ax = _panel(sec)
    assert sec.x[2] == 90.0
    column = chain_classes(sec.cusps, sec.max_iks, sec.error)[2]
    change = sec.y[:-1][np.diff(column) != 0], sec.y[1:][np.diff(column) != 0]
    step = sec.y[1] - sec.y[0]
    # the short horizontal marks on the 90 deg line (two points, same y)
    marks = [ln.get_ydata()[0] for ln in ax.lines if len(ln.get_xdata()) == 2 and ln.get_ydata()[0] == ln.get_ydata()[1]
             and abs(np.mean(ln.get_xdata()) - 90.0) < 1e-9]
    assert len(marks) >= 2  # C1 and C2 (C3 too) lie in 0.05..3.5 at d3 = 2, r2 = 1
    for y in marks:
        assert np.any((change[0] - step <= y) & (y <= change[1] + step)), y


def test_the_boundary_is_drawn_and_the_png_is_written(result, tmp_path):
    ax = _panel(chain_section_of(result))
    assert ax.collections  # the contour cuspidal | noncuspidal
    path = chain_atlas_figure(result, tmp_path / "c.png")
    img = matplotlib.image.imread(path)
    assert img.shape[0] > 400 and img.shape[1] > 600
    rgb = (img[..., :3] * 255).round().astype(int).reshape(-1, 3)
    # the noncuspidal (0 cusps, 2 IKS) and the 4-cusp colours are both on the picture
    for k in (1, 4):
        assert np.any(np.all(np.abs(rgb - CLASS_COLORS[k].astype(int)) <= 2, axis=1)), k


def test_three_axes_give_one_panel_per_slice(tmp_path):
    spec = alpha3_d4_spec(axes=alpha3_d4_spec().axes + (parse_chain_axis("r3", "-0.2:0.2:3"),), chunk=400)
    res = run_chain_sweep(spec)
    path = chain_atlas_figure(res, tmp_path / "s.png", slices=3)
    assert matplotlib.image.imread(path).shape[1] > 1000
    assert chain_section_of(res, 2).fixed == ("r3", pytest.approx(0.2))

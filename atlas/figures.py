"""Figures of an atlas: the paper's Figure 7 (a section d3, d4 at fixed r2) and slices of a volume.

:func:`draw_figure7` is the one drawing of a section, used by the atlas
(:func:`figure7`, :func:`slices_figure`) and by the scenarios' paper figures
(``scenarios.figures.parameter_section_figure``): the numeric domains coloured
(:data:`DOMAIN_COLORS`), the curves C1..C4 (eqs. 2, 4-6) over them, the
disagreements with the analytic domain and the oracle's verdicts. Each domain
is labelled at the most interior cell of its largest connected region (the
cell farthest from the region's edge), so a label always lies in its domain:
where the numerics and the paper differ (C4 separates domains 3 and 5; 4 and 5
never touch, docs/validation.md) the picture shows the numerics.

No pyplot: figures are :class:`matplotlib.figure.Figure` objects on an Agg
canvas, so nothing depends on (or changes) a global backend.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from scipy import ndimage

from kinematics.surfaces import surfaces

from .outputs import atomic_output
from .result import AtlasResult
from .verdicts import CUSPIDAL, INCONCLUSIVE, NONCUSPIDAL, contradicts

__all__ = ["DOMAIN_COLORS", "cell_extent", "DOMAIN_NAMES", "SURFACE_STYLES", "Section", "section_of", "label_positions",
           "draw_figure7", "figure7_figure", "figure7", "slices_figure", "slice_indices", "save_png",
           "one_panel_figure", "slices_grid", "finish_section_axes"]

#: RGB (0..255) of numeric domain 0 (unclassified) and 1..5.
DOMAIN_COLORS = np.array([
    (150, 150, 150),  # 0 unclassified / on a surface
    (230, 236, 245),  # 1 binary, no cusp
    (253, 205, 150),  # 2 four cusps on WS1
    (180, 222, 170),  # 3 two cusps on WS1
    (168, 196, 232),  # 4 two + two cusps
    (225, 190, 228),  # 5 quaternary, no cusp
], dtype=np.uint8)

DOMAIN_NAMES = {
    0: "unclassified",
    1: "1: binary, 0 cusps",
    2: "2: 4 cusps (WS1)",
    3: "3: 2 cusps (WS1)",
    4: "4: 2+2 cusps",
    5: "5: quaternary, 0 cusps",
}

#: Matplotlib style of the curves C1..C4 (colour, line style).
SURFACE_STYLES = {"C1": ("#1b1b1b", "-"), "C2": ("#c0392b", "-"), "C3": ("#1f4e9c", "--"), "C4": ("#6c3483", "-.")}

#: Marker and face colour of each oracle verdict.
VERDICT_STYLES = {CUSPIDAL: ("^", "white"), NONCUSPIDAL: ("o", "black"), INCONCLUSIVE: ("s", "#f1c40f")}

#: Fewest cells of a region that gets a domain label.
MIN_LABEL_CELLS = 20
#: Depth (fraction of the axes from a region's edge) below which a label is drawn small.
THIN_REGION = 0.035


@dataclass
class Section:
    """A section (d3, d4) at fixed d2, r2: the grid axes (n3,), (n4,) and the numeric domains (n3, n4).

    ``analytic`` (n3, n4) marks disagreements where given; ``oracle`` holds the
    arrays of :func:`atlas.oracle_sample.run_oracle` (d3, d4, verdict, condition7)
    of the designs in this section.
    """

    d2: float
    r2: float
    d3: np.ndarray
    d4: np.ndarray
    numeric: np.ndarray
    analytic: np.ndarray | None = None
    oracle: dict[str, np.ndarray] | None = None

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(d3 left, d3 right, d4 bottom, d4 top) of the cell edges."""
        return cell_extent(self.d3, self.d4)


def cell_extent(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float, float]:
    """(left, right, bottom, top) of the cell edges of an image over the evenly spaced centres x (n,), y (m,),
    n, m >= 2: each end half a step beyond the first and last centre."""
    hx = (x[-1] - x[0]) / (x.size - 1)
    hy = (y[-1] - y[0]) / (y.size - 1)
    return (x[0] - hx / 2, x[-1] + hx / 2, y[0] - hy / 2, y[-1] + hy / 2)


def section_of(result: AtlasResult, ir: int = 0) -> Section:
    """The section r2 = r2[ir] of an atlas sweep (with its oracle designs at that r2)."""
    spec = result.spec
    r2 = float(spec.r2.values[ir])
    oracle = None
    if result.oracle is not None:
        here = np.isclose(result.oracle["r2"], r2)
        oracle = {k: result.oracle[k][here] for k in ("d3", "d4", "verdict", "condition7")}
    return Section(d2=spec.d2, r2=r2, d3=spec.d3.values, d4=spec.d4.values,
                   numeric=result.fields["numeric_domain"][:, :, ir].astype(int),
                   analytic=result.fields["analytic_domain"][:, :, ir].astype(int), oracle=oracle)


def slice_indices(n: int, k: int) -> list[int]:
    """k indices spread evenly over 0..n-1 (all of them if k >= n)."""
    if k >= n:
        return list(range(n))
    return sorted({int(round(x)) for x in np.linspace(0, n - 1, k)})


def label_positions(section: Section, classes=range(1, 6)) -> dict[int, tuple[float, float, float]]:
    """(d3, d4, depth) of each class's label (``section.numeric == k``, k in ``classes``: the domains 1..5,
    or the topologies 1..9 of :mod:`atlas.topology_figures`): the cell of its largest connected region
    farthest from the region's edge, and that distance (``depth``) in fractions of the axes.

    Measured in fractions of the axes, a label keeps clear of the edges as drawn;
    regions of fewer than MIN_LABEL_CELLS cells get none.
    """
    out = {}
    for k in classes:
        regions, n = ndimage.label(section.numeric == k)
        if n == 0:
            continue
        sizes = np.bincount(regions.ravel())[1:]
        if sizes.max() < MIN_LABEL_CELLS:
            continue
        mask = np.pad(regions == 1 + int(np.argmax(sizes)), 1)  # the image border counts as an edge
        depth = ndimage.distance_transform_edt(mask, sampling=(1.0 / section.d3.size, 1.0 / section.d4.size))
        i, j = np.unravel_index(np.argmax(depth), depth.shape)
        out[k] = (float(section.d3[i - 1]), float(section.d4[j - 1]), float(depth[i, j]))
    return out


def _curves(section: Section, n: int = 1600) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    lo, hi = float(section.d3[0]), float(section.d3[-1])
    d3 = np.linspace(lo, hi, n)
    # the surfaces C3, C4 blow up at d3 = d2: sample densely next to it
    d3 = np.union1d(d3, section.d2 + np.array([-1, 1])[:, None] * np.geomspace(1e-4, 0.05, 60)[None, :]).ravel()
    d3 = d3[(d3 >= lo) & (d3 <= hi)]
    return d3, surfaces(section.d2, d3, section.r2)


def draw_figure7(ax, section: Section, *, legend: bool = True, title: str | None = None,
                 marker_scale: float = 1.0) -> None:
    """Draw the section on ``ax``: numeric domains, C1..C4, labels, disagreements, oracle verdicts."""
    dom = section.numeric
    extent = section.extent
    cmap = ListedColormap(DOMAIN_COLORS / 255.0)
    ax.imshow(dom.T, origin="lower", extent=extent, cmap=cmap, vmin=-0.5, vmax=5.5, interpolation="nearest",
              aspect="auto")
    d3c, S = _curves(section)
    for k, C in S.items():
        color, ls = SURFACE_STYLES[k]
        ax.plot(d3c, C, color=color, ls=ls, lw=1.6, label=k)
    for k, (x, y, depth) in label_positions(section).items():
        size = 13 if depth > THIN_REGION else 9  # a thin region (domain 1 under C1) gets a smaller label
        ax.text(x, y, str(k), ha="center", va="center", fontsize=size * marker_scale, fontweight="bold",
                color="#222222")
    if section.analytic is not None:
        D3, D4 = np.meshgrid(section.d3, section.d4, indexing="ij")
        dis = dom != section.analytic
        if np.any(dis):
            ax.scatter(D3[dis], D4[dis], marker="x", s=18 * marker_scale, c="#e31a1c", lw=1.0, zorder=5,
                       label=f"numeric != analytic ({int(dis.sum())})")
    o = section.oracle
    if o is not None and o["verdict"].size:
        verdict = o["verdict"].astype(str)
        bad = contradicts(verdict, o["condition7"])
        for v, (mk, face) in VERDICT_STYLES.items():
            for wrong in (False, True):
                m = (verdict == v) & (bad == wrong)
                if np.any(m):
                    ax.scatter(o["d3"][m], o["d4"][m], marker=mk, s=34 * marker_scale, facecolors=face,
                               edgecolors="#e31a1c" if wrong else "black", linewidths=2.2 if wrong else 1.1,
                               zorder=6, label=f"oracle: {v}" + (" (contradicts (7))" if wrong else "")
                               + f" ({int(m.sum())})")
    finish_section_axes(ax, section, extent, title,
                        [Patch(facecolor=DOMAIN_COLORS[k] / 255.0, edgecolor="#555555", label=DOMAIN_NAMES[k])
                         for k in sorted(int(k) for k in np.unique(dom))] if legend else None)


def finish_section_axes(ax, section: Section, extent, title: str | None, patches: list | None) -> None:
    """Limits ``extent`` (d3 lo, hi, d4 lo, hi), axis labels and title of a section panel; with ``patches``
    (colour patches of the classes drawn) the legend of the plotted labels and patches, right of the axes."""
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_xlabel("$d_3$" + ("" if section.d2 == 1 else f"  ($d_2$ = {section.d2:g})"))
    ax.set_ylabel("$d_4$")
    ax.set_title(title if title is not None else f"$r_2$ = {section.r2:.4g}")
    if patches is not None:
        handles, _ = ax.get_legend_handles_labels()
        ax.legend(handles=handles + patches, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)


def one_panel_figure(draw, section: Section, title: str, figsize, dpi: int) -> Figure:
    """A one-panel :class:`Figure`: ``draw(ax, section, title=title)`` (a section drawing of this package)."""
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw(ax, section, title=title)
    ax.title.set_fontsize(9.5)
    return fig


def figure7_figure(section: Section, title: str | None = None, figsize=(8.6, 5.6), dpi: int = 110) -> Figure:
    """A one-panel :class:`Figure` of :func:`draw_figure7` (default title: the grid and the disagreements)."""
    if title is None:
        n_dis = int((section.numeric != section.analytic).sum()) if section.analytic is not None else 0
        title = (f"Numeric domains of {section.d3.size} x {section.d4.size} designs, $r_2$ = {section.r2:g}: "
                 f"curves C1..C4 (eqs. 2, 4-6); {n_dis} disagreements")
    return one_panel_figure(draw_figure7, section, title, figsize, dpi)


def save_png(fig: Figure, path: str | os.PathLike, dpi: int | None = None) -> Path:
    """Write ``fig`` as a PNG at ``path``, atomically (a temporary file renamed when complete)."""
    path = Path(path)
    with atomic_output(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi if dpi is not None else fig.dpi)
    return path


def figure7(result: AtlasResult, path: str | os.PathLike, ir: int = 0, dpi: int = 110) -> Path:
    """The paper's Figure 7 from the numeric domains of the section r2 = r2[ir]; writes a PNG."""
    return save_png(figure7_figure(section_of(result, ir)), path, dpi)


def slices_grid(draw, sections: list[Section], path: str | os.PathLike, dpi: int) -> Path:
    """A grid of panels ``draw(ax, section, legend=..., marker_scale=0.6)``, three per row; writes a PNG."""
    k = len(sections)
    cols = min(3, k)
    rows = -(-k // cols)
    fig = Figure(figsize=(4.2 * cols + 2.4, 3.6 * rows), layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False)).ravel()
    for j, ax in enumerate(axes):
        if j < k:
            draw(ax, sections[j], legend=(j == cols - 1), marker_scale=0.6)
        else:
            ax.axis("off")
    return save_png(fig, path, dpi)


def slices_figure(result: AtlasResult, path: str | os.PathLike, indices: list[int], dpi: int = 90) -> Path:
    """A grid of sections of a volume at the given r2 indices; writes a PNG."""
    return slices_grid(draw_figure7, [section_of(result, i) for i in indices], path, dpi)

"""The figure of an atlas of chains: the cusp-count map of a section, with the cuspidal boundary and the seed's line.

Each panel is a section over the first two swept parameters (a third one fixed per panel):

* every chain coloured by its class (:data:`CLASS_NAMES`): 0 cusps with 2 or with 4 IK solutions
  (the seed's domains 1 and 5), 2, 4, 6, 8 or more cusps, refused (axes 1 and 2 parallel or meeting);
* the cuspidal / non-cuspidal boundary (numeric verdict: a cusp) as a thick black contour;
* where a whole column of the section is the seed's orthogonal family (e.g. alpha3 = 90 deg with
  alpha2 = -90 deg, r3 = r4 = 0) and the vertical axis is d4: that line dashed, with the seed's surfaces
  C1..C4 (eqs. 2, 4-6) at its (d2, d3, r2) marked on it, where the colours must change if the chain
  counts match the seed's domains; a section that is all orthogonal gets the curves C1..C4 instead;
* the oracle's verdicts on the sampled chains of the section (triangle: cuspidal with a certified
  witness, dot: noncuspidal, square: inconclusive, x: refused), with a red edge where the verdict
  contradicts the numeric one.

Angles are shown in degrees. No pyplot (Agg canvases, as :mod:`atlas.figures`).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib import patheffects
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from scipy import ndimage

from kinematics.surfaces import surfaces

from .figures import DOMAIN_COLORS, LENGTH_UNIT, SURFACE_STYLES, cell_extent, save_png, slice_indices, slices_grid
from .mdh import ANGLES, CHAIN_PARAMETERS
from .result import AtlasResult
from .seed_family import seed_family_mask

__all__ = ["CLASS_NAMES", "CLASS_COLORS", "CuspSection", "cusp_section_of", "cusp_classes", "draw_cusp_section",
           "cusp_map_figure", "VERDICT_MARKERS"]

#: Class of a chain in the figure: refused, 0 cusps 2 IKS, 0 cusps 4 IKS, 2, 4, 6, 8+ cusps, odd count.
CLASS_NAMES = {0: "refused (axes 1, 2 parallel / meeting)", 1: "0 cusps, 2 IKS (noncuspidal)",
               2: "0 cusps, 4 IKS (noncuspidal)", 3: "2 cusps", 4: "4 cusps", 5: "6 cusps", 6: "8 or more cusps",
               7: "odd cusp count"}
CLASS_COLORS = np.array([
    (120, 120, 120), tuple(DOMAIN_COLORS[1]), tuple(DOMAIN_COLORS[5]), tuple(DOMAIN_COLORS[3]),
    tuple(DOMAIN_COLORS[2]), (240, 128, 90), (150, 60, 60), (255, 0, 255)], dtype=np.uint8)
#: Marker and face colour of each oracle verdict.
VERDICT_MARKERS = {"cuspidal": ("^", "white"), "noncuspidal": ("o", "black"), "inconclusive": ("s", "#f1c40f"),
                   "error": ("X", "#888888")}


def _label(name: str) -> str:
    sym = {"alpha2": r"\alpha_2", "alpha3": r"\alpha_3"}.get(name, f"{name[0]}_{name[1:]}")
    return f"${sym}$" + (" (deg)" if name in ANGLES else "")


def _display(name: str, v):
    return np.degrees(v) if name in ANGLES else np.asarray(v, dtype=float)


@dataclass
class CuspSection:
    """A section over the first two swept parameters: axis names, values (display units: degrees for an
    angle), the per-chain arrays (nx, ny) and the eight chain columns (nx, ny); ``fixed``: the third swept
    parameter's name and value (display units) or None; ``oracle``: the sampled chains of the section."""

    x_name: str
    y_name: str
    x: np.ndarray
    y: np.ndarray
    cusps: np.ndarray
    max_iks: np.ndarray
    error: np.ndarray
    cuspidal: np.ndarray
    cols: dict[str, np.ndarray]
    fixed: tuple[str, float] | None = None
    oracle: dict[str, np.ndarray] | None = None

    @property
    def extent(self) -> tuple[float, float, float, float]:
        return cell_extent(self.x, self.y)


def cusp_section_of(result: AtlasResult, k: int | None = None) -> CuspSection:
    """The section at index ``k`` of the third axis (None for a two-parameter sweep)."""
    spec = result.spec
    sel = (slice(None), slice(None)) if k is None else (slice(None), slice(None), k)
    cols = {c: v[sel] for c, v in result.columns().items()}
    a0, a1 = spec.axes[0], spec.axes[1]
    fixed = None if k is None else (spec.axes[2].name, float(_display(spec.axes[2].name, spec.axes[2].values[k])))
    oracle = None
    if result.oracle is not None and result.oracle["index"].size:
        where = np.unravel_index(result.oracle["index"], spec.shape)
        m = np.ones(result.oracle["index"].size, dtype=bool) if k is None else where[2] == k
        oracle = {"x": _display(a0.name, a0.values[where[0][m]]), "y": _display(a1.name, a1.values[where[1][m]]),
                  "verdict": result.oracle["verdict"][m].astype(str),
                  "numeric_cuspidal": result.oracle["numeric_cuspidal"][m].astype(bool)}
    f = result.fields
    return CuspSection(a0.name, a1.name, _display(a0.name, a0.values), _display(a1.name, a1.values),
                        f["cusps"][sel], f["max_iks"][sel], f["error"][sel], f["cuspidal"][sel], cols, fixed, oracle)


def cusp_classes(cusps, max_iks, error) -> np.ndarray:
    """The figure class (:data:`CLASS_NAMES`) of each chain (arrays of one shape)."""
    cusps = np.asarray(cusps)
    cls = np.select([cusps == 0, cusps % 2 == 1, cusps == 2, cusps == 4, cusps == 6], [1, 7, 3, 4, 5], default=6)
    cls = np.where((cusps == 0) & (np.asarray(max_iks) == 4), 2, cls)
    return np.where(np.asarray(error) != 0, 0, cls)


def _seed_overlay(ax, sec: CuspSection) -> list:
    """The seed's orthogonal columns of the section: dashed line(s) and C1..C4 marks (module docstring)."""
    ortho = seed_family_mask(sec.cols)
    full = np.flatnonzero(ortho.all(axis=1))
    if full.size == 0:
        return []
    handles = [Line2D([], [], color="#1b1b1b", ls="--", lw=1.2, label="seed's orthogonal family")]
    d2, d3, r2 = (sec.cols[k][full, 0] for k in ("d2", "d3", "r2"))
    S = surfaces(d2, d3, r2)
    if sec.y_name != "d4":
        for i in full:
            ax.axvline(sec.x[i], color="#1b1b1b", ls="--", lw=1.2)
        return handles
    if full.size == 1:
        x0 = sec.x[full[0]]
        ax.axvline(x0, color="#1b1b1b", ls="--", lw=1.2)
        span = sec.x[-1] - sec.x[0]
        width = 0.025 * span
        o = sec.oracle
        for name, C in S.items():
            c = float(C[0])
            if math.isfinite(c) and sec.y[0] <= c <= sec.y[-1]:
                color, _ = SURFACE_STYLES[name]
                handles.append(ax.plot([x0 - width, x0 + width], [c, c], color=color, lw=2.6, solid_capstyle="butt",
                                       zorder=4, label=f"seed's {name} on that line (eqs. 2, 4-6)")[0])
                side, y = _label_place(x0, c, width, sec, o)
                ax.text(x0 + side * 1.4 * width, y, name, color=color, fontsize=9, va="center",
                        ha="left" if side > 0 else "right", fontweight="bold", zorder=7,
                        path_effects=[patheffects.withStroke(linewidth=2.5, foreground="white")])
        return handles
    for name, C in S.items():
        color, ls = SURFACE_STYLES[name]
        ax.plot(sec.x[full], C, color=color, ls=ls, lw=1.5, label=f"seed's {name}")
    return handles


def _label_place(x0: float, c: float, width: float, sec: CuspSection, o: dict | None) -> tuple[int, float]:
    """(side, y) of a mark's label: side +1 right of the line, -1 left; the first of a few places (beside the
    mark, then a little above or below it) whose box (3 mark widths from 1.4 widths off the line, 7 % of the
    axis height) holds no oracle marker, else the one with the fewest, so the label never hides one."""
    span = sec.y[-1] - sec.y[0]
    best = None
    for dy in (0.0, 0.05, -0.05, 0.09, -0.09):
        for side in (1, -1):
            y = c + dy * span
            if o is None or not o["verdict"].size:
                return side, y
            dx = side * (o["x"] - x0)
            n = int(np.count_nonzero((dx > 1.0 * width) & (dx < 4.8 * width) & (np.abs(o["y"] - y) < 0.035 * span)))
            if best is None or n < best[0]:
                best = (n, side, y)
            if n == 0:
                return side, y
    return best[1], best[2]


def _thin_band(ax, sec: CuspSection, cls: np.ndarray, k: int) -> Line2D | None:
    """Class ``k`` drawn as a line through its cells, column by column (their mean y), where it is a band
    thinner than the grid (isolated cells: mostly single-cell connected regions); None if it is not."""
    mask = cls == k
    regions, n = ndimage.label(mask)
    if n < 4 or mask.sum() > 3 * n:
        return None
    cols = np.flatnonzero(mask.any(axis=1))
    y = np.array([sec.y[mask[i]].mean() for i in cols])
    pieces = np.split(np.arange(cols.size), np.flatnonzero(np.diff(cols) > max(3, sec.x.size // 20)) + 1)
    line = None
    for p in pieces:
        line = ax.plot(sec.x[cols[p]], y[p], color=CLASS_COLORS[k] / 255.0, lw=2.2, zorder=3,
                       label=f"{CLASS_NAMES[k]}: a band thinner than the grid, drawn through its cells")[0]
    return line


def draw_cusp_section(ax, sec: CuspSection, *, legend: bool = True, title: str | None = None,
                       marker_scale: float = 1.0) -> None:
    """Draw the section on ``ax`` (module docstring)."""
    cls = cusp_classes(sec.cusps, sec.max_iks, sec.error)
    ax.imshow(cls.T, origin="lower", extent=sec.extent, cmap=ListedColormap(CLASS_COLORS / 255.0), vmin=-0.5,
              vmax=len(CLASS_COLORS) - 0.5, interpolation="nearest", aspect="auto")
    handles = []
    if sec.cuspidal.any() and not sec.cuspidal.all():
        # thin, so that a noncuspidal wedge a few cells wide still shows its colour between the two lines
        ax.contour(sec.x, sec.y, sec.cuspidal.T.astype(float), levels=[0.5], colors="black", linewidths=0.9)
        handles.append(Line2D([], [], color="black", lw=0.9, label="cuspidal | noncuspidal"))
    band = _thin_band(ax, sec, cls, 6)
    if band is not None:
        handles.append(band)
    handles += _seed_overlay(ax, sec)
    o = sec.oracle
    if o is not None and o["verdict"].size:
        for v, (mk, face) in VERDICT_MARKERS.items():
            for wrong in (False, True):
                decided = v in ("cuspidal", "noncuspidal")
                m = (o["verdict"] == v) & ((decided & ((v == "cuspidal") != o["numeric_cuspidal"])) == wrong)
                if np.any(m):
                    handles.append(ax.scatter(
                        o["x"][m], o["y"][m], marker=mk, s=34 * marker_scale, facecolors=face,
                        edgecolors="#e31a1c" if wrong else "black", linewidths=2.2 if wrong else 1.0, zorder=6,
                        label=f"oracle: {v}" + (" (contradicts the cusps)" if wrong else "") + f" ({int(m.sum())})"))
    ax.set_xlim(sec.extent[0], sec.extent[1])
    ax.set_ylim(sec.extent[2], sec.extent[3])
    unit = f" ({LENGTH_UNIT})" if np.all(sec.cols["d2"] == 1.0) else ""  # lengths: in units of d2 where d2 = 1
    ax.set_xlabel(_label(sec.x_name) + ("" if sec.x_name in ANGLES else unit))
    ax.set_ylabel(_label(sec.y_name) + ("" if sec.y_name in ANGLES else unit))
    if title is None and sec.fixed is not None:
        title = f"{_label(sec.fixed[0])} = {sec.fixed[1]:.4g}"
    if title is not None:
        ax.set_title(title, fontsize=9.5)
    if legend:
        present = [k for k in sorted(int(k) for k in np.unique(cls)) if band is None or k != 6]
        patches = [Patch(facecolor=CLASS_COLORS[k] / 255.0, edgecolor="#555555", label=CLASS_NAMES[k])
                   for k in present]
        ax.legend(handles=patches + handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8,
                  frameon=False)


def _base_text(result: AtlasResult) -> str:
    swept = set(result.spec.names)
    parts = []
    for k, v in zip(CHAIN_PARAMETERS, result.spec.base):
        if k not in swept:
            parts.append(f"{_label(k).replace(' (deg)', '')} = {float(_display(k, v)):g}" + ("°" if k in ANGLES else ""))
    return ", ".join(parts)


def cusp_map_figure(result: AtlasResult, path: str | os.PathLike, *, slices: int = 6,
                       dpi: int = 110) -> Path:
    """The cusp-count map (one panel; a third axis: ``slices`` panels over it); writes a PNG."""
    spec = result.spec
    if len(spec.axes) == 3:
        sections = [cusp_section_of(result, k) for k in slice_indices(spec.axes[2].n, slices)]
        return slices_grid(draw_cusp_section, sections, path, dpi=dpi)
    sec = cusp_section_of(result)
    fig = Figure(figsize=(9.6, 5.8), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    n_cusp = int(result.fields["cuspidal"].sum())
    draw_cusp_section(ax, sec, title=(f"Cusps of {spec.size:,} chains ({spec.shape[0]} x {spec.shape[1]}): "
                                       f"{n_cusp:,} cuspidal\nbase chain {_base_text(result)}"))
    return save_png(fig, path, dpi)

"""Figures of an atlas: the paper's Figure 7 (a section d3, d4 at fixed r2) and slices of a volume."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

from kinematics.surfaces import surfaces  # noqa: E402

from .sweep import AtlasResult  # noqa: E402

__all__ = ["DOMAIN_COLORS", "DOMAIN_NAMES", "SURFACE_STYLES", "plot_section", "figure7", "slices_figure", "slice_indices"]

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

_VERDICT_MARKERS = {"cuspidal": "^", "noncuspidal": "o", "inconclusive": "s"}


def slice_indices(n: int, k: int) -> list[int]:
    """k indices spread evenly over 0..n-1 (all of them if k >= n)."""
    if k >= n:
        return list(range(n))
    return sorted({int(round(x)) for x in np.linspace(0, n - 1, k)})


def _curves(result: AtlasResult, r2: float, n: int = 1600) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    spec = result.spec
    d3 = np.linspace(spec.d3.lo, spec.d3.hi, n)
    # the surfaces C3, C4 blow up at d3 = d2: sample densely next to it
    d3 = np.union1d(d3, spec.d2 + np.array([-1, 1])[:, None] * np.geomspace(1e-4, 0.05, 60)[None, :]).ravel()
    d3 = d3[(d3 >= spec.d3.lo) & (d3 <= spec.d3.hi)]
    return d3, surfaces(spec.d2, d3, r2)


def plot_section(ax, result: AtlasResult, ir: int = 0, *, legend: bool = True, title: str | None = None,
                 marker_scale: float = 1.0) -> None:
    """Numeric domains of the section r2 = r2[ir], C1..C4 over them, disagreements and oracle verdicts."""
    spec = result.spec
    f = result.fields
    dom = f["numeric_domain"][:, :, ir].astype(int)
    r2 = float(spec.r2.values[ir])
    h3, h4 = spec.d3.step, spec.d4.step
    extent = (spec.d3.lo - h3 / 2, spec.d3.hi + h3 / 2, spec.d4.lo - h4 / 2, spec.d4.hi + h4 / 2)
    cmap = ListedColormap(DOMAIN_COLORS / 255.0)
    ax.imshow(dom.T, origin="lower", extent=extent, cmap=cmap, vmin=-0.5, vmax=5.5, interpolation="nearest",
              aspect="auto")
    d3c, S = _curves(result, r2)
    for k, C in S.items():
        color, ls = SURFACE_STYLES[k]
        ax.plot(d3c, C, color=color, ls=ls, lw=1.6, label=k)
    # domain numbers at the median of each domain's cells
    D3, D4 = np.meshgrid(spec.d3.values, spec.d4.values, indexing="ij")
    for k in range(1, 6):
        m = dom == k
        if m.sum() >= 20:
            i = np.argmin((D3[m] - np.median(D3[m])) ** 2 / h3 ** 2 + (D4[m] - np.median(D4[m])) ** 2 / h4 ** 2)
            ax.text(D3[m][i], D4[m][i], str(k), ha="center", va="center", fontsize=13 * marker_scale,
                    fontweight="bold", color="#333333")
    dis = f["numeric_domain"][:, :, ir] != f["analytic_domain"][:, :, ir]
    if np.any(dis):
        ax.scatter(D3[dis], D4[dis], marker="x", s=18 * marker_scale, c="#e31a1c", lw=1.0, zorder=5,
                   label=f"numeric != analytic ({int(dis.sum())})")
    if result.oracle is not None and result.oracle["verdict"].size:
        o = result.oracle
        here = np.isclose(o["r2"], r2)
        cond = o["condition7"].astype(bool)
        contradicts = (o["verdict"] != "inconclusive") & ((o["verdict"] == "cuspidal") != cond)
        for v, mk in _VERDICT_MARKERS.items():
            face = {"cuspidal": "white", "noncuspidal": "black", "inconclusive": "#f1c40f"}[v]
            for bad in (False, True):
                m = here & (o["verdict"] == v) & (contradicts == bad)
                if np.any(m):
                    ax.scatter(o["d3"][m], o["d4"][m], marker=mk, s=34 * marker_scale, facecolors=face,
                               edgecolors="#e31a1c" if bad else "black", linewidths=2.2 if bad else 1.1,
                               zorder=6, label=f"oracle: {v}" + (" (contradicts (7))" if bad else "")
                               + f" ({int(m.sum())})")
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    ax.set_xlabel("$d_3$" + ("" if spec.d2 == 1 else f"  ($d_2$ = {spec.d2:g})"))
    ax.set_ylabel("$d_4$")
    ax.set_title(title if title is not None else f"$r_2$ = {r2:.4g}")
    if legend:
        handles, _ = ax.get_legend_handles_labels()
        present = sorted(int(k) for k in np.unique(dom))
        handles += [Patch(facecolor=DOMAIN_COLORS[k] / 255.0, edgecolor="#555555", label=DOMAIN_NAMES[k])
                    for k in present]
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)


def _save(fig, path: str | os.PathLike, dpi: int) -> Path:
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def figure7(result: AtlasResult, path: str | os.PathLike, ir: int = 0, dpi: int = 110) -> Path:
    """The paper's Figure 7 from the numeric domains of the section r2 = r2[ir]; writes a PNG."""
    fig, ax = plt.subplots(figsize=(8.6, 5.6))
    spec = result.spec
    n_dis = int((result.fields["numeric_domain"][:, :, ir] != result.fields["analytic_domain"][:, :, ir]).sum())
    plot_section(ax, result, ir, title=(f"Numeric domains of {spec.d3.n} x {spec.d4.n} designs, "
                                        f"$r_2$ = {spec.r2.values[ir]:g}: curves C1..C4 (eqs. 2, 4-6); "
                                        f"{n_dis} disagreements"))
    ax.title.set_fontsize(9.5)
    return _save(fig, path, dpi)


def slices_figure(result: AtlasResult, path: str | os.PathLike, indices: list[int], dpi: int = 90) -> Path:
    """A grid of sections of a volume at the given r2 indices; writes a PNG."""
    k = len(indices)
    cols = min(3, k)
    rows = -(-k // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols + 2.4, 3.6 * rows), squeeze=False)
    for j, ax in enumerate(axes.ravel()):
        if j < k:
            plot_section(ax, result, indices[j], legend=(j == cols - 1), marker_scale=0.6)
        else:
            ax.axis("off")
    return _save(fig, path, dpi)


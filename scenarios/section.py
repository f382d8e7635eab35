"""The rerun entities of a half cross-section (rho, z): regions, WS1, WS2, cusps, nodes, singular lines.

One function, :func:`half_section_entities`, shared by the scenario
recordings (under ``section/plane``) and the workspace-topology recording
(under ``WT<k>/plane``), so both draw the same geometry the same way. Every
position is in data units (rho, z), like all 2-D geometry of the recordings;
the regions raster is placed in those units by its own transform (pixel ->
data). The parent entity carries the mirror transform that makes z point up
(:mod:`scenarios.recording`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import rerun as rr

from kinematics.nodes import Node
from kinematics.singularities import SingularCurves

from .analysis import RegionGrid
from .figures import REGION_COLORS
from .palette import BLACK, BLUE, GREY, LABEL, MAGENTA, RED

__all__ = ["SectionEntity", "half_section_entities", "node_labels", "points_with_labels", "regions_entity"]


@dataclass(frozen=True)
class SectionEntity:
    """One entity of the half-section: ``name`` relative to the plane, ``what`` it shows (None: a label)."""

    name: str
    what: str | None
    archetypes: tuple


def points_with_labels(name: str, what: str, pos, color, radius: float, labels=None,
                       draw_order: float | None = None) -> list[SectionEntity]:
    """Points (k, 2) without their labels shown, and (if any) the labels in white on ``<name>/label``."""
    out = [SectionEntity(name, what, (rr.Points2D(pos, colors=[color], radii=radius, labels=labels,
                                                  show_labels=False, draw_order=draw_order),))]
    if labels is not None:
        out.append(SectionEntity(f"{name}/label", None, (rr.Points2D(
            pos, colors=[LABEL], radii=0.25 * radius, labels=labels, show_labels=True),)))
    return out


def node_labels(nodes: Sequence[Node]) -> list[str]:
    """'N1', 'N2', ...: the labels of the nodes in the views and in the text panels."""
    return [f"N{i + 1}" for i in range(len(nodes))]


def regions_entity(regions: RegionGrid) -> SectionEntity:
    """The IK count raster ``regions`` as a segmentation image placed in (rho, z) data units."""
    ctx = rr.AnnotationContext([(k, f"{k} IK solutions", (*REGION_COLORS[k], 0 if k == 0 else 255))
                                for k in range(5)])
    rho0, _, _, z1 = regions.extent
    present = sorted(int(k) for k in np.unique(regions.counts) if k)
    return SectionEntity("regions", "regions by number of IK solutions ("
                         + ", ".join(f"{k}: {'light blue' if k == 2 else 'blue'}" for k in present)
                         + "; none outside the workspace or in a hole); hover for the count",
                         (ctx, rr.SegmentationImage(regions.counts.astype(np.uint8), draw_order=-10.0),
                          rr.Transform3D(translation=[rho0, z1, 0.0], scale=[regions.pixel, -regions.pixel, 1.0])))


def half_section_entities(curves: SingularCurves, cusps: Sequence, nodes: Sequence[Node], regions: RegionGrid,
                          scale: float) -> list[SectionEntity]:
    """The static entities of a half cross-section, in (rho, z) of the design's unit.

    curves : :func:`kinematics.singularities.singular_curves` of the design; cusps : its cusps
    (objects with ``rho``, ``z``); nodes : :func:`kinematics.nodes.find_nodes`; regions : the IK
    count raster (:func:`scenarios.analysis.ik_count_grid`); scale : the design's reach (sets radii).
    """
    r = 0.004 * scale
    out = [regions_entity(regions)]
    for name, (color, cname) in (("WS1", RED), ("WS2", BLUE)):
        out.append(SectionEntity(name, f"{name} ({cname})", (rr.LineStrips2D(
            [curves.section[name]], colors=[color], radii=r, labels=[name], show_labels=False),)))
    if cusps:
        out += points_with_labels("cusps", f"the {len(cusps)} cusps ({BLACK[1]})", [[c.rho, c.z] for c in cusps],
                                  BLACK[0], 3 * r)
    if nodes:
        kinds = ", ".join(f"{lab}: {n.curves[0]} x {n.curves[1]}{' (line node)' if n.kind == 'line' else ''}"
                          for lab, n in zip(node_labels(nodes), nodes))
        # drawn below the singular-line points: a line node shows as a magenta ring round the grey point
        out += points_with_labels("nodes", f"the {len(nodes)} nodes, crossings of the image curves ({MAGENTA[1]}; "
                                  f"{kinds})", [[n.rho, n.z] for n in nodes], MAGENTA[0], 5 * r, node_labels(nodes),
                                  draw_order=25.0)
    if curves.line_points.size:
        out += points_with_labels("singular_line_points", f"images of the singular lines, P on axis 2 ({GREY[1]})",
                                  curves.line_points, GREY[0], 3 * r)
    return out

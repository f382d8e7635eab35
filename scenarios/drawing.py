"""The static picture of a scenario: rerun entities of the singular set, the target and axis 1 (no recorder).

A picture is a list of :class:`Item` (view, entity, what it shows, rerun
archetypes) that :meth:`scenarios.recording.ScenarioRecorder.log_items` logs in
order; the order sets the legend of the text panel ("What you see"). Two
descriptions of a singular set are drawn:

* the closed-form curves of the seed's design (:func:`curves_picture`, from
  :func:`kinematics.singularities.singular_curves`): WS1, WS2 and their
  preimages S1, S2, the singular lines and their image points;
* the numeric components of any 3R chain (:func:`components_picture`, from
  :func:`kinematics.chains.analyse_chain`), one entity per component ``k``:
  ``joint/plane/singular/component_k`` on the (q2, q3) square (a closed loop,
  or a line q3 = const), ``section/plane/boundary/component_k`` its image in the
  half cross-section, same colour (a part of the workspace boundary, or a single
  point), ``world/section_plane/component_k`` that image in the vertical plane
  of the target.

All 2-D geometry is in data units (rho, z) and (theta2, theta3), as in every recording.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import rerun as rr

from kinematics.angles import wrap_angle
from kinematics.singularities import SingularCurves

from .analysis import RegionGrid, SingularComponent, split_wrapped
from .bodies import Body
from .palette import BLACK, BLUE, COMPONENT_COLORS, GREEN, GREY, LABEL, MAGENTA, RED
from .section import SectionEntity, half_section_entities, points_with_labels, regions_entity, section_grid
from .view_geometry import label_offset, wrap_to

__all__ = ["Item", "Picture", "component_colors", "component_names", "components_picture", "curves_picture",
           "points", "strips"]

#: The views of a recording, by index (:func:`scenarios.recording.scenario_blueprint`).
WORLD, SECTION, JOINT = 0, 1, 2


@dataclass(frozen=True)
class Item:
    """One entity to log (static): its ``view`` (index), path, ``what`` it shows (None: left out of the legend)."""

    view: int
    entity: str
    what: str | None
    archetypes: tuple


@dataclass(frozen=True)
class Picture:
    """The static picture of one scenario: ``workspace`` (the half-section and 3-D, logged first), ``joint`` (the
    singular set on the joint square, logged after the aspects)."""

    workspace: list[Item]
    joint: list[Item]


def points(view: int, entity: str, what: str, pos, color, radius: float, labels=None) -> list[Item]:
    """Points (k, 2) or (k, 3); their labels, if any, in white on the child entity ``label``."""
    kind = rr.Points3D if np.shape(pos)[-1] == 3 else rr.Points2D
    out = [Item(view, entity, what, (kind(pos, colors=[color], radii=radius, labels=labels, show_labels=False),))]
    if labels is not None:
        out.append(Item(view, f"{entity}/label", "its label", (kind(pos, colors=[LABEL], radii=0.25 * radius,
                                                                    labels=labels, show_labels=True),)))
    return out


def strips(view: int, entity: str, what: str, pieces, color, radius: float, label: str | None = None) -> Item:
    """Line strips (each (k, 2) or (k, 3)); ``label`` on every strip (not shown: hover for it)."""
    kind = rr.LineStrips3D if np.shape(pieces[0])[-1] == 3 else rr.LineStrips2D
    return Item(view, entity, what, (kind(pieces, colors=[color], radii=radius,
                                          labels=None if label is None else [label] * len(pieces), show_labels=False),))


def _section(entities: Sequence[SectionEntity]) -> list[Item]:
    return [Item(SECTION, f"section/plane/{e.name}", e.what or "its label", e.archetypes) for e in entities]


def _target(body: Body, target: np.ndarray, radius: float, avoid) -> list[Item]:
    """The target in the half-section and in 3-D, labelled 'target'; in the half-section the label sits beside the
    point, away from the points ``avoid`` (k, 2) (rho, z) (nodes, cusps: :func:`label_offset`)."""
    here = body.section(np.asarray(target, dtype=float))
    what, scale = f"the target point ({GREEN[1]})", body.reach
    return [Item(SECTION, "section/plane/target", what, (rr.Points2D([here], colors=[GREEN[0]], radii=radius,
                                                                    labels=["target"], show_labels=False),)),
            Item(SECTION, "section/plane/target/label", "its label", (rr.Points2D(
                [here + label_offset(here, avoid, 0.09 * scale)], colors=[LABEL], radii=0.25 * radius,
                labels=["target"], show_labels=True),)),
            *points(WORLD, "world/target", what, np.asarray(target)[None], GREEN[0], 0.02 * scale, ["target"])]


def _base_axis(body: Body) -> Item:
    """The axis of joint 1 in 3-D, +-zmax about the origin of frame 1."""
    origins, directions = body.axes(np.zeros((1, 3)))
    o, u = origins[0, 0], directions[0, 0]
    return strips(WORLD, "world/base_axis", f"the axis of joint 1 ({GREY[1]})", [[o - body.zmax * u, o + body.zmax * u]],
                  GREY[0], 0.003 * body.reach)


def curves_picture(body: Body, curves: SingularCurves, cusps: list, nodes: list, regions: RegionGrid,
                   target: np.ndarray, centre) -> Picture:
    """The picture of the seed's design: the half-section (:func:`scenarios.section.half_section_entities`:
    regions, WS1, WS2, cusps, nodes, singular-line points), WS1 and WS2 in 3-D, the target; S1, S2 and the
    singular lines theta3 = +-arccos(-d3/d4) on the joint square of centre ``centre`` (2,) rad."""
    scale = body.reach
    r = 0.004 * scale
    phi = float(np.arctan2(target[1], target[0]))
    workspace = [*_section(half_section_entities(curves, cusps, nodes, regions, scale)), _base_axis(body)]
    for name, (color, cname) in (("WS1", RED), ("WS2", BLUE)):
        pts = curves.section[name]
        xyz = np.stack([pts[:, 0] * np.cos(phi), pts[:, 0] * np.sin(phi), pts[:, 1]], axis=-1)
        workspace.append(strips(WORLD, f"world/section_plane/{name}", f"{name} ({cname}) in the vertical plane of "
                                "the target", [xyz], color, 0.002 * scale, name))
    avoid = [[n.rho, n.z] for n in nodes] + [[c.rho, c.z] for c in cusps]
    workspace += _target(body, target, 4 * r, avoid)
    joint = [strips(JOINT, f"joint/plane/{name}", f"{name}, the preimage of WS{name[1]} ({cname})",
                    split_wrapped(wrap_to(curves.joint[name], centre)), color, 0.012, name)
             for name, (color, cname) in (("S1", RED), ("S2", BLUE))]
    if curves.line_theta3.size:
        c2, c3 = centre
        joint.append(strips(JOINT, "joint/plane/singular_lines", f"the singular lines theta3 = +-arccos(-d3/d4) "
                            f"({BLACK[1]})", [[[c2 - np.pi, t], [c2 + np.pi, t]]
                                             for t in c3 + wrap_angle(curves.line_theta3 - c3)], BLACK[0], 0.012,
                            "singular line"))
    return Picture(workspace, joint)


def component_names(curves: Sequence[SingularComponent]) -> list[str]:
    """'component_1', ...: the entity names of the singular components (and of their images)."""
    return [f"component_{k + 1}" for k in range(len(curves))]


def component_colors(curves: Sequence[SingularComponent]) -> list[tuple]:
    """(RGB, name) of each component, as the design recordings colour WS1 and WS2: the component whose image
    reaches farthest from the origin of the half-section (the outer boundary, like WS2) is blue, the others
    red (like the inner WS1) first, then the rest of :data:`COMPONENT_COLORS` in turn."""
    reach = [float(np.max(np.hypot(c.image[:, 0], c.image[:, 1]))) if len(c.image) else -np.inf for c in curves]
    outer = int(np.argmax(reach)) if curves else -1
    rest = [c for c in COMPONENT_COLORS if c != BLUE]
    out, k = [], 0
    for i in range(len(curves)):
        if i == outer:
            out.append(BLUE)
        else:
            out.append(rest[k % len(rest)])
            k += 1
    return out


def _describe(curve: SingularComponent) -> str:
    what = "a closed loop" if curve.kind == "loop" else f"the line q3 = {curve.torus[0][0, 1]:.4g} rad"
    return what + (", whose image is a single point" if curve.point_image else "")


def _component_images(body: Body, curves: Sequence[SingularComponent], phi: float) -> list[Item]:
    """The image of each component in the half-section and in the vertical plane of the target (azimuth phi)."""
    r, scale = 0.004 * body.reach, body.reach
    origins, directions = body.axes(np.zeros((1, 3)))
    o, u = origins[0, 0], directions[0, 0]
    e = np.array([np.cos(phi), np.sin(phi), 0.0])
    e = e - (e @ u) * u
    e /= np.linalg.norm(e)
    out = []
    for name, curve, (color, cname) in zip(component_names(curves), curves, component_colors(curves)):
        if curve.point_image:
            out += points(SECTION, f"section/plane/boundary/{name}", f"the image of singular {name} ({cname}): a "
                          "single point", curve.image[:1], color, 3 * r)
            continue
        out.append(strips(SECTION, f"section/plane/boundary/{name}", f"the image of singular {name} ({cname}), part "
                          "of the workspace boundary", [curve.image], color, r, name))
        xyz = o + curve.image[:, :1] * e + curve.image[:, 1:2] * u
        out.append(strips(WORLD, f"world/section_plane/{name}", f"the image of singular {name} ({cname}) in the "
                          "vertical plane of the target", [xyz], color, 0.002 * scale, name))
    return out


def components_picture(body: Body, curves: Sequence[SingularComponent], cusps: Sequence, nodes: Sequence | None,
                       regions: RegionGrid, target: np.ndarray, centre) -> Picture:
    """The picture of any 3R chain: regions, the images of its singular components, cusps, nodes, the target, axis
    1; every component on the joint square of centre ``centre`` (2,) rad (module docstring)."""
    r = 0.004 * body.reach
    _, rho1, z0, z1 = regions.extent
    workspace = _section([regions_entity(regions), *section_grid(rho1, max(abs(z0), abs(z1)))])
    workspace += _component_images(body, curves, float(np.arctan2(target[1], target[0])))
    if cusps:
        workspace += _section(points_with_labels("cusps", f"the {len(cusps)} cusps, triple IK solutions "
                                                 f"({BLACK[1]})", [[c.rho, c.z] for c in cusps], BLACK[0], 3 * r))
    if nodes:
        labels = [f"N{k + 1}" for k in range(len(nodes))]
        workspace += _section(points_with_labels("nodes", f"the {len(nodes)} nodes, crossings of the boundary images "
                                                 f"({MAGENTA[1]})", [[n.rho, n.z] for n in nodes], MAGENTA[0], 5 * r,
                                                 labels, draw_order=25.0))
    workspace += _target(body, target, 4 * r, [[c.rho, c.z] for c in cusps] + [[n.rho, n.z] for n in (nodes or [])])
    workspace.append(_base_axis(body))
    joint = [strips(JOINT, f"joint/plane/singular/{name}", f"singular {name} ({cname}): {_describe(curve)}",
                    [piece for t in curve.torus for piece in split_wrapped(wrap_to(t, centre))], color, 0.012, name)
             for name, curve, (color, cname) in zip(component_names(curves), curves, component_colors(curves))]
    return Picture(workspace, joint)

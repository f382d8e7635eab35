"""Logging of one scenario to a rerun recording (``.rrd``) with its blueprint.

One explicit :class:`rerun.RecordingStream` per recording (no global state),
written to a file whose default blueprint lays out five panels:

* ``/world`` (3-D): the manipulator (links, joints, joint axes, operation
  point) moving along the path on the ``step`` timeline, the end-effector
  trace, the target point, the axis of joint 1 and the singular curves WS1,
  WS2 drawn in the vertical plane through the target;
* ``/section`` (2-D): the half cross-section (rho, z) with the regions by
  number of IK solutions (a segmentation image), WS1, WS2, the cusps, the
  images of the singular lines, the target and the trace of P;
* ``/joint`` (2-D): the square (theta2, theta3) with the aspects (a
  segmentation image), S1, S2, the singular lines, the IK solutions of the
  target, the paths and the current state;
* ``/series/det`` and ``/series/joints`` (time series): det(J) and the three
  joint angles along the path;
* ``/info`` (markdown): the design, the classifications, the verdicts.

The 2-D views of rerun draw y downwards; the entities ``section/plane`` and
``joint/plane`` carry a mirror transform (scale y by -1) so that everything
below them is logged in its true coordinates (rho, z) and (theta2, theta3)
and shown with z and theta3 pointing up.

Log time is disabled, so the same inputs give the same geometry, images and series; only the
timings in `/info` (planner, CasADi, oracle, in ms) and rerun's own recording start time differ.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from kinematics import Design, det_jacobian, dh_transforms, forward_kinematics, joint_positions
from kinematics.singularities import SingularCurves

from .analysis import RegionGrid, split_wrapped
from kinematics.angles import wrap_angle
from .figures import REGION_COLORS

__all__ = ["APPLICATION_ID", "COMMON_ENTITIES", "ScenarioRecorder", "scenario_blueprint"]

APPLICATION_ID = "cuspidal3r"
TIMELINE = "step"

#: Entities present in every scenario recording (tests check them).
COMMON_ENTITIES = (
    "/info",
    "/world/robot/links",
    "/world/robot/joints",
    "/world/robot/axes",
    "/world/robot/operation_point",
    "/world/trace",
    "/world/target",
    "/section/plane/regions",
    "/section/plane/WS1",
    "/section/plane/WS2",
    "/section/plane/target",
    "/section/plane/trace",
    "/joint/plane/aspects",
    "/joint/plane/S1",
    "/joint/plane/S2",
    "/joint/plane/ik_solutions",
    "/joint/plane/state",
    "/series/det",
    "/series/joints",
)

_RED, _BLUE = (214, 39, 40), (31, 119, 180)
_GREEN, _ORANGE, _BLACK, _GREY = (44, 160, 44), (255, 127, 14), (20, 20, 20), (127, 127, 127)
_LINK, _JOINT, _MAGENTA = (230, 230, 230), (250, 200, 50), (200, 0, 200)
_ASPECT_POS = [(158, 202, 225), (107, 174, 214), (198, 219, 239), (66, 146, 198)]
_ASPECT_NEG = [(253, 187, 132), (252, 141, 89), (253, 212, 158), (241, 105, 19)]


def scenario_blueprint(design: Design, title: str, azimuth: float = 0.0) -> rrb.Blueprint:
    """The layout of a scenario recording (see the module docstring).

    ``azimuth`` (rad) is the angle of the vertical plane of the target: the 3-D
    camera looks at that plane from its side, so WS1 and WS2 drawn there show
    the same picture as the half-section view.
    """
    zmax = design.d3 + design.d4
    reach = design.reach
    centre = np.array([0.45 * reach * np.cos(azimuth), 0.45 * reach * np.sin(azimuth), 0.0])
    normal = np.array([-np.sin(azimuth), np.cos(azimuth), 0.0])
    eye = rrb.EyeControls3D(kind="Orbital", position=centre + 2.4 * reach * normal + [0.0, 0.0, 0.8 * reach],
                            look_target=centre, eye_up=[0.0, 0.0, 1.0])
    section = rrb.Spatial2DView(
        origin="/section", name="half-section (rho, z)",
        visual_bounds=rrb.VisualBounds2D(x_range=[-0.05 * design.reach, 1.05 * design.reach],
                                         y_range=[-1.05 * zmax, 1.05 * zmax]),
    )
    joint = rrb.Spatial2DView(
        origin="/joint", name="joint space (theta2, theta3)",
        visual_bounds=rrb.VisualBounds2D(x_range=[-3.3, 3.3], y_range=[-3.3, 3.3]),
    )
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial3DView(origin="/world", name=f"3-D: {title}", eye_controls=eye),
                rrb.TextDocumentView(origin="/info", name="classification and verdicts"),
                row_shares=[3, 2],
            ),
            rrb.Vertical(
                rrb.Horizontal(section, joint),
                rrb.Horizontal(
                    rrb.TimeSeriesView(origin="/series/det", name="det(J) along the path"),
                    rrb.TimeSeriesView(origin="/series/joints", name="joint angles (rad)"),
                ),
                row_shares=[3, 2],
            ),
            column_shares=[2, 3],
        ),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE),
    )


def _plane_point(point: np.ndarray) -> np.ndarray:
    return np.array([np.hypot(point[0], point[1]), point[2]])


class ScenarioRecorder:
    """Writes one scenario to ``path``; use as a context manager (closes the file on exit).

    Parameters
    ----------
    path : output .rrd file (its folder is created)
    name : scenario name (the recording id is ``<name>-seed<seed>``)
    design : the manipulator
    seed : the scenario's seed (only part of the recording id)
    title : shown in the 3-D view's title
    azimuth : angle (rad) of the target's vertical plane, for the 3-D camera
    """

    def __init__(self, path: Path, name: str, design: Design, seed: int, title: str, azimuth: float = 0.0) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.design = design
        self.scale = design.reach
        self.rec = rr.RecordingStream(APPLICATION_ID, recording_id=f"{name}-seed{seed}")
        self.rec.set_log_time_enabled(False)
        self.rec.save(str(self.path), default_blueprint=scenario_blueprint(design, title, azimuth))
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        flip = rr.Transform3D(scale=[1.0, -1.0, 1.0])
        self.rec.log("section/plane", flip, static=True)
        self.rec.log("joint/plane", flip, static=True)

    # -- life cycle -------------------------------------------------------------------------

    def close(self) -> None:
        """Flush everything and write the file's footer."""
        self.rec.flush()
        self.rec.disconnect()

    def __enter__(self) -> "ScenarioRecorder":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- static content ---------------------------------------------------------------------

    def log_info(self, markdown: str) -> None:
        self.rec.log("info", rr.TextDocument(markdown, media_type="text/markdown"), static=True)

    def log_workspace(self, curves: SingularCurves, cusps: list, regions: RegionGrid, target: np.ndarray) -> None:
        """Half-section: regions, WS1, WS2, cusps, singular-line points; and the same curves in 3-D."""
        rec, r = self.rec, 0.004 * self.scale
        ctx = rr.AnnotationContext([
            (k, f"{k} IK solutions", (*REGION_COLORS[k], 0 if k == 0 else 255)) for k in range(5)
        ])
        rho0, _, _, z1 = regions.extent
        rec.log("section/plane/regions", ctx, static=True)
        rec.log("section/plane/regions",
                rr.SegmentationImage(regions.counts.astype(np.uint8), draw_order=-10.0),
                rr.Transform3D(translation=[rho0, z1, 0.0], scale=[regions.pixel, -regions.pixel, 1.0]),
                static=True)
        for name, color in (("WS1", _RED), ("WS2", _BLUE)):
            pts = curves.section[name]
            rec.log(f"section/plane/{name}", rr.LineStrips2D([pts], colors=[color], radii=r, labels=[name],
                                                              show_labels=False), static=True)
        if cusps:
            rec.log("section/plane/cusps", rr.Points2D(
                [[c.rho, c.z] for c in cusps], colors=[_BLACK], radii=3 * r,
                labels=[f"cusp on {c.boundary}" for c in cusps], show_labels=False), static=True)
        if curves.line_points.size:
            rec.log("section/plane/singular_line_points", rr.Points2D(
                curves.line_points, colors=[_GREY], radii=3 * r,
                labels=[f"theta3 = {t:+.4f} (P on axis 2)" for t in curves.line_theta3], show_labels=False),
                static=True)
        t = _plane_point(target)
        rec.log("section/plane/target", rr.Points2D([t], colors=[_GREEN], radii=4 * r, labels=["target"]),
                static=True)
        # 3-D: the base axis, the target and WS1 / WS2 in the vertical plane through the target
        phi = float(np.arctan2(target[1], target[0]))
        zmax = self.design.d3 + self.design.d4
        rec.log("world/base_axis", rr.LineStrips3D([[[0, 0, -zmax], [0, 0, zmax]]], colors=[_GREY],
                                                   radii=0.003 * self.scale, labels=["axis of joint 1"],
                                                   show_labels=False), static=True)
        for name, color in (("WS1", _RED), ("WS2", _BLUE)):
            pts = curves.section[name]
            xyz = np.stack([pts[:, 0] * np.cos(phi), pts[:, 0] * np.sin(phi), pts[:, 1]], axis=-1)
            rec.log(f"world/section_plane/{name}", rr.LineStrips3D([xyz], colors=[color], radii=0.002 * self.scale,
                                                                   labels=[name], show_labels=False), static=True)
        rec.log("world/target", rr.Points3D([target], colors=[_GREEN], radii=0.02 * self.scale, labels=["target"]),
                static=True)

    def log_joint_space(self, curves: SingularCurves, labels: np.ndarray, signs: np.ndarray) -> None:
        """Joint space: the aspects, S1, S2 and the singular lines.

        ``labels`` (n, n) are the aspect labels of the grid points (theta2_i, theta3_j),
        theta = -pi + i 2 pi / n, 1..count (0: unresolved); ``signs[k]`` the sign of det(J)
        on aspect k (:class:`planning.aspects.AspectMap`).
        """
        rec, r = self.rec, 0.012
        n2, n3 = labels.shape
        entries, npos, nneg = [(0, "unresolved (at det(J) = 0)", (0, 0, 0, 0))], 0, 0
        for k in range(1, len(signs)):
            if signs[k] > 0:
                color, npos = _ASPECT_POS[npos % len(_ASPECT_POS)], npos + 1
            else:
                color, nneg = _ASPECT_NEG[nneg % len(_ASPECT_NEG)], nneg + 1
            entries.append((k, f"aspect {k} (det(J) {'>' if signs[k] > 0 else '<'} 0)", color))
        rec.log("joint/plane/aspects", rr.AnnotationContext(entries), static=True)
        h2, h3 = 2 * np.pi / n2, 2 * np.pi / n3
        rec.log("joint/plane/aspects", rr.SegmentationImage(np.ascontiguousarray(labels.T).astype(np.uint16),
                                                            draw_order=-10.0),
                rr.Transform3D(translation=[-np.pi - h2 / 2, -np.pi - h3 / 2, 0.0], scale=[h2, h3, 1.0]),
                static=True)
        for name, color in (("S1", _RED), ("S2", _BLUE)):
            strips = split_wrapped(curves.joint[name])
            rec.log(f"joint/plane/{name}", rr.LineStrips2D(strips, colors=[color], radii=r, labels=[name],
                                                            show_labels=False), static=True)
        if curves.line_theta3.size:
            lines = [[[-np.pi, t], [np.pi, t]] for t in curves.line_theta3]
            rec.log("joint/plane/singular_lines", rr.LineStrips2D(
                lines, colors=[_BLACK], radii=r, labels=[f"theta3 = {t:+.4f}" for t in curves.line_theta3],
                show_labels=False), static=True)

    def log_joint_points(self, entity: str, points: np.ndarray, color, labels: list[str]) -> None:
        """Points (k, 2) of the joint-space square (theta2, theta3)."""
        self.rec.log(f"joint/plane/{entity}", rr.Points2D(points, colors=[color], radii=0.05, labels=labels,
                                                           show_labels=False), static=True)

    def log_ik_solutions(self, solutions: np.ndarray, labels: list[str]) -> None:
        """The IK solutions (m, 3) of the target, as points of the joint-space square."""
        q = wrap_angle(np.asarray(solutions)[:, 1:3])
        self.rec.log("joint/plane/ik_solutions", rr.Points2D(q, colors=[_GREEN], radii=0.07, labels=labels),
                     static=True)

    def log_joint_path(self, entity: str, path: np.ndarray, color, label: str, radius: float = 0.02) -> None:
        """A joint path (k, 3) in continuous angles, drawn wrapped onto the square."""
        strips = split_wrapped(wrap_angle(np.asarray(path)[:, 1:3]))
        self.rec.log(f"joint/plane/{entity}", rr.LineStrips2D(strips, colors=[color], radii=radius,
                                                               labels=[label], show_labels=False), static=True)

    def log_section_points(self, entity: str, points: np.ndarray, colors, labels: list[str] | None = None) -> None:
        """Points (k, 2) of the half-section (rho, z)."""
        self.rec.log(f"section/plane/{entity}", rr.Points2D(points, colors=colors, radii=0.008 * self.scale,
                                                             labels=labels, show_labels=False), static=True)

    # -- the motion -------------------------------------------------------------------------

    def log_motion(self, path: np.ndarray) -> np.ndarray:
        """The manipulator moving along ``path`` (k, 3) on the ``step`` timeline; returns det(J) (k,)."""
        rec, design, s = self.rec, self.design, self.scale
        path = np.asarray(path, dtype=float)
        chain = joint_positions(design, path)
        frames = dh_transforms(design, path)
        P = forward_kinematics(design, path)
        plane = np.stack([np.hypot(P[:, 0], P[:, 1]), P[:, 2]], axis=-1)
        det = np.asarray(det_jacobian(design, path), dtype=float)
        axis_len = 0.25 * s
        axis_colors = [(120, 120, 120), (148, 103, 189), (23, 190, 207)]
        origins = [chain[:, 0], chain[:, 2], chain[:, 3]]
        for k in range(path.shape[0]):
            rec.set_time(TIMELINE, sequence=k)
            rec.log("world/robot/links", rr.LineStrips3D([chain[k]], colors=[_LINK], radii=0.012 * s))
            rec.log("world/robot/joints", rr.Points3D(chain[k, :4], colors=[_JOINT], radii=0.025 * s))
            axes = np.stack([frames[k, j, :3, 2] for j in range(3)])
            starts = np.stack([o[k] for o in origins]) - 0.5 * axis_len * axes
            rec.log("world/robot/axes", rr.Arrows3D(origins=starts, vectors=axis_len * axes, colors=axis_colors,
                                                    radii=0.006 * s, labels=["axis 1", "axis 2", "axis 3"],
                                                    show_labels=False))
            rec.log("world/robot/operation_point", rr.Points3D([P[k]], colors=[_ORANGE], radii=0.03 * s,
                                                               labels=["P"]))
            rec.log("world/trace", rr.LineStrips3D([P[: k + 1]], colors=[_ORANGE], radii=0.005 * s))
            rec.log("section/plane/trace", rr.LineStrips2D([plane[: k + 1]], colors=[_ORANGE], radii=0.006 * s))
            rec.log("section/plane/operation_point", rr.Points2D([plane[k]], colors=[_ORANGE], radii=0.02 * s))
            rec.log("joint/plane/state", rr.Points2D([wrap_angle(path[k, 1:3])], colors=[_BLACK], radii=0.06))
        steps = rr.TimeColumn(TIMELINE, sequence=np.arange(path.shape[0]))
        rec.log("series/det", rr.SeriesLines(colors=[_ORANGE], names="det(J)", widths=2.5), static=True)
        rec.send_columns("series/det", indexes=[steps], columns=rr.Scalars.columns(scalars=det))
        rec.log("series/det/zero", rr.SeriesLines(colors=[_GREY], names="det(J) = 0", widths=1), static=True)
        rec.send_columns("series/det/zero", indexes=[steps],
                         columns=rr.Scalars.columns(scalars=np.zeros(path.shape[0])))
        rec.log("series/joints", rr.SeriesLines(colors=[(120, 120, 120), (148, 103, 189), (23, 190, 207)],
                                                names=["theta1", "theta2", "theta3"], widths=2), static=True)
        rec.send_columns("series/joints", indexes=[steps], columns=rr.Scalars.columns(scalars=path))
        return det

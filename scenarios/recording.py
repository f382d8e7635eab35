"""Logging of one scenario to rerun (a ``.rrd`` file, or a viewer) with its blueprint.

The default blueprint lays out five panels:

* ``/world`` (3-D): the manipulator (links, joints, joint axes, operation
  point) moving along the path on the ``step`` timeline, the end-effector
  trace, the target point, the axis of joint 1 and the singular curves WS1,
  WS2 drawn in the vertical plane through the target;
* ``/section`` (2-D): the half cross-section (rho, z): the regions by number
  of IK solutions (a segmentation image), WS1, WS2, the cusps, the images of
  the singular lines, the target and the trace of P;
* ``/joint`` (2-D): the square (theta2, theta3): the aspects (a segmentation
  image), S1, S2, the singular lines, the IK solutions of the target, the
  paths and the current state;
* ``/series/det`` and ``/series/joints`` (time series): det(J) and the joint
  angles along the path, the legend in a band above the curves;
* ``/info`` (markdown): the design, the classifications, the verdicts, and
  "what you see": one line per entity of this recording.

Data coordinates: the entities ``section/plane`` and ``joint/plane`` carry a
mirror transform (y scaled by -1, as rerun's 2-D views draw y downwards);
everything below them is logged in (rho, z) and (theta2, theta3), so z and
theta3 point up and hovering reads real values. The rasters (regions,
aspects) are placed in those coordinates by their own transform (pixel ->
data). Labels are white text on their own entities (``.../label``), so they
stay readable on any background.

Completeness: the last entity written is the static ``/complete``, listing
every other entity of the recording; :func:`scenarios.readback.read_recording`
refuses a file without it. A file is written under a temporary name and
renamed when whole (:mod:`atlas.outputs`). Log time is disabled, so the
same inputs give the same geometry, images and series.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from atlas.outputs import temporary_path

from .analysis import split_wrapped
from .bodies import Body
from .drawing import Item, points, strips
from .palette import ASPECT_NEG, ASPECT_POS, BLACK, GREEN, GREY, ORANGE, RED, YELLOW
from .section import grid_entities
from .view_geometry import crossing_steps, joint_window, timeline_indices, torus_pieces, view_notes, wrap_to

__all__ = ["APPLICATION_ID", "COMMON_ENTITIES", "COMPLETE", "Sink", "ScenarioRecorder", "scenario_blueprint"]

APPLICATION_ID = "cuspidal3r"
TIMELINE = "step"
#: The completeness marker: written last, it lists every other entity of the recording.
COMPLETE = "/complete"

#: Entities present in every scenario recording (tests check them).
COMMON_ENTITIES = (
    "/info", COMPLETE,
    "/world/robot/links", "/world/robot/joints", "/world/robot/axes", "/world/robot/operation_point",
    "/world/robot/operation_point/label", "/world/trace", "/world/target", "/world/target/label",
    "/section/plane/regions", "/section/plane/WS1", "/section/plane/WS2", "/section/plane/target",
    "/section/plane/target/label", "/section/plane/trace", "/section/plane/operation_point",
    "/joint/plane/aspects", "/joint/plane/S1", "/joint/plane/S2", "/joint/plane/ik_solutions",
    "/joint/plane/ik_solutions/label", "/joint/plane/state",
    "/series/det", "/series/det/zero", "/series/joints",
)

_LINK = (230, 230, 230)
_AXES = [(120, 120, 120), (148, 103, 189), (23, 190, 207)]
_VIEWS = ("3-D", "half-section (rho, z)", "joint space (theta2, theta3)", "det(J) along the path", "joint angles")


def _series_axis(values: np.ndarray) -> rrb.ScalarAxis:
    """A y range with an empty band above the data (a third of its span) for the legend."""
    lo, hi = float(np.min(values)), float(np.max(values))
    span = max(hi - lo, 1e-9 * max(1.0, abs(hi)))
    return rrb.ScalarAxis(range=(lo - 0.05 * span, hi + 0.45 * span), zoom_lock=False)


def scenario_blueprint(body: Body, title: str, azimuth: float, det: np.ndarray,
                       path: np.ndarray, joint_centre=(0.0, 0.0)) -> rrb.Blueprint:
    """The layout of a scenario recording (module docstring).

    ``azimuth`` (rad) is the angle of the target's vertical plane: the 3-D camera looks at it
    from its side. ``det`` (k,) and ``path`` (k, 3) set the time series' y ranges. ``body``: the
    manipulator (:func:`scenarios.bodies.body_of`). ``joint_centre`` (2,) rad: the centre of the joint view's
    square (:func:`joint_window`).
    """
    c2, c3 = (float(v) for v in joint_centre)
    zmax, reach = body.zmax, body.reach
    centre = np.array([0.45 * reach * np.cos(azimuth), 0.45 * reach * np.sin(azimuth), 0.0])
    normal = np.array([-np.sin(azimuth), np.cos(azimuth), 0.0])
    eye = rrb.EyeControls3D(kind="Orbital", position=centre + 2.4 * reach * normal + [0.0, 0.0, 0.8 * reach],
                            look_target=centre, eye_up=[0.0, 0.0, 1.0])
    section = rrb.Spatial2DView(origin="/section", name=_VIEWS[1], visual_bounds=rrb.VisualBounds2D(
        x_range=[-0.05 * reach, 1.05 * reach], y_range=[-1.05 * zmax, 1.05 * zmax]))
    joint = rrb.Spatial2DView(origin="/joint", name=_VIEWS[2], visual_bounds=rrb.VisualBounds2D(  # y: -theta3
        x_range=[c2 - 3.3, c2 + 3.3], y_range=[-c3 - 3.3, -c3 + 3.3]))
    legend = rrb.PlotLegend(corner=rrb.components.Corner2D.LeftTop, visible=True)
    det_view = rrb.TimeSeriesView(origin="/series/det", name=_VIEWS[3], plot_legend=legend,
                                  axis_y=_series_axis(np.append(det, 0.0)))
    joints_view = rrb.TimeSeriesView(origin="/series/joints", name=_VIEWS[4] + " (rad)", plot_legend=legend,
                                     axis_y=_series_axis(path))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(rrb.Spatial3DView(origin="/world", name=f"3-D: {title}", eye_controls=eye),
                         rrb.TextDocumentView(origin="/info", name="classification and verdicts"), row_shares=[3, 2]),
            rrb.Vertical(rrb.Horizontal(section, joint), rrb.Horizontal(det_view, joints_view), row_shares=[3, 2]),
            column_shares=[2, 3]),
        rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE))


@dataclass(frozen=True)
class Sink:
    """Where a recording goes.

    path : the .rrd file (written under a temporary name, renamed when whole); None when streaming
    script_args : rerun's script options (``rr.script_add_args``); with ``connect``, ``serve`` or
        ``stdout`` set the recording is streamed by ``rr.script_setup`` instead of written to ``path``
    token : tag of the temporary file name (:func:`atlas.outputs.temporary_path`)
    """

    path: Path | None
    script_args: argparse.Namespace | None = None
    token: str | None = None

    @property
    def streams(self) -> bool:
        a = self.script_args
        return a is not None and bool(a.connect or a.serve or a.stdout)


def _script_options(args: argparse.Namespace | None, save: Path | None) -> argparse.Namespace:
    ns = argparse.Namespace(headless=True, connect=False, serve=False, url=None, save=None, stdout=False)
    if args is not None:
        ns = argparse.Namespace(**{**vars(ns), **{k: getattr(args, k) for k in vars(ns) if hasattr(args, k)}})
    if save is not None:
        ns.connect = ns.serve = ns.stdout = False
        ns.save = str(save)
    return ns


def _copy_to_stdout(path: Path) -> None:
    """The bytes of ``path`` on standard output (BrokenPipeError when the reader has gone away)."""
    out = sys.stdout.buffer if sys.stdout is not None else None
    if out is None:
        raise OSError("standard output is closed: --stdout cannot write the recording")
    with open(path, "rb") as source:
        shutil.copyfileobj(source, out, 1 << 16)
    out.flush()


class ScenarioRecorder:
    """Records one scenario; a context manager: the file is renamed to its final name only on success.

    name : scenario name (recording id ``<name>-seed<seed>``); body : the manipulator
    (:func:`scenarios.bodies.body_of`); title : the 3-D view's title;
    azimuth : angle (rad) of the target's vertical plane; motion : (k, 3) the path of the timeline, of which
    ``waypoints`` (:func:`timeline_indices`) are shown; ``centre``: the joint view's (:func:`joint_window`).
    """

    def __init__(self, sink: Sink, name: str, body: Body, seed: int, title: str, azimuth: float,
                 motion: np.ndarray) -> None:
        self.body = body
        self.sink, self.scale = sink, self.body.reach
        self.path_det = np.asarray(self.body.det(np.asarray(motion, dtype=float)), dtype=float)
        self.waypoints = timeline_indices(len(motion))
        self.motion = np.asarray(motion, dtype=float)[self.waypoints]
        self.det = self.path_det[self.waypoints]
        self.centre = joint_window(self.motion)
        self.legend: list[tuple[int, str, str]] = []  # (view index, entity, what it shows)
        self._tmp = None
        # --stdout: written to a temporary file, then copied to standard output when whole (rerun's own
        # stdout sink blocks forever, deaf to SIGTERM, when the reader goes away: `| head -c 100`)
        self._stdout = bool(getattr(sink.script_args, "stdout", False))
        if self._stdout and sink.path is None:
            fd, name = tempfile.mkstemp(suffix=".rrd")
            os.close(fd)
            self._tmp = Path(name)
        elif not sink.streams or self._stdout:
            self._tmp = temporary_path(sink.path, sink.token)
            self._tmp.parent.mkdir(parents=True, exist_ok=True)
        blueprint = scenario_blueprint(self.body, title, azimuth, self.det, self.motion, self.centre)
        self.rec = rr.script_setup(_script_options(sink.script_args, self._tmp), APPLICATION_ID,
                                   recording_id=f"{name}-seed{seed}", default_blueprint=blueprint)
        self.rec.set_log_time_enabled(False)
        self.rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        flip = rr.Transform3D(scale=[1.0, -1.0, 1.0])
        self.rec.log("section/plane", flip, static=True)
        self.rec.log("joint/plane", flip, static=True)

    # -- life cycle -------------------------------------------------------------------------

    def __enter__(self) -> "ScenarioRecorder":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.rec.log(COMPLETE.lstrip("/"), rr.AnyValues(entities=sorted({"/" + e for _, e, _ in self.legend}
                                                                           | {"/info"})), static=True)
        self.rec.flush()
        if self._tmp is None:
            return
        self.rec.disconnect()
        if self._stdout:
            try:
                if exc_type is None:
                    _copy_to_stdout(self._tmp)
            finally:
                self._tmp.unlink(missing_ok=True)
            return
        if exc_type is None:
            os.replace(self._tmp, self.sink.path)
        else:
            self._tmp.unlink(missing_ok=True)

    def _log(self, view: int, entity: str, what: str | None, *archetypes, static: bool = True) -> None:
        self.rec.log(entity, *archetypes, static=static)
        if what is not None and all(e != entity for _, e, _ in self.legend):
            self.legend.append((view, entity, what))

    def log_items(self, items: list[Item]) -> None:
        """Static entities (:mod:`scenarios.drawing`, e.g. a :class:`scenarios.drawing.Picture`), in order."""
        for item in items:
            self._log(item.view, item.entity, item.what, *item.archetypes)

    def _points(self, view: int, entity: str, what: str, pos, color, radius: float, labels=None,
                static: bool = True) -> None:
        """Points (k, 2) or (k, 3); their labels, if any, in white on the child entity ``label``."""
        for item in points(view, entity, what, pos, color, radius, labels):
            self._log(view, item.entity, item.what, *item.archetypes, static=static)

    def _strips(self, view: int, entity: str, what: str, pieces, color, radius: float, label: str | None = None):
        self.log_items([strips(view, entity, what, pieces, color, radius, label)])

    # -- the text panel ---------------------------------------------------------------------

    def what_you_see(self) -> str:
        """Markdown: for each view, one line per entity of this recording (``entity``: what it shows)."""
        lines = ["## What you see"]
        for v, view in enumerate(_VIEWS):
            rows = [f"  * `/{e}`: {what}" for k, e, what in self.legend if k == v and not e.endswith("/label")]
            if rows:
                lines += [f"* **{view}**", *rows]
        lines += view_notes(len(self.waypoints), len(self.path_det), self.centre)
        lines.append("* Labels are white. Hover an item for its logged values, in rho, z or theta2, theta3 in the "
                     "2-D views (their vertical axis is mirrored so that z and theta3 point up: the tooltip's "
                     "'Hover position' line reads -z or -theta3). Scrub the `step` timeline to move the manipulator.")
        return "\n".join(lines)

    def log_info(self, markdown: str) -> None:
        """The text panel: ``markdown`` followed by :meth:`what_you_see` (log it after everything else)."""
        self.rec.log("info", rr.TextDocument(markdown + "\n\n" + self.what_you_see(), media_type="text/markdown"),
                     static=True)

    # -- static content (the singular set and the target: scenarios.drawing, logged by log_items) ----------

    def log_aspects(self, labels: np.ndarray, signs: np.ndarray) -> None:
        """The aspects of the joint-space square as a segmentation image.

        ``labels`` (n, n): aspect labels of the grid points (theta2_i, theta3_j), theta = -pi + i 2 pi / n,
        1..count (0: unresolved); ``signs[k]``: sign of det(J) on aspect k (planning.aspects.AspectMap).
        """
        n2, n3 = labels.shape
        entries, npos, nneg = [(0, "unresolved (at det(J) = 0)", (0, 0, 0, 0))], 0, 0
        for k in range(1, len(signs)):
            if signs[k] > 0:
                color, npos = ASPECT_POS[npos % len(ASPECT_POS)], npos + 1
            else:
                color, nneg = ASPECT_NEG[nneg % len(ASPECT_NEG)], nneg + 1
            entries.append((k, f"aspect {k} (det(J) {'>' if signs[k] > 0 else '<'} 0)", color))
        h2, h3 = 2 * np.pi / n2, 2 * np.pi / n3
        # the grid (theta = -pi + i h) rolled by whole cells so that it starts at the window's left / bottom edge
        s2, s3 = int(round(self.centre[0] / h2)), int(round(self.centre[1] / h3))
        labels = np.roll(np.asarray(labels), (-s2, -s3), axis=(0, 1))
        x0, y0 = -np.pi + s2 * h2, -np.pi + s3 * h3
        self._log(2, "joint/plane/aspects", f"the {len(signs) - 1} aspects (cool colours: det(J) > 0, warm "
                  "colours: det(J) < 0); hover for the label", rr.AnnotationContext(entries),
                  rr.SegmentationImage(np.ascontiguousarray(labels.T).astype(np.uint16), draw_order=-10.0),
                  rr.Transform3D(translation=[x0 - h2 / 2, y0 - h3 / 2, 0.0], scale=[h2, h3, 1.0]))
        t2, t3 = (c + 0.5 * np.pi * np.arange(-2, 3) for c in self.centre)
        for item in grid_entities(t2, t3, "theta2", "theta3", (t2[0], t2[-1], t3[0], t3[-1]), 0.006,
                                  pi_units=True):
            self._log(2, f"joint/plane/{item.name}", item.what, *item.archetypes)

    def log_ik_solutions(self, solutions: np.ndarray, labels: list[str]) -> None:
        """The IK solutions (m, 3) of the target, as points of the joint-space square."""
        self._points(2, "joint/plane/ik_solutions", f"the IK solutions of the target, {labels[0]}..{labels[-1]} "
                     f"({GREEN[1]})", wrap_to(np.asarray(solutions)[:, 1:3], self.centre), GREEN[0], 0.07, labels)

    def log_joint_points(self, entity: str, what: str, points: np.ndarray, color, labels: list[str]) -> None:
        """Points (k, 2) of the joint-space square (theta2, theta3); ``color`` is (RGB, name)."""
        self._log(2, f"joint/plane/{entity}", f"{what} ({color[1]})", rr.Points2D(
            wrap_to(points, self.centre), colors=[color[0]], radii=0.05, labels=labels, show_labels=False))

    def log_joint_path(self, entity: str, what: str, path: np.ndarray, color, radius: float = 0.02) -> None:
        """A joint path (k, 3) in continuous angles, drawn wrapped onto the square; ``color`` is (RGB, name)."""
        self._strips(2, f"joint/plane/{entity}", f"{what} ({color[1]})", split_wrapped(
            wrap_to(np.asarray(path)[:, 1:3], self.centre)), color[0], radius, what)

    def log_joint_segments(self, entity: str, what: str, segments: np.ndarray, color, label: str) -> None:
        """Segments (e, 2, 2) of [-pi, pi)^2, each drawn the short way round the torus, cut where it leaves the
        square and continued from the opposite edge (:func:`torus_pieces`), so no piece sticks out."""
        self._strips(2, f"joint/plane/{entity}", f"{what} ({color[1]})", torus_pieces(segments, self.centre),
                     color[0], 0.005, label)

    def log_section_points(self, entity: str, what: str, points: np.ndarray, colors, labels: list[str]) -> None:
        """Points (k, 2) of the half-section (rho, z); ``colors`` (k, 3) or one RGB."""
        self._log(1, f"section/plane/{entity}", what, rr.Points2D(
            points, colors=colors, radii=0.008 * self.scale, labels=labels, show_labels=False))

    # -- the motion -------------------------------------------------------------------------

    def log_motion(self, what: str) -> np.ndarray:
        """The manipulator moving along the motion (``what`` it is) on the ``step`` timeline (its waypoints
        :attr:`waypoints`, at most MAX_STEPS + 1); returns det(J) (k,) at every waypoint of the whole motion."""
        body, s, path = self.body, self.scale, self.motion
        chain, (origins, directions) = body.links(path), body.axes(path)
        P = body.forward(path)
        plane = body.section(P)
        axis_len = 0.25 * s
        for k in range(path.shape[0]):
            self.rec.set_time(TIMELINE, sequence=k)
            self._log(0, "world/robot/links", "links (white)", rr.LineStrips3D([chain[k]], colors=[_LINK],
                                                                               radii=0.012 * s), static=False)
            self._log(0, "world/robot/joints", f"joints ({YELLOW[1]})", rr.Points3D(
                chain[k, :-1], colors=[YELLOW[0]], radii=0.025 * s), static=False)
            starts = origins[k] - 0.5 * axis_len * directions[k]
            self._log(0, "world/robot/axes", "joint axes 1, 2, 3 (grey, purple, cyan arrows)", rr.Arrows3D(
                origins=starts, vectors=axis_len * directions[k], colors=_AXES, radii=0.006 * s,
                labels=["axis 1", "axis 2", "axis 3"], show_labels=False), static=False)
            self._points(0, "world/robot/operation_point", f"the operation point P ({ORANGE[1]})", P[k][None],
                         ORANGE[0], 0.03 * s, ["P"], static=False)
            self._log(0, "world/trace", f"the trace of P ({ORANGE[1]})", rr.LineStrips3D(
                [P[: k + 1]], colors=[ORANGE[0]], radii=0.005 * s), static=False)
            self._log(1, "section/plane/trace", f"the trace of P along {what} ({ORANGE[1]})", rr.LineStrips2D(
                [plane[: k + 1]], colors=[ORANGE[0]], radii=0.006 * s), static=False)
            self._log(1, "section/plane/operation_point", f"P now ({ORANGE[1]})", rr.Points2D(
                [plane[k]], colors=[ORANGE[0]], radii=0.02 * s), static=False)
            self._log(2, "joint/plane/state", f"the current state on {what} ({BLACK[1]})", rr.Points2D(
                [wrap_to(path[k, 1:3], self.centre)], colors=[BLACK[0]], radii=0.06), static=False)
        steps = rr.TimeColumn(TIMELINE, sequence=np.arange(path.shape[0]))
        for entity, what, style, values in (
                ("series/det", f"det(J) along {what} ({ORANGE[1]})",
                 rr.SeriesLines(colors=[ORANGE[0]], names="det(J)", widths=2.5), self.det),
                ("series/det/zero", f"the line det(J) = 0 ({GREY[1]})",
                 rr.SeriesLines(colors=[GREY[0]], names="det(J) = 0", widths=1), np.zeros(path.shape[0])),
                ("series/joints", "theta1, theta2, theta3 (grey, purple, cyan), rad, continuous",
                 rr.SeriesLines(colors=_AXES, names=["theta1", "theta2", "theta3"], widths=2), path)):
            self._log(3 if entity.startswith("series/det") else 4, entity, what, style)
            self.rec.send_columns(entity, indexes=[steps], columns=rr.Scalars.columns(scalars=values))
        self.log_det_crossings()
        return self.path_det

    def log_det_crossings(self) -> None:
        """Red points on det(J) = 0 in the det(J) plot where det(J) changes sign (:func:`crossing_steps`)."""
        at = crossing_steps(self.det)
        if at.size:
            self._log(3, "series/det/crossings", f"where det(J) changes sign ({RED[1]} points on det(J) = 0)",
                      rr.SeriesPoints(colors=[RED[0]], names="det(J) changes sign", markers="circle", marker_sizes=6))
            self.rec.send_columns("series/det/crossings", indexes=[rr.TimeColumn(TIMELINE, sequence=at)],
                                  columns=rr.Scalars.columns(scalars=np.zeros(at.size)))

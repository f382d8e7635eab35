"""The recording and the figure of :mod:`scenarios.limits_posture_change` (rerun, matplotlib).

Views (blueprint, left to right):

* ``/world`` (3-D): the Fig. 2a design changing posture along the wide box's certified path on the ``step``
  timeline, the trace of its point P, the target, and the arm drawn at each IK solution of the target (green:
  inside the narrow box, grey: outside); below it, ``/series/det``: det(J) along the path and the line 0;
* ``/joint`` (2-D, degrees): the torus square (q2, q3): the aspects, S1, S2, the cusps, the narrow (red) and
  wide (green) limit boxes, the IK solutions of the target, the unlimited witness path and the wide box's
  certified path, where the witness path leaves the narrow box, and the current state; below it,
  ``/series/limits``: q2 and q3 along the path with the narrow box's limits;
* ``/arm`` (3-D): the IRB 2400 (URDF) swept through each arm joint's range in turn, the arcs of its wrist centre
  with the limit values as labels, the wrist centres reachable within the limits; below it, ``/series/arm``:
  the three joint angles of the sweep with their limits;
* ``/info`` (markdown): the verdicts first, then each part and what each entity shows.

The 2-D view carries a mirror transform (``joint/plane``: y scaled by -1), so q3 points up and hovering reads
degrees. Log time is disabled; the file is written under a temporary name and renamed when whole; its last
entity, ``/complete``, lists every other (:func:`scenarios.readback.read_recording`).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from atlas.outputs import temporary_path
from kinematics.angles import wrap_angle
from kinematics.cusps import find_cusps
from kinematics.singularities import singular_curves

from .analysis import split_wrapped
from .bodies import body_of
from .limits_text import info_markdown
from .palette import ASPECT_NEG, ASPECT_POS, BLACK, BLUE, GREEN, GREY, LABEL, MAGENTA, ORANGE, RED, VIOLET, YELLOW
from .section import grid_entities

__all__ = ["FRAMES", "TIMELINE", "write_figure", "write_recording"]

TIMELINE = "step"
#: Frames of the timeline (the posture change and the arm's sweep, 1/3 of them per joint).
FRAMES = 120
_JOINT_COLORS = ((120, 120, 120), (148, 103, 189), (23, 190, 207))
_LINK = (230, 230, 230)


class _Logged:
    """A RecordingStream that remembers the entities logged and what each shows (for ``/complete`` and the
    text panel's legend)."""

    def __init__(self, stream):
        self.stream, self.legend = stream, {}

    def log(self, entity: str, what: str | None, *args, **kwargs):
        if what is not None:
            self.legend.setdefault("/" + entity, what)
        self.stream.log(entity, *args, **kwargs)

    def send_columns(self, entity: str, what: str, *args, **kwargs):
        self.legend.setdefault("/" + entity, what)
        self.stream.send_columns(entity, *args, **kwargs)

    def set_time(self, *args, **kwargs):
        self.stream.set_time(*args, **kwargs)


def _deg(q) -> np.ndarray:
    return np.rad2deg(np.asarray(q, dtype=float))


def _wrapped_deg(q) -> np.ndarray:
    return (_deg(q) + 180.0) % 360.0 - 180.0


def _rectangle(limits: list) -> np.ndarray:
    (a, b), (c, d) = _deg(limits[1]), _deg(limits[2])
    return np.array([[a, c], [b, c], [b, d], [a, d], [a, c]])


def _resample(path: np.ndarray, n: int) -> np.ndarray:
    """``n`` configurations along a waypoint path (k, 3), evenly spaced in joint-space length."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    t = np.linspace(0.0, s[-1], n)
    return np.stack([np.interp(t, s, path[:, j]) for j in range(3)], axis=1)


def _sweep(limits: list, frames: int) -> np.ndarray:
    """The arm's sweep (frames, 3): each joint in turn from its lower to its upper limit, the others at 0."""
    per = frames // 3
    q = np.zeros((3 * per, 3))
    for j, (lo, hi) in enumerate(limits):
        q[j * per:(j + 1) * per, j] = np.linspace(lo, hi, per)
    return q


def _axis(*values, band: float = 0.45) -> rrb.ScalarAxis:
    """A y range over ``values`` with an empty band above them (``band`` times their span) for the legend."""
    v = np.concatenate([np.ravel(x) for x in values])
    lo, hi = float(v.min()), float(v.max())
    span = max(hi - lo, 1e-9)
    return rrb.ScalarAxis(range=(lo - 0.05 * span, hi + band * span), zoom_lock=False)


def _blueprint(c, reach: float) -> rrb.Blueprint:
    """The layout (module docstring); ``reach``: the arm's (its 3-D camera)."""
    motion = np.zeros((1, 3)) if c.motion is None else c.motion
    det_axis = _axis(body_of(c.design).det(motion), 0.0)
    limits_axis = _axis(_deg(motion[:, 1:]), _deg(c.boxes[0].limits[1:]), band=1.1)  # a tall legend: 7 lines
    arm_axis = _axis(_deg(c.arm.limits), band=1.3)  # 9 lines
    legend = rrb.PlotLegend(corner=rrb.components.Corner2D.LeftTop, visible=True)
    eye = rrb.EyeControls3D(kind="Orbital", position=[0.5, -7.0, 3.0], look_target=[0.8, 0.0, 0.0],
                            eye_up=[0.0, 0.0, 1.0])
    arm_eye = rrb.EyeControls3D(kind="Orbital", position=[1.3 * reach, -1.7 * reach, 1.2 * reach],
                                look_target=[0.0, 0.0, 0.5 * reach], eye_up=[0.0, 0.0, 1.0])
    joint = rrb.Spatial2DView(origin="/joint", name="joint space (q2, q3), deg: limit boxes, aspects",
                              visual_bounds=rrb.VisualBounds2D(x_range=[-185.0, 0.0], y_range=[-190.0, 100.0]))
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Vertical(rrb.Spatial3DView(origin="/world", name="3-D: Fig. 2a design, posture change", eye_controls=eye),
                     rrb.TimeSeriesView(origin="/series/det", name="det(J) along the posture change",
                                        plot_legend=legend, axis_y=det_axis), row_shares=[3, 2]),
        rrb.Vertical(joint, rrb.TimeSeriesView(origin="/series/limits", name="q2, q3 (deg) along it, narrow limits",
                                               plot_legend=legend, axis_y=limits_axis), row_shares=[3, 2]),
        rrb.Vertical(rrb.Spatial3DView(origin="/arm", name=f"3-D: {c.arm.robot.robot} within its URDF limits",
                                       eye_controls=arm_eye),
                     rrb.TimeSeriesView(origin="/series/arm", name="arm joints (deg) and their limits",
                                        plot_legend=legend, axis_y=arm_axis), row_shares=[3, 2]),
        rrb.TextDocumentView(origin="/info", name="verdicts and what you see"),
        column_shares=[1.0, 1.15, 1.0, 1.05]),
        rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(state="collapsed", timeline=TIMELINE))


def _labelled(rec: _Logged, entity: str, what: str | None, pos, color, radius: float, labels, offset=None) -> None:
    """Points with their labels in white on the child entity ``label`` (readable on any background), the labels
    moved by ``offset`` (data units) off the points they name."""
    kind = rr.Points3D if np.shape(pos)[-1] == 3 else rr.Points2D
    at = np.asarray(pos, dtype=float) + (0.0 if offset is None else np.asarray(offset, dtype=float))
    rec.log(entity, what, kind(pos, colors=[color], radii=radius, labels=labels, show_labels=False), static=True)
    rec.log(f"{entity}/label", None, kind(at, colors=[LABEL], radii=0.3 * radius, labels=labels, show_labels=True),
            static=True)


def _aspects(rec: _Logged, amap) -> None:
    n = amap.labels.shape[0]
    entries, npos, nneg = [(0, "unresolved (at det(J) = 0)", (0, 0, 0, 0))], 0, 0
    for k in range(1, len(amap.signs)):
        if amap.signs[k] > 0:
            color, npos = ASPECT_POS[npos % len(ASPECT_POS)], npos + 1
        else:
            color, nneg = ASPECT_NEG[nneg % len(ASPECT_NEG)], nneg + 1
        entries.append((k, f"aspect {k} (det(J) {'>' if amap.signs[k] > 0 else '<'} 0)", color))
    h = 360.0 / n
    rec.log("joint/plane/aspects", f"the {amap.count} aspects of the torus (blue: det(J) > 0, orange: det(J) < 0)",
            rr.AnnotationContext(entries),
            rr.SegmentationImage(np.ascontiguousarray(np.asarray(amap.labels).T).astype(np.uint16), draw_order=-10.0),
            rr.Transform3D(translation=[-180.0 - h / 2, -180.0 - h / 2, 0.0], scale=[h, h, 1.0]), static=True)


def _joint_static(rec: _Logged, c) -> None:
    """The joint-space view's static content (module docstring)."""
    narrow, wide = c.boxes
    rec.log("joint/plane", None, rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
    _aspects(rec, c.aspects)
    ticks = np.arange(-180.0, 181.0, 90.0)
    for item in grid_entities(ticks, ticks, "q2", "q3", (-180.0, 180.0, -180.0, 180.0), 0.4):
        rec.log(f"joint/plane/{item.name}", item.what, *item.archetypes, static=True)
    curves = singular_curves(c.design, 1025)
    for name, color in (("S1", RED), ("S2", BLUE)):
        rec.log(f"joint/plane/{name}", f"{name}: det(J) = 0 ({color[1]})", rr.LineStrips2D(
            split_wrapped(_deg(curves.joint[name]), jump=180.0), colors=[color[0]], radii=0.8), static=True)
    cusps = np.array([_wrapped_deg(cp.q[1:3]) for cp in find_cusps(c.design)])
    _labelled(rec, "joint/plane/cusps", f"the cusps' (q2, q3) ({BLACK[1]})", cusps, BLACK[0], 2.5,
              ["cusp"] * len(cusps), offset=[-20.0, -4.0])
    for part, color in ((narrow, RED), (wide, GREEN)):
        rec.log(f"joint/plane/{part.key}_box", f"the {part.key} limits of joints 2 and 3 ({color[1]} rectangle)",
                rr.LineStrips2D([_rectangle(part.limits)], colors=[color[0]], radii=1.0,
                                labels=[f"{part.key} limits"], show_labels=False), static=True)
    corner = _rectangle(narrow.limits)[2]
    _labelled(rec, "joint/plane/narrow_box/name", None, [corner + [4.0, 6.0]], RED[0], 0.1,
              ["narrow limits: " + ", ".join(f"q{j} [{_deg(narrow.limits[j - 1])[0]:.0f}, "
                                             f"{_deg(narrow.limits[j - 1])[1]:.0f}]" for j in (2, 3))])
    q = narrow.solutions
    sign = narrow.signs
    labels = [f"IK {k + 1}: det {'+' if s > 0 else '-'}, {'inside' if i else 'outside'}"
              for k, (s, i) in enumerate(zip(sign, narrow.inside))]
    _labelled(rec, "joint/plane/ik_solutions", f"the target's IK solutions ({GREEN[1]}: inside the narrow box, "
              f"{GREY[1]}: outside)", _wrapped_deg(q[:, 1:3]), GREY[0], 3.0, labels, offset=[22.0, 5.0])
    rec.log("joint/plane/ik_solutions", None, rr.Points2D(_wrapped_deg(q[:, 1:3]), colors=[
        GREEN[0] if i else GREY[0] for i in narrow.inside], radii=3.0, labels=labels, show_labels=False), static=True)
    w = c.free.witness
    rec.log("joint/plane/witness_path", f"the oracle's witness path without limits ({MAGENTA[1]})", rr.LineStrips2D(
        split_wrapped(_wrapped_deg(w.path[:, 1:3]), jump=180.0), colors=[MAGENTA[0]], radii=0.9,
        labels=["witness path (no limits)"], show_labels=False), static=True)
    if c.motion is not None:
        rec.log("joint/plane/wide_path", f"the certified posture change within the wide limits ({VIOLET[1]})",
                rr.LineStrips2D(split_wrapped(_wrapped_deg(c.motion[:, 1:3]), jump=180.0), colors=[VIOLET[0]],
                                radii=1.6, labels=["posture change (wide limits)"], show_labels=False), static=True)
    if c.exit is not None:
        e = c.exit
        _labelled(rec, "joint/plane/exit", f"where the witness path leaves the narrow box ({YELLOW[1]})",
                  [_wrapped_deg(e["q"][1:3])], YELLOW[0], 3.0,
                  [f"leaves the box: q{e['joint']} = {_deg(e['limit']):.0f} ({e['side']} limit)"], offset=[38.0, -9.0])


def _world(rec: _Logged, c, motion: np.ndarray) -> None:
    """The Fig. 2a design: its arm at the target's IK solutions (static) and along ``motion`` (frames, 3)."""
    body, narrow = body_of(c.design), c.boxes[0]
    s = c.design.reach
    rec.log("world", None, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("world/axis1", f"the axis of joint 1 ({GREY[1]})", rr.LineStrips3D(
        [[[0, 0, -0.8 * s], [0, 0, 0.8 * s]]], colors=[GREY[0]], radii=0.006 * s), static=True)
    ghosts = body.links(narrow.solutions)
    rec.log("world/ik_arms", f"the arm at each IK solution of the target ({GREEN[1]}: inside the narrow box, "
            f"{GREY[1]}: outside)", rr.LineStrips3D(list(ghosts), colors=[
                GREEN[0] if i else GREY[0] for i in narrow.inside], radii=0.006 * s,
                labels=[f"IK {k + 1}" for k in range(len(ghosts))], show_labels=False), static=True)
    elbows = ghosts[:, ghosts.shape[1] // 2]
    rec.log("world/ik_arms/label", None, rr.Points3D(elbows, colors=[LABEL], radii=0.004 * s, labels=[
        f"IK {k + 1} ({'inside' if i else 'outside'})" for k, i in enumerate(narrow.inside)], show_labels=True),
            static=True)
    _labelled(rec, "world/target", f"the target: the witness point ({GREEN[1]})", [c.free.witness.point], GREEN[0],
              0.02 * s, ["target"])
    links, P = body.links(motion), body.forward(motion)
    for k in range(len(motion)):
        rec.set_time(TIMELINE, sequence=k)
        rec.log("world/robot/links", "the arm along the posture change (white)", rr.LineStrips3D(
            [links[k]], colors=[_LINK], radii=0.012 * s))
        rec.log("world/robot/joints", f"its joints ({YELLOW[1]})", rr.Points3D(links[k, :-1], colors=[YELLOW[0]],
                                                                              radii=0.025 * s))
        rec.log("world/trace", f"the trace of the point P ({ORANGE[1]})", rr.LineStrips3D(
            [P[: k + 1]], colors=[ORANGE[0]], radii=0.005 * s))
        rec.log("joint/plane/state", f"the current (q2, q3) on the posture change ({BLACK[1]})", rr.Points2D(
            [_wrapped_deg(motion[k, 1:3])], colors=[BLACK[0]], radii=3.5))


def _series(rec: _Logged, c, motion: np.ndarray) -> None:
    """det(J) and (q2, q3) along ``motion`` with the narrow limits; the exit from the narrow box on the timeline."""
    steps = [rr.TimeColumn(TIMELINE, sequence=np.arange(len(motion)))]
    det = body_of(c.design).det(motion)
    for entity, what, style, values in (
            ("series/det/det", f"det(J) along the posture change ({ORANGE[1]})",
             rr.SeriesLines(colors=[ORANGE[0]], names="det(J)", widths=2.5), det),
            ("series/det/zero", f"the line det(J) = 0 ({GREY[1]})",
             rr.SeriesLines(colors=[GREY[0]], names="det(J) = 0", widths=1), np.zeros(len(motion)))):
        rec.log(entity, what, style, static=True)
        rec.send_columns(entity, what, indexes=steps, columns=rr.Scalars.columns(scalars=values))
    narrow = c.boxes[0]
    for j in (1, 2):
        color = _JOINT_COLORS[j]
        lo, hi = _deg(narrow.limits[j])
        rec.log(f"series/limits/q{j + 1}", f"q{j + 1} along the posture change (deg)",
                rr.SeriesLines(colors=[color], names=f"q{j + 1}", widths=2.5), static=True)
        rec.send_columns(f"series/limits/q{j + 1}", "", indexes=steps,
                         columns=rr.Scalars.columns(scalars=_deg(motion[:, j])))
        rec.log(f"series/limits/q{j + 1}_limits", f"the narrow limits of q{j + 1}, {lo:.0f} and {hi:.0f} deg (thin)",
                rr.SeriesLines(colors=[color, color], names=[f"q{j + 1} >= {lo:.0f}", f"q{j + 1} <= {hi:.0f}"],
                               widths=1), static=True)
        rec.send_columns(f"series/limits/q{j + 1}_limits", "", indexes=steps, columns=rr.Scalars.columns(
            scalars=np.tile([lo, hi], (len(motion), 1))))
    if c.motion_exit is not None:
        e = c.motion_exit
        k = int(np.argmin(np.linalg.norm(motion - e["q"], axis=1)))
        rec.log("series/limits/exit", f"where the path leaves the narrow box ({RED[1]} cross)", rr.SeriesPoints(
            colors=[RED[0]], names=f"leaves the box (q{e['joint']} {e['side']} limit)", markers="cross",
            marker_sizes=8), static=True)
        rec.set_time(TIMELINE, sequence=k)
        rec.log("series/limits/exit", None, rr.Scalars(_deg(e["limit"])))


#: Configurations drawn in the arm's limit box for the cloud of its reachable wrist centres.
ARM_CLOUD = 3000


def _arm(rec: _Logged, c, frames: int) -> None:
    """The arm of part 3: its sweep through the joint ranges on the timeline, the arcs of the wrist centre with the
    limits as labels, the wrist centres reachable within the limits, the joint angles and limits as series."""
    arm = c.arm
    body = body_of(arm.robot.chain)
    s = body.reach
    lo, hi = np.array(arm.limits).T
    rec.log("arm", None, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    cloud = body.forward(np.random.default_rng(0).uniform(lo, hi, size=(ARM_CLOUD, 3)))
    rec.log("arm/reachable", f"{ARM_CLOUD} wrist centres reached within the limits (seeded sample, {GREY[1]})",
            rr.Points3D(cloud, colors=[(127, 127, 127, 110)], radii=0.004 * s), static=True)
    sweep = _sweep(arm.limits, frames)
    per = len(sweep) // 3
    P = body.forward(sweep)
    for j in range(3):
        arc = P[j * per:(j + 1) * per]
        rec.log(f"arm/arc_{j + 1}", f"the wrist centre as joint {j + 1} turns from its lower to its upper limit "
                f"(joint {j + 1}'s colour)", rr.LineStrips3D([arc], colors=[_JOINT_COLORS[j]], radii=0.006 * s),
                static=True)
        ends, text = arc[[0, -1]], [f"J{j + 1} = {np.rad2deg(lo[j]):.1f} deg (lower)",
                                    f"J{j + 1} = {np.rad2deg(hi[j]):.1f} deg (upper)"]
        if np.linalg.norm(ends[0] - ends[1]) < 0.05 * s:  # a full turn: one label for both ends
            ends, text = ends[:1], [f"J{j + 1}: {np.rad2deg(lo[j]):.1f} to {np.rad2deg(hi[j]):.1f} deg"]
        _labelled(rec, f"arm/limits_{j + 1}", f"the limits of joint {j + 1} at the ends of its arc", ends,
                  _JOINT_COLORS[j], 0.015 * s, text)
    links = body.links(sweep)
    for k in range(len(sweep)):
        rec.set_time(TIMELINE, sequence=k)
        rec.log("arm/robot/links", f"the {arm.robot.robot}'s positioning arm (white; joint {k // per + 1} turning)",
                rr.LineStrips3D([links[k]], colors=[_LINK], radii=0.012 * s))
        rec.log("arm/robot/wrist_centre", f"its wrist centre ({ORANGE[1]})", rr.Points3D(
            [P[k]], colors=[ORANGE[0]], radii=0.02 * s))
    steps = [rr.TimeColumn(TIMELINE, sequence=np.arange(len(sweep)))]
    for j in range(3):
        color = _JOINT_COLORS[j]
        rec.log(f"series/arm/J{j + 1}", f"joint {j + 1} along the sweep (deg)",
                rr.SeriesLines(colors=[color], names=f"J{j + 1}", widths=2.5), static=True)
        rec.send_columns(f"series/arm/J{j + 1}", "", indexes=steps, columns=rr.Scalars.columns(scalars=_deg(sweep[:, j])))
        a, b = np.rad2deg(lo[j]), np.rad2deg(hi[j])
        rec.log(f"series/arm/J{j + 1}_limits", f"the limits of joint {j + 1} (thin)", rr.SeriesLines(
            colors=[color, color], names=[f"J{j + 1} >= {a:.1f}", f"J{j + 1} <= {b:.1f}"], widths=1), static=True)
        rec.send_columns(f"series/arm/J{j + 1}_limits", "", indexes=steps,
                         columns=rr.Scalars.columns(scalars=np.tile([a, b], (len(sweep), 1))))


def write_recording(c, out: Path, *, token: str | None = None, problems: dict | None = None) -> Path:
    """The recording (module docstring) at ``out``, written whole (a temporary name tagged ``token``, renamed)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_path(out, token)
    try:
        stream = rr.RecordingStream("cuspidal3r", recording_id=out.stem)
        stream.save(str(tmp), default_blueprint=_blueprint(c, body_of(c.arm.robot.chain).reach))
        stream.set_log_time_enabled(False)
        rec = _Logged(stream)
        _joint_static(rec, c)
        if c.motion is not None:
            motion = _resample(c.motion, FRAMES)
            _world(rec, c, motion)
            _series(rec, c, motion)
        _arm(rec, c, FRAMES)
        rec.log("info", None, rr.TextDocument(info_markdown(c, problems or {}, rec.legend),
                                              media_type="text/markdown"), static=True)
        stream.log("complete", rr.AnyValues(entities=sorted({*rec.legend, "/info"})), static=True)
        stream.flush()
        stream.disconnect()
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    return out


def write_figure(c, out: Path, *, token: str | None = None) -> Path:
    """The joint-space figure (PNG): the aspects, S1, S2, the two limit boxes, the target's IK solutions, the
    witness path without limits, the certified path within the wide limits and the exit from the narrow box."""
    from matplotlib.patches import Rectangle  # deferred with figures (matplotlib) below: the recording alone needs neither

    from .figures import _one_panel, draw_joint_space, save

    narrow, wide = c.boxes
    paths = []
    if c.motion is not None:
        paths.append(("certified posture change (wide limits)", c.motion, dict(color="#54278f", lw=2.4, zorder=3)))
    paths.append(("witness path without limits", c.free.witness.path, dict(color="#c800c8", lw=1.2, ls="--",
                                                                            zorder=4)))

    def draw(ax, design, **kw):
        draw_joint_space(ax, design, aspects=c.aspects, legend=False)
        for name, path, style in paths:
            for k, seg in enumerate(split_wrapped(wrap_angle(np.asarray(path)[:, 1:3]))):
                ax.plot(seg[:, 0], seg[:, 1], label=name if k == 0 else None, **style)
        for part, color in ((narrow, "#d62728"), (wide, "#2ca02c")):
            (a, b), (lo, hi) = part.limits[1], part.limits[2]
            ax.add_patch(Rectangle((a, lo), b - a, hi - lo, fill=False, ec=color, lw=2.0, zorder=4,
                                   label=f"{part.key} limits: {_box_text(part.limits)}"))
        cusps = np.array([wrap_angle(cp.q[1:3]) for cp in find_cusps(c.design)])
        ax.plot(cusps[:, 0], cusps[:, 1], "o", color="k", ms=5, zorder=5, label="cusps")
        q = wrap_angle(narrow.solutions[:, 1:3])
        for k, (inside, point) in enumerate(zip(narrow.inside, q)):
            ax.plot(*point, "o", color="#2ca02c" if inside else "#9a9a9a", mec="k", ms=7, zorder=6,
                    label=("IK solution inside the narrow box" if inside else "IK solution outside the narrow box")
                    if k == int(np.flatnonzero(narrow.inside == inside)[0]) else None)
            ax.annotate(f"IK {k + 1} ({'+' if narrow.signs[k] > 0 else '-'})", point, textcoords="offset points",
                        xytext=(6, 4), fontsize=8, zorder=7)
        if c.exit is not None:
            e = c.exit
            ax.plot(*e["q"][1:3], "X", color="#ffbf00", mec="k", ms=10, zorder=6,
                    label=f"leaves the narrow box (q{e['joint']} {e['side']} limit)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, frameon=False)

    fig = _one_panel(draw, (9.6, 5.6), c.design, "Fig. 2a design (d2 = 1, d3 = 2, d4 = 1.5, r2 = 1) within joint limits: "
                     f"narrow {narrow.oracle.verdict}, wide {wide.oracle.verdict}; (+/-: sign of det J)")
    return save(fig, out, token)


def _box_text(limits: list) -> str:
    return ", ".join(f"q{j} [{_deg(limits[j - 1])[0]:.0f}, {_deg(limits[j - 1])[1]:.0f}]" for j in (2, 3)) + " deg"

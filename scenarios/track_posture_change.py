"""``python -m scenarios.track_posture_change``: follow task-space paths with the seed's Fig. 2a design.

Three parts, side by side in one recording (``recordings/track_posture_change.rrd``), each a column of
a 3-D view (the robot following the path from each IK solution of its start), the workspace
half-section (rho, z) with the singular curves WS1, WS2 and the cusps, and det(J) along the path per
branch, on one timeline ``step`` (s = step / 200):

1. the anchor's line (2, 0, 0) -> (1, 0, 0) (Elias & Wen 2025, find_feasible_moveL_graph.m) from each of
   its four start solutions: two follow it, two meet the singular set at s* (marked, with the
   solution they merge with);
2. a closed circle about the cusp of WS1 at (rho, z) = (1.3555, 0.5047), radius 0.3, in the plane
   y = 0, from the point (1.6555, 0, 0.5047) (four IK solutions): a certified branch goes round the
   cusp and ends in another IK solution of its start point, a posture change along a task path (a
   branch from a point with two IK solutions near the cusp cannot: only one of them is near it);
3. the anchor's line (1, 0, 0) -> (4, 0, 0), which no start can follow ("0 feasible" in the anchor),
   placed by :func:`planning.placement.optimize_placement` (largest min |det J|): before (grey) and
   after (green), the robot following the re-certified branch.

Exit status 0 when every part shows what it states (two of four followed on line 1, a certified
posture change on the circle, a certified placement of line 3), else 1; 2 on bad input.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cuspidal.arguments import OneLineParser, positive_int, seed
from kinematics import Design
from kinematics.cusps import find_cusps
from kinematics.forward import joint_positions, rho_z
from kinematics.singularities import singular_curves
from planning.placement import PlacementOptions, PlacementResult, optimize_placement
from planning.task_paths import TaskPath, arc_path, line_path
from planning.tracking import TrackOptions, TrackResult, track_path

from .palette import BLUE, GREEN, GREY, MAGENTA, ORANGE, RED, VIOLET, YELLOW

NAME = "track_posture_change"
DESIGN = Design(d3=2.0, d4=1.5, r2=1.0)
#: Frames of the timeline (s = step / FRAMES).
FRAMES = 200
BRANCH_COLORS = (BLUE, ORANGE, VIOLET, MAGENTA)
#: The radius of the circle about WS1's inner upper cusp of the Fig. 2a design.
CIRCLE_RADIUS = 0.3


@dataclass(frozen=True)
class Part:
    """One column of the recording: its entity prefix, title, path, tracking result, note lines."""

    key: str
    title: str
    path: TaskPath
    track: TrackResult
    notes: tuple[str, ...]
    before: TaskPath | None = None


def circle_about_cusp() -> TaskPath:
    """The closed circle of radius CIRCLE_RADIUS about the chosen cusp, in the plane y = 0."""
    c = min((c for c in find_cusps(DESIGN) if c.z > 0), key=lambda c: c.rho)
    centre = np.array([c.rho, 0.0, c.z])
    return arc_path(centre, centre + [CIRCLE_RADIUS, 0.0, 0.0], [0.0, 1.0, 0.0], 2 * np.pi)


def compute(samples: int = 1000, starts: int = 8, seed: int = 0) -> tuple[list[Part], PlacementResult]:
    """The three parts (module docstring) and the placement result of part 3."""
    options = TrackOptions(samples=samples)
    line = line_path([2.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    t1 = track_path(DESIGN, line, options)
    n_ok = sum(b.feasible for b in t1.starts)
    parts = [Part("line", "line (2,0,0) -> (1,0,0)", line, t1,
                  (f"{n_ok} of {len(t1.starts)} starts follow the line",))]
    circle = circle_about_cusp()
    t2 = track_path(DESIGN, circle, options)
    changed = [i for i, b in enumerate(t2.starts) if b.feasible and b.certified and b.posture_changed]
    parts.append(Part("loop", "closed circle about a cusp", circle, t2,
                      (f"starts {changed} change posture along the closed path",)))
    far = line_path([1.0, 0.0, 0.0], [4.0, 0.0, 0.0])
    placed = optimize_placement(DESIGN, far, PlacementOptions(objective="det", starts=starts, seed=seed,
                                                              track_samples=samples))
    before = "none" if placed.before is None else f"{placed.before:.3g}"
    after = "none" if placed.after is None else f"{placed.after:.3g}"
    parts.append(Part("placement", "placement of (1,0,0) -> (4,0,0)",
                      far.transformed(placed.rotation, placed.offset), placed.track,
                      (f"min |det J| of the best branch: {before} as given -> {after} placed",
                       "offset " + ", ".join(f"{x:.3f}" for x in placed.offset)), before=far))
    return parts, placed


def at_frames(track: TrackResult, index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(s, q, det) of a branch at the timeline's frames, up to its end or its failure (linear in s)."""
    b = track.starts[index]
    s_end = 1.0 if b.feasible else float(b.s_fail if b.s_fail is not None else b.s[-1])
    s = np.linspace(0.0, 1.0, FRAMES + 1)
    s = s[s <= min(s_end, float(b.s[-1])) + 1e-12]
    q = np.stack([np.interp(s, b.s, b.q[:, j]) for j in range(3)], axis=1)
    return s, q, np.interp(s, b.s, b.det)


def consistent(parts: list[Part], placed: PlacementResult) -> list[str]:
    """What contradicts the module docstring's statements (empty when all hold)."""
    problems = []
    t1, t2 = parts[0].track, parts[1].track
    if sum(b.feasible for b in t1.starts) != 2 or len(t1.starts) != 4:
        problems.append("the line (2,0,0) -> (1,0,0) is not followed by exactly two of four starts")
    if not any(b.feasible and b.certified and b.posture_changed for b in t2.starts):
        problems.append("no certified posture change along the circle")
    if not placed.success:
        problems.append("the placement of (1,0,0) -> (4,0,0) was not certified")
    return problems


class _Logged:
    """A RecordingStream that remembers the entities logged (for the completeness marker ``/complete``)."""

    def __init__(self, stream):
        self.stream, self.entities = stream, set()

    def log(self, entity: str, *args, **kwargs):
        self.entities.add("/" + entity)
        self.stream.log(entity, *args, **kwargs)

    def send_columns(self, entity: str, *args, **kwargs):
        self.entities.add("/" + entity)
        self.stream.send_columns(entity, *args, **kwargs)

    def set_time(self, *args, **kwargs):
        self.stream.set_time(*args, **kwargs)


def _blueprint(parts: list[Part]):
    import rerun.blueprint as rrb

    columns = [rrb.Vertical(rrb.Spatial3DView(origin=f"/{p.key}/world", name=p.title),
                            rrb.Spatial2DView(origin=f"/{p.key}/section", name=f"{p.key}: half-section (rho, z)"),
                            rrb.TimeSeriesView(origin=f"/{p.key}/det", name=f"{p.key}: det J along s"),
                            row_shares=[2.2, 1.6, 1.2]) for p in parts]
    notes = rrb.TextDocumentView(origin="/notes", name="what you see")
    return rrb.Blueprint(rrb.Horizontal(*columns, notes, column_shares=[1, 1, 1, 0.7]), collapse_panels=True)


def _static_part(rec, part: Part, curves, cusps) -> None:
    """The path (3-D and section), WS1, WS2, the cusps, the failure marks, the det series' styles."""
    import rerun as rr

    k = part.key
    s = np.linspace(0.0, 1.0, 400)
    pts = part.path.point(s)
    rec.log(f"{k}/world/path", rr.LineStrips3D([pts], colors=[GREEN[0] if part.before else YELLOW[0]], radii=0.015,
                                              labels=["path" + (" (placed)" if part.before else "")]), static=True)
    rec.log(f"{k}/section/plane", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
    for name, (color, _) in (("WS1", RED), ("WS2", BLUE)):
        rec.log(f"{k}/section/plane/{name}", rr.LineStrips2D([curves.section[name]], colors=[color], radii=0.01),
                static=True)
    rec.log(f"{k}/section/plane/cusps", rr.Points2D([[c.rho, c.z] for c in cusps], colors=[RED[0]], radii=0.04),
            static=True)
    rec.log(f"{k}/section/plane/path", rr.LineStrips2D([rho_z(pts)], colors=[GREEN[0] if part.before else YELLOW[0]],
                                                       radii=0.012, labels=["path"]), static=True)
    if part.before is not None:
        old = part.before.point(s)
        rec.log(f"{k}/world/before", rr.LineStrips3D([old], colors=[GREY[0]], radii=0.012, labels=["as given"]),
                static=True)
        rec.log(f"{k}/section/plane/before", rr.LineStrips2D([rho_z(old)], colors=[GREY[0]], radii=0.01,
                                                             labels=["as given"]), static=True)
    for i, b in enumerate(part.track.starts):
        color, cname = BRANCH_COLORS[i % len(BRANCH_COLORS)]
        rec.log(f"{k}/det/start_{i}", rr.SeriesLines(colors=[color], names=f"start {i} ({cname})", widths=2),
                static=True)
        if not b.feasible and b.s_fail is not None:
            label = f"{i}: s*={b.s_fail:.3f}"
            p = np.asarray(b.p_fail if b.p_fail is not None else part.path.point([b.s_fail])[0])
            rec.log(f"{k}/world/fail_{i}", rr.Points3D([p], colors=[RED[0]], radii=0.06, labels=[label]), static=True)
            rec.log(f"{k}/section/plane/fail_{i}", rr.Points2D(rho_z(p[None]), colors=[RED[0]], radii=0.05,
                                                               labels=[label]), static=True)
            rec.log(f"{k}/det/fail_{i}", rr.SeriesPoints(colors=[RED[0]], names=f"start {i}: s*", markers="cross",
                                                         marker_sizes=6), static=True)
            rec.set_time("step", sequence=int(round(b.s_fail * FRAMES)))
            rec.log(f"{k}/det/fail_{i}", rr.Scalars(0.0))


def _frames_part(rec, part: Part) -> None:
    """The robot of every branch along s (a failed one stays at s*), its point in the section, det J."""
    import rerun as rr

    k = part.key
    for i in range(len(part.track.starts)):
        s, q, det = at_frames(part.track, i)
        color = BRANCH_COLORS[i % len(BRANCH_COLORS)][0]
        links = joint_positions(DESIGN, q)
        rec.send_columns(f"{k}/det/start_{i}", indexes=[rr.TimeColumn("step", sequence=np.arange(len(s)))],
                         columns=rr.Scalars.columns(scalars=det))
        for j in range(len(s)):  # a failed branch stays drawn at s* (rerun shows the latest value)
            rec.set_time("step", sequence=j)
            rec.log(f"{k}/world/robot_{i}", rr.LineStrips3D([links[j]], colors=[color], radii=0.03))
            rec.log(f"{k}/section/plane/point_{i}", rr.Points2D(rho_z(links[j, -1][None]), colors=[color],
                                                                radii=0.05))


def write_recording(parts: list[Part], placed: PlacementResult, out: Path) -> None:
    """The recording of the three parts (module docstring), written whole (temporary name, then renamed)."""
    import rerun as rr

    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{out.name}.", suffix=".part", dir=out.parent)
    os.close(fd)
    try:
        stream = rr.RecordingStream("cuspidal3r", recording_id=NAME)
        stream.save(tmp, default_blueprint=_blueprint(parts))
        stream.set_log_time_enabled(False)
        rec = _Logged(stream)
        curves, cusps = singular_curves(DESIGN), find_cusps(DESIGN)
        text = [f"# Tracking task paths: {DESIGN}", "", f"Timeline `step`: s = step / {FRAMES}.", ""]
        for p in parts:
            _static_part(rec, p, curves, cusps)
            _frames_part(rec, p)
            text += [f"## {p.title}", *[f"* {n}" for n in p.notes], ""]
        text += ["Each colour is one IK solution at p(0) and the robot following its branch (blue 0, orange 1, "
                 "violet 2, magenta 3); a red point 'i: s*=...' marks where branch i meets the singular set "
                 "(the red cross in the det J plot; it merges with the branch that fails at the same place). "
                 "Yellow: the path; in the half-section WS1 red, WS2 blue, the cusps red; grey: the path as "
                 "given, green: placed. A failed branch's robot stays where it stopped."]
        rec.log("notes", rr.TextDocument("\n".join(text), media_type="text/markdown"), static=True)
        stream.log("complete", rr.AnyValues(entities=sorted(rec.entities)), static=True)
        stream.flush()
        stream.disconnect()
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def run_scenario(out_dir: str | Path = "recordings", samples: int = 1000, starts: int = 8, seed: int = 0) -> int:
    """Compute, record and print the three parts; 0 if every statement holds, else 1 (module docstring)."""
    parts, placed = compute(samples, starts, seed)
    name = NAME if (samples, starts, seed) == (1000, 8, 0) else f"{NAME}-samples_{samples}-starts_{starts}-seed_{seed}"
    out = Path(out_dir) / f"{name}.rrd"
    write_recording(parts, placed, out)
    for p in parts:
        print(f"{p.key:<10} {p.title:<34} " + "; ".join(p.notes))
    problems = consistent(parts, placed)
    for p in problems:
        print(f"CONTRADICTION: {NAME}: {p}")
    print(f"recording {out}; open it with: rerun {out}")
    return 1 if problems else 0


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog=f"python -m scenarios.{NAME}", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="recordings", help="output folder (default recordings)")
    ap.add_argument("--samples", type=positive_int, default=1000, help="samples of each path (default 1000)")
    ap.add_argument("--starts", type=positive_int, default=8, help="placements tried (default 8)")
    ap.add_argument("--seed", type=seed, default=0, help="seed of the placements (default 0)")
    args = ap.parse_args(argv)
    try:
        return run_scenario(args.out, args.samples, args.starts, args.seed)
    except (ValueError, OSError) as exc:  # bad input or an unwritable folder: one line
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

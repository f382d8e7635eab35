"""The text panel of the joint-limits scenario (:mod:`scenarios.limits_posture_change`): verdicts first."""

from __future__ import annotations

import numpy as np

from .report import VERDICT_HEADING, fmt

__all__ = ["info_markdown"]


def _deg(x) -> str:
    return f"{np.rad2deg(float(x)):.1f}"


def _box(limits: list) -> str:
    return ", ".join(f"q{j + 1} in [{_deg(lo)}, {_deg(hi)}] deg" for j, (lo, hi) in enumerate(limits))


def _q(q) -> str:
    return "(" + ", ".join(_deg(x) for x in q) + ") deg"


def _verdicts(c, problems: dict) -> list[str]:
    narrow, wide = c.boxes
    ch = wide.change
    n_problems = sum(len(v) for v in problems.values())
    return [
        VERDICT_HEADING,
        "| part | oracle | shows |", "| --- | --- | --- |",
        f"| no limits | **{c.free.verdict}** | its witness |",
        f"| narrow | **{narrow.oracle.verdict}** | no posture change in the box |",
        f"| wide | **{wide.oracle.verdict}** | certified in the box: "
        f"**{fmt(bool(ch.success and ch.certificate is not None and ch.certificate.certified))}** |",
        f"| {c.arm.robot.robot} | **{c.arm.oracle.verdict}** | catalogue: "
        f"{'cuspidal' if c.arm.stated_cuspidal else 'noncuspidal'} |",
        "", f"* Fig. 2a design (d2 = 1, d3 = 2, d4 = 1.5, r2 = 1); narrow: {_box(narrow.limits)}; wide: "
        f"{_box(wide.limits)}; the oracle's verdict is within the limits.",
        f"* problems: {'none' if not n_problems else f'**{n_problems}** (listed at the end)'}", ""]


def _narrow(c) -> list[str]:
    narrow = c.boxes[0]
    w = c.free.witness
    lines = ["## 1. Narrow limits: the posture change needs more than they allow",
             f"* Without limits the oracle's witness joins two IK solutions of the point "
             f"({', '.join(f'{x:.4g}' for x in w.point)}): start {_q(w.start)}, goal {_q(w.goal)}, "
             f"det(J) sign {int(w.det_sign):+d}, certified {fmt(bool(w.certified))}."]
    if c.exit is not None:
        e = c.exit
        lines.append(f"* Its start is inside the narrow box and its goal is not: the path leaves the box at "
                     f"{_q(e['q'])}, where **q{e['joint']} reaches its {e['side']} limit {_deg(e['limit'])} deg** "
                     "(yellow point).")
    lines.append("* The point's IK solutions (labelled in the joint view; green inside the narrow box):")
    for k, (q, inside, s) in enumerate(zip(narrow.solutions, narrow.inside, narrow.signs)):
        lines.append(f"  * IK {k + 1}: {_q(q)}, det(J) {'+' if s > 0 else '-'}, "
                     f"{'inside' if inside else 'outside'} the narrow box")
    lines += [f"* Oracle within the narrow limits: **{narrow.oracle.verdict}**: {narrow.oracle.evidence.reason}",
              f"* `posture_change` at the point within them: success **{fmt(narrow.change.success)}**: "
              f"{narrow.change.reason}",
              f"* Independent sample: configurations drawn uniformly in the box; the largest number of IK solutions "
              f"of one sign of det(J) inside the box of one point is **{c.max_same_sign}** (a nonsingular posture "
              "change within the limits would join two).", ""]
    return lines


def _wide(c) -> list[str]:
    wide = c.boxes[1]
    ch = wide.change
    lines = ["## 2. Wide limits: the certified posture change inside the box",
             f"* Oracle within the wide limits: **{wide.oracle.verdict}**"
             + ("" if wide.oracle.witness is None else
                f" (witness certified: {fmt(bool(wide.oracle.witness.certified))})"),
             f"* `posture_change` at the same point within them: **{fmt(ch.success)}**: {ch.reason}"]
    if ch.path is not None:
        d = ch.as_dict()
        lines.append(f"* {d['statistics']['waypoints']} waypoints, length {d['statistics']['length']:.3f} rad, "
                     f"min |det(J)| {d['min_abs_det']:.3g}; the timeline `step` runs it from its end inside the "
                     "narrow box (the arm in 3-D, the black point in the joint view).")
        if c.motion_exit is not None:
            e = c.motion_exit
            lines.append(f"* It leaves the narrow box where q{e['joint']} reaches {_deg(e['limit'])} deg "
                         f"({e['side']} limit; the red cross in the q2, q3 plot).")
    return lines + [""]


def _arm(c) -> list[str]:
    arm = c.arm
    r = arm.robot
    lines = [f"## 3. {r.robot} (URDF {r.source.rsplit('/', 1)[-1]}) within its joint limits",
             f"* arm joints {', '.join(r.joints)}; point: {r.point}",
             "* limits from the URDF: " + ", ".join(f"J{j + 1} [{_deg(lo)}, {_deg(hi)}] deg"
                                                   for j, (lo, hi) in enumerate(arm.limits)),
             f"* oracle within them: **{arm.oracle.verdict}**: {arm.oracle.evidence.reason}",
             "* the timeline sweeps joint 1, then 2, then 3 from its lower to its upper limit (the others at 0); the "
             "coloured arcs are the wrist centre's paths, labelled with the limits; grey dots: wrist centres of "
             "configurations drawn in the box.", ""]
    return lines


def info_markdown(c, problems: dict, legend: dict) -> str:
    """The text panel: the verdicts, the three parts, the problems (if any) and what each entity shows."""
    lines = ["# Joint limits and posture changes", "", *_verdicts(c, problems), *_narrow(c), *_wide(c), *_arm(c)]
    found = [f"* {part}: {p}" for part, ps in problems.items() for p in ps]
    if found:
        lines += ["## Problems", *found, ""]
    lines.append("## What you see")
    lines += [f"* `{entity}`: {what}" for entity, what in legend.items() if what]
    lines.append("* The joint view is in degrees (hover reads q2, q3; its vertical axis is mirrored so that q3 "
                 "points up). Scrub the `step` timeline to move both arms.")
    return "\n".join(lines)

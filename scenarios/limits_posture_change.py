"""``python -m scenarios.limits_posture_change``: joint limits decide whether a cuspidal robot changes posture.

Three parts in one recording (``recordings/limits_posture_change.rrd``) and one figure
(``recordings/figures/limits_posture_change.png``), each judged by the oracle within the limits
(:func:`planning.oracle.cuspidality_oracle` with ``limits=``):

1. **narrow**: the seed's cuspidal Fig. 2a design (d2 = 1, d3 = 2, d4 = 1.5, r2 = 1) with joint 1 within
   +-170 deg, joint 2 within [-135, -90] deg and joint 3 within [75, 120] deg (:data:`NARROW_DEG`). Without
   limits the oracle's witness joins two IK solutions of its point; the first lies inside the box, the second
   outside, and the witness path leaves the box where it crosses a limit (marked). Of the point's four IK
   solutions two are inside the box, with opposite signs of det(J). Within these limits the oracle answers
   'noncuspidal', ``planning.posture_change`` at the witness point finds none, and an independent sample
   (:data:`BOX_SAMPLES` configurations drawn in the box) finds no point with two IK solutions of one sign of
   det(J) inside the box (a nonsingular posture change within the limits would join two such solutions);
2. **wide**: the same robot with every joint within +-170 deg (:data:`WIDE_DEG`): the oracle answers
   'cuspidal' within the limits, and the certified posture change at the same point stays inside the box
   (checked here on dense samples of every segment, with the sign of det(J));
3. **irb2400**: the ABB IRB 2400 read from ``examples/urdf/abb_irb2400.urdf`` (:mod:`kinematics.chains.urdf`),
   its three arm joints limited as the URDF says: swept through each joint's range in turn, the set its wrist
   centre reaches within the limits, and the oracle's verdict within them ('noncuspidal': axes 2 and 3
   parallel; the catalogue's statement for the arm).

Exit status 0 when every part shows what it states, 1 when one does not, 2 on bad input.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cuspidal.arguments import OneLineParser, seed as seed_arg
from kinematics import Design
from kinematics.chains import CATALOGUE
from kinematics.chains.urdf import load_urdf
from kinematics.manipulator import as_manipulator, ik_within_limits, into_limits, limits_from_pairs
from planning.aspects import label_aspects
from planning.limits import inside_box, segment_crossings
from planning.oracle import OracleResult, cuspidality_oracle
from planning.posture import PostureChange, posture_change

__all__ = ["BOX_SAMPLES", "DESIGN", "NAME", "NARROW_DEG", "URDF", "WIDE_DEG", "Limited", "Arm", "compute",
           "consistent", "flat", "leaves_box", "main", "run_scenario"]

NAME = "limits_posture_change"
DESIGN = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)
#: The narrow limits (deg, [lo, hi] per joint): the box holds the witness's start, not its goal.
NARROW_DEG = ((-170.0, 170.0), (-135.0, -90.0), (75.0, 120.0))
#: The wide limits (deg): the witness path lies inside.
WIDE_DEG = ((-170.0, 170.0), (-170.0, 170.0), (-170.0, 170.0))
#: The industrial arm of part 3 (shipped with the project; examples/urdf/README.md gives its source).
URDF = Path(__file__).resolve().parents[1] / "examples" / "urdf" / "abb_irb2400.urdf"
#: Its catalogue entry (the statement its verdict is judged against).
ARM_ENTRY = "abb-irb2400"
#: Configurations drawn in the narrow box for the independent check of part 1.
BOX_SAMPLES = 4000
#: Samples per path segment of the independent inside-the-box check of part 2.
SEGMENT_SAMPLES = 32


def radians(pairs_deg) -> list[list[float]]:
    """[[lo, hi] x 3] rad of limits in degrees."""
    return [[float(np.deg2rad(lo)), float(np.deg2rad(hi))] for lo, hi in pairs_deg]


@dataclass(frozen=True)
class Limited:
    """The design within one limit box: ``key`` ('narrow' | 'wide'), ``limits`` ([[lo, hi] x 3] rad), the
    oracle's result within them, the posture change at the witness point within them, the IK solutions of
    that point (m, 3) mapped into the box where they are inside, ``inside`` (m,) bool and ``signs`` (m,) the
    sign of det(J) at each."""

    key: str
    limits: list
    oracle: OracleResult
    change: PostureChange
    solutions: np.ndarray
    inside: np.ndarray
    signs: np.ndarray


@dataclass(frozen=True)
class Arm:
    """The industrial arm of part 3: its URDF robot (:class:`kinematics.chains.urdf.UrdfRobot`), limits
    ([[lo, hi] x 3] rad, from the URDF), the oracle within them, the catalogue's statement (bool)."""

    robot: object
    limits: list
    oracle: OracleResult
    stated_cuspidal: bool


@dataclass(frozen=True)
class Computed:
    """Everything the recording shows: the unlimited oracle (its witness), the two boxes, the arm, the exit
    of the witness path from the narrow box (:func:`leaves_box`), the independent box sample's largest number of
    IK solutions of one det(J) sign inside the narrow box, the time taken (s), the timeline's motion (the wide
    box's certified posture change, run from its end inside the narrow box when it has one) and its exit from
    the narrow box, the aspects (:func:`planning.aspects.label_aspects`) and the design."""

    free: OracleResult
    boxes: tuple[Limited, Limited]
    arm: Arm
    exit: dict | None
    max_same_sign: int
    seconds: float
    motion: np.ndarray | None
    motion_exit: dict | None
    aspects: object
    design: Design = DESIGN


def leaves_box(path: np.ndarray, limits: list) -> dict | None:
    """Where a joint path (k, 3) rad, shifted by whole turns so that its start is inside the box, first leaves it:
    ``{"q": (3,) the crossing, "joint": 1..3, "side": 'lower' | 'upper', "limit": rad, "path": the shifted
    path}``; None if it stays inside (or its start is outside the box)."""
    box = limits_from_pairs(limits)
    start, inside = into_limits(path[0], box)
    if not inside:
        return None
    p = np.asarray(path, dtype=float) + (start - path[0])
    out = np.flatnonzero(~inside_box(p, box))
    if out.size == 0:
        return None
    a, b = p[out[0] - 1], p[out[0]]  # a inside (to TOL_LIMITS), b outside: the segment crosses a limit
    t, j, side, limit = min(segment_crossings(a, b, box))  # the first crossing (ties: the lower joint)
    return {"q": a + t * (b - a), "joint": j + 1, "side": side, "limit": limit, "path": p}


def _limited(key: str, pairs_deg, point: np.ndarray, seed: int) -> Limited:
    limits = radians(pairs_deg)
    m = as_manipulator(DESIGN)
    ik = m.inverse(point)
    q = ik.q[: ik.count]
    mapped, inside = into_limits(q, limits_from_pairs(limits))
    return Limited(key, limits, cuspidality_oracle(DESIGN, seed=seed, limits=limits),
                   posture_change(DESIGN, point, seed=seed, limits=limits), np.where(inside[:, None], mapped, q),
                   inside, np.sign(m.det(q)).astype(int))


def box_same_sign(limits: list, n: int, seed: int) -> int:
    """The largest number of IK solutions of one sign of det(J) inside the box over ``n`` configurations drawn
    uniformly in it (their points' IK, :func:`kinematics.manipulator.ik_within_limits`)."""
    m, box = as_manipulator(DESIGN), limits_from_pairs(limits)
    q = np.random.default_rng(seed).uniform(box.lower, box.upper, size=(n, 3))
    sol = ik_within_limits(m, m.forward(q), box).solutions
    used = np.isfinite(sol.q[..., 0])
    sign = np.zeros(used.shape)
    sign[used] = np.sign(m.det(sol.q[used]))
    return int(max(np.sum(sign > 0, axis=1).max(), np.sum(sign < 0, axis=1).max()))


def compute(seed: int = 0, box_samples: int = BOX_SAMPLES) -> Computed:
    """The three parts (module docstring)."""
    t0 = time.perf_counter()
    free = cuspidality_oracle(DESIGN, seed=seed)
    if free.witness is None:
        raise RuntimeError(f"the oracle found no witness for {DESIGN} without limits ({free.verdict})")
    point = np.asarray(free.witness.point, dtype=float)
    boxes = (_limited("narrow", NARROW_DEG, point, seed), _limited("wide", WIDE_DEG, point, seed))
    robot = load_urdf(str(URDF))
    arm_limits = [[float(lo), float(hi)] for lo, hi in robot.limits]
    arm = Arm(robot, arm_limits, cuspidality_oracle(robot.chain, seed=seed, limits=arm_limits),
              bool(CATALOGUE[ARM_ENTRY].cuspidal))
    motion, motion_exit = boxes[1].change.path, None
    if motion is not None:
        motion_exit = leaves_box(motion, boxes[0].limits)
        if motion_exit is None and leaves_box(motion[::-1], boxes[0].limits) is not None:
            motion = motion[::-1]
            motion_exit = leaves_box(motion, boxes[0].limits)
    return Computed(free, boxes, arm, leaves_box(free.witness.path, boxes[0].limits),
                    box_same_sign(boxes[0].limits, box_samples, seed), time.perf_counter() - t0, motion, motion_exit,
                    label_aspects(DESIGN))


def inside_on_dense(path: np.ndarray, limits: list, n: int = SEGMENT_SAMPLES) -> tuple[bool, int]:
    """(every point of ``n`` per segment of the straight-segment path (k, 3) inside the box, the number of
    distinct signs of det(J) on them) -- an independent check of a certified path."""
    t = np.linspace(0.0, 1.0, n)[:, None, None]
    dense = (path[:-1][None] + t * (path[1:] - path[:-1])[None]).reshape(-1, 3)
    box = limits_from_pairs(limits)
    inside = bool(np.all(inside_box(dense, box)))
    return inside, len(set(np.sign(as_manipulator(DESIGN).det(dense)).astype(int).tolist()))


def consistent(c: Computed) -> dict[str, list[str]]:
    """What contradicts the module docstring's statements, per part ('narrow', 'wide', 'arm'; empty lists when
    all hold)."""
    narrow, wide = c.boxes
    found: dict[str, list[str]] = {"narrow": [], "wide": [], "arm": []}
    if c.free.verdict != "cuspidal":
        found["narrow"].append(f"without limits the oracle says {c.free.verdict}, not cuspidal")
    if narrow.oracle.verdict != "noncuspidal":
        found["narrow"].append(f"within the narrow limits the oracle says {narrow.oracle.verdict}, not noncuspidal")
    if narrow.change.success:
        found["narrow"].append("a posture change was found within the narrow limits")
    if c.max_same_sign > 1:
        found["narrow"].append(f"a sampled point has {c.max_same_sign} IK solutions of one sign inside the narrow box")
    if c.exit is None:
        found["narrow"].append("the unlimited witness path does not start inside the narrow box and leave it")
    if wide.oracle.verdict != "cuspidal":
        found["wide"].append(f"within the wide limits the oracle says {wide.oracle.verdict}, not cuspidal")
    ch = wide.change
    if not (ch.success and ch.certificate is not None and ch.certificate.certified):
        found["wide"].append("no certified posture change within the wide limits")
    elif inside_on_dense(ch.path, wide.limits) != (True, 1):
        found["wide"].append("the wide-limit posture change leaves the box or changes the sign of det(J) between "
                             "samples")
    expected = "cuspidal" if c.arm.stated_cuspidal else "noncuspidal"
    if c.arm.oracle.verdict != expected:
        found["arm"].append(f"the {c.arm.robot.robot} within its URDF limits: {c.arm.oracle.verdict}, the catalogue "
                            f"states {expected}")
    return found


def flat(problems: dict[str, list[str]]) -> list[str]:
    """The problems of :func:`consistent`, each prefixed by its part."""
    return [f"{part}: {p}" for part, ps in problems.items() for p in ps]


def _deg_box(limits: list) -> str:
    return ", ".join(f"q{j + 1} [{np.rad2deg(lo):.4g}, {np.rad2deg(hi):.4g}]" for j, (lo, hi) in enumerate(limits))


def summary_rows(c: Computed, recording: Path | None, problems: dict[str, list[str]], figure: Path | None = None):
    """The three rows of this scenario in ``python -m scenarios``' summary table (ScenarioResult objects; each
    names the one recording and the one figure)."""
    from .core import ScenarioResult  # deferred: core imports the planners' stack the script itself does not need

    columns = ("limits scenario", "robot", "limits (deg)", "claim")
    narrow, wide = c.boxes
    arm = c.arm
    ch = wide.change
    length = float(np.linalg.norm(np.diff(ch.path, axis=0), axis=1).sum()) if ch.path is not None else None
    min_det = ch.as_dict()["min_abs_det"] if ch.path is not None else None
    parts = (
        ("narrow", "narrow", DESIGN, narrow, "no posture change", False, None, None, None),
        ("wide", "wide", DESIGN, wide, "posture change", True,
         ch.certificate is not None and ch.certificate.certified, length, min_det),
        ("arm", arm.robot.robot, arm.robot.chain, arm, "noncuspidal" if not arm.stated_cuspidal else "cuspidal",
         arm.stated_cuspidal, None, None, None))
    rows = []
    for key, shown, system, part, claim, expected, certified, length_, det in parts:
        robot = "Fig. 2a (1,2,1.5,1)" if system is DESIGN else "URDF " + URDF.name
        rows.append(ScenarioResult(
            name=f"{NAME}: {shown}", manipulator=system, columns=columns,
            cells=(robot, _deg_box(part.limits), claim), described=claim, expected_cuspidal=expected,
            verdict=part.oracle.verdict, certified=certified, path_length=length_, min_abs_det=det,
            det_sign_changes=0, recording=recording, seconds=c.seconds, figure=figure,
            problems=list(problems[key])))
    return rows


def run_scenario(out_dir: str | Path = "recordings", seed: int = 0, token: str | None = None,
                 box_samples: int = BOX_SAMPLES, figure: bool = True):
    """Compute, record (and draw) the three parts; returns (summary rows, problems per part) (module docstring)."""
    from .limits_recording import write_figure, write_recording  # deferred: rerun and matplotlib

    c = compute(seed, box_samples)
    name = NAME if seed == 0 else f"{NAME}-seed_{seed}"
    out = Path(out_dir) / f"{name}.rrd"
    problems = consistent(c)
    write_recording(c, out, token=token, problems=problems)
    fig = write_figure(c, Path(out_dir) / "figures" / f"{name}.png", token=token) if figure else None
    return summary_rows(c, out, problems, fig), problems


def main(argv: list[str] | None = None) -> int:
    ap = OneLineParser(prog=f"python -m scenarios.{NAME}", description=__doc__,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="recordings", help="output folder (default recordings)")
    ap.add_argument("--seed", type=seed_arg, default=0, help="seed of the oracle and the planner (default 0)")
    args = ap.parse_args(argv)
    try:
        rows, problems = run_scenario(args.out, args.seed)
    except (ValueError, OSError) as exc:  # bad input or an unwritable folder: one line
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2
    from .report import summary_table  # deferred: the report imports matplotlib

    print(summary_table(rows))
    for p in flat(problems):
        print(f"CONTRADICTION: {NAME}: {p}")
    print(f"recording {rows[0].recording}; open it with: rerun {rows[0].recording}")
    return 1 if flat(problems) else 0


if __name__ == "__main__":
    sys.exit(main())

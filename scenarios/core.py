"""The two kinds of scenario: what each computes, records, draws and concludes.

Both work on a :class:`scenarios.subjects.Subject`: the seed's design (described
below) or any 3R chain (the kind follows the chain's numeric verdict, the oracle
is :func:`planning.cuspidality_oracle`, the posture change
:func:`planning.posture_change`).

The runner (:func:`scenarios.runner.run_scenario`) picks the kind from the
subject's expected verdict: for a design its **analytic** classification
(condition (7) of the paper), so a design override never makes a script show
the wrong thing:

* cuspidal design (domains 2, 3, 4), :class:`PostureChangeJob`:
  :func:`planning.oracle.cuspidality_oracle` gives its verdict and a
  certified witness (a point near a cusp and two IK solutions of it in one
  aspect); the scenario then makes a posture change at a seeded point well
  inside the region of the largest IK count (a larger motion, easier to see;
  the witness point if none works) with :func:`planning.posture.posture_change`
  (OMPL search, CasADi optimisation) and certifies the recorded path again
  with :func:`planning.certify.certify_path`. The recording shows the
  manipulator moving along the certified path: a nonsingular posture change.
* noncuspidal design (domains 1, 5), :class:`NoPostureChangeJob`: the
  evidence that no nonsingular posture change exists: the oracle's verdict
  and evidence; the aspects; seeded workspace points whose IK solutions all
  lie in different aspects; the planner's failed attempts (the trees it grew)
  between the same-sign IK solutions of a point of the largest IK count; and,
  on the timeline, the straight joint-space motion between two IK solutions
  of that point, along which det(J) changes sign.

The result (:class:`ScenarioResult`) says whether the outcome agrees with the
expected verdict; ``python -m scenarios`` exits non-zero when one does not.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from kinematics.angles import wrap_angle
from kinematics.errors import UnreachablePointError
from planning.evidence import sample_evidence
from planning.certify import Certificate, certify_path
from planning.optimize import OptimizationResult
from planning.posture import PostureChange
from planning.search import SearchResult, search_path

from . import figures, report
from .analysis import path_length, pick_section_point, straight_joint_path
from .bodies import Body
from .palette import ATTEMPT_COLORS, BLACK, MAGENTA, RED, VIOLET
from .recording import ScenarioRecorder
from .subjects import Subject

__all__ = ["Budget", "NoPostureChangeJob", "PostureChangeJob", "ScenarioResult", "zero_crossings"]


@dataclass(frozen=True)
class Budget:
    """The knobs of a scenario run (the scripts' budget options)."""

    time_limit: float = 1.0
    planner_iterations: int = 20_000
    oracle_budget: float = 5.0
    waypoints: int | None = None
    grid: int = 160
    aspect_resolution: int = 256
    points: int = 400
    objective: str = "clearance"
    figure: bool = True


@dataclass(kw_only=True)
class ScenarioResult:
    """What one scenario established (one row of a summary table), for any manipulator.

    manipulator : the Design or chain of the run; columns, cells : its summary-table heading and row cells after
    the name (:meth:`scenarios.subjects.Subject.cells`); described : how a script's result line names its analysis
    ('analytic domain 2', '4 cusps'); expected_cuspidal : the verdict it is judged against (a design's analytic
    classification, a chain's numeric verdict); recording : None when streamed to a viewer (rerun's --connect,
    --serve, --stdout); figure : the PNG figure, None if none was written.
    """

    name: str
    manipulator: object
    columns: tuple[str, ...]
    cells: tuple[str, ...]
    described: str
    expected_cuspidal: bool
    verdict: str
    certified: bool | None
    path_length: float | None
    min_abs_det: float | None
    det_sign_changes: int
    recording: Path | None
    seconds: float
    figure: Path | None = None
    problems: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def consistent(self) -> bool:
        """True iff nothing contradicts the expected verdict."""
        return not self.problems


def zero_crossings(body: Body, path: np.ndarray) -> np.ndarray:
    """Configurations (linear interpolation) where det(J) (``body.det``) changes sign along a sampled path."""
    d = body.det(np.asarray(path, dtype=float))
    i = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
    t = d[i] / (d[i] - d[i + 1])
    return path[i] + t[:, None] * (path[i + 1] - path[i])


class _Job:
    """State shared by the two kinds of scenario.

    subject : the manipulator (:mod:`scenarios.subjects`: its header markdown, its context naming it in the
    problems, its workspace topology for a design); oracle, amap : the oracle's result and the aspects
    (planning.aspects.AspectMap) of the subject's system.
    """

    def __init__(self, name, subject: Subject, oracle, amap, seed, budget):
        self.name, self.subject, self.oracle, self.amap = name, subject, oracle, amap
        self.system, self.body = subject.system, subject.body
        self.header, self.context, self.topology = subject.header(amap), subject.context, subject.topology
        self.seed, self.budget = seed, budget
        self.problems: list[str] = []
        self.certified: bool | None = None
        self.length: float | None = None
        self.min_abs_det: float | None = None

    def solution_labels(self) -> list[str]:
        return [f"q{i + 1}" for i in range(len(self.solutions))]

    def solution_rows(self) -> list[str]:
        """One markdown line per IK solution of the target: angles, det(J), aspect."""
        aspects = self.amap.aspect_of(self.solutions)
        dets = self.body.det(self.solutions)
        return [f"  * q{i + 1} = ({q[0]:+.4f}, {q[1]:+.4f}, {q[2]:+.4f}) rad: det(J) = {d:+.4g}, aspect {a}"
                for i, (q, d, a) in enumerate(zip(self.solutions, dets, aspects))]

    def section_trace(self) -> np.ndarray:
        return self.body.section(self.body.forward(self.motion))

    def solution_index(self, q: np.ndarray) -> int:
        """Index of the IK solution equal to q modulo 2 pi (-1 if none)."""
        d = np.max(np.abs(wrap_angle(self.solutions - np.asarray(q, dtype=float))), axis=1)
        k = int(np.argmin(d))
        return k if d[k] < 1e-6 else -1

    def target_section(self) -> np.ndarray:
        return self.body.section(self.point)

    def pick(self, seed: int) -> np.ndarray:
        """A seeded workspace point (x, y, z), well inside the subject's region of the largest IK count
        (:func:`scenarios.analysis.pick_section_point`), at a seeded azimuth."""
        rho, z, phi = pick_section_point(self.subject.regions, seed)
        return np.array([rho * np.cos(phi), rho * np.sin(phi), z])


class PostureChangeJob(_Job):
    #: Seeded workspace points (of the largest IK count) tried before the oracle's witness point.
    POINT_TRIES = 4

    search: SearchResult | None = None
    optimized: OptimizationResult | None = None
    certificate: Certificate | None = None
    change: PostureChange | None = None

    def compute(self) -> None:
        """Plan, optimise and certify a posture change (the subject's planner, e.g. planning.posture.posture_change).

        The point is first a seeded point well inside the region of the largest
        IK count (a large, visible motion); if no certified posture change is
        found there (its same-sign solutions may lie in different aspects), the
        oracle's witness point, near a cusp, is used.
        """
        w = self.oracle.witness
        if self.oracle.verdict != "cuspidal" or w is None:
            self.problems.append(f"cuspidal {self.context} but the oracle says "
                                 f"{self.oracle.verdict!r}: {self.oracle.evidence.get('reason', '')}")
        candidates = [self.pick(self.seed + k) for k in range(self.POINT_TRIES)]
        if w is not None:
            candidates.append(np.asarray(w.point, dtype=float))
        self.tried: list[tuple[np.ndarray, str]] = []
        for k, point in enumerate(candidates):
            pc = self.subject.plan(point, self.budget.objective, self.seed, self.budget.time_limit,
                                   self.budget.waypoints)
            self.tried.append((point, pc.reason))
            if pc.success:
                self.change = pc
                top = int(self.subject.regions.counts.max())
                self.point_source = ("the oracle's witness point (near a cusp)" if k == self.POINT_TRIES
                                     else f"seeded point {k + 1} of the region of {top} IK solutions")
                break
        if self.change is None:
            self.problems.append("no certified posture change at "
                                 f"{len(candidates)} points: {self.tried[-1][1]}")
            self.point = candidates[-1]
            self.solutions = self.subject.solve(self.point)
            self.motion = straight_joint_path(self.solutions[0], self.solutions[1])
            self.certified = False
            return
        pc = self.change
        self.point = np.asarray(pc.point, dtype=float)
        self.solutions = self.subject.solve(self.point)
        self.search, self.optimized = pc.search, pc.optimization
        self.motion = np.asarray(pc.path, dtype=float)
        # independent of posture_change's own check: certify the path that is recorded
        self.certificate = certify_path(self.system, self.motion, point=self.point)
        self.certified = self.certificate.certified
        self.length = path_length(self.motion)
        self.min_abs_det = self.certificate.min_abs_det_lower_bound
        if not self.certified:
            self.problems.append(f"the posture change is not certified: {self.certificate.reason}")

    def motion_name(self) -> str:
        return "the posture change" if self.change is not None else "the straight motion (no posture change found)"

    def log_extra(self, rec: ScenarioRecorder) -> None:
        w = self.oracle.witness
        if self.search is not None and self.search.success:
            rec.log_joint_path("ompl_path", "the OMPL path", self.search.path, MAGENTA, radius=0.015)
        if self.optimized is not None and self.optimized.success:
            rec.log_joint_path("optimised_path", f"the CasADi-optimised path ({self.optimized.objective}, "
                               f"{self.optimized.status}), the posture change of the timeline", self.optimized.path,
                               BLACK, radius=0.025)
        if w is not None:
            rec.log_joint_path("oracle_witness_path", "the oracle's witness path (near a cusp)", np.asarray(w.path),
                               VIOLET, radius=0.015)

    def figure(self, title: str, budget: Budget):
        paths = {}
        if self.search is not None and self.search.success:
            paths["OMPL path"] = self.search.path
        if self.optimized is not None and self.optimized.success:
            paths["optimised path"] = self.optimized.path
        if not paths:
            paths["path"] = self.motion
        return figures.posture_change_figure(
            self.system, title=title,
            section=dict(n_rho=max(budget.grid, 200), trace=self.section_trace(), target=self.target_section(),
                         nodes=self.topology.nodes),
            joint=dict(aspects=self.amap, ik=self.solutions, paths=paths))

    def markdown(self, title: str) -> str:
        return report.posture_change_markdown(self, title)


class NoPostureChangeJob(_Job):
    #: Smallest sign-change margin (:meth:`sign_change_margin`, a fraction of det_scale) for which the straight
    #: motion between two same-sign IK solutions is shown; below it det(J) only grazes zero in the plot.
    SIGN_CHANGE_MARGIN = 0.02

    def compute(self) -> None:
        if self.oracle.verdict == "cuspidal":
            self.problems.append(f"noncuspidal {self.context} but the oracle found a "
                                 "witness of a nonsingular posture change")
        self.evidence = sample_evidence(self.system, self.amap, self.budget.points, self.seed)
        shared = int(np.count_nonzero(self.evidence.max_per_aspect > 1))
        if shared:
            self.problems.append(f"{shared} sampled points have two IK solutions in one aspect")
        self.point = self.pick(self.seed)
        self.solutions = self.subject.solve(self.point)
        if len(self.solutions) < 2:  # the region grid's count is wrong at this pixel: nothing to record
            raise UnreachablePointError(
                f"the chosen workspace point {[round(float(v), 6) for v in self.point]} has {len(self.solutions)} "
                "IK solution(s), fewer than the region grid counts there: no motion between two solutions to record "
                "(try another --seed or a finer --grid)")
        dets = self.body.det(self.solutions)
        self.attempts: list[tuple[int, int, SearchResult]] = []
        margin = 1e-6 * self.subject.det_scale
        m = len(self.solutions)
        for i in range(m):
            for j in range(i + 1, m):
                if np.sign(dets[i]) == np.sign(dets[j]):
                    res = search_path(self.system, self.solutions[i], self.solutions[j], margin=margin,
                                      time_limit=self.budget.time_limit, seed=self.seed,
                                      max_iterations=self.budget.planner_iterations)
                    self.attempts.append((i, j, res))
                    if res.success:
                        self.problems.append(f"the planner joined q{i + 1} and q{j + 1} without a singularity")
        self.pair = self.crossing_pair()
        i, j = self.pair
        self.motion = straight_joint_path(self.solutions[i], self.solutions[j])
        self.crossings = zero_crossings(self.body, self.motion)

    def sign_change_margin(self, i: int, j: int) -> float:
        """min(max det(J), -min det(J)) along the straight motion q_i -> q_j, over det_scale: > 0 iff det(J)
        takes both signs there; the larger, the plainer the sign change in the det(J) plot."""
        det = self.body.det(straight_joint_path(self.solutions[i], self.solutions[j]))
        return float(min(np.max(det), -np.min(det)) / self.subject.det_scale)

    def crossing_pair(self) -> tuple[int, int]:
        """The IK solutions (i, j) joined by the straight motion of the timeline: among the planner's attempts
        (same sign of det(J)), the one whose det(J) changes sign most plainly (:meth:`sign_change_margin`), if
        that margin is at least SIGN_CHANGE_MARGIN; otherwise the plainest of all pairs (opposite signs too)."""
        attempted = [(a, b) for a, b, _ in self.attempts]
        m = len(self.solutions)
        pairs = [(a, b) for a in range(m) for b in range(a + 1, m)]
        if not pairs:
            return 0, 1
        score = {p: self.sign_change_margin(*p) for p in pairs}
        best = max(attempted, key=lambda p: score[p], default=None)
        if best is not None and score[best] >= self.SIGN_CHANGE_MARGIN:
            return best
        return max(pairs, key=lambda p: score[p])

    def motion_name(self) -> str:
        i, j = self.pair
        return f"the straight motion q{i + 1} -> q{j + 1}"

    def log_extra(self, rec: ScenarioRecorder) -> None:
        i, j = self.pair
        rec.log_joint_path("crossing_path", f"the straight motion q{i + 1} -> q{j + 1} of the timeline, which "
                           "crosses det(J) = 0", self.motion, VIOLET)
        for k, (a, b, res) in enumerate(self.attempts):
            if res.explored is not None and len(res.explored):
                pair = f"q{a + 1} -> q{b + 1}"
                rec.log_joint_segments(f"planner_attempts/q{a + 1}_q{b + 1}", f"the trees the planner grew in its "
                                       f"failed attempt {pair} ({res.status}, {len(res.explored)} edges)",
                                       res.explored, ATTEMPT_COLORS[k % len(ATTEMPT_COLORS)],
                                       f"planner attempt {pair}: {res.status}")
        if len(self.crossings):
            names = [f"det(J) = 0 crossing {k + 1}" for k in range(len(self.crossings))]
            rec.log_joint_points("crossings", "where the straight motion crosses det(J) = 0",
                                 wrap_angle(self.crossings[:, 1:3]), RED, names)
            rec.log_section_points("crossings", f"images of the det(J) = 0 crossings ({RED[1]})",
                                   self.body.section(self.body.forward(self.crossings)), RED[0], names)
        ev = self.evidence
        ok = ev.max_per_aspect <= 1
        colors = np.where(ok[:, None], np.array([[0, 120, 0]]), np.array([RED[0]])).astype(np.uint8)
        rec.log_section_points("aspect_evidence", f"{len(ok)} seeded workspace points: dark green if their IK "
                               "solutions lie in different aspects, red if two share one "
                               f"({int(np.count_nonzero(~ok))} red)", ev.section, colors,
                               [f"{n} IK solutions, at most {k} per aspect" for n, k in
                                zip(ev.solutions, ev.max_per_aspect)])

    def figure(self, title: str, budget: Budget):
        return figures.posture_change_figure(
            self.system, title=title,
            section=dict(n_rho=max(budget.grid, 200), trace=self.section_trace(), target=self.target_section(),
                         nodes=self.topology.nodes),
            joint=dict(aspects=self.amap, ik=self.solutions, paths={"straight motion (crosses det = 0)": self.motion}))

    def markdown(self, title: str) -> str:
        return report.no_posture_change_markdown(self, title)


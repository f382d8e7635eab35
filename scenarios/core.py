"""The two kinds of scenario, shared by the scripts: computation, recording, figure, verdict.

:func:`run_scenario` picks the kind from the **analytic** classification of
the design (condition (7) of the paper), so a design override never makes a
script show the wrong thing:

* cuspidal design (domains 2, 3, 4): :func:`planning.oracle.cuspidality_oracle`
  gives its verdict and a certified witness (a point near a cusp and two IK
  solutions of it in one aspect); the scenario then makes a posture change
  at a seeded point well inside the region of the largest IK count (a larger
  motion, easier to see; the witness point if none works) with
  :func:`planning.posture.posture_change`: OMPL search
  (:mod:`planning.search`), CasADi optimisation (:mod:`planning.optimize`),
  and certifies the recorded path again with
  :func:`planning.certify.certify_path`. The recording shows the manipulator
  moving along the certified path: a nonsingular posture change.
* noncuspidal design (domains 1, 5): the evidence that no nonsingular posture
  change exists: the oracle's verdict and evidence; the aspects; seeded
  workspace points whose IK solutions all lie in different aspects; the
  planner's failed attempts between the same-sign IK solutions of a point of
  the largest IK count; and, on the timeline, the straight joint-space motion
  between two IK solutions of that point, along which det(J) changes sign.

The result (:class:`ScenarioResult`) says whether the outcome agrees with the
analytic classification; ``python -m scenarios`` exits non-zero when one
does not.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from kinematics import Design, forward_kinematics, inverse_kinematics
from kinematics.classification import CUSPIDAL_DOMAINS, Classification, classify
from kinematics.errors import InvalidDesignError
from kinematics.singularities import singular_curves
from planning.aspects import label_aspects
from planning.evidence import sample_evidence
from planning.certify import Certificate, certify_path
from planning.optimize import OptimizationResult
from planning.oracle import OracleBudget, cuspidality_oracle
from planning.posture import PostureChange, posture_change
from planning.search import SearchResult, search_path

from . import figures, report
from .analysis import det_along, ik_count_grid, path_length, sign_changes, straight_joint_path
from kinematics.angles import wrap_angle
from .recording import ScenarioRecorder

__all__ = ["Budget", "ScenarioResult", "run_scenario", "pick_point"]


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


@dataclass
class ScenarioResult:
    """What one scenario established (one row of the summary table)."""

    name: str
    design: Design
    classification: Classification
    expected_cuspidal: bool
    verdict: str
    certified: bool | None
    path_length: float | None
    min_abs_det: float | None
    det_sign_changes: int
    recording: Path
    figure: Path | None
    seconds: float
    problems: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def consistent(self) -> bool:
        """True iff nothing contradicts the analytic classification."""
        return not self.problems


def pick_point(design: Design, seed: int, n_rho: int = 160) -> np.ndarray:
    """A workspace point (x, y, z) with the largest IK count, away from the singular curves.

    Chosen (seeded) among the pixel centres of :func:`scenarios.analysis.ik_count_grid`
    whose eight neighbours have the same count, rotated by a seeded theta1.
    """
    grid = ik_count_grid(design, n_rho)
    c = grid.counts
    top = int(c.max())
    inner = np.zeros_like(c, dtype=bool)
    inner[1:-1, 1:-1] = True
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            inner &= np.roll(c, (di, dj), axis=(0, 1)) == top
    rows, cols = np.nonzero(inner)
    if rows.size == 0:
        rows, cols = np.nonzero(c == top)
    rng = np.random.default_rng(seed)
    k = int(rng.integers(rows.size))
    rho0, _, _, z1 = grid.extent
    rho = rho0 + grid.pixel * (cols[k] + 0.5)
    z = z1 - grid.pixel * (rows[k] + 0.5)
    phi = float(rng.uniform(-np.pi, np.pi))
    return np.array([rho * np.cos(phi), rho * np.sin(phi), z])


def _zero_crossings(design: Design, path: np.ndarray) -> np.ndarray:
    """Configurations (linear interpolation) where det(J) changes sign along a sampled path."""
    d = det_along(design, path)
    i = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
    t = d[i] / (d[i] - d[i + 1])
    return path[i] + t[:, None] * (path[i + 1] - path[i])


def run_scenario(name: str, nominal_domain: int, design: Design, out: Path, seed: int, budget: Budget,
                 title: str) -> ScenarioResult:
    """Run one scenario, write ``out/<name>.rrd`` (and ``out/figures/<name>.png``); return its result."""
    t0 = time.perf_counter()
    cls = classify(design)
    if cls.analytic_domain == 0:
        where = "r2 = 0 (non-generic)" if cls.on_surface == "r2" else f"the separating surface {cls.on_surface}"
        raise InvalidDesignError(f"the design lies on {where}: choose one inside a domain")
    expected = cls.analytic_domain in CUSPIDAL_DOMAINS
    out = Path(out)
    rrd = out / f"{name}.rrd"
    fig_path = out / "figures" / f"{name}.png" if budget.figure else None
    notes: list[str] = []
    if cls.analytic_domain != nominal_domain:
        notes.append(f"the design is in domain {cls.analytic_domain}, not the scenario's domain {nominal_domain}")
        # the title follows what is shown, not the scenario's name
        title = (f"domain {cls.analytic_domain}: {'a' if expected else 'no'} nonsingular posture change "
                 f"(design given to the domain-{nominal_domain} scenario)")
    oracle = cuspidality_oracle(design, seed=seed, budget=OracleBudget(time_limit=budget.oracle_budget))
    amap = label_aspects(design, budget.aspect_resolution)
    regions = ik_count_grid(design, budget.grid)
    curves = singular_curves(design, 1025)
    kind = _PostureChange if expected else _NoPostureChange
    job = kind(name, design, cls, oracle, amap, seed, budget)
    job.compute()
    azimuth = float(np.arctan2(job.point[1], job.point[0]))
    with ScenarioRecorder(rrd, name, design, seed, title, azimuth) as rec:
        rec.log_workspace(curves, cls.cusps, regions, job.point)
        rec.log_joint_space(curves, amap.labels, amap.signs)
        rec.log_ik_solutions(job.solutions, job.solution_labels())
        job.log_extra(rec)
        det = rec.log_motion(job.motion)
        rec.log_info(job.markdown(title))
    if fig_path is not None:
        figures.save(job.figure(title, budget), fig_path)
    problems = list(job.problems)
    if cls.numeric_domain != cls.analytic_domain:
        problems.append(f"numeric domain {cls.numeric_domain} != analytic domain {cls.analytic_domain}")
    changes = sign_changes(det)
    if expected and changes:
        problems.append(f"det(J) changes sign {changes} times along the logged posture change")
    return ScenarioResult(
        name=name, design=design, classification=cls, expected_cuspidal=expected, verdict=oracle.verdict,
        certified=job.certified, path_length=job.length, min_abs_det=job.min_abs_det, det_sign_changes=changes,
        recording=rrd, figure=fig_path, seconds=time.perf_counter() - t0, problems=problems, notes=notes)


class _Job:
    """State shared by the two kinds of scenario."""

    def __init__(self, name, design, cls, oracle, amap, seed, budget):
        self.name, self.design, self.cls, self.oracle, self.amap = name, design, cls, oracle, amap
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
        dets = det_along(self.design, self.solutions)
        return [f"  * q{i + 1} = ({q[0]:+.4f}, {q[1]:+.4f}, {q[2]:+.4f}) rad: det(J) = {d:+.4g}, aspect {a}"
                for i, (q, d, a) in enumerate(zip(self.solutions, dets, aspects))]

    def section_trace(self) -> np.ndarray:
        p = forward_kinematics(self.design, self.motion)
        return np.stack([np.hypot(p[:, 0], p[:, 1]), p[:, 2]], axis=-1)

    def solution_index(self, q: np.ndarray) -> int:
        """Index of the IK solution equal to q modulo 2 pi (-1 if none)."""
        d = np.max(np.abs(wrap_angle(self.solutions - np.asarray(q, dtype=float))), axis=1)
        k = int(np.argmin(d))
        return k if d[k] < 1e-6 else -1

    def target_section(self) -> np.ndarray:
        return np.array([np.hypot(self.point[0], self.point[1]), self.point[2]])


class _PostureChange(_Job):
    #: Seeded workspace points (of the largest IK count) tried before the oracle's witness point.
    POINT_TRIES = 4

    search: SearchResult | None = None
    optimized: OptimizationResult | None = None
    certificate: Certificate | None = None
    change: PostureChange | None = None

    def compute(self) -> None:
        """Plan, optimise and certify a posture change (planning.posture.posture_change).

        The point is first a seeded point well inside the region of the largest
        IK count (a large, visible motion); if no certified posture change is
        found there (its same-sign solutions may lie in different aspects), the
        oracle's witness point, near a cusp, is used.
        """
        w = self.oracle.witness
        if self.oracle.verdict != "cuspidal" or w is None:
            self.problems.append(f"cuspidal design (domain {self.cls.analytic_domain}) but the oracle says "
                                 f"{self.oracle.verdict!r}: {self.oracle.evidence.get('reason', '')}")
        candidates = [pick_point(self.design, self.seed + k, self.budget.grid) for k in range(self.POINT_TRIES)]
        if w is not None:
            candidates.append(np.asarray(w.point, dtype=float))
        self.tried: list[tuple[np.ndarray, str]] = []
        for k, point in enumerate(candidates):
            pc = posture_change(self.design, point, objective=self.budget.objective, seed=self.seed,
                                time_limit=self.budget.time_limit, n_waypoints=self.budget.waypoints)
            self.tried.append((point, pc.reason))
            if pc.success:
                self.change = pc
                top = int(ik_count_grid(self.design, self.budget.grid).counts.max())
                self.point_source = ("the oracle's witness point (near a cusp)" if k == self.POINT_TRIES
                                     else f"seeded point {k + 1} of the region of {top} IK solutions")
                break
        if self.change is None:
            self.problems.append("no certified posture change at "
                                 f"{len(candidates)} points: {self.tried[-1][1]}")
            self.point = candidates[-1]
            ik = inverse_kinematics(self.design, self.point).q
            self.solutions = ik[~np.isnan(ik[:, 0])]
            self.motion = straight_joint_path(self.solutions[0], self.solutions[1])
            self.certified = False
            return
        pc = self.change
        self.point = np.asarray(pc.point, dtype=float)
        ik = inverse_kinematics(self.design, self.point).q
        self.solutions = ik[~np.isnan(ik[:, 0])]
        self.search, self.optimized = pc.search, pc.optimization
        self.motion = np.asarray(pc.path, dtype=float)
        # independent of posture_change's own check: certify the path that is recorded
        self.certificate = certify_path(self.design, self.motion, point=self.point)
        self.certified = self.certificate.certified
        self.length = path_length(self.motion)
        self.min_abs_det = self.certificate.min_abs_det_lower_bound
        if not self.certified:
            self.problems.append(f"the posture change is not certified: {self.certificate.reason}")

    def log_extra(self, rec: ScenarioRecorder) -> None:
        w = self.oracle.witness
        if self.search is not None and self.search.success:
            rec.log_joint_path("ompl_path", self.search.path, (200, 0, 200), "OMPL path", radius=0.015)
        if self.optimized is not None and self.optimized.success:
            rec.log_joint_path("optimised_path", self.optimized.path, (20, 20, 20),
                               f"optimised path ({self.optimized.objective}, {self.optimized.status})", radius=0.025)
        if w is not None:
            rec.log_joint_path("oracle_witness_path", np.asarray(w.path), (255, 127, 14),
                               "the oracle's witness path (near a cusp)", radius=0.015)

    def figure(self, title: str, budget: Budget):
        paths = {}
        if self.search is not None and self.search.success:
            paths["OMPL path"] = self.search.path
        if self.optimized is not None and self.optimized.success:
            paths["optimised path"] = self.optimized.path
        if not paths:
            paths["path"] = self.motion
        return figures.posture_change_figure(
            self.design, title=title,
            section=dict(n_rho=max(budget.grid, 200), trace=self.section_trace(), target=self.target_section()),
            joint=dict(aspects=self.amap, ik=self.solutions, paths=paths))

    def markdown(self, title: str) -> str:
        return report.posture_change_markdown(self, title)


class _NoPostureChange(_Job):
    def compute(self) -> None:
        if self.oracle.verdict == "cuspidal":
            self.problems.append(f"noncuspidal design (domain {self.cls.analytic_domain}) but the oracle found a "
                                 "witness of a nonsingular posture change")
        self.evidence = sample_evidence(self.design, self.amap, self.budget.points, self.seed)
        shared = int(np.count_nonzero(self.evidence.max_per_aspect > 1))
        if shared:
            self.problems.append(f"{shared} sampled points have two IK solutions in one aspect")
        self.point = pick_point(self.design, self.seed, self.budget.grid)
        ik = inverse_kinematics(self.design, self.point).q
        self.solutions = ik[~np.isnan(ik[:, 0])]
        dets = det_along(self.design, self.solutions)
        self.attempts: list[tuple[int, int, SearchResult]] = []
        margin = 1e-6 * self.design.d4 * self.design.reach**2
        m = len(self.solutions)
        for i in range(m):
            for j in range(i + 1, m):
                if np.sign(dets[i]) == np.sign(dets[j]):
                    res = search_path(self.design, self.solutions[i], self.solutions[j], margin=margin,
                                      time_limit=self.budget.time_limit, seed=self.seed,
                                      max_iterations=self.budget.planner_iterations)
                    self.attempts.append((i, j, res))
                    if res.success:
                        self.problems.append(f"the planner joined q{i + 1} and q{j + 1} without a singularity")
        if self.attempts:
            i, j, _ = self.attempts[0]
        else:
            i, j = 0, 1
        self.pair = (i, j)
        self.motion = straight_joint_path(self.solutions[i], self.solutions[j])
        self.crossings = _zero_crossings(self.design, self.motion)
        self.crossing_length = path_length(self.motion)  # not a posture change: no path length in the table

    def log_extra(self, rec: ScenarioRecorder) -> None:
        i, j = self.pair
        rec.log_joint_path("crossing_path", self.motion, (255, 127, 14),
                           f"straight motion q{i + 1} -> q{j + 1} (crosses det(J) = 0)")
        if len(self.crossings):
            rec.log_joint_points("crossings", wrap_angle(self.crossings[:, 1:3]), (214, 39, 40),
                                 [f"det(J) = 0 crossing {k + 1}" for k in range(len(self.crossings))])
            p = forward_kinematics(self.design, self.crossings)
            rec.log_section_points("crossings", np.stack([np.hypot(p[:, 0], p[:, 1]), p[:, 2]], axis=-1),
                                   (214, 39, 40), [f"singular crossing {k + 1}" for k in range(len(p))])
        ev = self.evidence
        ok = ev.max_per_aspect <= 1
        colors = np.where(ok[:, None], np.array([[44, 160, 44]]), np.array([[214, 39, 40]])).astype(np.uint8)
        rec.log_section_points("aspect_evidence", ev.section, colors,
                               [f"{n} IK solutions, at most {k} per aspect" for n, k in
                                zip(ev.solutions, ev.max_per_aspect)])

    def figure(self, title: str, budget: Budget):
        return figures.posture_change_figure(
            self.design, title=title,
            section=dict(n_rho=max(budget.grid, 200), trace=self.section_trace(), target=self.target_section()),
            joint=dict(aspects=self.amap, ik=self.solutions, paths={"straight motion (crosses det = 0)": self.motion}))

    def markdown(self, title: str) -> str:
        return report.no_posture_change_markdown(self, title)


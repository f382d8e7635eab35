"""The one runner: a scenario of the catalogue (any manipulator), or the whole suite in worker processes.

:func:`run_scenario` computes one scenario of a design or a chain (its kind chosen
by the subject's expected verdict, :mod:`scenarios.subjects`, :mod:`scenarios.core`),
records it and draws its figure (designs); :func:`run_suite` runs several, and the
paper figures, with :func:`planning.parallel.parallel_map`. Every file is written
under a temporary name tagged with the run's token and renamed when whole
(:mod:`atlas.outputs`); when a run is interrupted (Ctrl-C, SIGTERM, an error) the
workers are terminated at once and the run's temporaries removed, so the output
folder holds only whole files.
"""

from __future__ import annotations

import os
import secrets
import time
from pathlib import Path

import numpy as np

from atlas.outputs import remove_stale_temporaries, remove_temporaries
from planning.aspects import label_aspects
from planning.oracle import OracleBudget
from planning.parallel import parallel_map

from . import figures
from .analysis import sign_changes
from .catalogue import DEFAULT_SEED, run_name, scenario
from .core import Budget, NoPostureChangeJob, PostureChangeJob, ScenarioResult
from .limits_posture_change import run_scenario as run_limits
from .recording import ScenarioRecorder, Sink
from .subjects import subject_of
from .topologies import write_workspace_topologies

__all__ = ["LIMITS_TASK", "TOPOLOGIES_TASK", "new_token", "run_one", "run_scenario", "run_suite"]


def new_token() -> str:
    """A fresh tag for the temporary files of one run (process id and 6 random hex digits)."""
    return f"{os.getpid()}x{secrets.token_hex(3)}"


def run_scenario(name: str, manipulator: object, out: Path, seed: int, budget: Budget, title: str, *,
                 domain: int | None = None, source: str = "", sink: Sink | None = None,
                 token: str | None = None) -> ScenarioResult:
    """Run one scenario of ``manipulator`` (a Design or a chain), write ``out/<name>.rrd`` (and, for a design,
    ``out/figures/<name>.png``); return its result.

    ``domain``: a design scenario's nominal domain; ``source``: where a chain comes from
    (:func:`scenarios.subjects.subject_of`). ``sink`` sends the recording elsewhere (another file, a viewer);
    ``token`` tags the temporary names of the files being written (:mod:`atlas.outputs`). InvalidDesignError
    for a design on a separating surface, DegenerateDesignError for a chain whose axes 1 and 2 are parallel
    or meet.
    """
    t0 = time.perf_counter()
    subject = subject_of(manipulator, budget.grid, title, domain=domain, source=source)
    title, out = subject.title, Path(out)
    sink = sink or Sink(out / f"{name}.rrd", token=token)
    fig_path = out / "figures" / f"{name}.png" if budget.figure and subject.draws_figure else None
    oracle = subject.oracle(seed, OracleBudget(time_limit=budget.oracle_budget))
    amap = label_aspects(manipulator, budget.aspect_resolution)
    job = (PostureChangeJob if subject.expected_cuspidal else NoPostureChangeJob)(
        name, subject, oracle, amap, seed, budget)
    job.compute()
    azimuth = float(np.arctan2(job.point[1], job.point[0]))
    with ScenarioRecorder(sink, name, subject.body, seed, title, azimuth, job.motion) as rec:
        picture = subject.picture(job.point, rec.centre)
        rec.log_items(picture.workspace)
        rec.log_aspects(amap.labels, amap.signs)
        rec.log_items(picture.joint)
        rec.log_ik_solutions(job.solutions, job.solution_labels())
        job.log_extra(rec)
        det = rec.log_motion(job.motion_name())
        rec.log_info(job.markdown(title))
    if fig_path is not None:
        figures.save(job.figure(title, budget), fig_path, token)
    problems, notes = subject.assess(oracle, amap)
    changes = sign_changes(det)
    if subject.expected_cuspidal and changes:
        problems.append(f"det(J) changes sign {changes} times along the logged posture change")
    return ScenarioResult(
        name=name, manipulator=manipulator, columns=subject.columns, cells=subject.cells(),
        described=subject.described(), expected_cuspidal=subject.expected_cuspidal, verdict=oracle.verdict,
        certified=job.certified, path_length=job.length, min_abs_det=job.min_abs_det, det_sign_changes=changes,
        recording=None if sink.streams else sink.path, figure=fig_path, seconds=time.perf_counter() - t0,
        problems=job.problems + problems, notes=subject.notes + notes)


def run_one(name: str, out: Path, seed: int, budget: Budget, token: str | None = None) -> ScenarioResult:
    """Run the catalogue's scenario ``name`` with its default manipulator."""
    # another seed than the default is a run of its own: its files say so (catalogue.run_name), the default ones stay
    run_as = run_name(name, [] if seed == DEFAULT_SEED else [("seed", seed)])
    row = scenario(name)
    return run_scenario(run_as, row.manipulator, out, seed, budget, row.title, domain=row.domain, source=row.source,
                        token=token)


#: The suite's task that writes the workspace-topology recording and gallery (:mod:`scenarios.topologies`).
TOPOLOGIES_TASK = "workspace topologies"
#: The suite's task that runs the joint-limits scenario (:mod:`scenarios.limits_posture_change`): three rows.
LIMITS_TASK = "joint limits"


def _task(task: tuple) -> ScenarioResult | list[Path]:
    """One unit of the suite (module level, so that worker processes can run it)."""
    what, out, seed, budget, token, pixels = task
    if what is None:
        return figures.write_paper_figures(Path(out) / "figures", n_rho=pixels, token=token)
    if what == TOPOLOGIES_TASK:
        return write_workspace_topologies(out, n_rho=budget.grid, token=token)
    if what == LIMITS_TASK:
        return run_limits(out, seed, token=token, figure=budget.figure)[0]
    return run_one(what, out, seed, budget, token)


def run_suite(names: list[str], out: Path, seed: int, budget: Budget, *, jobs: int = 2,
              paper_figures: bool = True, topologies: bool = True, limits: bool = False,
              figure_pixels: int = 240) -> tuple[list[ScenarioResult], list[Path], list[Path]]:
    """Run the scenarios ``names`` and (optionally) write the paper figures and the workspace topologies, and
    run the joint-limits scenario (``limits``: its three rows follow those of ``names``).

    ``jobs`` worker processes (1: in this process) of :func:`planning.parallel.parallel_map`.
    Returns the results in the order of ``names``, the paper figures' paths, and the paths of
    ``workspace_topologies.rrd`` and its PNG gallery (regions at ``budget.grid`` pixels across;
    empty without ``topologies``). On any exception (KeyboardInterrupt included) the workers are
    terminated at once, the run's temporary files removed, and the exception propagates.
    """
    out, token = Path(out), new_token()
    remove_stale_temporaries(out)
    extra = ([None] if paper_figures else []) + ([TOPOLOGIES_TASK] if topologies else []) + (
        [LIMITS_TASK] if limits else [])
    tasks = [(what, out, seed, budget, token, figure_pixels) for what in extra + list(names)]
    results = parallel_map(_task, tasks, workers=jobs)
    try:
        done = list(results)
    except BaseException:
        results.close()  # terminates the workers (if the exception did not already)
        remove_temporaries(out, token)
        raise
    figs = done.pop(0) if paper_figures else []
    topology_files = done.pop(0) if topologies else []
    limit_rows = done.pop(0) if limits else []
    return done + limit_rows, figs, topology_files

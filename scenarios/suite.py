"""The scenario suite: the list of scenarios and a runner (in-process or in worker processes)."""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from . import (
    domain1_no_posture_change,
    domain2_posture_change,
    domain3_posture_change,
    domain4_posture_change,
    domain5_no_posture_change,
)
from .core import Budget, ScenarioResult, run_scenario
from .figures import write_paper_figures

__all__ = ["SCENARIOS", "run_one", "run_suite"]

#: The scenario scripts, in the order of the summary table.
SCENARIOS = (
    domain2_posture_change,
    domain3_posture_change,
    domain4_posture_change,
    domain1_no_posture_change,
    domain5_no_posture_change,
)


def run_one(name: str, out: Path, seed: int, budget: Budget) -> ScenarioResult:
    """Run the scenario ``name`` (a module's NAME) with its default design."""
    module = next((m for m in SCENARIOS if m.NAME == name), None)
    if module is None:
        raise ValueError(f"unknown scenario {name!r}; known: {', '.join(m.NAME for m in SCENARIOS)}")
    return run_scenario(module.NAME, module.DOMAIN, module.DESIGN, out, seed, budget, module.TITLE)


def _paper_figures(out: Path, n_rho: int) -> list[Path]:
    return write_paper_figures(Path(out) / "figures", n_rho=n_rho)


def run_suite(names: list[str], out: Path, seed: int, budget: Budget, *, jobs: int = 2,
              paper_figures: bool = True, figure_pixels: int = 240) -> tuple[list[ScenarioResult], list[Path]]:
    """Run the scenarios ``names`` and (optionally) write the paper figures.

    jobs > 1 runs them in that many worker processes (started with spawn: the
    parent holds threads, of BLAS and of rerun's runtime, that fork would not
    copy). Returns the results in the order of ``names`` and the figure paths.
    """
    if jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {jobs}")
    out = Path(out)
    if jobs == 1:
        results = [run_one(n, out, seed, budget) for n in names]
        figs = _paper_figures(out, figure_pixels) if paper_figures else []
        return results, figs
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        fig_future = pool.submit(_paper_figures, out, figure_pixels) if paper_figures else None
        futures = [pool.submit(run_one, n, out, seed, budget) for n in names]
        results = [f.result() for f in futures]
        figs = [] if fig_future is None else fig_future.result()
    return results, figs

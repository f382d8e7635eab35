"""The planning oracle on designs sampled across an atlas grid, against condition (7).

Sampling (seeded): the grid designs are grouped by analytic domain (1..5;
designs on a surface are left out), each group is shuffled by
``numpy.random.default_rng(seed)``, and designs are taken from the groups in
turn (1, 2, 3, 4, 5, 1, 2, ...) until N are drawn, so every domain present
gets about N / 5 designs and the non-cuspidal domains 1 and 5 are not
swamped by the large cuspidal ones. Design i of the sample runs the oracle
with its own seed, ``SeedSequence(seed).spawn(N)[i]``.

Each oracle run is a task on the sweep's backend; its JSON result is kept in
the cache directory (keyed by the design, its seed, the budget and a
fingerprint of the planning code), so a rerun of the same atlas does not
replan. The oracle is seeded, so a cached verdict is the one a new run would
give, unless the run's time limit is what stopped it (then the verdict is
inconclusive and its evidence says so).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import threading
import warnings
from pathlib import Path

import numpy as np

from kinematics import CuspidalError, Design
from kinematics.surfaces import condition7
from kinematics.validation import as_integer, as_optional_real
from planning import oracle

from .outputs import atomic_output
from .result import AtlasResult
from .sweep import Progress

__all__ = ["sample_designs", "stratified_sample", "run_cached", "oracle_task", "run_oracle", "OracleCache", "ORACLE_LOCK",
           "MAX_SEED"]

log = logging.getLogger(__name__)

#: Seeds go to numpy's Generator and to OMPL's RNG (an unsigned 32-bit seed).
MAX_SEED = 2**32 - 1
ORACLE_LOCK = threading.Lock()


def _planning_fingerprint() -> str:
    import planning

    h = hashlib.sha256()
    for p in sorted(Path(planning.__file__).parent.glob("*.py")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def sample_designs(result: AtlasResult, n: int, seed: int) -> np.ndarray:
    """Flat grid indices of n designs, stratified by analytic domain (see the module doc)."""
    n = as_integer("oracle sample size", n, minimum=0)
    seed = as_integer("seed", seed, minimum=0, maximum=MAX_SEED)
    dom = result.fields["analytic_domain"].ravel()
    return stratified_sample(dom, range(1, 6), n, np.random.default_rng(seed), what="designs",
                             population="designs off the surfaces")


def stratified_sample(labels: np.ndarray, keys, n: int, rng: np.random.Generator, *, what: str,
                      population: str, eligible: np.ndarray | bool = True) -> np.ndarray:
    """Flat indices of n entries of ``labels`` (shape (m,)), taken in turn from its groups.

    Group j holds the indices where ``labels == keys[j]`` (and ``eligible``, a (m,) mask), shuffled by ``rng`` (one permutation per key,
    in the order of ``keys``; empty groups are dropped); the sample takes the first entry of every
    group, then the second, ... until n are drawn, so a small group is not swamped by a large one.
    CuspidalError when the groups hold fewer than n entries (``what``, ``population``: how the message
    names the sample's items and the grouped ones).
    """
    groups = [rng.permutation(np.flatnonzero(eligible & (labels == k))) for k in keys]
    groups = [g for g in groups if g.size]
    total = sum(g.size for g in groups)
    if n > total:
        raise CuspidalError(f"an oracle sample of {n} {what}: the grid has only {total} {population}")
    picked: list[int] = []
    depth = 0
    while len(picked) < n:
        for g in groups:
            if depth < g.size and len(picked) < n:
                picked.append(int(g[depth]))
        depth += 1
    return np.array(picked, dtype=np.int64)



def run_cached(task, args: list[tuple], cache: OracleCache, backend, progress: Progress | None = None,
               key=lambda a: a) -> dict[int, dict]:
    """{i: result of ``task(*args[i])``}: read from ``cache`` (under ``key(args[i])``) where it is there, else
    run on ``backend`` (in any order) and saved. ``progress("oracle", done, total)`` is called after the
    cache look-ups (done = runs found there) and after each run."""
    n = len(args)
    done: dict[int, dict] = {}
    todo = []
    for i, a in enumerate(args):
        hit = cache.load(key(a))
        if hit is None:
            todo.append(i)
        else:
            done[i] = hit
    if progress is not None:
        progress("oracle", len(done), n)
    position = {a: i for i, a in enumerate(args)}
    for a, res in backend.map_unordered(task, [args[i] for i in todo]):
        i = position[a]
        cache.save(key(a), res)
        done[i] = res
        if progress is not None:
            progress("oracle", len(done), n)
    return done

def oracle_task(d2: float, d3: float, d4: float, r2: float, seed: int, time_limit: float | None) -> dict:
    """One oracle run (a dask task): the verdict and the oracle's JSON record.

    ``time_limit`` (s) replaces the default of ``planning.oracle.OracleBudget``.
    Warnings raised during the run are recorded (message and count) in the
    result rather than printed by the worker.
    """
    design = Design(d3=d3, d4=d4, r2=r2, d2=d2)
    budget = None if time_limit is None else oracle.OracleBudget(time_limit=float(time_limit))
    # One run at a time per process: the planner's RNG (OMPL) and the warnings filters are
    # process-global, so concurrent runs in threads of one worker would not be reproducible.
    with ORACLE_LOCK, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = oracle.cuspidality_oracle(design, seed=int(seed), budget=budget)
    seen: dict[str, int] = {}
    for w in caught:
        key = f"{w.category.__name__}: {w.message} ({Path(w.filename).name}:{w.lineno})"
        seen[key] = seen.get(key, 0) + 1
    return {"verdict": str(res.verdict), "record": res.as_dict(), "warnings": seen}


class OracleCache:
    """Oracle results on disk under ``root / "oracle"`` (None: none kept), one JSON file per run, keyed by
    a fingerprint of ``planning/`` and the run's arguments (checked again on load)."""

    def __init__(self, root: Path | None):
        self.dir = None if root is None else Path(root) / "oracle"
        if self.dir is not None:
            self.dir.mkdir(parents=True, exist_ok=True)
        self.code = _planning_fingerprint()

    def _path(self, args: tuple) -> Path | None:
        if self.dir is None:
            return None
        key = hashlib.sha256(json.dumps([self.code, *args]).encode()).hexdigest()[:24]
        return self.dir / f"{key}.json"

    def load(self, args: tuple) -> dict | None:
        p = self._path(args)
        if p is None or not p.exists():
            return None
        try:
            out = json.loads(p.read_text())
            if out.get("args") != list(args):
                raise ValueError("arguments differ")
            return out["result"]
        except (OSError, ValueError, KeyError) as exc:
            log.warning("oracle cache file %s is unreadable (%s): replanning", p, exc)
            p.unlink(missing_ok=True)
            return None

    def save(self, args: tuple, result: dict) -> None:
        p = self._path(args)
        if p is None:
            return
        with atomic_output(p) as tmp:
            tmp.write_text(json.dumps({"args": list(args), "result": result}, allow_nan=False))


def run_oracle(result: AtlasResult, n: int, seed: int, backend, time_limit: float | None = None,
               cache_root: str | os.PathLike | None = None,
               progress: Progress | None = None) -> tuple[dict[str, np.ndarray], list[dict]]:
    """Run the oracle on n sampled designs; returns (arrays for the npz, JSON records).

    The arrays: index (flat grid index), d3, d4, r2, seed (of the run), sample_seed, verdict, condition7,
    numeric_domain, analytic_domain; one row per design in sample order. ``progress("oracle", done, total)``
    is called at the start (done = runs found in the cache) and after each run.
    """
    time_limit = as_optional_real("oracle time limit", time_limit, positive=True)
    spec = result.spec
    idx = sample_designs(result, n, seed)
    d3, d4, r2 = spec.designs(idx)
    seeds = [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(n)]
    cache = OracleCache(None if cache_root is None else Path(cache_root))
    args = [(float(spec.d2), float(d3[i]), float(d4[i]), float(r2[i]), seeds[i],
             None if time_limit is None else float(time_limit)) for i in range(n)]
    done = run_cached(oracle_task, args, cache, backend, progress)
    verdict = np.array([done[i]["verdict"] for i in range(n)], dtype="U12")
    f = result.fields
    arrays = {
        "index": idx,
        "d3": d3.astype(float), "d4": d4.astype(float), "r2": r2.astype(float),
        "seed": np.array(seeds, dtype=np.uint64),
        "sample_seed": np.full(n, seed, dtype=np.int64),
        "verdict": verdict,
        "condition7": np.asarray(condition7(spec.d2, d3, d4, r2), dtype=bool),
        "numeric_domain": f["numeric_domain"].ravel()[idx],
        "analytic_domain": f["analytic_domain"].ravel()[idx],
    }
    records = [{"design": {"d2": a[0], "d3": a[1], "d4": a[2], "r2": a[3]}, "seed": a[4],
                "condition7": bool(arrays["condition7"][i]), "numeric_domain": int(arrays["numeric_domain"][i]),
                **done[i]} for i, a in enumerate(args)]
    return arrays, records

"""The planning oracle on grid points sampled across an atlas (any family), against the atlas's own verdict.

Sampling (seeded): the eligible grid points are grouped, each group is shuffled by
``numpy.random.default_rng(seed)``, and points are taken from the groups in turn until N are drawn
(:func:`stratified_sample`), so a small group is not swamped by a large one. The seed's designs are
grouped by analytic domain (1..5; designs on a surface are left out: the non-cuspidal domains 1 and 5
are not swamped by the large cuspidal ones); chains by cusp count (0, 2, 4, ...; the analysed chains,
``error == 0``). Point i of the sample runs the oracle with its own seed, ``SeedSequence(seed).spawn(N)[i]``.

Each run is a task on the sweep's backend (:func:`oracle_task`); its JSON result is kept in the cache
directory (:class:`OracleCache`, keyed by the point, its seed, the time limit and the fingerprints of
``planning/`` and of the family's code), so a rerun of the same atlas does not replan. The oracle is
seeded, so a cached verdict is the one a new run would give, unless the run's time limit is what stopped
it (then the verdict is inconclusive and its evidence says so). A chain the oracle refuses (a
CuspidalError, e.g. an unresolvable singular set) gets the verdict :data:`ERROR_VERDICT` and its reason.

What the sample is compared with: the seed's designs against condition (7)
(:func:`atlas.domains.oracle_summary`), chains against the numeric verdict (cusps > 0;
:func:`atlas.analysis.chain_oracle_summary`).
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
from kinematics.chains import MDHChain
from kinematics.surfaces import condition7
from kinematics.validation import as_integer, as_optional_real
import planning
from planning import OracleBudget, cuspidality_oracle

from .mdh import CHAIN_PARAMETERS
from .outputs import atomic_output
from .result import AtlasResult
from .sweep import Progress

__all__ = ["sample_points", "stratified_sample", "run_cached", "oracle_task", "run_oracle", "OracleCache",
           "ORACLE_LOCK", "MAX_SEED", "ERROR_VERDICT", "chain_from_columns"]

log = logging.getLogger(__name__)

#: Seeds go to numpy's Generator and to OMPL's RNG (an unsigned 32-bit seed).
MAX_SEED = 2**32 - 1
ORACLE_LOCK = threading.Lock()
#: The verdict recorded when the oracle refuses a chain (a CuspidalError, its message kept).
ERROR_VERDICT = "error"


def _planning_fingerprint() -> str:
    h = hashlib.sha256()
    for p in sorted(Path(planning.__file__).parent.glob("*.py")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()[:16]


def sample_points(result: AtlasResult, n: int, seed: int) -> np.ndarray:
    """Flat grid indices of n points, stratified as the module docstring says for the result's family."""
    n = as_integer("oracle sample size", n, minimum=0)
    seed = as_integer("seed", seed, minimum=0, maximum=MAX_SEED)
    rng = np.random.default_rng(seed)
    if result.spec.family.name == "chains":
        cusps = result.fields["cusps"].ravel()
        ok = result.fields["error"].ravel() == 0
        return stratified_sample(cusps, np.unique(cusps[ok]), n, rng, what="chains", population="analysed chains",
                                 eligible=ok)
    return stratified_sample(result.fields["analytic_domain"].ravel(), range(1, 6), n, rng, what="designs",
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


def chain_from_columns(alpha2, d2, r2, alpha3, d3, r3, d4, r4) -> MDHChain:
    """The :class:`MDHChain` of one row of the ``--chains-csv`` columns (joint 1 on the base z axis,
    the point (d4, 0, r4) in frame 3; rad and one length unit)."""
    return MDHChain(alpha=[0.0, alpha2, alpha3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4])


def oracle_task(family: str, values: tuple[float, ...], seed: int, time_limit: float | None, code: str) -> dict:
    """One oracle run (a dask task): the verdict and the oracle's JSON record, or :data:`ERROR_VERDICT` and the
    reason of a refusal.

    ``values``: the point's parameters (the seed's (d2, d3, d4, r2), or the eight chain columns); ``time_limit``
    (s) replaces the default of :class:`planning.OracleBudget`; ``code``: the family's code fingerprint (part of
    the cache key only). Warnings raised during the run are recorded (message and count) in the result rather
    than printed by the worker.
    """
    budget = None if time_limit is None else OracleBudget(time_limit=float(time_limit))
    # One run at a time per process: the planner's RNG (OMPL) and the warnings filters are
    # process-global, so concurrent runs in threads of one worker would not be reproducible.
    with ORACLE_LOCK, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            if family == "chains":
                res = cuspidality_oracle(chain_from_columns(*values), seed=int(seed), budget=budget)
            else:
                d2, d3, d4, r2 = values
                res = cuspidality_oracle(Design(d3=d3, d4=d4, r2=r2, d2=d2), seed=int(seed), budget=budget)
            out = {"verdict": str(res.verdict), "record": res.as_dict()}
        except CuspidalError as exc:
            out = {"verdict": ERROR_VERDICT, "record": {"error": type(exc).__name__,
                                                        "reason": str(exc).splitlines()[0]}}
    seen: dict[str, int] = {}
    for w in caught:
        key = f"{w.category.__name__}: {w.message} ({Path(w.filename).name}:{w.lineno})"
        seen[key] = seen.get(key, 0) + 1
    out["warnings"] = seen
    return out


def _key(a: tuple) -> tuple:
    """The cache key of a task's arguments (JSON-ready: the values as a list)."""
    return (a[0], list(a[1]), a[2], a[3], a[4])


def run_oracle(result: AtlasResult, n: int, seed: int, backend, time_limit: float | None = None,
               cache_root: str | os.PathLike | None = None,
               progress: Progress | None = None) -> tuple[dict[str, np.ndarray], list[dict]]:
    """Run the oracle on n sampled grid points; returns (arrays for the npz, JSON records), one row per point in
    sample order.

    The arrays: index (flat grid index), the point's parameters, seed (of the run), sample_seed, verdict, and
    what it is compared with: the seed's designs d3, d4, r2, ..., condition7, numeric_domain, analytic_domain;
    chains the eight columns, ..., numeric_cuspidal, cusps, generic. ``progress("oracle", done, total)`` is
    called at the start (done = runs found in the cache) and after each run.
    """
    time_limit = as_optional_real("oracle time limit", time_limit, positive=True)
    spec, f = result.spec, result.fields
    idx = sample_points(result, n, seed)
    seeds = [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(n)]
    cols = spec.columns(idx)
    names = CHAIN_PARAMETERS if spec.family.name == "chains" else ("d2", "d3", "d4", "r2")
    tl = None if time_limit is None else float(time_limit)
    args = [(spec.family.name, tuple(float(cols[k][i]) for k in names), seeds[i], tl, spec.fingerprint())
            for i in range(n)]
    done = run_cached(oracle_task, args, OracleCache(None if cache_root is None else Path(cache_root)), backend,
                      progress, key=_key)
    verdict = np.array([done[i]["verdict"] for i in range(n)], dtype="U12")
    head = {"index": idx}
    tail = {"seed": np.array(seeds, dtype=np.uint64), "sample_seed": np.full(n, seed, dtype=np.int64),
            "verdict": verdict}
    if spec.family.name == "chains":
        arrays = {**head, **{k: cols[k].astype(float) for k in CHAIN_PARAMETERS}, **tail,
                  **{"numeric_cuspidal": f["cuspidal"].ravel()[idx], "cusps": f["cusps"].ravel()[idx],
                     "generic": f["generic"].ravel()[idx]}}
        records = [{"chain": dict(zip(CHAIN_PARAMETERS, a[1])), "seed": a[2], "cusps": int(arrays["cusps"][i]),
                    "numeric_cuspidal": bool(arrays["numeric_cuspidal"][i]), "generic": bool(arrays["generic"][i]),
                    **done[i]} for i, a in enumerate(args)]
        return arrays, records
    d3, d4, r2 = spec.designs(idx)
    arrays = {**head, "d3": d3.astype(float), "d4": d4.astype(float), "r2": r2.astype(float), **tail,
              "condition7": np.asarray(condition7(spec.d2, d3, d4, r2), dtype=bool),
              "numeric_domain": f["numeric_domain"].ravel()[idx], "analytic_domain": f["analytic_domain"].ravel()[idx]}
    records = [{"design": dict(zip(("d2", "d3", "d4", "r2"), a[1])), "seed": a[2],
                "condition7": bool(arrays["condition7"][i]), "numeric_domain": int(arrays["numeric_domain"][i]),
                **done[i]} for i, a in enumerate(args)]
    return arrays, records

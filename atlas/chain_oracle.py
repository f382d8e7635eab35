"""The certified planning oracle on chains sampled across a chain atlas, against the numeric verdict.

Sampling (seeded): the analysed chains of the grid (``error == 0``) are grouped by their cusp
count (0, 2, 4, ...), each group is shuffled by ``numpy.random.default_rng(seed)``, and chains
are taken from the groups in turn until N are drawn, so the non-cuspidal chains (0 cusps) are
not swamped by the cuspidal ones and every cusp count present is tried. Chain i of the sample
runs :func:`planning.chain_oracle` with its own seed, ``SeedSequence(seed).spawn(N)[i]``.

Each run is a task on the sweep's backend; its JSON result is kept in the cache directory
(:class:`atlas.oracle_sample.OracleCache`, keyed by the chain, its seed, the time limit and the
fingerprints of ``planning/`` and of the chain code), so a rerun does not replan.

Agreement: the numeric verdict (cusps > 0, :func:`kinematics.chains.analyse_mdh_columns`) and
the oracle's (``cuspidal`` only with a certified witness; ``noncuspidal`` with evidence) agree
when they name the same class; ``inconclusive`` and ``error`` (the oracle refused the chain,
e.g. an unresolvable singular set) are counted apart, never as agreement.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from kinematics import CuspidalError
from kinematics.chains import MDHChain
from kinematics.validation import as_integer, as_optional_real

from .chain_spec import CHAIN_PARAMETERS, chain_code_fingerprint
from .chain_sweep import ChainAtlasResult
from .oracle_sample import MAX_SEED, ORACLE_LOCK, OracleCache, run_cached, stratified_sample
from .sweep import Progress

__all__ = ["sample_chains", "chain_from_columns", "chain_oracle_task", "run_chain_oracle", "chain_oracle_summary",
           "ERROR_VERDICT", "MAX_LISTED"]

#: The verdict recorded when the oracle refuses a chain (a CuspidalError, its message kept).
ERROR_VERDICT = "error"
#: Disagreements listed one by one in the summary (all are counted).
MAX_LISTED = 50


def sample_chains(result: ChainAtlasResult, n: int, seed: int) -> np.ndarray:
    """Flat grid indices of n analysed chains, stratified by cusp count (module docstring)."""
    n = as_integer("oracle sample size", n, minimum=0)
    seed = as_integer("seed", seed, minimum=0, maximum=MAX_SEED)
    cusps = result.fields["cusps"].ravel()
    ok = result.fields["error"].ravel() == 0
    return stratified_sample(cusps, np.unique(cusps[ok]), n, np.random.default_rng(seed), what="chains",
                             population="analysed chains", eligible=ok)


def chain_from_columns(alpha2, d2, r2, alpha3, d3, r3, d4, r4) -> MDHChain:
    """The :class:`MDHChain` of one row of the ``--chains-csv`` columns (joint 1 on the base z axis,
    the point (d4, 0, r4) in frame 3; rad and one length unit)."""
    return MDHChain(alpha=[0.0, alpha2, alpha3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4])


def chain_oracle_task(columns: tuple[float, ...], seed: int, time_limit: float | None, code: str) -> dict:
    """One oracle run (a dask task): the verdict and the oracle's JSON record, or ``error`` and its reason.

    ``columns``: the eight chain parameters (:data:`atlas.chain_spec.CHAIN_PARAMETERS`); ``time_limit``
    (s) replaces the default of :class:`planning.OracleBudget`; ``code``: the chain-code fingerprint
    (part of the cache key only). Warnings raised during the run are recorded (message and count).
    """
    from planning import OracleBudget, chain_oracle

    chain = chain_from_columns(*columns)
    budget = None if time_limit is None else OracleBudget(time_limit=float(time_limit))
    with ORACLE_LOCK, warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            res = chain_oracle(chain, seed=int(seed), budget=budget)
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


def run_chain_oracle(result: ChainAtlasResult, n: int, seed: int, backend, time_limit: float | None = None,
                     cache_root: str | os.PathLike | None = None,
                     progress: Progress | None = None) -> tuple[dict[str, np.ndarray], list[dict]]:
    """Run the oracle on n sampled chains; returns (arrays for the npz, JSON records).

    The arrays (one row per chain, in sample order): index (flat grid index), the eight chain columns,
    seed (of the run), sample_seed, verdict, numeric_cuspidal, cusps, generic. ``progress("oracle",
    done, total)`` is called at the start (done = runs found in the cache) and after each run.
    """
    time_limit = as_optional_real("oracle time limit", time_limit, positive=True)
    idx = sample_chains(result, n, seed)
    cols = result.spec.columns(idx)
    seeds = [int(s.generate_state(1)[0]) for s in np.random.SeedSequence(seed).spawn(n)]
    cache = OracleCache(None if cache_root is None else Path(cache_root))
    code = chain_code_fingerprint()
    args = [(tuple(float(cols[k][i]) for k in CHAIN_PARAMETERS), seeds[i],
             None if time_limit is None else float(time_limit), code) for i in range(n)]
    done = run_cached(chain_oracle_task, args, cache, backend, progress, key=_key)
    f = result.fields
    arrays = {"index": idx, **{k: cols[k].astype(float) for k in CHAIN_PARAMETERS},
              "seed": np.array(seeds, dtype=np.uint64), "sample_seed": np.full(n, seed, dtype=np.int64),
              "verdict": np.array([done[i]["verdict"] for i in range(n)], dtype="U12"),
              "numeric_cuspidal": f["cuspidal"].ravel()[idx], "cusps": f["cusps"].ravel()[idx],
              "generic": f["generic"].ravel()[idx]}
    records = [{"chain": dict(zip(CHAIN_PARAMETERS, a[0])), "seed": a[1], "cusps": int(arrays["cusps"][i]),
                "numeric_cuspidal": bool(arrays["numeric_cuspidal"][i]), "generic": bool(arrays["generic"][i]),
                **done[i]} for i, a in enumerate(args)]
    return arrays, records


def _key(a: tuple) -> tuple:
    """The cache key of a task's arguments (JSON-ready: the columns as a list)."""
    return ("chain", list(a[0]), a[1], a[2], a[3])


def chain_oracle_summary(oracle: dict[str, np.ndarray]) -> dict:
    """Numeric verdict vs oracle over the sample (JSON-ready): counts by verdict, agreement, disagreements."""
    verdict, numeric = oracle["verdict"], oracle["numeric_cuspidal"].astype(bool)
    decided = (verdict == "cuspidal") | (verdict == "noncuspidal")
    agree = decided & ((verdict == "cuspidal") == numeric)
    table = {f"{'cuspidal' if num else 'noncuspidal'} -> {v}": int(np.sum((numeric == num) & (verdict == v)))
             for num in (True, False) for v in ("cuspidal", "noncuspidal", "inconclusive", ERROR_VERDICT)}
    bad = np.flatnonzero(decided & ~agree)
    return {"chains": int(verdict.size), "decided": int(decided.sum()), "agree": int(agree.sum()),
            "disagree": int(bad.size), "inconclusive": int(np.sum(verdict == "inconclusive")),
            "error": int(np.sum(verdict == ERROR_VERDICT)), "numeric -> oracle": table,
            "generic_in_sample": int(oracle["generic"].sum()),
            "disagreements": [{"index": int(oracle["index"][i]), "cusps": int(oracle["cusps"][i]),
                               "verdict": str(verdict[i]),
                               "chain": {k: float(oracle[k][i]) for k in CHAIN_PARAMETERS}} for i in bad[:MAX_LISTED]]}

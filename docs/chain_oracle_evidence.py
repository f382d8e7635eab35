"""Evidence for "The certified oracle on random chains" in docs/validation.md (generic 3R chains).

    python docs/chain_oracle_evidence.py                 # full run, rewrites docs/chain_oracle_evidence.json
    python docs/chain_oracle_evidence.py --check         # re-run a few rows, compare with the golden data
    python docs/chain_oracle_evidence.py --check --rows 0 7 31

Seeded random chains in the ``--chains-csv`` columns (the distribution of
``benchmarks/bench_chains.py``: alpha2, alpha3 uniform in (-pi, pi) with
|sin alpha2| >= 0.05; d2, d3, d4 in [0.2, 2]; r2, r3, r4 in [-1, 1]) are drawn in
blocks of :data:`BLOCK`, in order. Random chains are mostly cuspidal (about 5 in
6), and most noncuspidal ones have only two IK solutions, where no posture
change is possible for a simpler reason; so the chains are kept by stratum
(:data:`STRATA`: cuspidal; noncuspidal with at most 2 IK solutions; noncuspidal
with 4), the first ones of each in draw order among those that
:func:`kinematics.chains.analyse_chain` reports generic. The vectorised
:func:`kinematics.chains.analyse_mdh_columns` only skips a chain whose stratum
by its counts is already full; the stratum, the verdict and every number kept
are analyse_chain's. For each kept chain, two independent verdicts:

* numeric: a cusp exists (analyse_chain; a generic 3R chain is cuspidal iff its
  workspace has a cusp, Salunkhe, Spartalis, Capco, Chablat, Wenger 2022);
* oracle: :func:`planning.cuspidality_oracle` (a certified posture-change witness, or
  evidence that none exists, or inconclusive).

A disagreement is a finding: it is written to the golden data and to the table,
never dropped. ``--check`` replays the draw (the columns of every kept row must
be the golden ones), recomputes the numeric verdict of every kept row and the
oracle on the rows given (default: the first two rows of each stratum) and
compares them with the golden data; exit status 1 on any difference.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kinematics.chains import MDHChain, analyse_chain, analyse_mdh_columns  # noqa: E402

GOLDEN = Path(__file__).with_suffix(".json")
SEED = 20261215
#: Chains kept per stratum (the stratum of a generic chain: its numeric verdict and max IK count).
STRATA = {"cuspidal": 20, "noncuspidal, 2 IKS": 10, "noncuspidal, 4 IKS": 10}
#: Chains drawn (and counted by the batch analysis) at a time.
BLOCK = 256
#: Oracle seed of every row.
ORACLE_SEED = 0
COLUMNS = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")


def chain_of(v) -> MDHChain:
    """The modified-DH chain of one row of :data:`COLUMNS` (joint 1 on the base z axis, point (d4, 0, r4))."""
    alpha2, d2, r2, alpha3, d3, r3, d4, r4 = (float(x) for x in v)
    return MDHChain(alpha=[0.0, alpha2, alpha3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4])


def _block(rng) -> np.ndarray:
    """The next :data:`BLOCK` draws, (n, 8) in :data:`COLUMNS` order (draws with |sin alpha2| < 0.05 dropped)."""
    alpha2 = rng.uniform(-np.pi, np.pi, BLOCK)
    cols = np.column_stack([alpha2, rng.uniform(0.2, 2.0, BLOCK), rng.uniform(-1.0, 1.0, BLOCK),
                            rng.uniform(-np.pi, np.pi, BLOCK), rng.uniform(0.2, 2.0, BLOCK),
                            rng.uniform(-1.0, 1.0, BLOCK), rng.uniform(0.2, 2.0, BLOCK),
                            rng.uniform(-1.0, 1.0, BLOCK)])
    return cols[np.abs(np.sin(alpha2)) >= 0.05]


def stratum(cuspidal: bool, max_iks: int) -> str:
    """The key of :data:`STRATA` of a generic chain."""
    return "cuspidal" if cuspidal else f"noncuspidal, {int(max_iks)} IKS"


def numeric_verdict(v) -> dict:
    """The numeric side of one row (analyse_chain)."""
    a = analyse_chain(chain_of(v))
    return {"cuspidal": a.cuspidal, "cusps": len(a.cusps), "generic": a.generic, "max_iks": a.max_iks,
            "aspects": a.aspects, "nodes": None if a.nodes is None else len(a.nodes)}


def replay_columns(seed: int, n_draws: int) -> np.ndarray:
    """The columns (n_draws, 8) of the first ``n_draws`` draws of :func:`draw_chains` (no analysis)."""
    rng = np.random.default_rng(seed)
    blocks, total = [], 0
    while total < n_draws:
        blocks.append(_block(rng))
        total += len(blocks[-1])
    return np.concatenate(blocks)[:n_draws]


def draw_chains(strata: dict = STRATA, seed: int = SEED) -> tuple[list[dict], dict]:
    """The kept rows (draw index, stratum, columns, numeric verdict) in draw order, and the counts (by the
    batch analysis) of every draw up to the last kept one."""
    rng = np.random.default_rng(seed)
    kept = {k: [] for k in strata}
    drawn = {"drawn": 0, "batch_errors": 0, "batch_non_generic": 0, **{f"batch {k}": 0 for k in strata}}
    while any(len(kept[k]) < n for k, n in strata.items()):
        cols = _block(rng)
        counts = analyse_mdh_columns(*cols.T)
        for i, v in enumerate(cols):
            if not any(len(kept[k]) < n for k, n in strata.items()):
                break
            index = drawn["drawn"]
            drawn["drawn"] += 1
            if counts.error[i] is not None:
                drawn["batch_errors"] += 1
                continue
            if not counts.generic[i]:
                drawn["batch_non_generic"] += 1
                continue
            guess = stratum(bool(counts.cuspidal[i]), int(counts.max_iks[i]))
            drawn[f"batch {guess}"] = drawn.get(f"batch {guess}", 0) + 1
            if len(kept.get(guess, [])) >= strata.get(guess, 0):
                continue
            n = numeric_verdict(v)
            key = stratum(n["cuspidal"], n["max_iks"])
            if n["generic"] and len(kept.get(key, [])) < strata.get(key, 0):
                kept[key].append({"draw": index, "stratum": key, "columns": [float(x) for x in v], "numeric": n})
    return sorted((r for rows in kept.values() for r in rows), key=lambda r: r["draw"]), drawn


def oracle_verdict(v, seed: int = ORACLE_SEED) -> dict:
    """The oracle side of one row: verdict, whether a witness is certified, and the reason (or the certificate's)."""
    from planning import cuspidality_oracle

    r = cuspidality_oracle(chain_of(v), seed=seed)
    w = r.witness
    return {"verdict": r.verdict, "certified_witness": bool(w is not None and w.certified),
            "reason": r.evidence.get("reason", "") if w is None else r.evidence["certificate"]["reason"]}


def agreement(numeric: dict, oracle: dict) -> str:
    """'agree', 'inconclusive' or 'DISAGREE' (numeric cuspidal vs the oracle's verdict)."""
    if oracle["verdict"] == "inconclusive":
        return "inconclusive"
    return "agree" if (oracle["verdict"] == "cuspidal") == numeric["cuspidal"] else "DISAGREE"


def table(rows: list[dict]) -> list[str]:
    """The agreement table of docs/validation.md: chains per stratum and oracle verdict."""
    lines = ["| stratum (analyse_chain) | chains | oracle cuspidal (certified witness) | oracle noncuspidal | "
             "oracle inconclusive | disagreements |", "| --- | --- | --- | --- | --- | --- |"]
    for key in STRATA:
        sel = [r for r in rows if r["stratum"] == key]
        count = {v: sum(r["oracle"]["verdict"] == v for r in sel) for v in ("cuspidal", "noncuspidal", "inconclusive")}
        cert = sum(r["oracle"]["certified_witness"] for r in sel)
        bad = sum(r["agreement"] == "DISAGREE" for r in sel)
        lines.append(f"| {key} | {len(sel)} | {count['cuspidal']} ({cert}) | {count['noncuspidal']} | "
                     f"{count['inconclusive']} | {bad} |")
    return lines


def run_all() -> dict:
    rows, drawn = draw_chains()
    t = time.perf_counter()
    for r in rows:
        r["oracle"] = oracle_verdict(r["columns"])
        r["agreement"] = agreement(r["numeric"], r["oracle"])
    seconds = time.perf_counter() - t
    return {"seed": SEED, "strata": STRATA, "block": BLOCK, "oracle_seed": ORACLE_SEED, "drawn": drawn, "rows": rows,
            "oracle_seconds": round(seconds, 1), "table": table(rows),
            "disagreements": [r["draw"] for r in rows if r["agreement"] == "DISAGREE"],
            "inconclusive": [r["draw"] for r in rows if r["agreement"] == "inconclusive"]}


def check(golden: dict, indices: list[int] | None) -> list[str]:
    """Differences between a recomputation and the golden data (empty: it matches)."""
    problems = []
    rows = golden["rows"]
    replay = replay_columns(golden["seed"], golden["drawn"]["drawn"])
    for g in rows:
        if replay[g["draw"]].tolist() != g["columns"]:
            problems.append(f"row {g['draw']}: the replayed draw {replay[g['draw']].tolist()} != golden {g['columns']}")
        n = numeric_verdict(g["columns"])
        if n != g["numeric"] or stratum(n["cuspidal"], n["max_iks"]) != g["stratum"]:
            problems.append(f"row {g['draw']}: numeric {n} != golden {g['numeric']} ({g['stratum']})")
    if indices is None:
        indices = [i for key in golden["strata"] for i in [g["draw"] for g in rows if g["stratum"] == key][:2]]
    by_draw = {g["draw"]: g for g in rows}
    for i in indices:
        if i not in by_draw:
            problems.append(f"row {i} is not in the golden data (rows: {sorted(by_draw)})")
            continue
        g = by_draw[i]
        t = time.perf_counter()
        o = oracle_verdict(g["columns"], golden["oracle_seed"])
        seconds = time.perf_counter() - t
        if (o["verdict"], o["certified_witness"]) != (g["oracle"]["verdict"], g["oracle"]["certified_witness"]):
            problems.append(f"row {i}: oracle {o['verdict']} (certified {o['certified_witness']}) != golden "
                            f"{g['oracle']['verdict']} (certified {g['oracle']['certified_witness']})")
        else:
            print(f"row {i}: oracle {o['verdict']} as in the golden data ({seconds:.2f} s)")
    return problems


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare a recomputation with the golden data")
    ap.add_argument("--rows", type=int, nargs="+", help="with --check: the draw indices whose oracle is re-run")
    args = ap.parse_args(argv)
    if args.check:
        problems = check(json.loads(GOLDEN.read_text()), args.rows)
        for p in problems:
            print("MISMATCH:", p)
        if not problems:
            print("matches golden data")
        return 1 if problems else 0
    data = run_all()
    GOLDEN.write_text(json.dumps(data, indent=1) + "\n")
    print("\n".join(data["table"]))
    print(f"drawn {data['drawn']}; oracle {data['oracle_seconds']} s for {len(data['rows'])} chains; "
          f"disagreements {data['disagreements']}; inconclusive {data['inconclusive']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

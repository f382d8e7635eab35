"""Evidence for "The certified oracle on random chains" in docs/validation.md (generic 3R chains).

    python docs/chain_oracle_evidence.py                 # full run, rewrites docs/chain_oracle_evidence.json
    python docs/chain_oracle_evidence.py --check         # re-run a few rows, compare with the golden data
    python docs/chain_oracle_evidence.py --check --rows 0 7 31

Seeded random chains in the ``--chains-csv`` columns (the distribution of
``benchmarks/bench_chains.py``: alpha2, alpha3 uniform in (-pi, pi) with
|sin alpha2| >= 0.05; d2, d3, d4 in [0.2, 2]; r2, r3, r4 in [-1, 1]) are drawn in
order; those that :func:`kinematics.chains.analyse_chain` reports generic are kept
until there are :data:`PER_VERDICT` cuspidal and as many noncuspidal ones (random
chains are mostly cuspidal, about 7 in 8: without this the table would hold few
noncuspidal rows). For each, two independent verdicts:

* numeric: a cusp exists (analyse_chain; a generic 3R chain is cuspidal iff its
  workspace has a cusp, Salunkhe, Spartalis, Capco, Chablat, Wenger 2022);
* oracle: :func:`planning.chain_oracle` (a certified posture-change witness, or
  evidence that none exists, or inconclusive).

A disagreement is a finding: it is written to the golden data and to the table,
never dropped. ``--check`` recomputes the numeric verdict of every row and the
oracle on the rows given (default: the first two rows of each numeric verdict) and compares them with the
golden data; exit status 1 on any difference.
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

from kinematics.chains import MDHChain, analyse_chain  # noqa: E402

GOLDEN = Path(__file__).with_suffix(".json")
SEED = 20261215
#: Generic chains kept per numeric verdict (cuspidal, noncuspidal).
PER_VERDICT = 20
#: Oracle seed of every row.
ORACLE_SEED = 0
COLUMNS = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")


def chain_of(v) -> MDHChain:
    """The modified-DH chain of one row of :data:`COLUMNS` (joint 1 on the base z axis, point (d4, 0, r4))."""
    alpha2, d2, r2, alpha3, d3, r3, d4, r4 = (float(x) for x in v)
    return MDHChain(alpha=[0.0, alpha2, alpha3], d=[0.0, d2, d3], r=[0.0, r2, r3], point=[d4, 0.0, r4])


def _draw(rng) -> list[float]:
    while True:
        alpha2 = rng.uniform(-np.pi, np.pi)
        if abs(np.sin(alpha2)) >= 0.05:
            break
    return [alpha2, rng.uniform(0.2, 2.0), rng.uniform(-1.0, 1.0), rng.uniform(-np.pi, np.pi),
            rng.uniform(0.2, 2.0), rng.uniform(-1.0, 1.0), rng.uniform(0.2, 2.0), rng.uniform(-1.0, 1.0)]


def numeric_verdict(v) -> dict:
    """The numeric side of one row (analyse_chain)."""
    a = analyse_chain(chain_of(v))
    return {"cuspidal": a.cuspidal, "cusps": len(a.cusps), "generic": a.generic, "max_iks": a.max_iks,
            "aspects": a.aspects, "nodes": None if a.nodes is None else len(a.nodes)}


def draw_chains(per_verdict: int = PER_VERDICT, seed: int = SEED) -> tuple[list[dict], dict]:
    """The kept rows (draw index, columns, numeric verdict) and the counts of everything drawn."""
    rng = np.random.default_rng(seed)
    kept, drawn = {True: [], False: []}, {"drawn": 0, "non_generic": 0, "cuspidal": 0, "noncuspidal": 0}
    while min(len(kept[True]), len(kept[False])) < per_verdict:
        v = _draw(rng)
        index = drawn["drawn"]
        drawn["drawn"] += 1
        n = numeric_verdict(v)
        if not n["generic"]:
            drawn["non_generic"] += 1
            continue
        drawn["cuspidal" if n["cuspidal"] else "noncuspidal"] += 1
        if len(kept[n["cuspidal"]]) < per_verdict:
            kept[n["cuspidal"]].append({"draw": index, "columns": [round(x, 15) for x in v], "numeric": n})
    rows = sorted(kept[True] + kept[False], key=lambda r: r["draw"])
    return rows, drawn


def oracle_verdict(v, seed: int = ORACLE_SEED) -> dict:
    """The oracle side of one row: verdict, whether a witness is certified, its reason, the time taken."""
    from planning import chain_oracle

    t = time.perf_counter()
    r = chain_oracle(chain_of(v), seed=seed)
    seconds = time.perf_counter() - t
    w = r.witness
    d = r.as_dict()
    reason = (d.get("evidence") or {}).get("reason", "")
    return {"verdict": r.verdict, "certified_witness": bool(w is not None and w.certified),
            "reason": reason, "seconds": round(seconds, 3)}


def agreement(numeric: dict, oracle: dict) -> str:
    """'agree', 'inconclusive' or 'DISAGREE' (numeric cuspidal vs the oracle's verdict)."""
    if oracle["verdict"] == "inconclusive":
        return "inconclusive"
    return "agree" if (oracle["verdict"] == "cuspidal") == numeric["cuspidal"] else "DISAGREE"


def table(rows: list[dict]) -> list[str]:
    """The agreement table of docs/validation.md (counts by numeric verdict and oracle verdict)."""
    lines = ["| numeric verdict | chains | oracle cuspidal (certified) | oracle noncuspidal | oracle inconclusive |",
             "| --- | --- | --- | --- | --- |"]
    for cusp in (True, False):
        sel = [r for r in rows if r["numeric"]["cuspidal"] == cusp]
        count = {v: sum(r["oracle"]["verdict"] == v for r in sel) for v in ("cuspidal", "noncuspidal", "inconclusive")}
        cert = sum(r["oracle"]["certified_witness"] for r in sel)
        lines.append(f"| {'cuspidal' if cusp else 'noncuspidal'} (cusps {'> 0' if cusp else '= 0'}) | {len(sel)} | "
                     f"{count['cuspidal']} ({cert}) | {count['noncuspidal']} | {count['inconclusive']} |")
    return lines


def run_all() -> dict:
    rows, drawn = draw_chains()
    t = time.perf_counter()
    for r in rows:
        r["oracle"] = oracle_verdict(r["columns"])
        r["agreement"] = agreement(r["numeric"], r["oracle"])
    seconds = time.perf_counter() - t
    return {"seed": SEED, "per_verdict": PER_VERDICT, "oracle_seed": ORACLE_SEED, "drawn": drawn, "rows": rows,
            "oracle_seconds": round(seconds, 1), "table": table(rows),
            "disagreements": [r["draw"] for r in rows if r["agreement"] == "DISAGREE"],
            "inconclusive": [r["draw"] for r in rows if r["agreement"] == "inconclusive"]}


def check(golden: dict, indices: list[int] | None) -> list[str]:
    """Differences between a recomputation and the golden data (empty: it matches)."""
    problems = []
    rows, drawn = draw_chains(golden["per_verdict"], golden["seed"])
    if drawn != golden["drawn"]:
        problems.append(f"draw counts {drawn} != golden {golden['drawn']}")
    for r, g in zip(rows, golden["rows"]):
        if r["draw"] != g["draw"] or r["numeric"] != g["numeric"]:
            problems.append(f"row {g['draw']}: numeric {r['numeric']} != golden {g['numeric']}")
    if indices is None:
        firsts = {True: [], False: []}
        for g in golden["rows"]:
            firsts[g["numeric"]["cuspidal"]].append(g["draw"])
        indices = firsts[True][:2] + firsts[False][:2]
    by_draw = {g["draw"]: g for g in golden["rows"]}
    for i in indices:
        if i not in by_draw:
            problems.append(f"row {i} is not in the golden data (rows: {sorted(by_draw)})")
            continue
        g = by_draw[i]
        o = oracle_verdict(g["columns"], golden["oracle_seed"])
        if (o["verdict"], o["certified_witness"]) != (g["oracle"]["verdict"], g["oracle"]["certified_witness"]):
            problems.append(f"row {i}: oracle {o['verdict']} (certified {o['certified_witness']}) != golden "
                            f"{g['oracle']['verdict']} (certified {g['oracle']['certified_witness']})")
        else:
            print(f"row {i}: oracle {o['verdict']} as in the golden data ({o['seconds']:.2f} s)")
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

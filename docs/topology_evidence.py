"""Evidence for the section "Workspace topologies WT1..WT9" of docs/validation.md.

    python docs/topology_evidence.py           # full run (~1 min), rewrites docs/topology_evidence.json
    python docs/topology_evidence.py --check   # recompute a few rows of every table, compare with the golden data

Every number is computed from the numeric side only (cusps, nodes, exact
aspects, tree code) and compared with the paper's claims and with the
analytic surfaces; seeded, so a rerun gives the same data.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from kinematics import Design  # noqa: E402
from kinematics.arrangement import count_aspects  # noqa: E402
from kinematics.cusps import count_cusps  # noqa: E402
from kinematics.nodes import count_nodes  # noqa: E402
from kinematics.regions import tree_code  # noqa: E402
from kinematics.surfaces import surfaces  # noqa: E402
from kinematics.topology import analytic_topology, numeric_topology, topology_batch  # noqa: E402
from planning.aspects import label_aspects  # noqa: E402

GOLDEN = Path(__file__).with_suffix(".json")
SEED = 20261215
#: The paper's table: topology -> (domain, cusps, nodes, tree code, aspects, example (d2, d3, d4, r2)).
CLAIMS = {
    1: (1, 0, 0, (1, 1, 0), 2, (1, 0.7, 0.3, 0.2)), 2: (2, 4, 2, (1, 1, 2), 2, (1, 1.5, 0.7, 0.5)),
    3: (2, 4, 0, (0, 1, 1), 2, (1, 2, 1.5, 1)), 4: (2, 4, 2, (0, 1, 3), 6, (1, 3, 4, 9)),
    5: (3, 2, 1, (0, 1, 2), 5, (1, 3, 4, 3)), 6: (3, 2, 3, (0, 2, 2), 5, (1, 3, 4, 2)),
    7: (4, 4, 4, (0, 2, 3), 6, (1, 2, 6, 1)), 8: (5, 0, 0, (0, 1, 1), 4, (1, 0.5, 0.8, 0.2)),
    9: (5, 0, 2, (0, 2, 1), 4, (1, 0.5, 1.3, 0.2)),
}
ISSUE_ASPECTS = [((1, 3.5735, 4.0683, 1.2937), 6), ((1, 3.2364, 3.3614, 1.2984), 6), ((1, 0.7083, 4.9268, 2.0657), 5)]


def example_rows(topologies):
    rows = []
    for wt in topologies:
        dom, cusps, nodes, code, aspects, (d2, d3, d4, r2) = CLAIMS[wt]
        b = topology_batch(d2, d3, d4, r2)
        c = count_cusps([d3 / d2], [d4 / d2], [r2 / d2])
        tc = tree_code(Design(d3=d3, d4=d4, r2=r2, d2=d2))
        measured = [int(b.numeric_domain[0]), int(c.inner[0] + c.outer[0]), int(b.nodes[0]),
                    list(tc.code) if tc.code else None, int(b.aspects[0]), int(b.numeric[0]), int(b.analytic[0])]
        rows.append({"wt": wt, "claimed": [dom, cusps, nodes, list(code), aspects, wt, wt], "measured": measured,
                     "axis_voids": tc.axis_voids})
    return rows


def _numeric_labels(d3, d4, r2):
    return numeric_topology(d3, d4, r2, count_nodes(1.0, d3, d4, r2))[0]


def transition_rows(n_lines, n_grid, first=0):
    """Changes of the numeric topology along lines of d4, located by bisection, matched to a surface."""
    rng = np.random.default_rng(SEED)
    u = rng.uniform(size=(n_lines, 2))  # row i does not depend on n_lines
    d3s = 0.1 + 4.4 * u[:, 0]
    d3s = np.where(np.abs(d3s - 1) < 0.02, d3s + 0.05, d3s)
    r2s = 0.05 + 2.95 * u[:, 1]
    d4g = np.geomspace(0.02, 12.0, n_grid)
    rows = []
    for i in range(first, n_lines):
        d3, r2 = d3s[i], r2s[i]
        lab = _numeric_labels(np.full(n_grid, d3), d4g, np.full(n_grid, r2))
        ana, _ = analytic_topology(1.0, d3, d4g, r2)
        k = np.flatnonzero(lab[1:] != lab[:-1])
        lo, hi = d4g[k].copy(), d4g[k + 1].copy()
        left = lab[k]
        for _ in range(45):
            mid = 0.5 * (lo + hi)
            same = _numeric_labels(np.full(mid.size, d3), mid, np.full(mid.size, r2)) == left
            lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
        at = 0.5 * (lo + hi)
        S = surfaces(1.0, d3, r2)
        A, B = np.hypot(1 + d3, r2), np.hypot(d3 - 1, r2)
        cand = {**{k_: float(v) for k_, v in S.items()}, "(A-B)/2": (A - B) / 2, "d3": d3, "(A+B)/2": (A + B) / 2}
        cand = {k_: v for k_, v in cand.items() if np.isfinite(v)}
        found = []
        for x, a, b in zip(at, left, lab[k + 1]):
            name = min(cand, key=lambda s: abs(cand[s] - x))
            found.append({"d4": float(x), "from": int(a), "to": int(b), "surface": name,
                          "rel_gap": float(abs(cand[name] - x) / x)})
        rows.append({"d3": float(d3), "r2": float(r2), "numeric": found,
                     "analytic_changes": int(np.count_nonzero(ana[1:] != ana[:-1])),
                     "numeric_changes": int(k.size), "labels_agree": float(np.mean(ana == lab))})
    return rows


def claim_rows(n):
    rng = np.random.default_rng(SEED + 1)
    d3, d4, r2 = rng.uniform(0.05, 5, n), rng.uniform(0.05, 6, n), rng.uniform(0.02, 3, n)
    b = topology_batch(1.0, d3, d4, r2, tree_codes=True)
    c = count_cusps(d3, d4, r2)
    out = {"designs": n, "tree code found": int(np.count_nonzero(b.holes >= 0))}
    above = d3 > d4
    out["d3>d4: aspects"] = sorted({int(x) for x in b.aspects[above]})
    out["d3<d4: max IKS"] = sorted({int(x) for x in c.max_iks[~above]})
    out["d3<d4: holes"] = {"designs": int(np.count_nonzero(~above & (b.holes >= 0))),
                           "with a hole": int(np.count_nonzero(~above & (b.holes > 0)))}
    out["by domain"] = {str(dm): sorted({int(x) for x in b.numeric[b.numeric_domain == dm]}) for dm in range(1, 6)}
    per = {}
    for wt in range(1, 10):
        idx = np.flatnonzero(b.numeric == wt)
        ok = idx[b.holes[idx] >= 0]
        codes = sorted({(int(b.holes[i]), int(b.regions2[i]), int(b.regions4[i])) for i in ok})
        per[str(wt)] = {"designs": int(idx.size), "cusps": sorted({int(x) for x in c.inner[idx] + c.outer[idx]}),
                        "nodes": sorted({int(x) for x in b.nodes[idx]}),
                        "aspects": sorted({int(x) for x in b.aspects[idx]}), "tree_codes": [list(t) for t in codes],
                        "tree_designs": int(ok.size)}
    out["per topology"] = per
    out["numeric = analytic"] = float(np.mean(b.agree))
    return out


def surface_rows(n):
    rng = np.random.default_rng(SEED + 2)
    d3, r2 = 10 ** rng.uniform(-2, 2, n), 10 ** rng.uniform(-3, 1.5, n)
    S = surfaces(1.0, d3, r2)
    A, B = np.hypot(1 + d3, r2), np.hypot(d3 - 1, r2)
    w23, w_mid = 2 * d3 / (A + B), (A + B) / 2
    top3 = np.where(d3 > 1, S["C3"], S["C4"])
    return {"pairs": n, "C1 < (A-B)/2": bool(np.all(w23 > S["C1"])), "(A-B)/2 < d3": bool(np.all(w23 < d3)),
            "C1 < d3 < C2": bool(np.all((S["C1"] < d3) & (d3 < S["C2"]))),
            "(A+B)/2 > C2": bool(np.all(w_mid > S["C2"])),
            "(A+B)/2 < C3 (d3 > 1)": bool(np.all(w_mid[d3 > 1] < top3[d3 > 1])),
            "(A+B)/2 in domain 3 (d3 < 1)": float(np.mean(w_mid[d3 < 1] < top3[d3 < 1]))}


def reliability_rows(n):
    """Tree code against the table's code of the design's numeric topology, on log-uniform boxes of
    (d3, d4, |r2|) / d2: inside kinematics.regions.TREE_CODE_RATIOS and beyond it."""
    rows = []
    for k, (lo, hi) in enumerate([(5e-3, 20.0), (1e-3, 100.0), (1e-4, 1e4)]):
        rng = np.random.default_rng(SEED + 3 + k)
        d3, d4, r2 = (10 ** rng.uniform(np.log10(lo), np.log10(hi), n) for _ in range(3))
        b = topology_batch(1.0, d3, d4, r2, tree_codes=True)
        known = b.holes >= 0
        table = np.array([CLAIMS[int(t)][3] if t > 0 else (-2, -2, -2) for t in b.numeric])
        same = known & np.all(np.stack([b.holes, b.regions2, b.regions4], axis=1) == table, axis=1)
        rows.append({"box": [lo, hi], "designs": n, "tree code found": int(known.sum()),
                     "equal to the table": int(same.sum()), "different from the table": int((known & ~same).sum())})
    return rows


def aspect_rows():
    rows = []
    for (d2, d3, d4, r2), expected in ISSUE_ASPECTS:
        design = Design(d3=d3, d4=d4, r2=r2, d2=d2)
        grid = [label_aspects(design, n).count for n in (256, 512, 1024)]
        rows.append({"design": [d2, d3, d4, r2], "issue": expected, "exact": int(count_aspects([d3], [d4], [r2])[0]),
                     "grid 256/512/1024": grid})
    return rows


def run(quick: bool) -> dict:
    if quick:
        return {"examples": example_rows([1, 4, 7]), "transitions": transition_rows(3, 1200),
                "aspects": aspect_rows()[:1]}
    return {"examples": example_rows(range(1, 10)), "transitions": transition_rows(40, 1200),
            "claims": claim_rows(20000), "surfaces": surface_rows(1_000_000), "aspects": aspect_rows(),
            "tree code reliability": reliability_rows(10000)}


# deliberately alike: this comparison and _close in tests/kinematics/test_topology.py walk nested
# dicts/lists the same way, but compare floats with different tolerances (np.isclose against the
# golden JSON here, 1e-9 relative above 1 there); a test does not import an evidence script.
def _same(a, b) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return bool(np.isclose(a, b, rtol=1e-9, atol=1e-15))
    return a == b


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="recompute a few rows and compare with the golden data")
    args = ap.parse_args(argv)
    if not args.check:
        data = run(quick=False)
        GOLDEN.write_text(json.dumps(data, indent=1) + "\n")
        print(json.dumps(data, indent=1))
        return 0
    golden = json.loads(GOLDEN.read_text())
    fresh = run(quick=True)
    ok = (_same(fresh["examples"], [r for r in golden["examples"] if r["wt"] in (1, 4, 7)])
          and _same(fresh["transitions"], golden["transitions"][:3]) and _same(fresh["aspects"], golden["aspects"][:1]))
    print("matches golden data" if ok else "DIFFERS from golden data")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""What an atlas of the seed's designs says about the paper's claims: domains, agreement, transitions, condition (7).

Transitions: for every pair of grid neighbours (along each swept axis) whose
numeric domains are both classified, the pair of domains and the set of
surfaces C1..C4 that lie between them (a surface lies between two designs
when ``d4 > C`` differs between them; where C does not exist it counts as
``+inf``, i.e. the design is below it). A surface *separates* domains a | b
when every neighbour pair that crosses it alone changes domain from a to b,
and every change a | b crosses it.
"""

from __future__ import annotations

import numpy as np

from kinematics.surfaces import c1_as_printed_in_eq7, surfaces

from .result import AtlasResult
from .surfaces import DOMAIN_SURFACES as SURFACES
from .surfaces import FAR_FROM_SURFACE
from .topology import format_topology_summary
from .verdicts import INCONCLUSIVE, VERDICTS, contradicts

__all__ = ["summarize_domains", "transitions", "format_domain_summary", "oracle_summary", "CLAIMS"]

#: The paper's claims about the surfaces: surface -> (equation, paper's pair, pair expected numerically, scope)
CLAIMS = {
    "C1": ("eq. (2)", (1, 2), (1, 2), "all d3"),
    "C2": ("eq. (4)", (2, 3), (2, 3), "all d3"),
    "C3": ("eq. (5)", (3, 4), (3, 4), "d3 > d2"),
    "C4": ("eq. (6)", (4, 5), (3, 5), "d3 < d2"),
}


def _counts(a: np.ndarray) -> dict[int, int]:
    vals, n = np.unique(a, return_counts=True)
    return {int(v): int(c) for v, c in zip(vals, n)}


def _above(result: AtlasResult) -> dict[str, np.ndarray]:
    D3, D4, R2 = result.spec.grid()
    S = surfaces(result.spec.d2, D3, R2)
    return {k: np.where(np.isfinite(S[k]), D4 > S[k], False) for k in SURFACES}


def transitions(result: AtlasResult) -> list[dict]:
    """Counts of neighbour pairs by (domain pair, surfaces crossed), over every swept axis.

    Each record: {"domains": "a|b" (a <= b), "surfaces": "C1+C2" or "" , "count": n}.
    Pairs with the same domain and no surface crossed are left out.
    """
    dom = result.fields["numeric_domain"].astype(int)
    above = _above(result)
    records: dict[tuple[int, int, int], int] = {}
    for axis, n in enumerate(result.spec.shape):
        if n < 2:
            continue
        lo = [slice(None)] * 3
        hi = [slice(None)] * 3
        lo[axis], hi[axis] = slice(0, -1), slice(1, None)
        lo, hi = tuple(lo), tuple(hi)
        a, b = dom[lo], dom[hi]
        crossed = np.zeros(a.shape, dtype=int)
        for bit, k in enumerate(SURFACES):
            crossed |= (above[k][lo] != above[k][hi]).astype(int) << bit
        keep = (a > 0) & (b > 0) & ((a != b) | (crossed != 0))
        code = (np.minimum(a, b) * 8 + np.maximum(a, b)) * 16 + crossed
        vals, cnt = np.unique(code[keep], return_counts=True)
        for v, c in zip(vals, cnt):
            key = (int(v) // 16 // 8, int(v) // 16 % 8, int(v) % 16)
            records[key] = records.get(key, 0) + int(c)
    out = []
    for (x, y, bits), c in sorted(records.items()):
        names = "+".join(k for bit, k in enumerate(SURFACES) if bits >> bit & 1)
        out.append({"domains": f"{x}|{y}", "surfaces": names, "count": c})
    return out


def _surface_checks(trans: list[dict]) -> dict[str, dict]:
    out = {}
    for k, (eq, paper, expected, scope) in CLAIMS.items():
        alone = [t for t in trans if t["surfaces"] == k]
        exp = f"{expected[0]}|{expected[1]}"
        pap = f"{paper[0]}|{paper[1]}"
        changes = [t for t in trans if t["domains"] == exp]
        out[k] = {
            "equation": eq,
            "scope": scope,
            "paper_pair": pap,
            "expected_pair": exp,
            "crossings_alone": sum(t["count"] for t in alone),
            "crossings_with_expected_pair": sum(t["count"] for t in alone if t["domains"] == exp),
            "crossings_with_paper_pair": sum(t["count"] for t in alone if t["domains"] == pap),
            "crossings_other": {t["domains"]: t["count"] for t in alone if t["domains"] != exp},
            "expected_changes": sum(t["count"] for t in changes),
            "expected_changes_not_across_it_alone": sum(t["count"] for t in changes if t["surfaces"] != k),
        }
    return out


def _confusion(pred: np.ndarray, truth: np.ndarray) -> dict[str, int]:
    return {"both": int(np.sum(pred & truth)), "neither": int(np.sum(~pred & ~truth)),
            "condition_only": int(np.sum(pred & ~truth)), "numeric_only": int(np.sum(~pred & truth))}


def summarize_domains(result: AtlasResult) -> dict:
    """Every number the atlas of the seed's designs reports (JSON-ready)."""
    f = result.fields
    spec = result.spec
    num, ana = f["numeric_domain"], f["analytic_domain"]
    agree = result.agree
    far = result.far
    dis = ~agree
    D3, D4, R2 = spec.grid()
    trans = transitions(result)
    classified = num > 0
    numeric_cusp = np.isin(num, (2, 3, 4))
    cond = result.condition7()
    S = surfaces(spec.d2, D3, R2)
    cond_printed = (D4 > c1_as_printed_in_eq7(spec.d2, D3, R2)) & ((D3 >= spec.d2) | (D4 < S["C4"]))
    dist_dis = f["surface_distance"][dis]
    out = {
        "spec": spec.as_dict(),
        "designs": spec.size,
        "numeric_domains": _counts(num),
        "analytic_domains": _counts(ana),
        "agreement": {
            "agree": int(agree.sum()),
            "disagree": int(dis.sum()),
            "far_from_surfaces": int(far.sum()),
            "far_threshold": FAR_FROM_SURFACE,
            "far_agree": int((agree & far).sum()),
            "far_disagree": int((dis & far).sum()),
            "near_agree": int((agree & ~far).sum()),
            "near_disagree": int((dis & ~far).sum()),
            "min_distance_to_a_surface": float(f["surface_distance"].min()),
            "max_distance_of_a_disagreement": float(dist_dis.max()) if dist_dis.size else None,
            "disagreements_by_pair": {f"{a}->{n}": c for (a, n), c in _pair_counts(ana[dis], num[dis]).items()},
            "disagreements_by_nearest_surface": {("C%d" % k if k else "none"): c
                                                 for k, c in _counts(f["nearest_surface"][dis]).items()},
        },
        "domain_extent": {
            "domain4_min_d3": float(D3[num == 4].min()) if np.any(num == 4) else None,
            "domain5_max_d3": float(D3[num == 5].max()) if np.any(num == 5) else None,
        },
        "transitions": trans,
        "surfaces": _surface_checks(trans),
        # neighbours in domains 4 and 5 across a single surface would mean a shared boundary;
        # across C3 and C4 together they only straddle d3 = d2, where both surfaces diverge
        "transitions_4_5": sum(t["count"] for t in trans if t["domains"] == "4|5" and t["surfaces"] != "C3+C4"),
        "transitions_4_5_across_d3_eq_d2": sum(t["count"] for t in trans
                                               if t["domains"] == "4|5" and t["surfaces"] == "C3+C4"),
        "changes_without_surface": sum(t["count"] for t in trans if t["surfaces"] == ""),
        "condition7": {
            "classified": int(classified.sum()),
            **_confusion(cond[classified], numeric_cusp[classified]),
            "as_printed_in_eq7": _confusion(cond_printed[classified], numeric_cusp[classified]),
        },
    }
    if result.stats is not None:
        out["sweep"] = result.stats.as_dict()
    if result.oracle is not None:
        out["oracle"] = oracle_summary(result.oracle)
    return out


def _pair_counts(a: np.ndarray, b: np.ndarray) -> dict[tuple[int, int], int]:
    out: dict[tuple[int, int], int] = {}
    for x, y in zip(a.ravel().tolist(), b.ravel().tolist()):
        out[(x, y)] = out.get((x, y), 0) + 1
    return dict(sorted(out.items()))


def oracle_summary(oracle: dict[str, np.ndarray]) -> dict:
    """Verdicts of the planning oracle against condition (7) (and the numeric domain)."""
    verdict = oracle["verdict"].astype(str)
    cond = oracle["condition7"].astype(bool)
    table: dict[str, dict[str, int]] = {}
    for v in VERDICTS:
        m = verdict == v
        table[v] = {"condition7_true": int(np.sum(m & cond)), "condition7_false": int(np.sum(m & ~cond))}
    decided = verdict != INCONCLUSIVE
    contra = contradicts(verdict, cond)
    return {"designs": int(verdict.size), "seed": int(oracle["sample_seed"][0]) if oracle["sample_seed"].size else None,
            "table": table, "decided": int(decided.sum()), "contradictions": int(contra.sum()),
            "contradicting_designs": [[float(oracle["d3"][i]), float(oracle["d4"][i]), float(oracle["r2"][i]),
                                       str(verdict[i])] for i in np.flatnonzero(contra)]}


def format_domain_summary(s: dict) -> str:
    """Human-readable lines of :func:`summarize_domains`."""
    a = s["agreement"]
    lines = [f"designs   {s['designs']}"]
    if "sweep" in s:
        sw = s["sweep"]
        lines.append(f"sweep     {sw['chunks']} chunks ({sw['computed']} computed, {sw['reused']} reused from cache) "
                     f"in {sw['seconds']:.2f} s on {sw['backend']}")
    lines.append("numeric   " + "  ".join(f"{'unclassified' if k == 0 else 'D%d' % k}={v}"
                                           for k, v in s["numeric_domains"].items()))
    lines.append("analytic  " + "  ".join(f"{'on-surface' if k == 0 else 'D%d' % k}={v}"
                                           for k, v in s["analytic_domains"].items()))
    md = a["max_distance_of_a_disagreement"]
    lines.append(f"agreement {a['agree']}/{s['designs']} agree; {a['disagree']} disagree "
                 f"(max distance to a surface of a disagreement: {'-' if md is None else format(md, '.3g')}); "
                 f"farther than {a['far_threshold']:.0%} from every surface: {a['far_agree']}/{a['far_from_surfaces']} agree, "
                 f"within it: {a['near_agree']}/{a['near_agree'] + a['near_disagree']} agree "
                 f"(closest design to a surface: {a['min_distance_to_a_surface']:.2g})")
    for k, c in s["surfaces"].items():
        lines.append(f"{k} {c['equation']:<8} crossed alone {c['crossings_alone']:>6} times, "
                     f"{c['crossings_with_expected_pair']} as {c['expected_pair']} (paper: {c['paper_pair']}), "
                     f"other {c['crossings_other'] or 0}; {c['expected_pair']} changes not across {k} alone: {c['expected_changes_not_across_it_alone']}")
    lines.append(f"4|5 transitions across one surface (a shared boundary): {s['transitions_4_5']}; "
                 f"4|5 neighbours straddling d3 = d2 (C3 and C4 crossed together, a coarse-grid artefact): "
                 f"{s['transitions_4_5_across_d3_eq_d2']}; domain changes across no surface: "
                 f"{s['changes_without_surface']}")
    c7 = s["condition7"]
    pr = c7["as_printed_in_eq7"]
    lines.append(f"cond (7)  vs numeric cuspidality on {c7['classified']} designs: both {c7['both']}, neither "
                 f"{c7['neither']}, mismatches {c7['condition_only'] + c7['numeric_only']} "
                 f"(with C1 as printed in eq. (7): {pr['condition_only'] + pr['numeric_only']})")
    if "oracle" in s:
        o = s["oracle"]
        t = o["table"]
        lines.append(f"oracle    {o['designs']} designs (seed {o['seed']}): " + "  ".join(
            f"{v}: cond7 true {t[v]['condition7_true']} / false {t[v]['condition7_false']}" for v in t)
            + f"; contradictions {o['contradictions']}")
    if "topology" in s:
        lines.append(format_topology_summary(s["topology"]))
    return "\n".join(lines)

"""What an atlas says: :func:`summarize` (JSON-ready) and :func:`format_summary` (text), for any family.

The seed's designs: :func:`atlas.domains.summarize_domains` (domains, agreement with the surfaces,
transitions, condition (7)), with topology also :func:`atlas.topology.summarize_topology`.

A grid of chains (``kind: chains``):

* ``counts``: how many chains have each cusp count, node count, max IKS, aspect count; how many
  are cuspidal (numeric verdict: a cusp), generic, or refused (by reason).
* ``transitions``: grid neighbour pairs (along each swept axis, both analysed) whose cusp count
  differs, by pair of counts, and those whose numeric verdict changes (cuspidality appears or
  vanishes between them).
* ``profiles``: for a few values of the first axis (its ends, evenly spaced values between and,
  if on the grid, the orthogonal value alpha3 = 90 deg or alpha2 = -90 deg), the intervals along
  the second axis of constant cusp count (with the cuspidal intervals), on the middle value of a
  third axis: how the domains of the seed's Figure 7 deform.
* ``orthogonal``: the chains of the seed's family checked against the seed's own code
  (:func:`atlas.seed_family.compare_with_seed`).
* ``topology`` (a sweep with topology): nodes and exact aspects of the analysed chains, the WT labels
  of the seed-family chains, and why the others have none (:func:`chain_topology_summary`).
* ``oracle``: with an oracle sample, :func:`chain_oracle_summary`.
"""

from __future__ import annotations

import math

import numpy as np

from kinematics.topology import TOPOLOGY_NAMES

from .domains import format_domain_summary, summarize_domains
from .mdh import ANGLES, CHAIN_PARAMETERS, error_reason
from .oracle_sample import ERROR_VERDICT
from .result import AtlasResult
from .seed_family import NOT_IN_SEED_FAMILY, TREE_CODE_REASON, WT_REASON, compare_with_seed
from .topology import summarize_topology

__all__ = ["summarize", "format_summary", "summarize_chains", "format_chain_summary", "profile_rows",
           "chain_oracle_summary", "chain_topology_summary", "PROFILES", "MAX_LISTED"]

#: Oracle disagreements listed one by one in the summary (all are counted).
MAX_LISTED = 50


def summarize(result: AtlasResult) -> dict:
    """Every number the atlas reports (JSON-ready; module docstring)."""
    if result.spec.family.name == "chains":
        return summarize_chains(result)
    summary = summarize_domains(result)
    if result.spec.topology:
        summary["topology"] = summarize_topology(result)
    return summary


def format_summary(s: dict) -> str:
    """The summary as lines of text (what ``cuspidal atlas`` prints)."""
    return format_chain_summary(s) if s.get("kind") == "chains" else format_domain_summary(s)


#: Values of the first axis profiled (plus the orthogonal one, if on the grid).
PROFILES = 5


def _hist(a: np.ndarray) -> dict[str, int]:
    vals, n = np.unique(a, return_counts=True)
    return {str(int(v)): int(c) for v, c in zip(vals, n)}


def _shown(name: str, v: float) -> float:
    return round(math.degrees(v), 9) if name in ANGLES else round(float(v), 9)


def _transitions(result: AtlasResult) -> dict:
    f, names = result.fields, result.spec.names
    ok = f["error"] == 0
    out = {}
    for ax, name in enumerate(names):
        a = [slice(None)] * len(names)
        b = list(a)
        a[ax], b[ax] = slice(None, -1), slice(1, None)
        a, b = tuple(a), tuple(b)
        both = ok[a] & ok[b]
        ca, cb = f["cusps"][a][both], f["cusps"][b][both]
        change = ca != cb
        pairs: dict[str, int] = {}
        for lo, hi in zip(np.minimum(ca, cb)[change], np.maximum(ca, cb)[change]):
            key = f"{int(lo)}|{int(hi)}"
            pairs[key] = pairs.get(key, 0) + 1
        flips = f["cuspidal"][a][both] != f["cuspidal"][b][both]
        out[name] = {"neighbour_pairs": int(both.sum()), "cusp_count_changes": int(change.sum()),
                     "by_cusp_counts": dict(sorted(pairs.items())), "cuspidality_changes": int(flips.sum())}
    return out


def _profile_indices(result: AtlasResult) -> list[int]:
    ax = result.spec.axes[0]
    idx = set(np.unique(np.round(np.linspace(0, ax.n - 1, PROFILES)).astype(int)).tolist())
    special = {"alpha3": math.pi / 2, "alpha2": -math.pi / 2}.get(ax.name)
    if special is not None:
        hit = np.flatnonzero(np.abs(ax.values - special) <= 1e-12)
        idx.update(int(i) for i in hit)
    return sorted(idx)


def profile_rows(result: AtlasResult) -> list[dict]:
    """Intervals of constant cusp count along the second axis, at a few values of the first (module doc).

    Each row: the first axis' value (degrees for an angle), and ``intervals``: [lo, hi, cusps,
    cuspidal] of consecutive grid values (an interval of refused chains has cusps None).
    """
    spec = result.spec
    third = spec.shape[2] // 2 if len(spec.shape) == 3 else None
    a0, a1 = spec.axes[0], spec.axes[1]
    rows = []
    for i in _profile_indices(result):
        sel = (i, slice(None)) if third is None else (i, slice(None), third)
        cusps, err = result.fields["cusps"][sel], result.fields["error"][sel]
        label = np.where(err == 0, cusps, -1)
        cuts = np.flatnonzero(np.diff(label)) + 1
        starts, ends = np.r_[0, cuts], np.r_[cuts, label.size] - 1
        v = a1.values
        rows.append({a0.name: _shown(a0.name, a0.values[i]),
                     "intervals": [[_shown(a1.name, v[s]), _shown(a1.name, v[e]),
                                    None if label[s] < 0 else int(label[s]), bool(label[s] > 0)]
                                   for s, e in zip(starts, ends)]})
    return rows


def summarize_chains(result: AtlasResult) -> dict:
    """Everything the atlas measured (JSON-ready; module docstring)."""
    spec, f = result.spec, result.fields
    ok = f["error"] == 0
    errors = {error_reason(int(c)): int(n) for c, n in zip(*np.unique(f["error"][~ok], return_counts=True))}
    counts = {"chains": int(spec.size), "analysed": int(ok.sum()), "refused": errors,
              "cuspidal": int(f["cuspidal"][ok].sum()), "noncuspidal": int((~f["cuspidal"][ok]).sum()),
              "generic": int(f["generic"][ok].sum()), "non_generic": int((~f["generic"][ok]).sum()),
              "cusps": _hist(f["cusps"][ok]), "nodes": _hist(f["nodes"][ok]), "max_iks": _hist(f["max_iks"][ok]),
              "aspects": _hist(f["aspects"][ok])}
    s = {"kind": "chains", "spec": spec.as_dict(), "describe": spec.describe(), "counts": counts,
         "transitions": _transitions(result), "profiles": profile_rows(result),
         "orthogonal": compare_with_seed(result.columns(), f),
         "sweep": result.stats.as_dict() if result.stats is not None else {}}
    if result.stats is not None and result.stats.rejected:
        s["sweep"]["rejected_chunks"] = {str(k): v for k, v in result.stats.rejected.items()}
    if result.spec.topology:
        s["topology"] = chain_topology_summary(result)
    if result.oracle is not None:
        s["oracle"] = chain_oracle_summary(result.oracle)
        s["oracle"]["seed"] = int(result.oracle["sample_seed"][0]) if result.oracle["sample_seed"].size else None
    return s


def format_chain_summary(s: dict) -> str:
    """The summary as a few lines of text (what ``cuspidal atlas --chains`` prints)."""
    c = s["counts"]
    lines = [f"chains    {s['describe']}",
             f"counted   {c['analysed']} of {c['chains']} chains: {c['cuspidal']} cuspidal, {c['noncuspidal']} not; "
             f"{c['generic']} generic" + (f"; refused {c['refused']}" if c["refused"] else ""),
             "cusps     " + ", ".join(f"{k}: {v}" for k, v in c["cusps"].items()),
             "max IKS   " + ", ".join(f"{k}: {v}" for k, v in c["max_iks"].items()),
             "aspects   " + ", ".join(f"{k}: {v}" for k, v in c["aspects"].items())]
    for name, t in s["transitions"].items():
        lines.append(f"along {name}: {t['cusp_count_changes']} of {t['neighbour_pairs']} neighbour pairs change the "
                     f"cusp count ({', '.join(f'{k}: {v}' for k, v in t['by_cusp_counts'].items()) or 'none'}); "
                     f"{t['cuspidality_changes']} change cuspidality")
    o = s["orthogonal"]
    if o["designs"]:
        agree = ", ".join(f"{k} {v['agree']}/{v['agree'] + v['disagree']}" for k, v in o["counts"].items())
        lines.append(f"seed family: {o['designs']} orthogonal chains vs the seed's classification: {agree}"
                     + ("" if o["all_agree"] else f" ({len(o['mismatches'])} listed in summary.json)"))
    if "topology" in s:
        t = s["topology"]
        lines.append("topology  WT labels of the seed-family chains: "
                     + (", ".join(f"{k}: {v}" for k, v in t["wt_labels"].items()) or "none")
                     + f"; {t['not_in_seed_family']} chains outside the family have none ({t['wt_reason']})")
    if "oracle" in s:
        r = s["oracle"]
        lines.append(f"oracle    {r['chains']} chains: {r['agree']} agree with the numeric verdict, {r['disagree']} "
                     f"disagree, {r['inconclusive']} inconclusive, {r['error']} raised an error (oracle.json says which)")
    return "\n".join(lines)


def chain_topology_summary(result: AtlasResult) -> dict:
    """The topology part of a chain atlas's summary (JSON-ready): nodes and exact aspects of the analysed chains
    (a node count -1: a continuum of nodes), the WT labels of the seed-family chains (``seed_topology``; a
    seed-family chain whose counts match no WT row is counted as ``unknown``), and the chains with no WT label
    and why; holes and tree codes are None with their reason (:data:`atlas.seed_family.TREE_CODE_REASON`)."""
    f = result.fields
    ok = f["error"] == 0
    label = f["seed_topology"]
    in_family = label != NOT_IN_SEED_FAMILY
    vals, n = np.unique(label[in_family], return_counts=True)
    return {"nodes": _hist(f["nodes"][ok]), "aspects": _hist(f["aspects"][ok]),
            "wt_labels": {TOPOLOGY_NAMES.get(int(v), "unknown"): int(c) for v, c in zip(vals, n)},
            "seed_family": int(in_family.sum()), "not_in_seed_family": int((~in_family).sum()), "wt_reason": WT_REASON,
            "holes": None, "tree_code": None, "holes_reason": TREE_CODE_REASON}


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

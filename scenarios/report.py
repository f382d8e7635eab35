"""Text of the scenarios: the markdown panel of a recording and the summary table."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from kinematics.chains.forward import as_mdh
from kinematics.classification import Classification
from kinematics.surfaces import condition7
from kinematics.topology import Topology

from .section import node_labels

__all__ = ["OUTCOME_COLUMNS", "TOPOLOGY_COLUMNS", "TOPOLOGY_KEY", "VERDICT_HEADING", "chain_markdown",
           "classification_markdown", "fmt", "wt",
           "posture_change_markdown", "no_posture_change_markdown", "summary_table", "topology_markdown",
           "topology_row", "topology_table"]

#: The columns of the topology table of the text panels (one row per design; :data:`TOPOLOGY_KEY`).
TOPOLOGY_COLUMNS = ("numeric", "analytic", "cusps", "nodes", "aspects", "tree code", "design")
#: What the columns mean (printed under the table).
TOPOLOGY_KEY = ("numeric: the WT label from the cusps, nodes and singular lines; analytic: from C1..C4 and the node "
                "transition surfaces; aspects: counted exactly from the arrangement of S1, S2 and the singular lines; "
                "tree code: (holes, regions with 2 IK solutions, regions with 4); design: (d2, d3, d4, r2)")


def fmt(x, digits: int = 6) -> str:
    """A value of a table or a text panel: '-' for None, yes/no, an integer, ``digits`` significant digits."""
    if x is None:
        return "-"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    if isinstance(x, (float, np.floating)):
        return format(float(x), f".{digits}g")
    return str(x)


def _vec(v, digits: int = 5) -> str:
    return "(" + ", ".join(format(float(x), f".{digits}g") for x in np.asarray(v, dtype=float).ravel()) + ")"


def _flat(v, depth: int = 0) -> str:
    """A compact one-line rendering of a JSON-like value (nested dicts as k=v lists)."""
    if isinstance(v, dict):
        inner = ", ".join(f"{k}={_flat(x, depth + 1)}" for k, x in v.items())
        return inner if depth == 0 else "{" + inner + "}"
    if isinstance(v, (list, tuple)):
        text = "[" + ", ".join(_flat(x, depth + 1) for x in v[:8]) + (", ..." if len(v) > 8 else "") + "]"
        return text
    return fmt(v, 4)


def wt(label: int) -> str:
    """'WT3' for a workspace topology label, 'none' for 0."""
    return f"WT{label}" if label else "none"


def topology_row(top: Topology, cusps: int) -> list[str]:
    """The cells of one row of :data:`TOPOLOGY_COLUMNS` (``cusps``: the numeric cusp count)."""
    code = top.tree.code if top.tree is not None else None
    return [wt(top.numeric), wt(top.analytic) + (f" (on {top.on_surface})" if top.on_surface else ""), str(cusps),
            str(len(top.nodes)), "-" if top.aspects is None else str(top.aspects),
            "-" if code is None else "(" + ", ".join(str(x) for x in code) + ")",
            "(" + ", ".join(f"{x:g}" for x in top.design.lengths) + ")"]


def topology_table(rows: Sequence[list[str]], first: Sequence[str] = ()) -> list[str]:
    """A markdown table of :data:`TOPOLOGY_COLUMNS`, each row preceded by the cells ``first[i]``."""
    head = [*(["topology"] if first else []), *TOPOLOGY_COLUMNS]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for i, row in enumerate(rows):
        lines.append("| " + " | ".join([*([first[i]] if first else []), *row]) + " |")
    return lines


def topology_markdown(top: Topology, cusps: int) -> str:
    """The workspace topology of one design: the table row, its nodes, the node transition surfaces."""
    d2, d3, d4, r2 = top.design.lengths
    lines = ["## Workspace topology (Baili, Wenger, Chablat, ICRA 2004; kinematics.topology)",
             *topology_table([topology_row(top, cusps)]),
             "", TOPOLOGY_KEY, ""]
    for label, nd in zip(node_labels(top.nodes), top.nodes):
        lines.append(f"* node {label}: (rho, z) = ({nd.rho:.5g}, {nd.z:.5g}), {nd.curves[0]} x {nd.curves[1]}"
                     + (", image point of a singular line" if nd.kind == "line" else ""))
    lines.append(f"* node transition surfaces at (d2, d3, r2) = ({d2:g}, {d3:g}, {r2:g}): "
                 + ", ".join(f"{k}: d4 = {fmt(v, 5)}" for k, v in top.surfaces.items()) + f"; d4 = {d4:g}")
    return "\n".join(lines)


def classification_markdown(c: Classification, top: Topology) -> str:
    """Design, analytic classification (domain, C1..C4, condition (7)), the numeric one, the topology."""
    d = c.design
    cond = bool(condition7(*d.lengths))
    lines = [
        "## Design",
        f"d2 = {d.d2:g}, d3 = {d.d3:g}, d4 = {d.d4:g}, r2 = {d.r2:g} (modified DH; alpha2 = -90 deg, alpha3 = 90 deg)",
        "",
        "## Analytic classification (Baili, Wenger, Chablat 2004)",
        f"* **domain {c.analytic_domain}**" + (f" (on surface {c.on_surface})" if c.on_surface else ""),
        "* separating surfaces at this (d3, r2): "
        + ", ".join(f"{k} = {fmt(v, 5)}" for k, v in c.surfaces.items()) + f"; d4 = {d.d4:g}",
        f"* condition (7) `d4 > C1 and (d3 >= d2 or d4 < C4)`: **{cond}** -> "
        + ("cuspidal" if cond else "noncuspidal"),
        "",
        "## Numeric classification (cusps on the singular curves)",
        f"* **domain {c.numeric_domain or 'unclassified'}**; cusps on WS1: {c.inner}, on WS2: {c.outer}; "
        f"max IK solutions: {c.max_iks}; agrees with the analytic one: {fmt(c.agree)}",
    ]
    for cp in c.cusps:
        lines.append(f"  * cusp on {cp.boundary}: (rho, z) = ({cp.rho:.5g}, {cp.z:.5g})")
    return "\n".join(lines) + "\n\n" + topology_markdown(top, len(c.cusps))


def _deg(values) -> str:
    return "(" + ", ".join(f"{np.rad2deg(float(x)):.6g}" for x in values) + ") deg"


def chain_markdown(chain, source: str, a, amap) -> str:
    """The chain (its modified-DH form), where it comes from, and its numeric analysis (a ChainAnalysis)."""
    c = as_mdh(chain)
    nodes = ("unknown: two pieces of the boundary image coincide (a continuum of nodes)" if a.nodes is None
             else str(len(a.nodes)))
    lines = [
        "## Chain (modified DH, kinematics.chains)",
        f"* alpha = {_deg(c.alpha)}, d = {_vec(c.d)}, r = {_vec(c.r)}, theta offsets = {_deg(c.theta_offset)}",
        f"* operation point in frame 3: {_vec(c.point)}",
        f"* source: {source}",
        "",
        "## Numeric analysis (kinematics.chains.analyse_chain)",
        f"* **{'cuspidal' if a.cuspidal else 'noncuspidal'}**: {len(a.cusps)} cusps (triple IK solutions); "
        f"generic: {fmt(a.generic)}" + ("" if a.generic else f" ({'; '.join(a.non_generic)})"),
        f"* singular components: {len(a.components)} ("
        + ", ".join(f"{comp.kind}" + (", image a point" if pt else "") for comp, pt in zip(a.components, a.point_image))
        + f"); nodes: {nodes}; max IK solutions: {a.max_iks}",
        ("* aspects: not defined exactly (a degenerate arrangement of the singular set)" if a.aspects is None
         else f"* aspects: {a.aspects} exactly (arrangement of the singular set)")
        + "; the grid labelling of the joint view "
        f"(planning.aspects, {amap.resolution} x {amap.resolution}): {amap.count}",
    ]
    for k, cp in enumerate(a.cusps):
        lines.append(f"  * cusp {k + 1}: (rho, z) = ({cp.rho:.5g}, {cp.z:.5g}), q = {_vec(cp.q)} rad")
    return "\n".join(lines)


def _oracle_lines(oracle) -> list[str]:
    lines = ["## Cuspidality oracle (planning.oracle)", f"* verdict: **{oracle.verdict}**"]
    w = oracle.witness
    if w is not None:
        lines += [
            f"* witness point {_vec(w.point)}",
            f"* start {_vec(w.start)}, goal {_vec(w.goal)} (rad)",
            f"* det(J) sign {int(w.det_sign):+d}, min |det(J)| {fmt(w.min_abs_det, 4)}, "
            f"{len(w.path)} waypoints, certified: {fmt(bool(w.certified))}",
        ]
    ev = oracle.evidence or {}
    for k, v in ev.items():
        if k in ("cusp_points", "seed"):
            continue  # listed with the numeric classification / in the title
        lines.append(f"* {k.replace('_', ' ')}: {_flat(v)}")
    return lines


#: The heading of the text panel's first section: the verdicts, so they show without scrolling.
VERDICT_HEADING = "## Verdict"


def _verdict_lines(job, result: str) -> list[str]:
    """The text panel's first section: the oracle's verdict, ``result`` (the certificate or the evidence), and
    whether anything contradicts them."""
    problems = f"**{len(job.problems)}** (listed at the end)" if job.problems else "none"
    return [VERDICT_HEADING, f"* cuspidality oracle: **{job.oracle.verdict}**", result, f"* problems: {problems}", ""]


def posture_change_markdown(job, title: str) -> str:
    """The text panel of a posture-change scenario (a :class:`scenarios.core.PostureChangeJob`)."""
    c = job.certificate
    result = ("* certificate of the recorded posture change: none (no posture change found)" if c is None else
              f"* certificate of the recorded posture change (planning.certify): **{fmt(c.certified)}**, "
              f"|det(J)| >= {c.min_abs_det_lower_bound:.4g} on every segment")
    lines = [f"# {title}", "", *_verdict_lines(job, result), job.header, "", *_oracle_lines(job.oracle), ""]
    lines.append("## This recording's posture change")
    lines.append(f"* target point {_vec(job.point)}: {getattr(job, 'point_source', '-')}; {len(job.solutions)} IK "
                 "solutions, labelled in the joint view")
    pc = job.change
    if pc is not None:
        i, j = job.solution_index(pc.start), job.solution_index(pc.goal)
        lines += job.solution_rows()
        lines.append(f"* posture change q{i + 1} -> q{j + 1} (planning.posture): {pc.reason}")
    for point, why in job.tried[:-1] if pc is not None else job.tried:
        lines.append(f"  * point {_vec(point)} not used: {why}")
    s = job.search
    if s is not None:
        lines.append(f"* OMPL {s.planner} (seed {s.seed}, margin {s.margin:.3g}): {s.status}, {s.reason}; "
                     f"{s.planning_time * 1e3:.1f} ms")
    o = job.optimized
    if o is not None:
        lines.append(f"* CasADi/IPOPT, objective '{o.objective}', {o.n_waypoints} waypoints: {o.status}, "
                     f"{o.iterations} iterations, {o.solve_time * 1e3:.1f} ms, success: {fmt(o.success)}; "
                     f"min s det(J) {o.min_signed_det:.4g} (eps {o.eps:.3g}); length {o.length:.4g} rad "
                     f"(OMPL path {o.initial_length:.4g} rad)")
    c = job.certificate
    if c is not None:
        lines.append(f"* **independent certification** (planning.certify): **{fmt(c.certified)}** - {c.reason}")
        lines.append(f"  * rigorous lower bound of |det(J)| on every segment: {c.min_abs_det_lower_bound:.4g}; "
                     f"smallest sampled |det(J)|: {c.min_abs_det_sampled:.4g}")
    if job.problems:
        lines += ["", "## Problems"] + [f"* {p}" for p in job.problems]
    return "\n".join(lines)


def no_posture_change_markdown(job, title: str) -> str:
    """The text panel of a no-posture-change scenario (a :class:`scenarios.core.NoPostureChangeJob`)."""
    ev = job.evidence
    failed = sum(1 for *_, r in job.attempts if not r.success)
    tried = (f"{failed} of {len(job.attempts)} planner attempts between same-sign IK solutions failed" if job.attempts
             else "no two IK solutions of the target share a sign of det(J): no planner attempt to make")
    result = (f"* evidence: at most **{int(ev.max_per_aspect.max())}** IK solution per aspect over {len(ev.points)} "
              f"seeded points; {tried}")
    lines = [f"# {title}", "", *_verdict_lines(job, result), job.header, "", *_oracle_lines(job.oracle), ""]
    lines += [
        "## Evidence that no nonsingular posture change exists",
        f"* aspects: {job.amap.count} ({', '.join(f'{k}: det {s:+d}' for k, s in enumerate(job.amap.signs) if k)}); "
        f"grid {job.amap.resolution} x {job.amap.resolution}",
        f"* {len(ev.points)} seeded workspace points (seed {job.seed}, dots in the half-section): "
        f"largest number of IK solutions of one point in one aspect = **{int(ev.max_per_aspect.max())}** "
        f"(IK counts seen: {sorted(set(int(n) for n in ev.solutions))}; solutions with an uncertified aspect: "
        f"{ev.unresolved})",
        f"* point {_vec(job.point)} with {len(job.solutions)} IK solutions (labelled in the joint view)",
        *job.solution_rows(),
    ]
    if job.attempts:
        for i, j, r in job.attempts:
            lines.append(f"  * planner attempt q{i + 1} -> q{j + 1} (same sign of det(J)): **{r.status}** - "
                         f"{r.reason} ({r.iterations} iterations, {r.planning_time * 1e3:.0f} ms; its trees are drawn in the "
                         "joint view)")
    else:
        lines.append("  * no two IK solutions of this point have the same sign of det(J): every path between "
                     "them crosses det(J) = 0, so there is nothing for the planner to try")
    i, j = job.pair
    lines.append(f"* timeline: the straight joint motion q{i + 1} -> q{j + 1}; det(J) changes sign "
                 f"{len(job.crossings)} times along it (red dots in both 2-D views)")
    if job.problems:
        lines += ["", "## Problems"] + [f"* {p}" for p in job.problems]
    return "\n".join(lines)


#: The columns of every summary table after a subject's own (:attr:`scenarios.subjects.Subject.columns`).
OUTCOME_COLUMNS = ("oracle", "certified", "length rad", "min|det J|", "ok", "recording")


def _table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    widths = [max(len(str(x)) for x in col) for col in zip(head, *rows)]
    line = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join([line.format(*head), line.format(*("-" * w for w in widths)), *(line.format(*row) for row in rows)])


def summary_table(results: Sequence) -> str:
    """Fixed-width tables of :class:`scenarios.core.ScenarioResult` rows: one per kind of subject (its columns),
    in the order of their first row, separated by a blank line."""
    kinds: dict[tuple[str, ...], list] = {}
    for r in results:
        kinds.setdefault(tuple(r.columns), []).append(r)
    tables = []
    for columns, rows in kinds.items():
        tables.append(_table([*columns, *OUTCOME_COLUMNS], [
            [r.name, *r.cells, r.verdict, fmt(r.certified), "-" if r.path_length is None else f"{r.path_length:.3f}",
             "-" if r.min_abs_det is None else f"{r.min_abs_det:.3g}", "yes" if r.consistent else "NO",
             str(r.recording)] for r in rows]))
    return "\n\n".join(tables)

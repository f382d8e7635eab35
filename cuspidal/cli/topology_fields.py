"""The ``classify --topology`` fields: the WT1..WT9 topology merged into a classification record.

:func:`kinematics.topology.topology` gives ``{"numeric": {...}, "analytic": {...}}``
(nodes, node points, exact aspects, tree code, the numeric and analytic labels and the
node transition surfaces in the design's unit); :func:`merge` adds those fields to the
``numeric`` and ``analytic`` objects of the classification record (issue 10, item 5),
:func:`summary` is the text line of the readable output.
"""

from __future__ import annotations

from kinematics import CuspidalError, Design
from kinematics.topology import topology

from .batch import one_line

__all__ = ["merge", "topology_record", "topology_rows", "summary"]


def merge(record: dict, topo: dict) -> dict:
    """``record`` (a classification record) with the topology fields of ``topo`` added, in place."""
    record["numeric"].update(topo["numeric"])
    record["analytic"].update(topo["analytic"])
    return record


def topology_record(design: Design) -> dict:
    """The topology record of one design: ``topology(design).as_dict()``."""
    return topology(design).as_dict()


def topology_rows(lengths: list[tuple[float, float, float, float]]) -> list[dict]:
    """The topology record of each (d2, d3, d4, r2), in order, or ``{"error": ...}`` for that row alone."""
    out = []
    for d2, d3, d4, r2 in lengths:
        try:
            out.append(topology_record(Design(d2=d2, d3=d3, d4=d4, r2=r2)))
        except (CuspidalError, ValueError, ArithmeticError) as exc:
            out.append({"error": one_line(exc)})
    return out


def _value(v: object) -> str:
    return "-" if v is None else format(v, ".6g")


def summary(record: dict) -> str:
    """The topology lines of the readable output of a merged record (any field may be null)."""
    num, ana = record["numeric"], record["analytic"]
    a = ("on surface " + ana["topology_on_surface"]) if ana["topology_on_surface"] else (ana["topology"] or "unknown")
    code = num["tree_code"]
    tree = "-" if code is None else "(" + ", ".join(str(c) for c in code) + ")"
    surf = "  ".join(f"{k}={_value(v)}" for k, v in ana["topology_surfaces"].items())
    lines = [f"topology  numeric {num['topology'] or 'unknown'}  analytic {a}  nodes {num['nodes']}  "
             f"aspects {_value(num['aspects'])}  tree code {tree}  ({surf})"]
    lines += [f"  node: rho={_value(rho)} z={_value(z)}" for rho, z in num["node_points"]]
    return "\n".join(lines)

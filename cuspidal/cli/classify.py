"""``cuspidal classify``: analytic and numeric classification of a design."""

from __future__ import annotations

import argparse

from kinematics import Design
from kinematics.classification import Classification, classify

from ._io import add_design_arguments, csv_source, design_from_args, dump_json, run_csv_batch

HELP = "classify a design into the paper's five domains (analytic and numeric)"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("classify", help=HELP, description=HELP)
    add_design_arguments(p)
    p.add_argument("--json", action="store_true", help="one JSON object per design")
    p.set_defaults(run=run)


def summary(c: Classification) -> str:
    d = c.design
    lines = [f"design  d2={d.d2:g} d3={d.d3:g} d4={d.d4:g} r2={d.r2:g}"]
    surf = "  ".join(f"{k}={'-' if v is None else format(v, '.6g')}" for k, v in c.surfaces.items())
    a = "on surface " + c.on_surface if c.on_surface else f"domain {c.analytic_domain}"
    lines.append(f"analytic  {a}  cuspidal={c.analytic_cuspidal}  ({surf})")
    n = f"domain {c.numeric_domain}" if c.numeric_domain else "unclassified"
    lines.append(f"numeric   {n}  cuspidal={c.numeric_cuspidal}  cusps inner={c.inner} outer={c.outer}  "
                 f"max IKS={c.max_iks}")
    for cp in c.cusps:
        lines.append(f"  cusp on {cp.boundary}: rho={cp.rho:.6g} z={cp.z:.6g}  q={[round(float(x), 6) for x in cp.q]}")
    lines.append("agree     " + ("yes" if c.agree else "NO"))
    return "\n".join(lines)


def _record(design: Design) -> dict:
    return classify(design).as_dict()


def run(args: argparse.Namespace) -> int:
    path = csv_source(args)
    if path is not None:
        return run_csv_batch(path, _record)
    c = classify(design_from_args(args))
    if args.json:
        dump_json(c.as_dict())
    else:
        print(summary(c))
    return 0

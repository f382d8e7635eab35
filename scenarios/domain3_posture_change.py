"""Nonsingular posture change of the paper's Fig. 2b manipulator (domain 3).

Design d2 = 1, d3 = 3, d4 = 4, r2 = 3 (Baili, Wenger, Chablat 2004, Fig. 2b):
d3 < d4, so the singular lines theta3 = +-arccos(-d3/d4) appear in joint space
(two isolated points of the half-section); WS1 has two cusps ("a fish with
one tail"). The posture change is found by the oracle, planned with OMPL,
optimised with CasADi and certified, as in the domain 2 scenario.

Writes ``<out>/domain3_posture_change.rrd`` and ``<out>/figures/domain3_posture_change.png``.
"""

from __future__ import annotations

import sys

from kinematics import Design

from ._cli import scenario_main

NAME = "domain3_posture_change"
DOMAIN = 3
DESIGN = Design(d3=3.0, d4=4.0, r2=3.0)
TITLE = "domain 3: nonsingular posture change (paper, Fig. 2b)"


def main(argv: list[str] | None = None) -> int:
    return scenario_main(NAME, DOMAIN, DESIGN, TITLE, __doc__, argv)


if __name__ == "__main__":
    sys.exit(main())

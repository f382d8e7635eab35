"""Nonsingular posture change of a domain 4 manipulator (two cusps on each boundary).

Design d2 = 1, d3 = 3, d4 = 6, r2 = 1. The paper gives no lengths for its
Fig. 5, so this design is chosen well inside domain 4: d3 > d2 and
d4 = 6 > C3(d3 = 3, r2 = 1) = 3 sqrt(5) / 2 = 3.354 (eq. (5)), far from the
surface so that the cusps on both WS1 and WS2 are well apart and easy to see;
``kinematics.classification.classify`` gives analytic and numeric domain 4,
with two cusps on WS1 and two on WS2 (checked by the tests). The posture
change is found by the oracle, planned with OMPL, optimised with CasADi and
certified, as in the domain 2 scenario.

Writes ``<out>/domain4_posture_change.rrd`` and ``<out>/figures/domain4_posture_change.png``.
"""

from __future__ import annotations

import sys

from kinematics import Design

from ._cli import scenario_main

NAME = "domain4_posture_change"
DOMAIN = 4
DESIGN = Design(d3=3.0, d4=6.0, r2=1.0)
TITLE = "domain 4: nonsingular posture change (cusps on WS1 and WS2)"


def main(argv: list[str] | None = None) -> int:
    return scenario_main(NAME, DOMAIN, DESIGN, TITLE, __doc__, argv)


if __name__ == "__main__":
    sys.exit(main())

"""Domain 1: a binary manipulator with no cusp cannot change posture without a singularity.

Design d2 = 1, d3 = 1.5, d4 = 0.2, r2 = 1: d4 < C1(d3 = 1.5, r2 = 1) = 0.28
(eq. (2)), a case-1 manipulator (paper, Fig. 3: two IK solutions everywhere,
a hole bounded by WS1, no cusp). The evidence logged: the oracle's verdict;
the two aspects (det(J) > 0 and < 0); seeded workspace points whose IK
solutions never share an aspect; for a point of the workspace, its two IK
solutions lie in aspects of opposite signs, so every path between them meets
det(J) = 0 (the planner has no same-sign pair to try); and, on the timeline,
the straight joint motion between them, along which det(J) changes sign.

Writes ``<out>/domain1_no_posture_change.rrd`` and ``<out>/figures/domain1_no_posture_change.png``.
"""

from __future__ import annotations

import sys

from kinematics import Design

from ._cli import scenario_main

NAME = "domain1_no_posture_change"
DOMAIN = 1
DESIGN = Design(d3=1.5, d4=0.2, r2=1.0)
TITLE = "domain 1: no nonsingular posture change (binary, no cusp)"


def main(argv: list[str] | None = None) -> int:
    return scenario_main(NAME, DOMAIN, DESIGN, TITLE, __doc__, argv)


if __name__ == "__main__":
    sys.exit(main())

"""Domain 5: a quaternary manipulator with no cusp cannot change posture without a singularity.

Design d2 = 1, d3 = 0.5, d4 = 2, r2 = 0.5: d3 < d2 and
d4 > C4(d3 = 0.5, r2 = 0.5) = 0.707 (eq. (6)), a case-5 manipulator (paper,
Fig. 6: a region of four IK solutions bounded by WS1, two isolated singular
points inside it, no cusp). The evidence logged: the oracle's verdict; the
four aspects; seeded workspace points whose IK solutions never share an
aspect; for a point with four IK solutions, the planner's failed attempts
(within its budget) to join the two pairs of solutions with the same sign of
det(J); and, on the timeline, the straight joint motion between the first
such pair, along which det(J) changes sign.

Writes ``<out>/domain5_no_posture_change.rrd`` and ``<out>/figures/domain5_no_posture_change.png``.
"""

from __future__ import annotations

import sys

from kinematics import Design

from ._cli import scenario_main

NAME = "domain5_no_posture_change"
DOMAIN = 5
DESIGN = Design(d3=0.5, d4=2.0, r2=0.5)
TITLE = "domain 5: no nonsingular posture change (quaternary, no cusp)"


def main(argv: list[str] | None = None) -> int:
    return scenario_main(NAME, DOMAIN, DESIGN, TITLE, __doc__, argv)


if __name__ == "__main__":
    sys.exit(main())

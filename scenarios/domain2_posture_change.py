"""Nonsingular posture change of the paper's Fig. 2a manipulator (domain 2).

Design d2 = 1, d3 = 2, d4 = 1.5, r2 = 1 (Baili, Wenger, Chablat 2004, Fig. 2a):
d3 > d4, so there are no singular lines; WS1 has four cusps and bounds a
region of four IK solutions. The oracle finds a point of that region and two
of its IK solutions in one aspect; OMPL joins them without meeting
det(J) = 0, CasADi optimises the path and the certification proves that
det(J) keeps its sign along it. On the timeline the operation point leaves
the target, goes around a cusp and comes back in the other posture.

Writes ``<out>/domain2_posture_change.rrd`` and ``<out>/figures/domain2_posture_change.png``.
"""

from __future__ import annotations

import sys

from kinematics import Design

from ._cli import scenario_main

NAME = "domain2_posture_change"
DOMAIN = 2
DESIGN = Design(d3=2.0, d4=1.5, r2=1.0)
TITLE = "domain 2: nonsingular posture change (paper, Fig. 2a)"


def main(argv: list[str] | None = None) -> int:
    return scenario_main(NAME, DOMAIN, DESIGN, TITLE, __doc__, argv)


if __name__ == "__main__":
    sys.exit(main())

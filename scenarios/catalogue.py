"""The catalogue of scenarios: one row each (name, design, domain, kind, title, description).

Each script ``python -m scenarios.<name>`` is its row's name and nothing more;
``python -m scenarios`` runs every row. The kind says what the scenario
shows for its default design: ``"posture change"`` (a certified nonsingular
posture change, cuspidal domains 2-4) or ``"no posture change"`` (the
evidence that none exists, domains 1 and 5). A design override can move a
scenario to another domain: the runner then shows the kind of that domain
(:func:`scenarios.core.run_scenario`).

The designs of domains 4, 1 and 5 are not printed in the paper (Figs. 3-6
give no lengths); each is chosen well inside its domain, and the tests check
the analytic and the numeric classification of every row.
"""

from __future__ import annotations

from dataclasses import dataclass

from kinematics import Design

__all__ = ["KINDS", "SCENARIOS", "Scenario", "scenario"]

#: The two kinds of scenario.
KINDS = ("posture change", "no posture change")


@dataclass(frozen=True)
class Scenario:
    """One row of the catalogue.

    name : the script (``scenarios/<name>.py``) and the recording (``<name>.rrd``)
    design : the default design
    domain : its analytic domain (paper, Fig. 7), 1..5
    kind : one of :data:`KINDS`
    title : one line (the 3-D view's title and the text panel's heading)
    description : what the scenario establishes, and why this design (the script's --help)
    """

    name: str
    design: Design
    domain: int
    kind: str
    title: str
    description: str


SCENARIOS: tuple[Scenario, ...] = (
    Scenario(
        "domain2_posture_change", Design(d3=2.0, d4=1.5, r2=1.0), 2, "posture change",
        "domain 2: nonsingular posture change (paper, Fig. 2a)",
        "The paper's Fig. 2a manipulator (Baili, Wenger, Chablat 2004), d2 = 1, d3 = 2, d4 = 1.5, r2 = 1: "
        "d3 > d4, so there are no singular lines; WS1 has four cusps and bounds a region of four IK solutions. "
        "The oracle finds a point of that region and two of its IK solutions in one aspect; OMPL joins them "
        "without meeting det(J) = 0, CasADi optimises the path and the certification proves that det(J) keeps "
        "its sign along it. On the timeline the operation point leaves the target, goes around a cusp and comes "
        "back in the other posture."),
    Scenario(
        "domain3_posture_change", Design(d3=3.0, d4=4.0, r2=3.0), 3, "posture change",
        "domain 3: nonsingular posture change (paper, Fig. 2b)",
        "The paper's Fig. 2b manipulator, d2 = 1, d3 = 3, d4 = 4, r2 = 3: d3 < d4, so the singular lines "
        "theta3 = +-arccos(-d3/d4) appear in joint space (two isolated points of the half-section); WS1 has two "
        "cusps. The posture change is found by the oracle, planned with OMPL, optimised with CasADi and "
        "certified, as in the domain 2 scenario."),
    Scenario(
        "domain4_posture_change", Design(d3=3.0, d4=6.0, r2=1.0), 4, "posture change",
        "domain 4: nonsingular posture change (cusps on WS1 and WS2)",
        "d2 = 1, d3 = 3, d4 = 6, r2 = 1: d3 > d2 and d4 = 6 > C3(d3 = 3, r2 = 1) = 3 sqrt(5) / 2 = 3.354 "
        "(eq. (5)), far from the surface so that the two cusps on WS1 and the two on WS2 are well apart. The "
        "posture change is found, planned, optimised and certified as in the domain 2 scenario."),
    Scenario(
        "domain1_no_posture_change", Design(d3=1.5, d4=0.2, r2=1.0), 1, "no posture change",
        "domain 1: no nonsingular posture change (binary, no cusp)",
        "d2 = 1, d3 = 1.5, d4 = 0.2, r2 = 1: d4 < C1(d3 = 1.5, r2 = 1) = 0.28 (eq. (2)), a case-1 manipulator "
        "(paper, Fig. 3: two IK solutions everywhere, a hole bounded by WS1, no cusp). The evidence: the "
        "oracle's verdict; the two aspects; seeded workspace points whose IK solutions never share an aspect; "
        "the two IK solutions of a point lie in aspects of opposite signs, so the planner has no same-sign pair "
        "to try; and, on the timeline, the straight joint motion between them, along which det(J) changes sign."),
    Scenario(
        "domain5_no_posture_change", Design(d3=0.5, d4=2.0, r2=0.5), 5, "no posture change",
        "domain 5: no nonsingular posture change (quaternary, no cusp)",
        "d2 = 1, d3 = 0.5, d4 = 2, r2 = 0.5: d3 < d2 and d4 > C4(d3 = 0.5, r2 = 0.5) = 0.707 (eq. (6)), a "
        "case-5 manipulator (paper, Fig. 6: four IK solutions inside WS1, two isolated singular points, no "
        "cusp). The evidence: the oracle's verdict; the four aspects; seeded workspace points whose IK "
        "solutions never share an aspect; for a point with four IK solutions, the planner's failed attempts "
        "(within its budget) to join the two pairs of solutions with the same sign of det(J), drawn as the "
        "trees the planner grew; and, on the timeline, the straight joint motion between the first such pair, "
        "along which det(J) changes sign."),
)


def scenario(name: str) -> Scenario:
    """The row called ``name`` (ValueError naming the known ones otherwise)."""
    for row in SCENARIOS:
        if row.name == name:
            return row
    raise ValueError(f"unknown scenario {name!r}; known: {', '.join(s.name for s in SCENARIOS)}")

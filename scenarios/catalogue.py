"""The catalogue of scenarios: one row each (name, manipulator, kind, title, description, domain, source).

Each script ``python -m scenarios.<name>`` is its row's name and nothing more;
``python -m scenarios`` runs every row. The kind says what the scenario
shows for its default design: ``"posture change"`` (a certified nonsingular
posture change, cuspidal domains 2-4) or ``"no posture change"`` (the
evidence that none exists, domains 1 and 5). A design override can move a
scenario to another domain: the runner then shows the kind of that domain
(:func:`scenarios.runner.run_scenario`).

The designs of domains 4, 1 and 5 are not printed in the paper (Figs. 3-6
give no lengths); each is chosen well inside its domain, and the tests check
the analytic and the numeric classification of every row.

A row's manipulator is the seed's orthogonal ``Design`` or any 3R chain
outside the seed's family (:mod:`kinematics.chains`): a chain's kind follows
the numeric verdict of :func:`kinematics.chains.analyse_chain` (a generic 3R
chain is cuspidal iff it has a cusp), and a ``--chain FILE`` override moves its
script to another chain.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from kinematics import Design
from kinematics.chains import CATALOGUE, DHChain, MDHChain, POEChain

__all__ = ["DEFAULT_SEED", "KINDS", "NAMES", "SCENARIOS", "Scenario", "run_name", "scenario"]

#: The two kinds of scenario.
KINDS = ("posture change", "no posture change")


@dataclass(frozen=True)
class Scenario:
    """One row of the catalogue.

    name : the script (``scenarios/<name>.py``) and the recording (``<name>.rrd``)
    manipulator : the default manipulator: a Design, or an MDHChain | DHChain | POEChain
    kind : one of :data:`KINDS` (what the default manipulator shows)
    title : one line (the 3-D view's title and the text panel's heading)
    description : what the scenario establishes, and why this manipulator (the script's --help)
    domain : a design's analytic domain (paper, Fig. 7), 1..5; None for a chain
    source : where a chain comes from (the text panel); empty for a design
    """

    name: str
    manipulator: Design | MDHChain | DHChain | POEChain
    kind: str
    title: str
    description: str
    domain: int | None = None
    source: str = ""

    @property
    def is_design(self) -> bool:
        """True for a row of the seed's family (its script takes the lengths d2, d3, d4, r2 as overrides)."""
        return isinstance(self.manipulator, Design)


SCENARIOS: tuple[Scenario, ...] = (
    Scenario(
        "domain2_posture_change", Design(d3=2.0, d4=1.5, r2=1.0), "posture change",
        "domain 2: nonsingular posture change (paper, Fig. 2a)",
        "The paper's Fig. 2a manipulator (Baili, Wenger, Chablat 2004), d2 = 1, d3 = 2, d4 = 1.5, r2 = 1: "
        "d3 > d4, so there are no singular lines; WS1 has four cusps and bounds a region of four IK solutions. "
        "The oracle finds a point of that region and two of its IK solutions in one aspect; OMPL joins them "
        "without meeting det(J) = 0, CasADi optimises the path and the certification proves that det(J) keeps "
        "its sign along it. On the timeline the operation point leaves the target, goes around a cusp and comes "
        "back in the other posture.", domain=2),
    Scenario(
        "domain3_posture_change", Design(d3=3.0, d4=4.0, r2=3.0), "posture change",
        "domain 3: nonsingular posture change (paper, Fig. 2b)",
        "The paper's Fig. 2b manipulator, d2 = 1, d3 = 3, d4 = 4, r2 = 3: d3 < d4, so the singular lines "
        "theta3 = +-arccos(-d3/d4) appear in joint space (two isolated points of the half-section); WS1 has two "
        "cusps. The posture change is found by the oracle, planned with OMPL, optimised with CasADi and "
        "certified, as in the domain 2 scenario.", domain=3),
    Scenario(
        "domain4_posture_change", Design(d3=3.0, d4=6.0, r2=1.0), "posture change",
        "domain 4: nonsingular posture change (cusps on WS1 and WS2)",
        "d2 = 1, d3 = 3, d4 = 6, r2 = 1: d3 > d2 and d4 = 6 > C3(d3 = 3, r2 = 1) = 3 sqrt(5) / 2 = 3.354 "
        "(eq. (5)), far from the surface so that the two cusps on WS1 and the two on WS2 are well apart. The "
        "posture change is found, planned, optimised and certified as in the domain 2 scenario.", domain=4),
    Scenario(
        "domain1_no_posture_change", Design(d3=1.5, d4=0.2, r2=1.0), "no posture change",
        "domain 1: no nonsingular posture change (binary, no cusp)",
        "d2 = 1, d3 = 1.5, d4 = 0.2, r2 = 1: d4 < C1(d3 = 1.5, r2 = 1) = 0.28 (eq. (2)), a case-1 manipulator "
        "(paper, Fig. 3: two IK solutions everywhere, a hole bounded by WS1, no cusp). The evidence: the "
        "oracle's verdict; the two aspects; seeded workspace points whose IK solutions never share an aspect; "
        "the two IK solutions of a point lie in aspects of opposite signs, so the planner has no same-sign pair "
        "to try; and, on the timeline, the straight joint motion between them, along which det(J) changes sign.", domain=1),
    Scenario(
        "domain5_no_posture_change", Design(d3=0.5, d4=2.0, r2=0.5), "no posture change",
        "domain 5: no nonsingular posture change (quaternary, no cusp)",
        "d2 = 1, d3 = 0.5, d4 = 2, r2 = 0.5: d3 < d2 and d4 > C4(d3 = 0.5, r2 = 0.5) = 0.707 (eq. (6)), a "
        "case-5 manipulator (paper, Fig. 6: four IK solutions inside WS1, two isolated singular points, no "
        "cusp). The evidence: the oracle's verdict; the four aspects; seeded workspace points whose IK "
        "solutions never share an aspect; for a point with four IK solutions, the planner's failed attempts "
        "(within its budget) to join the two pairs of solutions with the same sign of det(J), drawn as the "
        "trees the planner grew; and, on the timeline, the straight joint motion between the first such pair, "
        "along which det(J) changes sign.", domain=5),
    Scenario(
        "skew_chain_posture_change",
        MDHChain(alpha=[0.0, np.deg2rad(-80.0), np.deg2rad(65.0)], d=[0.0, 1.0, 2.0], r=[0.0, 1.0, 0.4],
                 point=[1.5, 0.0, 0.3]),
        "posture change",
        "a non-orthogonal cuspidal chain: nonsingular posture change",
        "A 3R chain outside the seed's family (modified DH: alpha2 = -80 deg, alpha3 = 65 deg, d2 = 1, d3 = 2, "
        "r2 = 1, r3 = 0.4, point (1.5, 0, 0.3) in frame 3): no closed form applies, and the half cross-section "
        "is no longer symmetric in z. kinematics.chains finds its singular curves on the (q2, q3) torus, their "
        "images in the half cross-section with four cusps (triple IK solutions), so the chain is cuspidal "
        "(Salunkhe et al. 2022). planning.posture_change joins two IK solutions of one point in one aspect "
        "(OMPL, CasADi) and certifies that det(J) keeps its sign along the path; on the timeline the manipulator "
        "changes posture without meeting a singularity.",
        source="this project: the seed's Fig. 2a lengths (d2 = 1, d3 = 2, r2 = 1) with twists alpha2 = -80 deg, "
        "alpha3 = 65 deg, an offset r3 = 0.4 and the point (1.5, 0, 0.3) in frame 3"),
    Scenario(
        "puma_like_no_posture_change", CATALOGUE["puma-like-offset"].chain, "no posture change",
        "a Puma-like chain (axes 2 and 3 parallel): no nonsingular posture change",
        "The catalogue's Puma-like regional structure: a vertical joint followed by two parallel joints "
        "(alpha3 = 0), a shoulder offset d2 = 0.2, r2 = 0.15, the point (0.8, 0, 0.1) on the forearm. Such a "
        "chain is noncuspidal (Baili, Wenger, Chablat 2004, Sec. I): it has no cusp, and its singular set is "
        "non-generic: the elbow singularities (the lines q3 = 0 and q3 = pi) cross the two shoulder loops, whose "
        "images coincide (the inner cylinder rho = 0.25 of the workspace). The evidence: the oracle's verdict "
        "(planning.cuspidality_oracle); the aspects; seeded workspace points whose IK solutions all lie in distinct "
        "aspects; for a point with four IK solutions, the planner's failed attempts to join the solutions "
        "with the same sign of det(J), drawn as the trees it grew; and, on the timeline, the straight joint "
        "motion between the first such pair, along which det(J) changes sign.",
        source=f"kinematics.chains.CATALOGUE['puma-like-offset'] ({CATALOGUE['puma-like-offset'].source})"),
)

#: Every scenario name, design rows first.
NAMES: tuple[str, ...] = tuple(r.name for r in SCENARIOS)


def scenario(name: str) -> Scenario:
    """The row called ``name`` (ValueError naming the known ones otherwise)."""
    for row in SCENARIOS:
        if row.name == name:
            return row
    raise ValueError(f"unknown scenario {name!r}; known: {', '.join(NAMES)}")


#: The seed of a run without --seed.
DEFAULT_SEED = 0


def run_name(name: str, overrides: Sequence[tuple[str, object]]) -> str:
    """The name of a run's recording and figure: ``name`` plus ``-KEY_VALUE`` per override given (in order),
    e.g. ``domain2_posture_change-d4_1.8``; ``name`` itself without overrides. Values are written with
    ``%g`` (numbers) or as the file's stem (a --chain document), characters other than letters, digits,
    ``.``, ``_`` and ``-`` replaced by ``_``."""
    parts = [name]
    for key, value in overrides:
        text = format(value, "g") if isinstance(value, (int, float)) else Path(str(value)).stem
        parts.append(f"{key}_" + "".join(c if c.isalnum() or c in "._-" else "_" for c in text))
    return "-".join(parts)

"""The manipulator a scenario is about: the seed's ``Design`` or any 3R chain, in one vocabulary.

A :class:`Subject` bundles what the two kinds of scenario (:mod:`scenarios.core`)
need of a manipulator: the ``system`` the planning stack takes (a Design, or an
``MDHChain | DHChain | POEChain``: every planning function accepts both), its
drawable :class:`scenarios.bodies.Body`, the regions of its half cross-section by
IK count, every IK solution of a point, the planner that makes a posture change,
and a phrase naming it in the text panel. :func:`design_subject` uses the closed
forms of :mod:`kinematics` and :func:`planning.posture.posture_change` (what the
design scenarios always did), :func:`chain_subject` :mod:`kinematics.chains` and
:func:`planning.chain_posture_change`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from kinematics import Design, inverse_kinematics

from .analysis import RegionGrid, ik_count_grid
from .bodies import Body, chain_body, design_body
from .chain_analysis import chain_ik_count_grid, chain_solutions

__all__ = ["Subject", "chain_subject", "design_subject"]


@dataclass(frozen=True)
class Subject:
    """A manipulator as the scenarios see it.

    system : what planning takes (Design or chain); body : its drawable geometry
    regions : IK counts over its half cross-section (the budget's grid)
    solve : point (3,) -> its distinct IK solutions (m, 3) rad
    plan : (point, objective, seed, time_limit, n_waypoints) -> a planning.posture.PostureChange-like result
    det_scale : the size of det(J) (length^3): the planner's margin is 1e-6 of it
    label : how the text names it ('design', 'chain')
    """

    system: object
    body: Body
    regions: RegionGrid
    solve: Callable[[np.ndarray], np.ndarray]
    plan: Callable[..., object]
    det_scale: float
    label: str


def design_subject(design: Design, grid: int) -> Subject:
    """The seed's design: closed-form IK, :func:`scenarios.analysis.ik_count_grid`, planning.posture."""
    from planning.posture import posture_change

    def solve(point):
        q = inverse_kinematics(design, point).q
        return q[~np.isnan(q[:, 0])]

    def plan(point, objective, seed, time_limit, n_waypoints):
        return posture_change(design, point, objective=objective, seed=seed, time_limit=time_limit,
                              n_waypoints=n_waypoints)

    return Subject(system=design, body=design_body(design), regions=ik_count_grid(design, grid), solve=solve,
                   plan=plan, det_scale=design.d4 * design.reach**2, label="design")


def chain_subject(chain: object, grid: int) -> Subject:
    """Any 3R chain: :func:`kinematics.chains.chain_inverse`, :func:`planning.chain_posture_change`."""
    from planning import chain_posture_change

    body = chain_body(chain)

    def plan(point, objective, seed, time_limit, n_waypoints):
        return chain_posture_change(chain, point, objective=objective, seed=seed, time_limit=time_limit,
                                    n_waypoints=n_waypoints)

    return Subject(system=chain, body=body, regions=chain_ik_count_grid(chain, body, grid),
                   solve=lambda point: chain_solutions(chain, point), plan=plan, det_scale=body.reach**3,
                   label="chain")

"""One manipulator abstraction: every 3R positioning manipulator the toolkit knows, behind one typed interface.

:class:`Manipulator` (a ``typing.Protocol``, runtime-checkable) is what a layer above kinematics asks of a
manipulator: forward kinematics, the Jacobian and det(J), det(J) as a trigonometric polynomial in (q2, q3)
(:class:`kinematics.chains.polynomials.DetPolynomial`), every IK solution (:class:`kinematics.inverse.IKSolutions`),
the singular set, cusps, nodes, aspects, the normalisation and a JSON description. Two implementations:

* :class:`OrthogonalManipulator` -- the seed's orthogonal design (:class:`kinematics.Design`), answering with its
  closed forms (kinematics.forward, .jacobian, .inverse, .singularities, .cusps, .nodes, .arrangement): the fast path;
* :class:`ChainManipulator` -- any 3R chain (:mod:`kinematics.chains`, MDH / DH / POE), answering from the chain's
  product of MDH matrices and its numeric analysis (kinematics.chains.analysis.analyse_chain).

The orthogonal design is exactly a chain (:func:`kinematics.chains.chain_from_design`, ``as_chain``), and both give
the same answers (``tests/kinematics/test_manipulator.py``). For r2 = 0 (no cusp by a theorem) the design's
singular set, nodes and aspects are those of its chain (exact theorem counts, kinematics.chains.analysis).

Room for what comes next (documented fields, used by the real-robot and tracking issues):

* ``name``, ``source`` -- a robot's name and where its parameters come from (empty strings when not given);
* ``limits`` -- per-joint limits (:class:`JointLimits`, rad), or None (every joint turns freely); read by
  :meth:`JointLimits.contains`, not applied by ``inverse`` (an IK solution outside them is still a solution);
  :func:`ik_within_limits` (:mod:`kinematics.manipulator.limits`) gives the solutions within them and how many were cut;
* ``base`` -- the pose (4 x 4 rigid transform) of the manipulator's base frame in the world frame. For a chain it is
  the chain's own ``base`` (MDH form); for the orthogonal design a field, identity when None. ``forward``,
  ``jacobian`` and ``inverse`` work in the world frame; the singular set, cusps, nodes and aspects are intrinsic
  ((rho, z) in the base frame's half cross-section), so the placement does not change them;
* the tool: a positioning 3R has no tool orientation; its operation point in frame 3 is ``tool_point``
  (the design's (d4, 0, 0), a chain's ``point``): a different tool point is a different manipulator;
* a task path (the tracking issue) is not part of a manipulator: it is a batch of points (m, 3) in the world
  frame, which ``inverse`` answers row by row (every solution of each point) and ``forward`` / ``jacobian``
  follow along a joint path (m, 3).

``as_dict`` of a manipulator without name, source and limits is exactly the description the CLI prints today
(``Design.as_dict()``, the chain document of kinematics.chains.documents).
"""

from ..design import Design
from .chain import ChainManipulator
from .limits import TOL_LIMITS, LimitedIK, ik_within_limits, into_limits, limits_from_pairs, limits_pairs
from .orthogonal import OrthogonalManipulator
from .protocol import DEFAULT_SINGULAR_SAMPLES, CuspPoint, JointLimits, Labels, Manipulator, NodePoint, SingularBranch

__all__ = ["Manipulator", "OrthogonalManipulator", "ChainManipulator", "Labels", "JointLimits", "SingularBranch", "CuspPoint",
           "NodePoint", "as_manipulator", "DEFAULT_SINGULAR_SAMPLES", "TOL_LIMITS", "LimitedIK", "ik_within_limits",
           "into_limits", "limits_from_pairs", "limits_pairs"]

def as_manipulator(system: object) -> Manipulator:
    """The manipulator of a :class:`kinematics.Design` or an MDH / DH / POE chain, or a Manipulator itself."""
    if isinstance(system, (OrthogonalManipulator, ChainManipulator)):
        return system
    if isinstance(system, Design):
        return OrthogonalManipulator(design=system)
    return ChainManipulator(chain=system)

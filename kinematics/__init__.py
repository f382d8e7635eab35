"""Kinematics of orthogonal 3R manipulators (Baili, Wenger, Chablat 2004)."""

from .design import PAPER_EXAMPLES, Design
from .errors import (
    CuspidalError,
    DegenerateDesignError,
    InvalidDesignError,
    InvalidInputError,
    UnreachablePointError,
)
from .forward import dh_transforms, forward_kinematics, half_section, joint_positions
from .inverse import IKSolutions, inverse_kinematics, solve_point
from .jacobian import det_eq1, det_gradient, det_jacobian, jacobian

__all__ = [
    "PAPER_EXAMPLES",
    "CuspidalError",
    "DegenerateDesignError",
    "Design",
    "IKSolutions",
    "InvalidDesignError",
    "InvalidInputError",
    "UnreachablePointError",
    "det_eq1",
    "det_gradient",
    "det_jacobian",
    "dh_transforms",
    "forward_kinematics",
    "half_section",
    "inverse_kinematics",
    "jacobian",
    "joint_positions",
    "solve_point",
]

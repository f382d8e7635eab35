"""The elementary transforms of the chain conventions: defined once in :mod:`kinematics.transforms` (shared with the
seed's closed forms, kinematics.forward) and importable from here."""

from ..transforms import axis_rotation, dh_transform, mdh_transform

__all__ = ["mdh_transform", "dh_transform", "axis_rotation"]

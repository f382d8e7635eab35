"""Is a chain in the seed's orthogonal family? One rule, with one stated tolerance, for every caller.

A chain is the seed's design (d2, d3, d4, r2) (Baili, Wenger, Chablat 2004; kinematics.Design) when its canonical
modified-DH form (:func:`kinematics.chains.to_mdh`: d2, d3 >= 0, r3 = 0, the point absorbing any offset along
axis 3) has alpha2 = -pi/2, alpha3 = pi/2 and the point at height 0 in frame 3, all to :data:`TOL_FAMILY` (rad for
the angles, relative to the chain's length scale for the offsets). d4 is the point's distance to axis 3 (a theta
offset of joint 3 only renames q3). So a ``--chains-csv`` column chain with r3 + r4 = 0 is in the family (the point
at height 0 above the common normal of axes 2 and 3), and its mirror image (alpha2 = pi/2, alpha3 = -pi/2) is not.

:func:`family_lengths` decides it for one chain, :func:`family_of_columns` for the column chains of a batch (the same
rule, asked only of the rows whose |cos alpha2| and |cos alpha3| are below :data:`TOL_ORTHOGONAL_AXES`: the canonical
form keeps |cos alpha|, so the other rows cannot be in the family), and :func:`in_seed_family` is its mask.
"""

from __future__ import annotations

import math

import numpy as np

from .conversions import to_mdh
from .description import MDHChain
from .documents import column_chain
from .units import power_of_two_units

__all__ = ["TOL_FAMILY", "TOL_ORTHOGONAL_AXES", "family_lengths", "family_of_columns", "in_seed_family"]

#: A chain is in the seed's orthogonal family when its angles and offsets are within this (rad, relative length).
TOL_FAMILY = 1e-12
#: |cos alpha2|, |cos alpha3| above this: a column chain is not in the family (family_lengths is not asked).
TOL_ORTHOGONAL_AXES = 1e-6
#: Indices of the length columns in kinematics.chains.documents.CHAIN_COLUMNS.
LENGTH_COLUMNS = [1, 2, 4, 5, 6, 7]


def family_lengths(chain: object, unit: float = 1.0) -> tuple[float, float, float, float] | None:
    """(d2, d3, d4, r2) in ``unit`` of the seed's design when ``chain`` (lengths in ``unit``) is in its family, else
    None (module docstring: the canonical MDH form, to TOL_FAMILY)."""
    c = chain if _canonical_family_mdh(chain) else to_mdh(chain)
    scale = max(c.length_scale, np.finfo(float).tiny)
    x, y, z = c.point
    if (abs(c.alpha[1] + np.pi / 2) <= TOL_FAMILY and abs(c.alpha[2] - np.pi / 2) <= TOL_FAMILY
            and abs(c.r[2]) <= TOL_FAMILY * scale and abs(z) <= TOL_FAMILY * scale):
        return float(c.d[1]) * unit, float(c.d[2]) * unit, float(math.hypot(x, y)) * unit, float(c.r[1]) * unit
    return None


def _canonical_family_mdh(chain: object) -> bool:
    """``chain`` is an MDHChain already in the canonical form of the family (joint 1 on the base z axis, d2, d3 > 0,
    r3 = 0, no theta offsets): its lengths are read as given, not through a conversion that rounds them relative
    to the largest one (d3 = 2 next to d2 = 1e20 would become 0)."""
    return (isinstance(chain, MDHChain) and chain.alpha[0] == 0 and chain.d[0] == 0 and chain.r[0] == 0
            and chain.d[1] > 0 and chain.d[2] > 0 and chain.r[2] == 0 and not np.any(chain.theta_offset))


def family_of_columns(values: object) -> list[tuple[float, float, float, float] | None]:
    """:func:`family_lengths` of each column chain (rows of ``values`` (n, 8), CHAIN_COLUMNS order, one length unit),
    each decided in its power-of-two unit (kinematics.chains.units, the unit its counts are computed in), lengths
    returned in the rows' unit. The rows must be valid chains (finite, lengths below 2**1023)."""
    v = np.asarray(values, dtype=float).reshape(-1, 8)
    units = power_of_two_units(np.max(np.abs(v[:, LENGTH_COLUMNS]), axis=1, initial=0.0))
    scaled = v.copy()
    scaled[:, LENGTH_COLUMNS] /= units[:, None]
    orthogonal = np.all(np.abs(np.cos(scaled[:, [0, 3]])) <= TOL_ORTHOGONAL_AXES, axis=1)
    return [family_lengths(column_chain(scaled[i]), float(units[i])) if orthogonal[i] else None
            for i in range(v.shape[0])]


def in_seed_family(alpha2, d2, r2, alpha3, d3, r3, d4, r4) -> np.ndarray:
    """Which column chains (arrays of one shape, radians and one length unit) are in the seed's family, a bool array
    of that shape (:func:`family_of_columns` is not None)."""
    cols = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (alpha2, d2, r2, alpha3, d3, r3, d4, r4)))
    flat = np.stack([c.ravel() for c in cols], axis=-1)
    return np.array([f is not None for f in family_of_columns(flat)], dtype=bool).reshape(cols[0].shape)

"""Example chains from the literature, each with what its authors state (data only).

``statement`` quotes or paraphrases the cited source; ``None`` where the project only
measures (docs/validation.md sets the statements beside the measurements). The industrial
arms (``industrial=True``) come from kinematics.chains.published, each in every convention
its sources give (``forms``); their statement is the general theorem for parallel axes 2
and 3 (``theorem=True``): no robot-model library states cuspidality.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..design import PAPER_EXAMPLES
from .conversions import chain_from_design, to_mdh
from .description import Chain, DHChain, MDHChain, POEChain
from .arm_limits import ARM_LIMITS, NO_LIMITS_FOUND, form_limits
from .published import PUBLISHED_FORMS

__all__ = ["CatalogueEntry", "CATALOGUE", "PARALLEL_23_THEOREM"]

_SEED = "Baili, Wenger, Chablat 2004, Sec. II and Fig. 2"
_ACHLLLE = "github Achllle/cuspidal, src/cuspidal/arm_ik.py, commit 394c360b614e1ed26e6caf5172cd51b790772ec2"
_ELIAS_WEN = ("github rpiRobotics/cuspidal-path-planning (Wen's group, with Elias's diagrams package), "
              "+cuspidal_3R/get_kin.m, commit 0488a42cfc2e2d468b3d4131e15c359274920fe6 (the same kin in "
              "cupsidal_3R/define_cuspidal_3R.m, commit a318696cf5587ae52232943cb18f70d852a844ca)")

_ACCURACY_MAKER = ("github accuracy-maker/redundent_cuspidal_robots, 3R/non_cuspidal/dh_params.py, "
                   "commit cd7069b5d7bd594918894d799f3673e4259d9b03")


def _achllle(a1: float, d2: float, a2: float, a3: float) -> MDHChain:
    """The standard-DH chain of arm_ik.py's ``OrthoManip3RKinematics`` subclasses: alpha = (-90, 90, 0) deg,
    d1 = d3 = 0, the operation point at the origin of frame 3 (its ``end_effector_pose``)."""
    return to_mdh(DHChain(a=[a1, a2, a3], alpha=[-np.pi / 2, np.pi / 2, 0.0], d=[0.0, d2, 0.0], point=[0.0, 0.0, 0.0]))


def _elias_wen() -> MDHChain:
    """IK-Geo's kin of get_kin.m: H = [ez ey ez], P = [0, d2 ex, r2 ey + d3 ex, r3 ez + d4 ex] with
    d2 = 1, d3 = 2, d4 = 1.5, r2 = 1, r3 = 0 (IK-Geo's columns are the rows here)."""
    ex, ey, ez = np.eye(3)
    return to_mdh(POEChain(H=[ez, ey, ez], P=[np.zeros(3), 1.0 * ex, 1.0 * ey + 2.0 * ex, 0.0 * ez + 1.5 * ex]))


@dataclass(frozen=True)
class CatalogueEntry:
    """name, chain, source (citation), statement (the source's claim, or None), cuspidal (the claim as a bool or None).

    forms : (convention, chain, source) triples: the chain as each source gives it, built by that convention's
        class (kinematics.chains.published), never converted from another form; empty for the entries given
        in one form only (then :meth:`conventions` is ``{"mdh": chain}``)
    theorem : the statement is a general theorem applied to the chain (axes 2 and 3 parallel), not a claim the
        source makes about this chain
    industrial : an industrial arm's positioning chain (joints 1-3 and the wrist centre)
    limits_source : an industrial arm's joint limits as its source writes them (kinematics.chains.arm_limits:
        the source, its form and the values as written), or why it has none; None for the other entries
    limits : (convention, ``[[lo, hi] x 3]`` rad or None) per form: the source's limits in that form's joint
        values (:func:`kinematics.chains.arm_limits.form_limits`); empty where the entry has no source of limits
    """

    name: str
    chain: MDHChain
    source: str
    statement: str | None
    cuspidal: bool | None
    forms: tuple[tuple[str, Chain, str], ...] = ()
    theorem: bool = False
    industrial: bool = False
    limits_source: str | None = None
    limits: tuple[tuple[str, tuple | None], ...] = ()

    def limits_in(self, convention: str) -> list | None:
        """The entry's joint limits ``[[lo, hi] x 3]`` (rad) in the joint values of form ``convention``, None
        where it has none."""
        pairs = dict(self.limits).get(convention)
        return None if pairs is None else [list(p) for p in pairs]

    def conventions(self) -> dict[str, Chain]:
        """Convention label -> the chain in that convention (module docstring of kinematics.chains.published)."""
        return {label: chain for label, chain, _ in self.forms} if self.forms else {"mdh": self.chain}


CATALOGUE: dict[str, CatalogueEntry] = {
    "seed-fig2a": CatalogueEntry(
        "seed-fig2a", chain_from_design(PAPER_EXAMPLES["fig2a"]), _SEED,
        "d3 = 2, d4 = 1.5, r2 = 1 (d2 = 1): the internal boundary WS1 has four cusp points; one region with "
        "two IKS and one with four", True),
    "seed-fig2b": CatalogueEntry(
        "seed-fig2b", chain_from_design(PAPER_EXAMPLES["fig2b"]), "Baili, Wenger, Chablat 2004, Sec. III and Fig. 2b",
        "d3 = 3, d4 = 4, r2 = 3: case 3, two cusps on the internal boundary ('a fish with one tail')", True),
    "puma-like-offset": CatalogueEntry(
        "puma-like-offset",
        # a vertical joint followed by two parallel joints (alpha3 = 0), with a shoulder offset d2 so that
        # axes 1 and 2 neither meet nor are parallel; the point on the forearm, off axis 3
        MDHChain(alpha=[0.0, -np.pi / 2, 0.0], d=[0.0, 0.2, 1.0], r=[0.0, 0.15, 0.0], point=[0.8, 0.0, 0.1]),
        "Baili, Wenger, Chablat 2004, Sec. I",
        "a vertical revolute joint followed by two parallel joints, like the Puma: always noncuspidal, "
        "four IKS for all points of the workspace", False),
    "orthogonal-twist-80": CatalogueEntry(
        "orthogonal-twist-80",
        MDHChain(alpha=[0.0, -np.pi / 2, np.deg2rad(80.0)], d=[0.0, 1.0, 2.0], r=[0.0, 1.0, 0.0], point=[1.5, 0.0, 0.0]),
        "this project (seed-fig2a with alpha3 = 80 deg)", None, None),
    "achllle-noncuspidal1": CatalogueEntry(
        "achllle-noncuspidal1", _achllle(a1=1.0, d2=0.7, a2=1.5, a3=0.1), _ACHLLLE,
        "class NonCuspidal1: a1 = 1, d2 = 0.7, a2 = 1.5, a3 = 0.1 (standard DH, alpha = -90, 90, 0 deg) is named "
        "noncuspidal", False),
    "achllle-noncuspidal2": CatalogueEntry(
        "achllle-noncuspidal2", _achllle(a1=1.2, d2=0.01, a2=1.0, a3=0.6), _ACHLLLE,
        "class NonCuspidal2: a1 = 1.2, d2 = 0.01, a2 = 1, a3 = 0.6 (standard DH, alpha = -90, 90, 0 deg) is named "
        "noncuspidal", False),
    "elias-wen-cuspidal-3r": CatalogueEntry(
        "elias-wen-cuspidal-3r", _elias_wen(), _ELIAS_WEN,
        "package +cuspidal_3R / function define_cuspidal_3R: the POE chain H = [ez ey ez], d2 = 1, d3 = 2, "
        "d4 = 1.5, r2 = 1, r3 = 0 is their cuspidal 3R example (seed Fig. 2a's parameters)", True),
    "accuracy-maker-noncuspidal-3r": CatalogueEntry(
        "accuracy-maker-noncuspidal-3r",
        # roboticstoolbox RevoluteDH links a = 1, alpha = 90, 90, 0 deg, d = 0; the point is the origin of frame 3.
        # Non-generic: the IK polynomial has degree 1 in theta3 and vanishes identically at (rho, z) = (1, 0)
        to_mdh(DHChain(a=[1.0, 1.0, 1.0], alpha=[np.pi / 2, np.pi / 2, 0.0], d=[0.0, 0.0, 0.0], point=[0.0, 0.0, 0.0])),
        _ACCURACY_MAKER,
        "the folder name 3R/non_cuspidal (the robot is named '3R Orthogonal-Axis Robot'): noncuspidal", False),
}


#: The general theorem behind the industrial arms' statements (kinematics.chains.structure, axes_23_parallel).
PARALLEL_23_THEOREM = (
    "axes 2 and 3 parallel: noncuspidal, by the general theorem (the point moves as a planar 2R arm at a fixed "
    "height along axis 2, the IK is a quadratic in theta1 times a quadratic in the elbow angle: no triple root, "
    "no cusp); Baili, Wenger, Chablat 2004, Sec. I: 'a vertical revolute joint followed by two parallel joints, "
    "like the Puma: always noncuspidal, four IKS for all points of the workspace'. The source gives the "
    "geometry only")


def _published_entry(name: str, title: str, forms: dict[str, tuple]) -> CatalogueEntry:
    """An industrial arm of kinematics.chains.published: ``chain`` is its first MDH form (no conversion)."""
    chain = next(c for c, _ in forms.values() if isinstance(c, MDHChain))
    sources = "; ".join(f"{label}: {src}" for label, (_, src) in forms.items())
    lim = ARM_LIMITS.get(name)
    if lim is None:
        limits_source, limits = NO_LIMITS_FOUND[name], ()
    else:
        limits_source = f"{lim.source} ({lim.form} joint values, {lim.unit}): {lim.written}"
        limits = tuple((label, tuple(tuple(p) for p in form_limits(name, label))) for label in forms)
    return CatalogueEntry(name, chain, sources, f"{title}: {PARALLEL_23_THEOREM}", False,
                          forms=tuple((label, c, src) for label, (c, src) in forms.items()), theorem=True,
                          industrial=True, limits_source=limits_source, limits=limits)


CATALOGUE.update({name: _published_entry(name, title, forms) for name, (title, forms) in PUBLISHED_FORMS.items()})

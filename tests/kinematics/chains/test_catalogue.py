"""The literature entries of kinematics.chains.CATALOGUE: the parameters read as their sources give them,
and the sources' statements against the numeric verdict and the certified oracle.

Independent checks of each reading: the source's own forward kinematics (standard DH matrices, IK-Geo's
``fwdkin``) written out here, the determinant of the Jacobian printed in Achllle/cuspidal's arm_ik.py,
the seed's analytic classification (condition (7), kinematics.classification) and the seed's own
forward kinematics for the orthogonal chains.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy import cos, sin

from kinematics.chains import CATALOGUE, analyse_chain, chain_forward, chain_jacobian
from kinematics.classification import classify
from kinematics.design import Design
from kinematics.forward import forward_kinematics
from planning import cuspidality_oracle

#: FK of two descriptions of one chain agree to this, relative to the chain's length scale.
TOL_FK = 1e-12
#: det(J) against the source's closed form, relative to (length scale)^3.
TOL_DET = 1e-12

# the parameters as printed in the sources (Achllle/cuspidal arm_ik.py classes: standard DH a1, d2, a2, a3)
ACHLLLE = {"achllle-noncuspidal1": (1.0, 0.7, 1.5, 0.1), "achllle-noncuspidal2": (1.2, 0.01, 1.0, 0.6)}
STATED = ("achllle-noncuspidal1", "achllle-noncuspidal2", "elias-wen-cuspidal-3r")


def _configurations(n: int = 40, seed: int = 11) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (n, 3))


def _dh_matrix(a: float, alpha: float, d: float, theta: np.ndarray) -> np.ndarray:
    """Standard DH link transform Rot(z, theta) Trans(z, d) Trans(x, a) Rot(x, alpha), shape (n, 4, 4)."""
    ct, st, ca, sa = cos(theta), sin(theta), cos(alpha), sin(alpha)
    T = np.zeros(theta.shape + (4, 4))
    T[..., 0, :] = np.stack([ct, -st * ca, st * sa, a * ct], -1)
    T[..., 1, :] = np.stack([st, ct * ca, -ct * sa, a * st], -1)
    T[..., 2, 1], T[..., 2, 2], T[..., 2, 3], T[..., 3, 3] = sa, ca, d, 1.0
    return T


def _rot(h: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Rodrigues: rotation about the unit axis h by q, shape (n, 3, 3)."""
    K = np.array([[0.0, -h[2], h[1]], [h[2], 0.0, -h[0]], [-h[1], h[0], 0.0]])
    return np.eye(3) + sin(q)[:, None, None] * K + (1.0 - cos(q))[:, None, None] * (K @ K)


@pytest.mark.parametrize("name", sorted(ACHLLLE))
def test_achllle_entries_are_the_printed_dh_chains(name):
    a1, d2, a2, a3 = ACHLLLE[name]
    chain, q = CATALOGUE[name].chain, _configurations()
    T = (_dh_matrix(a1, -np.pi / 2, 0.0, q[:, 0]) @ _dh_matrix(a2, np.pi / 2, d2, q[:, 1])
         @ _dh_matrix(a3, 0.0, 0.0, q[:, 2]))
    L = chain.length_scale
    assert np.abs(chain_forward(chain, q) - T[:, :3, 3]).max() <= TOL_FK * L
    # arm_ik.py's determinant_jacobian: a3 (a2 + a3 cos t3) (a1 sin t3 - d2 cos t2 cos t3 + a2 cos t2 sin t3)
    t2, t3 = q[:, 1], q[:, 2]
    printed = a3 * (a2 + a3 * cos(t3)) * (a1 * sin(t3) - d2 * cos(t2) * cos(t3) + a2 * cos(t2) * sin(t3))
    assert np.abs(np.linalg.det(chain_jacobian(chain, q)) - printed).max() <= TOL_DET * L ** 3


@pytest.mark.parametrize("name", sorted(ACHLLLE))
def test_achllle_entries_are_noncuspidal_by_the_seed_condition(name):
    # the chains are the seed's orthogonal family: seed d2 = a1, r2 = DH d2, d3 = a2, d4 = a3
    a1, d2, a2, a3 = ACHLLLE[name]
    design = Design(d2=a1, d3=a2, d4=a3, r2=d2)
    c, a = classify(design), analyse_chain(CATALOGUE[name].chain)
    assert c.analytic_cuspidal is False and c.numeric_cuspidal is False
    assert (len(a.cusps), a.max_iks) == (len(c.cusps), c.max_iks) == (0, 2)
    q = _configurations()
    chain = CATALOGUE[name].chain
    assert np.abs(chain_forward(chain, q) - forward_kinematics(design, q)).max() <= TOL_FK * chain.length_scale


def test_elias_wen_entry_is_their_ik_geo_kin():
    # get_kin.m: H = [ez ey ez], P = [0, d2 ex, r2 ey + d3 ex, r3 ez + d4 ex], d2 = 1, d3 = 2, d4 = 1.5, r2 = 1, r3 = 0
    ex, ey, ez = np.eye(3)
    H, P = [ez, ey, ez], [np.zeros(3), ex, ey + 2.0 * ex, 1.5 * ex]
    chain, q = CATALOGUE["elias-wen-cuspidal-3r"].chain, _configurations()
    R1, R2, R3 = (_rot(H[j], q[:, j]) for j in range(3))
    # IK-Geo fwdkin: p = p01 + R1 (p12 + R2 (p23 + R3 p3T))
    p = P[0] + np.einsum("nij,nj->ni", R1, P[1] + np.einsum("nij,nj->ni", R2, P[2] + R3 @ P[3]))
    assert np.abs(chain_forward(chain, q) - p).max() <= TOL_FK * chain.length_scale
    # the parameters are seed Fig. 2a's: the seed's own FK
    seed = Design(d2=1.0, d3=2.0, d4=1.5, r2=1.0)
    assert np.abs(chain_forward(chain, q) - forward_kinematics(seed, q)).max() <= TOL_FK * chain.length_scale
    assert classify(seed).analytic_cuspidal is True


@pytest.mark.parametrize("name", STATED)
def test_stated_verdict_agrees_with_the_analysis_and_the_oracle(name):
    entry = CATALOGUE[name]
    a = analyse_chain(entry.chain)
    assert a.generic and a.cuspidal == entry.cuspidal
    result = cuspidality_oracle(entry.chain, seed=0)
    assert result.verdict == ("cuspidal" if entry.cuspidal else "noncuspidal")
    if entry.cuspidal:
        assert result.witness is not None and result.witness.certified

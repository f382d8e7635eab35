"""Seeded random chains for the chain tests (not a test module)."""

from __future__ import annotations

import numpy as np

from kinematics.chains import DHChain, MDHChain, POEChain


def random_mdh(rng: np.random.Generator, canonical: bool = False) -> MDHChain:
    """A random MDH chain; ``canonical``: d2, d3 > 0, r3 = 0, theta_offset3 = 0 (the form to_mdh returns)."""
    alpha = rng.uniform(-3.0, 3.0, 3)
    d = rng.uniform(0.2, 2.0, 3) * (1.0 if canonical else rng.choice([-1.0, 1.0], 3))
    r = rng.uniform(-1.0, 1.0, 3)
    off = rng.uniform(-3.0, 3.0, 3)
    if canonical:
        r[2], off[2] = 0.0, 0.0
    return MDHChain(alpha=alpha, d=d, r=r, theta_offset=off, point=rng.uniform(-1.0, 1.0, 3))


def random_dh(rng: np.random.Generator) -> DHChain:
    return DHChain(a=rng.uniform(-2.0, 2.0, 3), alpha=rng.uniform(-3.0, 3.0, 3), d=rng.uniform(-1.0, 1.0, 3),
                   theta_offset=rng.uniform(-3.0, 3.0, 3), point=rng.uniform(-1.0, 1.0, 3))


def random_poe(rng: np.random.Generator) -> POEChain:
    H = rng.normal(size=(3, 3))
    return POEChain(H=H / np.linalg.norm(H, axis=1, keepdims=True), P=rng.uniform(-1.0, 1.0, (4, 3)))


def wrapped(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi

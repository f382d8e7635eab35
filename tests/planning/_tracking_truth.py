"""Independent truth for the tracking tests (not a test module): dense closed-form IK branches and a dense check.

:func:`true_branches` follows every IK solution at p(0) through the closed-form IK of ``n`` samples
(nearest solution modulo 2 pi, no certificate, no continuation): a branch dies at the first sample
where no solution of the next sample lies within JUMP rad, or the nearest one has the other sign of
det J (the branch met det J = 0 and merged with its partner). :func:`dense_check` interpolates a
returned branch's nodes ``DENSITY`` times more finely and measures FK and det J there.
"""

from __future__ import annotations

import numpy as np

from kinematics.angles import wrap_angle
from planning.model import as_model

#: A joint step above this (rad) between consecutive dense samples is a jump to another branch.
JUMP = 0.25
#: The dense check evaluates this many points per returned segment.
DENSITY = 20


def true_branches(system, path, n: int = 20_000) -> list[tuple[float | None, np.ndarray]]:
    """(s where the branch dies or None, the branch's configuration at its last sample) per start."""
    model = as_model(system)
    s = np.linspace(0.0, 1.0, n)
    sol = model.inverse(path.point(s))
    Q = np.asarray(sol.q, dtype=float)
    det = np.where(np.all(np.isfinite(Q), axis=-1), model.det(np.nan_to_num(Q)), np.nan)
    d = np.linalg.norm(wrap_angle(Q[1:, None] - Q[:-1, :, None]), axis=-1)
    d = np.where(np.isnan(d), np.inf, d)
    succ = np.argmin(d, axis=-1)
    best = np.take_along_axis(d, succ[..., None], axis=-1)[..., 0]
    out = []
    for x0 in range(int(sol.count[0])):
        x, sign, dead = x0, np.sign(det[0, x0]), None
        for k in range(n - 1):
            y = succ[k, x]
            if not best[k, x] <= JUMP or np.sign(det[k + 1, y]) != sign:
                dead = float(s[k])
                break
            x = y
        out.append((dead, Q[k if dead is not None else n - 1, x]))
    return out


def dense_check(system, path, branch, tol_abs: float) -> tuple[float, bool]:
    """(max |FK(q(s)) - p(s)|, det J keeps the sign of det J(q0) strictly) on the branch's linear
    interpolation between its nodes, DENSITY points per segment."""
    model = as_model(system)
    s, q = np.asarray(branch.s), np.asarray(branch.q)
    t = np.linspace(0.0, 1.0, DENSITY, endpoint=False)
    sd = np.append((s[:-1, None] + t * np.diff(s)[:, None]).ravel(), s[-1])
    qd = np.stack([np.interp(sd, s, q[:, j]) for j in range(3)], axis=1)
    err = float(np.max(np.linalg.norm(model.forward(qd) - path.point(sd), axis=1)))
    det = model.det(qd)
    sign = np.sign(model.det(branch.q0[None])[0])
    return err, bool(sign != 0 and np.all(np.sign(det) == sign))

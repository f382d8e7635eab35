"""Placement of a task path: CasADi (planning.placement) against the anchor's derivative-free search.

    python benchmarks/bench_placement.py [--starts 8] [--samples 200] [--quick]

The anchor (Elias & Wen 2025, github rpiRobotics/cuspidal-path-planning, commit
3aa956738f667175312863323e74c2b060b9ec3e, ``+cuspidal_3R/optimize.m``, ``path_norm.m``,
``calculate_RMS.m``, ``+graph_path_planning/generate_path_graph.m``, ``quat_offset_path.m``,
``+example_toolpath/helix.m``) places its 3R example's toolpath, a helix of radius 0.4, height 1.2 and
5 turns sampled at N = 500 points, with ``fminsearch`` (Nelder-Mead, TolFun = TolX = 1e-3) over a pose
``(p, quat_XY)``: the path is ``R (p + p_k)`` with ``R = quat2rotm([quat_XY, 0])``, and the objective is
the shortest path through the graph of the IK solutions of consecutive samples (edges where
``|wrapToPi(dq)|^2 < 0.4 sqrt(3)``, weight ``|wrapToPi(dq)|^2``). Its RMS joint speed is
``sqrt(W (N - 1) / L^2)`` rad per unit length (calculate_RMS.m). The manipulator is the seed's Fig. 2a
design (d2 = 1, d3 = 2, d4 = 1.5, r2 = 1: the catalogue's ``elias-wen-cuspidal-3r``, the same chain).

Reproduced here in Python, from the anchor's two initial poses (initial_poses.m); the objective at the
initial and at the anchor's published optimum (optimized_poses.m) is checked against the objective
values of its recorded histories (opt_history_3R_A/B.mat: 0.21512545 -> 0.04792089 and
0.10334456 -> 0.03164983). Then ``planning.placement.optimize_placement`` (objective 'speed', with the
swing rotation) from the same initial placement; both results are re-certified by the tracker and
their RMS joint speed measured in the anchor's units on the certified branch (rad per unit length,
the same discrete formula at N = 500). Printed: RMS reached, certified or not, wall time.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from kinematics import Design  # noqa: E402
from planning.model import as_model  # noqa: E402
from planning.placement import PlacementOptions, optimize_placement  # noqa: E402
from planning.task_paths import helix_path  # noqa: E402
from planning.tracking import TrackOptions, track_path  # noqa: E402

DESIGN = Design(d3=2.0, d4=1.5, r2=1.0)
N = 500
RADIUS, HEIGHT, TURNS = 0.4, 1.2, 5
#: initial_poses.m and optimized_poses.m: (p, quat_XY)
POSES = {
    "A": (np.array([1.4372, 0.9978, 0.2426, -0.6268, -0.4044, 0.6660]),
          np.array([-0.36222432796233872, 0.13234516244062583, 1.6222193194229375, -0.39420822804408417,
                    -0.37212355943958697, 0.11925085846163549]), (0.21512545, 0.04792089)),
    "B": (np.array([-2.1188, 1.0499, -1.5865, 0.2365, 0.4065, -0.8825]),
          np.array([-0.32234165156745753, -0.07601136758157240, -4.5915868235449970, 0.40820120576306440,
                    0.39483359444095412, 0.10141795134374379]), (0.10334456, 0.03164983)),
}
#: generate_path_graph.m's default threshold for 3 joints
THRESHOLD = 0.4 * np.sqrt(3.0)


def helix_points(n: int = N) -> np.ndarray:
    lam = np.linspace(0.0, 1.0, n)
    a = 2 * np.pi * TURNS * lam
    return np.stack([RADIUS * np.cos(a), RADIUS * np.sin(a), HEIGHT * lam], axis=1)


def quat2rotm(q) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def anchor_placement(pose) -> tuple[np.ndarray, np.ndarray]:
    """(R, o) of a pose: the placed path R (p + p_k) = R p_k + o (quat_offset_path.m)."""
    R = quat2rotm([pose[3], pose[4], pose[5], 0.0])
    return R, R @ pose[:3]


def path_norm(pose, model, P0: np.ndarray) -> float:
    """The anchor's objective W (shortest path through the layered IK graph; inf if none)."""
    R, o = anchor_placement(pose)
    sol = model.inverse(P0 @ R.T + o)
    cnt = sol.count.astype(int)
    valid = np.arange(sol.q.shape[1])[None, :] < cnt[:, None]
    dist = np.where(valid[0], 0.0, np.inf)
    for k in range(len(P0) - 1):
        d = np.angle(np.exp(1j * (sol.q[k + 1][None, :, :] - sol.q[k][:, None, :])))
        w = np.sum(d**2, axis=2)
        w = np.where(valid[k][:, None] & valid[k + 1][None, :] & (w < THRESHOLD), w, np.inf)
        dist = np.min(dist[:, None] + w, axis=0)
    return float(np.min(dist))


def rms_from_w(w: float, length: float, n: int = N) -> float:
    """calculate_RMS.m: sqrt(W / (L / (N - 1)) / L)."""
    return float(np.sqrt(w * (n - 1) / length**2))


def certified_rms(model, path, length: float) -> tuple[float | None, bool]:
    """The best certified branch of ``path``: RMS in the anchor's units (its q at N samples), certified."""
    tr = track_path(model, path, TrackOptions(samples=1000, metric="rms_speed"))
    best = None
    for b in tr.starts:
        if b.feasible and b.certified:
            s = np.linspace(0.0, 1.0, N)
            q = np.stack([np.interp(s, b.s, b.q[:, j]) for j in range(3)], axis=1)
            v = rms_from_w(float(np.sum(np.diff(q, axis=0) ** 2)), length)
            best = v if best is None or v < best else best
    return best, best is not None


def run_anchor(model, P0, pose0):
    from scipy.optimize import minimize

    t = time.perf_counter()
    res = minimize(path_norm, pose0, args=(model, P0), method="Nelder-Mead",
                   options={"xatol": 1e-3, "fatol": 1e-3, "maxiter": 1200, "maxfev": 1200})
    return res, time.perf_counter() - t


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--starts", type=int, default=8)
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--quick", action="store_true", help="skip the anchor's Nelder-Mead runs")
    args = ap.parse_args(argv)
    model = as_model(DESIGN)
    P0 = helix_points()
    base = helix_path([0.0, 0.0, 0.0], [RADIUS, 0.0, 0.0], [0.0, 0.0, 1.0], 2 * np.pi * TURNS, HEIGHT / TURNS)
    length = float(np.sum(np.linalg.norm(np.diff(P0, axis=0), axis=1)))
    status = 0
    for name, (pose0, pose_pub, (w0_pub, w1_pub)) in POSES.items():
        w0, w1 = path_norm(pose0, model, P0), path_norm(pose_pub, model, P0)
        ok = abs(w0 - w0_pub) < 1e-7 and abs(w1 - w1_pub) < 1e-7
        status |= 0 if ok else 1
        print(f"pose {name}: anchor objective W at its initial pose {w0:.8f} (recorded {w0_pub}), at its published "
              f"optimum {w1:.8f} (recorded {w1_pub}) -> RMS {rms_from_w(w0, length):.4f} -> "
              f"{rms_from_w(w1, length):.4f} rad/unit {'reproduced' if ok else 'DIFFERS'}")
        R0, o0 = anchor_placement(pose0)
        start = base.transformed(R0, o0)
        pub = certified_rms(model, base.transformed(*anchor_placement(pose_pub)), length)
        print(f"  anchor's published optimum re-certified: RMS {pub[0]} certified {pub[1]}")
        if not args.quick:
            res, t = run_anchor(model, P0, pose0)
            cert = certified_rms(model, base.transformed(*anchor_placement(res.x)), length)
            print(f"  anchor Nelder-Mead (Python): W {res.fun:.6f} RMS {rms_from_w(res.fun, length):.4f} after "
                  f"{res.nit} iterations, {res.nfev} evaluations, {t:.1f} s; re-certified RMS {cert[0]} "
                  f"certified {cert[1]}")
        for starts in (1, args.starts):
            t = time.perf_counter()
            r = optimize_placement(model, start, PlacementOptions(objective="speed", rotation=True, starts=starts,
                                                                  samples=args.samples))
            t = time.perf_counter() - t
            mine = certified_rms(model, start.transformed(r.rotation, r.offset), length) if r.success else (None, False)
            print(f"  CasADi placement, {starts} start(s): success {r.success}, tracker rms_speed {r.before} -> "
                  f"{r.after}, RMS (anchor units) {mine[0]} certified {mine[1]}, {r.solves} solves, IPOPT "
                  f"{r.ipopt_time:.2f} s, wall {t:.2f} s")
    return status


if __name__ == "__main__":
    sys.exit(main())

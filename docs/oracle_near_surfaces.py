"""The cuspidality oracle on designs very close to the separating surfaces.

For each band (a surface, a side, a range of relative distances
|d4 - C| / C, log-uniform), ``--per-band`` seeded designs with d2 = 1,
r2 in (0.05, 3) and d3 in the range where the surface exists; the oracle's
verdict (default budget, seed 0) against condition (7) (``kinematics.surfaces``).
Prints one line per design with ``--verbose`` and a table per band: verdicts,
wrong verdicts, the smallest distance between two cusps (half-section, d2
units) and the oracle time; then each inconclusive design. Exit status 1 if any verdict is wrong
(inconclusive is not wrong: it is the oracle saying it could not decide).

    python docs/oracle_near_surfaces.py [--seed 7] [--per-band 12] [--d4-max 6] [--bands 0,9] [--verbose]

The numbers are quoted in ``docs/validation.md`` (the oracle near the surfaces).
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import sys
import time

import numpy as np

from kinematics import Design
from kinematics.surfaces import analytic_domain, condition7, surfaces
from planning.oracle import cuspidality_oracle

#: (surface, side, smallest and largest relative distance, d3 range where the surface exists)
BANDS = (
    ("C1", +1, 1e-5, 1e-3, (0.05, 5.0)),
    ("C1", +1, 1e-7, 1e-5, (0.05, 5.0)),
    ("C1", -1, 1e-6, 1e-4, (0.05, 5.0)),
    ("C2", +1, 1e-5, 1e-3, (0.05, 5.0)),
    ("C2", -1, 1e-5, 1e-3, (0.05, 5.0)),
    ("C3", +1, 1e-5, 1e-3, (1.05, 5.0)),
    ("C3", -1, 1e-5, 1e-3, (1.05, 5.0)),
    ("C4", +1, 1e-6, 1e-4, (0.05, 0.95)),
    ("C4", -1, 1e-6, 1e-4, (0.05, 0.95)),
    ("C4", -1, 1e-5, 1e-2, (0.9, 0.999)),  # d3 near d2: C4 large, the cusps beside the singular line
)


def band_designs(rng: np.random.Generator, surface: str, side: int, lo: float, hi: float,
                 d3_range: tuple[float, float], n: int, d4_max: float = 6.0) -> list[tuple[Design, float]]:
    """n designs at relative distance in [lo, hi] on ``side`` of ``surface`` (d4 in (0.05, d4_max), a domain)."""
    out: list[tuple[Design, float]] = []
    while len(out) < n:
        d3, r2 = rng.uniform(*d3_range), rng.uniform(0.05, 3.0)
        rel = 10 ** rng.uniform(np.log10(lo), np.log10(hi))
        d4 = float(surfaces(1.0, d3, r2)[surface]) * (1 + side * rel)
        if 0.05 < d4 < d4_max and int(analytic_domain(1.0, d3, d4, r2)[0]) > 0:
            out.append((Design(d3=d3, d4=d4, r2=r2), rel))
    return out


def _min_cusp_distance(points: list[list[float]]) -> float:
    if len(points) < 2:
        return float("nan")
    return min(float(np.hypot(a[0] - b[0], a[1] - b[1])) for a, b in itertools.combinations(points, 2))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=7, help="seed of the design sample (default 7)")
    ap.add_argument("--per-band", type=int, default=12, help="designs per band (default 12)")
    ap.add_argument("--verbose", action="store_true", help="one line per design")
    ap.add_argument("--d4-max", type=float, default=6.0, help="largest d4 of a design (default 6, the sweep's range)")
    ap.add_argument("--bands", default=None, help="comma-separated band indices to run (default: all)")
    args = ap.parse_args(argv)
    if args.per_band < 1 or args.seed < 0 or not args.d4_max > 0.05:
        ap.error("--per-band must be >= 1, --seed >= 0 and --d4-max > 0.05")
    try:
        chosen = set(range(len(BANDS))) if args.bands is None else {int(b) for b in args.bands.split(",")}
    except ValueError:
        ap.error(f"--bands must be comma-separated integers, got {args.bands!r}")
    if not chosen <= set(range(len(BANDS))):
        ap.error(f"--bands must be indices in 0..{len(BANDS) - 1}")
    rng = np.random.default_rng(args.seed)
    header = (f"{'band':<5} {'rel. distance':<15} {'n':>3} {'cusp.':>5} {'noncusp.':>8} {'inconcl.':>8} "
              f"{'wrong':>5} {'min cusp gap':>12} {'median s':>8} {'max s':>6}")
    rows, wrong_total, undecided = [], 0, []
    for index, (surface, side, lo, hi, d3_range) in enumerate(BANDS):
        designs = band_designs(rng, surface, side, lo, hi, d3_range, args.per_band, args.d4_max)
        if index not in chosen:
            continue  # drawn anyway, so that a band's designs do not depend on the bands chosen
        verdicts, times, gaps, wrong = [], [], [], 0
        for design, rel in designs:
            t = time.perf_counter()
            r = cuspidality_oracle(design, seed=0)
            times.append(time.perf_counter() - t)
            truth = bool(condition7(design.d2, design.d3, design.d4, design.r2))
            bad = r.verdict != "inconclusive" and (r.verdict == "cuspidal") != truth
            wrong += bad
            verdicts.append(r.verdict)
            gaps.append(_min_cusp_distance(r.evidence["cusp_points"]))
            line = (f"{surface}{'+' if side > 0 else '-'} rel={rel:.2e} {design!r} cusp gap={gaps[-1]:.1e}: "
                    f"cuspidal={truth} -> {r.verdict}{' WRONG' if bad else ''} ({times[-1]:.2f} s)")
            if r.verdict == "inconclusive":
                undecided.append(line)
            if args.verbose:
                print(line, flush=True)
        finite = [g for g in gaps if np.isfinite(g)]
        rows.append(f"{surface + ('+' if side > 0 else '-'):<5} {f'{lo:.0e}..{hi:.0e}':<15} {len(verdicts):>3} "
                    f"{verdicts.count('cuspidal'):>5} {verdicts.count('noncuspidal'):>8} "
                    f"{verdicts.count('inconclusive'):>8} {wrong:>5} "
                    f"{(f'{min(finite):.1e}' if finite else '-'):>12} {statistics.median(times):>8.2f} "
                    f"{max(times):>6.2f}")
        wrong_total += wrong
    print(header)
    print("\n".join(rows))
    print(f"wrong verdicts: {wrong_total}; inconclusive: {len(undecided)}")
    for line in undecided:
        print("  inconclusive:", line)
    return 1 if wrong_total else 0


if __name__ == "__main__":
    sys.exit(main())

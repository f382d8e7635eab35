"""The seeded inputs of the golden comparison: design and chain CSV texts (with edge rows).

Every input is drawn by a ``numpy.random.Generator`` with a fixed seed; the edge rows that sit
exactly on a surface take the surface's d4 from :mod:`kinematics.surfaces` /
:mod:`kinematics.topology` of the code that writes the golden data. The texts are stored with
the golden outputs (``compare.py --write``), so a check never re-derives its inputs from the code
under test. Numbers are written with ``repr`` (they read back to the same float).

Rows of a CSV map one to one onto the JSON lines of the command (a bad row gives an error line,
no row is blank), so the first k rows of an input give the first k lines of its output: the
``--quick`` subset.
"""

from __future__ import annotations

import math

import numpy as np

#: Seeds of the drawn inputs (one per input, so changing one input leaves the others alone).
SEED_DESIGNS, SEED_CHAINS, SEED_CHAINS_DEG, SEED_ORACLE_DESIGNS, SEED_ORACLE_CHAINS = 16001, 16002, 16003, 16004, 16005
DESIGN_HEADER = "d2,d3,d4,r2"
CHAIN_COLUMNS = ("alpha2", "d2", "r2", "alpha3", "d3", "r3", "d4", "r4")
#: Relative offsets from a surface: inside and outside kinematics.surfaces.TOL_ON_SURFACE (1e-9), and the
#: bands of TOL_NODES_NEAR_C1 (1e-6) and TOL_TREE_NEAR_C1 (1e-2).
SURFACE_OFFSETS = (0.0, 0.5e-9, -0.5e-9, 2e-9, -2e-9, 1e-7, -1e-7, 5e-3)


def _fmt(x: float) -> str:
    return repr(float(x))


def _row(values) -> str:
    return ",".join(v if isinstance(v, str) else _fmt(v) for v in values)


def _with_edges(rows: list[str], edges: list[str], first_block: int, first_stride: int) -> list[str]:
    """``rows`` with the edge rows inserted: the first half every ``first_stride`` rows from row 3 (so the
    quick prefix of ``first_block`` rows holds them), the rest spread evenly over the remaining rows."""
    head, tail = edges[: len(edges) // 2], edges[len(edges) // 2:]
    out = list(rows)
    for i, e in enumerate(head):
        out.insert(min(3 + first_stride * i, first_block - 1), e)
    gap = max(1, (len(out) - first_block) // (len(tail) + 1))
    for i, e in enumerate(tail):
        out.insert(first_block + gap * (i + 1) + i, e)
    return out


def _domain_designs(rng: np.random.Generator, n: int) -> list[tuple[float, ...]]:
    """n designs (d2 = 1) with d4 inside a chosen analytic domain 1..5, as benchmarks/bench_planning.py draws them."""
    from kinematics.surfaces import c1, c2, c3, c4  # deferred: only --write draws inputs (the check reads them)

    out: list[tuple[float, ...]] = []
    while len(out) < n:
        domain = int(rng.integers(1, 6))
        d3 = rng.uniform(1.1, 4.0) if domain == 4 else rng.uniform(0.15, 0.9 if domain == 5 else 4.0)
        r2 = rng.uniform(0.1, 3.0) * rng.choice([-1.0, 1.0])
        C1, C2, C3, C4 = (float(f(1.0, d3, r2)) for f in (c1, c2, c3, c4))
        lo, hi = {1: (0.0, C1), 2: (C1, C2), 3: (C2, C3 if d3 > 1 else C4), 4: (C3, 3 * C3), 5: (C4, 3 * C4)}[domain]
        if np.isfinite(lo) and np.isfinite(hi) and hi > 1.02 * lo:
            out.append((1.0, d3, lo + rng.uniform(0.05, 0.95) * (hi - lo), r2))
    return out


def _surface_designs() -> list[tuple[float, ...]]:
    """Designs on C1..C4 and on the node transition surfaces, and at SURFACE_OFFSETS from them."""
    from kinematics.surfaces import surfaces  # deferred: only --write draws inputs (the check reads them)
    from kinematics.topology import topology_surfaces

    out = []
    for d2, d3, r2 in ((1.0, 2.0, 1.0), (2.5, 1.25, -0.75), (0.5, 0.3, 0.6)):
        named = {**surfaces(d2, d3, r2), **topology_surfaces(d2, d3, r2)}
        for name in sorted(named):
            s = float(np.asarray(named[name]).reshape(-1)[0])
            if math.isfinite(s):
                offsets = SURFACE_OFFSETS if name == "C1" else (0.0, 0.5e-9, -2e-9)
                out += [(d2, d3, s * (1.0 + off), r2) for off in offsets]
    return out


#: Rows the design CSV must refuse (one error line each) or that sit on a degenerate edge.
BAD_DESIGN_ROWS = ("1,abc,1,1", "1,-2,1.5,1", "1,2,0,1", "1,2,,1", "1,2,1.5,1,5", "1,nan,1,1", "1,inf,1,1",
                   "1,1e400,1,1", "0,2,1.5,1", "1,2,1.5", '1,"2",1.5,1', "1, 2 ,1.5, 1", "1,2,1.5," + "1" * 1001,
                   "-1,2,1.5,1", "1,2,1.5,1e-400")
EDGE_DESIGN_ROWS = ((1.0, 2.0, 1.5, 0.0), (1.0, 2.0, 1.5, -0.0), (1.0, 2.0, 1.5, 1e-300), (1.0, 1.0, 1.5, 1.0),
                    (1.0, 1.0, 0.7, 0.2), (1.0, 2.0, 1.5, -1.0), (1e-8, 2e-8, 1.5e-8, 1e-8), (1e8, 2e8, 1.5e8, 1e8),
                    (1.0, 2.0, 1.5, 1.0), (1.0, 2.0, 1.5, 1.0), (1.0, 4.0, 5.0, 3.0), (1.0, 0.05, 0.05, 0.05))


def design_csv(n: int = 1500, quick: int = 150) -> str:
    """The classify input: n rows (header d2,d3,d4,r2), seeded: uniform designs at d2 = 1 (signed r2), designs
    inside each analytic domain, designs with random d2 (bench_classify's ranges), and the edge rows
    (surfaces, r2 = 0, scale extremes, bad rows), half of them within the first ``quick`` rows."""
    rng = np.random.default_rng(SEED_DESIGNS)
    edges = [_row(r) for r in _surface_designs()] + [_row(r) for r in EDGE_DESIGN_ROWS] + list(BAD_DESIGN_ROWS)
    order = rng.permutation(len(edges))
    edges = [edges[i] for i in order]
    m = n - len(edges)
    n_uniform, n_domain = m // 2, m // 4
    rows = [(1.0, rng.uniform(0.05, 4.0), rng.uniform(0.05, 5.0), rng.uniform(-3.0, 3.0)) for _ in range(n_uniform)]
    rows += _domain_designs(rng, n_domain)
    d2 = rng.uniform(0.2, 5.0, m - n_uniform - n_domain)
    rows += [(a, rng.uniform(0.05, 5) * a, rng.uniform(0.05, 6) * a, rng.uniform(0, 3) * a) for a in d2]
    rows = [rows[i] for i in rng.permutation(len(rows))]
    lines = _with_edges([_row(r) for r in rows], edges, quick, max(1, (quick - 4) // (len(edges) // 2)))
    assert len(lines) == n
    return DESIGN_HEADER + "\n" + "\n".join(lines) + "\n"


def _random_chain(rng: np.random.Generator) -> tuple[float, ...]:
    """bench_chains.py's ranges: alpha in (-pi, pi), d in [0.2, 2], r in [-1, 1] (modified DH columns)."""
    alpha2, alpha3 = rng.uniform(-np.pi, np.pi, 2)
    d2, d3, d4 = rng.uniform(0.2, 2.0, 3)
    r2, r3, r4 = rng.uniform(-1.0, 1.0, 3)
    return (alpha2, d2, r2, alpha3, d3, r3, d4, r4)


def _seed_family_chain(rng: np.random.Generator) -> tuple[float, ...]:
    """A chain of the seed's orthogonal family (alpha2 = -pi/2, alpha3 = pi/2, r3 = r4 = 0), random lengths."""
    d2 = rng.uniform(0.5, 2.0)
    return (-np.pi / 2, d2, rng.uniform(-3, 3) * d2, np.pi / 2, rng.uniform(0.05, 4) * d2, 0.0,
            rng.uniform(0.05, 5) * d2, 0.0)


H = math.pi / 2
#: Chain rows on degenerate edges: parallel axes (alpha = 0, pi), |sin alpha| about the 1e-9 tolerance,
#: meeting axes (d = 0), the point on axis 3 (d4 = 0), the seed family with signs flipped, bad rows.
EDGE_CHAIN_ROWS = ((0.0, 1, 1, 1.0, 2, 0, 1.5, 0), (math.pi, 1, 1, 1.0, 2, 0, 1.5, 0), (-H, 1, 1, 0.0, 2, 0, 1.5, 0),
                   (-H, 1, 1, math.pi, 2, 0.3, 1.5, 0.2), (-H, 0.2, 0.15, 0.0, 1, 0, 0.8, 0.1),
                   (0.5e-9, 1, 1, 1.0, 2, 0, 1.5, 0), (2e-9, 1, 1, 1.0, 2, 0, 1.5, 0), (-H, 1, 1, 0.5e-9, 2, 0, 1.5, 0),
                   (-H, 1, 1, 2e-9, 2, 0, 1.5, 0), (-H, 0.0, 0.0, 1.0, 2, 0, 1.5, 0), (-H, 1, 1, 1.0, 0.0, 0.0, 1.5, 0),
                   (-H, 1, 1, 1.0, 2, 0, 0.0, 0.5), (-H, 1, 1, H, 2, 0, 1.5, 0), (H, 1, 1, -H, 2, 0, 1.5, 0),
                   (-H, 1, 0, H, 2, 0, 1.5, 0), (-H, 1, 1, H, 2, 0, 2 * math.sqrt(2), 0), (-H, 1, 1, H, 2, 0.1, 1.5, 0),
                   (-1.3962634015954636, 1, 1, 1.1344640137963142, 2, 0.4, 1.5, 0.3), (-H, 1e-6, 1e-6, 1.0, 2e-6, 0, 1.5e-6, 0),
                   (-H, 1e6, 1e6, 1.0, 2e6, 0, 1.5e6, 0), (-H, -1, 1, 1.0, 2, 0, 1.5, 0), (-H, 1, 1, 1.0, 2, 0, -1.5, 0))
BAD_CHAIN_ROWS = ("x,1,1,1,1,1,1,1", "1,1,1,1,1,1,1", "1,1,1,1,1,1,1,1,1", "7,1,1,1,2,0,1.5,0", "nan,1,1,1,2,0,1.5,0",
                  "1,1,1,1,2,0,1e308,0", f"1,1,1,1,2,0,{_fmt(2.0**1023)},0", "1,,1,1,2,0,1.5,0", "-7,1,1,1,2,0,1.5,0")


def chain_csv(n: int = 800, quick: int = 80) -> str:
    """The chains input in radians: n rows (random chains, seed-family chains, edge rows, bad rows)."""
    rng = np.random.default_rng(SEED_CHAINS)
    edges = [_row(r) for r in EDGE_CHAIN_ROWS] + list(BAD_CHAIN_ROWS)
    edges = [edges[i] for i in rng.permutation(len(edges))]
    m = n - len(edges)
    rows = [_seed_family_chain(rng) if i % 10 == 0 else _random_chain(rng) for i in range(m)]
    lines = _with_edges([_row(r) for r in rows], edges, quick, max(1, (quick - 4) // (len(edges) // 2)))
    assert len(lines) == n
    return ",".join(CHAIN_COLUMNS) + "\n" + "\n".join(lines) + "\n"


#: The degrees input's header: columns permuted, angles in degrees (alpha2_deg, alpha3_deg), names in any case.
DEG_HEADER = ("D4", "alpha3_deg", "d2", "r2", "r4", "alpha2_deg", "d3", "r3")
BAD_DEG_ROWS = ("1.5,400,1,1,0,-90,2,0", "1.5,90,1,1,0,-361,2,0")


def chain_csv_degrees(n: int = 200, quick: int = 20) -> str:
    """The chains input in degrees (header DEG_HEADER): random chains, seed-family chains (alpha2 = -90,
    alpha3 = 90 exactly), parallel axes (alpha3 = 0, 180) and angles beyond 360 degrees."""
    rng = np.random.default_rng(SEED_CHAINS_DEG)
    names = [c.lower().removesuffix("_deg") for c in DEG_HEADER]
    edges = []
    for a2, a3 in ((-90.0, 90.0), (90.0, -90.0), (-90.0, 0.0), (-90.0, 180.0), (45.0, 45.0), (-90.0, 89.99999)):
        edges.append(_row([{"alpha2": a2, "alpha3": a3, "d2": 1.0, "r2": 1.0, "d3": 2.0, "r3": 0.0, "d4": 1.5,
                            "r4": 0.0}[k] for k in names]))
    edges += list(BAD_DEG_ROWS)
    rows = []
    for i in range(n - len(edges)):
        c = dict(zip(CHAIN_COLUMNS, _seed_family_chain(rng) if i % 5 == 0 else _random_chain(rng)))
        c["alpha2"], c["alpha3"] = math.degrees(c["alpha2"]), math.degrees(c["alpha3"])
        rows.append(_row([c[k] for k in names]))
    lines = _with_edges(rows, edges, quick, max(1, (quick - 4) // (len(edges) // 2)))
    assert len(lines) == n
    return ",".join(DEG_HEADER) + "\n" + "\n".join(lines) + "\n"


def oracle_design_csv(per_domain: int = 11) -> str:
    """The oracle's designs: ``per_domain`` per analytic domain (bench_planning.py's draw, seeded) and the hard ones
    just above C1 and below C4 (relative 1e-3), then r2 = 0, a design on C2 and a bad row (last: the quick
    prefix holds drawn designs only)."""
    from kinematics.surfaces import c1, c2, c4  # deferred: only --write draws inputs (the check reads them)

    rng = np.random.default_rng(SEED_ORACLE_DESIGNS)
    rows = [(1.0, 2.0, 1.5, 1.0)] + _domain_designs(rng, 5 * per_domain)
    rows += [(1.0, d3, float(c1(1.0, d3, r2)) * 1.001, r2) for d3, r2 in ((2.0, 1.0), (0.5, 0.4), (3.0, 0.3))]
    rows += [(1.0, d3, float(c4(1.0, d3, r2)) * 0.999, r2) for d3, r2 in ((0.5, 0.4), (0.7, 0.5))]
    rows += [(1.0, 2.0, 1.5, 0.0), (1.0, 2.0, float(c2(1.0, 2.0, 1.0)), 1.0)]
    return DESIGN_HEADER + "\n" + "\n".join([_row(r) for r in rows] + ["1,abc,1,1"]) + "\n"


def oracle_chain_csv(n: int = 17) -> str:
    """The oracle's chains: n seeded generic chains (bench_planning.py --chains: |sin alpha2| >= 0.05), then a
    seed-family chain, axes 2 and 3 parallel, and a bad row."""
    rng = np.random.default_rng(SEED_ORACLE_CHAINS)
    rows = []
    while len(rows) < n:
        c = _random_chain(rng)
        if abs(math.sin(c[0])) >= 0.05:
            rows.append(c)
    rows += [(-H, 1.0, 1.0, H, 2.0, 0.0, 1.5, 0.0), (-H, 1.0, 1.0, 0.0, 2.0, 0.3, 1.5, 0.2)]
    return ",".join(CHAIN_COLUMNS) + "\n" + "\n".join([_row(r) for r in rows] + ["x,1,1,1,1,1,1,1"]) + "\n"

"""The golden comparison of issue 16 ("Same answers, faster"): the refactor changes no output.

    python benchmarks/golden/compare.py                  # check every item against the golden data (~2-3 min)
    python benchmarks/golden/compare.py --quick          # the small subset (first rows, small sub-grids; ~30 s)
    python benchmarks/golden/compare.py --only 'atlas*'  # items whose name matches a pattern
    python benchmarks/golden/compare.py --write          # regenerate the golden data from this checkout

The items (:mod:`benchmarks.golden.items`) are the commands a user runs, in this process: ``classify
--csv --json [--topology]`` on 1,500 seeded designs (edge rows included: on a surface, r2 = 0, bad
rows), ``classify --chains-csv --json`` on 1,000 seeded chains (800 in radians, 200 in degrees with
permuted columns; parallel axes, meeting axes and bad rows included), ``oracle --csv`` and ``oracle
--chains-csv`` (64 designs, 20 chains, seed 0), ``classify --chain`` on every catalogue document and
the examples, and the atlas runs (Figure 7 400 x 400 with an oracle sample, the 64^3 volume, a topology
section, the chain atlas over alpha3 x d4 with an oracle sample), whose npz arrays, summary and
oracle.json are compared. The inputs are drawn with fixed seeds at ``--write`` and stored with the
golden data (``data/``), so a check runs exactly the golden's inputs.

The rule (:mod:`benchmarks.golden.diff`): every key of the golden present and equal (floats within
1e-12 relative / absolute, reported as bit-identical or not), a key only in the new output allowed if
its name is in :data:`ALLOWED_ADDITIONS`; arrays equal (integers, strings) or within 1e-12 (floats).
The exit status is 1 on any difference, 2 if the golden data is missing.

``--quick`` runs the first k rows of each CSV (its golden output is the first k lines: one line per
row, and a row's answer does not depend on the others) and an atlas sub-grid whose axis values are
bit-identical to golden ones, against the same golden files.
"""

from __future__ import annotations

import argparse
import fnmatch
import gzip
import json
import subprocess
import sys
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: the repository root on the path, for benchmarks.golden
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import numpy as np  # noqa: E402

from benchmarks.golden import diff, items, run  # noqa: E402

#: Keys that may appear in the new output only (issue 17 adds ``"limits": null`` to every JSON record, and
#: ``"limits_source"`` with ``"limits"`` to every record of ``catalogue --json``: the industrial arms' joint limits,
#: and ``"within_limits": null`` to every classify record: the box aspects, planning.box_records).
ALLOWED_ADDITIONS = frozenset({"limits", "limits_source", "within_limits"})
#: Tolerance of an item whose floats come out of IPOPT (the oracle's optimised witness path, and its det(J)
#: bound): IPOPT's ``tol`` (planning/optimize.py), relative, and 1e-9 absolute. Measured: under
#: OPENBLAS_CORETYPE=Nehalem or Sandybridge (golden: the machine's default kernel) one chain's optimised
#: path of ``oracle --chains-csv`` moves by up to 1.2e-11 (its min |det J| by 1.1e-9 relative), every
#: integer, string and verdict unchanged.
OPTIMISED_REL, OPTIMISED_ABS = 1e-8, 1e-9
#: Per-item float tolerances (rel, abs) where the default 1e-12 does not hold across BLAS kernels.
TOLERANCES: dict[str, tuple[float, float]] = {"oracle --chains-csv": (OPTIMISED_REL, OPTIMISED_ABS)}

DATA = Path(__file__).resolve().parent / "data"
INPUTS, COMMANDS, ATLASES = DATA / "inputs.json.gz", DATA / "commands.json.gz", DATA / "atlas.json.gz"


def _dump(path: Path, value) -> None:
    with gzip.open(path, "wt", encoding="utf-8", compresslevel=9) as f:
        json.dump(value, f, sort_keys=True, separators=(",", ":"))


def _load(path: Path):
    with gzip.open(path, "rt", encoding="utf-8") as f:
        return json.load(f)


def _npz_path(name: str) -> Path:
    return DATA / ("".join(c if c.isalnum() else "-" for c in name).strip("-") + ".npz")


def _tolerance(name: str) -> dict:
    rel, abs_ = TOLERANCES.get(name, (diff.REL_TOL, diff.ABS_TOL))
    return {"rel": rel, "abs_": abs_}


# ----------------------------------------------------------------------------------------------- writing

def _documents(files: dict[str, str]) -> list[str]:
    """Add every catalogue entry's chain document (each convention) and the examples to ``files``; their names."""
    listing = run.run_cli(["catalogue", "--json"])
    names = []
    for line in listing.stdout.splitlines():
        entry = json.loads(line)
        for conv in entry["conventions"]:
            doc = run.run_cli(["catalogue", entry["name"], "--convention", conv])
            if doc.status != 0:
                raise RuntimeError(f"catalogue {entry['name']} --convention {conv}: {doc.stderr}")
            name = f"cat_{entry['name']}_{conv}.json"
            files[name] = doc.stdout
            names.append(name)
    root = Path(__file__).resolve().parents[2] / "examples"
    for src, name in (("designs.csv", "ex_designs.csv"), ("chains.csv", "ex_chains.csv"), ("chain.json", "ex_chain.json")):
        files[name] = (root / src).read_text(encoding="utf-8")
    return names + ["ex_chain.json"]


def _write_commands(files: dict[str, str], log) -> dict:
    """Run every command item (full, then its quick subset, which must give the golden's first lines)."""
    out = {}
    for item in items.commands(_documents(files)):
        t0 = time.perf_counter()
        full = run.run_command(item, files)
        entry = {"argv": list(item.argv), "files": list(item.files), "quick": item.quick, **full.as_dict()}
        if isinstance(item.quick, dict):
            rows = sum(len(files[f].splitlines()) - 1 for f in item.files)
            if len(full.stdout.splitlines()) != rows:
                raise RuntimeError(f"{item.name}: {len(full.stdout.splitlines())} lines for {rows} rows")
            sub = run.run_command(item, files, quick=True)
            k = sum(item.quick.values())
            if sub.stdout.splitlines() != full.stdout.splitlines()[:k]:
                raise RuntimeError(f"{item.name}: the first {k} rows do not give the first {k} lines")
            entry.update(quick_status=sub.status, quick_stderr=sub.stderr)
        out[item.name] = entry
        log(f"wrote {item.name}: status {full.status}, {len(full.stdout.splitlines())} lines "
            f"({time.perf_counter() - t0:.1f} s)")
    return out


def _write_atlases(log) -> dict:
    out = {}
    for item in items.ATLASES:
        t0 = time.perf_counter()
        res = run.run_atlas(item)
        if res.output.status != 0 or not res.arrays:
            raise RuntimeError(f"{item.name}: status {res.output.status}: {res.output.stderr[-500:]}")
        with open(_npz_path(item.name), "wb") as f:
            np.savez_compressed(f, **res.arrays)
        entry = {"axes": [list(a) for a in item.axes], "options": list(item.options), "npz": item.npz,
                 "json_files_written": list(item.json_files), "quick": item.quick, "chains": item.chains,
                 "summary": res.summary(), "json_files": res.json_files, **res.output.as_dict()}
        quick = _quick_atlas(entry, res.arrays)
        sub = run.run_atlas(quick[0], quick[1], quick=True)
        entry.update(quick_status=sub.output.status, quick_stderr=sub.output.stderr)
        out[item.name] = entry
        log(f"wrote {item.name}: {len(res.arrays)} arrays ({time.perf_counter() - t0:.1f} s)")
    return out


def write(log=print) -> None:
    """Regenerate every golden file from this checkout."""
    DATA.mkdir(parents=True, exist_ok=True)
    files = items.input_files()
    commands = _write_commands(files, log)
    atlases = _write_atlases(log)
    commit = subprocess.run(["git", "-C", str(DATA), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    meta = {"commit": commit, "numpy": np.__version__, "python": sys.version.split()[0],
            "written": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}
    _dump(INPUTS, {"meta": meta, "files": files})
    _dump(COMMANDS, {"meta": meta, "items": commands})
    _dump(ATLASES, {"meta": meta, "items": atlases})


# ----------------------------------------------------------------------------------------------- checking

def _atlas_item(name: str, entry: dict) -> items.Atlas:
    return items.Atlas(name, tuple(tuple(a) for a in entry["axes"]), tuple(entry["options"]), entry["npz"],
                       tuple(entry["json_files_written"]), entry["quick"], entry["chains"])


def _quick_atlas(entry: dict, golden: dict[str, np.ndarray]) -> tuple[items.Atlas, tuple, dict[str, np.ndarray]]:
    """(item, quick axes, index per axis name): the sub-grid of ``entry['quick']`` values per axis."""
    item = _atlas_item("quick", entry)
    axes, index = [], {}
    for name, text in item.axes:
        k = item.quick.get(name)
        if k is None:
            axes.append((name, text))
            index[name] = np.arange(len(_axis(golden, name)))
            continue
        found = run.exact_subgrid(_axis(golden, name), k, degrees=item.chains and name.startswith("alpha"))
        if found is None:
            raise RuntimeError(f"no exact sub-grid of {k} values on axis {name}")
        start, stride, sub = found
        axes.append((name, sub))
        index[name] = start + stride * np.arange(k)
    return item, tuple(axes), index


def _axis(arrays: dict[str, np.ndarray], name: str) -> np.ndarray:
    return arrays[name] if name in arrays else arrays["axis_" + name]


def check_command(name: str, entry: dict, files: dict[str, str], quick: bool) -> diff.Outcome:
    out = diff.Outcome(name, rel_tol=_tolerance(name)["rel"])
    item = items.Command(name, tuple(entry["argv"]), tuple(entry["files"]),
                         entry["quick"] if not isinstance(entry["quick"], dict) else dict(entry["quick"]))
    new = run.run_command(item, files, quick=quick)
    golden, status, stderr = entry["stdout"], entry["status"], entry["stderr"]
    if quick and isinstance(item.quick, dict):
        k = sum(item.quick.values())
        golden = "".join(golden.splitlines(keepends=True)[:k])
        status, stderr = entry["quick_status"], entry["quick_stderr"]
    if new.status != status:
        out.differ("exit status", f"{status} -> {new.status}")
    if new.stderr != stderr:
        out.differ("stderr", f"{stderr[-200:]!r} -> {new.stderr[-200:]!r}")
    diff.compare_lines(golden, new.stdout, out, allowed_additions=ALLOWED_ADDITIONS, **_tolerance(name))
    return out


def _compare_npz(golden: dict[str, np.ndarray], new: dict[str, np.ndarray], out: diff.Outcome, tol: dict,
                 index: dict[str, np.ndarray] | None, names: list[str]) -> None:
    """Every golden array against the new one (a sub-grid of the golden with ``index``)."""
    grid_shape = None if index is None else tuple(len(_axis(golden, n)) for n in names)
    for key, g in golden.items():
        if index is not None:
            if key == "spec_json" or key.startswith("oracle_"):
                continue  # the quick run's spec names its own grid; it has no oracle sample
            if g.shape == grid_shape:
                g = g[np.ix_(*(index[n] for n in names))]
            elif g.ndim == 1 and key.removeprefix("axis_") in index:
                g = g[index[key.removeprefix("axis_")]]
        if key not in new:
            out.differ(f"npz {key}", "missing in the new output")
        elif key == "spec_json":
            diff.compare_json(json.loads(str(g)), json.loads(str(new[key])), out, "npz spec_json",
                              allowed_additions=ALLOWED_ADDITIONS, **tol)
        else:
            where = f"npz {key}" + (" (indices of the quick sub-grid)" if index is not None and g.ndim > 1 else "")
            diff.compare_arrays(g, new[key], out, where, **tol)
    for key in new.keys() - golden.keys():
        if index is None or not key.startswith("oracle_"):
            out.additions.append(f"npz {key}")
            if key not in ALLOWED_ADDITIONS:
                out.differ(f"npz {key}", "added (not in the allow-list)")


def check_atlas(name: str, entry: dict, quick: bool) -> diff.Outcome:
    tol = _tolerance(name)
    out = diff.Outcome(name, rel_tol=tol["rel"])
    with np.load(_npz_path(name), allow_pickle=False) as z:
        golden = {k: z[k] for k in z.files}
    if quick:
        item, axes, index = _quick_atlas(entry, golden)
        new = run.run_atlas(item, axes, quick=True)
        status, stderr = entry["quick_status"], entry["quick_stderr"]
    else:
        item, axes, index = _atlas_item(name, entry), None, None
        new = run.run_atlas(item)
        status, stderr = entry["status"], entry["stderr"]
    if new.output.status != status:
        out.differ("exit status", f"{status} -> {new.output.status}: {new.output.stderr[-300:]}")
    if new.output.stderr != stderr:
        out.differ("stderr", f"{stderr[-200:]!r} -> {new.output.stderr[-200:]!r}")
    _compare_npz(golden, new.arrays, out, tol, index, [n for n, _ in item.axes])
    if not quick:
        diff.compare_json(entry["summary"], new.summary(), out, "summary", allowed_additions=ALLOWED_ADDITIONS, **tol)
        diff.compare_json(entry["json_files"], new.json_files, out, "files", allowed_additions=ALLOWED_ADDITIONS, **tol)
    return out


def item_names(quick: bool = False) -> list[str]:
    """The names of the golden items (those of the quick subset with ``quick``)."""
    todo = {**_load(COMMANDS)["items"], **_load(ATLASES)["items"]}
    return [n for n, e in todo.items() if not (quick and e["quick"] is False)]


def check(quick: bool = False, only: str | None = None, log=print, names: list[str] | None = None) -> list[diff.Outcome]:
    """Run every item (or those whose name matches the pattern ``only``, or is in ``names``) and compare it
    with the golden data; the outcomes, one line each given to ``log``."""
    files = _load(INPUTS)["files"]
    commands, atlases = _load(COMMANDS)["items"], _load(ATLASES)["items"]
    outcomes = []
    todo = [(n, e, False) for n, e in commands.items()] + [(n, e, True) for n, e in atlases.items()]
    for name, entry, is_atlas in todo:
        if (only and not fnmatch.fnmatch(name, only)) or (names is not None and name not in names) or (
                quick and entry["quick"] is False):
            continue
        t0 = time.perf_counter()
        o = check_atlas(name, entry, quick) if is_atlas else check_command(name, entry, files, quick)
        outcomes.append(o)
        log(report_line(o, time.perf_counter() - t0))
    return outcomes


def report_line(o: diff.Outcome, seconds: float) -> str:
    extra = f"; additions: {', '.join(sorted(set(o.additions))[:4])}" if o.additions and o.ok else ""
    lines = [f"{o.name:<58} {o.status()}{extra} [{seconds:.1f} s]"]
    lines += [f"    {d}" for d in o.differences]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write", action="store_true", help="regenerate the golden data from this checkout")
    ap.add_argument("--quick", action="store_true", help="the small subset (first rows, atlas sub-grids)")
    ap.add_argument("--only", metavar="PATTERN", help="only the items whose name matches (fnmatch, e.g. 'oracle*')")
    args = ap.parse_args(argv)
    if args.write:
        if args.quick or args.only:
            ap.error("--write regenerates everything; it takes no --quick or --only")
        write()
        return 0
    if not INPUTS.exists():
        print(f"no golden data in {DATA}: run with --write on the reference commit", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    outcomes = check(args.quick, args.only)
    bad = [o for o in outcomes if not o.ok]
    same = sum(o.identical for o in outcomes)
    print(f"{len(outcomes)} outputs: {same} identical, {len(outcomes) - same - len(bad)} equal within tolerance, "
          f"{len(bad)} differ ({time.perf_counter() - t0:.0f} s)")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())

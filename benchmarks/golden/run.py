"""Running the golden items in this process: ``cuspidal`` commands (stdout, stderr, status) and atlas runs.

A command runs as ``cuspidal.cli.main(argv)`` with stdout a UTF-8 byte stream (as a terminal's), an
empty stdin, and every warning shown on stderr, as tests/cli/_in_process.run_cli does. The run's
temporary directory is written ``{dir}`` in argv and replaced back by ``{dir}`` in the outputs.
"""

from __future__ import annotations

import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tests.cli._in_process import run_cli as in_process

from .items import Atlas, Command

#: Keys of an atlas summary (and of its oracle.json) that measure time, not answers: removed before
#: the comparison, wherever they occur.
VOLATILE_KEYS = frozenset({"seconds", "seconds_total", "designs_per_second", "chains_per_second"})
#: Arrays of an atlas npz that are not answers: ``meta_json`` holds the command line, the chunk cache key
#: (a hash of the source code, so it changes with any refactor) and the summary with its timings.
VOLATILE_ARRAYS = frozenset({"meta_json"})


@dataclass
class Output:
    """What a run printed: exit status, stdout and stderr (``{dir}`` for the temporary directory)."""

    status: int
    stdout: str
    stderr: str

    def as_dict(self) -> dict:
        return {"status": self.status, "stdout": self.stdout, "stderr": self.stderr}


def run_cli(argv: list[str], tmp: Path | None = None) -> Output:
    """``cuspidal argv`` in this process, ``{dir}`` standing for ``tmp`` (if given)."""
    if tmp is not None:
        argv = [a.replace("{dir}", str(tmp)) for a in argv]
    status, text, err_text = in_process(argv)
    if tmp is not None:
        text, err_text = text.replace(str(tmp), "{dir}"), err_text.replace(str(tmp), "{dir}")
    return Output(int(status), text, err_text)


def prefix_csv(text: str, rows: int) -> str:
    """The header and the first ``rows`` rows of a CSV text."""
    lines = text.splitlines(keepends=True)
    return "".join(lines[: rows + 1])


def run_command(item: Command, files: dict[str, str], quick: bool = False) -> Output:
    """Run ``item`` on its input files (their first rows only with ``quick``, as ``item.quick`` says)."""
    with tempfile.TemporaryDirectory(prefix="golden-") as tmp:
        for name in item.files:
            text = files[name]
            if quick and isinstance(item.quick, dict) and name in item.quick:
                text = prefix_csv(text, item.quick[name])
            (Path(tmp) / name).write_text(text, encoding="utf-8")
        return run_cli(list(item.argv), Path(tmp))


def strip_volatile(value):
    """``value`` (parsed JSON) without the :data:`VOLATILE_KEYS`, at any depth."""
    if isinstance(value, dict):
        return {k: strip_volatile(v) for k, v in value.items() if k not in VOLATILE_KEYS}
    if isinstance(value, list):
        return [strip_volatile(v) for v in value]
    return value


@dataclass
class AtlasOutput:
    """An atlas run: its output (stdout the summary), its npz arrays and the JSON files it wrote (parsed)."""

    output: Output
    arrays: dict[str, np.ndarray]
    json_files: dict[str, object]

    def summary(self):
        """The summary printed on stdout, parsed, without the volatile keys (None if it is not JSON)."""
        try:
            return strip_volatile(json.loads(self.output.stdout))
        except ValueError:
            return None


def run_atlas(item: Atlas, axes: tuple[tuple[str, str], ...] | None = None, quick: bool = False) -> AtlasOutput:
    """Run the atlas ``item`` (with other axes if given) into a temporary directory; read what it wrote."""
    with tempfile.TemporaryDirectory(prefix="golden-atlas-") as tmp:
        out = run_cli(item.argv(axes, quick=quick), Path(tmp))
        arrays, files = {}, {}
        npz = Path(tmp) / "out" / item.npz
        if npz.exists():
            with np.load(npz, allow_pickle=False) as z:
                arrays = {k: z[k] for k in z.files if k not in VOLATILE_ARRAYS}
        for name in item.json_files:
            p = Path(tmp) / "out" / name
            if p.exists() and not quick:
                files[name] = strip_volatile(json.loads(p.read_text(encoding="utf-8")))
    return AtlasOutput(out, arrays, files)


def exact_subgrid(values: np.ndarray, k: int, degrees: bool = False) -> tuple[int, int, str] | None:
    """(start, stride, LO:HI:k text) of k values of ``values`` (an axis, ``numpy.linspace`` of the run) that
    ``numpy.linspace(LO, HI, k)`` gives back bit for bit, spread as widely as possible; None if there is none.

    With ``degrees`` the text is in degrees and must read back (``math.radians``) to the same LO and HI.
    """
    n = len(values)
    for stride in range((n - 1) // (k - 1), 0, -1):
        for start in range(0, n - stride * (k - 1)):
            sub = values[start::stride][:k]
            lo, hi = float(sub[0]), float(sub[-1])
            text = [repr(math.degrees(x)) if degrees else repr(x) for x in (lo, hi)]
            if degrees and (math.radians(float(text[0])) != lo or math.radians(float(text[1])) != hi):
                continue
            if np.array_equal(np.linspace(lo, hi, k), sub):
                return start, stride, f"{text[0]}:{text[1]}:{k}"
    return None

"""The chunk cache of an atlas sweep: finished chunks on disk, so an interrupted sweep resumes.

Each chunk file says what it covers: the sweep's key (:meth:`SweepSpec.key`,
a hash of the grid spec and of the classification code) and the chunk's
index. :meth:`ChunkCache.load` checks both, the fields and the number of rows, so a file
copied or renamed onto another chunk's name, a file of another sweep, and a
truncated or corrupt file are all refused (and recomputed by the sweep). The key
covers whether the sweep computes the topology, and a chunk without the
topology fields is refused by a sweep that needs them.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
import zlib
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .outputs import atomic_output

if TYPE_CHECKING:
    from .spec import SweepSpec

__all__ = ["ChunkCache"]


class ChunkCache:
    """Finished chunks of one sweep, one ``.npz`` each, under ``root / spec.key()``.

    ``spec`` is a :class:`~atlas.spec.SweepSpec` (any family): it gives ``key``, ``fingerprint``,
    ``as_dict``, ``n_chunks``, ``chunk_rows`` and the per-design ``fields``.

    Files are written atomically (temporary file + rename), so an interrupted
    write never leaves a partial chunk at its final name.
    """

    def __init__(self, root: str | os.PathLike, spec: "SweepSpec", fingerprint: str | None = None):
        self.spec = spec
        self.fingerprint = fingerprint or spec.fingerprint()
        self.key = spec.key(self.fingerprint)
        self.dir = Path(root) / self.key
        self.dir.mkdir(parents=True, exist_ok=True)
        meta = self.dir / "sweep.json"
        if not meta.exists():
            with atomic_output(meta) as tmp:
                tmp.write_text(json.dumps({"spec": spec.as_dict(), "code": self.fingerprint, "key": self.key},
                                          indent=1))

    def path(self, index: int) -> Path:
        return self.dir / f"chunk-{index:06d}.npz"

    def save(self, index: int, part: dict) -> None:
        """Store chunk ``index`` (its ``spec.fields`` arrays), labelled with the sweep key and index."""
        buf = io.BytesIO()
        np.savez_compressed(buf, key=np.array(self.key), index=np.array(int(index), dtype=np.int64),
                            **{k: part[k] for k in self.spec.fields})
        with atomic_output(self.path(index)) as tmp:
            tmp.write_bytes(buf.getvalue())

    def load(self, index: int) -> tuple[dict | None, str | None]:
        """(the chunk's fields, None), or (None, why) if the file is there but does not hold chunk ``index``
        of this sweep (the file is then removed), or (None, None) if there is no file."""
        p = self.path(index)
        if not p.exists():
            return None, None
        rows = self.spec.chunk_rows(index)
        try:
            with np.load(p, allow_pickle=False) as z:
                if str(z["key"]) != self.key:
                    raise ValueError(f"it belongs to another sweep (key {z['key']})")
                if int(z["index"]) != index:
                    raise ValueError(f"it holds chunk {int(z['index'])}")
                part = {k: z[k] for k in self.spec.fields}
            bad = [k for k, v in part.items() if v.shape != (rows,)]
            if bad:
                raise ValueError(f"fields {bad} do not have {rows} rows")
        except (OSError, ValueError, KeyError, zipfile.BadZipFile, zlib.error, EOFError) as exc:
            p.unlink(missing_ok=True)
            return None, f"{p.name}: {exc}"
        return part, None

    def present(self) -> list[int]:
        """Indices of the chunk files on disk (not yet validated)."""
        out = []
        for p in self.dir.glob("chunk-*.npz"):
            try:
                out.append(int(p.stem.split("-")[1]))
            except (IndexError, ValueError):
                continue
        return sorted(i for i in out if 0 <= i < self.spec.n_chunks)

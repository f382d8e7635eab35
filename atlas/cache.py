"""The chunk cache of an atlas sweep: finished chunks on disk, so an interrupted sweep resumes."""

from __future__ import annotations

import io
import json
import logging
import os
import tempfile
import zipfile
from pathlib import Path

import numpy as np

from .sweep import FIELDS, SweepSpec, code_fingerprint

__all__ = ["ChunkCache"]

log = logging.getLogger(__name__)


class ChunkCache:
    """Finished chunks of one sweep, one ``.npz`` each, under ``root / spec.key()``.

    Files are written atomically (temporary file + rename), so an interrupted
    write never leaves a partial chunk; a chunk that cannot be read back (or
    belongs to another key) is reported in the log and recomputed.
    """

    def __init__(self, root: str | os.PathLike, spec: SweepSpec, fingerprint: str | None = None):
        self.spec = spec
        self.fingerprint = fingerprint or code_fingerprint()
        self.key = spec.key(self.fingerprint)
        self.dir = Path(root) / self.key
        self.dir.mkdir(parents=True, exist_ok=True)
        meta = self.dir / "sweep.json"
        if not meta.exists():
            self._atomic_write(meta, json.dumps({"spec": spec.as_dict(), "code": self.fingerprint,
                                                 "key": self.key}, indent=1).encode())

    def path(self, index: int) -> Path:
        return self.dir / f"chunk-{index:06d}.npz"

    def _atomic_write(self, path: Path, data: bytes) -> None:
        fd, tmp = tempfile.mkstemp(dir=self.dir, prefix=path.name + ".", suffix=".tmp")
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def save(self, index: int, part: dict) -> None:
        buf = io.BytesIO()
        np.savez_compressed(buf, key=np.array(self.key), **{k: part[k] for k in FIELDS})
        self._atomic_write(self.path(index), buf.getvalue())

    def load(self, index: int) -> dict | None:
        """The chunk's fields, or None if it is not (validly) on disk."""
        p = self.path(index)
        if not p.exists():
            return None
        n = self.spec.chunk_slice(index)
        n = n.stop - n.start
        try:
            with np.load(p, allow_pickle=False) as z:
                if str(z["key"]) != self.key:
                    raise ValueError(f"key {z['key']} is not {self.key}")
                part = {k: z[k] for k in FIELDS}
            bad = [k for k, v in part.items() if v.shape != (n,)]
            if bad:
                raise ValueError(f"fields {bad} do not have {n} rows")
        except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError) as exc:
            log.warning("chunk %s is unreadable (%s): recomputing it", p, exc)
            p.unlink(missing_ok=True)
            return None
        return part

    def present(self) -> list[int]:
        """Indices of the chunk files on disk (not yet validated)."""
        out = []
        for p in self.dir.glob("chunk-*.npz"):
            try:
                out.append(int(p.stem.split("-")[1]))
            except (IndexError, ValueError):
                continue
        return sorted(i for i in out if 0 <= i < self.spec.n_chunks)

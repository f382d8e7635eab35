"""The output directory of an atlas run: one run at a time (a lock), every file whole or absent.

* :class:`OutputLock` holds an exclusive ``fcntl.flock`` on ``DIR/.atlas.lock``
  for the whole run; a second run into the same directory fails at once
  (:class:`OutputLockedError`) instead of interleaving its files with the
  first's. The lock dies with the process (a killed run leaves no stale lock).
* :func:`atomic_output` yields a temporary path in the same directory; the file
  is renamed to its final name only when the writer returned, and removed on
  every failure (disk full, an exception, Ctrl-C). A file at its final name is
  therefore always complete.
"""

from __future__ import annotations

import fcntl
import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from kinematics import CuspidalError

__all__ = ["OutputLock", "OutputLockedError", "atomic_output", "LOCK_NAME"]

LOCK_NAME = ".atlas.lock"


class OutputLockedError(CuspidalError):
    """Another atlas run holds the output directory."""


class OutputLock:
    """Exclusive lock of an output directory (a context manager; creates the directory)."""

    def __init__(self, directory: str | os.PathLike):
        self.dir = Path(directory)
        self.path = self.dir / LOCK_NAME
        self._fd: int | None = None

    def acquire(self) -> None:
        self.dir.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise OutputLockedError(f"output directory {self.dir} is in use by another atlas run (pid {holder}); "
                                    "wait for it to finish or choose another output directory") from None
        except BaseException:
            os.close(fd)
            raise
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._fd = fd

    def release(self) -> None:
        if self._fd is not None:
            fd, self._fd = self._fd, None
            os.close(fd)  # closing the descriptor releases the flock

    def __enter__(self) -> "OutputLock":
        self.acquire()
        return self

    def __exit__(self, *exc) -> None:
        self.release()


@contextmanager
def atomic_output(path: str | os.PathLike) -> Iterator[Path]:
    """A temporary path beside ``path``; renamed to ``path`` when the block ends normally, else removed."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(tmp)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise

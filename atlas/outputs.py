"""Output files and directories: one run per directory (a lock), every file whole or absent.

Shared by the atlas and the scenarios (the one atomic-write helper of the toolkit).

* :class:`OutputLock` holds an exclusive ``fcntl.flock`` on ``DIR/.atlas.lock``
  for the whole run; a second run into the same directory fails at once
  (:class:`OutputLockedError`) instead of interleaving its files with the
  first's. The lock dies with the process (a killed run leaves no stale lock).
* :func:`atomic_output` yields a temporary path in the same directory; the file
  is renamed to its final name (:func:`os.replace`, atomic on one file system)
  only when the writer returned, and removed on every failure (disk full, an
  exception, Ctrl-C). A file at its final name is therefore always complete,
  and it gets the permissions of any new file (the umask), not a private mode.
* The temporary name is ``.<final name>.<token>.part``: hidden, and tagged with
  a token so that a parent process that terminated its workers can remove
  exactly the temporaries they left (:func:`remove_temporaries`). A token starts
  with the id of the process that made it, so the temporaries of a run killed
  outright (SIGKILL) are recognised and removed by the next run
  (:func:`remove_stale_temporaries`).
"""

from __future__ import annotations

import fcntl
import os
import secrets
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from kinematics import CuspidalError

__all__ = ["LOCK_NAME", "TEMPORARY_SUFFIX", "OutputLock", "OutputLockedError", "atomic_output",
           "remove_stale_temporaries", "remove_temporaries", "temporary_path"]

LOCK_NAME = ".atlas.lock"
TEMPORARY_SUFFIX = ".part"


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


def temporary_path(final: Path, token: str | None = None) -> Path:
    """The temporary name of ``final`` (same folder).

    ``token`` defaults to this process id and a random tag, so two writers (threads of one
    process included) never share a temporary file.
    """
    final = Path(final)
    return final.parent / f".{final.name}.{token or f'{os.getpid()}x{secrets.token_hex(4)}'}{TEMPORARY_SUFFIX}"


@contextmanager
def atomic_output(final: Path, token: str | None = None) -> Iterator[Path]:
    """Yield a temporary path to write; rename it to ``final`` when the block ends normally.

    The folder of ``final`` is created. On any exception (KeyboardInterrupt
    included) the temporary file is removed and the exception propagates;
    ``final`` is left as it was.
    """
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = temporary_path(final, token)
    try:
        yield tmp
        os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def remove_temporaries(folder: Path, token: str) -> list[Path]:
    """Remove the temporaries tagged ``token`` anywhere under ``folder``; return them."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    found = sorted(p for p in folder.rglob(f".*.{token}*{TEMPORARY_SUFFIX}") if p.is_file())
    for p in found:
        p.unlink(missing_ok=True)
    return found


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


def remove_stale_temporaries(folder: Path) -> list[Path]:
    """Remove the temporaries under ``folder`` whose token's process (its leading digits) is gone."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    stale = []
    for p in sorted(folder.rglob(f".*{TEMPORARY_SUFFIX}")):
        token = p.name[: -len(TEMPORARY_SUFFIX)].rsplit(".", 1)[-1]
        digits = token[: len(token) - len(token.lstrip("0123456789"))]
        if p.is_file() and digits and not _alive(int(digits)):
            p.unlink(missing_ok=True)
            stale.append(p)
    return stale

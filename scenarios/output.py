"""Output files that appear whole or not at all (recordings, PNG figures).

Every file is written to a temporary name in its own folder, then renamed
(:func:`os.replace`, atomic on one file system) once complete, so a file at
its final name is never truncated, whatever interrupts the writer. The
temporary name is ``.<final name>.<token>.part``: hidden, and tagged with
a token so that a parent process that terminated its workers can remove
exactly the temporaries they left (:func:`remove_temporaries`). A token starts
with the id of the process that made it, so the temporaries of a run killed
outright (SIGKILL) are recognised and removed by the next run
(:func:`remove_stale_temporaries`).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

__all__ = ["TEMPORARY_SUFFIX", "atomic_output", "remove_stale_temporaries", "remove_temporaries",
           "temporary_path"]

TEMPORARY_SUFFIX = ".part"


def temporary_path(final: Path, token: str | None = None) -> Path:
    """The temporary name of ``final`` (same folder); ``token`` defaults to this process id."""
    final = Path(final)
    return final.parent / f".{final.name}.{token or os.getpid()}{TEMPORARY_SUFFIX}"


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

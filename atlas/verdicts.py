"""The oracle's verdicts as the atlas uses them, and when a verdict contradicts condition (7)."""

from __future__ import annotations

import numpy as np

from planning.oracle import VERDICTS

__all__ = ["VERDICTS", "CUSPIDAL", "NONCUSPIDAL", "INCONCLUSIVE", "contradicts"]

CUSPIDAL, NONCUSPIDAL, INCONCLUSIVE = VERDICTS


def contradicts(verdict: np.ndarray, cond7: np.ndarray) -> np.ndarray:
    """True where a decided verdict (cuspidal / noncuspidal) differs from condition (7); shapes (k,) -> (k,)."""
    verdict = np.asarray(verdict).astype(str)
    return (verdict != INCONCLUSIVE) & ((verdict == CUSPIDAL) != np.asarray(cond7, dtype=bool))

"""``python -m scenarios.puma_like_no_posture_change``: one row of :mod:`scenarios.catalogue` (``--help`` describes it)."""

import sys

from ._cli import scenario_main

if __name__ == "__main__":
    sys.exit(scenario_main("puma_like_no_posture_change"))

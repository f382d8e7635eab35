"""``python -m scenarios.skew_chain_posture_change``: one row of :mod:`scenarios.catalogue` (``--help`` describes it)."""

import sys

from ._cli import scenario_main

if __name__ == "__main__":
    sys.exit(scenario_main("skew_chain_posture_change"))

"""``python -m scenarios.chain_puma_no_posture_change``: one row of :mod:`scenarios.catalogue` (``--help`` describes it)."""

import sys

from ._cli import chain_scenario_main

if __name__ == "__main__":
    sys.exit(chain_scenario_main("chain_puma_no_posture_change"))

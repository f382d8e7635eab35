"""``python -m cuspidal.cli``: the same as the ``cuspidal`` command."""

import sys

from . import main

sys.exit(main())

"""The number parsers of every command: :mod:`cuspidal.arguments`, re-exported for the commands of this package.

They live outside ``cuspidal.cli`` so that the scenario scripts (``python -m scenarios``) share them without
importing the command line (issue 16: nothing outside ``cuspidal/`` imports ``cuspidal.cli``).
"""

from ..arguments import *  # noqa: F401,F403
from ..arguments import __all__  # noqa: F401

"""The number parsers of every command: :mod:`cuspidal.arguments`, re-exported for the commands of this package.

They live outside ``cuspidal.cli`` so that the scenario scripts (``python -m scenarios``) share them without
importing the command line (issue 16: nothing outside ``cuspidal/`` imports ``cuspidal.cli``).
"""

from ..arguments import (MAX_COUNT, MAX_NUMBER_CHARS, MAX_SEED, OneLineParser, clip, fail,  # noqa: F401
                         finite_float, integer_at_least, number_line, optional_positive_float, parse_integer,
                         parse_number, positive_float, positive_int, seed)
from ..arguments import __all__  # noqa: F401

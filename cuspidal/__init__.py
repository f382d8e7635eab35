"""The ``cuspidal`` command-line tool (the package holds only the command line: see ``cuspidal.cli``)."""

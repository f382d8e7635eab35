"""The ``cuspidal`` command-line tool: the command line (``cuspidal.cli``) and the number parsers it shares with the
scenario scripts (``cuspidal.arguments``)."""

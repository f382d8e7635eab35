"""The golden comparison of issue 16: every output of the toolkit before and after a refactor (compare.py)."""

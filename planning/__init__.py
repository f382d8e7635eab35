"""Nonsingular posture changes: aspects, OMPL search, CasADi optimisation, certification, the oracle."""

"""Scenario scripts: nonsingular posture changes logged to rerun recordings."""

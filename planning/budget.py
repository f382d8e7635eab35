"""The budget of one oracle run (:func:`planning.oracle.cuspidality_oracle`): time and work limits."""

from __future__ import annotations

from dataclasses import dataclass

from kinematics.validation import as_bool, as_integer, as_real

__all__ = ["OracleBudget"]


@dataclass(frozen=True)
class OracleBudget:
    """Limits of one oracle run.

    time_limit : s, wall-clock safety net over the whole run
    tau_levels : scales tried per cusp (tau0 / 3^k, k < tau_levels)
    planner_iterations : OMPL iterations per search (deterministic termination)
    sample_points : seeded random configurations examined for the evidence
    planner_attempts : planner attempts between same-sign solutions in different aspects (evidence)
    optimize : optimise the witness path with CasADi (default False: the witness is the certified planner
        path, ``evidence.witness_optimized`` false; the verdict is the same either way, since it rests on the
        certified planner path; ``cuspidal oracle --optimize``, and ``posture-change`` optimises its own)
    optimize_time_limit : s, IPOPT's wall-clock cap per optimisation; the optimisation is skipped
        (the certified planner path is the witness) when less than this remains of time_limit
    """

    # deliberately alike: this field list and planning.witness.SearchStats' (limits here, counters
    # there: two dataclasses of plain defaults, nothing to share)
    time_limit: float = 10.0
    tau_levels: int = 10
    planner_iterations: int = 2000
    sample_points: int = 64
    planner_attempts: int = 3
    optimize: bool = False
    optimize_time_limit: float = 2.0

    def __post_init__(self) -> None:
        for name in ("time_limit", "optimize_time_limit"):
            object.__setattr__(self, name, as_real(name, getattr(self, name), positive=True))
        for name in ("tau_levels", "planner_iterations", "sample_points", "planner_attempts"):
            low = 0 if name == "planner_attempts" else 1
            object.__setattr__(self, name, as_integer(name, getattr(self, name), minimum=low))
        object.__setattr__(self, "optimize", as_bool("optimize", self.optimize))

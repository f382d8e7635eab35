"""Options objects of the planning entry points (after pyroboplan's ``RRTPlannerOptions``): one validated,
frozen record per concern, built once at the public boundary and passed down whole, instead of the same
keyword arguments threaded through every layer. The oracle's limits are :class:`planning.budget.OracleBudget`.
"""

from __future__ import annotations

from dataclasses import dataclass

from kinematics.validation import as_choice, as_integer, as_real

__all__ = ["OptimizationOptions", "SearchOptions"]

#: Planners that can be selected by name. (PRM and PRMstar grow their roadmap in a helper thread
#: that calls the Python validity checker while solve() holds the GIL: they deadlock, so are excluded.)
PLANNERS = ("RRTConnect", "RRT", "RRTstar")
#: Objectives of :func:`planning.optimize.optimize_path`.
OBJECTIVES = ("length", "clearance")


@dataclass(frozen=True)
class SearchOptions:
    """How a posture change is searched (:func:`planning.search.search_path`).

    planner : one of PLANNERS; time_limit : s per search (> 0); seed : int >= 0 (the k-th candidate pair
    is searched with seed + k)
    """

    planner: str = "RRTConnect"
    time_limit: float = 5.0
    seed: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "seed", as_integer("seed", self.seed, minimum=0))
        object.__setattr__(self, "planner", as_choice("planner", self.planner, PLANNERS))
        object.__setattr__(self, "time_limit", as_real("time_limit", self.time_limit, positive=True))


@dataclass(frozen=True)
class OptimizationOptions:
    """How a found path is optimised (:func:`planning.optimize.optimize_path`).

    objective : 'length' or 'clearance'; n_waypoints : N >= 3, or None (automatic)
    """

    objective: str = "length"
    n_waypoints: int | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "objective", as_choice("objective", self.objective, OBJECTIVES))
        if self.n_waypoints is not None:
            object.__setattr__(self, "n_waypoints", as_integer("n_waypoints", self.n_waypoints, minimum=3))

"""LTL → dynamically feasible 12D quadrotor trajectories (bounded lasso MILP).

Only this package imports casadi, and only in :mod:`.encoding`/:mod:`.solve`,
which the planner loads on first use.
"""

from .config import PlannerConfig
from .planner import Planner
from .results import ErrorKind, PlanResult, PlanStatus, Timing
from .world import Region, World, load_world

__all__ = ["ErrorKind", "Planner", "PlannerConfig", "PlanResult", "PlanStatus", "Region", "Timing", "World",
           "load_world"]

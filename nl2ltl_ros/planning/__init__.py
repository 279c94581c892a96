"""LTL → dynamically feasible 12D quadrotor trajectories (bounded lasso MILP).

Only this package imports casadi, and only in :mod:`.encoding`/:mod:`.solve`,
which the planner loads on first use.
"""

from .config import PlannerConfig
from .planner import Planner
from .results import PlanResult, PlanStatus
from .world import Region, World, load_world

__all__ = ["Planner", "PlannerConfig", "PlanResult", "PlanStatus", "Region", "World", "load_world"]

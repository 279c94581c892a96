"""Small worlds for the planner tests (built in code, not read from config/)."""

import numpy as np

from nl2ltl_ros.planning import PlannerConfig, World
from nl2ltl_ros.planning.world import Region


def corridor(**extra) -> World:
    """A 10 x 4 x 3 m corridor: rooms a (x 1-3), b (x 7-9), c (x 4-6, y 0-2, small),
    a full-section wall slab w (x 4.5-5.5), start at x = 0.5."""
    regions = {
        "a": Region.from_box("a", [1, 0, 0], [3, 4, 3]),
        "b": Region.from_box("b", [7, 0, 0], [9, 4, 3]),
        "c": Region.from_box("c", [4, 0, 0], [6, 2, 3]),
        "w": Region.from_box("w", [4.5, 0, 0], [5.5, 4, 3]),
        "tri": Region("tri", [[-1, 0, 0], [0, -1, 0], [1, 1, 0], [0, 0, -1], [0, 0, 1]], [-7, -0.5, 10.5, -0.5, 2.5]),
    }
    return World("corridor", np.zeros(3), np.array([10.0, 4.0, 3.0]), regions,
                 tuple(extra.get("obstacles", ())), np.array([0.5, 2.0, 1.5]))




def small_config(**kw) -> PlannerConfig:
    base = dict(world="corridor", horizon=10, dt=1.0, time_limit=20.0, mip_gap=0.5,
                max_improving_solutions=1, max_velocity=2.0, max_acceleration=2.0)
    base.update(kw)
    return PlannerConfig(**base)

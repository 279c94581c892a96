"""Obstacles are avoided by the whole continuous path, not only at the knots (issue 10 §3)."""

import numpy as np

from nl2ltl_ros.planning import ErrorKind, Planner, PlanStatus, load_world
from nl2ltl_ros.planning.dynamics import sample
from nl2ltl_ros.planning.world import Region

from planning_helpers import corridor, small_config

WALL = Region.from_box("wall", [4.5, 0, 0], [5.5, 3, 3])  # 1 m thick, a 1 m doorway at y 3-4
SLAB = Region.from_box("slab", [4.5, 0, 0], [5.5, 4, 3])  # the whole cross-section


def test_the_path_goes_through_the_doorway():
    """10 steps of 1 s at 2 m/s: a knot-only check would let a step hop the 1 m wall anywhere."""
    w = corridor(obstacles=[WALL])
    r = Planner(small_config(horizon=10, coarse_factor=0), w).plan("F b")
    assert r.ok and r.verified, r.reason
    _, dense = sample(r.states, r.inputs, r.dt, 50)
    p = dense[:, :3]
    assert not WALL.contains(p, -1e-6).any()
    crossing = p[(p[:, 0] > 4.5) & (p[:, 0] < 5.5)]
    assert len(crossing) and crossing[:, 1].min() >= 3.0 - 1e-6  # through the door, y >= 3


def test_no_door_is_proven_without_a_solver():
    r = Planner(small_config(), corridor(obstacles=[SLAB])).plan("F b")
    assert r.status is PlanStatus.INFEASIBLE and "no path" in r.reason and r.num_variables == 0


def test_start_inside_an_obstacle_is_a_bad_start():
    r = Planner(small_config(), corridor(obstacles=[WALL])).plan("F b", start=[5.0, 1.0, 1.0])
    assert r.status is PlanStatus.ERROR and r.error_kind is ErrorKind.BAD_START and "wall" in r.reason


def test_walls_world_has_the_drone_aps_and_closed_floors():
    walls, drone = load_world("drone_walls"), load_world("drone")
    assert walls.atoms == drone.atoms and len(walls.obstacles) >= 10
    for name in walls.atoms:
        assert np.allclose(walls.regions[name].b, drone.regions[name].b)
    assert walls.in_obstacle([6.0, 4.0, 3.0]) == "slab_1_hall"  # the slab, except at the stair opening
    assert walls.in_obstacle([6.0, 7.0, 3.0]) is None
    assert walls.in_obstacle([4.0, 2.0, 1.0]) is None and walls.in_obstacle([4.0, 3.0, 1.0]) == "wall_w_mid"


def test_coarse_to_fine_passes_obstacles_on_the_coarse_plans_side():
    """The restricted MILP allows each obstacle face only near where it separated the coarse
    plan, so it goes through the same doorway, and its plan is verified like any other."""
    w = corridor(obstacles=[WALL])
    r = Planner(small_config(horizon=20, dt=0.5, coarse_factor=4), w).plan("F b")
    assert r.ok and r.verified and "coarse-to-fine" in r.reason, r.reason
    _, dense = sample(r.states, r.inputs, r.dt, 50)
    p = dense[:, :3]
    assert not WALL.contains(p, -1e-6).any()
    assert p[(p[:, 0] > 4.5) & (p[:, 0] < 5.5), 1].min() >= 3.0 - 1e-6

"""Box obstacles by convex free-space cells: one binary per cell per step (planning/cells.py)."""

import numpy as np

from nl2ltl_ros.planning import Planner, PlannerConfig, load_world
from nl2ltl_ros.planning.cells import cells_holding, free_cells
from nl2ltl_ros.planning.dynamics import sample, start_state
from nl2ltl_ros.planning.encoding import build
from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning.world import BOUNDARY_TOL, Region

from planning_helpers import corridor, small_config

# two 0.5 m walls with 1 m doorways at opposite sides: y 3-4 through the first, y 0-1 through the second
WALL_1 = Region.from_box("wall_1", [3.5, 0, 0], [4.0, 3, 3])
WALL_2 = Region.from_box("wall_2", [6.0, 1, 0], [6.5, 4, 3])


def _dense(r):
    _, dense = sample(r.states, r.inputs, r.dt, 60)
    return dense[:, :3]


def test_cells_cover_free_space_and_miss_every_obstacle():
    w = load_world("drone_walls")
    lo, hi = free_cells(w, 0.02)
    rng = np.random.default_rng(0)
    pts = rng.uniform(w.lower, w.upper, size=(4000, 3))
    near = np.zeros(len(pts), bool)
    for o in w.obstacles:  # points at least the margin away from every obstacle
        olo, ohi = o.box
        near |= np.all((pts > olo - 0.021) & (pts < ohi + 0.021), axis=1)
    assert cells_holding(lo, hi, pts[~near]).any(axis=1).all()  # every such point is in a cell
    corners = np.stack(np.meshgrid(*[[0.0, 0.5, 1.0]] * 3, indexing="ij"), -1).reshape(-1, 3)
    for a, b in zip(lo, hi):  # a cell's grid of points (corners, mids, centre) is in no obstacle
        cell_pts = a + corners * (b - a)
        assert not any(o.contains(cell_pts, -1e-9).any() for o in w.obstacles)
    assert len(lo) < 40  # far fewer than the walls' faces (14 boxes, 5-6 faces each)


def test_box_obstacles_use_cells_and_polytope_obstacles_keep_the_face_encoding():
    cfg, x0, f = small_config(), start_state([0.5, 2.0, 1.5]), parse_infix("F b")
    assert free_cells(corridor(), cfg.margin) is None  # no obstacles: nothing changes
    m = build(f, corridor(obstacles=[WALL_1]), cfg, x0)
    assert m.free_cells is not None and not m.obstacle_faces
    lo, hi, s = m.free_cells
    assert s.shape == (len(lo), cfg.horizon)
    tri = corridor().regions["tri"]  # a prism with a slanted face: not a box
    m = build(f, corridor(obstacles=[Region("pillar", tri.A, tri.b)]), cfg, x0)
    assert m.free_cells is None and len(m.obstacle_faces) == 1


def test_doorways_force_a_detour_and_the_dense_path_never_enters_a_wall():
    """A straight line at y = 2 hits both walls; the path must go up to y >= 3, then down to y <= 1."""
    w = corridor(obstacles=[WALL_1, WALL_2])
    r = Planner(small_config(horizon=16, dt=1.0, coarse_factor=0), w).plan("F b")
    assert r.ok and r.verified, r.reason
    p = _dense(r)
    for wall in (WALL_1, WALL_2):
        assert not wall.contains(p, -1e-9).any()
    assert p[(p[:, 0] > 3.5) & (p[:, 0] < 4.0), 1].min() >= 3.0 - 1e-6  # first doorway
    assert p[(p[:, 0] > 6.0) & (p[:, 0] < 6.5), 1].max() <= 1.0 + 1e-6  # second doorway


def test_walls_world_plan_end_to_end():
    """F green_room from the first-floor hall: up through the stair opening, in by the door."""
    w = load_world("drone_walls")
    r = Planner(PlannerConfig(world="drone_walls", time_limit=30.0), w).plan("F green_room")  # a loaded CI core
    assert r.ok and r.verified, r.reason
    p = _dense(r)
    assert not any(o.contains(p, -1e-9).any() for o in w.obstacles)
    # regions are closed (world.BOUNDARY_TOL, as the verifier judges): the cheapest plan may stop
    # on the room's face, in its doorway, which a float 4.0000001 would miss without the tolerance
    assert w.regions["green_room"].contains(p, BOUNDARY_TOL).any()
    up = p[(p[:, 2] > 2.9) & (p[:, 2] < 3.1)]  # crossing the first slab: only in the opening
    assert len(up) and (up[:, 1] >= 6.0 - 1e-6).all() and (up[:, 0] > 4.1 - 1e-6).all()
    door = p[(p[:, 0] > 3.9) & (p[:, 0] < 4.1)]  # crossing the hall wall: only in the doorway
    assert len(door) and (door[:, 1] >= 5.5 - 1e-6).all() and (door[:, 1] <= 6.5 + 1e-6).all()

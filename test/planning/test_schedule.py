"""A first schedule for obstacle worlds: free-cell graph x automaton search (planning/schedule.py,
planning/timeline.py, planning/automaton.py) and the planner stage that uses it."""

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlannerConfig, World, load_world
from nl2ltl_ros.planning import planner as planner_module
from nl2ltl_ros.planning import schedule as schedule_module
from nl2ltl_ros.planning.automaton import Buchi
from nl2ltl_ros.planning.cells import cells_holding, free_cells
from nl2ltl_ros.planning.dynamics import start_state
from nl2ltl_ros.planning.schedule import first_schedule, search
from nl2ltl_ros.planning.timeline import move_times, smooth
from nl2ltl_ros.planning.world import Region

START = np.array([2.0, 3.5, 1.5])


def two_rooms() -> World:
    """Two 5 x 4 x 3 m rooms side by side, a 0.2 m wall at x = 5 with one doorway (y 1.5-2.5);
    goal in the east room's far corner, hazard across the straight line from the door to it,
    a and b one in each room, vault buried in the wall (no free point)."""
    box = Region.from_box
    regions = {"goal": box("goal", [8.5, 3.0, 0.5], [9.5, 4.0, 2.5]),
               "hazard": box("hazard", [6.0, 1.2, 0.0], [7.0, 4.0, 3.0]),
               "a": box("a", [1.0, 0.5, 0.5], [2.0, 1.5, 2.5]),
               "b": box("b", [8.0, 0.2, 0.5], [9.0, 1.0, 2.5]),
               "vault": box("vault", [4.92, 0.2, 0.5], [5.08, 1.0, 2.5])}
    obstacles = (box("wall_s", [4.9, 0.0, 0.0], [5.1, 1.5, 3.0]), box("wall_n", [4.9, 2.5, 0.0], [5.1, 4.0, 3.0]))
    return World("two_rooms", np.zeros(3), np.array([10.0, 4.0, 3.0]), regions, obstacles, START)


def cfg(**kw) -> PlannerConfig:
    return PlannerConfig(world="two_rooms", **kw)


def dense(points, per=200):
    return np.vstack([p + np.linspace(0, 1, per)[:, None] * (q - p) for p, q in zip(points[:-1], points[1:])])


def in_cells(world, points, margin=0.02):
    lo, hi = free_cells(world, margin)
    return cells_holding(lo, hi, points).any(axis=1)


def test_path_goes_through_the_doorway_and_every_move_stays_in_one_cell():
    w = two_rooms()
    points, loop, visit = search(parse_infix("F goal"), w, cfg(), START)
    assert loop is None and visit[0] and w.regions["goal"].contains(points[-1], 1e-6)
    lo, hi = free_cells(w, 0.02)
    for p, q in zip(points[:-1], points[1:]):  # a cell holds both ends: the straight move is free
        assert (cells_holding(lo, hi, p[None]) & cells_holding(lo, hi, q[None])).any()
    path = dense(points)
    assert not any(o.contains(path).any() for o in w.obstacles)
    cross = path[np.abs(path[:, 0] - 5.0) < 0.1]
    assert len(cross) and np.all((cross[:, 1] >= 1.5) & (cross[:, 1] <= 2.5))


def test_until_avoids_the_hazard_on_the_way():
    w = two_rooms()
    f = parse_infix("!hazard U goal")
    points, loop, _ = search(f, w, cfg(), START)
    path = dense(points)
    reached = np.flatnonzero(w.regions["goal"].contains(path, 1e-6))[0]
    assert not w.regions["hazard"].contains(path[:reached]).any()
    # without the until the fastest path cuts through the hazard box (so the test can fail)
    direct = dense(search(parse_infix("F goal"), w, cfg(), START)[0])
    assert w.regions["hazard"].contains(direct).any()


def test_recurrence_gives_a_lasso_through_both_rooms():
    w = two_rooms()
    points, loop, _ = search(parse_infix("G F a & G F b"), w, cfg(), START)
    assert loop is not None and np.allclose(points[loop], points[-1])
    cycle = dense(points[loop:])
    assert w.regions["a"].contains(cycle).any() and w.regions["b"].contains(cycle).any()
    assert search(parse_infix("G F a & G F b"), w, cfg(), START, loop="hover") is None  # a, b apart


def test_unreachable_target_gives_no_schedule_and_the_planner_falls_through(monkeypatch):
    w = two_rooms()
    assert search(parse_infix("F vault"), w, cfg(), START) is None
    assert first_schedule(parse_infix("F vault"), w, cfg(), start_state(START)) is None
    calls = []
    monkeypatch.setattr(schedule_module, "first_schedule", lambda *a: calls.append(1) or None)
    r = Planner(cfg(time_limit=30.0), w).plan("F goal", start=START)  # the coarse MILPs plan it
    assert calls and r.ok and r.verified


def test_stamped_schedule_starts_at_the_start_and_stays_in_the_cells():
    w, c = two_rooms(), cfg()
    plan = first_schedule(parse_infix("F goal & F a"), w, c, start_state(START))
    assert plan.states.shape == (c.horizon + 1, 12) and plan.loop_index == c.horizon - 1
    assert np.allclose(plan.states[0, :3], START)
    assert in_cells(w, plan.states[:, :3]).all()
    assert w.regions["goal"].contains(plan.states[:, :3], 1e-6).any()  # a knot rests on each visit
    assert w.regions["a"].contains(plan.states[:, :3], 1e-6).any()


def test_move_times_stop_only_where_an_axis_turns():
    straight = np.array([[0.0, 0, 0], [2, 0, 0], [4, 0, 0]])
    stop = np.array([[0.0, 0, 0], [2, 0, 0], [0, 0, 0]])
    assert move_times(straight, 2.0, 3.0).sum() < move_times(stop, 2.0, 3.0).sum()
    assert np.isclose(move_times(stop, 2.0, 3.0).sum(), 2 * (2 / 2.0 + 2 / 3.0))  # two rest-to-rest runs, cruising
    lo, hi = np.array([[0.0, 0, 0], [0, 0, 0]]), np.array([[4.0, 1, 1], [1, 4, 1]])
    corner = np.array([[3.5, 0.5, 0.5], [0.5, 0.5, 0.5], [0.5, 3.5, 0.5]])
    cut = smooth(corner, lo, hi, {0, 2}, lambda p: [])
    assert np.linalg.norm(np.diff(cut, axis=0), axis=1).sum() <= np.linalg.norm(np.diff(corner, axis=0), axis=1).sum()


def test_automaton_reads_stuttered_words():
    aut = Buchi(parse_infix("!a U b"))
    q0 = aut.start(frozenset())
    assert q0
    a, b, none = frozenset({"a"}), frozenset({"b"}), frozenset()
    ok = {q for q0_ in q0 for q, _ in aut.read(q0_, (none, none, b))}
    assert any(aut.hover_ok(q, b) for q in ok)
    assert not {q for q0_ in q0 for q, _ in aut.read(q0_, (none, a, b))}  # a before b: rejected


def test_no_obstacles_no_schedule():
    w = load_world("drone")
    assert first_schedule(parse_infix("F blue_room"), w, PlannerConfig(), start_state(w.start)) is None


@pytest.mark.timeout(300)
def test_two_floor_visit_in_the_walls_world_is_planned_from_the_schedule(monkeypatch):
    w = load_world("drone_walls")
    stages = []
    real = planner_module.scheduled

    def spy(*a):
        out = real(*a)
        stages.append(type(out).__name__)
        return out

    monkeypatch.setattr(planner_module, "scheduled", spy)
    # two floors up (through both stair openings) and into a room; generous limit for a loaded machine
    r = Planner(PlannerConfig(world="drone_walls", time_limit=60.0), w).plan(
        "G ( purple_room -> F green_room ) & F purple_room", start=[6.0, 4.0, 1.0])
    assert stages == ["Attempt"]  # the schedule stage gave the plan
    assert r.status.value in ("optimal", "feasible") and r.verified
    assert w.regions["purple_room"].contains(r.states[:, :3], 1e-5).any()


def test_many_automata_built_and_dropped_keep_answering():
    # conditions are decoded at construction: automata dropped by the cache leave nothing behind
    names = ["a", "b", "c", "d"]
    for i in range(80):
        x, y = names[i % 4], names[(i + 1 + i // 4) % 4]
        aut = Buchi(parse_infix(f"F ( {x} & F {y} ) & G ! c" if "c" not in (x, y) else f"F {x} & F {y}"))
        q = aut.start(frozenset())
        assert q and not any(aut.hover_ok(s, frozenset()) for s in q)


def test_formulas_whose_automaton_would_be_costly_get_no_schedule():
    """Spot's translation cannot be interrupted within the time limit: a formula over more than
    MAX_ATOMS atoms, or whose automaton has more than MAX_EDGES edges, gets no schedule (the MILP
    stages follow)."""
    from nl2ltl_ros.ltl import parse_infix
    from nl2ltl_ros.planning import PlannerConfig, load_world
    from nl2ltl_ros.planning import automaton, schedule

    world = load_world("drone_walls")
    names = sorted(world.regions)
    many = parse_infix(" & ".join(f"F {n}" for n in names[: schedule.MAX_ATOMS + 1]))
    assert schedule.search(many, world, PlannerConfig(world="drone_walls"), np.asarray(world.start, float)) is None
    old, automaton.MAX_EDGES = automaton.MAX_EDGES, 3
    try:
        automaton.buchi.cache_clear()
        two = parse_infix(f"F {names[0]} & F {names[1]}")
        assert schedule.search(two, world, PlannerConfig(world="drone_walls"), np.asarray(world.start, float)) is None
    finally:
        automaton.MAX_EDGES = old
        automaton.buchi.cache_clear()


def test_a_schedule_longer_than_the_horizon_is_reported_with_what_to_change():
    """The walls patrol's cycle does not fit T·dt = 20 s: no schedule is tried, and the reason tells the
    user the estimate and that a longer horizon or dt may plan it (it does: T = 60 plans it)."""
    world = load_world("drone_walls")
    cfg = PlannerConfig(world="drone_walls", time_limit=1.0, robustness=0.0)  # the schedule's own message
    patrol = parse_infix("G F landmark_1 & G F landmark_3")
    found_s: list = []
    assert first_schedule(patrol, world, cfg, start_state(world.start), found_s) is None
    assert found_s and found_s[0] > cfg.horizon * cfg.dt
    r = Planner(cfg, world).plan(patrol)
    assert not r.ok and "longer horizon or dt" in r.reason and f"about {found_s[0]:.0f} s" in r.reason, r.reason
    longer = PlannerConfig(world="drone_walls", horizon=60)
    assert first_schedule(patrol, world, longer, start_state(world.start)) is not None

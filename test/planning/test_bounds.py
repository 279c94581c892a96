"""The effort lower bound must never exceed a true optimum (else it would cut off plans)."""

import itertools

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning.bounds import legs_cost, sweep_cost, effort_lower_bound
from nl2ltl_ros.planning.dynamics import start_state
from nl2ltl_ros.planning.encoding import build
from nl2ltl_ros.planning.solve import Outcome, solve

from planning_helpers import corridor, small_config


def brute_legs(p0, intervals, n=41):
    best = np.inf
    grids = [np.linspace(lo, hi, n) for lo, hi in intervals]
    for pts in itertools.product(*grids):
        path = np.r_[p0, pts]
        steps = np.diff(path)
        legs, cur, d = [], 0.0, 0
        for s in steps:
            sd = int(np.sign(s))
            if sd and d and sd != d:
                legs.append(cur)
                cur = 0.0
            if sd:
                d, cur = sd, cur + abs(s)
        legs.append(cur)
        best = min(best, sum(np.sqrt(legs)) ** 2)
    return best


@pytest.mark.parametrize("p0, ivs", [
    (0.0, [(1, 2)]), (6.0, [(8, 12), (0, 4)]), (0.0, [(5, 6), (1, 2), (5, 6)]), (3.0, [(2, 4), (0, 1)]),
    (1.0, [(3, 9), (2, 5)]),
])
def test_leg_cost_is_the_minimum_over_paths(p0, ivs):
    assert legs_cost(p0, ivs) <= brute_legs(p0, ivs, n=21 if len(ivs) < 3 else 9) + 1e-9


@pytest.mark.parametrize("text", ["F b", "F ( c & F a )", "! c U b", "F ( c & ! w ) & F a"])
def test_bound_below_the_true_optimum(text):
    w = corridor()
    cfg = small_config(horizon=8, mip_gap=0.0, max_improving_solutions=0)
    f = parse_infix(text)
    x0 = start_state(w.start)
    out = solve(build(f, w, cfg, x0, hover=True, effort_cut=False), cfg, 30.0)
    assert out.outcome is Outcome.OPTIMAL
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt)
    assert 0 < lb <= out.objective + 1e-6


@pytest.mark.parametrize("p0, ivs", [
    (6.0, [(8, 12), (0, 4)]), (0.0, [(5, 6), (1, 2), (3, 4)]), (3.0, [(2, 4), (0, 1), (7, 8)]), (5.0, [(1, 9)]),
])
def test_sweep_cost_is_the_minimum_over_visiting_orders(p0, ivs):
    best = min(brute_legs(p0, list(order), n=9) for order in itertools.permutations(ivs))
    assert sweep_cost(p0, ivs) <= best + 1e-9
    assert sweep_cost(p0, ivs) >= best - 0.5  # and close to it (grid brute force is coarse)


@pytest.mark.parametrize("text, hover", [
    ("F a & F b & F c", True),          # any order: the sweep bound
    ("G F a & G F b", False),           # patrol: the cycle bound, free loop
    ("F b & G F a & G F c", False),
    ("F ( a & F b )", False),           # free-loop form of the ordered bound
    ("G ( a -> F b ) & F a", True),     # a response extends the chain a, b
    ("F G b & G ! c", True),            # reach and stay
    ("G ( a -> F b ) & G ( b -> F a ) & F a", False),  # mutual response: a and b recur (cycle)
])
def test_any_order_and_loop_bounds_below_the_true_optimum(text, hover):
    w = corridor()
    cfg = small_config(horizon=8 if "->" in text else 12, dt=1.5 if "->" in text else 1.0, mip_gap=0.0,
                       max_improving_solutions=0)  # the response MILPs prove optimality slowly
    f = parse_infix(text)
    out = solve(build(f, w, cfg, start_state(w.start), hover=hover, effort_cut=False), cfg, 60.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt, hover=hover)
    assert 0 < lb <= out.objective + 1e-6


@pytest.mark.parametrize("text", ["F a & F b", "F a & F b & F c", "! b U a & F b"])
def test_one_visiting_order_for_all_axes_is_a_tighter_bound_still_below_the_optimum(text):
    """a lies east of the start, b north, c north-east: the sweep bound lets x and y each take
    their own order; a real path takes one, so the shared-order bound is larger and still valid."""
    from nl2ltl_ros.planning import World
    from nl2ltl_ros.planning.world import Region

    regions = {"a": Region.from_box("a", [3, 0, 0], [4, 1, 1]), "b": Region.from_box("b", [0, 3, 0], [1, 4, 1]),
               "c": Region.from_box("c", [3, 3, 0], [4, 4, 1])}
    w = World("square", np.zeros(3), np.array([4.0, 4.0, 1.0]), regions, (), np.array([0.5, 0.5, 0.5]))
    cfg = small_config(horizon=10, dt=1.0, mip_gap=0.0, max_improving_solutions=0)
    f = parse_infix(text)
    out = solve(build(f, w, cfg, start_state(w.start), hover=True, effort_cut=False), cfg, 60.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt, hover=True)
    names = [n for n in "abc" if n in text]
    sweep = sum(sweep_cost(0.5, [(regions[n].box[0][i], regions[n].box[1][i]) for n in names]) for i in range(3))
    assert 2 * sweep / ((cfg.horizon - 1) * cfg.dt) < lb <= out.objective + 1e-6


def test_shared_leg_times_tighten_an_l_shaped_visit_and_stay_below_the_optimum():
    """a lies east of the start (only x must move), b north of a (only y): each axis alone could
    spend the whole duration on its one leg, but the legs share the clock, so the bound is
    2 (sqrt(Dx) + sqrt(Dy))^2 / tau instead of 2 (Dx + Dy) / tau, and still below the MILP optimum."""
    from nl2ltl_ros.planning import World
    from nl2ltl_ros.planning.bounds import _coupled_bound
    from nl2ltl_ros.planning.world import Region

    regions = {"a": Region.from_box("a", [3, 0, 0], [4, 1, 1]), "b": Region.from_box("b", [3, 3, 0], [4, 4, 1])}
    w = World("ell", np.zeros(3), np.array([4.0, 4.0, 1.0]), regions, (), np.array([0.5, 0.5, 0.5]))
    cfg = small_config(horizon=10, dt=1.0, mip_gap=0.0, max_improving_solutions=0)
    tau = (cfg.horizon - 1) * cfg.dt
    dx, dy = 3.0 - 0.5, 3.0 - 1.0  # the gaps: start to a on x, a to b on y
    ivs = (((3.0, 4.0), (3.0, 4.0)), ((0.0, 1.0), (3.0, 4.0)), ((0.0, 1.0), (0.0, 1.0)))
    assert _coupled_bound((0.5, 0.5, 0.5), ivs, tau, True) == pytest.approx(2 * (dx ** 0.5 + dy ** 0.5) ** 2 / tau)
    f = parse_infix("F ( a & F b )")
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt, hover=True)
    assert lb > 2 * (dx + dy) / tau * 1.5  # well above what the per-axis splits give
    out = solve(build(f, w, cfg, start_state(w.start), hover=True, effort_cut=False), cfg, 60.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    assert lb <= out.objective + 1e-6


@pytest.mark.parametrize("text, hover", [
    ("F b", True), ("F b", False), ("F ( a & F b )", True), ("F a & F b", True), ("G ( a -> F b ) & F a", True),
    ("F ( b & F a )", False), ("G F a & G F b", False),
])
def test_the_steps_at_rest_tighten_the_bound_and_it_stays_below_the_optimum(text, hover):
    """The first step from rest (and a hover plan's last step into rest) moves only half as far
    as a step at the peak speed, so the legs get (T-1)·dt - dt (hover) or - dt/2 (free) in all;
    the bound must still be at most the true optimum of the MILP."""
    w = corridor()
    cfg = small_config(horizon=8 if "->" in text else 10, dt=1.5 if "->" in text else 1.0, mip_gap=0.0,
                       max_improving_solutions=0)
    f = parse_infix(text)
    out = solve(build(f, w, cfg, start_state(w.start), hover=hover, effort_cut=False), cfg, 60.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt, hover=hover)
    assert 0 < lb <= out.objective + 1e-6


def test_a_rest_to_rest_move_is_bounded_exactly():
    """From rest at x = 0.5 to b (x >= 7) and hover: the cheapest plan holds one speed V on
    knots 1..T-2, moving (T-2)·dt·V = 6.5 m for an effort of 2V; the bound is that optimum."""
    w = corridor()
    cfg = small_config(horizon=10, dt=1.0, mip_gap=0.0, max_improving_solutions=0)
    f = parse_infix("F b")
    out = solve(build(f, w, cfg, start_state(w.start), hover=True, effort_cut=False), cfg, 60.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt, hover=True)
    assert lb == pytest.approx(2 * 6.5 / ((cfg.horizon - 2) * cfg.dt))
    assert lb <= out.objective + 1e-6
    assert out.objective == pytest.approx(lb, rel=1e-4)


def _square(**boxes):
    from nl2ltl_ros.planning import World
    from nl2ltl_ros.planning.world import Region

    regions = {n: Region.from_box(n, lo, hi) for n, (lo, hi) in boxes.items()}
    return World("square", np.zeros(3), np.array([4.0, 4.0, 1.0]), regions, (), np.array([0.5, 0.5, 0.5]))


def test_windows_of_legs_count_a_climb_that_no_single_leg_shows_and_stay_below_the_optimum():
    """a (east, y <= 1), b (west, y 0-2), c (east, y >= 2): each consecutive pair of boxes
    overlaps in y, so the coupled bound charges y nothing, but from a to c the path climbs 1 m;
    the window bound counts it, and stays at most the MILP optimum."""
    from nl2ltl_ros.planning.bounds import _coupled_bound
    from nl2ltl_ros.planning.windows import window_bound

    w = _square(a=([3, 0, 0], [4, 1, 1]), b=([0, 0, 0], [1, 2, 1]), c=([3, 2, 0], [4, 4, 1]))
    cfg = small_config(horizon=10, dt=1.0, mip_gap=0.0, max_improving_solutions=0)
    tau = (cfg.horizon - 2) * cfg.dt
    ivs = tuple(tuple(tuple(float(v) for v in (w.regions[n].box[0][i], w.regions[n].box[1][i])) for n in "abc")
                for i in range(3))
    start = tuple(float(v) for v in w.start)
    assert window_bound(start, ivs, tau, True) > 1.02 * _coupled_bound(start, ivs, tau, True)
    f = parse_infix("F ( a & F ( b & F c ) )")
    out = solve(build(f, w, cfg, start_state(w.start), hover=True, effort_cut=False), cfg, 60.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt, hover=True)
    assert window_bound(start, ivs, tau, True) <= lb <= out.objective + 1e-6


@pytest.mark.parametrize("text, hover", [
    ("F a & F b & F c & F d", True),            # any order 4: the least over 24 orders
    ("F ( a & F ( b & F ( c & F d ) ) )", True),  # ordered 4
    ("F ( d & F ( b & F a ) )", False),         # free loop: the last window counts once
    ("! d U a & ! c U d & F c", True),          # until chain
    ("G ( a -> F c ) & F a & F d", True),       # a response chain beside a reach
])
def test_window_bounds_stay_below_optimal_plans(text, hover):
    """The window bound on tasks of the planner suite's families, in a small world whose boxes
    touch (the case the windows are for): never above the MILP's optimum."""
    w = _square(a=([3, 0, 0], [4, 1, 1]), b=([0, 0, 0], [1, 2, 1]), c=([3, 2, 0], [4, 4, 1]),
                d=([0, 3, 0], [2, 4, 1]))
    cfg = small_config(horizon=10, dt=1.0, mip_gap=0.0, max_improving_solutions=0, max_acceleration=3.0)
    f = parse_infix(text)
    out = solve(build(f, w, cfg, start_state(w.start), hover=hover, effort_cut=False), cfg, 120.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    lb = effort_lower_bound(f, w, w.start, cfg.horizon, cfg.dt, hover=hover)
    assert 0 < lb <= out.objective + 1e-6

"""Effort limits: the coarse MILP and the fine passes stop after a number of branch-and-bound
nodes and passes, not when a share of the wall clock runs out, so the plan does not depend on
how fast the machine is or how loaded."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlannerConfig
from nl2ltl_ros.planning import solve as solve_module
from nl2ltl_ros.planning.refine import coarse_config
from nl2ltl_ros.planning.bounds import effort_lower_bound
from nl2ltl_ros.planning.encoding import build
from nl2ltl_ros.planning.solve import Outcome, solve, solver_options

from planning_helpers import corridor, small_config

# shares of the 20 s limit far above what the effort limits need, so that only those end the search
# (also on a loaded machine)
ROOMY = dict(coarse_time_share=0.3, refine_time_share=0.3)


def test_the_node_limit_reaches_the_solver():
    assert solver_options(PlannerConfig(max_nodes=7), 1.0)["highs"]["mip_max_nodes"] == 7
    assert "mip_max_nodes" not in solver_options(PlannerConfig(max_nodes=0), 1.0)["highs"]
    assert solver_options(PlannerConfig(solver="gurobi", max_nodes=7), 1.0)["gurobi"]["NodeLimit"] == 7
    assert PlannerConfig().coarse_max_nodes > 0 and PlannerConfig().pass_max_nodes > 0  # the defaults use them
    with pytest.raises(ValueError):
        PlannerConfig(max_nodes=-1)


def test_the_coarse_plan_carries_the_coarse_node_limit():
    cfg = small_config(horizon=40, dt=0.5, coarse_factor=4, coarse_max_nodes=33, max_nodes=0)
    assert coarse_config(cfg, parse_infix("F ( a & F ( b ) )")).max_nodes == 33


def _record_solves(monkeypatch):
    calls = []
    real = solve_module.solve

    def spy(model, cfg, time_limit, target=math.nan):
        calls.append((cfg.horizon, cfg.max_nodes, cfg.mip_gap, target))
        return real(model, cfg, time_limit, target)

    monkeypatch.setattr(solve_module, "solve", spy)
    return calls


def test_coarse_milp_and_fine_passes_stop_at_their_node_limits(monkeypatch):
    calls = _record_solves(monkeypatch)
    cfg = small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.0, max_improving_solutions=0, **ROOMY,
                       coarse_max_nodes=40, pass_max_nodes=3, refine_passes=5)
    r = Planner(cfg, corridor()).plan("F a & F b")
    assert r.ok and r.verified and "coarse-to-fine" in r.reason, r.reason
    coarse = [c for c in calls if c[0] < 24]
    fine = [c for c in calls if c[0] == 24]
    assert coarse and all(c[1] == 40 for c in coarse)
    assert fine and all(c[1] == 3 for c in fine)  # the snap and every local-search pass


@pytest.mark.parametrize("passes", [0, 1])
def test_the_local_search_runs_at_most_refine_passes_passes(monkeypatch, passes):
    calls = _record_solves(monkeypatch)
    cfg = small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.0, max_improving_solutions=0, **ROOMY,
                       refine_passes=passes)  # mip_gap 0: never certified, so only the cap stops it early
    r = Planner(cfg, corridor()).plan("F a & F b")
    assert r.ok and r.verified, r.reason
    fine = [c for c in calls if c[0] == 24]
    assert 1 <= len(fine) <= 1 + passes  # the snap, then at most `passes` windowed passes


def test_the_plan_does_not_follow_the_time_shares_when_the_effort_limits_end_the_search():
    """Shares 0.3 and 0.45 of a 120 s limit are both far more than the effort limits need here (a
    pass takes about a second at load 10), so the same nodes are searched and the same plan comes
    back (HiGHS with one thread is deterministic); the same request twice gives the same plan too."""
    base = small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.05, max_improving_solutions=0,
                        time_limit=120.0, coarse_max_nodes=30, pass_max_nodes=1, refine_passes=2)
    text = "F ( b & F ( a ) ) & F c"
    plans = [Planner(base.replace(coarse_time_share=s, refine_time_share=s), corridor()).plan(text)
             for s in (0.3, 0.3, 0.45)]
    assert all(p.ok and p.verified and "coarse-to-fine" in p.reason for p in plans), [p.reason for p in plans]
    assert len({round(p.objective, 9) for p in plans}) == 1, [p.objective for p in plans]
    assert len({p.loop_index for p in plans}) == 1


def test_the_objective_target_reaches_the_solver():
    assert solver_options(PlannerConfig(), 1.0, target=2.5)["highs"]["objective_target"] == 2.5
    assert "objective_target" not in solver_options(PlannerConfig(), 1.0)["highs"]
    assert solver_options(PlannerConfig(solver="gurobi"), 1.0, target=2.5)["gurobi"]["BestObjStop"] == 2.5


def test_a_solve_with_a_target_stops_at_the_first_plan_that_good():
    """HiGHS ends with 'Reached objective target' at the first incumbent under the target: that is a
    plan (FEASIBLE, polished), not a failure; without the target the same model is solved to its gap."""
    cfg = small_config(horizon=12, dt=1.0, mip_gap=0.0, max_improving_solutions=0, coarse_factor=0)
    world, x0 = corridor(), np.r_[corridor().start, np.zeros(9)]
    formula = parse_infix("F ( a & F ( b ) ) & F c")
    full = solve(build(formula, world, cfg, x0, hover=True), cfg, 20.0)
    assert full.outcome is Outcome.OPTIMAL
    loose = solve(build(formula, world, cfg, x0, hover=True), cfg, 20.0, target=1e6)
    assert loose.outcome is Outcome.FEASIBLE and "target" in loose.message.lower(), loose.message
    assert full.objective * (1 - 1e-6) <= loose.objective <= 1e6 and loose.X.shape == full.X.shape


def test_fine_passes_stop_where_the_plan_would_be_certified(monkeypatch):
    """The snap and the local-search passes get the objective at which :func:`certify` calls a plan
    optimal (effort bound x (1 + mip_gap)); the coarse MILP, whose plan is not the answer, gets none."""
    calls = _record_solves(monkeypatch)
    # robustness 0: the bound below is the original world's (with a margin the planner bounds the rewritten problem)
    cfg = small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.2, max_improving_solutions=0, **ROOMY,
                       robustness=0.0)
    world = corridor()
    r = Planner(cfg, world).plan("F a & F b")
    assert r.ok and r.verified and "coarse-to-fine" in r.reason, r.reason
    lb = effort_lower_bound(parse_infix("F a & F b"), world, world.start, 24, 0.5, hover=r.loop_index == 23)
    fine = [c for c in calls if c[0] == 24]
    assert fine and all(c[3] == pytest.approx(lb * 1.2, rel=1e-6) for c in fine), (fine, lb)
    assert all(math.isnan(c[3]) for c in calls if c[0] < 24)
    if r.status.value == "optimal":
        assert r.objective <= lb * 1.2 * (1 + 1e-6)

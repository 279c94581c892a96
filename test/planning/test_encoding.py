"""Each operator's encoding on the corridor world: satisfiable cases give verified
plans that really do what the formula says; unsatisfiable ones are proven so by
the solver (pre-checks bypassed where noted)."""

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.ltl.trace import evaluate
from nl2ltl_ros.planning import Planner, PlanStatus
from nl2ltl_ros.planning.dynamics import start_state
from nl2ltl_ros.planning.encoding import build, polarity
from nl2ltl_ros.planning.solve import Outcome, solve
from nl2ltl_ros.planning.verify import verify_plan

from planning_helpers import corridor, small_config


def plan(text, **kw):
    w = corridor()
    r = Planner(small_config(**kw), w).plan(text)
    return w, r


def knot_trace(w, r):
    return w.valuations(r.positions[:-1])


@pytest.mark.parametrize("text", [
    "F a", "F ( a & F b )", "X X ( ! a )", "F b & G ! c", "! b U a", "F G a", "F tri",
    "( ! a U b ) | F c", "G ( a -> F b ) & F a", "F ( b & ! w )",
    "! b U ( ! w U c )", "( ! b U a ) U c", "G F a",
])
def test_satisfiable_formulas_give_verified_plans(text):
    w, r = plan(text)
    assert r.status in (PlanStatus.OPTIMAL, PlanStatus.FEASIBLE), r.reason
    assert r.verified and not r.violations
    assert r.states.shape == (11, 12) and r.inputs.shape == (10, 6) and r.times.shape == (11,)
    assert np.allclose(r.states[-1], r.states[r.loop_index], atol=1e-5)
    assert evaluate(parse_infix(text), knot_trace(w, r), loop_start=r.loop_index)


def test_globally_keeps_the_whole_path_inside():
    w, r = plan("G ! b & F ( a & X X ( ! a ) )")
    assert r.ok
    assert not any("b" in v for v in knot_trace(w, r))


def test_gf_needs_a_real_loop():
    w, r = plan("G F a & G F c", horizon=14, max_improving_solutions=1)
    assert r.ok, r.reason
    trace = knot_trace(w, r)
    loop = trace[r.loop_index:]
    assert r.loop_index < 13 and any("a" in v for v in loop) and any("c" in v for v in loop)
    _, hover_only = plan("G F a & G F c", horizon=14, loop="hover")
    assert hover_only.status is PlanStatus.INFEASIBLE


@pytest.mark.parametrize("text", [
    "F b",                # 6.5 m away, 3 steps of 1 s at <= 2 m/s
    "! w U b",            # b lies behind the wall slab w
    "( ! w U a ) U b",    # nested U: still has to cross w before b
    "! a U ( ! w U b )",  # nested on the right
    "F ( a & X b )",      # a and b 4 m apart: not in one step
])
def test_unsatisfiable_formulas_are_proven_infeasible_by_the_solver(text):
    w = corridor()
    cfg = small_config(horizon=3 if text == "F b" else 10, time_limit=20.0)
    model = build(parse_infix(text), w, cfg, start_state(w.start), hover=False)
    out = solve(model, cfg, cfg.time_limit)
    assert out.outcome is Outcome.INFEASIBLE, out.message


def test_wall_is_not_jumped_between_knots():
    """``! w U b`` without the Bezier segment constraints: knots can hop over the
    1 m wall in one 1 s step; the dense verifier must catch it.  With them the
    solver proves it impossible, and the planner's pre-check says why."""
    w = corridor()
    f = parse_infix("! w U b")
    cfg = small_config(segment_constraints=False)
    x0 = start_state(w.start)
    out = solve(build(f, w, cfg, x0, hover=True), cfg, cfg.time_limit)
    assert out.outcome in (Outcome.OPTIMAL, Outcome.FEASIBLE)
    states, inputs = out.X.T, out.U.T
    assert evaluate(f, w.valuations(states[:-1, :3]), loop_start=cfg.horizon - 1)  # knots look fine
    violations = verify_plan(f, w, cfg, states, inputs, cfg.horizon - 1, x0)
    assert any("corner cutting" in v for v in violations)
    with_segments = solve(build(f, w, small_config(), x0, hover=True), cfg, cfg.time_limit)
    assert with_segments.outcome is Outcome.INFEASIBLE
    _, r = plan("! w U b")
    assert r.status is PlanStatus.INFEASIBLE and "path" in r.reason


def test_binaries_grow_linearly_with_horizon():
    w = corridor()
    f = parse_infix("F ( a & F b ) & G ! c")
    counts = [build(f, w, small_config(horizon=t), start_state(w.start)).num_binaries for t in (10, 20, 40)]
    assert counts[1] - counts[0] == (counts[2] - counts[1]) / 2 and counts[0] > 0


def test_polarity():
    assert polarity(parse_infix("F a & ! ( b U ! c ) & ( a -> d )")) == {
        "a": {1, -1}, "b": {-1}, "c": {1}, "d": {1}}

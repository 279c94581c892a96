"""Statuses and messages of the planner facade, verification of corrupted plans,
time limits, and the ``plan`` CLI."""

import json
import time

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlannerConfig, PlanStatus
from nl2ltl_ros.planning.dynamics import rollout, start_state
from nl2ltl_ros.planning.verify import verify_plan

from planning_helpers import corridor, small_config


@pytest.fixture(scope="module")
def good():
    w = corridor()
    cfg = small_config()
    r = Planner(cfg, w).plan("F ( a & F b )")
    assert r.ok and r.verified
    return w, cfg, r


def test_verifier_accepts_the_plan_and_catches_corruptions(good):
    w, cfg, r = good
    f, x0 = parse_infix("F ( a & F b )"), start_state(w.start)
    assert verify_plan(f, w, cfg, r.states, r.inputs, r.loop_index, x0) == []
    bad = r.states.copy()
    bad[4, 0] += 0.5  # a teleport: breaks the dynamics
    assert any(v.startswith("dynamics") for v in verify_plan(f, w, cfg, bad, r.inputs, r.loop_index, x0))
    still = np.zeros_like(r.inputs)  # consistent dynamics, but never reaches a or b
    v = verify_plan(f, w, cfg, rollout(x0, still, cfg.dt), still, cfg.horizon - 1, x0)
    assert v == ["formula: false on the knot trace (lasso)"]
    fast = r.inputs * 0 + 2.0  # saturating push: leaves the map and exceeds the speed limit
    v = verify_plan(f, w, cfg, rollout(x0, fast, cfg.dt), fast, 0, x0)
    assert any("velocity" in m for m in v) and any("leaves the map" in m for m in v)


def test_unknown_ap_is_an_error_without_a_model():
    r = Planner(small_config(), corridor()).plan("F ( a & F kitchen )")
    assert r.status is PlanStatus.ERROR and "kitchen" in r.reason
    assert r.num_variables == 0  # refused before any MILP was built


def test_malformed_formula_reports_the_position():
    r = Planner(small_config(), corridor()).plan("F ( a & ")
    assert r.status is PlanStatus.ERROR and "malformed" in r.reason and "position 8" in r.reason


@pytest.mark.parametrize("text, words", [
    ("F a & G b", "start"),            # start not in the G region
    ("G ! a & F ( a & c )", "no point"),  # a and c are disjoint
    ("F ( c & ! w & ! c )", "no point"),
    ("a U b", "start"),
])
def test_obviously_unsatisfiable_is_infeasible_fast(text, words):
    r = Planner(small_config(), corridor()).plan(text)
    assert r.status is PlanStatus.INFEASIBLE and words in r.reason
    assert r.num_variables == 0  # decided by a pre-check, no MILP built


def test_bad_start():
    p = Planner(small_config(), corridor())
    assert p.plan("F a", start=[20, 0, 0]).status is PlanStatus.ERROR
    assert "outside the map" in p.plan("F a", start=[20, 0, 0]).reason
    assert p.plan("F a", start=[1, 2]).status is PlanStatus.ERROR


def test_time_limit_is_honoured():
    cfg = small_config(horizon=60, dt=0.25, time_limit=1.0, max_improving_solutions=0, mip_gap=0.0)
    t = time.perf_counter()
    r = Planner(cfg, corridor()).plan("G F a & G F b & G F c & G ! w")
    elapsed = time.perf_counter() - t
    assert elapsed < 6.0  # the limit is 1 s; a loaded CI core adds set-up time, not a whole solve
    assert r.status in (PlanStatus.TIMEOUT, PlanStatus.FEASIBLE, PlanStatus.INFEASIBLE), r.reason
    if r.status is PlanStatus.FEASIBLE:
        assert r.verified and "limit" in r.reason


def test_result_to_dict_is_json(good):
    d = json.loads(json.dumps(good[2].to_dict()))
    assert d["status"] in ("optimal", "feasible") and len(d["states"]) == 11 and len(d["inputs"]) == 10
    r = Planner(small_config(), corridor()).plan("F nowhere")
    assert json.loads(json.dumps(r.to_dict()))["objective"] is None


def test_plan_cli_drone(capsys):
    from nl2ltl_ros.cli import main

    rc = main(["plan", "--world", "drone", "--formula", "F ( blue_room )", "--horizon", "10", "--dt", "1.0",
               "--json"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["status"] in ("optimal", "feasible") and out["verified"]
    assert main(["plan", "--formula", "F ( kitchen )"]) == 2
    assert "kitchen" in capsys.readouterr().out
    assert main(["plan", "--formula", "F ( blue_room ) & G ( green_room )"]) == 1
    for factor in ("0", "4"):
        assert main(["plan", "--formula", "F ( blue_room & F ( green_room ) )", "--horizon", "20",
                     "--coarse-factor", factor]) == 0
        shown = capsys.readouterr().out
        assert ("coarse-to-fine" in shown) is (factor == "4"), shown


def test_concurrent_calls_from_threads():
    from concurrent.futures import ThreadPoolExecutor

    planner = Planner(small_config(horizon=8), corridor())
    texts = ["F a", "F ( c & ! w )", "F a & G b", "F ( a & F c )"]
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(planner.plan, texts))
    assert [r.status.ok for r in results] == [True, True, False, True]
    assert all(r.verified for r in results if r.ok)


def test_cbc_and_unavailable_gurobi():
    p = Planner(small_config(solver="cbc", max_improving_solutions=0), corridor())
    assert p.plan("F ( a & F c )").ok
    assert Planner(small_config(solver="cbc", horizon=3), corridor()).plan("F b").status is PlanStatus.INFEASIBLE
    r = Planner(small_config(solver="gurobi"), corridor()).plan("F a")
    assert r.status in (PlanStatus.ERROR, PlanStatus.OPTIMAL, PlanStatus.FEASIBLE)
    if r.status is PlanStatus.ERROR:
        assert "gurobi" in r.reason


def test_spot_compact_syntax_is_split_against_the_world():
    from nl2ltl_ros.planning import Planner, PlannerConfig

    planner = Planner(PlannerConfig(world="drone", horizon=12, time_limit=20.0))
    res = planner.plan("F(landmark_1 & Fred_room)")  # Spot's str() of F(landmark_1 & F(red_room))
    assert "unknown" not in res.reason
    res = planner.plan("F(Fpink_room)")
    assert res.status.value == "error" and "pink_room" in res.reason


def test_a_returned_point_is_checked_against_the_constraints():
    """cbc reports no primal status at a time limit: the point itself decides FEASIBLE vs TIMEOUT."""
    import casadi as ca

    from nl2ltl_ros.planning.dynamics import start_state
    from nl2ltl_ros.planning.encoding import build
    from nl2ltl_ros.planning.solve import _satisfies_constraints

    world, cfg = corridor(), small_config(horizon=6)
    model = build(parse_infix("F ( b )"), world, cfg, start_state(world.start), hover=True)
    model.opti.solver("highs", {"highs": {"output_flag": False}})
    sol = model.opti.solve()
    assert _satisfies_constraints(model, sol.value)
    zeros = [model.opti.x == ca.DM.zeros(model.opti.nx)]  # the origin: start state violated
    assert not _satisfies_constraints(model, lambda e: model.opti.value(e, zeros))
    half = [model.opti.x == 0.5 * sol.value(model.opti.x)]
    assert not _satisfies_constraints(model, lambda e: model.opti.value(e, half))


def test_cbc_time_limit_with_an_incumbent_is_feasible_not_timeout():
    cfg = PlannerConfig(world="drone", horizon=40, solver="cbc", time_limit=4.0, coarse_factor=0, mip_gap=0.0)
    r = Planner(cfg).plan("~ ( green_room ) U ( orange_room )")
    assert r.status in (PlanStatus.FEASIBLE, PlanStatus.OPTIMAL), r.reason
    assert r.verified


def test_spot_only_operators_are_read_as_the_planner_node_reads_them():
    """`W` (and M, R, <->, xor) are Spot syntax our infix lacks: `plan` reads them as planner_node does,
    rewritten into the core's operators; an operator outside LTL is an error, not an exception."""
    from nl2ltl_ros.planning import Planner, PlannerConfig, PlanStatus
    from nl2ltl_ros.planning.results import ErrorKind

    planner = Planner(PlannerConfig(horizon=10, time_limit=10.0))
    weak = planner.plan("F(blue_room) & (!red_room W blue_room)")
    assert weak.status in (PlanStatus.OPTIMAL, PlanStatus.FEASIBLE) and weak.verified, weak.reason
    assert "W" not in weak.formula and "U" in weak.formula  # a W b = a U b | G a
    bad = planner.plan("{blue_room[*2]}")  # a SERE: not LTL
    assert bad.status is PlanStatus.ERROR and bad.error_kind is ErrorKind.MALFORMED_FORMULA, bad.reason
    typo = planner.plan("F ( blue_room & ")
    assert typo.status is PlanStatus.ERROR and "position" in typo.reason

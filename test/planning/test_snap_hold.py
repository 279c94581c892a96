"""The snap's held memberships (refine.hold_schedule): only the switch times of a plan may move."""

from __future__ import annotations

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlanStatus
from nl2ltl_ros.planning.dynamics import start_state
from nl2ltl_ros.planning.encoding import build
from nl2ltl_ros.planning.refine import _held, hold_schedule, restrict_to_schedule
from nl2ltl_ros.planning.results import PlanResult
from nl2ltl_ros.planning.solve import Outcome, solve

from planning_helpers import corridor, small_config


def test_held_marks_the_steps_a_flag_holds_on_both_sides():
    flags = np.array([0, 1, 1, 1, 1, 1, 0, 1, 1], bool)
    assert _held(flags, 0).tolist() == flags.astype(float).tolist()
    assert _held(flags, 1).tolist() == [0, 0, 1, 1, 1, 0, 0, 0, 1]  # the window is clipped at the horizon end
    assert _held(flags, 2).tolist() == [0, 0, 0, 1, 0, 0, 0, 0, 0]
    assert _held(np.ones((2, 4), bool), 3).tolist() == [[1.0] * 4] * 2  # per row (faces × steps)


def _early_plan(cfg, world) -> PlanResult:
    """Knot positions that reach b (x 7-9) by knot 11 and stay: earlier than the least-effort arrival."""
    T = cfg.horizon
    x = np.concatenate([np.linspace(0.5, 8.0, 13), np.full(T + 1 - 13, 8.0)])
    states = np.zeros((T + 1, 12))
    states[:, 0], states[:, 2] = x, 1.5
    states[:, 1] = np.minimum(2.0 + 0.5 * np.arange(T + 1), 3.0)  # from the start (y = 2) to y = 3, beside c (y 0-2)
    return PlanResult(PlanStatus.FEASIBLE, "", states=states, inputs=np.zeros((T, 6)), loop_index=T - 1, horizon=T)


@pytest.mark.parametrize("hold", [0, 2])
def test_a_held_snap_keeps_the_plan_inside_away_from_its_switches(hold):
    """The snap of an early-arriving plan may arrive later (less effort) only within ``hold`` steps of
    its arrival; without the hold it arrives as late as the optimum allows."""
    world = corridor()
    cfg = small_config(horizon=24, dt=0.5, coarse_factor=0, mip_gap=0.0, max_improving_solutions=0)
    f = parse_infix("F b & G ! c")
    plan = _early_plan(cfg, world)
    model = build(f, world, cfg, start_state(world.start), hover=True)
    restrict_to_schedule(model, plan, world, cfg, 0)
    if hold:
        hold_schedule(model, plan, world, cfg, hold)
    out = solve(model, cfg, 60.0)
    assert out.outcome is Outcome.OPTIMAL, out.message
    inside_b = world.regions["b"].contains(out.X[:3].T[: cfg.horizon], 1e-6)
    held = _held(world.regions["b"].contains(plan.states[: cfg.horizon, :3], 1e-6), 2).astype(bool)
    assert held.sum() >= 8
    if hold:
        assert inside_b[held].all()  # kept where the plan was inside on every step within ±2
        c = world.regions["c"]
        assert not c.contains(out.X[:3].T, 0.0).any()  # and outside c by the held faces
    else:
        assert not inside_b[held].all()  # free, the least-effort snap arrives later


def test_the_planner_snaps_again_without_the_hold_when_it_leaves_no_plan(monkeypatch):
    """Holding memberships only adds constraints; when they leave no plan the snap runs once more
    with the upper bounds alone, so the hold never costs a plan."""
    from nl2ltl_ros.planning import planner as planner_module

    holds = []

    def impossible(model, plan, world, cfg, hold):
        holds.append(hold)
        model.opti.subject_to(model.X[0, 0] >= world.upper[0] + 1.0)  # no plan at all with the hold

    monkeypatch.setattr(planner_module, "hold_schedule", impossible)
    calls = []
    real = Planner._solve

    def spy(self, *a, **kw):
        out = real(self, *a, **kw)
        calls.append((kw.get("width"), kw.get("hold", 0), out.outcome))
        return out

    monkeypatch.setattr(Planner, "_solve", spy)
    cfg = small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.0, snap_hold=3)
    r = Planner(cfg, corridor()).plan("F ( b & F ( a ) )")
    assert holds == [3]
    snaps = [c for c in calls if c[0] == 0]
    assert snaps[0][1:] == (3, Outcome.INFEASIBLE) and snaps[1][1] == 0 and snaps[1][2] is not Outcome.INFEASIBLE
    assert r.ok and r.verified and "coarse-to-fine" in r.reason, r.reason

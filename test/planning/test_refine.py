"""Coarse-to-fine planning: the shortcut must give verified plans near the optimum, and never cost a plan."""

from __future__ import annotations

import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlanStatus
from nl2ltl_ros.planning import planner as planner_module
from nl2ltl_ros.planning.refine import coarse_config

from planning_helpers import corridor, small_config


def test_coarse_config_keeps_the_duration_and_skips_what_it_cannot_help():
    cfg = small_config(horizon=40, dt=0.5, coarse_factor=4)
    c = coarse_config(cfg, parse_infix("F ( a & F ( b ) )"))
    assert (c.horizon, c.coarse_factor) == (10, 0)
    assert c.horizon * c.dt == pytest.approx(cfg.horizon * cfg.dt)
    assert c.time_limit < cfg.time_limit
    assert coarse_config(cfg.replace(coarse_factor=0), parse_infix("F a")) is None
    assert coarse_config(cfg.replace(coarse_factor=1), parse_infix("F a")) is None
    assert coarse_config(cfg.replace(horizon=16), parse_infix("F a")) is None  # 4 coarse steps: too few
    assert coarse_config(cfg, parse_infix("F ( a & X ( b ) )")) is None  # X counts steps


@pytest.mark.parametrize("text", ["F ( b & F ( a ) )", "! ( c ) U ( b )", "F ( a & ! ( c ) ) & F ( b )"])
def test_coarse_to_fine_plans_are_verified_and_near_the_optimum(text):
    world = corridor()
    cfg = small_config(horizon=24, dt=0.5, max_improving_solutions=0, mip_gap=0.0, coarse_factor=4)
    fast = Planner(cfg, world).plan(text)
    exact = Planner(cfg.replace(coarse_factor=0), world).plan(text)
    assert exact.status is PlanStatus.OPTIMAL, exact.reason
    assert fast.ok and fast.verified and "coarse-to-fine" in fast.reason, fast.reason
    # it solves a restriction of the same MILP: never better than the optimum, and close to it here
    assert exact.objective * (1 - 1e-6) - 1e-6 <= fast.objective <= 1.5 * exact.objective + 1e-6
    if fast.status is PlanStatus.OPTIMAL:
        assert "lower bound" in fast.reason


def test_a_failed_shortcut_falls_back_to_the_full_milp(monkeypatch):
    calls = []

    def impossible(model, coarse, world, cfg):
        calls.append(coarse.horizon)
        model.opti.subject_to(model.X[0, 0] >= world.upper[0] + 1.0)  # no fine plan near this schedule

    monkeypatch.setattr(planner_module, "restrict_to_schedule", impossible)
    r = Planner(small_config(horizon=24, dt=0.5, coarse_factor=4), corridor()).plan("F ( b & F ( a ) )")
    assert calls == [6]
    assert r.ok and r.verified and "coarse-to-fine" not in r.reason, r.reason


def test_a_failed_coarse_plan_falls_back_too(monkeypatch):
    monkeypatch.setattr(planner_module, "restrict_to_schedule",
                        lambda *a: pytest.fail("no restriction without a coarse plan"))
    real = planner_module.coarse_config
    # a coarse plan that cannot move fast enough to reach b: proven infeasible, though the fine one is not
    def slow_coarse(cfg, f):
        c = real(cfg, f)
        return c.replace(max_velocity=0.05) if c is not None else None

    monkeypatch.setattr(planner_module, "coarse_config", slow_coarse)
    r = Planner(small_config(horizon=24, dt=0.5, coarse_factor=4), corridor()).plan("F ( b )")
    assert r.ok and r.verified and "coarse-to-fine" not in r.reason, r.reason

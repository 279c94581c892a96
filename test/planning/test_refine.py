"""Coarse-to-fine planning: the shortcut must give verified plans near the optimum, and never cost a plan."""

from __future__ import annotations

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.planning import Planner, PlanStatus
from nl2ltl_ros.planning import planner as planner_module
from nl2ltl_ros.planning import refine as refine_module
from nl2ltl_ros.planning.dynamics import DOUBLE_INTEGRATOR
from nl2ltl_ros.planning.refine import coarse_config, resample
from nl2ltl_ros.planning.verify import verify_plan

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


def test_without_obstacles_a_coarser_hover_plan_is_tried_first_and_pays_the_long_retry():
    from nl2ltl_ros.planning.refine import coarse_configs

    f = parse_infix("F ( a & F ( b ) )")
    cfg = small_config(horizon=40, dt=0.5, coarse_factor=4)
    (first, retry1), (second, retry2) = coarse_configs(cfg, f, corridor())
    assert (first.horizon, first.loop, retry1) == (5, "hover", False)  # 5 steps of 4 s, no second try
    assert (second.horizon, second.loop, retry2) == (10, cfg.loop, True)
    assert first.horizon * first.dt == pytest.approx(cfg.horizon * cfg.dt)
    assert [c.horizon for c, _ in coarse_configs(cfg.replace(coarser_first=False), f, corridor())] == [10]
    assert [c.horizon for c, _ in coarse_configs(cfg.replace(loop="free"), f, corridor())] == [10]
    assert [c.horizon for c, _ in coarse_configs(cfg.replace(horizon=24), f, corridor())] == [6]  # 3 steps: too few


@pytest.mark.parametrize("text", ["F ( b & F ( a ) )", "! ( c ) U ( b )", "F ( a & ! ( c ) ) & F ( b )"])
def test_coarse_to_fine_plans_are_verified_and_near_the_optimum(text):
    world = corridor()
    cfg = small_config(horizon=24, dt=0.5, max_improving_solutions=0, mip_gap=0.0, coarse_factor=4)
    fast = Planner(cfg, world).plan(text)
    exact = Planner(cfg.replace(coarse_factor=0, time_limit=120.0), world).plan(text)  # proof: slow at load 8+
    assert exact.status is PlanStatus.OPTIMAL, exact.reason
    assert fast.ok and fast.verified and "coarse-to-fine" in fast.reason, fast.reason
    # it solves a restriction of the same MILP: never better than the optimum, and close to it here
    assert exact.objective * (1 - 1e-6) - 1e-6 <= fast.objective <= 1.5 * exact.objective + 1e-6
    if fast.status is PlanStatus.OPTIMAL:
        assert "lower bound" in fast.reason


def test_resample_keeps_the_coarse_path_and_effort():
    """A coarse input held for rho fine steps is the same ZOH path: the fine plan verifies, costs
    the same effort, and loops back at rho times the coarse loop (a hover stays a hover)."""
    world = corridor()
    cfg = small_config(horizon=24, dt=0.5, coarse_factor=4)
    text = "F ( b & F ( a ) )"
    coarse = Planner(coarse_config(cfg, parse_infix(text)), world).plan(text)
    assert coarse.ok, coarse.reason
    states, inputs, loop = resample(coarse, cfg, DOUBLE_INTEGRATOR)
    assert states.shape == (25, 12) and inputs.shape == (24, 6)
    assert np.allclose(states[::4], coarse.states, atol=1e-6)  # every 4th fine knot is a coarse knot
    assert np.abs(inputs).sum() * cfg.dt == pytest.approx(coarse.objective, rel=1e-6)
    assert loop == (cfg.horizon - 1 if coarse.loop_index == coarse.horizon - 1 else 4 * coarse.loop_index)
    assert verify_plan(parse_infix(text), world, cfg, states, inputs, loop, states[0]) == []
    assert resample(coarse, cfg.replace(horizon=26), DOUBLE_INTEGRATOR) is None  # 26 is not a multiple of 6


def test_a_failed_fine_milp_keeps_the_resampled_coarse_plan(monkeypatch):
    """When no fine MILP near the schedule has a plan, the resampled coarse plan is returned
    (verified, a coarse-to-fine plan), not a timeout or a full MILP."""
    calls = []

    def impossible(model, coarse, world, cfg, width=None):
        calls.append(width)
        model.opti.subject_to(model.X[0, 0] >= world.upper[0] + 1.0)  # no fine plan near this schedule

    monkeypatch.setattr(planner_module, "restrict_to_schedule", impossible)
    r = Planner(small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.0), corridor()).plan("F ( b & F ( a ) )")
    assert calls and calls[0] == 0  # the step-by-step snap first
    assert r.ok and r.verified and "coarse-to-fine" in r.reason, r.reason


def test_local_search_never_returns_worse_than_its_seed(monkeypatch):
    """Each pass starts from the best plan so far and only a better plan replaces it."""
    seeds, passes = [], []
    real_seed, real_improve = Planner._seed, Planner._improve

    def seed(self, *a, **kw):
        out = real_seed(self, *a, **kw)
        seeds.append(out.objective)
        return out

    def improve(self, formula, cfg, x0, hover, best, *rest):
        out = real_improve(self, formula, cfg, x0, hover, best, *rest)
        passes.append(out.objective)
        return out

    monkeypatch.setattr(Planner, "_seed", seed)
    monkeypatch.setattr(Planner, "_improve", improve)
    r = Planner(small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.0), corridor()).plan("F a & F b")
    assert r.ok and r.verified, r.reason
    assert len(seeds) == len(passes) == 1 and passes[0] <= seeds[0] + 1e-9
    assert r.objective == pytest.approx(passes[0])


def test_without_a_resampled_plan_a_failed_shortcut_falls_back_to_the_full_milp(monkeypatch):
    calls = []

    def impossible(model, coarse, world, cfg, width=None):
        calls.append(coarse.horizon)
        model.opti.subject_to(model.X[0, 0] >= world.upper[0] + 1.0)  # no fine plan near this schedule

    monkeypatch.setattr(planner_module, "restrict_to_schedule", impossible)
    monkeypatch.setattr(planner_module, "resample", lambda *a: None)
    r = Planner(small_config(horizon=24, dt=0.5, coarse_factor=4), corridor()).plan("F ( b & F ( a ) )")
    assert calls == [6]
    assert r.ok and r.verified and "coarse-to-fine" not in r.reason, r.reason


def test_a_failed_coarse_plan_falls_back_too(monkeypatch):
    monkeypatch.setattr(planner_module, "restrict_to_schedule",
                        lambda *a: pytest.fail("no restriction without a coarse plan"))
    real = refine_module.coarse_config
    # a coarse plan that cannot move fast enough to reach b: proven infeasible, though the fine one is not
    def slow_coarse(cfg, f):
        c = real(cfg, f)
        return c.replace(max_velocity=0.05) if c is not None else None

    monkeypatch.setattr(refine_module, "coarse_config", slow_coarse)
    r = Planner(small_config(horizon=24, dt=0.5, coarse_factor=4), corridor()).plan("F ( b )")
    assert r.ok and r.verified and "coarse-to-fine" not in r.reason, r.reason


def test_a_cheaper_pass_plan_that_fails_verification_does_not_replace_the_verified_seed(monkeypatch):
    """Seen on a random start: a pass's plan overshot into a region between knots where the MILP's
    step semantics for a two-sided atom assumed otherwise; the planner returned ERROR although the
    seed it started from was verified.  Here every fine pass returns a cheaper plan that goes nowhere."""
    from nl2ltl_ros.planning.solve import Outcome, SolveOutcome

    real_solve = Planner._solve
    bad = []

    def cheaper_but_wrong(self, formula, cfg, x0, hover, deadline, timing, coarse=None, width=None, **kw):
        out = real_solve(self, formula, cfg, x0, hover, deadline, timing, coarse, width, **kw)
        if coarse is None or cfg.horizon != 24:
            return out
        X = np.repeat(np.asarray(x0, float)[:, None], cfg.horizon + 1, axis=1)  # hovers at the start
        bad.append(SolveOutcome(Outcome.FEASIBLE, "stub", 0.0, X, np.zeros((6, cfg.horizon)), out.lam, 1e-3))
        return bad[-1]

    monkeypatch.setattr(Planner, "_solve", cheaper_but_wrong)
    r = Planner(small_config(horizon=24, dt=0.5, coarse_factor=4, mip_gap=0.0), corridor()).plan("F a & F b")
    assert bad, "no fine pass ran"
    assert r.ok and r.verified and "coarse-to-fine" in r.reason, r.reason
    assert r.objective > 1e-3  # the seed's effort, not the stub's

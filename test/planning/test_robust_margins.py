"""Robust satisfaction (issue 23 §1): regions needed are entered ρ deep, regions avoided and
obstacles kept ρ away on the whole path, a smaller margin said in the reason when ρ cannot be
met, and the achieved space robustness reported and consistent with steady offsets."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from nl2ltl_ros.config_meta import field_meta
from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.ltl.trace import evaluate
from nl2ltl_ros.planning import Planner, PlannerConfig, World
from nl2ltl_ros.planning.dynamics import sample
from nl2ltl_ros.planning.robust import (OUT_SUFFIX, offset_holds, robust_problem, signed_distance,
                                        trace_robustness)
from nl2ltl_ros.planning.world import Region

from planning_helpers import corridor, small_config

RHO = 0.2
ROOT = Path(__file__).resolve().parents[2]


def dense_positions(r, cfg):
    _, dense = sample(r.states, r.inputs, cfg.dt, cfg.dense_samples)
    return dense[:, :3]


def offsets(n, norm, seed=0):
    d = np.random.default_rng(seed).normal(size=(n, 3))
    return norm * d / np.linalg.norm(d, axis=1, keepdims=True)


def assert_offsets_hold(r, cfg, world, text, norm, n=40):
    f = parse_infix(text)
    for off in offsets(n, norm):
        knots, dense = offset_holds(f, world, r.states, r.inputs, r.loop_index, off, cfg.dt, cfg.dense_samples)
        assert knots and dense, off


def test_robustness_is_a_documented_setting_with_a_range():
    f = {f.name: f for f in dataclasses.fields(PlannerConfig)}["robustness"]
    m = field_meta(f)
    assert f.default == RHO and m.min == 0.0 and m.max >= 1.0 and "m" in m.help
    with pytest.raises(ValueError):
        PlannerConfig(robustness=-0.1)


def test_f_blue_room_is_entered_rho_deep_on_the_drone_world():
    cfg = PlannerConfig(horizon=20, dt=1.0)
    planner = Planner(cfg)
    r = planner.plan("F blue_room")
    assert r.ok and r.verified, r.reason
    blue = planner.world.regions["blue_room"]
    depth = signed_distance(blue, r.positions[:-1])
    assert depth.max() >= RHO - 1e-6
    assert signed_distance(blue, r.positions[-2:]).min() >= RHO - 1e-6  # it hovers ρ inside
    assert "robust by 0.2 m" in r.reason
    assert r.robustness >= RHO - 1e-6
    assert_offsets_hold(r, cfg, planner.world, "F blue_room", 0.95 * r.robustness)


def test_without_robustness_the_plan_only_touches_the_room():
    cfg = PlannerConfig(horizon=20, dt=1.0, robustness=0.0)
    r = Planner(cfg).plan("F blue_room")
    assert r.ok, r.reason
    assert r.robustness < 0.05 and "robust by" not in r.reason


def test_an_avoided_region_stays_rho_away_on_the_whole_path():
    w, cfg = corridor(), small_config()
    text = "G ! c & F ( b & F a )"
    r = Planner(cfg, w).plan(text)
    assert r.ok and r.verified, r.reason
    dense = dense_positions(r, cfg)
    assert (-signed_distance(w.regions["c"], dense)).min() >= RHO - 1e-6
    for name in ("a", "b"):
        assert signed_distance(w.regions[name], r.positions[:-1]).max() >= RHO - 1e-6
    assert r.robustness >= RHO - 1e-6
    assert_offsets_hold(r, cfg, w, text, 0.95 * r.robustness)


def test_obstacles_are_kept_rho_away():
    w = corridor(obstacles=[Region.from_box("pillar", [4.5, 1.0, 0.0], [5.5, 3.0, 3.0])])
    cfg = small_config()
    r = Planner(cfg, w).plan("F b")
    assert r.ok and r.verified, r.reason
    assert (-signed_distance(w.obstacles[0], dense_positions(r, cfg))).min() >= RHO - 1e-6


def narrow_world() -> World:
    regions = {"slot": Region.from_box("slot", [2.0, 1.0, 1.0], [2.2, 3.0, 2.0]),
               "room": Region.from_box("room", [0.0, 0.0, 0.0], [4.0, 4.0, 3.0]),
               "box": Region.from_box("box", [3.0, 1.0, 1.0], [3.8, 3.0, 2.0])}
    return World("narrow", np.zeros(3), np.array([4.0, 4.0, 3.0]), regions, (), np.array([0.5, 2.0, 1.5]))


def test_a_region_narrower_than_two_rho_gets_a_smaller_margin_said_in_the_reason():
    w, cfg = narrow_world(), small_config(world="narrow")
    r = Planner(cfg, w).plan("F slot")
    assert r.ok and r.verified, r.reason
    assert "slot is only 0.2 m across" in r.reason and "0.075 m deep" in r.reason
    depth = signed_distance(w.regions["slot"], r.positions[:-1]).max()
    assert depth >= 0.075 - 1e-6
    assert 0.075 - 1e-6 <= r.robustness < RHO


def test_a_start_less_than_rho_inside_an_invariant_gets_half_the_margin():
    """``G room & F box`` from 0.15 m inside ``room``: ρ fails at the start, ρ/2 plans."""
    w, cfg = narrow_world(), small_config(world="narrow")
    r = Planner(cfg, w).plan("G room & F box", start=[0.15, 2.0, 1.5])
    assert r.ok and r.verified, r.reason
    assert "robustness 0.2 m could not be met" in r.reason and "planned with a 0.1 m margin" in r.reason
    assert r.robustness >= 0.1 - 1e-6


def test_a_shared_face_transition_plans_without_a_margin_and_says_so():
    """``first_floor U green_room`` must cross z = 3 at a knot on the face: no margin exists in
    the encoding's semantics, so it plans as before, with the reason telling why."""
    r = Planner(PlannerConfig(horizon=20, dt=1.0)).plan("first_floor U green_room")
    assert r.ok and r.verified, r.reason
    assert "robustness 0.2 m could not be met" in r.reason and "planned without a margin" in r.reason
    assert r.robustness == pytest.approx(0.0, abs=1e-4)


def test_an_infeasible_formula_keeps_its_own_proof():
    r = Planner(small_config(), corridor()).plan("G a")  # the start is outside a
    assert r.status.value == "infeasible" and "could not be met" not in r.reason


def test_robust_problem_shrinks_needed_grows_avoided_and_splits_mixed_atoms():
    w = corridor(obstacles=[Region.from_box("pillar", [0.6, 1.0, 1.0], [1.0, 3.0, 2.0])])
    f = parse_infix("F a & G ! c & ( ! b U b )")
    f2, w2, notes = robust_problem(f, w, RHO, w.start, margin=0.02)
    assert "b" + OUT_SUFFIX in str(f2) and "c" + OUT_SUFFIX not in str(f2)
    lo, hi = w2.regions["a"].box
    assert np.allclose(lo, [1.2, 0.2, 0.2]) and np.allclose(hi, [2.8, 3.8, 2.8])
    lo, hi = w2.regions["c"].box
    assert np.allclose(lo, [3.8, -0.2, -0.2]) and np.allclose(hi, [6.2, 2.2, 3.2])
    assert np.allclose(w2.regions["b" + OUT_SUFFIX].box[0], [6.8, -0.2, -0.2])
    assert np.allclose(w2.regions["b"].box[0], [7.2, 0.2, 0.2])
    # the start is 0.1 m from the pillar: it grows by what keeps the start outside, less 2 margins
    assert np.allclose(w2.obstacles[0].box[0], [0.54, 0.94, 0.94])
    assert any("pillar" in n for n in notes)


def test_trace_robustness_by_hand():
    w = corridor()
    pts = np.array([[0.5, 2.0, 1.5], [2.0, 2.0, 1.5], [2.0, 2.0, 1.5]])  # a at depth 1.0 (x), then hovers
    assert trace_robustness(parse_infix("F a"), w, pts, 2) == pytest.approx(1.0)
    assert trace_robustness(parse_infix("G a"), w, pts, 2) == pytest.approx(-0.5)
    assert trace_robustness(parse_infix("G ! b"), w, pts, 2) == pytest.approx(5.0)
    assert trace_robustness(parse_infix("! a U a"), w, pts, 2) == pytest.approx(0.5)  # min(0.5 outside, 1)
    assert trace_robustness(parse_infix("X a"), w, pts, 2) == pytest.approx(1.0)
    assert trace_robustness(parse_infix("G F a"), w, pts, 1) == pytest.approx(1.0)


@pytest.mark.parametrize("text", ["F a & G ! c", "G ( a | b ) | F c", "! a U b", "G F a & F G ! b",
                                  "( a -> F b ) & X ! a", "a U ( c U b )"])
def test_trace_robustness_sign_matches_the_boolean_verdict(text):
    w, f = corridor(), parse_infix(text)
    rng = np.random.default_rng(1)
    for _ in range(40):
        n = int(rng.integers(2, 8))
        pts = rng.uniform([0, 0, 0], [10, 4, 3], size=(n, 3))
        loop = int(rng.integers(0, n))
        rob = trace_robustness(f, w, pts, loop)
        if abs(rob) > 1e-6:
            assert (rob > 0) == evaluate(f, w.valuations(pts), loop_start=loop), (pts, loop, rob)
            # a steady offset shorter than the robustness keeps the verdict on this trace
            for off in offsets(6, 0.9 * abs(rob), seed=n):
                assert evaluate(f, w.valuations(pts + off), loop_start=loop) == (rob > 0)


def test_result_dict_and_plan_status_schema_carry_robustness():
    r = Planner(small_config(), corridor()).plan("F a")
    assert r.ok, r.reason
    d = r.to_dict()
    assert d["robustness"] == pytest.approx(r.robustness) and d["robustness"] >= RHO - 1e-6
    schema = json.loads((ROOT / "msg_schemas" / "plan_status.schema.json").read_text())
    prop = schema["properties"]["robustness"]
    assert "number" in prop["type"] and "null" in prop["type"]
    assert "robustness" not in schema["required"]

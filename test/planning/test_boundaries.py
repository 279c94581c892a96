"""One boundary convention for the MILP, the pre-checks and the verifier: regions are
closed, so a point on a face two regions share is in both, and a flight through that
face leaves one region and enters the other (issue 10 §1)."""

import numpy as np
import pytest

from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.ltl.trace import evaluate
from nl2ltl_ros.planning import Planner, PlannerConfig, PlanStatus, World
from nl2ltl_ros.planning.dynamics import rollout, start_state
from nl2ltl_ros.planning.encoding import build
from nl2ltl_ros.planning.precheck import unsatisfiable_reason
from nl2ltl_ros.planning.solve import Outcome, solve
from nl2ltl_ros.planning.verify import verify_plan
from nl2ltl_ros.planning.world import Region

from planning_helpers import small_config


def stack() -> World:
    """Three 1 m storeys lo / mid / top (z 0-1, 1-2, 2-3) of a 4 x 2 m tower, a room in the
    corner of mid (x 0-1), and a box ``far`` with a 0.5 m gap above ``lo``'s corner."""
    regions = {
        "lo": Region.from_box("lo", [0, 0, 0], [4, 2, 1]),
        "mid": Region.from_box("mid", [0, 0, 1], [4, 2, 2]),
        "top": Region.from_box("top", [0, 0, 2], [4, 2, 3]),
        "room": Region.from_box("room", [0, 0, 1], [1, 2, 2]),
        "far": Region.from_box("far", [3.5, 0, 1.5], [4, 2, 2]),
    }
    return World("stack", np.zeros(3), np.array([4.0, 2.0, 3.0]), regions, (), np.array([3.0, 1.0, 0.5]))


def cfg(**kw) -> PlannerConfig:
    return small_config(**{"world": "stack", "horizon": 8, "dt": 1.0, **kw})


@pytest.mark.parametrize("text", [
    "G ( lo | mid ) & F room",        # leave lo through its top face, enter mid (and room)
    "lo U room",                      # lo holds until the instant room does, on z = 1
    "lo U ( mid U top )",             # two shared faces in a row
    "! mid U room",                   # room lies inside mid: reached where both meet lo
    "F ( lo & mid )",                 # a point of the shared face is in both
    "F room & G ( lo | mid | top )",
])
def test_crossing_a_shared_face_plans_and_verifies(text):
    w = stack()
    r = Planner(cfg(), w).plan(text)
    assert r.ok, r.reason
    assert r.verified and not r.violations
    knots = w.valuations(r.positions[:-1])
    assert evaluate(parse_infix(text), knots, loop_start=r.loop_index)
    assert any({"lo", "mid"} <= v for v in knots)  # the crossing happens at a knot on z = 1


def test_verifier_accepts_a_direct_crossing_and_rejects_a_gap():
    """A straight climb from lo through z = 1 into mid: ``lo U mid`` and ``G (lo | mid)`` hold on
    the dense path.  The same climb at x = 3.75 towards ``far`` passes the 0.5 m gap between lo
    and far, so ``G (lo | far)`` is broken between the knots even though every knot is fine."""
    w, c = stack(), cfg(horizon=4)
    up = np.zeros((4, 6))
    up[:3, 2] = 1.0, -0.5, -0.5  # knots z = 0.5, 1.0 (on the face), 1.75, 2.0, then at rest
    for x, text, ok in ((2.0, "lo U mid", True), (2.0, "G ( lo | mid )", True),
                        (3.75, "G ( lo | far ) & F far", False)):
        x0 = start_state([x, 1.0, 0.5])
        states = rollout(x0, up, c.dt)
        assert evaluate(parse_infix(text), w.valuations(states[:4, :3]), loop_start=3)  # knots agree
        v = verify_plan(parse_infix(text), w, c, states, up, 3, x0)
        if ok:
            assert v == [], v
        else:
            assert any("corner cutting" in m for m in v), v


def test_a_point_on_a_face_is_in_both_regions():
    w = stack()
    assert w.valuation([0.5, 1.0, 1.0]) == {"lo", "mid", "room"}
    assert w.valuation([0.5, 1.0, 1.0 + 1e-7]) == {"lo", "mid", "room"}  # solver round-off
    assert w.valuation([0.5, 1.0, 1.01]) == {"mid", "room"}


def test_prechecks_use_the_same_convention():
    w = stack()
    start = w.start
    for sat in ("F ( lo & mid )", "F room & G lo", "! mid U room", "F ( mid & top & ! lo )"):
        assert unsatisfiable_reason(parse_infix(sat), w, start) is None, sat
    assert "no point" in unsatisfiable_reason(parse_infix("F ( lo & top )"), w, start)
    assert "no point" in unsatisfiable_reason(parse_infix("F far & G lo"), w, start)
    assert "no path" in unsatisfiable_reason(parse_infix("F far & G ( lo | far )"), w, start)


def test_milp_cannot_jump_a_gap_under_g():
    """Pre-checks bypassed: the solver itself proves ``G (lo | far) & F far`` impossible, since a
    step out of lo into far passes points in neither."""
    w, c = stack(), cfg()
    out = solve(build(parse_infix("G ( lo | far ) & F far"), w, c, start_state(w.start)), c, c.time_limit)
    assert out.outcome is Outcome.INFEASIBLE, out.message


def test_outside_stays_robust():
    """``F ( mid & ! room )``: the knot that makes it true is at least ``margin`` outside room."""
    w = stack()
    r = Planner(cfg(), w).plan("F ( mid & ! room )")
    assert r.ok, r.reason
    x = r.positions[:-1, 0]
    inside_mid = np.array([{"mid"} <= v and "room" not in v for v in w.valuations(r.positions[:-1])])
    assert inside_mid.any() and np.all(x[inside_mid] >= 1.0 + 0.02 - 1e-6)


@pytest.mark.parametrize("text", [
    "F ( green_room ) & G ( first_floor | second_floor | third_floor )",
    "G ( first_floor | second_floor ) & F ( green_room )",
    "first_floor U ( second_floor U third_floor )",
    "first_floor U green_room",
    "~ ( second_floor ) U ( green_room )",   # dataset formulas once proven "infeasible"
    "F ( yellow_room ) & G ( first_floor )",  # yellow_room touches the first floor at z = 3
])
def test_issue_formulas_plan_on_the_drone_world(text):
    r = Planner(PlannerConfig(world="drone", horizon=20, dt=1.0)).plan(text)
    assert r.status in (PlanStatus.OPTIMAL, PlanStatus.FEASIBLE), r.reason
    assert r.verified

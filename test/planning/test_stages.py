"""The planner's typed stages: error kinds, per-stage timing, the injected motion model."""

import math

import numpy as np

from nl2ltl_ros.planning import ErrorKind, Planner, PlanStatus, Timing
from nl2ltl_ros.planning.dynamics import DoubleIntegrator

from planning_helpers import corridor, small_config


def test_error_kinds_say_whose_fault_it_is():
    p = Planner(small_config(), corridor())
    cases = {"F ( a & ": ErrorKind.MALFORMED_FORMULA, "F kitchen": ErrorKind.UNKNOWN_ATOM}
    for text, kind in cases.items():
        r = p.plan(text)
        assert r.status is PlanStatus.ERROR and r.error_kind is kind and kind.is_request_error
    assert p.plan("F a", start=[20, 0, 0]).error_kind is ErrorKind.BAD_START
    assert p.plan("F a", start=[1, 2]).error_kind is ErrorKind.BAD_START
    assert p.plan(42).error_kind is ErrorKind.NOT_A_FORMULA
    ok = p.plan("F a")
    assert ok.ok and ok.error_kind is None
    assert p.plan("F a & G b").error_kind is None  # infeasible is not an error
    assert not ErrorKind.SOLVER_FAILED.is_request_error


def test_timing_adds_up_and_names_the_stages():
    r = Planner(small_config(horizon=20, dt=0.5, coarse_factor=4), corridor()).plan("F ( a & F b )")
    t = r.timing
    assert r.ok and t.coarse > 0 and t.build > 0 and t.solve > 0 and t.verify > 0
    stages = t.parse + t.precheck + t.coarse + t.build + t.solve + t.verify
    assert stages <= t.total + 1e-6 and t.total - stages < 0.2 + 0.25 * t.total  # unaccounted time is overhead, not a stage
    assert math.isclose(r.solve_time, t.solve + t.coarse) and r.build_time == t.build
    assert Timing(coarse=3.0, build=0.4, solve=6.6).where() == \
        "3.00 s coarse plan, 0.40 s building the MILP, 6.60 s in the solver"


def test_a_timeout_says_where_the_time_went():
    """A 240-step patrol in 0.1 s times out; the reason gives the measured time of each stage."""
    cfg = small_config(horizon=240, dt=0.0625, time_limit=0.1, max_improving_solutions=0, mip_gap=0.0,
                       coarse_factor=0)
    r = Planner(cfg, corridor()).plan("G F a & G F c & G ! b")
    assert r.status is PlanStatus.TIMEOUT, r.reason
    t = r.timing
    for seconds, words in ((t.build, "building the MILP"), (t.solve, "in the solver")):
        assert (f"{seconds:.2f} s {words}" in r.reason) is (seconds >= 0.005), r.reason
    assert Timing(build=0.4, solve=9.8).where(10.3) == \
        "0.40 s building the MILP, 9.80 s in the solver, 0.10 s elsewhere (loading the solver, bookkeeping)"


class SlowDrone(DoubleIntegrator):
    """The double integrator with a 0.5 m/s cap added to its MILP rows."""

    def milp(self, opti, x0, T, cfg, lower, upper, hover, binary):
        tr = super().milp(opti, x0, T, cfg, lower, upper, hover, binary)
        opti.subject_to(opti.bounded(-0.5, tr.X[6:9, :], 0.5))
        return tr


def test_the_motion_model_is_injected():
    """b is 6.5 m away: 10 s at 2 m/s reach it, at 0.5 m/s they cannot."""
    w, cfg = corridor(), small_config(coarse_factor=0)
    fast = Planner(cfg, w).plan("F b")
    assert fast.ok and np.abs(fast.states[:, 6:9]).max() > 0.5
    slow = Planner(cfg, w, dynamics=SlowDrone()).plan("F b")
    assert slow.status is PlanStatus.INFEASIBLE, slow.reason
    near = Planner(cfg, w, dynamics=SlowDrone()).plan("F a")
    assert near.ok and near.verified and np.abs(near.states[:, 6:9]).max() <= 0.5 + 1e-6


def test_certified_gap_comes_with_a_bound():
    r = Planner(small_config(horizon=20, dt=0.5), corridor()).plan("F ( a & F b )")
    assert r.ok and r.lower_bound > 0 and r.objective >= r.lower_bound * (1 - 1e-6)
    assert math.isclose(r.certified_gap, max(r.objective / r.lower_bound - 1, 0.0))
    assert math.isnan(Planner(small_config(), corridor()).plan("F kitchen").certified_gap)

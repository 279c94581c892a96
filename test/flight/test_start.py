"""The plan's start: fresh, valid odometry, else the configured start with the reason."""

from __future__ import annotations

import numpy as np
import pytest

from nl2ltl_ros.flight import StartSource, choose_start
from nl2ltl_ros.flight.start import OdomSample
from nl2ltl_ros.planning import load_world

WORLD = load_world("drone")


def _odom(state, stamp=100.0, problem=""):
    s = np.zeros(12)
    s[: len(state)] = state
    return OdomSample(s, stamp, stamp, problem)


def _choose(odom, now=100.2, timeout=1.0, **kw):
    return choose_start(odom=odom, now=now, timeout=timeout, world=WORLD, **kw)


def test_fresh_odometry_is_the_start_with_its_velocity():
    o = _odom([2.0, 3.0, 1.5, 0.1, 0.0, 0.2, 0.5, 0.0, -0.1])
    c = _choose(o)
    assert c.source is StartSource.ODOM and c.reason == "" and np.array_equal(c.state, o.state)
    p = c.to_payload()
    assert p["start_source"] == "odom" and len(p["start"]) == 12 and p["start"][6] == 0.5


@pytest.mark.parametrize("odom, now, timeout, why", [
    (None, 100.0, 1.0, "no odometry received"),
    (_odom([2.0, 3.0, 1.5], stamp=90.0), 100.0, 1.0, "stale: 10.00 s old"),
    (_odom([np.nan, 3.0, 1.5]), 100.0, 1.0, "NaN"),
    (_odom([20.0, 3.0, 1.5]), 100.0, 1.0, "outside the map"),
    (_odom([2.0, 3.0, 1.5], problem="frame 'odom', expected 'map'"), 100.0, 1.0, "frame 'odom'"),
    (_odom([2.0, 3.0, 1.5]), 100.0, 0.0, "odom_timeout is 0"),
])
def test_unusable_odometry_falls_back_to_the_configured_start(odom, now, timeout, why):
    c = _choose(odom, now=now, timeout=timeout)
    assert c.source is StartSource.CONFIG and why in c.reason
    assert np.array_equal(c.state[:3], WORLD.start) and not c.state[3:].any()
    c = _choose(odom, now=now, timeout=timeout, configured=[1.0, 1.0, 1.0])
    assert np.array_equal(c.state[:3], [1, 1, 1])


def test_a_start_in_the_request_wins():
    c = _choose(_odom([2.0, 3.0, 1.5]), requested=[5.0, 5.0, 5.0])
    assert c.source is StartSource.REQUEST and np.array_equal(c.state[:3], [5, 5, 5])


@pytest.mark.parametrize("stamp, why", [
    (0.0, "unstamped (stamp 0)"), (-5.0, "unstamped"),
    (100.2 + 60.0, "60.00 s in the future"), (2.0 ** 31 - 1, "in the future"),
])
def test_unstamped_or_future_odometry_is_never_trusted(stamp, why):
    """A stamp of 0 has no age, and one ahead of the clock would never go stale (issue 25: one sample
    stamped 2038 and every later plan started there): both fall back, with the reason."""
    o = OdomSample(np.r_[2.0, 3.0, 1.5, np.zeros(9)], stamp, 100.0)
    c = _choose(o)
    assert c.source is StartSource.CONFIG and why in c.reason, c.reason


def test_a_stamp_a_little_ahead_is_clock_skew_not_the_future():
    from nl2ltl_ros.flight.start import MAX_CLOCK_SKEW_S

    o = _odom([2.0, 3.0, 1.5], stamp=100.2 + 0.5 * MAX_CLOCK_SKEW_S)
    assert _choose(o).source is StartSource.ODOM


@pytest.mark.parametrize("values, why", [
    ([6, 4, 1], ""), ([6, 4, 1] + [0.1] * 9, ""), ([1, 2], "2 numbers: give 3 (position) or 12"),
    ([6, np.nan, 1], "NaN or infinite"), ([6, 4, -1], "outside the map bounds"), (["a", 1, 2], "not a list"),
])
def test_a_requested_start_is_checked_before_it_wins(values, why):
    from nl2ltl_ros.flight.start import requested_start_problem

    problem = requested_start_problem(values, WORLD)
    assert (why in problem and problem != "") if why else problem == ""


@pytest.mark.parametrize("values, why", [
    ([10 ** 400, 4, 1], "start[0] = a number over 1e308 is too large"),  # float() would overflow
    ([6, 4, 1] + [0] * 3 + [-(10 ** 400)] + [0] * 5, "start[6] = a number over 1e308 is too large"),
    ([1e308, 4, 1], "start[0] = 1e+308 is too large"),  # reported as itself, not as inf
    ([50.0, 4, 1], "outside the map bounds [0.0, 0.0, 0.0]..[12.0, 8.0, 9.0]: x = 50 is above the map's max x 12"),
    ([6, 4, -1], "z = -1 is below the map's min z 0"),
    ([6, 4, 1, 0, 0, 0, 0, 3.0, 0, 0, 0, 0], "start state outside the limits: velocity y 3 m/s exceeds max_velocity 2"),
    ([6, 4, 1, 0, 0.6, 0, 0, 0, 0, 0, 0, 0], "start state outside the limits: pitch 0.6 rad exceeds max_attitude 0.5"),
    ([6, 4, 1, 0, 0, 0, 0, 0, 0, 5.0, 0, 0], "start state outside the limits: roll rate 5 rad/s exceeds max_attitude_rate 2"),
    ([6, 4, 1, 0, 0, 0, 0, 0, 0, 1e308, 0, 0], "start[9] = 1e+308 is too large"),
    ([6, 4, 1, 0, 0, 0, 2.0, 0, 0, 0, 0, 2.0], ""),  # at the limits
    ([True, 4, 1], "not a list of numbers"), ("6,4,1", "not a list of numbers"),
])
def test_one_validator_for_start_states_says_which_bound(values, why):
    from nl2ltl_ros.flight.start import start_problem
    from nl2ltl_ros.planning import PlannerConfig

    problem = start_problem(values, WORLD, PlannerConfig())
    assert (why in problem) if why else problem == "", problem


def test_odometry_over_the_limits_falls_back_with_the_bound():
    from nl2ltl_ros.planning import PlannerConfig

    o = _odom([2.0, 3.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0])
    c = _choose(o, limits=PlannerConfig())
    assert c.source is StartSource.CONFIG
    assert c.reason == "odometry state outside the limits: yaw rate 4 rad/s exceeds max_attitude_rate 2"
    assert _choose(o).source is StartSource.ODOM  # no limits given: only the map


def test_a_request_start_of_huge_integers_is_refused_with_its_id():
    """JSON reads a 401-digit integer exactly; converting it raised OverflowError ("internal error"
    under a fresh id): the command and the translation are refused as numbers, under their ids."""
    from nl2ltl_ros.ros import messages as m

    big = "1" + "0" * 400
    with pytest.raises(m.PayloadError, match="invalid start: start.0. = a number over 1e308") as e:
        m.parse_command(f'{{"id": "big-1", "command": "go to the blue room", "start": [{big}, 4, 1]}}')
    assert e.value.id == "big-1"
    t = ('{"id": "big-2", "command": "c", "status": "ok", "ltl": "F blue_room", "canonical": "", '
         f'"confidence": 1.0, "candidates": [], "model": "m", "latency_ms": 0.0, "error": null, '
         f'"start": [6, 4, 1, 0, 0, 0, {big}, 0, 0, 0, 0, 0]}}')
    with pytest.raises(m.PayloadError, match="start.6. = a number over 1e308") as e:
        m.parse_ltl(t)
    assert e.value.id == "big-2"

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


def test_unstamped_odometry_is_aged_by_its_arrival():
    o = OdomSample(np.r_[2.0, 3.0, 1.5, np.zeros(9)], 0.0, 100.0)
    assert _choose(o, now=100.5).source is StartSource.ODOM
    assert _choose(o, now=102.0).source is StartSource.CONFIG


@pytest.mark.parametrize("values, why", [
    ([6, 4, 1], ""), ([6, 4, 1] + [0.1] * 9, ""), ([1, 2], "2 numbers: give 3 (position) or 12"),
    ([6, np.nan, 1], "NaN or infinite"), ([6, 4, -1], "outside the map bounds"), (["a", 1, 2], "not a list"),
])
def test_a_requested_start_is_checked_before_it_wins(values, why):
    from nl2ltl_ros.flight.start import requested_start_problem

    problem = requested_start_problem(values, WORLD)
    assert (why in problem and problem != "") if why else problem == ""

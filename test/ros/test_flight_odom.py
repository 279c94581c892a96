"""Odometry in and out of the planner: the 12D state survives nav_msgs/Odometry, and the planner
node plans from fresh odometry or falls back, saying why (real DDS, the fake planner)."""

from __future__ import annotations

import math
import re
import time

import numpy as np
import pytest
from conftest import WAIT_S, wait_until

from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.ros.odom import OdomError, odom_qos, odometry_to_state, state_to_odometry

pytestmark = pytest.mark.ros

STATE = np.array([2.0, 3.0, 1.5, 0.1, -0.2, 0.3, 0.5, -0.4, 0.2, 0.05, 0.1, -0.3])


def test_state_round_trips_with_a_body_frame_twist():
    msg = state_to_odometry(STATE, 12.25, "map", "base_link")
    assert msg.child_frame_id == "base_link" and msg.header.frame_id == "map"
    t = msg.twist.twist.linear
    assert not np.allclose([t.x, t.y, t.z], STATE[6:9])  # body frame, not the world's
    assert np.hypot(np.hypot(t.x, t.y), t.z) == pytest.approx(np.linalg.norm(STATE[6:9]))
    state, stamp = odometry_to_state(msg)
    assert stamp == 12.25 and np.allclose(state, STATE)


def test_twist_in_the_parent_frame_when_the_child_frame_is_empty():
    msg = state_to_odometry(STATE, 1.0, "map", "")
    t = msg.twist.twist.linear
    assert np.allclose([t.x, t.y, t.z], STATE[6:9])
    assert np.allclose(odometry_to_state(msg)[0], STATE)


def test_other_frames_and_zero_quaternions_are_refused_and_nan_passes_through():
    msg = state_to_odometry(STATE, 1.0, "odom")
    with pytest.raises(OdomError, match="frame 'odom'"):
        odometry_to_state(msg, "map")
    msg = state_to_odometry(STATE, 1.0)
    o = msg.pose.pose.orientation
    o.x = o.y = o.z = o.w = 0.0
    with pytest.raises(OdomError, match="zero"):
        odometry_to_state(msg)
    msg = state_to_odometry(STATE, 1.0)
    msg.pose.pose.position.x = math.nan
    assert math.isnan(odometry_to_state(msg)[0][0])


ODOM_TIMEOUT = 30.0  # odometry this old still counts: a loaded machine may take seconds from publish to plan
STALE = 100.0  # how old the stale sample is


@pytest.fixture
def planner_with_odom(session_factory):
    from nav_msgs.msg import Odometry
    from rclpy.parameter import Parameter

    s = session_factory(nodes=("planner",), planner_overrides=[Parameter("odom_timeout", value=ODOM_TIMEOUT)])
    pub = s.client.create_publisher(Odometry, "odom", odom_qos())
    assert wait_until(lambda: pub.get_subscription_count() >= 1), "the planner does not read odom"
    return s, pub


def _plan_with(s, pub, msg, ident: str) -> dict:
    from std_msgs.msg import String

    from nl2ltl_ros.ros.qos import latched_qos

    if msg is not None:
        for _ in range(3):  # best-effort reader: send a few
            pub.publish(msg)
            time.sleep(0.05)
    tpub = s.client.create_publisher(String, "ltl", latched_qos())
    tpub.publish(String(data=f'{{"id": "{ident}", "command": "c", "status": "ok", "ltl": "F(blue_room)", '
                             '"canonical": "", "confidence": 1.0, "candidates": [], "model": "t", "latency_ms": 0.0, '
                             '"error": null}'))
    a = s.client.wait(ident, WAIT_S)
    assert a.status is not None and m.schema_errors(a.status, "plan_status") == []
    return a.status


def test_no_odometry_plans_from_the_configured_start(planner_with_odom):
    s, pub = planner_with_odom
    st = _plan_with(s, pub, None, "none-1")
    assert st["start_source"] == "config" and "no odometry" in st["start_reason"]
    assert st["start"][:3] == list(s.planner_node.world.start)


def test_fresh_odometry_is_the_start(planner_with_odom):
    s, pub = planner_with_odom
    now = s.client.get_clock().now().nanoseconds * 1e-9
    st = _plan_with(s, pub, state_to_odometry(STATE, now), "fresh-1")
    assert st["start_source"] == "odom" and st["start_reason"] == ""
    assert np.allclose(st["start"], STATE)
    assert np.allclose([p.pose.position.x for p in s.client.answers["fresh-1"].path.poses[:1]], STATE[0])


@pytest.mark.parametrize("change, why", [
    ("stale", "stale"), ("nan", "NaN"), ("outside", "outside the map"), ("frame", "frame 'odom'"),
])
def test_unusable_odometry_falls_back_with_the_reason(planner_with_odom, change, why):
    s, pub = planner_with_odom
    now = s.client.get_clock().now().nanoseconds * 1e-9
    x = STATE.copy()
    if change == "nan":
        x[1] = math.nan
    if change == "outside":
        x[0] = 50.0
    msg = state_to_odometry(x, now - STALE if change == "stale" else now, "odom" if change == "frame" else "map")
    st = _plan_with(s, pub, msg, f"bad-{change}")
    assert st["start_source"] == "config" and why in st["start_reason"], st
    assert st["status"] == "optimal"  # the plan still comes, from the configured start


@pytest.mark.parametrize("node, name, value, why", [
    ("sim", "rerun", "bogus", "off, spawn, connect:URL or save:FILE"),
    ("sim", "rate", 0.0, "rate"),
    ("sim", "start", [1.0, 2.0], "3 (position) or 12"),
    ("monitor", "substeps", 0, "substeps"),
])
def test_flight_nodes_refuse_bad_parameters(session_factory, node, name, value, why):
    from rclpy.parameter import Parameter

    from nl2ltl_ros.ros.monitor_node import MonitorNode
    from nl2ltl_ros.ros.params import ConfigError
    from nl2ltl_ros.ros.sim_node import SimNode

    s = session_factory(nodes=(), client=False)
    cls = SimNode if node == "sim" else MonitorNode
    with pytest.raises((ConfigError, ValueError), match=re.escape(why)):
        cls(context=s.context, parameter_overrides=[Parameter(name, value=value)])


def test_sim_starts_where_it_is_told(session_factory):
    from rclpy.parameter import Parameter

    from nl2ltl_ros.ros.sim_node import SimNode

    s = session_factory(nodes=(), client=False)
    sim = SimNode(context=s.context, parameter_overrides=[Parameter("start", value=[1.0, 2.0, 1.5])])
    try:
        assert np.allclose(sim.drone.state(0.0), [1.0, 2.0, 1.5] + [0.0] * 9)
    finally:
        sim.destroy_node()

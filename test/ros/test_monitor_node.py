"""monitor_node against hostile odometry and statuses (issue 25): the node's own callbacks, called in
order on a real node, so each step is deterministic (no waiting on DDS)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import rclpy
from std_msgs.msg import String

from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.ros.odom import state_to_odometry

pytestmark = pytest.mark.ros

HALL, BLUE = [6.0, 4.0, 1.0], [2.0, 2.0, 1.0]


@pytest.fixture
def node():
    from rclpy.parameter import Parameter

    from nl2ltl_ros.ros.monitor_node import MonitorNode

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    n = MonitorNode(context=ctx, parameter_overrides=[Parameter("history_samples", value=50)])
    yield n
    n.destroy_node()
    rclpy.shutdown(context=ctx)


def _now(n) -> float:
    return n.get_clock().now().nanoseconds * 1e-9


def _odom(n, pos, stamp):
    n._odom(state_to_odometry(np.r_[pos, np.zeros(9)], stamp))


def _status(n, ident, ltl, t0, horizon=400, dt=0.5, command="c"):
    st = {"id": ident, "status": "optimal", "reason": "", "ltl": ltl, "command": command, "solve_time": 0.1,
          "horizon": horizon, "dt": dt, "loop_index": horizon - 1, "verified": True, "objective": 1.0,
          "num_binaries": 0, "path_stamp": t0, "latency_ms": 1.0}
    n._status(String(data=json.dumps(st)))


def _of(n, ident):
    return [p for p in n.published if p["id"] == ident]


@pytest.mark.parametrize("stamp", [2.0 ** 31 - 1, "now+60", 0.0])
def test_future_or_unstamped_odometry_cannot_fool_the_monitor(node, stamp):
    """One sample stamped 2^31-1 at (2,2,1) gave a final `satisfied` for `F blue_room` with the drone in
    the hall, and stayed first in the history for every later plan."""
    t0 = _now(node)
    _status(node, "f-1", "F(blue_room)", t0)
    _odom(node, HALL, t0 + 0.01)
    _odom(node, BLUE, t0 + 60.0 if stamp == "now+60" else stamp)
    assert [p["verdict"] for p in _of(node, "f-1")] == ["pending"]
    assert all(s <= _now(node) + 0.5 for s, _ in node._history)
    _odom(node, BLUE, t0 + 0.02)  # a real arrival decides it
    assert _of(node, "f-1")[-1]["verdict"] == "satisfied" and _of(node, "f-1")[-1]["final"]


def test_history_is_bounded_by_count(node):
    t = _now(node) - 5.0
    for k in range(500):
        _odom(node, HALL, t + k * 1e-3)
    assert len(node._history) == 50


def test_published_is_bounded(node):
    from nl2ltl_ros.ros.monitor_node import PUBLISHED_KEPT

    assert node.published.maxlen == PUBLISHED_KEPT


def test_a_replayed_status_resends_the_one_final_verdict(node):
    """A resend of an already-satisfied command replayed its plan status and the monitor judged it again
    on the current position: a second, contradicting final `violated` for the same id."""
    t0 = _now(node) - 1.0
    _status(node, "once", "F(blue_room)", t0)
    _odom(node, BLUE, t0 + 0.1)
    first = _of(node, "once")[-1]
    assert first["verdict"] == "satisfied" and first["final"]
    _odom(node, HALL, t0 + 0.2)  # the drone moved on
    _status(node, "once", "F(blue_room)", t0)  # the planner replays the stored status
    finals = [p for p in _of(node, "once") if p["final"]]
    assert len(finals) == 2 and finals[1] == first  # the same verdict again, not judged anew
    assert node._monitor is None


def test_a_preempted_plan_gets_a_final_verdict(node):
    t0 = _now(node) - 1.0
    _status(node, "first", "F(red_room)", t0)
    _odom(node, HALL, t0 + 0.1)
    _status(node, "second", "F(blue_room)", t0 + 0.2)
    last = _of(node, "first")[-1]
    assert last["verdict"] == "preempted" and last["final"] and "second" in last["reason"]
    assert m.schema_errors(last, "monitor") == []
    assert _of(node, "second")[-1]["verdict"] == "pending"
    _status(node, "first", "F(red_room)", t0)  # its replay: the preempted verdict, not a new judgement
    assert _of(node, "first")[-1] == last and node._active["id"] == "second"


def test_the_node_bound_on_formulas(node):
    text = " & ".join("X" * k + "red_room" for k in range(1, 31))  # 524 nodes: over the default 500
    from nl2ltl_ros.ltl import parse_spot, size

    assert size(parse_spot(text)) > 500
    _status(node, "big", text, _now(node))
    assert _of(node, "big") == [] and node._monitor is None


@pytest.fixture
def ctx():
    c = rclpy.Context()
    rclpy.init(context=c)
    yield c
    rclpy.shutdown(context=c)


def _path(times):
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path

    from nl2ltl_ros.ros.convert import to_time

    path = Path()
    path.header.frame_id = "map"
    for k, t in enumerate(times):
        p = PoseStamped()
        p.header.stamp = to_time(t)
        p.pose.position.x, p.pose.position.y, p.pose.position.z = 6.0, 4.0, 1.0
        p.pose.orientation.w = 1.0
        path.poses.append(p)
    return path


def test_sim_refuses_a_path_of_too_many_or_too_dense_knots(ctx):
    """100k knots 10 us apart blocked sim_node for 5.2 s (each knot is published as it passes)."""
    from nl2ltl_ros.ros.sim_node import MAX_PATH_KNOTS, SimNode

    sim = SimNode(context=ctx)
    try:
        t0 = sim.now()
        sim._follow(_path([t0 + k * 1e-5 for k in range(1000)]))
        sim._follow(_path([t0 + k * 0.01 for k in range(MAX_PATH_KNOTS + 1)]))
        assert sim.rejected == 2
        sim._follow(_path([t0 + k * 0.5 for k in range(41)]))  # a planner's Path
        assert sim.rejected == 2
    finally:
        sim.destroy_node()


def test_sim_start_parameter_outside_the_map_is_refused(ctx):
    from rclpy.parameter import Parameter

    from nl2ltl_ros.ros.params import ConfigError
    from nl2ltl_ros.ros.sim_node import SimNode

    with pytest.raises(ConfigError, match="start parameter position .* outside the map bounds"):
        SimNode(context=ctx, parameter_overrides=[Parameter("start", value=[60.0, 4.0, 1.0])])

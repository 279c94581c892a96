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

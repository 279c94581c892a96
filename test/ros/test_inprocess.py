"""Both nodes and a client over real DDS (loopback), one isolated rclpy.Context per test."""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest
from conftest import WAIT_S, wait_until, write_params
from fakes import FakePlanner

from nl2ltl_ros.ltl import evaluate, from_spot
from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.planning.world import BOUNDARY_TOL
from nl2ltl_ros.ros.convert import path_positions

pytestmark = pytest.mark.ros


def _satisfies(ltl: str, path, world, loop_index: int) -> bool:
    import spot

    f = from_spot(spot.formula(ltl))
    trace = world.valuations(path_positions(path)[:-1])  # knots 0..T-1; T repeats loop_index
    return evaluate(f, trace, loop_start=loop_index)


def test_command_to_formula_to_path_with_fakes(session_factory):
    s = session_factory()
    i = s.client.send("swing by landmark 1 before ending up in the red room")
    a = s.client.wait(i, WAIT_S)
    assert m.schema_errors(a.translation, "translation") == []
    assert a.translation["status"] == "ok" and a.translation["ltl"] == "F(landmark_1 & F(red_room))"
    assert m.schema_errors(a.status, "plan_status") == [] and a.status["status"] == "optimal"
    assert a.path.header.frame_id == "map" and len(a.path.poses) == a.status["horizon"] + 1
    stamps = [p.header.stamp.sec + p.header.stamp.nanosec * 1e-9 for p in a.path.poses]
    assert np.allclose(np.diff(stamps), a.status["dt"], atol=1e-6)
    assert _satisfies(a.translation["ltl"], a.path, s.planner_node.world, a.status["loop_index"])


def test_real_planner_path_satisfies_the_formula(session_factory, tmp_path):
    params = write_params(tmp_path / "p.yaml", "planner_node", horizon=16, time_limit=30.0)
    s = session_factory(planner_params=str(params), real_planner=True)
    i = s.client.send("swing by landmark 1 before ending up in the red room")
    a = s.client.wait(i, 2 * WAIT_S)
    assert a.status["status"] in ("optimal", "feasible"), a.status
    assert a.status["verified"] and a.path is not None
    p = path_positions(a.path)
    o = a.path.poses[3].pose.orientation
    assert abs(o.x ** 2 + o.y ** 2 + o.z ** 2 + o.w ** 2 - 1) < 1e-9
    assert _satisfies(a.translation["ltl"], a.path, s.planner_node.world, a.status["loop_index"])
    # closed regions: the plan may touch landmark_1 on its boundary, at one knot
    assert s.planner_node.world.regions["landmark_1"].contains(p, BOUNDARY_TOL).any()


def test_real_tiny_translator_in_process(session_factory, tiny_model):
    from nl2ltl_ros.translation import Translator, TranslatorConfig

    tr = Translator.load(tiny_model, TranslatorConfig(confidence_threshold=0.0))
    s = session_factory(translator=tr, planner=FakePlanner())
    i = s.client.send("go to the blue room")
    a = s.client.wait(i, WAIT_S)
    assert a.translation["status"] == "ok" and a.translation["ltl"]
    assert m.schema_errors(a.translation, "translation") == []
    assert a.status is not None


def test_late_subscriber_gets_the_latched_results(session_factory):
    s = session_factory()
    i = s.client.send("visit the blue room")
    assert s.client.wait(i, WAIT_S).path is not None
    from nl2ltl_ros.ros.client import CommandClient

    late = CommandClient(node_name="late", context=s.context)
    s.executor.add_node(late)
    try:
        a = late.wait(i, WAIT_S)
        assert a.translation and a.translation["id"] == i
        assert a.status and a.status["id"] == i and a.path is not None
    finally:
        s.executor.remove_node(late)
        late.destroy_node()


def test_regions_are_latched_markers(session_factory):
    from visualization_msgs.msg import Marker, MarkerArray

    from nl2ltl_ros.ros.qos import result_reader_qos

    s = session_factory()
    got = []
    sub = s.client.create_subscription(MarkerArray, "regions", got.append, result_reader_qos(depth=1))
    assert wait_until(lambda: got), "no latched regions"
    s.client.destroy_subscription(sub)
    assert got[0].markers[0].action == Marker.DELETEALL  # a viewer drops an older world's markers first
    cubes = [mk for mk in got[0].markers if mk.type == Marker.CUBE and mk.action == Marker.ADD]
    labels = {mk.text for mk in got[0].markers if mk.type == Marker.TEXT_VIEW_FACING}
    assert len(cubes) == len(s.planner_node.world.regions) + len(s.planner_node.world.obstacles)
    assert "red_room" in labels


def test_regions_reach_a_volatile_subscriber_that_comes_later(session_factory):
    """RViz's default subscription is volatile: it never gets the latched sample, so the planner
    republishes the markers every regions_period seconds."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from visualization_msgs.msg import MarkerArray

    s = session_factory()
    got = []
    volatile = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
    sub = s.client.create_subscription(MarkerArray, "regions", got.append, volatile)
    assert wait_until(lambda: got), "a volatile subscriber never got the regions"
    s.client.destroy_subscription(sub)
    assert any(mk.text == "red_room" for mk in got[0].markers)


def test_node_stays_responsive_while_planning(session_factory):
    gate = threading.Event()  # the plan does not end until the test says so
    planner = FakePlanner(gate=gate)
    s = session_factory(planner=planner)
    try:
        slow = s.client.send("visit the blue room")
        assert wait_until(lambda: planner.calls == 1)  # the planner is now busy in its work group
        s.client.send_raw('{"id": "bad-1", "command": ""}')
        a = s.client.wait("bad-1", WAIT_S)
        assert a.status and a.status["status"] == "error", "error answer must not wait for the MILP"
        assert not s.client.answers[slow].status, "the error was answered while the slow plan was still running"
    finally:
        gate.set()
    assert s.client.wait(slow, WAIT_S).status["status"] == "optimal"


def test_bare_formula_on_ltl_is_planned(session_factory):
    from std_msgs.msg import String

    from nl2ltl_ros.ros.qos import latched_qos

    s = session_factory(nodes=("planner",))
    pub = s.client.create_publisher(String, "ltl", latched_qos())
    pub.publish(String(data="F ( blue_room )"))
    assert wait_until(lambda: any(a.status for a in list(s.client.answers.values())))
    st = [a.status for a in s.client.answers.values() if a.status]
    assert st and st[0]["status"] == "optimal" and st[0]["ltl"] == "F ( blue_room )"
    assert json.loads(json.dumps(st[0])) == st[0]


def test_publishers_use_the_documented_qos(session_factory):
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    from nl2ltl_ros.ros.qos import TOPICS

    s = session_factory()
    for topic, (typ, qos, _what) in TOPICS.items():
        infos = s.client.get_publishers_info_by_topic(topic)
        ours = [i for i in infos if i.node_name in ("translator_node", "planner_node", "nl2ltl_client")]
        assert ours, topic
        want = qos()
        for i in ours:
            assert i.topic_type == typ
            assert i.qos_profile.durability == want.durability and i.qos_profile.reliability == ReliabilityPolicy.RELIABLE
    assert TOPICS["ltl"][1]().durability == DurabilityPolicy.TRANSIENT_LOCAL

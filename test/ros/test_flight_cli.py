"""`nl2ltl-ros bringup --sim` as a user runs it: a formula is planned from the simulated drone's
odometry, flown, and judged `satisfied` on `monitor` (subprocess, real DDS on loopback)."""

from __future__ import annotations

import json

import pytest
from conftest import WAIT_S, translation_payload, wait_until, write_params

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("mode", [[], ["--processes"]], ids=["one-process", "processes"])
def test_bringup_sim_flies_and_monitors_from_odometry(mode, bringup, tiny_model, tmp_path):
    from std_msgs.msg import String

    from nl2ltl_ros.ros.bringup import Session
    from nl2ltl_ros.ros.monitor_node import MonitorWatcher
    from nl2ltl_ros.ros.qos import latched_qos

    tp = write_params(tmp_path / "t.yaml", "translator_node", model_dir=str(tiny_model))
    pp = write_params(tmp_path / "p.yaml", "planner_node", horizon=12, time_limit=30.0, odom_timeout=30.0)
    b = bringup("--sim", "--translator-params", str(tp), "--planner-params", str(pp), *mode)
    s = Session(nodes=(), client=True)
    watcher = MonitorWatcher(context=s.context)
    s.nodes.append(watcher)
    s.executor.add_node(watcher)
    s.start()
    try:  # a formula straight on `ltl` (the tiny model's translations are poor); the rest is the real thing
        assert watcher.wait_odom(2 * WAIT_S, count=5), "no odom from sim_node\n" + b.log()[-2000:]
        assert s.client.wait_for_nodes(WAIT_S, translator=False), b.log()[-2000:]
        assert wait_until(lambda: {"planner_node", "monitor_node"} <= {
            i.node_name for i in s.client.get_subscriptions_info_by_topic("odom")}), "nobody reads odom"
        pub = s.client.create_publisher(String, "ltl", latched_qos())
        # discovery is per pair of processes: until the planner has matched the sim it plans from the
        # configured start ("no odometry received"), so ask again (a new id) until it has heard odom
        for k in range(10):
            ident = f"sim-{k}"
            pub.publish(String(data=json.dumps(translation_payload(ident, "F(red_room)",
                                                                   command="go to the red room"))))
            a = s.client.wait(ident, 2 * WAIT_S)
            assert a.status and a.status["status"] in ("optimal", "feasible"), a.status
            if a.status["start_source"] != "config" or "no odometry" not in a.status["start_reason"]:
                break
        assert a.status["start_source"] == "odom", a.status
        v = watcher.wait_final(ident, a.status["horizon"] * a.status["dt"] + WAIT_S)
        assert v is not None and v["verdict"] == "satisfied" and v["final"], v
    finally:
        s.close()
    assert b.stop() == 0, b.log()[-3000:]
    assert "sim_node" in b.log() and "monitor_node" in b.log()

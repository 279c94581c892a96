"""`nl2ltl-ros bringup --sim` as a user runs it: a formula is planned from the simulated drone's
odometry, flown, and judged `satisfied` on `monitor` (subprocess, real DDS on loopback)."""

from __future__ import annotations

import signal
import subprocess
import sys

import pytest
from conftest import write_params

pytestmark = pytest.mark.ros

CLI = [sys.executable, "-m", "nl2ltl_ros.cli"]


@pytest.mark.parametrize("mode", [[], ["--processes"]], ids=["one-process", "processes"])
def test_bringup_sim_flies_and_monitors_from_odometry(mode, tiny_model, tmp_path):
    from std_msgs.msg import String

    from nl2ltl_ros.ros.bringup import Session
    from nl2ltl_ros.ros.monitor_node import MonitorWatcher
    from nl2ltl_ros.ros.qos import latched_qos

    tp = write_params(tmp_path / "t.yaml", "translator_node", model_dir=str(tiny_model))
    pp = write_params(tmp_path / "p.yaml", "planner_node", horizon=12, time_limit=10.0)
    bring = subprocess.Popen(CLI + ["bringup", "--sim", "--translator-params", str(tp), "--planner-params", str(pp)]
                             + mode, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    s = Session(nodes=(), client=True)
    watcher = MonitorWatcher(context=s.context)
    s.nodes.append(watcher)
    s.executor.add_node(watcher)
    s.start()
    try:  # a formula straight on `ltl` (the tiny model's translations are poor); the rest is the real thing
        assert watcher.wait_odom(60.0, count=5), "no odom from sim_node"
        assert s.client.wait_for_nodes(30.0, translator=False)
        import time

        end = time.monotonic() + 30.0  # the planner hears odom (discovery is per pair of processes)
        while time.monotonic() < end and not {"planner_node", "monitor_node"} <= {
                i.node_name for i in s.client.get_subscriptions_info_by_topic("odom")}:
            time.sleep(0.1)
        time.sleep(1.0)
        pub = s.client.create_publisher(String, "ltl", latched_qos())
        import json

        pub.publish(String(data=json.dumps({
            "id": "sim-1", "command": "go to the red room", "status": "ok", "ltl": "F(red_room)", "canonical": "",
            "confidence": 1.0, "candidates": [], "model": "test", "latency_ms": 0.0, "error": None})))
        a = s.client.wait("sim-1", 60.0)
        assert a.status and a.status["status"] in ("optimal", "feasible"), a.status
        assert a.status["start_source"] == "odom", a.status
        v = watcher.wait_final("sim-1", a.status["horizon"] * a.status["dt"] + 15.0)
        assert v is not None and v["verdict"] == "satisfied" and v["final"], v
    finally:
        s.close()
        bring.send_signal(signal.SIGINT)
        try:
            log = bring.communicate(timeout=40)[0]
        except subprocess.TimeoutExpired:
            bring.kill()
            log = bring.communicate()[0]
            pytest.fail("bringup --sim did not stop on Ctrl-C:\n" + log[-2000:])
    assert bring.returncode == 0, log[-3000:]
    assert "sim_node" in log and "monitor_node" in log

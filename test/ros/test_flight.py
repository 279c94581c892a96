"""Plan → flight → verdict over real DDS: the planner, sim_node and monitor_node in one Session."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import WAIT_S, wait_until, write_params

from nl2ltl_ros.planning.world import BOUNDARY_TOL
from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.ros.monitor_node import add_flight_nodes

pytestmark = pytest.mark.ros


@pytest.fixture
def flight(session_factory, tmp_path):
    """FakeTranslator (a table, no model) + the real planner at T=12 (6 s flights) + sim + monitor."""
    from rclpy.parameter import Parameter

    # odom_timeout 30 s: on a loaded machine the latest odometry may be more than the default 1 s old
    params = write_params(tmp_path / "p.yaml", "planner_node", horizon=12, dt=0.5, time_limit=30.0,
                          odom_timeout=30.0)
    s = session_factory(planner_params=str(params), real_planner=True)
    watcher = add_flight_nodes(s, sim_overrides=[Parameter("rate", value=30.0)])
    assert watcher.wait_odom(WAIT_S, count=3), "sim_node publishes no odom"
    return s, watcher


def _fly(s, watcher, text: str):
    i = s.client.send(text)
    a = s.client.wait(i, 2 * WAIT_S)
    assert a.status and a.status["status"] in ("optimal", "feasible"), a.status
    verdict = watcher.wait_final(i, a.status["horizon"] * a.status["dt"] + WAIT_S)
    return a, verdict


def _at_rest(watcher, a) -> np.ndarray:
    """The drone's state once the flight of answer ``a`` is over and it holds still (two odometry
    samples 0.3 s apart agree): a verdict such as "satisfied" comes on arrival, the flight goes on."""
    here = None

    def still() -> bool:
        nonlocal here
        before, here = here, watcher.odom_state.copy()
        return before is not None and np.allclose(before, here, atol=1e-9)

    assert wait_until(still, a.status["horizon"] * a.status["dt"] + WAIT_S, every=0.3), "the drone never came to rest"
    return here


def test_a_command_is_flown_and_monitored_to_satisfied(flight):
    s, watcher = flight
    a, v = _fly(s, watcher, "go to the red room")
    assert v is not None and v["verdict"] == "satisfied" and v["final"], v
    assert m.schema_errors(v, "monitor") == []
    assert v["formula"] == a.status["ltl"] and v["plan_start"] == a.status["path_stamp"]
    history = watcher.verdicts[a.id]
    assert history[0]["verdict"] == "pending" and not history[0]["final"]
    last = a.path.poses[-1].pose.position
    rest = _at_rest(watcher, a)
    assert np.allclose(rest[:3], [last.x, last.y, last.z], atol=1e-6)  # the sim holds the plan's last pose
    assert s.planner_node.world.regions["red_room"].contains(rest[:3], BOUNDARY_TOL)  # closed regions


def test_the_next_command_is_planned_from_where_the_drone_is(flight):
    s, watcher = flight
    a1, v1 = _fly(s, watcher, "go to the red room")
    assert v1["verdict"] == "satisfied"
    here = _at_rest(watcher, a1)  # where the next plan must start
    a2, v2 = _fly(s, watcher, "visit the blue room")
    assert a2.status["start_source"] == "odom", a2.status
    assert np.allclose(a2.status["start"][:3], here[:3], atol=1e-6)
    assert np.allclose([a2.path.poses[0].pose.position.x, a2.path.poses[0].pose.position.y], here[:2], atol=1e-6)
    assert v2["verdict"] == "satisfied", v2


def test_sim_ignores_a_path_it_cannot_follow(flight):
    from nav_msgs.msg import Path

    from nl2ltl_ros.ros.qos import latched_qos

    s, watcher = flight
    before = watcher.odom_state.copy()
    pub = s.client.create_publisher(Path, "plan", latched_qos())
    bad = Path()
    bad.header.frame_id = "odom"  # another frame: no tf here

    def rejected() -> bool:  # published until heard (the sim reads plan volatile: no latched replay)
        pub.publish(bad)
        return s.sim_node.rejected >= 1

    assert wait_until(rejected, every=0.1)
    n = watcher.odom_count
    assert watcher.wait_odom(WAIT_S, count=n + 3)  # still flying (holding), still publishing
    assert np.allclose(watcher.odom_state[:3], before[:3])


def test_demo_mission_three_legs_each_from_the_drone_and_satisfied(tmp_path):
    """The demo's mission with the table translator: three legs, each planned from odom, each
    satisfied, streamed live to an .rrd (plans, the drone on ros_time, verdicts)."""
    from fakes import FakeTranslator
    from rerun.chunk import RrdReader

    from nl2ltl_ros.demo.run import run_demo

    rrd = tmp_path / "mission.rrd"
    legs = ("swing by landmark 1 before ending up in the red room", "visit the blue room", "go to the red room")
    code, rows = run_demo(model_dir=None, translator=FakeTranslator(), commands=legs, rrd=rrd, max_minutes=None,
                          horizon=16, time_limit=30.0, log=lambda *_: None)
    assert code == 0, [(r["command"], r["plan"], r["verdict"]) for r in rows]
    assert [r["verdict"] for r in rows] == ["satisfied"] * 3
    assert [r["start_source"] for r in rows] == ["odom"] * 3
    assert np.linalg.norm(np.subtract(rows[1]["start"][:3], rows[0]["start"][:3])) > 1.0  # leg 2 began elsewhere
    summary: dict = {}  # entity -> its chunks' summary lines
    for ln in str(RrdReader(rrd).store().summary()).splitlines():
        if ln.startswith("/"):
            summary[ln.split()[0]] = summary.get(ln.split()[0], "") + ln
    assert "'ros_time'" in summary["/world/drone"] and "Transform3D" in summary["/world/drone"]
    assert "LineStrips3D" in summary["/world/plan"] and "TextDocument" in summary["/monitor"]
    assert "/world/regions/red_room" in summary

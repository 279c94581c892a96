"""A start sent with the request: carried command -> ltl -> planner, it wins over odometry and the
configured start (``start_source`` request); an unusable one is answered with an error naming why
(real DDS, the fake translator and planner)."""

from __future__ import annotations

import json
import subprocess
import time

import numpy as np
import pytest
from conftest import CLI, WAIT_S, translation_payload, wait_until

from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.ros.odom import odom_qos, state_to_odometry

pytestmark = pytest.mark.ros

ODOM = np.array([2.0, 3.0, 1.5, 0.1, -0.2, 0.3, 0.5, -0.4, 0.2, 0.05, 0.1, -0.3])
REQUESTED = [9.0, 6.0, 2.0]
STATE12 = [3.0, 2.0, 4.0, 0.0, 0.0, 0.5, 0.2, -0.1, 0.0, 0.0, 0.0, 0.1]


def test_command_and_translation_carry_an_optional_start():
    cmd = m.parse_command('{"id": "a", "command": "visit the blue room", "start": [6, 4, 1]}')
    assert cmd.start == (6, 4, 1) and cmd.replay_key != m.parse_command('{"id": "a", "command": "x"}').replay_key
    assert m.parse_command('{"id": "a", "command": "hi"}').start is None
    assert m.parse_command("plain text").start is None
    with pytest.raises(m.PayloadError, match="start"):
        m.parse_command('{"id": "a", "command": "hi", "start": ["x", 1, 2]}')
    base = translation_payload("t", "F(blue_room)")
    assert m.parse_ltl(json.dumps(base)).start is None
    assert m.parse_ltl(json.dumps({**base, "start": STATE12})).start == tuple(STATE12)


@pytest.fixture
def nodes_with_odom(session_factory):
    """Both nodes, and fresh odometry on ``odom`` (so a request start has something to beat)."""
    from nav_msgs.msg import Odometry
    from rclpy.parameter import Parameter

    # odometry up to 30 s old counts: on a loaded machine a command may take seconds to reach the planner
    s = session_factory(planner_overrides=[Parameter("odom_timeout", value=30.0)])
    pub = s.client.create_publisher(Odometry, "odom", odom_qos())
    assert wait_until(lambda: pub.get_subscription_count() >= 1), "the planner does not read odom"
    now = s.client.get_clock().now().nanoseconds * 1e-9
    for _ in range(3):  # best-effort reader: send a few
        pub.publish(state_to_odometry(ODOM, now))
        time.sleep(0.05)
    return s


def _command(s, ident: str, start=None):
    s.client.send("visit the blue room", ident, start=start)
    a = s.client.wait(ident, WAIT_S)
    assert a.translation is not None and a.status is not None, ident
    assert m.schema_errors(a.translation, "translation") == [] and m.schema_errors(a.status, "plan_status") == []
    return a


def _publish_ltl(s, ident: str, start) -> dict:
    from std_msgs.msg import String

    from nl2ltl_ros.ros.qos import latched_qos

    payload = translation_payload(ident, "F(blue_room)", start=start)
    tpub = s.client.create_publisher(String, "ltl", latched_qos())
    tpub.publish(String(data=json.dumps(payload).replace("Infinity", "1e400")))  # 1e400 reads back as inf
    a = s.client.wait(ident, WAIT_S)
    assert a.status is not None and m.schema_errors(a.status, "plan_status") == []
    return a.status


def test_a_request_start_wins_over_odometry(nodes_with_odom):
    s = nodes_with_odom
    a = _command(s, "req-1", REQUESTED)
    assert a.translation["start"] == REQUESTED
    st = a.status
    assert st["status"] == "optimal" and st["start_source"] == "request" and st["start_reason"] == ""
    assert st["start"] == REQUESTED + [0.0] * 9
    first = a.path.poses[0].pose.position
    assert [first.x, first.y, first.z] == pytest.approx(REQUESTED)


def test_no_start_keeps_the_odometry_rule(nodes_with_odom):
    a = _command(nodes_with_odom, "plain-1")
    assert "start" not in a.translation
    assert a.status["start_source"] == "odom" and np.allclose(a.status["start"], ODOM)


def test_a_12_number_start_on_ltl_is_the_full_state(nodes_with_odom):
    st = _publish_ltl(nodes_with_odom, "ltl-12", STATE12)
    assert st["start_source"] == "request" and st["start"] == pytest.approx(STATE12)


@pytest.mark.parametrize("start, why", [
    ([1.0, 2.0, 3.0, 4.0, 5.0], "5 numbers: give 3 (position) or 12"),
    ([50.0, 4.0, 1.0], "outside the map bounds"),
    ([], "0 numbers"),
])
def test_an_invalid_start_is_answered_with_an_error(nodes_with_odom, start, why):
    s = nodes_with_odom
    ident = f"bad-{len(start)}-{why[:3]}"
    a = _command(s, ident, start)
    assert a.translation["status"] == "ok" and a.status is not None
    assert a.status["id"] == ident and a.status["status"] == "error"
    assert a.status["reason"].startswith("invalid start: ") and why in a.status["reason"], a.status
    assert ident not in {k for k, v in s.client.answers.items() if v.path is not None}
    st = _publish_ltl(s, ident + "-ltl", start)  # straight on ltl: the planner checks it the same way
    assert st["status"] == "error" and st["id"] == ident + "-ltl" and why in st["reason"]


@pytest.mark.parametrize("number, why", [("NaN", "NaN is not valid JSON"), ("1e400", "NaN or infinite")])
def test_a_non_finite_start_is_refused_with_the_id(nodes_with_odom, number, why):
    s = nodes_with_odom
    ident = f"nonfinite-{number}"
    s.client.send_raw(f'{{"id": "{ident}", "command": "visit the blue room", "start": [{number}, 4, 1]}}')
    a = s.client.wait(ident, WAIT_S, plan=False)
    assert a.translation["id"] == ident and a.translation["status"] == "error" and why in a.translation["error"]
    st = _publish_ltl(s, ident + "-ltl", [6.0, 4.0, 1e400])  # straight on ltl: the planner refuses it
    assert st["status"] == "error" and st["id"] == ident + "-ltl"
    assert st["reason"] == "invalid start: start holds NaN or infinite values"


def test_the_same_id_with_another_start_is_a_conflict_not_a_replay(nodes_with_odom):
    s = nodes_with_odom
    assert _command(s, "same-1", REQUESTED).status["start_source"] == "request"
    s.client.answers.pop("same-1")
    s.client.send("visit the blue room", "same-1", start=[3.0, 3.0, 3.0])
    a = s.client.wait("same-1", WAIT_S, plan=False)
    assert a.translation["status"] == "error" and "id reused" in a.translation["error"]


def test_send_start_flag_plans_from_there(nodes_with_odom):
    cli = CLI + ["send", "visit the blue room", "--json", "--timeout", "60"]
    out = subprocess.run(cli + ["--start", "9,6,2"], capture_output=True, text=True, timeout=180)
    assert out.returncode == 0, out.stderr
    translation, status = (json.loads(line) for line in out.stdout.splitlines())
    assert translation["start"] == REQUESTED and status["start_source"] == "request"
    assert status["start"][:3] == REQUESTED
    out = subprocess.run(cli + ["--start", "50,4,1"], capture_output=True, text=True, timeout=180)
    assert out.returncode == 1 and "outside the map bounds" in out.stdout
    out = subprocess.run(cli + ["--start", "6,four,1"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and "not comma-separated numbers" in out.stderr


def test_a_start_over_the_limits_or_huge_is_answered_under_its_id(session_factory):
    """A start attitude rate over its limit is "start state outside the limits", not "infeasible"; a
    401-digit integer (OverflowError in float()) is refused as a number, under the request's id."""
    from fakes import FakePlanner

    from nl2ltl_ros.planning import PlannerConfig

    planner = FakePlanner()
    planner.config = PlannerConfig()  # the limits the node checks a start against
    s = session_factory(planner=planner)
    st = _publish_ltl(s, "rate-1", [6.0, 4.0, 1.0, 0, 0, 0, 0, 0, 0, 0, 3.5, 0])
    assert st["id"] == "rate-1" and st["status"] == "error"
    assert st["reason"] == "invalid start: start state outside the limits: pitch rate 3.5 rad/s exceeds max_attitude_rate 2"
    big = "1" + "0" * 400
    s.client.send_raw(f'{{"id": "huge-1", "command": "visit the blue room", "start": [6, {big}, 1]}}')
    a = s.client.wait("huge-1", WAIT_S, plan=False)
    assert a.translation["status"] == "error" and "start[1] = a number over 1e308 is too large" in a.translation["error"]
    from std_msgs.msg import String

    from nl2ltl_ros.ros.qos import latched_qos

    text = json.dumps(translation_payload("huge-2", "F(blue_room)", start=[6, 4, 1])).replace("[6, 4, 1]", f"[6, 4, {big}]")
    s.client.create_publisher(String, "ltl", latched_qos()).publish(String(data=text))
    a = s.client.wait("huge-2", WAIT_S)
    assert a.status is not None and a.status["id"] == "huge-2" and a.status["status"] == "error"
    assert "start[2] = a number over 1e308" in a.status["reason"]
    assert planner.calls == 0

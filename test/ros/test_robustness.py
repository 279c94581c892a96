"""Bad input, bursts, back-pressure and late joiners (in-process, real DDS on loopback)."""

from __future__ import annotations

import json
import threading

import pytest
from conftest import WAIT_S, rss_mb, wait_until
from fakes import FakePlanner, FakeTranslator
from rclpy.parameter import Parameter
from std_msgs.msg import String

from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.ros.qos import latched_qos

pytestmark = pytest.mark.ros

# (what is sent on `command`, expected translation status, expected plan status)
BAD_COMMANDS = [
    ("", "error", "error"),
    ("   \n\t", "error", "error"),
    ("go to the red room " * 5300, "error", "error"),  # ~100 kB
    (b"\xff\xfe\x80 go to the red room", "error", "error"),  # not UTF-8
    ("{\"id\": \"j1\", \"command\": \"go to", "error", "error"),  # malformed JSON
    (json.dumps({"id": "j2"}), "error", "error"),  # missing field
    (json.dumps({"command": "go to the red room"}), "error", "error"),
    (json.dumps({"id": "j3", "command": 7}), "error", "error"),
    (json.dumps({"id": "x" * 500, "command": "go to the red room"}), "error", "error"),  # id too long
    (json.dumps({"id": "", "command": "go to the red room"}), "error", "error"),
    ('{"id": "j4", "command": "go", "id": "dup"}', "clarify", "error"),  # duplicate key: JSON keeps the last
    (json.dumps(["go"]), "clarify", "error"),  # not an object: plain text the model is unsure of
    ("go to the kitchen", "ok", "error"),  # translates to an AP the world does not have
    ("crash", "error", "error"),  # the model raises
    ("something the model is unsure about", "clarify", "error"),
]


def _answers(client, n_before: int, count: int, timeout: float = WAIT_S, translation: bool = True):
    def done():
        return [a for a in list(client.answers.values())[n_before:] if (a.translation or not translation) and a.status]

    wait_until(lambda: len(done()) >= count, timeout)
    return done() or [a for a in list(client.answers.values())[n_before:] if a.translation]


def test_bad_command_corpus(session_factory):
    s = session_factory()
    for data, want_t, want_p in BAD_COMMANDS:
        n = len(s.client.answers)
        s.client.send_raw(data)
        got = _answers(s.client, n, 1)
        assert got, f"no answer to {data[:40]!r}"
        a = got[0]
        assert m.schema_errors(a.translation, "translation") == []
        assert (a.translation["status"], a.status["status"]) == (want_t, want_p), (data[:40], a.translation, a.status)
        if want_t == "error":
            assert a.translation["error"]
    counted = s.translator_node.counts  # counted just after publishing: the answer may arrive first
    assert wait_until(lambda: counted["answered"] == len(BAD_COMMANDS)), counted
    assert s.translator_node.counts["internal_errors"] == s.planner_node.counts["internal_errors"] == 0
    ident = s.client.send("visit the blue room")  # still alive and well
    assert s.client.wait(ident, WAIT_S).status["status"] == "optimal"


def test_bad_formula_corpus(session_factory):
    from nl2ltl_ros.planning import Planner, PlannerConfig

    s = session_factory(nodes=("planner",), planner=Planner(PlannerConfig(horizon=10, time_limit=30.0)))
    pub = s.client.create_publisher(String, "ltl", latched_qos())
    cases = [
        ("F kitchen", "error", "unknown atomic proposition"),
        ("F ( landmark_2 & ! green_room )", "infeasible", ""),  # unsatisfiable in this world
        ("F ( ( blue_room", "error", "malformed formula"),
        ("", "error", "empty"),
        ("{\"id\": \"x\"", "error", "malformed JSON"),
        (json.dumps({"id": "y", "ltl": "F a"}), "error", "required property"),
        ("G " * 30000, "error", "too long"),
    ]
    for text, want, words in cases:
        n = len(s.client.answers)
        pub.publish(String(data=text))
        got = _answers(s.client, n, 1, translation=False)
        assert got and got[0].status["status"] == want, (text[:30], got and got[0].status)
        assert words in got[0].status["reason"]
    pub.publish(m.encode_string_cdr(b"F \xff"))
    assert wait_until(lambda: any("UTF-8" in (a.status or {}).get("reason", "") for a in list(s.client.answers.values())))
    assert wait_until(lambda: s.planner_node.counts["answered"] == len(cases) + 1), s.planner_node.counts
    assert s.planner_node.counts["internal_errors"] == 0


def test_burst_of_1000_commands_every_id_answered(session_factory):
    s = session_factory(translator=FakeTranslator(), planner=FakePlanner(horizon=4))
    rss0 = rss_mb()
    ids = [s.client.send(f"echo {k}", ident=f"b{k}") for k in range(1000)]
    got = s.client.wait_all(ids, timeout=4 * WAIT_S)
    missing_t = [i for i in ids if got[i].translation is None]
    missing_p = [i for i in ids if got[i].status is None]
    assert not missing_t and not missing_p, (len(missing_t), len(missing_p))
    assert all(got[i].translation["id"] == i and got[i].status["status"] == "optimal" for i in ids)
    grown = rss_mb() - rss0
    assert grown < 150, f"memory grew by {grown:.0f} MB for 1000 commands"
    assert s.translator_node.pending() == 0 and s.planner_node.pending() == 0


def test_full_queue_is_answered_not_dropped(session_factory):
    gate = threading.Event()  # the first translation holds until all 40 commands are in
    s = session_factory(translator=FakeTranslator(gate=gate), translator_overrides=[Parameter("queue_size", value=5)])
    try:
        ids = [s.client.send(f"echo {k}") for k in range(40)]
        assert wait_until(lambda: s.translator_node.counts["received"] == 40)
    finally:
        gate.set()
    got = s.client.wait_all(ids, timeout=2 * WAIT_S)
    statuses = [got[i].translation["status"] if got[i].translation else None for i in ids]
    assert None not in statuses
    busy = [i for i in ids if got[i].translation["status"] == "error"]
    assert busy and all("busy" in got[i].translation["error"] for i in busy)
    assert statuses.count("ok") >= 5


def test_late_planner_receives_the_last_formula(session_factory):
    t = session_factory(nodes=("translator",))
    first = t.client.send("go to the blue room")
    last = t.client.send("go to the red room")
    assert t.client.wait(last, WAIT_S, plan=False).translation["status"] == "ok"
    p = session_factory(nodes=("planner",))  # started after the translator published
    a = p.client.wait(last, WAIT_S)
    assert a.status and a.status["id"] == last and a.status["status"] == "optimal"
    assert a.path is not None
    assert first not in p.client.answers or p.client.answers[first].status is None
    assert p.planner_node.counts["received"] == 1


def test_resent_id_is_answered_once(session_factory):
    tr = FakeTranslator()
    s = session_factory(translator=tr)
    for _ in range(3):
        s.client.send_raw(json.dumps({"id": "same", "command": "go to the red room"}))
    a = s.client.wait("same", WAIT_S)
    counts = s.translator_node.counts
    assert wait_until(lambda: counts["resent"] + counts["replayed"] == 2), counts  # the other two, not translated
    assert a.translation["status"] == "ok" and tr.calls == 1

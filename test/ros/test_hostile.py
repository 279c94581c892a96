"""Hostile input classes (issue 11 §0/§1) against the real nodes, over DDS on loopback.

Each case is sent as a real std_msgs/String; the test asserts the node answers it
(with the request's id when one can be read), keeps answering afterwards and never
counts an internal error.
"""

from __future__ import annotations

import json

import pytest
from conftest import WAIT_S, translation_payload, wait_until
from fakes import FakeTranslator
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from nl2ltl_ros.ros import messages as m
from nl2ltl_ros.ros.qos import latched_qos

pytestmark = [pytest.mark.ros, pytest.mark.timeout(300)]


def _new_answers(client, before: set, plan: bool = True):
    return [a for i, a in list(client.answers.items()) if i not in before and a.translation
            and (a.status or not plan)]


# (raw command, id the answers must carry or None for "a generated one", words in the error)
HOSTILE_COMMANDS = [
    ('{"id":"sur1","command":"go to the blue room \\ud800"}', "sur1", "surrogate"),
    ('{"id":"sur2","command":"go to the blue room \\udc00 now"}', "sur2", "surrogate"),
    ('{"id":"\\ud800x","command":"go to the blue room"}', None, "surrogate"),
    ('{"a":' * 200000, None, "too long"),  # 1 MB: refused before parsing
    ('{"a":' * 2000, None, "nested deeper"),
    ('{"id":"deep1","command":' + "[" * 5000, "deep1", "nested deeper"),
    ('{"command":' + "[" * 40 + "]" * 40 + ', "id":"late1"}', "late1", "nested deeper"),  # id after the deep part
    ('{"id":' + "9" * 5001 + ',"command":"go"}', None, "malformed JSON"),
    ('{"id":"nan1","command":NaN}', "nan1", "NaN"),
]


def test_hostile_commands_are_answered_with_their_id(session_factory):
    s = session_factory()
    for raw, ident, words in HOSTILE_COMMANDS:
        before = set(s.client.answers)
        s.client.send_raw(raw)
        assert wait_until(lambda: _new_answers(s.client, before)), f"no answer to {raw[:40]!r}"
        (a,) = _new_answers(s.client, before)
        assert a.translation["status"] == "error" and words in a.translation["error"], (raw[:40], a.translation)
        assert a.status["status"] == "error"
        if ident is not None:
            assert a.id == ident
    for node in (s.translator_node, s.planner_node):
        assert node.counts["internal_errors"] == 0
    ident = s.client.send("visit the blue room")  # both nodes still alive
    assert s.client.wait(ident, WAIT_S).status["status"] == "optimal"


def test_bom_before_json_is_read_as_json(session_factory):
    tr = FakeTranslator()
    s = session_factory(translator=tr)
    s.client.send_raw('\ufeff{"id": "bom1", "command": "visit the blue room"}')
    a = s.client.wait("bom1", WAIT_S)
    assert a.translation["command"] == "visit the blue room" and a.status["status"] == "optimal"
    assert tr.calls == 1


def _translation(ident, ltl, **kw):
    return translation_payload(ident, ltl, confidence=0.9, **kw)  # 0.9: replaced by NaN below


def test_hostile_ltl_messages_are_answered(session_factory):
    s = session_factory(nodes=("planner",))
    pub = s.client.create_publisher(String, "ltl", latched_qos())
    chain = "F blue_room"
    for k in range(20):  # 2^20 nodes once <-> is rewritten: refused before anything is built
        chain = f"(F green_room <-> {chain})"
    cases = [
        ('{"id":"l1","command":"c","status":"ok","ltl":"F \\ud800","canonical":"","confidence":1,'
         '"candidates":[],"model":"","latency_ms":0,"error":null}', "l1", "surrogate"),
        (json.dumps(_translation("l2", "F blue_room")).replace("0.9", "NaN"), "l2", "NaN"),
        (json.dumps(_translation("l3", chain)), "l3", "too large"),
        (json.dumps(_translation("l4", chain.replace("<->", "xor"))), "l4", "too large"),
        (json.dumps(_translation("l5", "F(" * 800 + "blue_room" + ")" * 800)), "l5", "optimal"),  # Spot: F F a = F a
        (json.dumps(_translation("l6", "{a;b}[]-> c")), "l6", "not supported"),
        (json.dumps(_translation("l7", "X[2] blue_room")), "l7", "optimal"),  # Spot's bounded X is LTL
    ]
    for raw, ident, words in cases:
        pub.publish(String(data=raw))
        assert wait_until(lambda: ident in s.client.answers and s.client.answers[ident].status), raw[:60]
        st = s.client.answers[ident].status
        assert words in st["reason"] or st["status"] == words, (ident, st)
    assert s.planner_node.counts["internal_errors"] == 0


def test_default_qos_publisher_on_ltl_is_planned_once(session_factory):
    s = session_factory(nodes=("planner",))
    volatile = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
    vpub = s.client.create_publisher(String, "ltl", volatile)  # what `ros2 topic pub` makes
    lpub = s.client.create_publisher(String, "ltl", latched_qos())
    assert wait_until(lambda: vpub.get_subscription_count() >= 1 and lpub.get_subscription_count() >= 1)
    vpub.publish(String(data=json.dumps(_translation("vol1", "F blue_room"))))
    lpub.publish(String(data=json.dumps(_translation("lat1", "F red_room"))))
    for ident in ("vol1", "lat1"):
        assert wait_until(lambda: ident in s.client.answers and s.client.answers[ident].status), ident
        assert s.client.answers[ident].status["status"] == "optimal"
    # a last sample on the volatile publisher, answered after the others were handled: by then a
    # second copy of the latched one (through the transient-local subscription) would be counted too
    vpub.publish(String(data=json.dumps(_translation("vol2", "F green_room"))))
    assert wait_until(lambda: "vol2" in s.client.answers and s.client.answers["vol2"].status)
    assert s.planner_node.counts["received"] == 3  # the latched sample reached both subscriptions: once


def test_reused_id_with_another_command_is_an_error(session_factory):
    s = session_factory()
    first = s.client.send("swing by landmark 1 before ending up in the red room", "same-id")
    assert s.client.wait(first, WAIT_S).status["status"] == "optimal"
    before = s.client.answers["same-id"].translation
    got = []
    sub = s.client.create_subscription(String, "ltl", lambda msg: got.append(json.loads(msg.data)), 10)
    s.client.send_raw(json.dumps({"id": "same-id", "command": "go to the blue room"}))
    assert wait_until(lambda: any(g["status"] == "error" for g in got))
    err = [g for g in got if g["status"] == "error"][0]
    assert err["id"] == "same-id" and "id reused with a different command" in err["error"]
    assert all(g["ltl"] != "F(blue_room)" for g in got)  # never another command's formula
    assert before["ltl"] == "F(landmark_1 & F(red_room))"
    s.client.destroy_subscription(sub)


def test_resent_request_is_translated_and_planned_once(session_factory):
    from fakes import FakePlanner

    tr, pl = FakeTranslator(), FakePlanner()
    s = session_factory(translator=tr, planner=pl)
    raw = json.dumps({"id": "again", "command": "go to the red room"})
    for _ in range(100):
        s.client.send_raw(raw)
    assert wait_until(lambda: s.translator_node.counts["received"] == 100)
    assert s.client.wait("again", WAIT_S).status["status"] == "optimal"
    assert tr.calls == 1 and pl.calls == 1
    # a restarted translator (empty memory) translates it again: the planner replays, does not re-plan
    t2 = session_factory(nodes=("translator",), translator=FakeTranslator())
    t2.client.send_raw(raw)
    assert wait_until(lambda: s.planner_node.counts["replayed"] >= 1)
    assert pl.calls == 1


def test_sent_ids_are_unique_uuids(session_factory):
    s = session_factory()
    ids = {s.client.send("visit the blue room") for _ in range(5)}
    assert len(ids) == 5 and all(len(i) == len("client-") + 32 for i in ids)


def test_logged_text_cannot_forge_log_lines():
    forged = "x\n[FATAL] [1.0] [planner_node]: \x1b[31mowned"
    line = m.safe_log(forged)
    assert "\n" not in line and "\x1b" not in line and "\\n[FATAL]" in line and "\\x1b[31m" in line
    assert m.safe_log("\ud800") == "\ufffd"


def test_ids_with_control_characters_are_escaped_in_both_nodes_logs(session_factory, capfd):
    s = session_factory()
    forged = "x\n[FATAL] [0.0] [planner_node]: \u001b[31mforged"
    s.client.send_raw(json.dumps({"id": forged, "command": "   "}))  # an empty command: both nodes log it
    assert s.client.wait(forged, WAIT_S).status["status"] == "error"
    escaped, err = "\\n[FATAL] [0.0] [planner_node]: \\x1b[31mforged", ""

    def both_logged() -> bool:  # the log lines may be written after the answers were published
        nonlocal err
        err += capfd.readouterr().err
        return err.count(escaped) >= 2

    assert wait_until(both_logged, every=0.2), err[-2000:]
    assert not any(line.startswith("[FATAL]") for line in err.splitlines())

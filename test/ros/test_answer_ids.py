"""Every answer carries the request's own id, also when the node fails on the request (issue 25)."""

from __future__ import annotations

import json

import pytest

from nl2ltl_ros.ros.worker_node import _request_id

pytestmark = pytest.mark.ros


@pytest.mark.parametrize("text, ident", [
    ('{"id": "mine-1", "command": "x"}', "mine-1"),
    ('\ufeff {"command": "x", "id": "mine-2", "start": [1e999]}', "mine-2"),
    ('{"id": "mine-3", "command": "unterminated', "mine-3"),  # not JSON whole: the key alone
])
def test_an_internal_error_is_answered_under_the_requests_id(text, ident):
    assert _request_id(text) == ident


@pytest.mark.parametrize("text", ["plain text", "", '{"id": 5}', '{"nested": {"id": "inner"}}'])
def test_without_a_readable_id_a_fresh_one(text):
    assert _request_id(text).startswith("cmd-")


def test_a_nul_in_the_text_cannot_collide_with_another_requests_replay_key():
    """The key was text + "\\x00start=[...]": the same id with that very text and no start replayed the
    other request's answer instead of "id reused"."""
    from nl2ltl_ros.ros import messages as m
    from nl2ltl_ros.ros.replay import CONFLICT, NEW, REPLAY, ReplayMemory

    with_start = m.parse_command('{"id": "k", "command": "visit the blue room", "start": [1.0, 2.0, 3.0]}')
    forged = m.parse_command('{"id": "k", "command": "visit the blue room\\u0000start=[1.0, 2.0, 3.0]"}')
    assert "\x00" in forged.text and forged.replay_key != with_start.replay_key
    memory = ReplayMemory()
    assert memory.claim("k", with_start.replay_key) == (NEW, None)
    memory.finish("k", with_start.replay_key, {"answer": 1})
    assert memory.claim("k", forged.replay_key) == (CONFLICT, None)
    assert memory.claim("k", with_start.replay_key) == (REPLAY, {"answer": 1})
    base = {"id": "t", "command": "c", "status": "ok", "canonical": "", "confidence": 1.0, "candidates": [],
            "model": "m", "latency_ms": 0.0, "error": None}
    a = m.parse_ltl(json.dumps({**base, "ltl": "F(blue_room)", "start": [1.0, 2.0, 3.0]}))
    b = m.parse_ltl(json.dumps({**base, "ltl": "F(blue_room)\x00start=[1.0, 2.0, 3.0]"}))
    assert a.replay_key != b.replay_key


def _translation(ident: str, ltl: str, **kw) -> dict:
    p = {"id": ident, "command": "c", "status": "ok", "ltl": ltl, "canonical": "", "confidence": 1.0,
         "candidates": [], "model": "test", "latency_ms": 0.0, "error": None}
    p.update(kw)
    return p


def test_the_planners_size_limit_counts_the_formula_not_the_envelope():
    """beam_size 50, top_k 50 made every translation 6,161 characters: none was planned under its id."""
    from nl2ltl_ros.ros import messages as m

    big = _translation("env-1", "F(blue_room)", command="\x1b" * 920,  # 5,520 characters once escaped
                       candidates=[{"ltl": f"F(blue_room) & F(room_{k})", "confidence": 0.01} for k in range(50)])
    text = json.dumps(big)
    assert len(text) > 5000
    assert m.parse_ltl(text, max_chars=5000).id == "env-1"
    with pytest.raises(m.PayloadError, match="formula too long: 5001 characters .limit 5000.") as e:
        m.parse_ltl(json.dumps(_translation("env-2", "a" * 5001)), max_chars=5000)
    assert e.value.id == "env-2"
    with pytest.raises(m.PayloadError, match="formula message too long") as e:  # a flood: refused unparsed
        m.parse_ltl(json.dumps(_translation("env-3", "F(a)", command="x" * 300_000)), max_chars=5000)
    assert e.value.id == "env-3"
    with pytest.raises(m.PayloadError, match="formula too long"):
        m.parse_ltl("G " * 3000, max_chars=5000)  # a bare formula is all formula


def test_a_long_translation_is_planned_under_its_own_id(session_factory):
    from std_msgs.msg import String

    from nl2ltl_ros.ros.qos import latched_qos

    s = session_factory()
    payload = _translation("long-1", "F(blue_room)", command="\x1b" * 920,
                           candidates=[{"ltl": "F(blue_room)", "confidence": 0.02}] * 50)
    s.client.create_publisher(String, "ltl", latched_qos()).publish(String(data=json.dumps(payload)))
    from conftest import WAIT_S

    a = s.client.wait("long-1", WAIT_S)
    assert a.status is not None and a.status["id"] == "long-1" and a.status["status"] == "optimal", a.status

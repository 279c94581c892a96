"""Payload contracts (no DDS): parsing, validation on the way in and out, CDR decoding."""

from __future__ import annotations

import json

import numpy as np
import pytest

from nl2ltl_ros.planning import PlanResult, PlanStatus
from nl2ltl_ros.ros import messages as m


def test_schemas_are_valid_json_schema():
    from jsonschema import Draft202012Validator

    from nl2ltl_ros.resources import schema_dir

    names = sorted(p.name for p in schema_dir().glob("*.schema.json"))
    assert {"command.schema.json", "plan_status.schema.json", "translation.schema.json"} <= set(names)
    for n in names:
        Draft202012Validator.check_schema(json.loads((schema_dir() / n).read_text()))


def test_plain_and_json_commands():
    c = m.parse_command("  go to the red room ")
    assert c.text == "go to the red room" and c.id.startswith("cmd-")
    c = m.parse_command(json.dumps({"id": "a1", "command": "visit the blue room"}))
    assert (c.id, c.text) == ("a1", "visit the blue room")


@pytest.mark.parametrize("data, words", [
    ("", "empty command"),
    ("   ", "empty command"),
    ("x" * 100_000, "too long"),
    ("{not json", "malformed JSON"),
    ('{"id": "q"}', "'command' is a required property"),
    ('{"command": "go"}', "'id' is a required property"),
    ('{"id": "q", "command": "go", "extra": 1}', "Additional properties"),
    ('{"id": 5, "command": "go"}', "is not of type 'string'"),
    ('{"id": "q", "command": "  "}', "empty command"),
])
def test_bad_commands_raise_with_reason(data, words):
    with pytest.raises(m.PayloadError) as e:
        m.parse_command(data)
    assert words in e.value.reason
    assert e.value.id and len(e.value.text) <= m.ERROR_TEXT_CHARS


def test_bad_command_keeps_its_id_when_readable():
    with pytest.raises(m.PayloadError) as e:
        m.parse_command('{"id": "mine", "command": ""}')
    assert e.value.id == "mine"


def test_cdr_round_trip_and_non_utf8():
    assert m.decode_string_cdr(m.encode_string_cdr("grüß".encode())) == "grüß"
    with pytest.raises(m.PayloadError, match="not valid UTF-8"):
        m.decode_string_cdr(m.encode_string_cdr(b"\xff\xfe go"))
    with pytest.raises(m.PayloadError, match="truncated"):
        m.decode_string_cdr(b"\x00\x01")


def test_rclpy_serialization_matches_our_cdr():
    from rclpy.serialization import deserialize_message, serialize_message
    from std_msgs.msg import String

    raw = serialize_message(String(data="F blue_room"))
    assert m.decode_string_cdr(raw) == "F blue_room"
    assert deserialize_message(m.encode_string_cdr(b"hello"), String).data == "hello"


def test_translation_payload_from_real_result_types():
    from nl2ltl_ros.translation import Candidate, TranslationResult, TranslationStatus

    r = TranslationResult(TranslationStatus.OK, "go", "tiny", ltl="F(blue_room)", canonical="finally ( the blue room )",
                          confidence=0.9, candidates=[Candidate("F ( blue_room )", "F(blue_room)", -0.1, 0.9)],
                          latency_ms=12.0)
    p = m.translation_payload("i1", "go", r)
    m.validate(p, "translation")
    assert p["candidates"][0] == {"ltl": "F(blue_room)", "confidence": 0.9, "text": "F ( blue_room )"}
    bad = TranslationResult(TranslationStatus.ERROR, "go", "tiny", error="")
    p = m.translation_payload("i2", "go", bad)
    assert p["status"] == "error" and p["error"]
    m.validate(p, "translation")


def test_outgoing_payloads_are_checked():
    p = m.translation_error_payload("i", "cmd", "reason")
    m.validate(p, "translation")
    p["status"] = "ok"  # ok without a formula breaks the contract
    with pytest.raises(m.PayloadError):
        m.dump(p, "translation")


def test_plan_status_payload():
    r = PlanResult(PlanStatus.OPTIMAL, "fine", times=np.arange(3) * 0.5, states=np.zeros((3, 12)),
                   loop_index=1, objective=float("nan"), solve_time=0.2, verified=True, horizon=2, dt=0.5)
    p = m.plan_status_payload("i", r, ltl="F a", path_stamp=12.5, latency_ms=3)
    m.validate(p, "plan_status")
    assert p["objective"] is None and p["loop_index"] == 1
    m.validate(m.plan_error_payload("i", "nope"), "plan_status")


def test_parse_ltl_accepts_translation_or_bare_formula():
    assert m.parse_ltl("F ( blue_room )").ltl == "F ( blue_room )"
    t = m.translation_error_payload("z", "c", "bad")
    assert m.parse_ltl(json.dumps(t)).status == "error"
    for bad in ("", "{oops", json.dumps({"id": "x"})):
        with pytest.raises(m.PayloadError):
            m.parse_ltl(bad)

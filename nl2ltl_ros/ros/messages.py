"""JSON payloads on the String topics: build, parse and validate (no rclpy here).

Contracts live in ``msg_schemas/*.schema.json``; every payload is validated on
the way in (:func:`parse_command`, :func:`parse_ltl`) and on the way out (the
``*_message`` builders).  Bad input raises :class:`PayloadError`, whose
``reason`` the nodes publish as an ``error`` answer.  The nodes read topics raw
(serialized CDR) and decode the string here, so a sender publishing non-UTF-8
bytes gets an error answer instead of crashing the subscriber.
"""

from __future__ import annotations

import json
import math
import re
import struct
import uuid
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Iterable, Optional

from ..resources import schema_dir

ERROR_TEXT_CHARS = 1000  # how much of a bad command an error answer echoes
MAX_ID_CHARS = 128  # as in the schemas
MAX_JSON_DEPTH = 16  # our payloads nest 3 levels; deeper JSON is refused before parsing
_SURROGATE = re.compile("[\ud800-\udfff]")
_ID_AT_START = re.compile(r'\{\s*"id"\s*:\s*("(?:[^"\\]|\\.){1,%d}")' % (6 * MAX_ID_CHARS))


class PayloadError(ValueError):
    """Input that breaks a contract; ``id`` is the request's id where it could be read."""

    def __init__(self, reason: str, id: Optional[str] = None, text: str = "") -> None:
        super().__init__(reason)
        self.reason = reason
        self.id = id if readable_id(id) else new_id()
        self.text = clean(text[:ERROR_TEXT_CHARS])


def new_id(prefix: str = "cmd") -> str:
    """A fresh id, unique across processes and restarts (a counter would repeat)."""
    return f"{prefix}-{uuid.uuid4().hex}"


def readable_id(ident: Any) -> bool:
    """An id that can be echoed back: a string of 1..128 characters that encodes as UTF-8."""
    return isinstance(ident, str) and 0 < len(ident) <= MAX_ID_CHARS and not _SURROGATE.search(ident)


def clean(text: str) -> str:
    """``text`` with lone UTF-16 surrogates (half an emoji) replaced by U+FFFD, so it encodes."""
    return _SURROGATE.sub("\ufffd", text)


def safe_log(text: Any, limit: int = 300) -> str:
    """``text`` for a log line: control characters (newlines, ANSI escapes) escaped, so a
    sender cannot forge log lines, and cut to ``limit`` characters."""
    s = clean(str(text))
    if len(s) > limit:
        s = s[:limit] + f"...(+{len(s) - limit} chars)"
    return "".join(c if c.isprintable() or c == " " else c.encode("unicode_escape").decode("ascii")
                   for c in s)


def _no_constants(name: str):
    raise ValueError(f"{name} is not valid JSON")


def _json_depth_exceeds(text: str, limit: int) -> bool:
    """Bracket nesting of a JSON text beyond ``limit`` (strings skipped); linear, no recursion."""
    depth, in_str, esc = 0, False, False
    for c in text:
        if in_str:
            if esc:
                esc = False
            elif c == "\\":
                esc = True
            elif c == '"':
                in_str = False
        elif c == '"':
            in_str = True
        elif c in "[{":
            depth += 1
            if depth > limit:
                return True
        elif c in "]}":
            depth -= 1
    return False


def _id_from_text(text: str) -> Optional[str]:
    """The ``"id"`` of a JSON object that cannot be parsed whole (its first key only)."""
    m = _ID_AT_START.match(text)
    if not m:
        return None
    try:
        ident = json.loads(m.group(1))
    except ValueError:
        return None
    return ident if readable_id(ident) else None


def load_json(text: str, what: str) -> Any:
    """Parse a JSON payload; PayloadError (with the id when it can be read) for anything that is
    not strict, shallow JSON: NaN/Infinity, nesting deeper than MAX_JSON_DEPTH, huge integers."""
    if _json_depth_exceeds(text, MAX_JSON_DEPTH):
        raise PayloadError(f"{what} nested deeper than {MAX_JSON_DEPTH} levels", _id_from_text(text), text)
    try:
        payload = json.loads(text, parse_constant=_no_constants)
    except json.JSONDecodeError as e:
        raise PayloadError(f"malformed JSON {what}: {e.msg} at position {e.pos}", _id_from_text(text),
                           text) from None
    except (ValueError, RecursionError) as e:  # NaN, a 5,000-digit integer
        raise PayloadError(f"malformed JSON {what}: {str(e).splitlines()[0][:200]}", _id_from_text(text),
                           text) from None
    bad = _surrogate_path(payload)
    if bad is not None:
        ident = payload.get("id") if isinstance(payload, dict) else None
        raise PayloadError(f"field {bad} of the {what} holds a lone UTF-16 surrogate (half a character): "
                           "not valid Unicode", ident, text)
    return payload


def _surrogate_path(obj: Any, path: str = "") -> Optional[str]:
    if isinstance(obj, str):
        return (path or "<root>") if _SURROGATE.search(obj) else None
    items = obj.items() if isinstance(obj, dict) else enumerate(obj) if isinstance(obj, list) else ()
    for k, v in items:
        if isinstance(k, str) and _SURROGATE.search(k):
            return f"{path}/<key>"
        found = _surrogate_path(v, f"{path}/{k}" if path else str(k))
        if found:
            return found
    return None


def strip_bom(data: str) -> str:
    """Text without surrounding whitespace and a leading UTF-8 byte-order mark (U+FEFF)."""
    return data.strip().lstrip("\ufeff").strip()


@lru_cache(maxsize=None)
def _validator(name: str):
    from jsonschema import Draft202012Validator

    schema = json.loads((schema_dir() / f"{name}.schema.json").read_text(encoding="utf-8"))
    Draft202012Validator.check_schema(schema)
    return Draft202012Validator(schema)


def schema_errors(payload: Any, name: str) -> list[str]:
    """Violations of ``msg_schemas/<name>.schema.json`` (empty when valid)."""
    errs = sorted(_validator(name).iter_errors(payload), key=lambda e: list(e.path))
    return [f"{'/'.join(map(str, e.path)) or '<root>'}: {e.message}" for e in errs]


def validate(payload: Any, name: str) -> None:
    errs = schema_errors(payload, name)
    if errs:
        ident = payload.get("id") if isinstance(payload, dict) and isinstance(payload.get("id"), str) else None
        raise PayloadError(f"invalid {name} payload: " + "; ".join(errs[:3]), ident)


# --- std_msgs/String on the wire --------------------------------------------------------------

def decode_string_cdr(raw: bytes) -> str:
    """The ``data`` field of a serialized std_msgs/String; PayloadError if not UTF-8."""
    if len(raw) < 8:
        raise PayloadError("truncated message")
    little = raw[1] in (0x01, 0x03)
    (n,) = struct.unpack("<I" if little else ">I", raw[4:8])
    body = raw[8 : 8 + max(n - 1, 0)]
    try:
        return body.decode("utf-8")
    except UnicodeDecodeError as e:
        raise PayloadError(f"message is not valid UTF-8 ({e.reason} at byte {e.start})",
                           text=body.decode("utf-8", "replace")) from None


def encode_string_cdr(data: bytes) -> bytes:
    """Serialize raw bytes as a std_msgs/String (little-endian CDR); used by tests."""
    body = data + b"\0"
    pad = b"\0" * (-len(body) % 4)
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(body)) + body + pad


# --- command ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Command:
    id: str
    text: str


def parse_command(data: str, *, max_chars: int = 2000) -> Command:
    """Plain text, or JSON ``{"id", "command"}`` (text starting with ``{``, after a BOM)."""
    stripped = strip_bom(data)
    if len(stripped) > 6 * max_chars + 1000:  # refused before parsing: JSON escapes take <= 6 chars each
        raise PayloadError(f"command message too long: {len(stripped)} characters (limit {max_chars})",
                           _id_from_text(stripped), stripped)
    if stripped.startswith("{"):
        payload = load_json(stripped, "command")
        validate(payload, "command")
        ident, text = payload["id"], payload["command"].strip()
    else:
        if _SURROGATE.search(stripped):
            raise PayloadError("command holds a lone UTF-16 surrogate (half a character): not valid Unicode",
                               text=stripped)
        ident, text = new_id(), stripped
    if not text:
        raise PayloadError("empty command", ident, data)
    if len(text) > max_chars:
        raise PayloadError(f"command too long: {len(text)} characters (limit {max_chars})", ident, text)
    return Command(ident, text)


# --- translation (topic ltl) ------------------------------------------------------------------

def _prob(x: Any) -> Optional[float]:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return min(max(v, 0.0), 1.0) if math.isfinite(v) else None


def _candidates(items: Optional[Iterable[Any]]) -> list[dict]:
    """Candidates as ``{"ltl", "confidence"[, "text"]}`` from Candidate objects, dicts or pairs."""
    out = []
    for c in items or ():
        text = None
        if isinstance(c, dict):
            ltl, conf = c.get("ltl"), c.get("confidence", c.get("probability"))
            text = c.get("text")
        elif isinstance(c, (tuple, list)):
            ltl, conf = c[0], (c[1] if len(c) > 1 else None)
        else:
            ltl, text = getattr(c, "ltl", None), getattr(c, "text", None)
            conf = getattr(c, "probability", getattr(c, "confidence", None))
        item = {"ltl": str(ltl or ""), "confidence": _prob(conf)}
        if text is not None:
            item["text"] = str(text)
        out.append(item)
    return out


def translation_payload(ident: str, command: str, result: Any) -> dict:
    """Payload from a TranslationResult (read by attribute; the status enum's value)."""
    status = getattr(result.status, "value", result.status)
    status = str(status).lower()
    ltl = getattr(result, "ltl", "") or ""
    error = getattr(result, "error", None) or None
    if status == "error" and not error:
        error = "translation failed"
    if status == "ok" and not ltl:
        status, error = "error", "translator returned no formula"
    return {
        "id": ident, "command": command, "status": status, "ltl": ltl,
        "canonical": getattr(result, "canonical", "") or "",
        "confidence": _prob(getattr(result, "confidence", None)),
        "candidates": _candidates(getattr(result, "candidates", None)),
        "model": str(getattr(result, "model", "") or ""),
        "latency_ms": max(float(getattr(result, "latency_ms", 0.0) or 0.0), 0.0),
        "error": None if status == "ok" else error,
    }


def translation_error_payload(ident: str, command: str, reason: str, model: str = "") -> dict:
    return {"id": ident, "command": command[:ERROR_TEXT_CHARS], "status": "error", "ltl": "",
            "canonical": "", "confidence": None, "candidates": [], "model": model,
            "latency_ms": 0.0, "error": reason}


def dump(payload: dict, name: str) -> str:
    """Validate an outgoing payload and serialize it (a schema bug raises here, in tests)."""
    validate(payload, name)
    return clean(json.dumps(payload, ensure_ascii=False))


@dataclass(frozen=True)
class LtlRequest:
    """What the planner node reads from ``ltl``: a translation, or a bare formula."""

    id: str
    ltl: str
    command: str = ""
    status: str = "ok"
    error: Optional[str] = None
    confidence: Optional[float] = None


def parse_ltl(data: str, *, max_chars: int = 5000) -> LtlRequest:
    stripped = strip_bom(data)
    if not stripped:
        raise PayloadError("empty formula")
    if len(stripped) > max_chars:
        raise PayloadError(f"formula message too long: {len(stripped)} characters (limit {max_chars})")
    if not stripped.startswith("{"):
        if _SURROGATE.search(stripped):
            raise PayloadError("formula holds a lone UTF-16 surrogate (half a character)", text=stripped)
        return LtlRequest(new_id("ltl"), stripped)
    payload = load_json(stripped, "translation")
    validate(payload, "translation")
    return LtlRequest(payload["id"], payload["ltl"], payload["command"], payload["status"], payload["error"],
                      payload["confidence"])


# --- plan_status --------------------------------------------------------------------------------

def plan_status_payload(ident: str, result: Any, *, ltl: str, command: str = "",
                        path_stamp: Optional[float] = None, latency_ms: float = 0.0) -> dict:
    obj = getattr(result, "objective", None)
    return {
        "id": ident, "status": result.status.value, "reason": str(result.reason), "ltl": ltl,
        "command": command, "solve_time": max(float(result.solve_time), 0.0),
        "horizon": int(result.horizon), "dt": max(float(result.dt), 0.0),
        "loop_index": int(result.loop_index), "verified": bool(result.verified),
        "objective": float(obj) if obj is not None and math.isfinite(float(obj)) else None,
        "num_binaries": int(result.num_binaries), "path_stamp": path_stamp,
        "latency_ms": max(float(latency_ms), 0.0),
    }


def plan_error_payload(ident: str, reason: str, *, ltl: str = "", command: str = "") -> dict:
    return {"id": ident, "status": "error", "reason": reason, "ltl": ltl[:ERROR_TEXT_CHARS],
            "command": command[:ERROR_TEXT_CHARS], "solve_time": 0.0, "horizon": 0, "dt": 0.0,
            "loop_index": -1, "verified": False, "objective": None, "num_binaries": 0,
            "path_stamp": None, "latency_ms": 0.0}

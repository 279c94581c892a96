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
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Iterable, Optional

from ..resources import schema_dir
from .wire import (SURROGATE, ERROR_TEXT_CHARS, MAX_ID_CHARS, MAX_JSON_DEPTH, PayloadError,  # noqa: F401
                   id_from_text, clean, decode_string_cdr, encode_string_cdr, load_json, new_id, readable_id,
                   safe_log, strip_bom)

__all__ = ["PayloadError", "clean", "decode_string_cdr", "encode_string_cdr", "load_json", "new_id",
           "readable_id", "safe_log", "strip_bom"]  # re-exported from .wire, with this module's own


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


# --- command ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Command:
    id: str
    text: str
    start: Optional[tuple] = None  # the plan's start sent with the command, checked by the planner

    @property
    def replay_key(self) -> tuple:
        """What a resend must repeat to be the same request: the text, and the start when given.
        A tuple, not a joined string: no text (a NUL, ``start=``) can collide with another request's key."""
        return (self.text, self.start)


def _start(payload: dict, ident: str, text: str) -> Optional[tuple]:
    """The request's ``start``, checked as numbers (finite, of sane size: 1e400 reads as inf, a
    401-digit integer would overflow ``float()``) by the one start validator, with the id."""
    if "start" not in payload:
        return None
    from ..flight.start import start_numbers_problem

    start = tuple(payload["start"])
    problem = start_numbers_problem(list(start))
    if problem and "numbers: give" not in problem:  # a wrong length is the planner's answer, with the map
        raise PayloadError(f"invalid start: {problem}", ident, text)
    return start


def parse_command(data: str, *, max_chars: int = 2000) -> Command:
    """Plain text, or JSON ``{"id", "command"[, "start"]}`` (text starting with ``{``, after a BOM)."""
    stripped = strip_bom(data)
    if len(stripped) > 6 * max_chars + 1000:  # refused before parsing: JSON escapes take <= 6 chars each
        raise PayloadError(f"command message too long: {len(stripped)} characters (limit {max_chars})",
                           id_from_text(stripped), stripped)
    if stripped.startswith("{"):
        payload = load_json(stripped, "command")
        validate(payload, "command")
        ident, text = payload["id"], payload["command"].strip()
        start = _start(payload, ident, payload["command"])
    else:
        if SURROGATE.search(stripped):
            raise PayloadError("command holds a lone UTF-16 surrogate (half a character): not valid Unicode",
                               text=stripped)
        ident, text, start = new_id(), stripped, None
    if not text:
        raise PayloadError("empty command", ident, data)
    if len(text) > max_chars:
        raise PayloadError(f"command too long: {len(text)} characters (limit {max_chars})", ident, text)
    return Command(ident, text, start)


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
    start: Optional[tuple] = None  # from the command; the planner checks it (flight.start)

    @property
    def replay_key(self) -> tuple:
        """The formula and the start (a tuple: see :attr:`Command.replay_key`)."""
        return (self.ltl, self.start)


#: a translation's JSON envelope (command, candidates, escapes) may be this much longer than its formula
ENVELOPE_FACTOR, ENVELOPE_EXTRA = 20, 100_000


def parse_ltl(data: str, *, max_chars: int = 5000) -> LtlRequest:
    """A translation (JSON) or a bare formula.  ``max_chars`` bounds the *formula*: the JSON around it
    (the command, up to 100 candidates, ``\u001b`` escapes) is bounded only against floods, at
    ``ENVELOPE_FACTOR · max_chars + ENVELOPE_EXTRA``, and every refusal carries the request's id."""
    stripped = strip_bom(data)
    if not stripped:
        raise PayloadError("empty formula")
    if not stripped.startswith("{"):
        if len(stripped) > max_chars:
            raise PayloadError(f"formula too long: {len(stripped)} characters (limit {max_chars})")
        if SURROGATE.search(stripped):
            raise PayloadError("formula holds a lone UTF-16 surrogate (half a character)", text=stripped)
        return LtlRequest(new_id("ltl"), stripped)
    envelope = ENVELOPE_FACTOR * max_chars + ENVELOPE_EXTRA
    if len(stripped) > envelope:  # refused before parsing
        raise PayloadError(f"formula message too long: {len(stripped)} characters (limit {envelope} for the "
                           f"translation, {max_chars} for its formula)", id_from_text(stripped))
    payload = load_json(stripped, "translation")
    validate(payload, "translation")
    if len(payload["ltl"]) > max_chars:
        raise PayloadError(f"formula too long: {len(payload['ltl'])} characters (limit {max_chars})",
                           payload["id"], payload["ltl"])
    start = _start(payload, payload["id"], payload["ltl"])
    return LtlRequest(payload["id"], payload["ltl"], payload["command"], payload["status"], payload["error"],
                      payload["confidence"], start)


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

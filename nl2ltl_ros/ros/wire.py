"""Untrusted text from the wire, made safe: CDR strings, strict shallow JSON, ids, log lines.

Pure Python (no rclpy).  Everything a sender controls passes through here before
a node looks at it: non-UTF-8 bytes, lone UTF-16 surrogates (half an emoji, which
rclpy cannot publish back), NaN/Infinity, JSON nested deep enough to overflow the
parser's recursion, integers too long to convert, a leading byte-order mark, and
control characters that would forge log lines.  Each becomes a
:class:`PayloadError` carrying the request's id whenever it can be read.
"""

from __future__ import annotations

import json
import re
import struct
import uuid
from typing import Any, Optional

ERROR_TEXT_CHARS = 1000  # how much of a bad command an error answer echoes
MAX_ID_CHARS = 128  # as in the schemas
MAX_JSON_DEPTH = 16  # our payloads nest 3 levels; deeper JSON is refused before parsing
SURROGATE = re.compile("[\ud800-\udfff]")
_ID_KEY = re.compile(r'"id"\s*:\s*("(?:[^"\\]|\\.){1,%d}")' % (6 * MAX_ID_CHARS))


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
    return isinstance(ident, str) and 0 < len(ident) <= MAX_ID_CHARS and not SURROGATE.search(ident)


def clean(text: str) -> str:
    """``text`` with lone UTF-16 surrogates (half an emoji) replaced by U+FFFD, so it encodes."""
    return SURROGATE.sub("\ufffd", text)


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


def _structure(text: str):
    """``(offset, char, depth)`` for each bracket outside strings and each string's opening quote,
    ``depth`` being the nesting once ``char`` is read: one linear pass, no recursion, that both
    the depth limit and the top-level id search read."""
    depth, in_str, esc = 0, False, False
    for i, c in enumerate(text):
        if in_str:
            if esc:
                esc = False
            elif c == "\\":
                esc = True
            elif c == '"':
                in_str = False
        elif c == '"':
            in_str = True
            yield i, c, depth
        elif c in "[{":
            depth += 1
            yield i, c, depth
        elif c in "]}":
            depth -= 1
            yield i, c, depth


def _json_depth_exceeds(text: str, limit: int) -> bool:
    """Bracket nesting of a JSON text beyond ``limit`` (strings skipped); stops at the first excess."""
    return any(c in "[{" and depth > limit for _, c, depth in _structure(text))


def _top_level_positions(text: str) -> set:
    """Offsets of the strings (their opening quotes) that sit at nesting depth 1."""
    return {i for i, c, depth in _structure(text) if c == '"' and depth == 1}


def id_from_text(text: str) -> Optional[str]:
    """The top-level ``"id"`` of a JSON object that cannot be parsed whole (any key position)."""
    found = list(_ID_KEY.finditer(text, 0, 64 * 1024))
    if not found:
        return None
    top = _top_level_positions(text[: found[-1].end()])
    for m in found:
        if m.start() not in top:
            continue
        try:
            ident = json.loads(m.group(1))
        except ValueError:
            return None
        return ident if readable_id(ident) else None
    return None


def load_json(text: str, what: str) -> Any:
    """Parse a JSON payload; PayloadError (with the id when it can be read) for anything that is
    not strict, shallow JSON: NaN/Infinity, nesting deeper than MAX_JSON_DEPTH, huge integers."""
    if _json_depth_exceeds(text, MAX_JSON_DEPTH):
        raise PayloadError(f"{what} nested deeper than {MAX_JSON_DEPTH} levels", id_from_text(text), text)
    try:
        payload = json.loads(text, parse_constant=_no_constants)
    except json.JSONDecodeError as e:
        raise PayloadError(f"malformed JSON {what}: {e.msg} at position {e.pos}", id_from_text(text),
                           text) from None
    except (ValueError, RecursionError) as e:  # NaN, a 5,000-digit integer
        raise PayloadError(f"malformed JSON {what}: {str(e).splitlines()[0][:200]}", id_from_text(text),
                           text) from None
    bad = _surrogate_path(payload)
    if bad is not None:
        ident = payload.get("id") if isinstance(payload, dict) else None
        raise PayloadError(f"field {bad} of the {what} holds a lone UTF-16 surrogate (half a character): "
                           "not valid Unicode", ident, text)
    return payload


def _surrogate_path(obj: Any, path: str = "") -> Optional[str]:
    if isinstance(obj, str):
        return (path or "<root>") if SURROGATE.search(obj) else None
    items = obj.items() if isinstance(obj, dict) else enumerate(obj) if isinstance(obj, list) else ()
    for k, v in items:
        if isinstance(k, str) and SURROGATE.search(k):
            return f"{path}/<key>"
        found = _surrogate_path(v, f"{path}/{k}" if path else str(k))
        if found:
            return found
    return None


def strip_bom(data: str) -> str:
    """Text without surrounding whitespace and a leading UTF-8 byte-order mark (U+FEFF)."""
    return data.strip().lstrip("\ufeff").strip()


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

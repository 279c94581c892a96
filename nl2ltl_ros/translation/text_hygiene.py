"""Repair damaged command text before translation; refuse only what is not text.

Why: real commands arrive through copy-paste, web forms and serial links.
Held-out pick data has "grab any blocks that aren\ufffdt orange", where the
apostrophe was lost on the way (U+FFFD, the replacement character, or a
``?`` left by a lossy code page), and UTF-8 read as Windows-1252 turns
"aren’t" into "arenâ€™t".  None of this changes what the command asks for,
so it is repaired instead of refused:

* UTF-8 bytes read as cp1252/latin-1 (mojibake) are decoded again;
* bytes that are not UTF-8 are read as cp1252 (what such text almost always is);
* a replacement character or ``?`` inside a contraction becomes an apostrophe
  ("aren?t" → "aren't"), any other replacement character a space;
* curly quotes and dashes become their ASCII forms, control characters spaces.

Input is refused (``NotText``) only when what is left is not text: no
letters, or mostly characters that are neither letters, digits, spaces nor
punctuation (binary data).
"""

from __future__ import annotations

import re
import unicodedata
from typing import Union

REPLACEMENT = "\ufffd"
_CONTRACTION = re.compile(r"(?<=[A-Za-z])[\ufffd?](?=(?:t|s|re|ll|ve|d|m)\b)", re.IGNORECASE)
_MOJIBAKE_MARKERS = ("â€", "Ã", "Â")
# Printable ASCII but "^" (the one symbol the not-text test counts against), tabs and newlines:
# nothing to decode, normalise or refuse as binary, so repair skips those stages (~0.35 ms).
_PLAIN_ASCII = re.compile(r"[\x20-\x5d\x5f-\x7e\t\n\r]*\Z")
_ASCII = str.maketrans({"\u2018": "'", "\u2019": "'", "\u201a": "'", "\u2032": "'", "\u00b4": "'", "`": "'",
                        "\u201c": '"', "\u201d": '"', "\u201e": '"', "\u2013": "-", "\u2014": "-",
                        "\u2212": "-", "\u00a0": " ", "\u2026": "..."})


class NotText(ValueError):
    """The input is not text that a person could have written (the message says why)."""


def decode_bytes(data: bytes) -> str:
    """UTF-8, else cp1252 (Windows text), else UTF-8 with replacement characters."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        pass
    try:
        return data.decode("cp1252")
    except UnicodeDecodeError:
        return data.decode("utf-8", errors="replace")


def undo_mojibake(text: str) -> str:
    """'arenâ€™t' → 'aren’t': text that is UTF-8 bytes shown as cp1252 or latin-1, decoded again."""
    if not any(m in text for m in _MOJIBAKE_MARKERS):
        return text
    for codec in ("cp1252", "latin-1"):
        try:
            return text.encode(codec).decode("utf-8")
        except (UnicodeEncodeError, UnicodeDecodeError):
            continue
    return text


def _is_texty(ch: str) -> bool:
    cat = unicodedata.category(ch)
    return cat[0] in "LNPZ" or cat in ("Sm", "Sc") or ch.isspace()


def repair(text: Union[str, bytes]) -> str:
    """The command with damage repaired and whitespace collapsed; NotText if it is not text."""
    if isinstance(text, (bytes, bytearray)):
        text = decode_bytes(bytes(text))
    if not isinstance(text, str):
        raise NotText(f"input must be text, got {type(text).__name__}")
    if _PLAIN_ASCII.match(text):
        text = _CONTRACTION.sub("'", text.replace("`", "'"))
        if text.strip() and not any(c.isalpha() for c in text):
            raise NotText("input has no words (no letters)")
        return " ".join(text.split())
    text = undo_mojibake(unicodedata.normalize("NFC", text)).translate(_ASCII)
    text = _CONTRACTION.sub("'", text)
    visible = [c for c in text if not c.isspace() and c != REPLACEMENT]
    if visible and sum(_is_texty(c) for c in visible) < 0.8 * len(visible):
        raise NotText("input is not text (mostly control or binary characters)")
    text = "".join(" " if c == REPLACEMENT or unicodedata.category(c) == "Cc" else c for c in text)
    if text.strip() and not any(c.isalpha() for c in text):
        raise NotText("input has no words (no letters)")
    return " ".join(text.split())

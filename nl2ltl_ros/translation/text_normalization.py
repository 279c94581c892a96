"""Input normalisation applied identically at training and translation time.

People write "landmark three" where the synthetic corpora say "landmark 3"
(drone golden-dev: every landmark command spells the number, the paper's
syn-aug almost never does).  The tokenizer sees "three" and "3" as unrelated
tokens, so spelled-out cardinals are mapped to digits before encoding.  A
model records the normaliser it was trained with in its manifest
(``input_normalization``) and the translator applies exactly that one.
"""

from __future__ import annotations

import re

NUMBER_WORDS = "number_words"
_CARDINALS = {w: str(i) for i, w in enumerate(
    "zero one two three four five six seven eight nine ten eleven twelve".split())}
_PATTERN = re.compile(r"\b(" + "|".join(_CARDINALS) + r")\b", re.IGNORECASE)


def normalize_command(text: str, scheme: str) -> str:
    """``text`` under ``scheme`` ("" = unchanged, "number_words" = cardinals → digits)."""
    if not scheme:
        return text
    if scheme != NUMBER_WORDS:
        raise ValueError(f"unknown input normalisation {scheme!r}")
    return _PATTERN.sub(lambda m: _CARDINALS[m.group(1).lower()], text)

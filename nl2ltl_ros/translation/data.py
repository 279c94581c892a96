"""Training and evaluation data: JSON Lines rows → (natural, gold formula),
and the input normalisation applied identically at training and translation.

Rows carry ``natural`` and the formula as ``raw_ltl`` (raw syntax) or
``canonical``; the gold formula is parsed, then printed again in the label
syntax, so labels always match what the constraints accept (dataset spacing
quirks such as cleanup's double spaces disappear).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator

from ..domain import Domain
from ..ltl.ast import Formula
from ..ltl.canonical import normalize
from ..ltl.errors import LTLSyntaxError


@dataclass(frozen=True)
class Example:
    natural: str
    formula: Formula
    line: int


def iter_jsonl(path: Path) -> Iterator[dict]:
    """The rows of a JSON Lines file, read lazily (ValueError naming the line)."""
    with open(path, encoding="utf-8") as fh:
        for n, line in enumerate(fh, 1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError as e:
                raise ValueError(f"{path}:{n}: not JSON: {e}") from e
            if not isinstance(row, dict):
                raise ValueError(f"{path}:{n}: each line must be a JSON object")
            yield row


def read_jsonl(path: Path) -> list[dict]:
    return list(iter_jsonl(path))


def gold_formula(domain: Domain, row: dict) -> Formula:
    if row.get("raw_ltl"):
        return domain.parse(normalize(row["raw_ltl"]), "raw")
    for key in ("canonical", "formula"):
        if row.get(key):
            return domain.parse(normalize(row[key]), "canonical")
    raise ValueError("row has no raw_ltl, canonical or formula field")


def load_examples(path: Path, domain: Domain) -> list[Example]:
    """All labelled rows of ``path``; any row that does not parse is an error."""
    out = []
    for n, row in enumerate(read_jsonl(Path(path)), 1):
        nat = row.get("natural")
        if not isinstance(nat, str) or not nat.strip():
            raise ValueError(f"{path}: row {n} has no 'natural' text")
        try:
            f = gold_formula(domain, row)
        except (LTLSyntaxError, ValueError, KeyError) as e:
            raise ValueError(f"{path}: row {n}: its formula is not in domain {domain.name!r}: {e}") from e
        out.append(Example(nat.strip(), f, n))
    if not out:
        raise ValueError(f"{path} has no rows")
    return out


# --- input normalisation ---------------------------------------------------
# People write "landmark three" where the synthetic corpora say "landmark 3"
# (drone golden-dev: every landmark command spells the number, the paper's
# syn-aug almost never does).  The tokenizer sees "three" and "3" as unrelated
# tokens, so spelled-out cardinals are mapped to digits before encoding.  A
# model records the normaliser it was trained with in its manifest
# (``input_normalization``) and the translator applies exactly that one.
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

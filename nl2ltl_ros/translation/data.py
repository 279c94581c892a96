"""Training and evaluation data: JSON Lines rows → (natural, gold formula).

Rows carry ``natural`` and the formula as ``raw_ltl`` (raw syntax) or
``canonical``; the gold formula is parsed, then printed again in the label
syntax, so labels always match what the constraints accept (dataset spacing
quirks such as cleanup's double spaces disappear).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from ..domain import Domain
from ..ltl.ast import Formula
from ..ltl.canonical import normalize
from ..ltl.errors import LTLSyntaxError


@dataclass(frozen=True)
class Example:
    natural: str
    formula: Formula
    line: int


def read_jsonl(path: Path) -> list[dict]:
    rows = []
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
            rows.append(row)
    return rows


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

"""Every formula of the shipped datasets parses and prints back, in both forms."""

from __future__ import annotations

import json

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import normalize

DOMAINS = ("drone", "cleanup", "pick")
EXPECTED_COUNTS = {"drone": 540, "cleanup": 54, "pick": 5}


def _canonical(datasets_dir, name):
    return json.loads((datasets_dir / name / "canonical.json").read_text())


def _golden(datasets_dir, name):
    with open(datasets_dir / name / "golden-dev.jsonl") as fh:
        return [json.loads(line) for line in fh if line.strip()]


@pytest.mark.parametrize("name", DOMAINS)
def test_canonical_json_round_trips(datasets_dir, name):
    dom = load_domain(name)
    entries = _canonical(datasets_dir, name)
    assert len(entries) == EXPECTED_COUNTS[name]
    for key, entry in entries.items():
        from_raw = dom.parse(entry["raw"], "raw")
        from_canonical = dom.parse(key, "canonical")
        assert from_raw == from_canonical, key
        assert normalize(dom.print(from_raw, "canonical")) == normalize(key)
        assert normalize(dom.print(from_raw, "raw")) == normalize(entry["raw"])


@pytest.mark.parametrize("name", DOMAINS)
def test_golden_dev_rows_round_trip(datasets_dir, name):
    dom = load_domain(name)
    rows = _golden(datasets_dir, name)
    assert rows
    for row in rows:
        f = dom.parse(row["raw_ltl"], "raw")
        assert dom.parse(row["canonical"], "canonical") == f
        assert normalize(dom.print(f, "canonical")) == normalize(row["canonical"])
        assert normalize(dom.print(f, "raw")) == normalize(row["raw_ltl"])


@pytest.mark.parametrize("name", DOMAINS)
def test_enumeration_equals_canonical_json(datasets_dir, name):
    dom = load_domain(name)
    expected = {dom.parse(e["raw"], "raw") for e in _canonical(datasets_dir, name).values()}
    assert len(dom.formulas) == EXPECTED_COUNTS[name]
    assert set(dom.formulas) == expected
    # every formula is attributed to exactly the structure that generates it
    for f in dom.formulas:
        s = dom.structure_of(f)
        assert s is not None and f in {s.instantiate(a) for a in s.assignments()}


@pytest.mark.parametrize("name", DOMAINS)
def test_grammar_recogniser_accepts_every_label(name):
    dom = load_domain(name)
    for syntax in ("raw", "canonical"):
        for f in dom.formulas:
            state = dom.grammar_start(syntax)
            for word in dom.print(f, syntax).split():
                assert word in state.allowed_next()
                state = state.append(word)
            assert state.is_complete

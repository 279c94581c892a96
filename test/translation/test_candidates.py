"""Beams to candidates: empty slots are not candidates, and two token paths to one formula pool their mass."""

from __future__ import annotations

import math

import pytest

from nl2ltl_ros.translation import Translator, TranslatorConfig


def test_empty_slots_are_dropped_and_paths_to_one_formula_pool(tiny_embedded):
    out, _ = tiny_embedded
    tr = Translator.load(out, TranslatorConfig(precision="float32"))
    label = tr.domain.print(tr.domain.formulas[0], "raw")
    other = tr.domain.print(tr.domain.formulas[1], "raw")
    ids, ids2 = tr.codec.encode(label), tr.codec.encode(other)
    empty = [tr.codec.eos_id] * len(ids)  # what a slot no hypothesis reached holds
    beams = [(ids, -0.5), (ids2, -2.0), (ids + [tr.codec.pad_id], -1.5), (empty, -1.0e9), (empty, -1.0e9)]
    cands = tr._candidates(beams)
    assert [c.text for c in cands] == [label, other]
    assert cands[0].score == pytest.approx(math.log(math.exp(-0.5) + math.exp(-1.5)))
    assert cands[0].probability == pytest.approx(math.exp(-0.5) + math.exp(-1.5))
    # only empty slots: the best is kept, so a result can still say what went wrong
    assert len(tr._candidates([(empty, -1.0e9), (empty, -1.0e9)])) == 1

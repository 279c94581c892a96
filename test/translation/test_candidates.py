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


def test_operand_orders_of_and_or_pool_into_one_meaning(tiny_embedded):
    """`a & b` and `b & a` are one meaning: their mass is the winner's, shown in the better order;
    a different meaning (another until order) stays its own candidate."""
    out, _ = tiny_embedded
    tr = Translator.load(out, TranslatorConfig(precision="float32", decoding="grammar"))
    one, swapped = "F ( blue_room ) & G ( second_floor )", "G ( second_floor ) & F ( blue_room )"
    until, until_swapped = "~ ( red_room ) U ( green_room )", "~ ( green_room ) U ( red_room )"
    beams = [(tr.codec.encode(t), s) for t, s in ((until, -0.9), (swapped, -1.0), (one, -1.2), (until_swapped, -2.5))]
    cands = tr._candidates(beams)
    assert [c.text for c in cands] == [swapped, until, until_swapped]
    assert cands[0].probability == pytest.approx(math.exp(-1.0) + math.exp(-1.2))
    result = tr._result("go to blue and stay on the second floor", cands, 1.0)
    assert result.raw == swapped  # pooled, the meaning outweighs the until it trailed beam by beam


def test_evaluate_counts_a_pooled_operand_order_in_the_top_k(tmp_path):
    """A candidate stands for every order of its `&` / `|` operands, so top-k finds the gold `| R Y`
    in a pooled `| Y R`; exact match still tells the two apart, and another meaning is no hit."""
    import json
    from types import SimpleNamespace

    from nl2ltl_ros.domain import load_domain
    from nl2ltl_ros.translation.evaluation import evaluate_model
    from nl2ltl_ros.translation.results import Candidate, TranslationResult, TranslationStatus

    dom = load_domain("cleanup")
    gold, swapped, other = "F & | R Y F B", "F & | Y R F B", "F & | R Y F C"
    data = tmp_path / "rows.jsonl"
    data.write_text("".join(json.dumps({"natural": f"cmd {i}", "raw_ltl": gold}) + "\n" for i in range(2)))
    answers = {"cmd 0": swapped, "cmd 1": other}

    def translate_batch(texts, batch_size=None):
        out = []
        for t in texts:
            f = dom.parse(answers[t], "raw")
            out.append(TranslationResult(TranslationStatus.OK, t, "stub", formula=f, raw=answers[t],
                                         candidates=[Candidate(answers[t], None, -0.1, 0.9, f)]))
        return out

    stub = SimpleNamespace(domain=dom, syntax="raw", translate_batch=translate_batch)
    m = evaluate_model("stub", data, top_k=5, translator=stub, progress=False)
    assert m["exact"] == 0.0 and m["semantic"] == 0.5 and m["top_k_accuracy"] == 0.5

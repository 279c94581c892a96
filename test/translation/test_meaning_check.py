"""A per-domain model forced into its formula set: a command whose task is not in it (a patrol
for the drone domain, whose formulas never repeat) is clarify, whatever the model's confidence."""

from __future__ import annotations

from nl2ltl_ros.translation import Translator, TranslatorConfig, TranslationStatus


def test_a_task_outside_the_formula_set_is_clarify_with_the_reason(tiny_embedded):
    model_dir, _ = tiny_embedded
    tr = Translator.load(model_dir, TranslatorConfig(beam_size=3, top_k=3, confidence_threshold=0.0))
    r = tr.translate("patrol between the red room and the green room")
    assert r.formula is not None and r.status is TranslationStatus.CLARIFY
    assert "repeated" in r.error
    unchecked = Translator.load(model_dir, TranslatorConfig(beam_size=3, top_k=3, confidence_threshold=0.0,
                                                            meaning_check=False))
    assert unchecked.translate("patrol between the red room and the green room").status is TranslationStatus.OK

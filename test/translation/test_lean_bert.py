"""The lean beam-1 path must be ``generate`` without the overhead: same tokens, same scores."""

from __future__ import annotations

import pytest

from nl2ltl_ros.translation import TranslationStatus, Translator, TranslatorConfig
from nl2ltl_ros.translation.constraints import make_constraint
from nl2ltl_ros.translation.decoding import generate_beams, greedy_lean
from nl2ltl_ros.translation.lean_bert import LeanBert2Bert

COMMANDS = ["go to the blue room then the green room", "visit landmark one but avoid the red room",
            "stay on the first floor", "always avoid the third floor until you reach the yellow room",
            "x", "fly fly fly " * 20]


@pytest.mark.parametrize("decoding", ["none", "trie", "grammar"])
def test_lean_greedy_matches_generate(random_bert2bert, decoding):
    model, tok, codec, domain = random_bert2bert
    assert LeanBert2Bert.supports(model)
    lean = LeanBert2Bert(model)
    constraint = make_constraint(decoding, domain, "raw", codec)
    for text in COMMANDS:
        want = generate_beams(model, tok, codec, [text], constraint=constraint, beam_size=1,
                              max_new_tokens=12, max_source_tokens=32)[0][0]
        got = greedy_lean(lean, tok, codec, text, constraint=constraint, max_new_tokens=12, max_source_tokens=32)[0]
        n = len(got[0])
        assert got[0] == want[0][:n], text
        assert all(t == codec.pad_id for t in want[0][n:])  # generate pads after EOS
        assert got[1] == pytest.approx(want[1], abs=1e-4)


def test_lean_greedy_obeys_the_trie(random_bert2bert):
    model, tok, codec, domain = random_bert2bert
    lean = LeanBert2Bert(model)
    constraint = make_constraint("trie", domain, "raw", codec)
    labels = {domain.print(f, "raw") for f in domain.formulas}
    for text in COMMANDS:
        ids, _ = greedy_lean(lean, tok, codec, text, constraint=constraint, max_new_tokens=40, max_source_tokens=32)[0]
        assert ids[-1] == codec.eos_id and codec.decode(ids) in labels


def test_other_architectures_are_not_taken_over(tiny_bart):
    tr = Translator.load(tiny_bart, TranslatorConfig(beam_size=1, top_k=1))
    assert tr.decoding_path == "generate" and tr.translate("pick up the ball").status is not TranslationStatus.ERROR


@pytest.mark.parametrize("beam", [1, 5])
def test_translator_results_do_not_depend_on_the_path(tiny_embedded, beam):
    out, _ = tiny_embedded
    cfg = TranslatorConfig(beam_size=beam, top_k=beam, confidence_threshold=0.0, precision="float32")
    lean = Translator.load(out, cfg)
    slow = Translator.load(out, TranslatorConfig(**{**cfg.__dict__, "lean_decoding": False}))
    assert (lean.decoding_path, slow.decoding_path) == ("lean", "generate")
    for a, b in zip(lean.translate_batch(COMMANDS), slow.translate_batch(COMMANDS)):
        assert (a.status, a.raw) == (b.status, b.raw)
        assert a.confidence == pytest.approx(b.confidence, rel=1e-3, abs=1e-6)
        assert [c.text for c in a.candidates] == [c.text for c in b.candidates]


def test_a_length_penalty_keeps_generate(tiny_embedded):
    out, _ = tiny_embedded
    assert Translator.load(out, TranslatorConfig(beam_size=4, length_penalty=1.0)).decoding_path == "generate"
    assert Translator.load(out, TranslatorConfig(beam_size=1, length_penalty=1.0)).decoding_path == "lean"


def _upto_eos(ids, eos):
    return ids[: ids.index(eos) + 1] if eos in ids else ids


@pytest.mark.parametrize("decoding,beam", [("none", 3), ("trie", 5), ("grammar", 4), ("trie", 1 + 1)])
def test_lean_beam_search_matches_generate(random_bert2bert, decoding, beam):
    from nl2ltl_ros.translation.decoding import beam_lean

    model, tok, codec, domain = random_bert2bert
    lean = LeanBert2Bert(model)
    constraint = make_constraint(decoding, domain, "raw", codec)
    for text in COMMANDS:
        want = generate_beams(model, tok, codec, [text], constraint=constraint, beam_size=beam,
                              max_new_tokens=12, max_source_tokens=32)[0]
        got = beam_lean(lean, tok, codec, text, constraint=constraint, beam_size=beam, max_new_tokens=12,
                        max_source_tokens=32)
        assert len(got) == len(want) == beam
        for (g_ids, g_score), (w_ids, w_score) in zip(got, want):
            assert _upto_eos(g_ids, codec.eos_id) == _upto_eos(w_ids, codec.eos_id), text
            assert g_score == pytest.approx(w_score, abs=1e-3)

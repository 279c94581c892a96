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


def _probability_gap(ref, other, tok, codec, text, steps=8) -> float:
    """Largest difference of next-token probabilities along ref's greedy path, 3 rows stepped together."""
    import torch

    ids = tok(text, truncation=True, max_length=32, return_tensors="pt")["input_ids"][0]
    a, b = ref.start(ids), other.start(ids)
    tokens, gap = torch.tensor([codec.start_id, 5, 7]), 0.0
    for _ in range(steps):
        la, lb = ref.step(a, tokens), other.step(b, tokens)
        gap = max(gap, float((la.exp() - lb.exp()).abs().max()))
        tokens = la.argmax(-1)
    return gap


def test_bfloat16_computes_the_float32_model(random_bert2bert):
    """bfloat16 (oneDNN packed weights, fused GELU where available) stays within rounding of float32:
    0.04 at most on this model, where dropping one GELU moves a probability by 0.88."""
    import torch

    model, tok, codec, _ = random_bert2bert
    ref, half = LeanBert2Bert(model), LeanBert2Bert(model, torch.bfloat16)
    assert half.dtype == torch.bfloat16
    for text in COMMANDS:
        assert _probability_gap(ref, half, tok, codec, text) < 0.1, text
    broken = LeanBert2Bert(model, torch.bfloat16)
    broken._dec[0].ff1.gelu = False  # the check can see a wrong layer
    assert max(_probability_gap(ref, broken, tok, codec, t) for t in COMMANDS) > 0.3


def test_float16_weights_compute_the_float32_model(random_bert2bert):
    """float16 weights, float32 arithmetic: 0.0043 at most on this model (bfloat16 0.039; no GELU 0.88)."""
    import torch

    model, tok, codec, _ = random_bert2bert
    ref, half = LeanBert2Bert(model), LeanBert2Bert(model, torch.float16)
    assert half.dtype == torch.float16 and half._dec[0].ff1.fp16 is not None
    assert half._enc_emb[0].dtype == half._dec[0].ln1[0].dtype == torch.float32  # only Linear weights are halved
    for text in COMMANDS:
        assert _probability_gap(ref, half, tok, codec, text) < 0.01, text
    broken = LeanBert2Bert(model, torch.float16)
    broken._dec[0].ff1.gelu = False  # the check can see a wrong layer
    assert max(_probability_gap(ref, broken, tok, codec, t) for t in COMMANDS) > 0.3


def test_precision_setting():
    import torch

    from nl2ltl_ros.translation.lean_bert import cpu_has_fast_bf16, fbgemm_fp16, fbgemm_int8, resolve_dtype

    assert resolve_dtype("float32") == torch.float32 and resolve_dtype("bfloat16") == torch.bfloat16
    assert resolve_dtype("float16") == torch.float16  # torch's x86 wheels ship fbgemm
    want = (torch.bfloat16 if cpu_has_fast_bf16() else torch.int8 if fbgemm_int8()
            else torch.float16 if fbgemm_fp16() else torch.float32)
    assert resolve_dtype("auto") == want
    with pytest.raises(ValueError, match="precision"):
        resolve_dtype("fp16")
    with pytest.raises(ValueError, match="precision"):
        TranslatorConfig(precision="fp16").validate()


def test_translator_reports_its_precision(tiny_embedded):
    out, _ = tiny_embedded
    assert Translator.load(out, TranslatorConfig(precision="bfloat16", beam_size=1, top_k=1)).precision == "bfloat16"
    assert Translator.load(out, TranslatorConfig(precision="float32", beam_size=1, top_k=1)).precision == "float32"
    assert Translator.load(out, TranslatorConfig(precision="float16", beam_size=1, top_k=1)).precision == "float16"
    slow = Translator.load(out, TranslatorConfig(precision="bfloat16", lean_decoding=False, beam_size=1, top_k=1))
    assert slow.precision == "float32"  # generate runs the float32 model


def test_float16_translator_gives_the_float32_answers(tiny_embedded):
    out, _ = tiny_embedded
    cfg = dict(beam_size=5, top_k=5, confidence_threshold=0.0)
    ref = Translator.load(out, TranslatorConfig(**cfg, precision="float32"))
    half = Translator.load(out, TranslatorConfig(**cfg, precision="float16"))
    for a, b in zip(half.translate_batch(COMMANDS), [ref.translate(t) for t in COMMANDS]):
        assert (a.status, a.raw, [c.text for c in a.candidates]) == (b.status, b.raw, [c.text for c in b.candidates])
        assert a.confidence == pytest.approx(b.confidence, abs=1e-3)


def test_auto_precision_takes_float32_answers_for_near_ties(tiny_embedded):
    """auto: the bfloat16 answer, except where its two best formulas are within recheck_margin nats:
    then the float32 answer (the command is decoded again in float32)."""
    from nl2ltl_ros.translation.lean_bert import cpu_has_fast_bf16, fbgemm_fp16, fbgemm_int8

    out, _ = tiny_embedded
    cfg = dict(beam_size=4, top_k=4, confidence_threshold=0.0)
    if not cpu_has_fast_bf16():  # int8, rechecked as here (test_lean_int8); else float16 weights or float32, no recheck
        auto = Translator.load(out, TranslatorConfig(**cfg))
        want = "int8" if fbgemm_int8() else "float16" if fbgemm_fp16() else "float32"
        assert auto.precision == want and (auto._recheck is None) == (want != "int8")
        return
    half = Translator.load(out, TranslatorConfig(**cfg, precision="bfloat16"))
    check_near_tie_recheck(out, cfg, RECHECK_TEXTS, [half.translate(t) for t in RECHECK_TEXTS], "bfloat16")


RECHECK_TEXTS = COMMANDS + ["go to the red room", "the orange room then landmark 2", "avoid the green room"]


def check_near_tie_recheck(out, cfg: dict, texts: list, reduced: list, precision: str) -> Translator:
    """``auto`` (resolving to ``precision``) with a recheck margin put in the widest split of the
    best-two gaps of the reduced-precision answers ``reduced`` to ``texts`` gives float32's answer exactly below it and the reduced
    answer above it; the translator it checked is returned."""
    ref = Translator.load(out, TranslatorConfig(**cfg, precision="float32"))
    gaps = [r.candidates[0].score - r.candidates[1].score if len(r.candidates) > 1 else 1e9 for r in reduced]
    ordered = sorted(g for g in gaps if g < 50)  # not the gaps to unfinished (-1e9) beams
    assert len(ordered) >= 2
    cut = max(range(1, len(ordered)), key=lambda i: ordered[i] - ordered[i - 1])  # widest split of the gaps
    margin = (ordered[cut - 1] + ordered[cut]) / 2
    auto = Translator.load(out, TranslatorConfig(**cfg, recheck_margin=margin))
    assert auto.precision == precision
    for text, gap, h in zip(texts, gaps, reduced):
        want = ref.translate(text) if gap < margin else h
        got = auto.translate(text)
        assert (got.raw, [c.text for c in got.candidates]) == (want.raw, [c.text for c in want.candidates]), text
        assert got.confidence == pytest.approx(want.confidence, abs=1e-6)
    assert auto.rechecked == sum(g < margin for g in gaps) > 0
    return auto

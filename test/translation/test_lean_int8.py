"""precision int8 (lean_int8): int8 decoder Linear layers compute the float32 model within quantisation
error, auto picks int8 only where there is no fast bfloat16 and fbgemm's int8 linear works, and its near
ties are rechecked in float32."""

from __future__ import annotations

import pytest

from nl2ltl_ros.translation import Translator, TranslatorConfig
from nl2ltl_ros.translation import lean_bert
from nl2ltl_ros.translation.decoding import greedy_lean
from nl2ltl_ros.translation.lean_bert import LeanBert2Bert, resolve_dtype
from nl2ltl_ros.translation.lean_int8 import Int8Linear, fbgemm_int8

from .test_lean_bert import check_near_tie_recheck

torch = pytest.importorskip("torch")
needs_int8 = pytest.mark.skipif(not fbgemm_int8(), reason="no fbgemm int8 linear in this torch build")

COMMANDS = ["go to the blue room then the green room", "visit landmark one but avoid the red room",
            "stay on the first floor", "always avoid the third floor until you reach the yellow room",
            "x", "fly fly fly " * 20]


@needs_int8
def test_int8_linear_is_the_float32_product_within_quantisation_error():
    torch.manual_seed(0)
    w, b, x = torch.randn(48, 64), torch.randn(48), torch.randn(7, 64)
    want = torch.nn.functional.linear(x, w, b)
    got = Int8Linear(w, b)(x)
    assert got.dtype == torch.float32 and got.shape == want.shape
    err = float((got - want).abs().max())
    assert err < 0.03 * float(want.abs().max())  # 7-bit inputs, 8-bit weights: about 1%
    assert err > 0  # it is quantised, not a float32 product
    gelu = Int8Linear(w, b, gelu=True)(x)
    assert torch.allclose(gelu, torch.nn.functional.gelu(got), atol=1e-6)
    assert float((Int8Linear(w * 2, b)(x) - want).abs().max()) > 1.0  # the check sees a wrong weight


@needs_int8
def test_int8_lean_layers(random_bert2bert):
    """int8 decoder and LM-head transform, float16-weight encoder, float32 output projection and norms."""
    model = random_bert2bert[0]
    lean = LeanBert2Bert(model, torch.int8)
    assert lean.dtype == torch.int8
    assert all(isinstance(getattr(L, n), Int8Linear) for L in lean._dec
               for n in ("qkv", "o", "cq", "ckv", "co", "ff1", "ff2"))
    assert isinstance(lean._t, Int8Linear) and lean._t.gelu and lean._dec[0].ff1.gelu
    assert all(L.qkv.fp16 is not None and L.ff2.fp16 is not None for L in lean._enc)
    assert not isinstance(lean._out, Int8Linear) and lean._out.fp16 is None and lean._out.w.dtype == torch.float32
    assert lean._enc_emb[0].dtype == lean._dec[0].ln1[0].dtype == torch.float32


@needs_int8
def test_int8_gives_the_float32_tokens(tiny_embedded):
    """On a trained model (weights of a trained model's scale): int8's greedy outputs are float32's,
    scores within 0.2 nats.  (The random model below, weights of scale 0.5, moves log-probabilities by
    up to 1 nat: quantisation error grows with the logits.)"""
    out, _ = tiny_embedded
    tr = Translator.load(out, TranslatorConfig(beam_size=1, top_k=1, precision="float32"))
    ref, q = LeanBert2Bert(tr.model), LeanBert2Bert(tr.model, torch.int8)
    args = dict(constraint=tr.constraint, max_new_tokens=tr.max_new_tokens, max_source_tokens=32)
    worst = 0.0
    for text in COMMANDS:
        (want, want_score), = greedy_lean(ref, tr.tokenizer, tr.codec, text, **args)
        (got, got_score), = greedy_lean(q, tr.tokenizer, tr.codec, text, **args)
        assert got == want, text
        worst = max(worst, abs(got_score - want_score))
    assert 0 < worst < 0.2  # 0.07 here; at most 0.2 on the three golden-dev sets


@needs_int8
def test_int8_next_token_probabilities_are_close(tiny_embedded):
    """Next-token probabilities along float32's path, 3 rows stepped together, within 0.08 of float32's
    (dropping one GELU moves them by 0.87)."""
    out, _ = tiny_embedded
    tr = Translator.load(out, TranslatorConfig(beam_size=1, top_k=1, precision="float32"))
    ref, q = LeanBert2Bert(tr.model), LeanBert2Bert(tr.model, torch.int8)

    def gap(other, text):
        ids = tr.tokenizer(text, truncation=True, max_length=32, return_tensors="pt")["input_ids"][0]
        a, b = ref.start(ids), other.start(ids)
        tokens, worst = torch.tensor([tr.codec.start_id, 5, 7]), 0.0
        for _ in range(8):
            la, lb = ref.step(a, tokens), other.step(b, tokens)
            worst = max(worst, float((la.exp() - lb.exp()).abs().max()))
            tokens = la.argmax(-1)
        return worst

    close = max(gap(q, t) for t in COMMANDS)
    broken = LeanBert2Bert(tr.model, torch.int8)
    broken._dec[0].ff1.gelu = False  # the check can see a wrong layer
    assert 0 < close < 0.08  # 0.037 here
    assert max(gap(broken, t) for t in COMMANDS) > 0.3  # 0.87


@pytest.mark.parametrize("bf16,int8,fp16,want", [
    (True, True, True, "bfloat16"), (False, True, True, "int8"), (False, False, True, "float16"),
    (False, False, False, "float32")])
def test_auto_resolution(monkeypatch, bf16, int8, fp16, want):
    monkeypatch.setattr(lean_bert, "cpu_has_fast_bf16", lambda: bf16)
    monkeypatch.setattr(lean_bert, "fbgemm_int8", lambda: int8)
    monkeypatch.setattr(lean_bert, "fbgemm_fp16", lambda: fp16)
    assert resolve_dtype("auto") == getattr(torch, want)


def test_int8_needs_fbgemm(monkeypatch):
    monkeypatch.setattr(lean_bert, "fbgemm_int8", lambda: False)
    with pytest.raises(ValueError, match="int8 needs fbgemm"):
        resolve_dtype("int8")


def test_int8_is_a_precision_choice():
    assert TranslatorConfig(precision="int8").validate().precision == "int8"
    if fbgemm_int8():
        assert resolve_dtype("int8") == torch.int8
    for bad in ("int4", "qint8", "INT8"):
        with pytest.raises(ValueError, match="precision"):
            TranslatorConfig(precision=bad).validate()
        with pytest.raises(ValueError, match="precision"):
            resolve_dtype(bad)


@needs_int8
def test_int8_translator_and_its_near_tie_recheck(tiny_embedded, monkeypatch):
    """auto on a CPU without fast bfloat16: int8, and the float32 answer where int8's two best formulas
    are within recheck_margin nats (as for bfloat16); int8 chosen by name: no recheck."""
    monkeypatch.setattr(lean_bert, "cpu_has_fast_bf16", lambda: False)
    out, _ = tiny_embedded
    cfg = dict(beam_size=4, top_k=4, confidence_threshold=0.0)
    texts = COMMANDS + ["go to the red room", "the orange room then landmark 2", "avoid the green room"]
    q = Translator.load(out, TranslatorConfig(**cfg, precision="int8"))
    assert q.precision == "int8" and q._recheck is None
    assert Translator.load(out, TranslatorConfig(beam_size=1, top_k=1)).precision == "int8"
    alone = [q.translate(t) for t in texts]
    for a, b in zip(alone, q.translate_batch(texts)):  # the batched search gives the same formulas
        assert a.raw == b.raw
    auto = check_near_tie_recheck(out, cfg, texts, alone, "int8")
    assert auto._recheck is not None and auto._recheck.dtype == torch.float32

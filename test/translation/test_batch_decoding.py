"""Batched decoding must give every command the answer it gets alone."""

from __future__ import annotations

import pytest

from nl2ltl_ros.translation.batch_decoding import beam_batch, greedy_batch
from nl2ltl_ros.translation.constraints import make_constraint
from nl2ltl_ros.translation.decoding import beam_lean, greedy_lean
from nl2ltl_ros.translation.lean_bert import LeanBert2Bert

# lengths from 1 to ~60 tokens, so the batch is padded and commands finish at different steps
COMMANDS = ["go to the blue room then the green room", "visit landmark one but avoid the red room",
            "stay on the first floor", "always avoid the third floor until you reach the yellow room",
            "x", "fly fly fly " * 20, "head to the purple room", "first the orange room , then landmark 2"]


def _same(got, want):
    assert len(got) == len(want)
    for (g_ids, g_score), (w_ids, w_score) in zip(got, want):
        assert g_ids == w_ids
        assert g_score == pytest.approx(w_score, abs=1e-3)


@pytest.mark.parametrize("decoding", ["none", "trie", "grammar"])
def test_greedy_batch_matches_one_at_a_time(random_bert2bert, decoding):
    model, tok, codec, domain = random_bert2bert
    lean, constraint = LeanBert2Bert(model), make_constraint(decoding, domain, "raw", codec)
    kw = dict(constraint=constraint, max_new_tokens=14, max_source_tokens=64)
    batch = greedy_batch(lean, tok, codec, COMMANDS, **kw)
    for text, got in zip(COMMANDS, batch):
        _same(got, greedy_lean(lean, tok, codec, text, **kw))


@pytest.mark.parametrize("decoding, beam", [("none", 3), ("trie", 5), ("grammar", 4)])
def test_beam_batch_matches_one_at_a_time(random_bert2bert, decoding, beam):
    model, tok, codec, domain = random_bert2bert
    lean, constraint = LeanBert2Bert(model), make_constraint(decoding, domain, "raw", codec)
    kw = dict(constraint=constraint, beam_size=beam, max_new_tokens=14, max_source_tokens=64)
    batch = beam_batch(lean, tok, codec, COMMANDS, **kw)
    for text, got in zip(COMMANDS, batch):
        _same(got, beam_lean(lean, tok, codec, text, **kw))


def test_translate_batch_keeps_order_and_answers(tiny_embedded):
    from nl2ltl_ros.translation import Translator, TranslatorConfig

    tr = Translator.load(tiny_embedded[0], TranslatorConfig(beam_size=3, top_k=3))
    texts = COMMANDS + ["", COMMANDS[0]]
    batch = tr.translate_batch(texts, batch_size=4)
    assert [r.natural for r in batch][: len(COMMANDS)] == [" ".join(t.split()) for t in COMMANDS]
    assert batch[len(COMMANDS)].status.value == "error"
    for text, got in zip(texts, batch):
        if not text:
            continue
        alone = tr.translate(text)
        assert got.formula == alone.formula and got.status is alone.status
        assert [c.text for c in got.candidates] == [c.text for c in alone.candidates]
        assert got.confidence == pytest.approx(alone.confidence, abs=1e-3)


def test_bfloat16_padded_batch_rows_follow_one_at_a_time(random_bert2bert):
    """In bfloat16 too, a padded batch row computes its command's distributions (padding masked out)."""
    import torch

    model, tok, codec, _ = random_bert2bert
    lean = LeanBert2Bert(model, torch.bfloat16)
    enc = tok(COMMANDS, padding=True, truncation=True, max_length=64, return_tensors="pt")
    batch = lean.start_batch(enc["input_ids"], enc["attention_mask"], 1)
    alone = [lean.start(tok(t, truncation=True, max_length=64, return_tensors="pt")["input_ids"][0]) for t in COMMANDS]
    tokens = torch.full((len(COMMANDS),), codec.start_id)
    for _ in range(8):
        together = lean.step(batch, tokens)
        one = torch.cat([lean.step(s, tokens[i : i + 1]) for i, s in enumerate(alone)])
        assert float((together.exp() - one.exp()).abs().max()) < 0.1
        tokens = one.argmax(-1)


def test_first_beam_step_runs_one_row_per_command(random_bert2bert):
    """At the first step a command's k beams are copies (one live hypothesis): the batched and the
    single search step one row per command then, k rows after."""
    model, tok, codec, domain = random_bert2bert
    lean, constraint = LeanBert2Bert(model), make_constraint("trie", domain, "raw", codec)
    calls = []  # (rows stepped, rows whose distributions were computed)
    step = lean.step

    def spy(state, tokens, can_win=None):
        calls.append((len(tokens), len(tokens) if can_win is None else len(can_win)))
        return step(state, tokens, can_win)

    lean.step = spy
    kw = dict(constraint=constraint, beam_size=4, max_new_tokens=14, max_source_tokens=64)
    beam_batch(lean, tok, codec, COMMANDS[:3], **kw)
    assert calls[0][0] == 3 and calls[1][0] == 3 * 4
    batch, calls[:] = calls[:], []
    beam_lean(lean, tok, codec, COMMANDS[0], **kw)
    assert calls[0][0] == 1 and calls[1][0] == 4
    # beams that can no longer win (score -inf or about -1e9) get no matrix products
    assert any(live < rows for rows, live in batch) and any(live < rows for rows, live in calls)


def test_translate_batch_decodes_a_repeated_command_once(tiny_embedded):
    from nl2ltl_ros.translation import Translator, TranslatorConfig

    # float32: auto's near-tie recheck (bfloat16, int8) would decode some commands a second time
    tr = Translator.load(tiny_embedded[0], TranslatorConfig(beam_size=3, top_k=3, precision="float32"))
    seen = []
    decode = tr._decode
    tr._decode = lambda inputs, lean=None: seen.extend(inputs) or decode(inputs, lean)
    texts = [COMMANDS[0], COMMANDS[2], "  " + COMMANDS[0].replace(" ", "  ") + " ", COMMANDS[0]]
    batch = tr.translate_batch(texts)
    assert sorted(seen) == sorted([COMMANDS[0], COMMANDS[2]])
    for got, text in zip(batch, texts):
        alone = tr.translate(text)
        assert got.formula == alone.formula and [c.text for c in got.candidates] == [c.text for c in alone.candidates]
        assert got.confidence == pytest.approx(alone.confidence, abs=1e-3)

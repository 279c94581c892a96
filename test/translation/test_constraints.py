"""The token constraints accept every label and only produce what they promise."""

from __future__ import annotations

import random

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.translation.base_models import embedded_model_dir
from nl2ltl_ros.translation.constraints import make_constraint
from nl2ltl_ros.translation.label_codec import SubwordCodec, WordCodec, label_vocabulary

DOMAINS = ("drone", "cleanup", "pick")


@pytest.fixture(scope="module")
def bert_tokenizer():
    from transformers import AutoTokenizer

    return AutoTokenizer.from_pretrained(embedded_model_dir())


def codecs(dom, syntax, tok):
    words = label_vocabulary(dom, syntax)
    yield WordCodec(words)
    yield SubwordCodec(tok, words, start_id=tok.cls_token_id, eos_id=tok.sep_token_id, pad_id=tok.pad_token_id)


@pytest.mark.parametrize("name", DOMAINS)
@pytest.mark.parametrize("syntax", ["raw", "canonical"])
def test_every_label_round_trips_and_is_accepted(name, syntax, bert_tokenizer):
    dom = load_domain(name)
    for codec in codecs(dom, syntax, bert_tokenizer):
        trie = make_constraint("trie", dom, syntax, codec)
        grammar = make_constraint("grammar", dom, syntax, codec)
        for f in dom.formulas:
            label = dom.print(f, syntax)
            assert codec.decode(codec.encode(label)) == " ".join(label.split())
            assert trie.accepts(label), label
            assert grammar.accepts(label), label


def random_walk(constraint, rng, max_len=120, eos_bias=0.6):
    state, ids = constraint.start(), []
    for _ in range(max_len):
        allowed = sorted(constraint.allowed_next(state))
        assert allowed, "a live state must allow some token"
        eos = constraint.codec.eos_id
        tok = eos if eos in allowed and rng.random() < eos_bias else rng.choice(allowed)
        state = constraint.append(state, tok)
        if state.done:
            return ids
        ids.append(tok)
    return None  # too long; grammar walks may wander


@pytest.mark.parametrize("name", DOMAINS)
@pytest.mark.parametrize("syntax", ["raw", "canonical"])
def test_trie_walks_stay_in_the_formula_set_and_grammar_walks_parse(name, syntax, bert_tokenizer):
    dom = load_domain(name)
    rng = random.Random(0)
    for codec in codecs(dom, syntax, bert_tokenizer):
        trie = make_constraint("trie", dom, syntax, codec)
        grammar = make_constraint("grammar", dom, syntax, codec)
        for _ in range(60):
            ids = random_walk(trie, rng)
            assert ids is not None
            assert dom.parse(codec.decode(ids), syntax) in dom.formula_set
        parsed = 0
        for _ in range(60):
            ids = random_walk(grammar, rng)
            if ids is not None:
                dom.parse(codec.decode(ids), syntax)  # raises if not well-formed
                parsed += 1
        assert parsed > 30


def test_constraint_rejects_a_token_outside_the_language(bert_tokenizer):
    dom = load_domain("drone")
    codec = WordCodec(label_vocabulary(dom, "raw"))
    trie = make_constraint("trie", dom, "raw", codec)
    start = trie.start()
    assert codec.eos_id not in trie.allowed_next(start)  # the empty formula is not a formula
    with pytest.raises(ValueError):
        trie.append(start, codec.word_tokens(")")[0])
    assert make_constraint("none", dom, "raw", codec) is None
    with pytest.raises(ValueError):
        make_constraint("beam", dom, "raw", codec)

"""Tiny models built in the test: a 1+1-layer MiniLM encoder-decoder and a
random 1+1-layer BART, each trained a few steps on a slice of a shipped corpus.
Session-scoped so the folder trains each model once."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

pytest.importorskip("torch")
pytest.importorskip("transformers")

from nl2ltl_ros.translation import TrainConfig, train  # noqa: E402


def slice_corpus(src: Path, dst: Path, n: int) -> Path:
    rows = [line for line in src.read_text().splitlines() if line.strip()]
    step = max(1, len(rows) // n)
    dst.write_text("\n".join(rows[::step][:n]) + "\n")
    return dst


@pytest.fixture(scope="session")
def pick_corpus(datasets_dir, tmp_path_factory) -> Path:
    return slice_corpus(datasets_dir / "pick" / "syn-aug.jsonl", tmp_path_factory.mktemp("data") / "pick.jsonl", 40)


@pytest.fixture(scope="session")
def drone_corpus(datasets_dir, tmp_path_factory) -> Path:
    return slice_corpus(datasets_dir / "drone" / "syn-aug.jsonl", tmp_path_factory.mktemp("data") / "drone.jsonl", 48)


@pytest.fixture(scope="session")
def tiny_embedded(drone_corpus, tmp_path_factory):
    """(model_dir, TrainResult): drone, raw labels, 12 steps."""
    out = tmp_path_factory.mktemp("models") / "embedded"
    res = train(TrainConfig(domain="drone", train_file=drone_corpus, out_dir=out, labels="raw", max_steps=12,
                            batch_size=8, learning_rate=5e-4, encoder_layers=1, decoder_layers=1,
                            logging_steps=2, progress=False))
    return out, res


@pytest.fixture(scope="session")
def tiny_bart_base(tmp_path_factory) -> Path:
    """A random BART with the MiniLM tokenizer (lowercasing, word pieces), saved as a local base model."""
    from transformers import AutoTokenizer, BartConfig, BartForConditionalGeneration

    from nl2ltl_ros.translation.base_models import embedded_model_dir

    tok = AutoTokenizer.from_pretrained(embedded_model_dir())
    cfg = BartConfig(vocab_size=tok.vocab_size, d_model=32, encoder_layers=1, decoder_layers=1,
                     encoder_attention_heads=2, decoder_attention_heads=2, encoder_ffn_dim=64, decoder_ffn_dim=64,
                     max_position_embeddings=128, pad_token_id=tok.pad_token_id, bos_token_id=tok.cls_token_id,
                     eos_token_id=tok.sep_token_id, decoder_start_token_id=tok.cls_token_id, forced_bos_token_id=None)
    out = tmp_path_factory.mktemp("models") / "bart-base"
    BartForConditionalGeneration(cfg).save_pretrained(out)
    tok.save_pretrained(out)
    return out


@pytest.fixture(scope="session")
def tiny_bart(tiny_bart_base, pick_corpus, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("models") / "bart-pick"
    train(TrainConfig(domain="pick", train_file=pick_corpus, out_dir=out, base_model=str(tiny_bart_base),
                      labels="canonical", max_steps=4, batch_size=8, learning_rate=1e-3, validation_fraction=0.0,
                      progress=False))
    return out


@pytest.fixture(scope="session")
def random_bert2bert():
    """A random 2+2-layer BERT2BERT over drone's label words, weights large enough
    that its greedy choices are decided by margins far above float noise."""
    import torch
    from transformers import AutoTokenizer, BertConfig, BertLMHeadModel, BertModel, EncoderDecoderModel

    from nl2ltl_ros.domain import load_domain
    from nl2ltl_ros.translation.base_models import _set_special_ids, embedded_model_dir
    from nl2ltl_ros.translation.label_codec import WordCodec, label_vocabulary

    torch.manual_seed(0)
    tok = AutoTokenizer.from_pretrained(embedded_model_dir())
    domain = load_domain("drone")
    codec = WordCodec(label_vocabulary(domain, "raw"))
    small = dict(hidden_size=32, num_hidden_layers=2, num_attention_heads=4, intermediate_size=64,
                 max_position_embeddings=128, initializer_range=0.5)
    enc = BertModel(BertConfig(vocab_size=tok.vocab_size, **small), add_pooling_layer=False)
    dec = BertLMHeadModel(BertConfig(vocab_size=len(codec.vocab), is_decoder=True, add_cross_attention=True,
                                     pad_token_id=codec.pad_id, **small))
    model = EncoderDecoderModel(encoder=enc, decoder=dec).eval()
    _set_special_ids(model, codec.start_id, codec.eos_id, codec.pad_id)
    return model, tok, codec, domain


def read_rows(path: Path) -> list[dict]:
    return [json.loads(line) for line in Path(path).read_text().splitlines() if line.strip()]

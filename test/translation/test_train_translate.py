"""Train tiny models, save, reload, translate (embedded MiniLM and a random BART)."""

from __future__ import annotations

import json

import pytest

from nl2ltl_ros.domain import DomainError
from nl2ltl_ros.translation import (
    ModelLoadError, TrainConfig, TranslationStatus, Translator, TranslatorConfig, evaluate_model, train,
)
from nl2ltl_ros.translation.manifest import MANIFEST_NAME

COMMANDS = ["go to the blue room then the green room", "visit landmark one but avoid the red room",
            "stay on the first floor", "always avoid the third floor until you reach the yellow room"]


def test_saved_folder_is_a_plain_pretrained_model(tiny_embedded):
    from transformers import AutoModelForSeq2SeqLM

    out, res = tiny_embedded
    assert res.steps == 12 and res.status.value == "completed"
    assert (out / "model.safetensors").is_file() and (out / "generation_config.json").is_file()
    manifest = json.loads((out / MANIFEST_NAME).read_text())
    assert manifest["domain"] == "drone" and manifest["labels"] == "raw" and len(manifest["data"]["sha256"]) == 64
    AutoModelForSeq2SeqLM.from_pretrained(out, use_safetensors=True)


def test_training_reduces_the_loss(tiny_embedded):
    out, res = tiny_embedded
    training = json.loads((out / MANIFEST_NAME).read_text())["training"]
    assert training["final_loss"] < training["first_loss"]


@pytest.mark.parametrize("decoding", ["trie", "grammar", "none"])
def test_translate_under_each_decoding(tiny_embedded, decoding):
    out, _ = tiny_embedded
    tr = Translator.load(out, TranslatorConfig(decoding=decoding, beam_size=4, top_k=3))
    for r in tr.translate_batch(COMMANDS):
        assert r.status in (TranslationStatus.OK, TranslationStatus.CLARIFY, TranslationStatus.ERROR)
        scores = [c.score for c in r.candidates]
        assert scores == sorted(scores, reverse=True) and 1 <= len(scores) <= 3
        assert 0.0 <= r.confidence <= 1.0
        if decoding == "trie":
            assert r.formula in tr.domain.formula_set
        if decoding in ("trie", "grammar"):
            assert r.formula is not None and r.status is not TranslationStatus.ERROR
            assert all(c.formula is not None for c in r.candidates)
            assert tr.domain.parse(r.raw, "raw") == r.formula and r.ltl
        if r.formula is not None:
            assert r.to_dict()["raw"] == r.raw


def test_beam_one_and_clarify_threshold(tiny_embedded):
    out, _ = tiny_embedded
    greedy = Translator.load(out, TranslatorConfig(beam_size=1, top_k=1, confidence_threshold=1.0))
    r = greedy.translate(COMMANDS[0])
    assert len(r.candidates) == 1 and 0.0 < r.confidence <= 1.0
    assert r.status is (TranslationStatus.OK if r.confidence >= 1.0 else TranslationStatus.CLARIFY)
    lax = Translator.load(out, TranslatorConfig(beam_size=3, top_k=3, confidence_threshold=0.0))
    assert lax.translate(COMMANDS[0]).status is TranslationStatus.OK


@pytest.mark.parametrize("bad, why", [("", "empty"), ("   ", "empty"), ("x" * 100_000, "too long"),
                                      (bytes(range(0, 32)) * 4, "not text"), ("1234 5678 !!", "no letters"),
                                      (b"\xff\xfe\x00\x01\x02\x03", "not text"), (12345, "must be text")])
def test_bad_text_gives_an_error_result_not_an_exception(tiny_embedded, bad, why):
    tr = Translator.load(tiny_embedded[0], TranslatorConfig(beam_size=2, top_k=2))
    r = tr.translate(bad)
    assert r.status is TranslationStatus.ERROR and why in r.error and r.formula is None
    assert json.dumps(r.to_dict())


def test_bad_model_dirs_raise_model_load_error(tmp_path, tiny_embedded):
    with pytest.raises(ModelLoadError, match="not found"):
        Translator.load(tmp_path / "missing")
    (tmp_path / "config.json").write_text("{}")
    (tmp_path / "pytorch_model.bin").write_bytes(b"pickle")
    with pytest.raises(ModelLoadError, match="pickled weights are never loaded"):
        Translator.load(tmp_path)
    (tmp_path / "model.safetensors").write_bytes(b"junk")
    with pytest.raises(ModelLoadError, match="nl2ltl_manifest.json"):
        Translator.load(tmp_path)
    (tmp_path / MANIFEST_NAME).write_text((tiny_embedded[0] / MANIFEST_NAME).read_text())
    with pytest.raises(ModelLoadError, match="cannot load the model"):
        Translator.load(tmp_path)


def test_bad_training_input(tmp_path, drone_corpus):
    with pytest.raises(DomainError):
        train(TrainConfig(domain="atlantis", train_file=drone_corpus, out_dir=tmp_path / "m", max_steps=1))
    with pytest.raises(ValueError, match="not found"):
        train(TrainConfig(domain="drone", train_file=tmp_path / "nope.jsonl", out_dir=tmp_path / "m"))
    wrong = tmp_path / "wrong.jsonl"
    wrong.write_text('{"natural": "go", "canonical": "finally ( the moon )"}\n')
    with pytest.raises(ValueError, match="row 1"):
        train(TrainConfig(domain="drone", train_file=wrong, out_dir=tmp_path / "m", max_steps=1))
    with pytest.raises(ModelLoadError):
        train(TrainConfig(domain="drone", train_file=drone_corpus, out_dir=tmp_path / "m",
                          base_model=str(tmp_path / "no-such-model"), max_steps=1))


def test_bart_base_model_with_subword_labels(tiny_bart):
    tr = Translator.load(tiny_bart, TranslatorConfig(decoding="trie", beam_size=3, top_k=3))
    for r in tr.translate_batch(["pick up the red cubes", "scan and grab anything that is not green"]):
        assert r.formula in tr.domain.formula_set and r.canonical
    g = Translator.load(tiny_bart, TranslatorConfig(decoding="grammar", beam_size=2, top_k=2))
    assert g.translate("put every cube in the crate").formula is not None


def test_evaluate_model_reports_all_metrics(tiny_embedded, drone_corpus):
    m = evaluate_model(tiny_embedded[0], drone_corpus, decoding="trie", top_k=3, limit=12, progress=False)
    assert m["n"] == 12
    assert 0.0 <= m["exact"] <= m["semantic"] <= 1.0 and m["exact"] <= m["top_k_accuracy"]
    assert sum(v["n"] for v in m["per_structure"].values()) == 12
    assert all(c["gold"] != c["predicted"] for c in m["confusions"])


def test_time_budget_stops_training_with_a_usable_model(tmp_path, pick_corpus):
    res = train(TrainConfig(domain="pick", train_file=pick_corpus, out_dir=tmp_path / "m", max_steps=50,
                            max_minutes=1e-4, batch_size=4, encoder_layers=1, decoder_layers=1, progress=False))
    assert res.status.value == "time_budget" and 1 <= res.steps < 50
    tr = Translator.load(res.model_dir, TranslatorConfig(beam_size=2, top_k=2))
    assert tr.translate("pick up the cubes").formula in tr.domain.formula_set


def test_model_folder_has_a_card_and_no_machine_paths(tiny_embedded):
    out, _ = tiny_embedded
    card = (out / "README.md").read_text()
    assert "## Training data" in card and "codec.vocab" in card
    assert '"/' not in (out / "config.json").read_text()  # no absolute paths
    assert not (out / "training_args.bin").exists()


def test_length_buckets_cut_padding_and_keep_batches_in_random_order():
    import random

    from nl2ltl_ros.translation.train_batches import LengthBuckets

    rng = random.Random(7)
    lengths = [rng.randint(4, 36) for _ in range(1000)]
    sampler = LengthBuckets(lengths, batch_size=32, seed=3)
    epoch0, epoch1 = list(sampler), list(sampler)
    assert sorted(epoch0) == sorted(epoch1) == list(range(1000)) and epoch0 != epoch1  # permutations, new each epoch
    assert list(LengthBuckets(lengths, 32, seed=3)) == epoch0  # deterministic under the seed

    def padded(order):
        return sum(32 * max(lengths[i] for i in order[lo:lo + 32]) for lo in range(0, len(order), 32))

    shuffled = list(range(1000))
    random.Random(0).shuffle(shuffled)
    assert padded(epoch0) < 0.8 * padded(shuffled)
    longest = [max(lengths[i] for i in epoch0[lo:lo + 32]) for lo in range(0, 992, 32)]
    assert longest != sorted(longest) and longest != sorted(longest, reverse=True)  # no length curriculum

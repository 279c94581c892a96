"""Warm start: ``train --init-from MODEL_DIR`` goes on training a saved translator (tiny models)."""

from __future__ import annotations

import json
import shutil

import pytest

from nl2ltl_ros.cli import main
from nl2ltl_ros.translation import ModelLoadError, TrainConfig, Translator, TranslatorConfig, train
from nl2ltl_ros.translation.manifest import MANIFEST_NAME
from nl2ltl_ros.translation.training import _budget
from nl2ltl_ros.translation.validation import auto_budget

COMMANDS = ["go to the blue room then the green room", "visit landmark one but avoid the red room",
            "stay on the first floor"]


def _weights(model_dir):
    from safetensors.torch import load_file

    return load_file(str(model_dir / "model.safetensors"))


def _tiny(init, corpus, out, **kw):
    base = dict(domain="drone", train_file=corpus, out_dir=out, labels="raw", batch_size=8, logging_steps=1,
                progress=False, init_from=init, validation_fraction=0.0)
    return train(TrainConfig(**{**base, **kw}))


@pytest.fixture(scope="module")
def warm_nearly_frozen(tiny_embedded, drone_corpus, tmp_path_factory):
    """One step at a negligible learning rate from the tiny model: the result must be that model."""
    out = tmp_path_factory.mktemp("warm") / "frozen"
    return out, _tiny(tiny_embedded[0], drone_corpus, out, max_steps=1, learning_rate=1e-9)


def test_warm_start_keeps_the_saved_weights_and_answers(tiny_embedded, warm_nearly_frozen):
    import torch

    init, (out, res) = tiny_embedded[0], warm_nearly_frozen
    a, b = _weights(init), _weights(out)
    assert set(a) == set(b)
    worst = max(float((a[k].float() - b[k].float()).abs().max()) for k in a)
    assert worst < 1e-5, worst  # a fresh MiniLM build would differ by far more (new decoder, new embeddings)
    assert not all(torch.equal(a[k], torch.zeros_like(a[k])) for k in a)
    cfg = TranslatorConfig(beam_size=3, top_k=3, precision="float32")
    before = [r.raw for r in Translator.load(init, cfg).translate_batch(COMMANDS)]
    after = [r.raw for r in Translator.load(out, cfg).translate_batch(COMMANDS)]
    assert before == after and res.steps == 1


def test_manifest_and_model_card_record_the_start(tiny_embedded, warm_nearly_frozen):
    init, (out, _) = tiny_embedded[0], warm_nearly_frozen
    m = json.loads((out / MANIFEST_NAME).read_text())
    first = json.loads((init / MANIFEST_NAME).read_text())
    rec = m["training"]["init_from"]
    assert rec["model"] == init.name and rec["steps"] == first["training"]["steps"]
    assert rec["data"]["sha256"] == first["data"]["sha256"] and rec["base_model"] == "embedded"
    assert m["base_model"] == "embedded" and m["codec"] == first["codec"]
    assert m["input_normalization"] == first["input_normalization"]
    assert m["training"]["learning_rate"] == pytest.approx(1e-9 * 0.5)  # warm_lr_scale's default
    assert f"warm start from the model `{init.name}`" in (out / "README.md").read_text()


def test_fresh_start_records_no_warm_start(tiny_embedded):
    m = json.loads((tiny_embedded[0] / MANIFEST_NAME).read_text())
    assert m["training"]["init_from"] is None and "warm start from" not in (tiny_embedded[0] / "README.md").read_text()


def test_warm_start_trains_and_its_budget_is_scaled(tiny_embedded, drone_corpus, tmp_path):
    # automatic budget (no max_steps): the fresh ceiling for this corpus, times warm_steps_scale
    res = _tiny(tiny_embedded[0], drone_corpus, tmp_path / "w", warm_steps_scale=0.05, warm_lr_scale=0.2,
                learning_rate=5e-4)
    fresh = auto_budget(48, 8).ceiling
    t = res.manifest.training
    assert t["budget"]["ceiling"] == max(10, round(0.05 * fresh)) == res.steps
    assert t["learning_rate"] == pytest.approx(1e-4)
    assert t["final_loss"] < t["first_loss"]
    # a warm start of a warm start records the chain
    again = _tiny(tmp_path / "w", drone_corpus, tmp_path / "w2", max_steps=1)
    assert again.manifest.training["init_from"]["init_from"]["model"] == tiny_embedded[0].name


def test_budget_rule():
    cfg = TrainConfig(domain="drone", train_file=__file__, out_dir="x", warm_steps_scale=0.5)
    for n in (30, 115, 600, 5000):
        fresh = auto_budget(n, 32)
        warm = _budget(cfg, n, warm=True)
        assert warm.ceiling == max(10, round(0.5 * fresh.ceiling)) and warm.floor == warm.ceiling // 3
        assert _budget(cfg, n) == fresh
    cfg.max_steps = 40  # an explicit ceiling is not scaled
    assert _budget(cfg, 115, warm=True).ceiling == 40


def test_mismatches_are_clear_errors(tiny_embedded, drone_corpus, pick_corpus, tmp_path):
    init = tiny_embedded[0]
    with pytest.raises(ValueError, match="translates domain 'drone', not 'pick'"):
        _tiny(init, pick_corpus, tmp_path / "a", domain="pick", max_steps=1)
    with pytest.raises(ValueError, match="writes 'raw' labels, not 'canonical'"):
        _tiny(init, drone_corpus, tmp_path / "b", labels="canonical", max_steps=1)
    with pytest.raises(ModelLoadError, match="not found"):
        _tiny(tmp_path / "missing", drone_corpus, tmp_path / "c", max_steps=1)
    old = tmp_path / "old-vocab"
    shutil.copytree(init, old)
    m = json.loads((old / MANIFEST_NAME).read_text())
    dropped = m["codec"]["vocab"].pop()
    (old / MANIFEST_NAME).write_text(json.dumps(m))
    with pytest.raises(ValueError, match=f"lacks {dropped}"):
        _tiny(old, drone_corpus, tmp_path / "d", max_steps=1)
    with pytest.raises(ValueError, match="warm_steps_scale"):
        TrainConfig(domain="drone", train_file=drone_corpus, out_dir=tmp_path, warm_steps_scale=0.0).validate()


def test_cli_init_from(tiny_embedded, drone_corpus, pick_corpus, tmp_path, capsys):
    init = str(tiny_embedded[0])
    out = tmp_path / "cli"
    assert main(["train", "--domain", "drone", "--train", str(drone_corpus), "--out", str(out), "--init-from", init,
                 "--max-steps", "1", "--validation-fraction", "0", "--quiet"]) == 0
    printed = capsys.readouterr().out  # the Trainer prints its own dict first
    assert json.loads(printed[printed.rindex('{\n  "status"'):])["steps"] == 1
    assert json.loads((out / MANIFEST_NAME).read_text())["training"]["init_from"]["model"] == tiny_embedded[0].name
    assert main(["train", "--domain", "pick", "--train", str(pick_corpus), "--out", str(tmp_path / "x"),
                 "--init-from", init, "--quiet"]) == 2
    assert "translates domain 'drone'" in capsys.readouterr().err
    assert main(["train", "--domain", "drone", "--train", str(drone_corpus), "--out", str(tmp_path / "y"),
                 "--init-from", init, "--warm-lr-scale", "2"]) == 2
    assert "warm_lr_scale" in capsys.readouterr().err
    assert main(["train", "--domain", "drone", "--train", str(drone_corpus), "--out", str(tmp_path / "z"),
                 "--init-from", init, "--base-model", "facebook/bart-large"]) == 2
    assert main(["train", "--domain", "drone", "--train", str(drone_corpus), "--out", str(tmp_path / "m"),
                 "--init-from", str(tmp_path / "missing"), "--quiet"]) == 1

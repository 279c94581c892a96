"""Training's regularisers and averaging settings (TrainConfig.label_smoothing, token_dropout,
average_horizon): what each does to a batch or to the average, and that a tiny model trains with them."""

from __future__ import annotations

import pytest

from nl2ltl_ros.translation import TrainConfig, train
from nl2ltl_ros.translation.training import _Batches


def _items():
    return [{"input_ids": [101, 5, 6, 7, 8, 9, 102], "labels": [3, 4, 2]},
            {"input_ids": [101, 11, 102], "labels": [3, 2]}]


def test_token_dropout_keeps_the_ends_drops_inner_tokens_and_never_empties_a_command():
    batches = _Batches(pad_id=0, token_dropout=0.5, seed=1)
    lengths = set()
    for _ in range(200):
        b = batches(_items())
        first = [t for t in b["input_ids"][0].tolist() if t]
        assert first[0] == 101 and first[-1] == 102 and len(first) >= 3  # [CLS] ... [SEP], one token at least
        assert set(first[1:-1]) <= {5, 6, 7, 8, 9}
        assert [t for t in b["input_ids"][1].tolist() if t] == [101, 11, 102]  # too short to drop from
        assert b["attention_mask"][0].sum().item() == len(first)
        lengths.add(len(first))
    assert len(lengths) >= 3  # a fresh draw per batch
    again = _Batches(pad_id=0, token_dropout=0.5, seed=1)
    assert again(_items())["input_ids"].tolist() == _Batches(pad_id=0, token_dropout=0.5, seed=1)(_items())[
        "input_ids"].tolist()  # deterministic under the seed


def test_without_token_dropout_the_batch_is_the_commands_as_encoded():
    b = _Batches(pad_id=0)(_items())
    assert b["input_ids"][0].tolist() == [101, 5, 6, 7, 8, 9, 102]
    assert b["input_ids"][1].tolist() == [101, 11, 102, 0, 0, 0, 0]
    assert b["labels"][1].tolist() == [3, 2, -100] and "decoder_input_ids" not in b


def test_label_smoothing_batches_carry_the_decoder_inputs():
    import torch

    def shift(labels):  # what an encoder-decoder builds from its labels: start token, then labels[:-1]
        out = torch.full_like(labels, 1)
        out[:, 1:] = labels[:, :-1].masked_fill(labels[:, :-1] == -100, 0)
        return out

    b = _Batches(pad_id=0, decoder_inputs=shift)(_items())
    assert b["decoder_input_ids"].tolist() == [[1, 3, 4], [1, 3, 2]]


@pytest.mark.parametrize("field,bad", [("label_smoothing", 0.9), ("token_dropout", -0.1), ("average_horizon", 0.0)])
def test_out_of_range_settings_are_refused(tmp_path, field, bad):
    corpus = tmp_path / "c.jsonl"
    corpus.write_text("{}\n")
    with pytest.raises(ValueError, match=field):
        TrainConfig(domain="pick", train_file=corpus, out_dir=tmp_path / "m", **{field: bad}).validate()


def test_average_horizon_sets_the_time_constant_of_the_weight_average():
    import torch

    from nl2ltl_ros.translation.train_average import WeightAverage

    lags = []
    for horizon in (4, 40):
        model = torch.nn.Linear(1, 1, bias=False)
        with torch.no_grad():
            model.weight.fill_(0.0)
        avg = WeightAverage(model, horizon)
        for value, updates in ((1.0, 600), (2.0, 10)):  # settle at 1 (past the ramp-up), then jump to 2
            for _ in range(updates):
                with torch.no_grad():
                    model.weight.fill_(value)
                avg.update()
        lags.append(2.0 - avg.avg["weight"].item())
    assert lags[0] == pytest.approx(0.75 ** 10, rel=1e-3)  # decay 1 - 1/horizon per step
    assert lags[1] == pytest.approx(0.975 ** 10, rel=1e-3)  # the longer horizon remembers the old weights


def test_a_tiny_model_trains_with_label_smoothing_and_token_dropout(tmp_path, datasets_dir):
    rows = [r for r in (datasets_dir / "pick" / "syn-aug.jsonl").read_text().splitlines() if r.strip()][::20][:40]
    corpus = tmp_path / "pick.jsonl"
    corpus.write_text("\n".join(rows) + "\n")
    res = train(TrainConfig(domain="pick", train_file=corpus, out_dir=tmp_path / "m", max_steps=8, batch_size=8,
                            learning_rate=5e-4, encoder_layers=1, decoder_layers=1, logging_steps=1, progress=False,
                            num_threads=1, label_smoothing=0.1, token_dropout=0.1))
    t = res.manifest.training
    assert res.steps == 8 and t["final_loss"] < t["first_loss"]
    assert t["config"]["label_smoothing"] == "0.1" and t["config"]["token_dropout"] == "0.1"


def test_loss_tiebreak_setting_reaches_the_callback(tmp_path, datasets_dir, monkeypatch):
    from nl2ltl_ros.translation import training

    seen = []
    real = training.make_callback
    monkeypatch.setattr(training, "make_callback", lambda *a, **kw: seen.append(kw["loss_tolerance"]) or real(*a, **kw))
    rows = (datasets_dir / "drone" / "syn-aug.jsonl").read_text().splitlines()[:40]  # 4 formulas, 7-11 rows each
    corpus = tmp_path / "drone.jsonl"
    corpus.write_text("\n".join(rows) + "\n")
    for i, kw in enumerate(({}, {"loss_tiebreak": True})):
        train(TrainConfig(domain="drone", train_file=corpus, out_dir=tmp_path / f"m{i}", max_steps=5,
                          batch_size=8, encoder_layers=1, decoder_layers=1, progress=False, num_threads=1,
                          validation_fraction=0.25, **kw))
    assert seen == [None, training.LOSS_TOLERANCE]  # the default keeps the latest top-exact checkpoint

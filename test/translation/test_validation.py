"""The self-set training budget: validation split, early stopping, best checkpoint."""

from __future__ import annotations

import json
from collections import Counter
from types import SimpleNamespace

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.translation import TrainConfig, train
from nl2ltl_ros.translation.data import load_examples
from nl2ltl_ros.translation.manifest import MANIFEST_NAME
from nl2ltl_ros.translation.validation import (Budget, ValidationHistory, auto_budget, make_callback, noised_copies,
                                               split_validation)


@pytest.fixture(scope="module")
def grouped_corpus(datasets_dir, tmp_path_factory):
    """The first 40 rows of drone syn-aug: 4 formulas, 7-11 paraphrases each."""
    rows = (datasets_dir / "drone" / "syn-aug.jsonl").read_text().splitlines()[:40]
    out = tmp_path_factory.mktemp("data") / "grouped.jsonl"
    out.write_text("\n".join(rows) + "\n")
    return out


@pytest.fixture(scope="module")
def drone_syn_aug(datasets_dir):
    return load_examples(datasets_dir / "drone" / "syn-aug.jsonl", load_domain("drone"))


def test_split_is_stratified_by_formula_and_disjoint(drone_syn_aug):
    train_rows, val = split_validation(drone_syn_aug, 0.1, 10_000, seed=0)
    assert len(train_rows) + len(val) == len(drone_syn_aug)
    assert not {id(r) for r in train_rows} & {id(r) for r in val}
    assert abs(len(val) - 0.1 * len(drone_syn_aug)) <= 1
    total, held = Counter(r.formula for r in drone_syn_aug), Counter(r.formula for r in val)
    kept = Counter(r.formula for r in train_rows)
    assert set(kept) == set(total)  # every formula keeps training rows
    for f, n in held.items():  # each formula's share of the validation rows is its share of the corpus
        assert abs(n - 0.1 * total[f]) <= 1, f


def test_split_never_holds_out_a_formula_s_only_row_and_respects_the_cap(drone_syn_aug):
    rows = drone_syn_aug[:200]
    singles = [f for f, n in Counter(r.formula for r in rows).items() if n == 1]
    train_rows, val = split_validation(rows, 0.3, 25, seed=1)
    assert len(val) == 25 and not {r.formula for r in val} & set(singles)
    assert split_validation(rows[:1], 0.3, 25, seed=1) == (rows[:1], [])


def test_validation_rows_come_from_the_training_file_only(tmp_path, grouped_corpus, datasets_dir):
    """train() reads no golden data: its validation rows are rows of the training corpus."""
    res = train(TrainConfig(domain="drone", train_file=grouped_corpus, out_dir=tmp_path / "m", max_steps=6,
                            batch_size=8, encoder_layers=1, decoder_layers=1, validation_fraction=0.25,
                            progress=False))
    data = res.manifest.data
    assert data["validation_rows"] >= 1 and data["train_rows"] + data["validation_rows"] == data["rows"]
    corpus = {json.loads(x)["natural"] for x in grouped_corpus.read_text().splitlines() if x.strip()}
    golden = {json.loads(x)["natural"] for x in (datasets_dir / "drone" / "golden-dev.jsonl").read_text().splitlines()}
    _, val = split_validation(load_examples(grouped_corpus, load_domain("drone")), 0.25, 400, seed=0)
    assert len(val) == data["validation_rows"] and {r.natural for r in val} <= corpus and not {r.natural for r in val} & golden


def _run(scores, budget, patience, **options):
    """Drive the callback with a scripted sequence of (exact, loss) scores (``options``: make_callback's
    ``tolerance`` / ``loss_tolerance``)."""
    it = iter(scores)
    history, bests = ValidationHistory(), []
    cb = make_callback(lambda: next(it), budget, patience, history, bests.append, **options)
    state, control = SimpleNamespace(global_step=0, max_steps=budget.ceiling), SimpleNamespace(should_training_stop=False)
    for step in range(1, budget.ceiling + 1):
        state.global_step = step
        cb.on_step_end(None, state, control)
        if control.should_training_stop:
            break
    return history, bests, state.global_step


def test_early_stopping_triggers_after_patience_evaluations():
    budget = Budget(floor=20, ceiling=100, eval_every=10)
    scores = [(0.5, 1.0), (0.7, 0.9), (0.7, 0.93), (0.6, 0.8), (0.7, 0.95), (0.69, 0.5)] + [(0.9, 0.1)] * 5
    history, bests, stopped_at = _run(scores, budget, patience=3)
    # 20: higher exact; 30: same exact, loss within 5% of the lowest, later wins; 40: worse exact; 50: loss
    # 6% above the lowest of the top-exact checkpoints; 60: worse exact; patience 3 → stop at 60
    assert bests == [10, 20, 30] and history.best_step == 30 and history.stopped_early and stopped_at == 60


def test_selection_starts_at_the_floor_and_a_risen_noised_loss_is_not_kept():
    budget = Budget(floor=30, ceiling=100, eval_every=10)
    scores = [(1.0, 0.1), (1.0, 0.5), (1.0, 0.4), (1.0, 0.41), (1.0, 0.5), (1.0, 0.5)] + [(1.0, 0.1)] * 4
    history, bests, stopped_at = _run(scores, budget, patience=2)
    # 10's low loss (an unsure early model) does not count; 30 is the first at the floor, 40 within 5%
    # of it, 50 and 60 are 25% above: stop at 60 with 40 kept
    assert bests == [10, 20, 30, 40] and history.best_step == 40 and stopped_at == 60


def test_a_loss_plateau_keeps_the_latest_checkpoint_and_runs_the_whole_schedule():
    budget = Budget(floor=10, ceiling=60, eval_every=10)
    history, bests, stopped_at = _run([(1.0, 0.30), (1.0, 0.29), (1.0, 0.30), (1.0, 0.302), (1.0, 0.298),
                                       (1.0, 0.301)], budget, patience=1)
    assert bests == [10, 20, 30, 40, 50, 60] and not history.stopped_early and stopped_at == 60


def test_budget_grows_with_the_corpus_but_stays_bounded():
    small, mid, big = auto_budget(50, 32), auto_budget(600, 32), auto_budget(6000, 32)
    assert small.ceiling <= mid.ceiling <= big.ceiling <= 1200 and small.ceiling >= 150
    assert all(b.floor < b.ceiling and b.eval_every >= 5 for b in (small, mid, big))


def test_the_saved_model_is_the_best_checkpoint(tmp_path, grouped_corpus):
    from nl2ltl_ros.domain import load_domain as ld
    from nl2ltl_ros.translation import Translator
    from nl2ltl_ros.translation.training import _encode_rows
    from nl2ltl_ros.translation.validation import exact_and_loss

    res = train(TrainConfig(domain="drone", train_file=grouped_corpus, out_dir=tmp_path / "m", max_steps=30,
                            batch_size=8, learning_rate=2e-3, encoder_layers=1, decoder_layers=1,
                            validation_fraction=0.25, patience=2, progress=False))
    v = res.manifest.training["validation"]
    assert v["points"] and res.manifest.training["best_step"] == v["best_step"] <= res.steps
    tr = Translator.load(res.model_dir)
    dom = ld("drone")
    _, val = split_validation(load_examples(grouped_corpus, dom), 0.25, 400, seed=0)
    rows = _encode_rows(val, tr.tokenizer, tr.codec, dom, "raw", "number_words", 64)
    noised = _encode_rows(noised_copies(val, seed=0), tr.tokenizer, tr.codec, dom, "raw", "number_words", 64)
    exact, _ = exact_and_loss(tr.model, tr.tokenizer, [r["input_ids"] for r in rows], [r["labels"] for r in rows],
                              tr.codec, tr.manifest.max_label_tokens + 1)
    _, loss = exact_and_loss(tr.model, tr.tokenizer, [r["input_ids"] for r in noised], [r["labels"] for r in noised],
                             tr.codec, tr.manifest.max_label_tokens + 1, decode=False)
    assert exact == pytest.approx(v["best_exact"], abs=1e-6) and loss == pytest.approx(v["best_loss"], rel=1e-3)
    assert json.loads((res.model_dir / MANIFEST_NAME).read_text())["training"]["status"] in ("completed", "early_stopped")


def test_training_saves_a_calibration_and_the_translator_uses_it(tmp_path, grouped_corpus):
    from nl2ltl_ros.translation import Translator, TranslatorConfig

    res = train(TrainConfig(domain="drone", train_file=grouped_corpus, out_dir=tmp_path / "m", max_steps=8,
                            batch_size=8, learning_rate=1e-3, encoder_layers=1, decoder_layers=1,
                            validation_fraction=0.25, progress=False))
    cal = res.manifest.calibration
    assert cal["n"] == res.manifest.data["validation_rows"] and 1.0 <= cal["temperature"] <= 20.0
    assert cal["risk_coverage"][-1][1] == 1.0  # the last row accepts everything
    plain = Translator.load(res.model_dir, TranslatorConfig(calibrated=False))
    tempered = Translator.load(res.model_dir, TranslatorConfig(target_error_rate=0.5))
    assert tempered.temperature == cal["temperature"] and plain.temperature == 1.0
    a, b = plain.translate("go to the blue room"), tempered.translate("go to the blue room")
    assert a.formula == b.formula  # tempering changes the confidence, never the answer
    if cal["temperature"] != 1.0 and len(a.candidates) > 1:
        assert a.confidence != pytest.approx(b.confidence)


def test_a_saturated_split_is_decided_by_the_loss_within_one_row():
    budget = Budget(floor=10, ceiling=100, eval_every=10)
    scores = [(0.9, 0.5), (1.0, 0.3), (0.99, 0.2), (0.99, 0.1), (0.98, 0.05), (0.99, 0.104), (0.99, 0.2), (0.99, 0.2)]
    _, bests, stopped_at = _run(scores, budget, 2, tolerance=0.01)
    # 30, 40: one row below the top (1.0) with a lower loss; 50: two rows below, its loss does not count;
    # 60: within 5% of the lowest eligible loss (40's); 70, 80: risen, patience 2
    assert bests == [10, 20, 30, 40, 60] and stopped_at == 80


def test_without_the_loss_tiebreak_the_latest_top_exact_checkpoint_is_kept():
    budget = Budget(floor=20, ceiling=80, eval_every=10)
    # saturated at 20; the noised loss jumps about (40 is its lowest, 50-80 are 30-60% above it); 60 is a row below
    scores = [(0.5, 1.0), (1.0, 0.30), (1.0, 0.25), (1.0, 0.10), (1.0, 0.16), (0.9, 0.13), (1.0, 0.14), (1.0, 0.13)]
    kept = {}
    for tiebreak in (0.05, None):
        history, bests, stopped_at = _run(scores, budget, 3, tolerance=0.0, loss_tolerance=tiebreak)
        kept[tiebreak] = (bests, history.best_step, stopped_at)
    assert kept[0.05] == ([10, 20, 30, 40], 40, 70)  # the loss decides: 50-70 rose, patience 3 stops at 70
    assert kept[None] == ([10, 20, 30, 40, 50, 70, 80], 80, 80)  # exact decides: the whole schedule, the last kept


def test_noised_copies_keep_the_labels_and_perturb_the_wording(drone_syn_aug):
    rows = drone_syn_aug[:30]
    noised = noised_copies(rows, seed=0, min_rows=100)
    assert len(noised) == 30 * 4 and noised == noised_copies(rows, seed=0, min_rows=100)  # ceil(100/30) copies
    assert [n.formula for n in noised] == [r.formula for r in rows for _ in range(4)]
    changed = sum(n.natural != r.natural for n, r in zip(noised, [r for r in rows for _ in range(4)]))
    assert changed > 0.7 * len(noised)
    assert all(n.natural.strip() for n in noised)  # never an empty command


def test_weight_average_is_scored_and_kept_but_training_continues_on_the_raw_weights():
    import torch

    from nl2ltl_ros.translation.train_average import WeightAverage

    model = torch.nn.Linear(2, 1, bias=False)
    with torch.no_grad():
        model.weight.fill_(0.0)
    avg = WeightAverage(model, horizon=4)
    for _ in range(50):  # the weights jump to 1: the average follows, lagging
        with torch.no_grad():
            model.weight.fill_(1.0)
        avg.update()
    lagging = avg.avg["weight"][0, 0].item()
    assert 0.99 < lagging < 1.0
    with torch.no_grad():
        model.weight.fill_(3.0)
    with avg.swapped_in() as m:
        assert m.weight[0, 0].item() == pytest.approx(lagging)
    assert model.weight[0, 0].item() == 3.0  # restored after scoring
    assert avg.state_dict()["weight"][0, 0].item() == pytest.approx(lagging) and model.weight[0, 0].item() == 3.0

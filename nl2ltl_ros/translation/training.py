"""Fine-tuning (paper §IV-B1) with the Hugging Face ``Trainer``.

The ``Trainer`` is used as is.  The budget sets itself (see :mod:`.validation`):
a stratified validation split of the training corpus is scored during
training, the best checkpoint (the latest at the top exact match) is kept and
training stops when it stops improving, within a step ceiling derived from the
corpus size.  A callback
enforces the optional ``max_minutes`` so a caller with a wall-clock limit gets
a usable model when time is up instead of a killed job.
"""

from __future__ import annotations

import contextlib
import enum
import math
import random
import shutil
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Optional, Sequence

from ..domain import load_domain
from .base_models import build_embedded, load_seq2seq, load_warm_start, subword_codec
from .config import EMBEDDED, LabelType, TrainConfig
from .label_codec import label_vocabulary
from .manifest import Manifest, file_sha256
from .model_card import strip_local_paths, write_model_card
from .data import NUMBER_WORDS, load_examples, normalize_command
from .train_average import WeightAverage
from .train_batches import bucketed_trainer
from .validation import (LOSS_TOLERANCE, Budget, ValidationHistory, auto_budget, exact_and_loss, make_callback, noised_copies,
                         split_validation)


class TrainStatus(str, enum.Enum):
    COMPLETED = "completed"          # ran the requested epochs/steps
    TIME_BUDGET = "time_budget"      # stopped early at max_minutes
    EARLY_STOPPED = "early_stopped"  # validation exact match stopped improving


@dataclass
class TrainResult:
    status: TrainStatus
    model_dir: Path
    steps: int
    epochs: float
    seconds: float
    final_loss: Optional[float]
    examples: int
    manifest: Manifest


class _Batches:
    """Pads a list of encoded examples; labels padded with -100 (ignored by the loss).  With
    ``token_dropout`` each input token between the first and the last (the tokenizer's [CLS] and
    [SEP]) is left out with that probability, a fresh draw per batch (at least one is kept); with
    ``decoder_inputs`` (``model.prepare_decoder_input_ids_from_labels``) the batch carries the
    decoder's inputs, which the Trainer's label smoothing needs (it takes the labels away)."""

    def __init__(self, pad_id: int, token_dropout: float = 0.0, seed: int = 0, decoder_inputs=None):
        self.pad_id, self.token_dropout, self.decoder_inputs = pad_id, token_dropout, decoder_inputs
        self.rng = random.Random(seed)

    def _dropped(self, ids: list) -> list:
        if self.token_dropout <= 0.0 or len(ids) < 4:
            return ids
        inner = [t for t in ids[1:-1] if self.rng.random() >= self.token_dropout]
        return [ids[0]] + (inner or [self.rng.choice(ids[1:-1])]) + [ids[-1]]

    def __call__(self, items):
        import torch

        items = [{**x, "input_ids": self._dropped(x["input_ids"])} for x in items] if self.token_dropout else items
        n = max(len(x["input_ids"]) for x in items)
        m = max(len(x["labels"]) for x in items)
        ids = torch.full((len(items), n), self.pad_id, dtype=torch.long)
        mask = torch.zeros((len(items), n), dtype=torch.long)
        labels = torch.full((len(items), m), -100, dtype=torch.long)
        for i, x in enumerate(items):
            ids[i, : len(x["input_ids"])] = torch.tensor(x["input_ids"])
            mask[i, : len(x["input_ids"])] = 1
            labels[i, : len(x["labels"])] = torch.tensor(x["labels"])
        batch = {"input_ids": ids, "attention_mask": mask, "labels": labels}
        if self.decoder_inputs is not None:
            batch["decoder_input_ids"] = self.decoder_inputs(labels=labels)
        return batch


def _time_budget_callback(max_minutes: Optional[float]):
    from transformers import TrainerCallback

    class TimeBudget(TrainerCallback):
        def __init__(self):
            self.start, self.hit = time.monotonic(), False

        def on_step_end(self, args, state, control, **kw):
            if max_minutes is not None and time.monotonic() - self.start > 60.0 * max_minutes:
                self.hit = control.should_training_stop = True
            return control

    return TimeBudget()


def _encode_rows(examples, tokenizer, codec, domain, syntax, scheme, max_source_tokens) -> list[dict]:
    return [{"input_ids": tokenizer(normalize_command(ex.natural, scheme), truncation=True,
                                    max_length=max_source_tokens)["input_ids"],
             "labels": codec.encode(domain.print(ex.formula, syntax))} for ex in examples]


def _autocast_trainer(base):
    """A Trainer whose forward passes run under bfloat16 autocast on the model's device."""
    import torch

    class AutocastTrainer(base):
        def compute_loss(self, model, inputs, *a, **kw):
            device = next(model.parameters()).device.type
            with torch.autocast(device_type=device, dtype=torch.bfloat16):
                return super().compute_loss(model, inputs, *a, **kw)

    return AutocastTrainer


def _use_bf16(wanted: Optional[bool], model) -> bool:
    """bfloat16 autocast where asked (True), or (None) where the hardware has fast bf16 matmuls."""
    if wanted is not None:
        return wanted
    import torch

    if torch.cuda.is_available():
        return torch.cuda.is_bf16_supported()
    try:
        flags = Path("/proc/cpuinfo").read_text()
    except OSError:
        return False
    return " amx_bf16" in flags or " avx512_bf16" in flags


def _budget(cfg: TrainConfig, n_train: int, warm: bool = False) -> Budget:
    """The step budget: max_steps, else epochs, else derived from the corpus size (a warm start's
    automatic ceiling scaled by ``warm_steps_scale``).  Warm start from pick's synthetic-only model on
    a golden-dev fold (103 rows): at 0.5 ceiling / 0.5 learning rate 92 steps, 26/29 on the held-out
    fold; at the fresh start's 1 / 1, 144 steps (early stop of 184), also 26/29 (1 answer of 29
    different), for 2x the time.  So the warm default halves both."""
    if cfg.max_steps is None and cfg.epochs is None:
        auto = auto_budget(n_train, cfg.batch_size)
        if not warm:
            return auto
        total = max(10, round(cfg.warm_steps_scale * auto.ceiling))
    else:
        total = cfg.max_steps or math.ceil(math.ceil(n_train / cfg.batch_size) * cfg.epochs)
    return Budget(floor=max(1, total // 3), ceiling=total, eval_every=max(5, total // 20))


def _calibrate(model, tokenizer, manifest: Manifest, out_dir: Path, val_rows) -> dict:
    """Temperature and risk-coverage table from the translator's default decoding on the validation split."""
    from .calibration import calibrate, points_from_results
    from .config import TranslatorConfig
    from .translator import Translator

    model.eval()
    tr = Translator(model, tokenizer, manifest, TranslatorConfig(num_threads=None, calibrated=False), str(out_dir))
    val_rows = val_rows[:200]  # enough for a temperature; keeps a time-capped training quick
    results = tr.translate_batch([ex.natural for ex in val_rows])
    return calibrate(points_from_results(results, [ex.formula for ex in val_rows], tr.config.beam_size == 1))


def _weights(model, average) -> dict:
    """A copy of the weights to keep: the averaged ones when training averages them."""
    return average.state_dict() if average else {k: v.detach().clone() for k, v in model.state_dict().items()}


def _scorer(model, tokenizer, codec, val, noised, max_new_tokens, average):
    """``() -> (exact match on the split, loss on its noised copy)``, of the averaged weights if any."""
    def score():
        with average.swapped_in() if average else contextlib.nullcontext():
            exact, _ = exact_and_loss(model, tokenizer, [r["input_ids"] for r in val], [r["labels"] for r in val],
                                      codec, max_new_tokens)
            _, loss = exact_and_loss(model, tokenizer, [r["input_ids"] for r in noised],
                                     [r["labels"] for r in noised], codec, max_new_tokens, decode=False)
        return exact, loss

    return score


def _init_record(path, init: Optional[Manifest]) -> Optional[dict]:
    """What a warm start started from (the manifest's ``training.init_from``; None for a fresh start)."""
    if init is None:
        return None
    return {"model": Path(path).name, "base_model": init.base_model, "data": dict(init.data),
            "steps": init.training.get("steps"), "init_from": init.training.get("init_from")}


def train(config: TrainConfig, callbacks: Sequence = ()) -> TrainResult:
    """Fine-tune a translator; raises ValueError on bad input, ModelLoadError on a bad base model.
    ``callbacks`` are extra ``TrainerCallback`` objects (e.g. for a benchmark's own monitoring)."""
    import torch
    from transformers import Trainer, TrainingArguments

    cfg = config.validate()
    domain = load_domain(cfg.domain)
    syntax = LabelType(cfg.labels).value
    examples = load_examples(cfg.train_file, domain)
    words = label_vocabulary(domain, syntax)
    if cfg.num_threads:
        torch.set_num_threads(cfg.num_threads)
    random.seed(cfg.seed)
    torch.manual_seed(cfg.seed)
    scheme, init, base_model = NUMBER_WORDS if cfg.normalize_numbers else "", None, cfg.base_model
    if cfg.init_from is not None:  # warm start: the saved model's weights, codec and input normalisation
        model, tokenizer, codec, init = load_warm_start(cfg.init_from, domain.name, syntax, words)
        scheme, base_model = init.input_normalization, init.base_model
    elif cfg.base_model == EMBEDDED:
        model, tokenizer, codec = build_embedded(words, cfg.encoder_layers, cfg.decoder_layers)
    else:
        model, tokenizer = load_seq2seq(cfg.base_model)
        codec = subword_codec(model, tokenizer, words)
    if base_model == EMBEDDED and cfg.freeze_embeddings:
        model.encoder.embeddings.word_embeddings.weight.requires_grad_(False)
    learning_rate = cfg.learning_rate * (cfg.warm_lr_scale if init else 1.0)

    train_rows, val_rows = split_validation(examples, cfg.validation_fraction, cfg.max_validation_rows, cfg.seed)
    encoded = _encode_rows(train_rows, tokenizer, codec, domain, syntax, scheme, cfg.max_source_tokens)
    val = _encode_rows(val_rows, tokenizer, codec, domain, syntax, scheme, cfg.max_source_tokens)
    max_label = max(len(codec.encode(domain.print(f, syntax))) for f in domain.formulas)
    budget = _budget(cfg, len(encoded), warm=init is not None)

    scratch = Path(cfg.out_dir) / "_trainer"
    bf16 = _use_bf16(cfg.bf16, model)
    args = TrainingArguments(
        output_dir=str(scratch), per_device_train_batch_size=cfg.batch_size,
        max_steps=budget.ceiling, learning_rate=learning_rate,
        warmup_steps=int(cfg.warmup_ratio * budget.ceiling), weight_decay=cfg.weight_decay,
        lr_scheduler_type="linear", label_smoothing_factor=cfg.label_smoothing, logging_steps=cfg.logging_steps, save_strategy="no",
        report_to=[], disable_tqdm=not cfg.progress, seed=cfg.seed, dataloader_num_workers=0,
        # no transformers length grouping: it emits each run of 50 batches long to short, a cyclic
        # curriculum (drone 77.9 against 86.6); cfg.length_buckets shuffles the batch order instead
        remove_unused_columns=False,
    )
    time_budget = _time_budget_callback(cfg.max_minutes)
    history, best = ValidationHistory(), {}
    average = WeightAverage(model, max(5.0, cfg.average_horizon * budget.ceiling)) if cfg.average_weights else None
    extra = ([average.callback()] if average else []) + list(callbacks)
    if val:
        noised = _encode_rows(noised_copies(val_rows, cfg.seed), tokenizer, codec, domain, syntax, scheme,
                              cfg.max_source_tokens)
        extra.append(make_callback(_scorer(model, tokenizer, codec, val, noised, max_label + 1, average), budget,
                                   cfg.patience, history, lambda step: best.update(state=_weights(model, average)),
                                   tolerance=1.0 / len(val),
                                   loss_tolerance=LOSS_TOLERANCE if cfg.loss_tiebreak else None))
    trainer_cls = _autocast_trainer(Trainer) if bf16 else Trainer
    if cfg.length_buckets:
        trainer_cls = bucketed_trainer(trainer_cls, [len(r["input_ids"]) for r in encoded], cfg.batch_size, cfg.seed)
    trainer = trainer_cls(model=model, args=args, train_dataset=encoded, data_collator=_Batches(
                              tokenizer.pad_token_id, cfg.token_dropout, cfg.seed,
                              model.prepare_decoder_input_ids_from_labels if cfg.label_smoothing else None),
                          callbacks=[time_budget] + extra)
    t0 = time.monotonic()
    out = trainer.train()
    seconds = time.monotonic() - t0
    if best or average:  # the best checkpoint, else (no validation) the final average
        model.load_state_dict(best["state"] if best else _weights(model, average))

    cfg.out_dir.mkdir(parents=True, exist_ok=True)
    model.generation_config.max_length = max_label + 1
    strip_local_paths(model.config)  # no machine paths in config.json
    trainer.save_model(str(cfg.out_dir))  # save_pretrained: safetensors + config + generation config
    main_process = trainer.is_world_process_zero()  # under torchrun/accelerate only rank 0 writes
    if main_process:
        tokenizer.save_pretrained(str(cfg.out_dir))
        shutil.rmtree(scratch, ignore_errors=True)
    losses = [h["loss"] for h in trainer.state.log_history if "loss" in h]
    if time_budget.hit:
        status = TrainStatus.TIME_BUDGET
    elif history.stopped_early:
        status = TrainStatus.EARLY_STOPPED
    else:
        status = TrainStatus.COMPLETED
    manifest = Manifest(
        domain=domain.name, labels=syntax, base_model=base_model, codec=codec.to_dict(),
        max_label_tokens=max_label, max_source_tokens=cfg.max_source_tokens, input_normalization=scheme,
        data={"file": Path(cfg.train_file).name, "sha256": file_sha256(cfg.train_file), "rows": len(examples),
              "train_rows": len(train_rows), "validation_rows": len(val_rows)},
        training={"status": status.value, "steps": trainer.state.global_step,
                  "best_step": history.best_step if val else trainer.state.global_step,
                  "budget": asdict(budget), "learning_rate": learning_rate,
                  "init_from": _init_record(cfg.init_from, init), "validation": history.to_dict() if val else None,
                  "epochs": round(float(trainer.state.epoch or 0.0), 3), "seconds": round(seconds, 1),
                  "first_loss": losses[0] if losses else None,
                  "final_loss": losses[-1] if losses else None, "mean_loss": out.training_loss,
                  "config": {k: str(v) for k, v in asdict(cfg).items()}},
    )
    if val_rows:
        manifest.calibration = _calibrate(model, tokenizer, manifest, cfg.out_dir, val_rows)
    if main_process:
        manifest.write(cfg.out_dir)
        write_model_card(cfg.out_dir, manifest)
        (cfg.out_dir / "training_args.bin").unlink(missing_ok=True)  # a pickle; nothing reads it
    return TrainResult(status, cfg.out_dir, trainer.state.global_step, float(trainer.state.epoch or 0.0),
                       seconds, manifest.training["final_loss"], len(examples), manifest)

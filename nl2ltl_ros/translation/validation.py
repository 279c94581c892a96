"""Training sets its own budget: a validation split carved from the training corpus,
exact match on it during training, the best checkpoint kept, early stopping.

Why: how many steps a corpus needs depends on its size and on how varied it is
(pick's 55 rows overfit after ~120 steps, drone's 5,900 want ~500), and a
per-corpus table in a benchmark script is something a user does not have.
So :func:`split_validation` holds out a small part of the training file
itself, stratified by formula (every formula keeps training rows, and a
formula's share of the validation rows is its share of the corpus); nothing
else, in particular no golden data, is ever read.  :func:`auto_budget`
derives the step floor, ceiling and evaluation interval from the corpus size,
and :class:`ValidationCallback` scores the model every ``eval_every`` steps
and stops when ``patience`` evaluations in a row have not improved on the best.
"""

from __future__ import annotations

import math
import random
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Sequence


def split_validation(examples: Sequence, fraction: float, max_rows: int, seed: int) -> tuple[list, list]:
    """(train, validation): about ``fraction`` of each formula's rows (at most ``max_rows`` in all)
    held out; a formula with a single row keeps it for training."""
    by_formula: dict = defaultdict(list)
    for ex in examples:
        by_formula[ex.formula].append(ex)
    rng = random.Random(seed)
    n_val = min(max_rows, int(round(fraction * len(examples))))
    eligible = [f for f, rows in by_formula.items() if len(rows) >= 2]
    if n_val < 1 or not eligible:
        return list(examples), []
    # largest remainder apportionment: each formula's quota is its share of the eligible rows
    total = sum(len(by_formula[f]) for f in eligible)
    quota = {f: n_val * len(by_formula[f]) / total for f in eligible}
    take = {f: min(int(q), len(by_formula[f]) - 1) for f, q in quota.items()}
    order = sorted(eligible, key=lambda f: (-(quota[f] - int(quota[f])), rng.random()))
    for f in order:
        if sum(take.values()) >= n_val:
            break
        if take[f] < len(by_formula[f]) - 1:
            take[f] += 1
    held = set()
    for f in eligible:
        rows = list(by_formula[f])
        rng.shuffle(rows)
        held.update(id(r) for r in rows[: take[f]])
    train = [ex for ex in examples if id(ex) not in held]
    val = [ex for ex in examples if id(ex) in held]
    return train, val


@dataclass(frozen=True)
class Budget:
    floor: int        # no early stop before this many steps
    ceiling: int      # the most steps; the learning-rate schedule decays to zero here
    eval_every: int   # steps between validation scores


def auto_budget(n_train: int, batch_size: int, *, min_steps: int = 150, max_steps: int = 1200) -> Budget:
    """Steps from corpus size.  Small corpora need many passes and large ones few: the ceiling
    grows with the fourth root of the number of batches per epoch, 130·b^¼ clamped to
    [min_steps, max_steps] (75 passes over a 50-row corpus, 2.7 over a 5,500-row one).  Fitted to
    the step counts that Table I's hand-tuned runs found best (pick ~120, cleanup ~285, drone
    ~460); drone at 857 steps scored 84.6 against 86.6 at 463."""
    per_epoch = max(1, math.ceil(n_train / batch_size))
    ceiling = int(min(max_steps, max(min_steps, round(130 * per_epoch ** 0.25))))
    return Budget(floor=max(1, ceiling // 3), ceiling=ceiling, eval_every=max(5, ceiling // 20))


@dataclass
class ValidationHistory:
    """What the validation callback saw: (step, exact, loss) per evaluation, and the best step."""

    points: list = field(default_factory=list)
    best_step: int = 0
    best_exact: float = -1.0
    best_loss: float = math.inf
    stopped_early: bool = False

    def to_dict(self) -> dict:
        return {"best_step": self.best_step, "best_exact": self.best_exact, "best_loss": self.best_loss,
                "stopped_early": self.stopped_early,
                "points": [{"step": s, "exact": round(e, 4), "loss": round(l, 4)} for s, e, l in self.points]}


def better(exact: float, loss: float, best_exact: float, best_loss: float, tolerance: float = 0.0,
           max_exact: float = -1.0) -> bool:
    """Higher exact match wins.  Within ``tolerance`` (one validation row) of the highest exact match
    seen, a validation loss 2% lower wins: once a synthetic split is (nearly) all right, exact match
    no longer tells checkpoints apart, and the loss still falls while the model generalises."""
    if exact > best_exact + tolerance + 1e-9:
        return True
    return exact >= max(best_exact, max_exact) - tolerance - 1e-9 and loss < 0.98 * best_loss


def make_callback(scorer, budget: Budget, patience: int, history: ValidationHistory, on_best,
                  tolerance: float = 0.0):
    """A ``TrainerCallback`` that calls ``scorer() -> (exact, loss)`` every ``budget.eval_every``
    steps, ``on_best(step)`` on each new best, and stops training after ``patience`` evaluations
    without one (never before ``budget.floor``)."""
    from transformers import TrainerCallback

    class ValidationCallback(TrainerCallback):
        def __init__(self):
            self.since_best = 0

        def on_step_end(self, args, state, control, **kw):
            step = state.global_step
            if step % budget.eval_every and step < state.max_steps:
                return control
            exact, loss = scorer()
            top = max([e for _, e, _ in history.points], default=-1.0)
            history.points.append((step, exact, loss))
            if better(exact, loss, history.best_exact, history.best_loss, tolerance, top):
                history.best_step, history.best_exact, history.best_loss = step, exact, loss
                self.since_best = 0
                on_best(step)
            else:
                self.since_best += 1
            if step >= budget.floor and self.since_best >= patience:
                history.stopped_early = control.should_training_stop = True
            return control

    return ValidationCallback()


def exact_and_loss(model, tokenizer, sources: list[list[int]], labels: list[list[int]], codec,
                   max_new_tokens: int, batch_size: int = 64) -> tuple[float, float]:
    """Greedy exact match (unconstrained, token for token) and mean token loss on encoded rows."""
    import torch

    was_training = model.training
    model.eval()
    try:
        lean = None
        from .lean_bert import LeanBert2Bert

        if LeanBert2Bert.supports(model):
            lean = LeanBert2Bert(model)
        order = sorted(range(len(sources)), key=lambda i: len(sources[i]))
        hits, loss_sum, tokens = 0, 0.0, 0
        for lo in range(0, len(order), batch_size):
            idx = order[lo : lo + batch_size]
            width = max(len(sources[i]) for i in idx)
            ids = torch.tensor([sources[i] + [tokenizer.pad_token_id] * (width - len(sources[i])) for i in idx])
            mask = torch.tensor([[1] * len(sources[i]) + [0] * (width - len(sources[i])) for i in idx])
            lab_w = max(len(labels[i]) for i in idx)
            lab = torch.tensor([labels[i] + [-100] * (lab_w - len(labels[i])) for i in idx])
            with torch.inference_mode():
                out = model(input_ids=ids, attention_mask=mask, labels=lab)
                n_tok = int((lab != -100).sum())
                loss_sum += float(out.loss) * n_tok
                tokens += n_tok
                guesses = _greedy(model, lean, ids, mask, codec, max_new_tokens)
            hits += sum(g == labels[i] for g, i in zip(guesses, idx))
        return hits / max(1, len(sources)), loss_sum / max(1, tokens)
    finally:
        model.train(was_training)


def _greedy(model, lean, ids, mask, codec, max_new_tokens: int) -> list[list[int]]:
    """Greedy token ids up to and including EOS, per row."""
    import torch

    if lean is not None:
        from .batch_decoding import greedy_ids

        return greedy_ids(lean, ids, mask, codec, max_new_tokens)
    out = model.generate(input_ids=ids, attention_mask=mask, max_length=max_new_tokens + 1, num_beams=1,
                         do_sample=False, decoder_start_token_id=codec.start_id, eos_token_id=codec.eos_id,
                         pad_token_id=codec.pad_id)
    rows = []
    for seq in out[:, 1:].tolist():
        cut = seq.index(codec.eos_id) + 1 if codec.eos_id in seq else len(seq)
        rows.append(seq[:cut])
    return rows

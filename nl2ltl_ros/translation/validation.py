"""Training sets its own budget: a validation split carved from the training corpus,
scored during training, the best checkpoint kept, early stopping.

Why: how many steps a corpus needs depends on its size and on how varied it is
(pick's 150 rows overfit after ~100 steps, drone's 5,900 want ~500), and a
per-corpus table in a benchmark script is something a user does not have.
So :func:`split_validation` holds out a small part of the training file
itself, stratified by formula (every formula keeps training rows, and a
formula's share of the validation rows is its share of the corpus); nothing
else, in particular no golden data, is ever read.  :func:`auto_budget`
derives the step floor, ceiling and evaluation interval from the corpus size,
and :class:`ValidationCallback` scores the model every ``eval_every`` steps
and stops when ``patience`` evaluations in a row have not improved on the best.

The split is the synthesis' own phrasing, so it is ~100% right after a third
of the budget and its exact match cannot choose among later checkpoints.
:func:`noised_copies` gives the same rows with words dropped, swapped and
misspelt: human commands differ from synthetic ones in just these ways and the
model's loss on them does not saturate.  With ``TrainConfig.loss_tiebreak``
that loss decides among the checkpoints at the top exact match; by default it
is only recorded and the latest such checkpoint is kept (the learning rate has
decayed furthest there, and the weight average has seen most of the run).
Measured: on pick's 16-row split the noised loss moved by ±10% between
neighbouring evaluations, and at seed 1 its minimum fell in a dip of
golden-dev accuracy (kept step 90 of 194: 76.4 exact; the latest: 81.2).
"""

from __future__ import annotations

import math
import random
from collections import defaultdict
from dataclasses import dataclass, field, replace
from typing import Optional, Sequence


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


NOISE_DROP, NOISE_SWAP, NOISE_TYPO = 0.15, 0.5, 0.1  # per word, per row, per word (of 4+ letters)
MIN_NOISED_ROWS = 100  # small splits are noised several times over, for a steadier loss


def noised_copies(examples: Sequence, seed: int, min_rows: int = MIN_NOISED_ROWS, max_copies: int = 8) -> list:
    """The validation rows again, their commands perturbed (each word dropped with p=0.15, one pair
    of neighbours swapped with p=0.5, letters transposed in a word with p=0.1), same labels;
    ``ceil(min_rows / n)`` copies of each row (at most ``max_copies``), deterministic under ``seed``."""
    if not examples:
        return []
    rng = random.Random(seed)
    copies = min(max_copies, max(1, math.ceil(min_rows / len(examples))))
    return [replace(ex, natural=_noised(ex.natural, rng)) for ex in examples for _ in range(copies)]


def _noised(text: str, rng: random.Random) -> str:
    words = [w for w in text.split() if rng.random() >= NOISE_DROP] or text.split()
    if len(words) > 2 and rng.random() < NOISE_SWAP:
        i = rng.randrange(len(words) - 1)
        words[i], words[i + 1] = words[i + 1], words[i]
    for i, w in enumerate(words):
        if len(w) > 3 and rng.random() < NOISE_TYPO:
            j = rng.randrange(len(w) - 1)
            words[i] = w[:j] + w[j + 1] + w[j] + w[j + 2:]
    return " ".join(words)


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


LOSS_TOLERANCE = 0.05  # a later checkpoint within 5% of the lowest noised loss wins


def better(exact: float, loss: float, best_exact: float, min_loss: float, tolerance: float = 0.0,
           max_exact: float = -1.0, loss_tolerance: Optional[float] = LOSS_TOLERANCE) -> bool:
    """Is a later checkpoint better?  Higher exact match wins.  Within ``tolerance`` (one validation
    row) of the highest exact match seen, the loss on the noised copy decides: a checkpoint within
    ``loss_tolerance`` of the lowest such loss wins, so on a plateau the latest checkpoint (the
    furthest along the decaying learning rate) is kept and training goes on; only a loss that has
    risen (overfitting to the synthetic wording) counts against it.  Drone stopped on a 2% rule at
    step 345 of 476, on a plateau, and lost 6.7 points on golden-dev against the full schedule.
    ``loss_tolerance`` None: the loss is not consulted, the latest checkpoint at the top exact wins."""
    if exact > best_exact + tolerance + 1e-9:
        return True
    top = exact >= max(best_exact, max_exact) - tolerance - 1e-9
    return top and (loss_tolerance is None or loss <= (1.0 + loss_tolerance) * min_loss)


def make_callback(scorer, budget: Budget, patience: int, history: ValidationHistory, on_best,
                  tolerance: float = 0.0, loss_tolerance: Optional[float] = LOSS_TOLERANCE):
    """A ``TrainerCallback`` that calls ``scorer() -> (exact, noised loss)`` every ``budget.eval_every``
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
            # selection starts at the floor: before it the learning rate is near its peak and a low
            # noised loss means an unsure model, not a general one (pick's lowest was at step 18 of
            # 194, and that checkpoint scored 73.6% on golden-dev)
            first_after_floor = step >= budget.floor and all(s < budget.floor for s, _, _ in history.points)
            top = max([e for _, e, _ in history.points] + [exact])
            lowest = min([l for s, e, l in history.points if e >= top - tolerance - 1e-9 and s >= budget.floor]
                         + [loss])
            history.points.append((step, exact, loss))
            if first_after_floor or better(exact, loss, history.best_exact, lowest, tolerance, top, loss_tolerance):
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
                   max_new_tokens: int, batch_size: int = 64, decode: bool = True) -> tuple[float, float]:
    """Greedy exact match (unconstrained, token for token; 0.0 without ``decode``) and mean token
    loss on encoded rows."""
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
                if decode:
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

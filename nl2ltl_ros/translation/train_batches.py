"""Training batches of similar length, in random order: fewer padding tokens per step.

Why: with random batches, drone's commands (5-35 tokens) fill only ~60% of a
padded batch, so ~40% of the encoder's work is on padding.  Sorting commands by
length inside pools of 16 batches and cutting the pools into batches fills
~94%.  The batch *order* is then shuffled (transformers' own length grouping
emits each pool long to short, a cyclic curriculum).  Every epoch is a new
permutation, deterministic under the seed.

Off by default (``TrainConfig.length_buckets``): the one drone run with it
(our corpus; it also stopped early, at step 345 of 476) scored 76.0% exact on
golden-dev against 82.7% without, and transformers' grouping had scored 77.9%.
A likely cause: in drone a command's length follows its formula's shape, so a
batch of one length is a batch of few shapes.
"""

from __future__ import annotations

import random
from typing import Iterator, Sequence

POOL_BATCHES = 16  # batches per sorting pool: larger pools pad less but make batches less mixed


class LengthBuckets:
    """A ``torch`` sampler over ``len(lengths)`` rows whose consecutive runs of ``batch_size``
    indices are batches of similar length; only the last batch of an epoch may be short."""

    def __init__(self, lengths: Sequence[int], batch_size: int, seed: int, pool_batches: int = POOL_BATCHES):
        self.lengths, self.batch_size, self.seed = list(lengths), batch_size, seed
        self.pool = batch_size * pool_batches
        self.epoch = 0

    def __len__(self) -> int:
        return len(self.lengths)

    def set_epoch(self, epoch: int) -> None:
        self.epoch = epoch

    def batches(self) -> list[list[int]]:
        """This epoch's batches (and the next call's are the next epoch's)."""
        rng = random.Random(self.seed * 1_000_003 + self.epoch)
        self.epoch += 1
        order = list(range(len(self.lengths)))
        rng.shuffle(order)
        out = []
        for lo in range(0, len(order), self.pool):
            pool = sorted(order[lo : lo + self.pool], key=lambda i: self.lengths[i])
            out += [pool[i : i + self.batch_size] for i in range(0, len(pool), self.batch_size)]
        full = [b for b in out if len(b) == self.batch_size]
        rng.shuffle(full)
        return full + [b for b in out if len(b) < self.batch_size]  # a short batch last keeps the runs aligned

    def __iter__(self) -> Iterator[int]:
        return iter([i for b in self.batches() for i in b])


def bucketed_trainer(base, lengths: Sequence[int], batch_size: int, seed: int):
    """A ``Trainer`` subclass whose training sampler is :class:`LengthBuckets` over ``lengths``."""

    class BucketedTrainer(base):
        def _get_train_sampler(self, *a, **kw):
            return LengthBuckets(lengths, batch_size, seed)

    return BucketedTrainer

"""Configuration of the translator: one dataclass per component.

``TrainConfig`` drives :func:`nl2ltl_ros.translation.train`; ``TranslatorConfig``
drives :class:`nl2ltl_ros.translation.Translator`.  CLI flags and ROS parameters
fill these; ``validate`` turns bad values into a ``ValueError`` with a message
that names the field, so every entry point reports the same error.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from ..config_meta import documented, meta
from ..config_meta import problems as range_problems


class LabelType(str, enum.Enum):
    """What the decoder is trained to write (paper §IV-B)."""

    RAW = "raw"              # the dataset's own LTL syntax
    CANONICAL = "canonical"  # the English-like canonical form


class DecodingMode(str, enum.Enum):
    """How generation is constrained (paper §IV-B3 and the ablation)."""

    TRIE = "trie"        # only the domain's enumerated formulas
    GRAMMAR = "grammar"  # any well-formed formula over the domain's APs
    NONE = "none"        # unconstrained


EMBEDDED = "embedded"


@dataclass
class TrainConfig:
    domain: str
    train_file: Path
    out_dir: Path
    base_model: str = EMBEDDED          # "embedded", a local folder, or a hub id
    labels: str = LabelType.RAW.value
    # The budget: by default (both None) a step ceiling derived from the corpus size
    # (validation.auto_budget); max_steps wins over epochs when both are set.
    max_steps: Optional[int] = None
    epochs: Optional[float] = None
    # Held out of the training corpus itself, stratified by formula: exact match on it
    # picks the best checkpoint and stops training when it stops improving.  0 turns
    # validation off (train the whole budget, keep the last weights).
    validation_fraction: float = 0.1
    max_validation_rows: int = 200
    patience: int = 4                   # evaluations without a new best before stopping
    # Off by default: on pick's 16-row split (100% exact from step 54-99 of 194) the noised loss picked
    # a checkpoint in a golden-dev dip at one seed in three (76.4 against 81.2 for the latest); off:
    # pick 88.2 / 81.2 / 83.3 at seeds 0 / 1 / 2 against 88.9 / 76.4 / 83.3 (benchmarks/results/translator/seeds/)
    loss_tiebreak: bool = field(default=False, metadata=meta(
        "Among checkpoints within one validation row of the best exact match, keep the one whose loss on "
        "the noised validation copy is lowest (within 5%); off: the latest such checkpoint"))
    # bfloat16 autocast for training matmuls: 1.3-2.6x faster steps measured on a CPU with AMX
    # (None = on where the hardware has fast bf16).  Off by default: Table I's figures are
    # float32.  Saved weights and inference stay float32 either way.
    bf16: Optional[bool] = False
    max_minutes: Optional[float] = None  # wall-clock budget; training stops cleanly when spent
    seed: int = 0
    batch_size: int = 32
    learning_rate: float = 1.5e-4  # what every Table I model used
    warmup_ratio: float = 0.05
    weight_decay: float = 0.01
    max_source_tokens: int = 64
    # Embedded model shape: the decoder is shallow because on a 2-core CPU
    # the decoder runs once per output token while the encoder runs once.
    encoder_layers: int = 6
    decoder_layers: int = 2
    # Embedded model: keep MiniLM's input word embeddings fixed.  Golden
    # commands use words the synthetic corpus never shows; updating only the
    # seen words' vectors would move them away from the unseen ones.  It also
    # skips a dense 30k x 384 gradient and optimizer update per step.
    freeze_embeddings: bool = True
    # spelled-out cardinals → digits in the input (see text_normalization.py)
    normalize_numbers: bool = True
    # batches of similar length in random order (train_batches.py): fewer padding tokens per step, but
    # off by default: the one drone run with them scored 76.0 on golden-dev against 82.7 without
    length_buckets: bool = False
    # score, keep and save an exponential moving average of the weights (train_average.py)
    average_weights: bool = True
    average_horizon: float = field(default=0.2, metadata=meta(
        "Time constant of the weight average as a share of the step ceiling", 0.01, 1.0))
    # Regularisers against fitting the synthetic corpus' exact wording (measured in
    # benchmarks/results/translator/seeds/).
    label_smoothing: float = field(default=0.0, metadata=meta(
        "Label smoothing of the training loss (0: plain cross-entropy)", 0.0, 0.5))
    token_dropout: float = field(default=0.0, metadata=meta(
        "Probability that a training command's input token is left out of a batch (0: off)", 0.0, 0.5))
    logging_steps: int = 25
    progress: bool = True
    # torch intra-op threads; None keeps torch's default.  On a CPU shared with
    # other jobs, 1 is several times faster than 2 (OpenMP threads that wait
    # on each other at every barrier lose most of their time slices).
    num_threads: Optional[int] = None
    # Warm start: go on training a model folder saved by ``train`` (its weights, tokenizer, label codec
    # and input normalisation) instead of base_model, e.g. a synthetic-only model on a small labelled set.
    init_from: Optional[Path] = field(default=None, metadata=meta(
        "Warm start: a model folder saved by train to go on training (same domain and label type); "
        "replaces --base-model, its label vocabulary and input normalisation are kept"))
    # The model is already near a good solution: the automatic step ceiling and the learning rate are
    # scaled by these (not an explicit max_steps/epochs).  See training._budget for the measurement.
    warm_steps_scale: float = field(default=0.5, metadata=meta(
        "Warm start: the automatic step ceiling as a share of a fresh start's", 0.05, 1.0))
    warm_lr_scale: float = field(default=0.5, metadata=meta(
        "Warm start: the learning rate as a share of learning_rate", 0.01, 1.0))

    def validate(self) -> "TrainConfig":
        self.train_file, self.out_dir = Path(self.train_file), Path(self.out_dir)
        LabelType(self.labels)  # raises ValueError naming the bad value
        if not self.domain:
            raise ValueError("domain must be given")
        if not self.train_file.is_file():
            raise ValueError(f"training file not found: {self.train_file}")
        if self.max_steps is not None and self.max_steps < 1:
            raise ValueError("max_steps must be >= 1")
        if self.epochs is not None and self.epochs <= 0:
            raise ValueError("epochs must be > 0")
        if not 0.0 <= self.validation_fraction < 0.5 or self.max_validation_rows < 1 or self.patience < 1:
            raise ValueError("validation_fraction must be in [0, 0.5), max_validation_rows and patience >= 1")
        if self.max_minutes is not None and self.max_minutes <= 0:
            raise ValueError("max_minutes must be > 0")
        if self.batch_size < 1 or self.learning_rate <= 0:
            raise ValueError("batch_size must be >= 1 and learning_rate > 0")
        if not 1 <= self.encoder_layers <= 6 or not 1 <= self.decoder_layers <= 6:
            raise ValueError("encoder_layers and decoder_layers must be between 1 and 6 (MiniLM-L6)")
        if self.init_from is not None:
            self.init_from = Path(self.init_from)
        for problem in range_problems(self, documented(TrainConfig)):  # the fields declared with a range
            raise ValueError(problem)
        return self


@dataclass
class TranslatorConfig:
    decoding: str = field(default=DecodingMode.TRIE.value, metadata=meta(
        "Decoding: trie (only the domain's formulas), grammar (any well-formed formula over its APs), "
        "none (unconstrained)", choices=[m.value for m in DecodingMode], read_only=True))
    beam_size: int = field(default=5, metadata=meta("Beam width of the decoder", 1, 64, read_only=True))
    top_k: int = field(default=5, metadata=meta("Candidates reported with each answer (for clarification)", 1, 50,
                                                read_only=True))
    # Below this confidence the result is CLARIFY: the robot should ask
    # rather than act on a guess.
    confidence_threshold: float = field(default=0.5, metadata=meta(
        "Below this confidence the answer is status clarify", 0.0, 1.0, read_only=True))
    # An answer whose formula lacks what the command's words ask for (repetition, a count, a
    # reaction, avoidance, an order; nl2ltl_ros/lifted/cues.py), or says what they do not, is
    # status clarify whatever its confidence: confidence is the model's belief in its reading,
    # and off its training language it can be sure and wrong.
    meaning_check: bool = field(default=True, metadata=meta(
        "Check each answer against the command's words; a disagreement makes it clarify", read_only=True))
    # The threshold as a risk: the lowest confidence whose accepted answers had at most this
    # error rate on the model's validation split (manifest ``calibration``); wins over
    # confidence_threshold when set.
    target_error_rate: Optional[float] = field(default=None, metadata=meta(
        "Set the clarify threshold from this target error rate (0 = off: use confidence_threshold)",
        0.0, 1.0, none_as=0.0, read_only=True))
    # Temper candidate scores by the temperature fitted at training time (manifest ``calibration``).
    calibrated: bool = field(default=True, metadata=meta(
        "Use the model's fitted confidence temperature (temperature scaling)", read_only=True))
    max_input_chars: int = field(default=2000, metadata=meta("Longest input the model reads", 1, 1_000_000,
                                                             read_only=True))
    max_source_tokens: int = field(default=64, metadata=meta("Input tokens kept by the tokenizer", 4, 512,
                                                             read_only=True))
    # 0 ranks beams by their plain log-probability, which is what the
    # confidence (probability mass) is computed from.
    length_penalty: float = field(default=0.0, metadata=meta(
        "Beam length penalty (0: plain log-probability)", -10.0, 10.0, read_only=True))
    # torch intra-op threads; None leaves torch's default.  1 by default: on a shared
    # 2-core CPU torch's 2 threads made one command 9x slower (1,274 ms against 137 ms).
    num_threads: Optional[int] = field(default=1, metadata=meta(
        "torch intra-op threads; 0 = torch's default", 0, 64, none_as=0, read_only=True))
    # commands per batched forward pass (translate_batch sorts them by length first)
    batch_size: int = field(default=32, metadata=meta("Commands per batched forward pass", 1, 4096, read_only=True))
    # The embedded architecture decodes with a lean forward pass and search instead of
    # ``generate`` (same beams and scores, about 1.6x faster); False forces ``generate``.
    lean_decoding: bool = field(default=True, metadata=meta(
        "The embedded model decodes without generate (same answers, faster)", read_only=True))
    # The lean path's arithmetic.  bfloat16: oneDNN matmuls on packed weights, 2-5x faster than
    # float32 on CPUs with AMX/AVX512-BF16; alone it turned 0-4 top answers per Table I model
    # (of 144-1,262), all near ties.  float16: float16 Linear weights (fbgemm), float32 arithmetic,
    # 1.6x faster than float32 for one command on an AVX2-only CPU, top answers as float32's.  int8
    # (lean_int8.py): int8 decoder Linear layers (fbgemm), float16-weight encoder, float32 elsewhere;
    # alone it turned 0-2 top answers per golden-dev set (of 144-1,262), best two within 0.7 nats.  auto:
    # bfloat16 where the CPU has fast bfloat16, else int8 where fbgemm's int8 linear works (else
    # float16 weights, else float32); with bfloat16 and int8 the near ties (the best two formulas
    # within recheck_margin nats) are decoded again in float32 at beams > 1.
    precision: str = field(default="auto", metadata=meta(
        "Lean decoding arithmetic: auto (bfloat16 where the CPU has fast bfloat16, else int8; their near ties "
        "rechecked in float32), float32, bfloat16, float16 (weights only, float32 arithmetic), int8 (int8 "
        "decoder weights and inputs, float16-weight encoder)",
        choices=["auto", "float32", "bfloat16", "float16", "int8"], read_only=True))
    # bfloat16 moved candidate scores by at most 0.27 nats on golden-dev (p99 0.1); 3-8% of commands
    # are this close and take the float32 answer.  int8: top-answer scores by at most 0.2 (p99 0.05),
    # 1-3% of commands rechecked
    recheck_margin: float = field(default=0.5, metadata=meta(
        "auto precision: answers whose best two formulas are within this many nats are decoded again in float32",
        0.0, 100.0, read_only=True))

    def validate(self) -> "TranslatorConfig":
        DecodingMode(self.decoding)
        if self.beam_size < 1 or self.top_k < 1:
            raise ValueError("beam_size and top_k must be >= 1")
        if not 0.0 <= self.confidence_threshold <= 1.0:
            raise ValueError("confidence_threshold must be in [0, 1]")
        if self.max_input_chars < 1 or self.max_source_tokens < 4:
            raise ValueError("max_input_chars must be >= 1 and max_source_tokens >= 4")
        if self.batch_size < 1 or (self.num_threads is not None and self.num_threads < 1):
            raise ValueError("batch_size must be >= 1 and num_threads >= 1 (or None)")
        for problem in range_problems(self):  # ranges from the fields' metadata
            raise ValueError(problem)
        return self

"""The translator: natural-language command → LTL formula with a confidence.

``Translator.load(model_dir, config)`` reads a folder written by
:func:`~.training.train` and decodes under the chosen constraint.
``translate`` never raises on bad text: it returns status ERROR with the
reason, so a ROS node can answer every request.  One lock serialises calls,
which is enough for one worker thread (and harmless with several).
"""

from __future__ import annotations

import itertools
import math
import threading
import time
from pathlib import Path
from typing import Optional, Sequence, Union

from ..domain import load_domain
from ..lifted.cues import disagreement, domain_words
from ..ltl.ast import ac_key
from ..ltl.errors import LTLSyntaxError
from ..ltl.spot_bridge import to_spot_string
from .base_models import check_model_dir, quiet_transformers
from .config import DecodingMode, TranslatorConfig
from .constraints import make_constraint
from .decoding import beam_lean, generate_beams, greedy_lean
from .results import ModelLoadError
from .label_codec import codec_from_dict
from .manifest import Manifest
from .results import Candidate, TranslationResult, TranslationStatus
from .data import normalize_command
from .text_hygiene import NotText, decode_bytes, repair
from .calibration import confidence as calibrated_confidence
from .calibration import temperature_of, threshold_for_error_rate

TextLike = Union[str, bytes]


_NO_HYPOTHESIS = -1.0e8  # beam scores at or below: an empty slot (the searches start them at -1e9)


class Translator:
    def __init__(self, model, tokenizer, manifest: Manifest, config: TranslatorConfig, name: str):
        self.model, self.tokenizer, self.manifest = model, tokenizer, manifest
        self.config = config.validate()
        self.name = name
        self.domain = load_domain(manifest.domain)
        self.syntax = manifest.labels
        self.codec = codec_from_dict(manifest.codec, tokenizer)
        self.constraint = make_constraint(self.config.decoding, self.domain, self.syntax, self.codec)
        grammar = DecodingMode(self.config.decoding) is not DecodingMode.TRIE
        # grammar/none outputs may be longer than any enumerated formula
        self.max_new_tokens = manifest.max_label_tokens * (2 if grammar else 1) + 1
        self._lean = self._recheck = None
        self.precision = "float32"  # what the lean path computes in ("float32" for generate)
        # the lean beam search reproduces generate's at length penalty 0 (the default) only
        if self.config.lean_decoding and (self.config.beam_size == 1 or self.config.length_penalty == 0):
            from .lean_bert import LeanBert2Bert, resolve_dtype

            if LeanBert2Bert.supports(model):
                c, dtype = self.config, resolve_dtype(self.config.precision)
                self._lean = LeanBert2Bert(model, dtype)
                self.precision = str(dtype).removeprefix("torch.")
                if c.precision == "auto" and self.precision in ("bfloat16", "int8") and c.beam_size > 1:
                    self._recheck = LeanBert2Bert(model)  # float32, for near ties (see translate_batch)
        self.rechecked = 0  # commands decoded again in float32 (auto precision), for the benchmarks
        self._lock = threading.Lock()
        self._reads: dict = {}  # beam token ids -> (key, text, formula, ltl), see _read
        self._meaning_ids: dict = {}  # ac_key of a formula -> its merge key in _candidates
        self._keys = itertools.count()
        cal = manifest.calibration or {}
        self.temperature = temperature_of(cal) if self.config.calibrated else 1.0
        self.threshold = self.config.confidence_threshold
        if self.config.target_error_rate and cal.get("risk_coverage"):
            self.threshold = threshold_for_error_rate(cal["risk_coverage"], self.config.target_error_rate)

    @classmethod
    def load(cls, model_dir: Union[str, Path], config: Optional[TranslatorConfig] = None,
             domain: Union[str, Path, None] = None, *, lifted_inner: bool = False) -> "Translator":
        """``domain`` is used by lifted models only (any domain name or YAML path), which
        load as a :class:`~.lifted_model.LiftedTranslator`; ``lifted_inner`` loads one's bare seq2seq."""
        config = (config or TranslatorConfig()).validate()
        p = Path(model_dir)
        check_model_dir(p)
        manifest = Manifest.read(p)
        if manifest.domain == "lifted" and not lifted_inner:
            from .lifted_model import LiftedTranslator

            return LiftedTranslator.load(p, config, domain)  # type: ignore[return-value]
        try:
            import torch
            from transformers import AutoModelForSeq2SeqLM, AutoTokenizer

            if config.num_threads:
                torch.set_num_threads(config.num_threads)
            with quiet_transformers():
                tokenizer = AutoTokenizer.from_pretrained(p, trust_remote_code=False)
                model = AutoModelForSeq2SeqLM.from_pretrained(p, use_safetensors=True, trust_remote_code=False)
            model.eval()
        except Exception as e:  # noqa: BLE001 - one clear error for every broken folder
            raise ModelLoadError(f"cannot load the model in {p}: {type(e).__name__}: {e}") from e
        try:
            return cls(model, tokenizer, manifest, config, str(p))
        except (KeyError, ValueError) as e:
            raise ModelLoadError(f"{p}: manifest does not match the domain: {e}") from e

    @property
    def decoding_path(self) -> str:
        """"lean" (the embedded architecture's own forward pass and search) or "generate"."""
        return "lean" if self._lean is not None else "generate"

    # --- input checks -----------------------------------------------------
    def _clean(self, text: TextLike) -> tuple[str, str]:
        """(text, error); error is empty when the text can be translated.  Damaged text
        (replacement characters, mojibake, cp1252 bytes) is repaired, see :mod:`.text_hygiene`."""
        if isinstance(text, (str, bytes, bytearray)) and len(text) > self.config.max_input_chars:
            shown = text[:200] if isinstance(text, str) else decode_bytes(bytes(text[:200]))
            return shown, f"input too long: {len(text)} characters (limit {self.config.max_input_chars})"
        try:
            fixed = repair(text)
        except NotText as e:
            shown = text if isinstance(text, str) else decode_bytes(bytes(text)) if isinstance(
                text, (bytes, bytearray)) else str(text)
            return shown[:200], str(e)
        if not fixed:
            return fixed, "input is empty"
        return fixed, ""

    # --- translation ------------------------------------------------------
    def translate(self, text: TextLike) -> TranslationResult:
        return self.translate_batch([text])[0]

    def translate_batch(self, texts: Sequence[TextLike], batch_size: Optional[int] = None) -> list[TranslationResult]:
        """One result per text, in order.  Commands are sorted by length and decoded
        ``batch_size`` at a time (little padding); each gets the answer it gets alone."""
        size = batch_size or self.config.batch_size
        cleaned = [self._clean(t) for t in texts]
        results: list[Optional[TranslationResult]] = [
            TranslationResult(TranslationStatus.ERROR, t, self.name, error=err) if err else None
            for t, err in cleaned
        ]
        inputs = {i: normalize_command(cleaned[i][0], self.manifest.input_normalization)
                  for i, r in enumerate(results) if r is None}
        todo = list(inputs)
        if len(todo) > 1:  # one command needs no order (and no second tokenization)
            ids = self.tokenizer([inputs[i] for i in todo], add_special_tokens=False)["input_ids"]
            length = {i: len(t) for i, t in zip(todo, ids)}
            todo.sort(key=length.__getitem__)
        first = {}  # a command that occurs again (after normalisation) is decoded once
        todo, repeats = [i for i in todo if first.setdefault(inputs[i], i) == i], todo
        beams: dict[int, list] = {}
        spent = dict.fromkeys(todo, 0.0)  # ms of decoding per command
        failed = self._decode_chunks(todo, inputs, size, self._lean, beams, spent)
        cands = {i: self._candidates(b) for i, b in beams.items()}
        if self._recheck is not None:
            # auto precision: the search ran in bfloat16 (or int8); a command whose two best formulas are within
            # recheck_margin nats is decoded again in float32 and takes that answer (bfloat16 moved
            # scores by up to 0.27 nats on golden-dev, so only near ties can turn)
            close = [i for i in todo if i in cands and self._near_tie(cands[i])]
            self._decode_chunks(close, inputs, size, self._recheck, beams, spent)  # a failure keeps bfloat16's
            cands.update((i, self._candidates(beams[i])) for i in close)
            self.rechecked += len(close)
        for i in repeats:
            j = first[inputs[i]]  # the command decoded for this text: itself or its first occurrence
            if j in failed:
                results[i] = TranslationResult(TranslationStatus.ERROR, cleaned[i][0], self.name,
                                               error=f"decoding failed: {failed[j]}")
            else:
                results[i] = self._result(cleaned[i][0], cands[j], spent[j])
        return results  # type: ignore[return-value]

    def _decode_chunks(self, todo: list[int], inputs: dict, size: int, lean, beams: dict, spent: dict) -> dict:
        """Decode ``todo`` ``size`` at a time into ``beams``; the error of each command that failed."""
        failed = {}
        for lo in range(0, len(todo), size):
            chunk = todo[lo : lo + size]
            t0 = time.perf_counter()
            try:
                with self._lock:
                    out = self._decode([inputs[i] for i in chunk], lean)
            except Exception as e:  # noqa: BLE001 - translate never raises
                failed.update(dict.fromkeys(chunk, f"{type(e).__name__}: {e}"))
                continue
            ms = (time.perf_counter() - t0) * 1000.0 / len(chunk)
            for i, b in zip(chunk, out):
                beams[i] = b
                spent[i] += ms
        return failed

    def _near_tie(self, cands: list[Candidate]) -> bool:
        return len(cands) > 1 and cands[0].score - cands[1].score < self.config.recheck_margin

    def _decode(self, inputs: list[str], lean=None) -> list:
        c = self.config
        lean = lean or self._lean
        common = dict(constraint=self.constraint, max_new_tokens=self.max_new_tokens,
                      max_source_tokens=c.max_source_tokens)
        if lean is not None and len(inputs) > 1:
            from .batch_decoding import beam_batch, greedy_batch  # imports torch: only when used

            if c.beam_size == 1:
                return greedy_batch(lean, self.tokenizer, self.codec, inputs, **common)
            return beam_batch(lean, self.tokenizer, self.codec, inputs, beam_size=c.beam_size, **common)
        if lean is not None:
            if c.beam_size == 1:
                return [greedy_lean(lean, self.tokenizer, self.codec, inputs[0], **common)]
            return [beam_lean(lean, self.tokenizer, self.codec, inputs[0], beam_size=c.beam_size, **common)]
        return generate_beams(self.model, self.tokenizer, self.codec, inputs, beam_size=c.beam_size,
                              length_penalty=c.length_penalty, **common)

    def _read(self, ids) -> tuple:
        """(key, text, formula or None, Spot string or None) of a beam's tokens; beams with equal
        keys are one formula up to the order of ``&`` / ``|`` operands (:func:`~..ltl.ast.ac_key`: an
        int per such class, hashed once; the text for non-formulas), so ``| R Y`` and ``| Y R`` pool
        their mass into one meaning's confidence.  Cached:
        the beams of a trie-constrained model are a few hundred formulas, and parsing, printing and
        hashing them cost more than the batched search itself."""
        seq = tuple(ids)
        hit = self._reads.get(seq)
        if hit is None:
            text = self.codec.decode(ids)
            try:
                f = self.domain.parse(text, self.syntax)
                meaning = ac_key(f)
                key = self._meaning_ids.get(meaning)
                if key is None:  # numbered on, never reused: a key cannot name two meanings
                    key = self._meaning_ids[meaning] = next(self._keys)
                hit = (key, text, f, to_spot_string(f))
            except (LTLSyntaxError, KeyError, ValueError):
                hit = (text, text, None, None)
            self._reads[seq] = hit
        return hit

    def _candidates(self, beams) -> list[Candidate]:
        if len(self._reads) >= 100_000:  # grammar/none decoding: unbounded outputs (cleared between calls)
            self._reads, self._meaning_ids = {}, {}
        merged: dict = {}
        ranked = sorted(beams, key=lambda b: -b[1])
        # slots no hypothesis reached keep the search's -1e9 start score (probability 0): not candidates
        for ids, score in [b for b in ranked if b[1] > _NO_HYPOTHESIS] or ranked[:1]:
            key, text, f, ltl = self._read(ids)
            if key in merged:  # two token paths to one formula: pool their mass
                c = merged[key]
                pooled = max(c.score, score) + math.log1p(math.exp(-abs(c.score - score)))
                merged[key] = Candidate(c.text, c.ltl, pooled, math.exp(pooled), c.formula)
            else:
                merged[key] = Candidate(text, ltl, score, math.exp(score), f)
        return sorted(merged.values(), key=lambda c: -c.score)

    def _result(self, natural: str, cands: list[Candidate], ms: float) -> TranslationResult:
        top = cands[0]
        # the winner's share of the beam's (tempered) probability mass; one beam: its own probability
        confidence = calibrated_confidence([c.score for c in cands], self.temperature, self.config.beam_size == 1)
        shown = cands[: self.config.top_k]
        if top.formula is None:
            return TranslationResult(TranslationStatus.ERROR, natural, self.name, confidence=confidence,
                                     candidates=shown, latency_ms=ms,
                                     error=f"the model's output is not a formula of domain {self.domain.name!r}: {top.text!r}")
        status = TranslationStatus.OK if confidence >= self.threshold else TranslationStatus.CLARIFY
        f = top.formula
        # a lifted model's inner answers are checked by LiftedTranslator, on the formula it grounds
        why = (disagreement(natural, f, domain_words(self.domain))
               if self.config.meaning_check and self.domain.name != "lifted" else None)
        if why:
            status = TranslationStatus.CLARIFY
        return TranslationResult(status, natural, self.name, formula=f, canonical=self.domain.print(f, "canonical"),
                                 raw=self.domain.print(f, "raw"), ltl=top.ltl, confidence=confidence,
                                 candidates=shown, latency_ms=ms, error=why or "")

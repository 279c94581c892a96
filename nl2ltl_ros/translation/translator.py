"""The translator: natural-language command → LTL formula with a confidence.

``Translator.load(model_dir, config)`` reads a folder written by
:func:`~.training.train` and decodes under the chosen constraint.
``translate`` never raises on bad text: it returns status ERROR with the
reason, so a ROS node can answer every request.  One lock serialises calls,
which is enough for one worker thread (and harmless with several).
"""

from __future__ import annotations

import math
import threading
import time
from pathlib import Path
from typing import Optional, Sequence, Union

from ..domain import load_domain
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

TextLike = Union[str, bytes]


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
        self._lean = None
        # the lean beam search reproduces generate's at length penalty 0 (the default) only
        if self.config.lean_decoding and (self.config.beam_size == 1 or self.config.length_penalty == 0):
            from .lean_bert import LeanBert2Bert

            if LeanBert2Bert.supports(model):
                self._lean = LeanBert2Bert(model)
        self._lock = threading.Lock()

    @classmethod
    def load(cls, model_dir: Union[str, Path], config: Optional[TranslatorConfig] = None) -> "Translator":
        config = (config or TranslatorConfig()).validate()
        p = Path(model_dir)
        check_model_dir(p)
        manifest = Manifest.read(p)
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
        """(text, error); error is empty when the text can be translated."""
        if isinstance(text, bytes):
            try:
                text = text.decode("utf-8")
            except UnicodeDecodeError as e:
                return text.decode("utf-8", errors="replace"), f"input is not valid UTF-8 ({e.reason} at byte {e.start})"
        if not isinstance(text, str):
            return str(text), f"input must be text, got {type(text).__name__}"
        if len(text) > self.config.max_input_chars:
            return text[:200], f"input too long: {len(text)} characters (limit {self.config.max_input_chars})"
        if not text.strip():
            return text, "input is empty"
        if "\ufffd" in text:
            return text, "input contains undecodable bytes (U+FFFD); send UTF-8 text"
        return " ".join(text.split()), ""

    # --- translation ------------------------------------------------------
    def translate(self, text: TextLike) -> TranslationResult:
        return self.translate_batch([text])[0]

    def translate_batch(self, texts: Sequence[TextLike], batch_size: int = 16) -> list[TranslationResult]:
        cleaned = [self._clean(t) for t in texts]
        results: list[Optional[TranslationResult]] = [
            TranslationResult(TranslationStatus.ERROR, t, self.name, error=err) if err else None
            for t, err in cleaned
        ]
        todo = [i for i, r in enumerate(results) if r is None]
        for lo in range(0, len(todo), batch_size):
            chunk = todo[lo : lo + batch_size]
            t0 = time.perf_counter()
            try:
                inputs = [normalize_command(cleaned[i][0], self.manifest.input_normalization) for i in chunk]
                with self._lock:
                    beams = self._decode(inputs)
            except Exception as e:  # noqa: BLE001 - translate never raises
                for i in chunk:
                    results[i] = TranslationResult(TranslationStatus.ERROR, cleaned[i][0], self.name,
                                                   error=f"decoding failed: {type(e).__name__}: {e}")
                continue
            ms = (time.perf_counter() - t0) * 1000.0 / len(chunk)
            for i, b in zip(chunk, beams):
                results[i] = self._result(cleaned[i][0], b, ms)
        return results  # type: ignore[return-value]

    def _decode(self, inputs: list[str]) -> list:
        if self._lean is not None:
            if self.config.beam_size == 1:
                return [greedy_lean(self._lean, self.tokenizer, self.codec, t, constraint=self.constraint,
                                    max_new_tokens=self.max_new_tokens,
                                    max_source_tokens=self.config.max_source_tokens) for t in inputs]
            return [beam_lean(self._lean, self.tokenizer, self.codec, t, constraint=self.constraint,
                              beam_size=self.config.beam_size, max_new_tokens=self.max_new_tokens,
                              max_source_tokens=self.config.max_source_tokens) for t in inputs]
        return generate_beams(self.model, self.tokenizer, self.codec, inputs, constraint=self.constraint,
                              beam_size=self.config.beam_size, max_new_tokens=self.max_new_tokens,
                              max_source_tokens=self.config.max_source_tokens,
                              length_penalty=self.config.length_penalty)

    def _candidates(self, beams) -> list[Candidate]:
        merged: dict = {}
        for ids, score in sorted(beams, key=lambda b: -b[1]):
            text = self.codec.decode(ids)
            try:
                f = self.domain.parse(text, self.syntax)
                key, ltl = f, to_spot_string(f)
            except (LTLSyntaxError, KeyError, ValueError):
                f, key, ltl = None, text, None
            if key in merged:  # two token paths to one formula: pool their mass
                c = merged[key]
                p = c.probability + math.exp(score)
                merged[key] = Candidate(c.text, c.ltl, math.log(p), p, c.formula)
            else:
                merged[key] = Candidate(text, ltl, score, math.exp(score), f)
        return sorted(merged.values(), key=lambda c: -c.score)

    def _result(self, natural: str, beams, ms: float) -> TranslationResult:
        cands = self._candidates(beams)
        top = cands[0]
        if self.config.beam_size > 1:
            confidence = top.probability / max(sum(c.probability for c in cands), 1e-300)
        else:
            confidence = top.probability  # one beam: its own probability is all we know
        shown = cands[: self.config.top_k]
        if top.formula is None:
            return TranslationResult(TranslationStatus.ERROR, natural, self.name, confidence=confidence,
                                     candidates=shown, latency_ms=ms,
                                     error=f"the model's output is not a formula of domain {self.domain.name!r}: {top.text!r}")
        status = TranslationStatus.OK if confidence >= self.config.confidence_threshold else TranslationStatus.CLARIFY
        f = top.formula
        return TranslationResult(status, natural, self.name, formula=f, canonical=self.domain.print(f, "canonical"),
                                 raw=self.domain.print(f, "raw"), ltl=top.ltl, confidence=confidence,
                                 candidates=shown, latency_ms=ms)

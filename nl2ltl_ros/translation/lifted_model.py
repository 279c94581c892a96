"""The lifted translator: one model for every domain, grounded offline.

Training (:func:`train_lifted`) synthesizes a lifted corpus from the named source
domains and the pattern library (:mod:`nl2ltl_ros.lifted.corpus`) and fine-tunes
the ordinary embedded model on it with the ordinary trainer; its labels are
formulas over placeholders (the built-in domain ``lifted``), so its manifest
says ``domain: lifted``.  That is how :meth:`Translator.load` recognises it.

Translation (:class:`LiftedTranslator`) for a target domain D given by name or
YAML path, never trained on: lift the command against D's referring expressions,
decode a lifted formula constrained to the patterns with exactly as many
placeholders as the command names things, and ground the placeholders.  An
ambiguous or unknown reference makes the answer ``clarify``, with one grounded
candidate per reading (unknown ones ranked by MiniLM sentence similarity, see
:mod:`.grounding_embed`) and the question in ``error``.
"""

from __future__ import annotations

import itertools
import json
import threading
from dataclasses import replace
from pathlib import Path
from typing import Optional, Sequence, Union

from ..domain import Domain, load_domain
from ..lifted.corpus import CATALOGUE_ROWS, synthesize_lifted
from ..lifted.cues import disagreement, domain_words
from ..lifted.grounding import GroundingError, LiftedCommand, ground, lift, lift_with_readings
from ..lifted.domain_patterns import allowed_lifted, refinements
from ..lifted.patterns import LIFTED_DOMAIN, MAX_REFERENCES, PLACEHOLDERS, lifted_domain
from ..ltl.spot_bridge import to_spot_string
from .config import TrainConfig, TranslatorConfig
from .config import DecodingMode
from .constraints import TokenConstraint, formula_trie, make_constraint
from .manifest import Manifest
from .results import Candidate, ModelLoadError, TranslationResult, TranslationStatus

LIFTED_INFO = "nl2ltl_lifted.json"
CORPUS_NAME = "lifted_corpus.jsonl"


def is_lifted(manifest: Manifest) -> bool:
    return manifest.domain == LIFTED_DOMAIN


def train_lifted(domains: Sequence[str], out_dir: Union[str, Path], *, seed: int = 0, per_pattern: int = 150,
                 per_sentence: int = 10, catalogue: int = CATALOGUE_ROWS, callbacks: Sequence = (), **train_options):
    """Synthesize the lifted corpus of ``domains`` and train on it; ``train_options`` are
    :class:`TrainConfig` fields (max_steps, max_minutes, num_threads, progress, …)."""
    from ..synthesis.pipeline import write_jsonl
    from .training import train

    if not domains:
        raise ValueError("a lifted model needs at least one source domain (--domains)")
    names = [load_domain(d).name for d in domains]  # DomainError for a bad name, before any work
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rows, report = synthesize_lifted(list(domains), seed=seed, per_pattern=per_pattern, per_sentence=per_sentence,
                                     catalogue=catalogue,
                                     progress=bool(train_options.get("progress", False)))
    corpus = write_jsonl(rows, out / CORPUS_NAME)
    cfg = TrainConfig(domain=LIFTED_DOMAIN, train_file=corpus, out_dir=out, seed=seed, **train_options)
    result = train(cfg, callbacks=callbacks)
    info = {"format_version": 1, "sources": names, "placeholders": list(PLACEHOLDERS),
            "max_references": MAX_REFERENCES, "corpus": report.__dict__}
    (out / LIFTED_INFO).write_text(json.dumps(info, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return result


class LiftedTranslator:
    """Same interface as :class:`~.translator.Translator` (translate, translate_batch, domain, name, config)."""

    def __init__(self, inner, domain: Domain, embedder=None, domain_structures: bool = True):
        """``domain_structures``: answer only with the target domain's own structures, lifted
        (see :mod:`nl2ltl_ros.lifted.domain_patterns`); False allows the whole pattern library."""
        self.inner, self.domain = inner, domain
        self.config: TranslatorConfig = inner.config
        self.manifest = inner.manifest
        self.name = inner.name
        self.syntax = "raw"  # answers are printed in the target domain's own syntax
        self.embedder = embedder
        self._constraints, self._implicit, self._library, self._allowed = {}, {}, {}, {}
        for k in range(1, MAX_REFERENCES + 1):
            self._library[k] = make_constraint(self.config.decoding, lifted_domain(k), inner.syntax, inner.codec)
            allowed = allowed_lifted(domain, k) if domain_structures else None
            if allowed is not None and allowed.from_domain and DecodingMode(self.config.decoding) is DecodingMode.TRIE:
                lifted_dom = lifted_domain()
                self._constraints[k] = TokenConstraint(
                    formula_trie(lifted_dom.print(f, inner.syntax) for f in allowed.formulas), inner.codec)
                self._implicit[k] = allowed.implicit
                self._allowed[k] = allowed.formulas
            else:
                self._constraints[k] = self._library[k]
        self._lock = threading.Lock()

    @classmethod
    def load(cls, model_dir: Union[str, Path], config: Optional[TranslatorConfig], domain: Union[str, Path, None],
             embedder="auto", domain_structures: bool = True) -> "LiftedTranslator":
        from .translator import Translator

        if not domain:
            raise ModelLoadError(f"{model_dir} is a lifted model: give the target domain (--domain NAME or a YAML path)")
        try:
            target = load_domain(domain)
        except ValueError as e:  # DomainError
            raise ModelLoadError(str(e)) from e
        inner = Translator.load(model_dir, config, lifted_inner=True)
        if embedder == "auto":
            from .grounding_embed import MiniLMEmbedder

            embedder = MiniLMEmbedder()
        return cls(inner, target, embedder, domain_structures)

    @property
    def decoding_path(self) -> str:
        return self.inner.decoding_path

    # --- translation ------------------------------------------------------
    def translate(self, text) -> TranslationResult:
        return self.translate_batch([text])[0]

    def translate_batch(self, texts: Sequence, batch_size: Optional[int] = None) -> list[TranslationResult]:
        results: list[Optional[TranslationResult]] = [None] * len(texts)
        lifted: dict[int, tuple[LiftedCommand, list[list[str]]]] = {}
        for i, t in enumerate(texts):
            text, err = self.inner._clean(t)
            if err:
                results[i] = TranslationResult(TranslationStatus.ERROR, text, self.name, error=err)
                continue
            cmd, readings = self._lift(text)
            if not 1 <= cmd.references <= MAX_REFERENCES:
                why = cmd.question() or (f"the command names nothing of domain {self.domain.name!r} "
                                         f"(known: {', '.join(self.domain.atom_names)})")
                results[i] = TranslationResult(TranslationStatus.ERROR, text, self.name, error=why)
                continue
            lifted[i] = (cmd, readings)
        by_k: dict[int, list[int]] = {}
        for i, (cmd, _) in lifted.items():
            by_k.setdefault(cmd.references, []).append(i)
        for k, idx in sorted(by_k.items()):
            lifted_texts = [lifted[i][0].text for i in idx]
            with self._lock:  # the constraint is the one piece of state that differs by k
                self.inner.constraint = self._constraints[k]
                inner_results = self.inner.translate_batch(lifted_texts, batch_size)
                if k in self._allowed:  # the model's own reading, then the domain's formula that says it
                    self.inner.constraint = self._library[k]
                    free = self.inner.translate_batch(lifted_texts, batch_size)
                    inner_results = [self._project(r, f, self._allowed[k]) for r, f in zip(inner_results, free)]
            for i, r in zip(idx, inner_results):
                results[i] = self._ground(texts[i] if isinstance(texts[i], str) else r.natural, r, *lifted[i])
        return results  # type: ignore[return-value]

    def _no_shape(self, reading) -> str:
        names = sorted({s.name for s in self.domain.structures})
        shown = ", ".join(names[:12]) + (f", and {len(names) - 12} more" if len(names) > 12 else "")
        return (f"none of the task shapes of domain {self.domain.name!r} says what the command asks "
                f"(read as {to_spot_string(reading)}); supported shapes: {shown}")

    def _project(self, constrained: TranslationResult, free: TranslationResult, allowed) -> TranslationResult:
        """The domain-constrained answer, led by the domain formula that refines the model's
        unconstrained best reading (equivalent, else implying it; see
        :func:`~nl2ltl_ros.lifted.domain_patterns.refinements`).  The trie alone makes the
        model spell the domain's convention token by token and can pick a formula that
        means something else; unconstrained, it says what it read."""
        best = next((c for c in free.candidates if c.formula is not None), None)
        if best is None or constrained.formula is None:
            return constrained
        ranked = {c.formula: c for c in constrained.candidates if c.formula is not None}
        pick = None
        for c in free.candidates:  # the model's likeliest reading the domain has, as written or equivalent
            if c.formula is None:
                continue
            if c.formula in allowed:
                pick = c.formula
            else:
                equal = refinements(c.formula, allowed, split=True, stronger=False)[0]
                pick = next((g for g in ranked if g in equal), equal[0] if equal else None)
            if pick is not None:
                break
        if pick is None:  # none: the domain's formula that says (or implies) the model's best reading
            equal, stronger = refinements(best.formula, allowed, split=True)
            implying = equal + stronger
            if not implying:  # no declared shape says what the model read: ask, never a guess as ok
                return replace(constrained, status=TranslationStatus.CLARIFY, error=self._no_shape(best.formula))
            pick = next((g for g in ranked if g in implying), implying[0])
        lead = ranked.get(pick) or Candidate(lifted_domain().print(pick, "raw"), None, best.score,
                                             best.probability, pick)
        rest = [c for c in constrained.candidates if c.formula != pick]
        return replace(constrained, formula=pick, candidates=[lead, *rest])

    def _lift(self, text: str) -> tuple[LiftedCommand, list[list[str]]]:
        """The lifted command, with every ambiguous/unknown mention given a placeholder too,
        and per placeholder its readings (APs; one for a grounded mention)."""
        cmd = lift(text, self.domain)
        if not cmd.problems:
            return cmd, [[cmd.mapping[p]] for p in PLACEHOLDERS[: cmd.references]]
        options = {}
        # an unknown place beside known ones ("through the door to the blue room") is left out of
        # the best guess; the question still names it.  Alone, it is read as its nearest APs.
        named = any(m.status != "unknown" for m in cmd.mentions)
        for m in cmd.problems:
            cands = list(m.candidates)
            if self.embedder is not None and m.status == "ambiguous":
                cands = [ap for ap, _ in self.embedder.nearest(m.text, self.domain, k=len(cands), among=set(cands))]
            elif m.status == "unknown":
                if named:
                    continue
                if self.embedder is not None:
                    cands = [ap for ap, _ in self.embedder.nearest(m.text, self.domain, k=3)]
            options[m.text] = cands or list(self.domain.atom_names[:3])
        lifted, readings = lift_with_readings(text, self.domain, options)
        # every problem stays in the question, with the candidates it was given or found
        problems = tuple(replace(m, candidates=tuple(options.get(m.text) or self._nearest(m))) for m in cmd.problems)
        return replace(lifted, problems=problems), readings

    def _nearest(self, m) -> tuple:
        if self.embedder is None or m.status != "unknown":
            return tuple(m.candidates)
        return tuple(ap for ap, _ in self.embedder.nearest(m.text, self.domain, k=3))

    def _ground(self, natural: str, r: TranslationResult, cmd: LiftedCommand,
                readings: list[list[str]]) -> TranslationResult:
        if r.formula is None:
            return TranslationResult(r.status, natural, self.name, confidence=r.confidence, latency_ms=r.latency_ms,
                                     error=r.error or "no lifted formula")
        ambiguous = any(len(x) > 1 for x in readings) or bool(cmd.problems)
        cands: list[Candidate] = []
        seen, origin = set(), {}
        lifted_cands = [c for c in r.candidates if c.formula is not None] or []
        for rank, c in enumerate(lifted_cands):
            # every reading of the best lifted formula first, then the other lifted formulas' first reading
            combos = itertools.product(*readings) if rank == 0 else [tuple(x[0] for x in readings)]
            for combo in itertools.islice(combos, self.config.top_k):
                mapping = dict(zip(PLACEHOLDERS, combo))
                mapping.update(self._implicit.get(len(readings), {}).get(c.formula, {}))  # fixed APs left unsaid
                try:
                    g = ground(c.formula, mapping, self.domain)
                except GroundingError:
                    continue
                if g in seen:
                    continue
                seen.add(g)
                origin[g] = c.formula
                cands.append(Candidate(self.domain.print(g, "raw"), to_spot_string(g), c.score, c.probability, g))
        if not cands:
            return TranslationResult(TranslationStatus.ERROR, natural, self.name, confidence=r.confidence,
                                     latency_ms=r.latency_ms, error="the lifted formula could not be grounded")
        # the domain's own formula set first (its fills: which APs go where), each group in beam order
        in_set = [c for c in cands if self.domain.contains(c.formula)]
        if in_set and not ambiguous:
            cands = in_set + [c for c in cands if c not in in_set]
        f = cands[0].formula
        status = TranslationStatus.CLARIFY if ambiguous else r.status
        question = cmd.question() if ambiguous else (r.error if r.status is TranslationStatus.CLARIFY else "")
        # checked on the lifted words and formula: a place's own words ("tower 2", "the stay
        # room") are placeholders there, never cues
        why = disagreement(cmd.text, origin[f], domain_words(self.domain)) if self.config.meaning_check else None
        if why:
            status, question = TranslationStatus.CLARIFY, "; ".join(x for x in (question, why) if x)
        return TranslationResult(status, natural, self.name, formula=f, canonical=self.domain.print(f, "canonical"),
                                 raw=self.domain.print(f, "raw"), ltl=cands[0].ltl, confidence=r.confidence,
                                 candidates=cands[: self.config.top_k], latency_ms=r.latency_ms, error=question)

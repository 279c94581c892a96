"""Formulas → structured English → paraphrases → gated rows (paper §IV-A).

For every formula of the domain: back-translate it (human templates where the
domain YAML has them, the rule-based translator elsewhere), ask the
paraphraser for ``per_sentence`` paraphrases of each back-translated sentence,
and pass every row through :class:`~.gates.QualityGates`.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections import Counter
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Iterable, Union

from ..domain import Domain
from ..ltl.ast import Formula
from ..ltl.spot_bridge import to_spot_string
from .backtranslate import BackTranslator
from .config import SynthesisConfig
from .gates import QualityGates
from .paraphrase import ParaphraseError, make_paraphraser
from .stats import corpus_stats
from .templates import check_templates, has_templates, template_sentences

ROW_KEYS = ("natural", "canonical", "formula", "raw", "ltl", "source")


@dataclass
class SynthesisReport:
    """What a synthesis run produced and what it refused."""

    domain: str
    paraphraser: str
    seed: int
    per_sentence: int
    rows: int = 0
    rows_by_source: dict[str, int] = field(default_factory=dict)
    formulas_total: int = 0
    formulas_covered: int = 0
    backtranslated_sentences: int = 0
    rejected: dict[str, int] = field(default_factory=dict)
    paraphrase_failures: int = 0
    failure_examples: list[str] = field(default_factory=list)
    distinct_ngrams: dict[str, int] = field(default_factory=dict)
    distinct_ratio: dict[str, float] = field(default_factory=dict)
    length_mean: float = 0.0

    def to_dict(self) -> dict:
        return asdict(self)

    def summary(self) -> str:
        rejected = ", ".join(f"{k} {v}" for k, v in sorted(self.rejected.items())) or "none"
        grams = " ".join(f"{n}-grams {self.distinct_ngrams[n]} ({self.distinct_ratio[n]:.3f})"
                         for n in sorted(self.distinct_ngrams))
        lines = [
            f"synthesis of {self.domain} with paraphraser {self.paraphraser} (seed {self.seed}, "
            f"{self.per_sentence} per sentence)",
            f"  rows written: {self.rows} ({', '.join(f'{k} {v}' for k, v in sorted(self.rows_by_source.items()))})",
            f"  formulas covered: {self.formulas_covered} / {self.formulas_total}",
            f"  distinct n-grams: {grams}; mean length {self.length_mean:.1f} words",
            f"  rejected by gates: {rejected}",
        ]
        if self.paraphrase_failures:
            lines.append(f"  paraphraser failures: {self.paraphrase_failures} sentences"
                         f" (first: {self.failure_examples[0]})")
        return "\n".join(lines)


class _RowMaker:
    def __init__(self, domain: Domain):
        self.domain = domain
        self._labels: dict[Formula, tuple[str, str, str]] = {}

    def __call__(self, text: str, f: Formula, source: str) -> dict:
        if f not in self._labels:
            self._labels[f] = (self.domain.print(f, "canonical"), self.domain.print(f, "raw"), to_spot_string(f))
        canonical, raw, ltl = self._labels[f]
        return {"natural": text, "canonical": canonical, "formula": canonical, "raw": raw, "ltl": ltl,
                "source": source}


def backtranslations(domain: Domain, f: Formula, mode: str = "auto") -> list[str]:
    """The structured-English sentences for ``f`` (one per human template, else one)."""
    if mode != "rules" and has_templates(domain, f):
        return template_sentences(domain, f)
    return [BackTranslator(domain)(f)]


def synthesize(domain: Domain, config: SynthesisConfig = SynthesisConfig(), *, progress: bool = True,
               formulas: Iterable[Formula] | None = None) -> tuple[list[dict], SynthesisReport]:
    """Rows for every formula of ``domain`` (or of ``formulas``) and a report."""
    check_templates(domain)
    paraphraser = make_paraphraser(domain, config)
    gates, make_row = QualityGates(domain), _RowMaker(domain)
    todo = list(domain.formulas if formulas is None else formulas)
    report = SynthesisReport(domain.name, config.paraphraser, config.seed, config.per_sentence,
                             formulas_total=len(todo))
    rows: list[dict] = []
    by_source: Counter = Counter()
    covered: set = set()

    def offer(row: dict, f: Formula) -> None:
        if gates.check(row) is None:
            rows.append(row)
            by_source[row["source"]] += 1
            covered.add(f)

    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(todo), desc=f"synthesize {domain.name}", unit="formula")
    for f in todo:
        for sentence in backtranslations(domain, f, config.backtranslation):
            report.backtranslated_sentences += 1
            if config.keep_backtranslation:
                offer(make_row(sentence, f, "backtranslation"), f)
            try:
                outputs = paraphraser.paraphrase(sentence, f, config.per_sentence)
            except ParaphraseError as e:
                report.paraphrase_failures += 1
                if len(report.failure_examples) < 5:
                    report.failure_examples.append(f"{sentence!r}: {e}")
                continue
            for p in outputs:
                offer(make_row(p.text, p.formula, f"paraphrase:{paraphraser.name}"), p.formula)
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()

    stats = corpus_stats([r["natural"] for r in rows])
    report.rows = len(rows)
    report.rows_by_source = dict(by_source)
    report.formulas_covered = len(covered & set(todo)) if formulas is not None else len(covered)
    report.rejected = dict(gates.rejected)
    report.distinct_ngrams = {str(k): v for k, v in stats.distinct.items()}
    report.distinct_ratio = {str(k): v for k, v in stats.distinct_ratio.items()}
    report.length_mean = stats.length_mean
    return rows, report


def write_jsonl(rows: Iterable[dict], path: Union[str, Path]) -> Path:
    """Write rows as JSON Lines, atomically (a reader never sees half a file)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        for row in rows:
            fh.write(json.dumps(row, ensure_ascii=False) + "\n")
    os.replace(tmp, path)
    return path


def read_jsonl(path: Union[str, Path]) -> list[dict]:
    with open(path, encoding="utf-8") as fh:
        return [json.loads(line) for line in fh if line.strip()]

"""Corpus statistics that need no model: n-gram diversity, length, vocabulary.

Used by the synthesis summary and by ``benchmarks/corpus_compare.py``.
Tokenisation is deliberately simple (lower case, words and punctuation), the
same for every corpus compared.
"""

from __future__ import annotations

import re
import statistics
from collections import Counter
from dataclasses import dataclass
from typing import Iterable, Sequence

_TOKEN = re.compile(r"[a-z0-9']+|[^\sa-z0-9']")


def tokens(text: str) -> list[str]:
    return _TOKEN.findall(text.lower())


def words(text: str) -> list[str]:
    return [t for t in tokens(text) if t[0].isalnum()]


def distinct_ngrams(texts: Iterable[str], n: int) -> tuple[int, int]:
    """(distinct n-grams, total n-grams) over word tokens."""
    seen, total = set(), 0
    for t in texts:
        w = words(t)
        grams = [tuple(w[i:i + n]) for i in range(len(w) - n + 1)]
        seen.update(grams)
        total += len(grams)
    return len(seen), total


@dataclass(frozen=True)
class CorpusStats:
    rows: int
    distinct_sentences: int
    distinct: dict[int, int]          # n → distinct n-grams
    distinct_ratio: dict[int, float]  # n → distinct / total ("distinct-n")
    length_mean: float
    length_stdev: float
    length_quartiles: tuple[float, float, float]
    vocabulary: int

    def to_dict(self) -> dict:
        return {
            "rows": self.rows, "distinct_sentences": self.distinct_sentences,
            "distinct_ngrams": {str(k): v for k, v in self.distinct.items()},
            "distinct_ratio": {str(k): round(v, 4) for k, v in self.distinct_ratio.items()},
            "length_mean": round(self.length_mean, 2), "length_stdev": round(self.length_stdev, 2),
            "length_quartiles": list(self.length_quartiles), "vocabulary": self.vocabulary,
        }


def corpus_stats(texts: Sequence[str], orders: Sequence[int] = (1, 2, 3, 4)) -> CorpusStats:
    lengths = [len(words(t)) for t in texts] or [0]
    distinct, ratio = {}, {}
    for n in orders:
        d, total = distinct_ngrams(texts, n)
        distinct[n], ratio[n] = d, (d / total if total else 0.0)
    q = statistics.quantiles(lengths, n=4) if len(lengths) >= 2 else [float(lengths[0])] * 3
    return CorpusStats(
        rows=len(texts), distinct_sentences=len({" ".join(words(t)) for t in texts}),
        distinct=distinct, distinct_ratio=ratio, length_mean=statistics.fmean(lengths),
        length_stdev=statistics.pstdev(lengths), length_quartiles=(q[0], q[1], q[2]),
        vocabulary=len({w for t in texts for w in words(t)}),
    )


def vocabulary_overlap(corpus: Sequence[str], reference: Sequence[str]) -> dict:
    """How much of ``reference``'s vocabulary the corpus has seen.

    ``type_coverage``: share of reference word types present in the corpus;
    ``token_coverage``: share of reference word occurrences whose type is;
    ``corpus_types_in_reference``: share of corpus types the reference uses.
    """
    cv = Counter(w for t in corpus for w in words(t))
    rv = Counter(w for t in reference for w in words(t))
    if not rv:
        raise ValueError("reference corpus has no words")
    covered = sum(c for w, c in rv.items() if w in cv)
    return {
        "type_coverage": round(sum(1 for w in rv if w in cv) / len(rv), 4),
        "token_coverage": round(covered / sum(rv.values()), 4),
        "corpus_types_in_reference": round(sum(1 for w in cv if w in rv) / max(1, len(cv)), 4),
    }

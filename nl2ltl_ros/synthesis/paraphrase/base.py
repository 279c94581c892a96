"""The one small interface every paraphraser implements."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from ...ltl.ast import Formula


@dataclass(frozen=True)
class Paraphrase:
    """One paraphrase and the formula it means.

    ``formula`` is normally the source's formula; a paraphraser that reorders
    a commutative operator in the text may label the row with the reordered
    (equivalent) formula so that mention order and label order agree.
    """

    text: str
    formula: Formula


class ParaphraseError(RuntimeError):
    """A paraphraser could not produce output for one sentence (counted, not fatal)."""


class Paraphraser(Protocol):
    #: the row ``source`` is ``paraphrase:<name>``
    name: str

    def paraphrase(self, source: str, formula: Formula, n: int) -> list[Paraphrase]:
        """Up to ``n`` distinct paraphrases of ``source`` (which means ``formula``)."""
        ...


class NoParaphraser:
    """``--paraphraser none``: back-translation only (the paper's "no augmentation")."""

    name = "none"

    def paraphrase(self, source: str, formula: Formula, n: int) -> list[Paraphrase]:
        return []

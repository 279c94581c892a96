"""Typed translation results, and the package's one error type."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Optional

from ..ltl.ast import Formula


class TranslationStatus(str, enum.Enum):
    OK = "ok"            # confident, well-formed formula
    CLARIFY = "clarify"  # a formula, but below the confidence threshold: ask the user
    ERROR = "error"      # no formula: bad input, or the output does not parse (see ``error``)


@dataclass(frozen=True)
class Candidate:
    text: str                 # the decoded label (raw or canonical, as the model was trained)
    ltl: Optional[str]        # Spot syntax, None when ``text`` does not parse
    score: float              # log-probability of the sequence
    probability: float        # exp(score)
    formula: Optional[Formula] = field(default=None, compare=False)

    def to_dict(self) -> dict:
        return {"text": self.text, "ltl": self.ltl, "score": self.score, "probability": self.probability}


@dataclass
class TranslationResult:
    status: TranslationStatus
    natural: str
    model: str
    formula: Optional[Formula] = None
    canonical: Optional[str] = None
    raw: Optional[str] = None
    ltl: Optional[str] = None
    confidence: float = 0.0
    candidates: list = field(default_factory=list)
    latency_ms: float = 0.0
    error: str = ""

    @property
    def ok(self) -> bool:
        return self.status is TranslationStatus.OK

    def to_dict(self) -> dict:
        return {
            "natural": self.natural, "status": self.status.value, "canonical": self.canonical,
            "raw": self.raw, "ltl": self.ltl, "confidence": self.confidence,
            "candidates": [c.to_dict() for c in self.candidates], "latency_ms": self.latency_ms,
            "error": self.error, "model": self.model,
        }


class ModelLoadError(RuntimeError):
    """A model folder, hub id or base model could not be loaded (the message says why)."""

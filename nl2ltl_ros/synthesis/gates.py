"""Quality gates: every row is checked before it is written.

A row passes when its text is a real sentence (non-empty, no unfilled ``{slot}``),
its labels parse in the domain's syntaxes and agree with each other, the formula
is one of the domain's formulas, and it is not an exact duplicate (same
white-space-normalised, case-folded text with the same label) of a row already
accepted.  Failures are counted by reason; they are never written.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from ..domain import Domain
from ..ltl.errors import LTLSyntaxError

REASONS = ("empty_text", "placeholder_left", "label_unparsable", "labels_disagree",
           "not_in_domain", "duplicate")


@dataclass
class QualityGates:
    domain: Domain
    rejected: Counter = field(default_factory=Counter)
    _seen: set = field(default_factory=set, repr=False)

    def check(self, row: dict) -> str | None:
        """The reason ``row`` fails, or None when it passes (and is then remembered)."""
        text = " ".join(str(row.get("natural", "")).split())
        if not text:
            return self._reject("empty_text")
        if "{" in text or "}" in text:
            return self._reject("placeholder_left")
        try:
            from_raw = self.domain.parse(row["raw"], "raw")
            from_canonical = self.domain.parse(row["canonical"], "canonical")
        except (LTLSyntaxError, KeyError, TypeError, ValueError):
            return self._reject("label_unparsable")
        if from_raw != from_canonical:
            return self._reject("labels_disagree")
        if from_raw not in self.domain.formula_set:
            return self._reject("not_in_domain")
        key = (text.lower(), from_raw)
        if key in self._seen:
            return self._reject("duplicate")
        self._seen.add(key)
        return None

    def _reject(self, reason: str) -> str:
        self.rejected[reason] += 1
        return reason

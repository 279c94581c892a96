"""Rule-based LTL → structured English, for any formula of the grammar (paper §IV-A).

Two renderings walk the AST together:

* ``task(f)`` — an imperative: what the robot must do ("go to the blue room ,
  and then go to the green room");
* ``state(f)`` — a declarative clause about the run ("you are not in the red
  room until you are on the second floor"), used where an operator needs a
  condition (``until``, ``implies``, nested temporal operators).

Idioms (:mod:`.frames`) are said the way people say them; everything else
falls back to the compositional rules, so every formula gets a sentence.  The
operator tables are keyed by :class:`~nl2ltl_ros.ltl.grammar.Op` and checked
against the grammar at import, so a new operator cannot be silently skipped.
"""

from __future__ import annotations

from typing import Callable

from ..domain import Domain
from ..ltl.ast import Atom, Binary, Constant, Formula, Unary
from ..ltl.grammar import OP_SPECS, Op
from .frames import match_frame
from .phrasebook import PHRASEBOOK
from .realise import Chooser, FirstChoice, Realiser


class BackTranslator:
    """Structured English for formulas of one domain."""

    def __init__(self, domain: Domain, chooser: Chooser | None = None):
        self.domain = domain
        self.choose = chooser or FirstChoice()
        self.words = Realiser(domain, self.choose)

    def __call__(self, f: Formula) -> str:
        self.domain.check_atoms(f)
        return " ".join(self.task(f).split())

    # --- helpers ------------------------------------------------------------
    def _where(self, name: str) -> str:
        np = self.words.np(name)
        return f"{self.words._prep(np)} {np}"

    def _idiom(self, f: Formula) -> str | None:
        frame = match_frame(f)
        if frame is None:
            return None
        return self.words.fill(self.choose.pick(PHRASEBOOK[frame.kind]), frame.roles)

    # --- imperative ---------------------------------------------------------
    def task(self, f: Formula) -> str:
        idiom = self._idiom(f)
        if idiom is not None:
            return idiom
        if isinstance(f, Atom):
            return f"be {self._where(f.name)}"
        if isinstance(f, Constant):
            return "do anything you like" if f.value else "do something impossible"
        if isinstance(f, Unary):
            return _TASK_UNARY[f.op](self, f.operand)
        return _TASK_BINARY[f.op](self, f.left, f.right)

    # --- declarative --------------------------------------------------------
    def state(self, f: Formula) -> str:
        if isinstance(f, Atom):
            return f"you are {self._where(f.name)}"
        if isinstance(f, Constant):
            return "anything holds" if f.value else "the impossible holds"
        if isinstance(f, Unary):
            return _STATE_UNARY[f.op](self, f.operand)
        left, right = (self._scoped(g) for g in (f.left, f.right))
        return _STATE_BINARY[f.op](left, right)

    def _scoped(self, g: Formula) -> str:
        """A binary subformula inside another one is bracketed by words, not commas."""
        text = self.state(g)
        return f"( {text} )" if isinstance(g, Binary) else text


def _task_not(bt: BackTranslator, g: Formula) -> str:
    if isinstance(g, Atom):
        return f"do not be {bt._where(g.name)}"
    return f"make sure that it is not the case that {bt.state(g)}"


def _state_finally(bt: BackTranslator, g: Formula) -> str:
    if isinstance(g, Atom):
        return f"you eventually reach {bt.words.np(g.name)}"
    return f"eventually {bt.state(g)}"


def _state_globally(bt: BackTranslator, g: Formula) -> str:
    if isinstance(g, Unary) and g.op is Op.NOT and isinstance(g.operand, Atom):
        return f"you are never {bt._where(g.operand.name)}"
    return f"always {bt.state(g)}"


def _state_not(bt: BackTranslator, g: Formula) -> str:
    if isinstance(g, Atom):
        return f"you are not {bt._where(g.name)}"
    return f"it is not the case that {bt.state(g)}"


_TASK_UNARY: dict[Op, Callable[[BackTranslator, Formula], str]] = {
    Op.NOT: _task_not,
    Op.NEXT: lambda bt, g: f"at the next step , {bt.task(g)}",
    Op.FINALLY: lambda bt, g: f"make sure that eventually {bt.state(g)}",
    Op.GLOBALLY: lambda bt, g: f"make sure that at all times {bt.state(g)}",
}
_TASK_BINARY: dict[Op, Callable[[BackTranslator, Formula, Formula], str]] = {
    Op.AND: lambda bt, a, b: f"{bt.task(a)} , and {bt.task(b)}",
    Op.OR: lambda bt, a, b: f"either {bt.task(a)} , or {bt.task(b)}",
    Op.UNTIL: lambda bt, a, b: f"make sure that {bt._scoped(a)} until {bt._scoped(b)}",
    Op.IMPLIES: lambda bt, a, b: f"if {bt._scoped(a)} , then {bt.task(b)}",
}
_STATE_UNARY: dict[Op, Callable[[BackTranslator, Formula], str]] = {
    Op.NOT: _state_not,
    Op.NEXT: lambda bt, g: f"at the next step {bt.state(g)}",
    Op.FINALLY: _state_finally,
    Op.GLOBALLY: _state_globally,
}
_STATE_BINARY: dict[Op, Callable[[str, str], str]] = {
    Op.AND: lambda a, b: f"both {a} and {b}",
    Op.OR: lambda a, b: f"either {a} or {b}",
    Op.UNTIL: lambda a, b: f"{a} until {b}",
    Op.IMPLIES: lambda a, b: f"if {a} then {b}",
}

for _table, _arity in ((_TASK_UNARY, 1), (_STATE_UNARY, 1), (_TASK_BINARY, 2), (_STATE_BINARY, 2)):
    _missing = {op for op, spec in OP_SPECS.items() if spec.arity == _arity} - set(_table)
    if _missing:  # pragma: no cover - guards grammar changes
        raise ImportError(f"back-translation has no rule for {sorted(o.name for o in _missing)}")


def backtranslate(f: Formula, domain: Domain, chooser: Chooser | None = None) -> str:
    """Structured English for ``f`` (rule-based, deterministic with the default chooser)."""
    return BackTranslator(domain, chooser)(f)

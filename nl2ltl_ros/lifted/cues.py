"""Does a formula say what the command says?  A check of the answer against the words.

The translator's confidence is the model's belief in its own reading; off its training
distribution it can be sure and wrong ("never stop visiting a" read as ``G !a``).  This
check is independent of the model: it reads a few kinds of meaning from the command —
repetition, counting, reaction, negation, order — and asks whether the formula has the
matching parts, in both directions:

* the command says a thing the formula lacks: "keep visiting a" (repetition) answered by a
  formula with no ``G`` over an ``F``; "at most twice" (a count) by one that counts no
  visits; "whenever a" (a reaction) by one with no ``G(… -> …)``;
* the formula says a thing no word of the command asks for: ``G !a`` (avoidance) for a
  command with no negation, ``!a U b`` (an order) for one that says no order ("in any order"
  is not an order), a visit count for one that gives no number.

Negation scope is read before the cues: "never stop", "don't forget", "never leave", "no
matter what" are not avoidance.  A disagreement makes the answer ``clarify`` with the reason;
agreement proves nothing (it is a necessary check, not a sufficient one).
"""

from __future__ import annotations

import re
from typing import Optional

from ..ltl.ast import Atom, Binary, Formula, Unary
from ..ltl.grammar import Op

#: phrases whose negation or order word does not mean avoidance or order (negation scope)
_NEUTRAL = re.compile(r"\b(?:never|not|n't|do n't|don't|do not|without|no)\s+(?:ever\s+)?(?:stop|stopping|cease|ceasing|quit|quitting|"
                      r"forget|forgetting|miss|missing|leave|leaving|fail|delay|hesitat\w*|skip\w*)\b"
                      r"|\bno matter\b|\bnot only\b|\bno (?:more|less|fewer|later|sooner|other)\b|\bnot more\b|"
                      r"\bnot (?:less|fewer)\b|\bnever more\b|\b(?:does|do) ?n[o']t matter\b|\bno particular\b")
_ANY_ORDER = re.compile(r"\b(?:in )?(?:any|whatever|no particular|whichever|random|either) (?:order|sequence)\b|"
                        r"\border (?:does not|doesn't|does n't|is not|isn't) (?:matter|important)\b|"
                        r"\bregardless of (?:the )?order\b|\bthe order is up to you\b")

#: repetition: the formula must have a G over an F (something happens again and again)
_REPEAT = re.compile(r"\b(?:infinitely|repeatedly|patrol\w*|surveil\w*|loop\w*|cycl\w*|circuits?|rounds|laps?|"
                     r"repeat\w*|again and again|over and over|back and forth|never (?:stop|cease|quit)|"
                     r"(?:don't|do not|do n't) (?:ever )?(?:stop|cease|quit)|keep (?:on )?(?:visit|go|return|com|check|circl|"
                     r"patroll|do|head|mak|run|loop|cycl|revisit|travel|fly|mov|pass|swing|stopp|drop|tour)\w*|"
                     r"keeps? returning|time after time|round and round|on repeat|periodically|regularly)\b")
#: lasting: the formula must have a G
_LASTING = re.compile(r"\b(?:forever|for ever|indefinitely|continuously|continually|endlessly|perpetually|constantly|"
                      r"nonstop|non-stop|all the time|for good|permanently)\b")
_COUNT = re.compile(r"\b(?:twice|thrice|(?:one|two|three|four|five|\d+) (?:times|visits|separate)|at most|at least|"
                    r"exactly (?:once|twice|thrice|one|two|three|four|five|\d+)|times exactly|"
                    r"(?:one|a single|1) (?:time|visit|stay)\b|"
                    r"no more than|more than|fewer than|less than|maximum|minimum|a single (?:time|visit)|"
                    r"(?:only|just|exactly|precisely) once(?! (?:you|i|we|it|they|the|that|alpha|bravo|charlie|delta|echo)\b)|"
                    r"once (?:only|at most|in total|and no more)|"
                    r"one visit|single visit|a second time|a third time)\b"
                    r"|\bonce\s*(?:$|[,.;!?]|and\b|but\b|then\b|before\b|per\b|each\b)")
_REACT = re.compile(r"\b(?:whenever|(?:every|each|any) ?time (?:you|the|we|it|i|that|a|an|alpha|bravo|charlie|delta|echo)\b|each visit|every visit|"
                    r"if and only if|only when|"
                    r"exactly when|iff)\b")
_CONDITION = re.compile(r"\b(?:whenever|every|each|any ?time|if|when|while|as soon as|once|after|means|without|only|moment|from|follow\w*|"
                        r"iff|whilst|being|inside|within)\b")
_NEGATION = re.compile(r"\b(?:never|not|n't|no|nor|neither|avoid\w*|without|away|clear|off[- ]limits|out of|except|"
                       r"forbid\w*|prohibit\w*|banned|skip|stay off|under no|none|exclude\w*|refrain|shun\w*|bypass\w*|"
                       r"evade|dodge|don't|dont|don t|isn t|opposite|other than|distance)\b")
_ORDER = re.compile(r"\b(?:until|till|til|unless|before|after|afterwards?|first|then|order\w*|only|once|since|followed|"
                    r"later|next|wait\w*|stay\w*|remain\w*|hold\w*|keep|sequence|sequentially|prior|ahead|predecessor|"
                    r"earlier|turn|finally|through|via|reach\w*|now|if|on (?:your|the|its) way|lastly|last|subsequently|precede\w*|follow\w*|start|begin|end|->|>|"
                    r"when|whenever|as long as|while|alternat\w*|fair\w*|equal\w*|rotation|between|cycle|circuit|turns?|as often|more than|others|evenly|same|balanc\w*)\b")


def _normal(text: str) -> str:
    text = " " + text.lower().replace("’", "'") + " "
    return _ANY_ORDER.sub(" ", _NEUTRAL.sub(" ", text))


def _walk(f: Formula):
    stack = [f]
    while stack:
        g = stack.pop()
        yield g
        if isinstance(g, Unary):
            stack.append(g.operand)
        elif isinstance(g, Binary):
            stack.extend((g.left, g.right))


def _has(f: Formula, op: Op) -> bool:
    return any(getattr(g, "op", None) is op for g in _walk(f))


def recurrence(f: Formula) -> bool:
    """A G over an F or a conditional (something that happens again and again)."""
    return any(isinstance(g, Unary) and g.op is Op.GLOBALLY and (_has(g.operand, Op.FINALLY) or _has(g.operand, Op.IMPLIES))
               for g in _walk(f))


def counts_visits(f: Formula) -> bool:
    """``a U (!a & …)`` or ``a U (!a U …)``: a stay in a, left, then something (a visit count)."""
    for g in _walk(f):
        if isinstance(g, Binary) and g.op is Op.UNTIL and isinstance(g.left, Atom) and isinstance(g.right, Binary):
            first = g.right.left
            if isinstance(first, Unary) and first.op is Op.NOT and first.operand == g.left:
                return True
    return False


def _conjuncts(f: Formula):
    if isinstance(f, Binary) and f.op is Op.AND:
        yield from _conjuncts(f.left)
        yield from _conjuncts(f.right)
    else:
        yield f


def avoids(f: Formula) -> bool:
    """A conjunct ``G !a`` (or ``G`` of a negation): global avoidance."""
    return any(isinstance(c, Unary) and c.op is Op.GLOBALLY and isinstance(c.operand, Unary) and c.operand.op is Op.NOT
               for c in _conjuncts(f))


def ordered(f: Formula) -> bool:
    """An until that waits for a place (past avoidance, wait, ordered visits); not ``a U !b``
    ("do a while b lasts", pick's scanning), which orders nothing the command must name."""
    return any(isinstance(g, Binary) and g.op is Op.UNTIL and not (isinstance(g.right, Unary) and g.right.op is Op.NOT)
               for g in _walk(f))


def reacts(f: Formula) -> bool:
    """``G(… a -> …)``: a reaction to a place (the catalogue's reactions and future avoidance;
    not the ``G((a & X !a) -> …)`` of fair and ordered patrols, which react to leaving)."""
    return any(isinstance(g, Unary) and g.op is Op.GLOBALLY and any(
        isinstance(h, Binary) and h.op is Op.IMPLIES and isinstance(h.left, (Atom, Unary)) and not (
            isinstance(h.left, Unary) and h.left.op is Op.NOT) for h in _walk(g.operand)) for g in _walk(f))


def disagreement(text: str, f: Formula) -> Optional[str]:
    """Why ``f`` does not say what ``text`` says, or None when no check fails."""
    t = _normal(text)
    if _REPEAT.search(t) and not recurrence(f):
        return f"the command asks for something repeated ({_REPEAT.search(t).group(0)!r}); the answer does not repeat"
    if _LASTING.search(t) and not _has(f, Op.GLOBALLY):
        return f"the command asks for something lasting ({_LASTING.search(t).group(0)!r}); the answer does not last"
    if _COUNT.search(t) and not counts_visits(f) and not _has(f, Op.NEXT):
        return f"the command counts visits ({_COUNT.search(t).group(0)!r}); the answer does not"
    if _REACT.search(t) and not reacts(f):
        return f"the command asks for a reaction ({_REACT.search(t).group(0)!r}); the answer has none"
    if counts_visits(f) and not (_COUNT.search(t) or re.search(r"\b(?:once|single|return\w*|revisit\w*|back|again|stay|"
                                                                 r"turns?|fair\w*|equal\w*|doubl\w*)\b", t)):
        return "the answer counts visits; the command gives no number"
    if reacts(f) and not _CONDITION.search(t):
        return "the answer is a reaction (whenever … then …); the command states no condition"
    if avoids(f) and not _NEGATION.search(t):
        return "the answer avoids a place; the command asks to avoid nothing"
    if ordered(f) and not counts_visits(f) and not _ORDER.search(t):
        return "the answer imposes an order (… until …); the command says no order"
    return None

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
                     r"repeat\w*|again and again|over and over|back and forth|never (?:stop|cease|quit)(?! (?:at|by|in|there|over)\b)|"
                     r"(?:don't|do not|do n't) (?:ever )?(?:stop|cease|quit)(?! (?:at|by|in|there|over)\b)|guard\w*|monitor\w*|"
                     r"keep (?:on )?(?:visit|go|return|com|check|circl|"
                     r"patroll|do|head|mak|run|loop|cycl|revisit|travel|fly|mov|pass|swing|stopp|drop|tour)\w*|"
                     r"keeps? returning|time after time|round and round|on repeat|periodically|regularly|routinely|keep an eye)\b")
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


_NUMBER = {"once": 1, "one": 1, "1": 1, "single": 1, "twice": 2, "two": 2, "2": 2, "thrice": 3, "three": 3, "3": 3}
#: a quantified count: "at most twice", "no more than 3 times", "a minimum of once", "exactly two visits"
_QUANTITY = re.compile(r"\b(?P<q>at most|no more than|not more than|up to|maximum(?: of)?|max|never more than|"
                       r"at least|no fewer than|not less than|a minimum of|minimum(?: of)?|exactly|precisely|only)\s+"
                       r"(?:a |an )?(?P<n>once|twice|thrice|one|two|three|single|[123])\b"
                       r"(?! (?:you|i|we|it|they|the|that|alpha|bravo|charlie|delta|echo)\b)"
                       r"|\b(?P<n2>once|twice|thrice|(?:one|two|three|[123]) (?:times?|visits?))\s+(?P<q2>or more|or fewer|"
                       r"or less|at most|at the most|max|at least|minimum|exactly|as a minimum)\b")
_AT_LEAST = ("at least", "no fewer than", "not less than", "a minimum of", "minimum", "minimum of", "or more",
             "as a minimum")
_AT_MOST = ("at most", "no more than", "not more than", "up to", "maximum", "maximum of", "max", "never more than",
            "or fewer", "or less", "at the most")
#: staying: the formula must keep the robot somewhere (F G, a wait a U b, or G of a place)
_STAY = re.compile(r"\b(?:(?:stay|staying|remain|remaining)(?! (?:clear|out|away|off|back|far|clean|alert)\b)|"
                   r"settle|permanent\w*|resting|"
                   r"(?:never|not|n't|don't|do not) (?:ever )?leav\w*|without (?:ever )?leaving)\b")
#: recurrence needs one of these: repetition, lasting, a reaction or a condition, "again"
_RECUR_OK = re.compile(r"\b(?:always|every|each|whenever|once|after|if|when|any ?time|again|from then|afterwards|"
                       r"thereafter|later|until|never|anymore|any more|rest of|no longer)\b")
_PROMPT = re.compile(r"\b(?:next (?:step|moment|instant|time step|position)|one step later|the step after|immediately|"
                     r"straight away|right away|at once|without delay|directly after|right after)\b")
_DELAY = re.compile(r"\b(?:eventually|later|at some point|sooner or later|some time|sometime|in due course|"
                    r"(?:doesn't|does not|needn't|need not) (?:have to )?be (?:straight away|immediate\w*|right away))\b")
_FAIR = re.compile(r"\b(?:fair\w*|equal\w*|balanc\w*|same number|rotat\w*|taking turns|in turns|evenly)\b")


def _visit_depths(f: Formula) -> set:
    """The k of every outermost "at least k stays" chain (``F(a & (a U (!a & …)))`` nested k-1
    times) in f: at least 2 is {2}, at most 2 (``!`` of at least 3) is {3}, exactly 2 is {2, 3}."""
    out, inner = set(), set()
    for g in _walk(f):
        if id(g) in inner or not (isinstance(g, Unary) and g.op is Op.FINALLY):
            continue
        k, h = 1, g
        while (isinstance(h, Unary) and h.op is Op.FINALLY and isinstance(h.operand, Binary) and h.operand.op is Op.AND
               and isinstance(h.operand.right, Binary) and h.operand.right.op is Op.UNTIL
               and isinstance(h.operand.right.right, Binary) and isinstance(h.operand.right.right.right, Unary)):
            k, h = k + 1, h.operand.right.right.right
            inner.add(id(h))
        if k > 1:
            out.add(k)
    return out


def _count_problem(t: str, f: Formula) -> Optional[str]:
    """A quantified count in the command that the formula's visit counts do not say.  One count:
    the formula's counts must be exactly it; several ("at most once … at least twice"): each
    must be among them."""
    found = list(_QUANTITY.finditer(t))
    if not found:
        return None
    depths = _visit_depths(f)
    for m in found:
        q, n = (m.group("q"), m.group("n")) if m.group("q") else (m.group("q2"), m.group("n2").split()[0])
        n = _NUMBER[n]
        if not depths and (counts_visits(f) or _fair_shape(f)) and n == 1:
            continue  # "each only once": the strict orders' one stay before the next
        if q in _AT_LEAST:
            want = {n} if n > 1 else set()
        elif q in _AT_MOST:
            want = {n + 1}
        else:  # exactly / precisely / only
            want = {n, n + 1} if n > 1 else {2}
        ok = (depths == want) if len(found) == 1 else (want <= depths)
        if not ok:
            return f"the command says {m.group(0)!r}; the answer counts visits differently"
    return None


def _at_least_once(t: str) -> bool:
    """Every count said is "at least once" (which is a plain visit)."""
    found = list(_QUANTITY.finditer(t))
    return bool(found) and all((m.group("q") or m.group("q2")) in _AT_LEAST
                               and _NUMBER[(m.group("n") or m.group("n2")).split()[0]] == 1 for m in found)


def _patrols(f: Formula) -> bool:
    """A G directly over an F: ``G F a``, ``G(F(a & F b))`` (surveillance)."""
    return any(isinstance(g, Unary) and g.op is Op.GLOBALLY and isinstance(g.operand, Unary) and g.operand.op is Op.FINALLY
               for g in _walk(f))


def _persists(f: Formula) -> bool:
    return any(isinstance(g, Unary) and g.op is Op.FINALLY and isinstance(g.operand, Unary) and g.operand.op is Op.GLOBALLY
               for g in _walk(f)) or _has(f, Op.UNTIL) or any(
        isinstance(g, Unary) and g.op is Op.GLOBALLY and isinstance(g.operand, Atom) for g in _walk(f))


def _fair_shape(f: Formula) -> bool:
    """``G((a & X !a) -> …)``: a rule on leaving a place (fair and strict patrols)."""
    return any(isinstance(g, Binary) and g.op is Op.IMPLIES and isinstance(g.left, Binary) and g.left.op is Op.AND
               and isinstance(g.left.right, Unary) and g.left.right.op is Op.NEXT for g in _walk(f))


#: avoidance that starts later: the formula needs ``G(b -> G !a)``, not ``!a U b`` or ``G !a``
_FUTURE = re.compile(r"\b(?:from then on|from that point|from now on|ever again|never again|any ?more|no longer|"
                     r"for the rest|thereafter)\b")
#: said before a future cue, these make it a past avoidance ("not until after you've been to b")
_PAST = re.compile(r"\b(?:until|till|before|only)\b")
#: tasks the catalogue has no pattern for: an exclusive choice, a point between places
_UNCATALOGUED = re.compile(r"\b(?:not both|but not both|only one of|halfway|midway)\b")


def _future_avoidance(f: Formula) -> bool:
    return any(isinstance(g, Unary) and g.op is Op.GLOBALLY and isinstance(g.operand, Binary)
               and g.operand.op is Op.IMPLIES and getattr(g.operand.right, "op", None) is Op.GLOBALLY
               for g in _walk(f))


def _weak_until(f: Formula) -> bool:
    """``(x U y) | G x``: a weak until, which fairness needs (the next place may never come)."""
    return any(isinstance(g, Binary) and g.op is Op.OR and getattr(g.left, "op", None) is Op.UNTIL
               and getattr(g.right, "op", None) is Op.GLOBALLY for g in _walk(f))


#: what no formula over places can say: clock times and durations, weather, distances and
#: directions, comparisons between places, actions on objects, counts beyond the catalogue's
_INEXPRESSIBLE = re.compile(
    r"\b(?:\d+ ?(?:minutes?|mins?|hours?|hrs?|seconds?|secs?|am|pm|metres?|meters?|m|km|miles?|feet|ft|percent)|"
    r"(?:a|an|half an?|quarter of an?) (?:minute|hour|quarter hour)|o'clock|noon|midnight|tonight|tomorrow|yesterday|"
    r"sunset|sunrise|dark|daylight|rain\w*|snow\w*|storm\w*|weather|windy|battery|batteries|"
    r"north\w*|south\w*|east\w*|west\w*|closer|closest|nearest|nearer|farther|farthest|further|furthest|"
    r"cheapest|crowded|busiest|quieter|quietest|photo\w*|picture|pictures|film|parcel|"
    r"package|deliver\w*|drop off|bell|ring|cargo|passengers?|tickets?|"
    r"(?:four|five|six|seven|eight|nine|ten|[4-9]|\d\d+) (?:times|visits)|more often than|twice as often|"
    r"whichever|unless|if (?:it|that|there)(?:'s| is| are)|in case|depending on|weather permitting)\b")


_WORDS: dict = {}


def domain_words(domain) -> frozenset:
    """Every word of a domain's name, description and AP names, phrases, descriptions and
    actions (cached per domain): what the domain itself is about ("pick" in pick-and-place)."""
    hit = _WORDS.get(id(domain))
    if hit is None or hit[0] is not domain:
        texts = [domain.name, domain.description] + [t for ap in domain.aps for t in (
            ap.name.replace("_", " "), ap.phrase, *ap.descriptions, *ap.actions)]
        words = {w for t in texts for w in re.findall(r"[a-z]+", t.lower())}
        hit = _WORDS[id(domain)] = (domain, frozenset(words))
    return hit[1]


def disagreement(text: str, f: Formula, vocabulary: frozenset = frozenset()) -> Optional[str]:
    """Why ``f`` does not say what ``text`` says, or None when no check fails.  ``vocabulary``:
    the domain's own words (its APs' phrases and actions), never taken for what a formula
    cannot express ("pick up" is a task where objects are APs)."""
    # r: the words as said ("never stop" is a repetition); t: with negation scope read, so
    # "never stop" / "don't forget" are no avoidance and "in any order" is no order
    r = " " + _ANY_ORDER.sub(" ", text.lower().replace("’", "'")) + " "
    t = _normal(text)
    if _REPEAT.search(r) and not recurrence(f):
        return f"the command asks for something repeated ({_REPEAT.search(r).group(0)!r}); the answer does not repeat"
    if _LASTING.search(r) and not _has(f, Op.GLOBALLY):
        return f"the command asks for something lasting ({_LASTING.search(r).group(0)!r}); the answer does not last"
    if _COUNT.search(r) and not counts_visits(f) and not _has(f, Op.NEXT) and not _at_least_once(r):
        return f"the command counts visits ({_COUNT.search(r).group(0)!r}); the answer does not"
    if _REACT.search(r) and not reacts(f):
        return f"the command asks for a reaction ({_REACT.search(r).group(0)!r}); the answer has none"
    if counts_visits(f) and not (_COUNT.search(r) or re.search(r"\b(?:once|single|return\w*|revisit\w*|back|again|stay|"
                                                                 r"turns?|fair\w*|equal\w*|doubl\w*)\b", r)):
        return "the answer counts visits; the command gives no number"
    if reacts(f) and not _CONDITION.search(t):
        return "the answer is a reaction (whenever … then …); the command states no condition"
    if avoids(f) and not _NEGATION.search(t):
        return "the answer avoids a place; the command asks to avoid nothing"
    if (why := _count_problem(r, f)) is not None:
        return why
    if _STAY.search(r) and not _persists(f):
        return f"the command asks to stay ({_STAY.search(r).group(0)!r}); the answer never stays anywhere"
    if _patrols(f) and not (_REPEAT.search(r) or _LASTING.search(r) or _REACT.search(r) or _RECUR_OK.search(r)
                              or _FAIR.search(r)):
        return "the answer repeats forever; the command asks for nothing repeated or lasting"
    if reacts(f) and _PROMPT.search(r) and not _DELAY.search(r) and not _has(f, Op.NEXT):
        return f"the command asks for a prompt reaction ({_PROMPT.search(r).group(0)!r}); the answer waits"
    if reacts(f) and _has(f, Op.NEXT) and _DELAY.search(r) and not _PROMPT.search(r):
        return f"the command allows a delay ({_DELAY.search(r).group(0)!r}); the answer demands the next step"
    if _FAIR.search(r) and not (_fair_shape(f) and _weak_until(f)):
        return f"the command asks for fairness ({_FAIR.search(r).group(0)!r}); the answer has no fair rule on returning"
    if (_FUTURE.search(r) and _NEGATION.search(t) and not _PAST.search(r) and not _future_avoidance(f)
            and (avoids(f) or ordered(f))):
        return f"the command avoids a place from some point on ({_FUTURE.search(r).group(0)!r}); the answer does not"
    if (m := _UNCATALOGUED.search(r)) is not None:
        return f"the command says {m.group(0)!r}, which none of the task patterns says"
    for m in _INEXPRESSIBLE.finditer(r):
        if not set(m.group(0).split()) & vocabulary:
            return f"the command says {m.group(0)!r}, which no formula over places can express"
    if ordered(f) and not counts_visits(f) and not _ORDER.search(t):
        return "the answer imposes an order (… until …); the command says no order"
    return None

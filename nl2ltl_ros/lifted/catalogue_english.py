"""English for the pattern catalogue: many ways people say each pattern, composed by rule.

:func:`say` writes one command template for a catalogue instance in the slot language of
:mod:`nl2ltl_ros.synthesis.realise` (``{a}`` a place, ``{go:a}`` "head to the garage", …),
so the realiser fills in the referring expressions and verbs of a domain.  Each family
has its own rules for the meaning's parts — lists (coordination with "and", "or",
"both … and", "neither … nor"), order ("then", "after", "before", "in that order",
"followed by"), repetition ("keep", "never stop", "infinitely often", "over and over",
"forever"), counts ("at most twice", "no more than once", "exactly three times"),
reactions ("whenever", "every time", "as soon as", "right after"), negation scope ("do
not … until", "only after") — and clause order varies where English allows it.  The
phrases come from the patterns' definitions, never from an evaluation set.
"""

from __future__ import annotations

import random
from typing import Callable, Sequence

from .catalogue import SLOTS, Instance

R = random.Random


def _pick(rng: R, options: Sequence):
    return options[rng.randrange(len(options))]


def _np(r: str) -> str:
    return "{" + r + "}"


def _list(rng: R, roles: Sequence[str], conj: str = "and", slot: str = "") -> str:
    """"{a} , {b} and {c}" with the coordination people use."""
    items = [("{" + f"{slot}:{r}" + "}") if slot else _np(r) for r in roles]
    if len(items) == 1:
        return items[0]
    if len(items) == 2:
        if conj == "and":
            return _pick(rng, (f"{items[0]} and {items[1]}", f"both {items[0]} and {items[1]}",
                               f"{items[0]} as well as {items[1]}", f"{items[0]} and also {items[1]}",
                               f"{items[0]} and {items[1]}", f"{items[0]} plus {items[1]}"))
        return _pick(rng, (f"{items[0]} or {items[1]}", f"either {items[0]} or {items[1]}", f"{items[0]} or {items[1]}"))
    head = " , ".join(items[:-1])
    comma = _pick(rng, (" ,", "", ""))
    return _pick(rng, (f"{head}{comma} {conj} {items[-1]}", f"{head}{comma} {conj} {items[-1]}",
                       f"{' , '.join(items)}" if rng.random() < 0.3 else f"{head} {conj} {items[-1]}"))


def _chain(rng: R, roles: Sequence[str]) -> str:
    """The places in task order, as a sequence of clauses or of noun phrases."""
    n = len(roles)
    style = rng.randrange(7)
    if style == 0:
        parts = [f"{{go:{roles[0]}}}"] + [f"{{then}} {{go:{r}}}" for r in roles[1:]]
        return " , ".join(parts)
    if style == 1:
        first = _pick(rng, ("first", "start by", "begin with", "first of all"))
        verb = "going to" if first in ("start by",) else ""
        lead = f"{first} {verb + ' ' if verb else ''}{{{roles[0]}}}" if first != "first" else f"first {{go:{roles[0]}}}"
        mids = [f"{_pick(rng, ('then', 'next', 'after that', 'then go to', 'next visit'))} {{{r}}}" for r in roles[1:-1]]
        last = f"{_pick(rng, ('and finally', 'finally', 'lastly', 'and last', 'then'))} {{{roles[-1]}}}"
        return " , ".join([lead, *mids, last])
    if style == 2:
        order = _pick(rng, ("in that order", "in this order", "in order", "one after another", "in sequence",
                            "in the order given", "in the order i said", "sequentially", "in that sequence"))
        verb = _pick(rng, ("visit", "go to", "stop by", "head to", "travel to", "pass by", "check"))
        return f"{verb} {_list(rng, roles)} {order}"
    if style == 3:
        arrows = _pick(rng, (" then ", " , then ", " and then ", " followed by ", " , after that ", " before "))
        verb = _pick(rng, ("go to", "visit", "head to", "get to", "drive to"))
        return f"{verb} " + arrows.join(_np(r) for r in roles)
    if style == 4 and n == 2:
        a, b = roles
        return _pick(rng, (f"{{go:{b}}} after {{going:{a}}}", f"before {{going:{b}}} , {{go:{a}}}",
                           f"{{go:{b}}} , but first {{go:{a}}}", f"{{go:{b}}} once you have been to {{{a}}}",
                           f"after {{going:{a}}} , {{go:{b}}}", f"{{go:{a}}} and afterwards {{go:{b}}}"))
    if style == 5:
        return " , ".join([f"{{go:{roles[0]}}}"] + [f"{_pick(rng, ('then', 'and then', 'after that', 'later', 'next'))} {{{r}}}"
                                                      for r in roles[1:]])
    return f"{{go:{roles[0]}}} " + " ".join(f"{{then}} {{go:{r}}}" for r in roles[1:])


def _forever(rng: R) -> str:
    return _pick(rng, ("forever", "indefinitely", "over and over", "again and again", "endlessly",
                       "infinitely often", "repeatedly", "without end", "over and over again", "continuously",
                       "for ever", "on repeat", "nonstop"))


def _all_of(rng: R, roles: Sequence[str]) -> str:
    return _list(rng, roles, "and")


# --- visits -------------------------------------------------------------------------------
def _visit(rng, s):
    if len(s) == 1:
        a = s[0]
        return _pick(rng, (f"{{go:{a}}}", f"{{visit:{a}}}", f"make sure you {{reach:{a}}} at some point",
                           f"eventually {{go:{a}}}", f"{{go:{a}}} at some point", f"i need you at {{{a}}}",
                           f"your goal is {{{a}}}", f"find your way to {{{a}}}", f"end up at {{{a}}} eventually",
                           f"{{visit:{a}}} once", f"pay a visit to {{{a}}}"))
    anyorder = _pick(rng, ("in any order", "in whatever order", "in any order you like", "in no particular order",
                           "order does not matter", "the order is up to you", "", "", "at some point", "eventually"))
    verb = _pick(rng, ("visit", "go to", "stop by", "get to", "swing by", "check out", "pass by", "reach", "make it to"))
    return _pick(rng, (f"{verb} {_all_of(rng, s)} {anyorder}", f"{verb} {_all_of(rng, s)} {anyorder}",
                       f"make sure you visit {_all_of(rng, s)} {anyorder}",
                       f"{_list(rng, s, 'and', 'go')} {anyorder}",
                       f"at some point {verb} {_all_of(rng, s)}",
                       f"{verb} each of {_all_of(rng, s)}", f"{verb} all of {_all_of(rng, s)} {anyorder}",
                       f"{_all_of(rng, s)} all need a visit {anyorder}",
                       f"i want you to have been to {_all_of(rng, s)} {anyorder}"))


def _sequenced(rng, s):
    return _chain(rng, s)


def _not_before_clause(rng, a, b):
    """b must not come before a."""
    return _pick(rng, (f"do not {{enter:{b}}} before {{{a}}}", f"never {{enter:{b}}} before {{reaching:{a}}}",
                       f"do not go to {{{b}}} until you {{reach:{a}}}", f"only go to {{{b}}} after {{{a}}}",
                       f"stay out of {{{b}}} until you have been to {{{a}}}", f"{{{b}}} must not come before {{{a}}}",
                       f"avoid {{{b}}} until you {{reach:{a}}}", f"not {{{b}}} before {{{a}}}",
                       f"{{{b}}} only after {{{a}}}", f"don't visit {{{b}}} before {{{a}}}"))


def _ordered(rng, s):
    style = rng.randrange(4)
    if style == 0:
        return f"{_chain(rng, s)} , and {_pick(rng, ('never visit a place before the one it comes after', 'do not visit any of them out of order', 'never go out of order', 'do not skip ahead', 'make sure none is reached before the one before it'))}"
    if style == 1 and len(s) == 2:
        return f"{_chain(rng, s)} , {_pick(rng, ('but', 'and', 'however'))} {_not_before_clause(rng, s[0], s[1])}"
    if style == 2:
        verb = _pick(rng, ("visit", "go to", "reach", "get to"))
        strict = _pick(rng, ("in exactly this order", "in strictly this order", "in that exact order", "in this precise order",
                             "only in this order", "in order and never out of order", "in this order and no other"))
        return f"{verb} {_list(rng, s)} {strict}"
    clauses = [_not_before_clause(rng, s[i], s[i + 1]) for i in range(len(s) - 1)]
    return f"{_chain(rng, s)} ; {' , and '.join(clauses)}" if len(s) <= 3 else (
        f"{_chain(rng, s)} , never reaching one before the one it follows")


def _strict(rng, s):
    once = _pick(rng, ("visiting each only once", "each of them exactly once", "without going back to any of them",
                       "without revisiting any place", "and do not return to a place you have left",
                       "only once each", "never returning to one once you leave it", "one visit each",
                       "no revisits", "without doubling back"))
    verb = _pick(rng, ("visit", "go to", "go through", "pass"))
    if rng.random() < 0.5:
        return f"{verb} {_list(rng, s)} in {_pick(rng, ('that', 'this', 'strict', 'exact'))} order , {once}"
    return f"{_chain(rng, s)} , {once}"


def _fair_words(rng):
    return _pick(rng, ("equally often", "the same number of times", "as often as each other", "fairly",
                       "in turns", "taking turns", "alternately", "evenly", "with none visited more than the others"))


def _fair_visit(rng, s):
    verb = _pick(rng, ("visit", "go to", "alternate between", "take turns visiting", "split your visits between"))
    return _pick(rng, (f"{verb} {_list(rng, s)} {_fair_words(rng)}", f"{verb} {_list(rng, s)} , {_fair_words(rng)}",
                       f"visit {_list(rng, s)} and make sure each gets visited {_fair_words(rng)}"))


# --- surveillance -------------------------------------------------------------------------
def _patrol(rng, s):
    lst = _all_of(rng, s)
    style = rng.randrange(8)
    if style == 0:
        return f"{_pick(rng, ('patrol', 'keep patrolling', 'guard', 'monitor', 'surveil', 'keep an eye on'))} {lst}"
    if style == 1:
        return f"{_pick(rng, ('keep visiting', 'keep going to', 'keep going back to', 'keep returning to', 'keep checking', 'continue visiting'))} {lst}{_pick(rng, ('', '', ' forever', ' over and over', ' indefinitely'))}"
    if style == 2:
        return f"{_pick(rng, ('visit', 'go to', 'check on', 'return to', 'come back to'))} {lst} {_forever(rng)}"
    if style == 3:
        return f"{_pick(rng, ('never stop visiting', 'never stop going to', 'do not stop visiting', 'never quit visiting', 'never cease visiting', 'never stop checking'))} {lst}"
    if style == 4 and len(s) == 2:
        return f"{_pick(rng, ('go back and forth between', 'keep going back and forth between', 'shuttle between', 'move between', 'keep alternating between'))} {_np(s[0])} and {_np(s[1])}{_pick(rng, ('', ' forever', ' indefinitely', ' repeatedly'))}"
    if style == 5:
        return f"{_pick(rng, ('repeatedly visit', 'continuously visit', 'constantly visit', 'regularly visit', 'perpetually visit', 'always come back to'))} {lst}"
    if style == 6:
        return f"{_pick(rng, ('make sure you keep coming back to', 'you should always return to', 'make regular visits to', 'keep circling through'))} {lst}"
    anyorder = " in any order ," if len(s) > 1 else ""
    return f"visit {lst} infinitely often" if rng.random() < 0.5 else f"keep visiting {lst}{anyorder} forever"


def _seq_patrol(rng, s):
    style = rng.randrange(5)
    if style == 0:
        return f"{_pick(rng, ('patrol', 'loop through', 'cycle through', 'circle through', 'go around', 'make rounds of'))} {_list(rng, s)} in {_pick(rng, ('that', 'this', 'the given'))} order{_pick(rng, ('', '', ' forever', ' repeatedly', ' over and over'))}"
    if style == 1:
        return f"{_chain(rng, s)} , and {_pick(rng, ('repeat', 'repeat this forever', 'keep repeating that', 'do it again and again', 'loop', 'start over and do it again forever'))}"
    if style == 2:
        return f"{_pick(rng, ('repeatedly', 'forever', 'over and over ,', 'endlessly ,'))} {_chain(rng, s)}"
    if style == 3:
        return f"keep doing the circuit {' , '.join(_np(r) for r in s)} {_forever(rng)}"
    return f"{_pick(rng, ('run a loop', 'do a round trip', 'do laps'))} : {' then '.join(_np(r) for r in s)} , {_forever(rng)}"


def _ordered_patrol(rng, s):
    a, b = s[0], s[1]
    rule = _pick(rng, (f"never {{{b}}} before {{{a}}}", "never out of order", "always in this order",
                       "without ever going out of order", f"and {{{b}}} must never come before {{{a}}}",
                       "strictly in that order every time"))
    return f"{_seq_patrol(rng, s)} , {rule}"


def _strict_patrol(rng, s):
    once = _pick(rng, ("each exactly once per round", "visiting each only once per loop", "no revisits within a round",
                       "without returning to a place until the rest of the round is done", "one visit each per cycle"))
    return f"{_seq_patrol(rng, s)} , {once}"


def _fair_patrol(rng, s):
    return _pick(rng, (f"{_patrol(rng, s)} , {_fair_words(rng)}", f"patrol {_list(rng, s)} {_fair_words(rng)}",
                       f"keep visiting {_list(rng, s)} {_fair_words(rng)} {_forever(rng)}"))


# --- avoidance ----------------------------------------------------------------------------
def _avoid(rng, s):
    if rng.random() < 0.3 and len(s) >= 2:
        return _pick(rng, (f"go to neither {_np(s[0])} nor {_np(s[1])}", f"stay out of both {_np(s[0])} and {_np(s[1])}",
                           f"{_list(rng, s)} are off limits", f"{_list(rng, s)} are all off limits",
                           f"never go to any of {_list(rng, s)}")) if len(s) == 2 else _pick(rng, (
            f"{_list(rng, s)} are off limits", f"never go to any of {_list(rng, s)}", f"avoid all of {_list(rng, s)}"))
    verb = _pick(rng, ("avoid", "stay away from", "keep away from", "steer clear of", "stay out of", "keep out of",
                       "never go to", "never enter", "never visit", "do not go to", "do not enter", "don't go near",
                       "never set foot in", "at no point go to", "keep clear of", "do not ever visit", "never go near",
                       "always avoid", "don't ever enter"))
    conj = "or" if verb.startswith(("never", "do not", "don't", "at no")) else "and"
    tail = _pick(rng, ("", "", "", " at all times", " at any time", " ever", " no matter what"))
    return f"{verb} {_list(rng, s, conj)}{tail}"


def _past_avoid(rng, s):
    a, b = s
    return _pick(rng, (f"do not {{enter:{a}}} until you {{reach:{b}}}", f"avoid {{{a}}} until you {{reach:{b}}}",
                       f"stay out of {{{a}}} until you have been to {{{b}}}", f"only go to {{{a}}} after {{{b}}}",
                       f"keep away from {{{a}}} until {{{b}}}", f"until you {{reach:{b}}} , {{avoid:{a}}}",
                       f"you may not {{enter:{a}}} before {{reaching:{b}}}", f"{{{a}}} is off limits until you {{reach:{b}}}",
                       f"never {{enter:{a}}} before you {{reach:{b}}}", f"don't {{enter:{a}}} till you {{reach:{b}}}",
                       f"{{go:{b}}} before you ever {{enter:{a}}}", f"steer clear of {{{a}}} until {{{b}}} has been visited"))


def _future_avoid(rng, s):
    a, b = s  # a avoided after b
    return _pick(rng, (f"once you {{reach:{b}}} , never {{enter:{a}}} again", f"after {{entering:{b}}} , {{avoid:{a}}}",
                       f"after you have been to {{{b}}} , stay away from {{{a}}} for good",
                       f"if you go to {{{b}}} , never go to {{{a}}} afterwards", f"{{{a}}} is off limits once you have visited {{{b}}}",
                       f"as soon as you {{reach:{b}}} , {{avoid:{a}}} from then on",
                       f"never {{enter:{a}}} after {{entering:{b}}}", f"after {{{b}}} , do not go to {{{a}}} anymore",
                       f"from the moment you {{reach:{b}}} , keep out of {{{a}}}",
                       f"when you have been to {{{b}}} , do not visit {{{a}}} ever again"))


_TIMES = {1: ("once", "one time", "a single time", "1 time"), 2: ("twice", "two times", "2 times"),
          3: ("three times", "3 times", "thrice")}


def _counted(kind: str, k: int) -> Callable:
    def say(rng, s):
        a = s[0]
        n = _pick(rng, _TIMES[k])
        verb = _pick(rng, ("visit", "go to", "enter", "stop at", "pass through", "drop by"))
        if kind == "at_most":
            return _pick(rng, (f"{verb} {{{a}}} at most {n}", f"do not {verb} {{{a}}} more than {n}",
                               f"{verb} {{{a}}} no more than {n}", f"never {verb} {{{a}}} more than {n}",
                               f"you may {verb} {{{a}}} at most {n}", f"{verb} {{{a}}} {n} at the most",
                               f"limit your visits to {{{a}}} to {n}" if k > 1 else f"{verb} {{{a}}} at most once , if at all",
                               f"{verb} {{{a}}} up to {n}" if k > 1 else f"{verb} {{{a}}} no more than once"))
        if kind == "at_least":
            more = {2: ("more than once", "at least twice"), 3: ("more than twice", "at least three times")}[k]
            return _pick(rng, (f"{verb} {{{a}}} at least {n}", f"{verb} {{{a}}} {n} or more", f"{verb} {{{a}}} no fewer than {n}",
                               f"{verb} {{{a}}} {_pick(rng, more)}", f"make sure you {verb} {{{a}}} at least {n}",
                               f"{verb} {{{a}}} a minimum of {n}"))
        return _pick(rng, (f"{verb} {{{a}}} exactly {n}", f"{verb} {{{a}}} {n} , no more and no less",
                           f"{verb} {{{a}}} precisely {n}", f"{verb} {{{a}}} {n} exactly",
                           f"{verb} {{{a}}} only {n}" if k == 1 else f"{verb} {{{a}}} exactly {n} , not more",
                           f"{verb} {{{a}}} {n}"))
    return say


# --- reactions, wait, stay ----------------------------------------------------------------
def _when(rng, a):
    return _pick(rng, (f"whenever you {{reach:{a}}}", f"every time you {{reach:{a}}}", f"each time you are at {{{a}}}",
                       f"whenever you are at {{{a}}}", f"if you are ever at {{{a}}}", f"any time you {{reach:{a}}}",
                       f"each time you visit {{{a}}}", f"whenever you pass {{{a}}}"))


def _instant(rng, s):
    a, b = s
    return _pick(rng, (f"{_when(rng, a)} , you must also be in {{{b}}}", f"{_when(rng, a)} , be in {{{b}}} at the same time",
                       f"being at {{{a}}} always means being at {{{b}}} too", f"you can only be at {{{a}}} while you are in {{{b}}}",
                       f"{_when(rng, a)} , make sure you are also at {{{b}}}", f"never be at {{{a}}} without being in {{{b}}}"))


def _delayed(rng, s):
    a, b = s
    later = _pick(rng, ("afterwards", "later", "at some point after", "eventually", "sooner or later", "after that", ""))
    return _pick(rng, (f"{_when(rng, a)} , {{go:{b}}} {later}", f"{_when(rng, a)} , you must {{go:{b}}} {later}",
                       f"each visit to {{{a}}} must be followed by a visit to {{{b}}}",
                       f"if you ever {{reach:{a}}} , {{go:{b}}} {later}", f"{{go:{b}}} {later} every time you {{reach:{a}}}",
                       f"after each time you visit {{{a}}} , head to {{{b}}} eventually",
                       f"visiting {{{a}}} means you have to {{go:{b}}} {later}",
                       f"{_when(rng, a)} , make sure to {{go:{b}}} {later}"))


def _prompt(rng, s):
    a, b = s
    now = _pick(rng, ("immediately", "right away", "straight away", "at once", "at the very next step", "right after",
                      "without delay", "next"))
    return _pick(rng, (f"{_when(rng, a)} , {{go:{b}}} {now}", f"as soon as you {{reach:{a}}} , {{go:{b}}} {now}",
                       f"right after {{entering:{a}}} , be at {{{b}}}", f"immediately after each visit to {{{a}}} , {{go:{b}}}",
                       f"as soon as you are at {{{a}}} , move on to {{{b}}} at the next step",
                       f"go straight to {{{b}}} every time you are at {{{a}}}",
                       f"{{{b}}} must come right after {{{a}}} every time"))


def _bound_delay(rng, s):
    a, b = s
    return _pick(rng, (f"be at {{{b}}} right after {{{a}}} , and only then",
                       f"go to {{{b}}} immediately after {{{a}}} and at no other time",
                       f"be at {{{b}}} at the next step if and only if you are at {{{a}}} now",
                       f"{{{b}}} comes right after {{{a}}} , and never at any other moment",
                       f"visit {{{b}}} exactly when you have just been at {{{a}}}",
                       f"every time you are at {{{a}}} go to {{{b}}} next , and go to {{{b}}} only right after {{{a}}}"))


def _wait(rng, s):
    a, b = s
    return _pick(rng, (f"wait at {{{a}}} until {{{b}}}", f"{{stay:{a}}} until you {{reach:{b}}}", f"remain at {{{a}}} until {{{b}}}",
                       f"do not leave {{{a}}} until you {{reach:{b}}}", f"hold at {{{a}}} until {{{b}}}",
                       f"stay put at {{{a}}} till {{{b}}}", f"keep to {{{a}}} until {{{b}}}",
                       f"wait in {{{a}}} and only then move to {{{b}}}", f"be at {{{a}}} the whole time until {{{b}}}",
                       f"until you {{reach:{b}}} , {{stay:{a}}}"))


def _stay(rng, s):
    a = s[0]
    return _pick(rng, (f"{{go:{a}}} and stay there", f"{{go:{a}}} and remain there forever", f"end up at {{{a}}} and stay",
                       f"eventually {{stay:{a}}} forever", f"settle at {{{a}}} for good", f"{{go:{a}}} and never leave",
                       f"finish at {{{a}}} and do not leave", f"{{go:{a}}} and stay put", f"make {{{a}}} your final stop and stay there",
                       f"reach {{{a}}} and remain there permanently"))


SAYERS: dict[str, Callable] = {
    "visit": _visit, "sequenced_visit": _sequenced, "ordered_visit": _ordered, "strictly_ordered_visit": _strict,
    "fair_visit": _fair_visit, "patrolling": _patrol, "sequenced_patrolling": _seq_patrol,
    "ordered_patrolling": _ordered_patrol, "strictly_ordered_patrolling": _strict_patrol,
    "fair_patrolling": _fair_patrol, "global_avoidance": _avoid, "past_avoidance": _past_avoid,
    "future_avoidance": _future_avoid, "instantaneous_reaction": _instant, "delayed_reaction": _delayed,
    "prompt_reaction": _prompt, "bound_delay": _bound_delay, "wait": _wait, "stay": _stay,
    **{f"{kind}_{k}": _counted(kind, k) for kind in ("at_most", "at_least", "exactly") for k in (1, 2, 3)},
}


# --- more ways to say each pattern (a second voice, mixed half and half with the first) ----
def _names(s):
    return [_np(r) for r in s]


def _arrow(rng, s):
    sep = _pick(rng, (" -> ", " > ", " , then ", " then ", " , ", " to ", " and then "))
    return sep.join(_names(s))


def _x_visit(rng, s):
    lst = _all_of(rng, s)
    return _pick(rng, (f"make sure to stop at {lst}", f"i want {lst} visited", f"{lst} need to be visited",
                       f"drop in on {lst}", f"call at {lst}", f"cover {lst}", f"tour {lst}",
                       f"your destinations are {lst}", f"go see {lst}", f"don't forget to visit {lst}",
                       f"at some point during the mission , visit {lst}", f"hit {lst} at some point",
                       f"be sure to get to {lst} before you finish", f"touch {lst}"))


def _x_sequenced(rng, s):
    if len(s) == 2:
        a, b = s
        return _pick(rng, (f"first {{{a}}} , then {{{b}}}", f"{{{a}}} first , after that {{{b}}}",
                           f"go to {{{a}}} and afterwards to {{{b}}}", f"head to {{{a}}} ; once done , go to {{{b}}}",
                           f"visit {{{a}}} and later {{{b}}}", f"{{{a}}} , followed by {{{b}}}",
                           f"after {{{a}}} , visit {{{b}}}", f"go to {{{a}}} then continue to {{{b}}}",
                           f"make your way to {{{a}}} and from there to {{{b}}}", f"reach {{{b}}} after you have been to {{{a}}}"))
    return _pick(rng, (f"route : {_arrow(rng, s)}", f"go {_arrow(rng, s)}", f"visit {_arrow(rng, s)} in this sequence",
                       f"first {_np(s[0])} , then {' , then '.join(_names(s[1:]))}",
                       f"go to {_np(s[0])} , continue to {' , then to '.join(_names(s[1:]))}"))


def _x_ordered(rng, s):
    a, b = s[0], s[1]
    tail = _pick(rng, ("never visit a place early", "never skip ahead", "do not visit any of them ahead of its turn",
                       "no place may be visited before the one preceding it", "keep strictly to this order",
                       "and never out of turn", "without reaching any of them before the one before it"))
    if len(s) == 2 and rng.random() < 0.6:
        return _pick(rng, (f"visit {{{a}}} before {{{b}}} and never go to {{{b}}} first",
                           f"{{{b}}} only after {{{a}}} , and make sure you get to both",
                           f"go to {{{a}}} and then {{{b}}} , and do not reach {{{b}}} before {{{a}}}",
                           f"get to {{{b}}} eventually , but not until you have visited {{{a}}}",
                           f"go to {{{b}}} but only once you have been to {{{a}}}"))
    return f"{_pick(rng, ('visit', 'go to', 'go through'))} {_arrow(rng, s)} in order , {tail}"


def _x_strict(rng, s):
    once = _pick(rng, ("visiting each of them only once", "with no going back", "without going back to a place",
                       "a single stop at each", "do not revisit any of them", "stopping at each only once",
                       "each one a single time before moving on", "and never return to a place you have left"))
    return f"{_pick(rng, ('visit', 'go to', 'go through'))} {_arrow(rng, s)} in that order , {once}"


def _x_fair(rng, s, forever=False):
    lst = _list(rng, s)
    rule = _pick(rng, ("do not go back to one before visiting the next", "rotate between them",
                       "never return to one before the next has been visited", "in a balanced way",
                       "the same number of times each", "keeping the visits balanced", "taking turns"))
    verb = "patrol" if forever else _pick(rng, ("visit", "go to"))
    return f"{verb} {lst} {_forever(rng) + ' ' if forever else ''}, {rule}"


def _x_patrol(rng, s):
    lst = _all_of(rng, s)
    return _pick(rng, (f"keep coming back to {lst}", f"visit {lst} over and over", f"do laps around {lst}",
                       f"go to {lst} again and again", f"monitor {lst} continuously", f"make repeated visits to {lst}",
                       f"keep touring {lst}", f"routinely visit {lst} forever", f"revisit {lst} endlessly",
                       f"visit {lst} infinitely many times", f"keep checking on {lst} forever",
                       f"patrol {lst} , and keep doing it forever", f"keep an eye on {lst} by visiting them again and again"))


def _x_seq_patrol(rng, s):
    return _pick(rng, (f"loop {_arrow(rng, s)}", f"go {_arrow(rng, s)} and start over , forever",
                       f"keep cycling through {_list(rng, s)} in that order", f"repeat the route {_arrow(rng, s)} forever",
                       f"forever go {_arrow(rng, s)}", f"do laps : {_arrow(rng, s)}",
                       f"patrol the route {_arrow(rng, s)} {_forever(rng)}"))


def _x_avoid(rng, s):
    lst = _list(rng, s, "or")
    both = _list(rng, s, "and")
    return _pick(rng, (f"{both} {'is' if len(s) == 1 else 'are'} forbidden", f"don't go anywhere near {lst}",
                       f"stay clear of {both}", f"avoid {both} at all costs", f"under no circumstances enter {lst}",
                       f"keep your distance from {both}", f"{both} must be avoided",
                       f"make sure you never end up in {lst}", f"do not set foot in {lst}",
                       f"never , ever go to {lst}", f"you are not allowed in {lst}"))


def _x_past(rng, s):
    a, b = s
    return _pick(rng, (f"don't enter {{{a}}} before you have visited {{{b}}}", f"only after visiting {{{b}}} may you enter {{{a}}}",
                       f"{{{a}}} is forbidden until {{{b}}}", f"stay out of {{{a}}} till you have been to {{{b}}}",
                       f"wait until you have been to {{{b}}} before going to {{{a}}}",
                       f"no visiting {{{a}}} until {{{b}}} has been reached", f"keep out of {{{a}}} until after {{{b}}}"))


def _x_future(rng, s):
    a, b = s
    return _pick(rng, (f"once {{{b}}} is visited , {{{a}}} is forbidden",
                       f"after {{{b}}} , stay out of {{{a}}} for the rest of the mission",
                       f"when you have been to {{{b}}} , don't go to {{{a}}} anymore",
                       f"after going to {{{b}}} , never set foot in {{{a}}} again",
                       f"a visit to {{{b}}} means no more visits to {{{a}}} afterwards",
                       f"if you ever reach {{{b}}} , avoid {{{a}}} from then on"))


def _x_counted(kind, k):
    def say(rng, s):
        a = s[0]
        n = _pick(rng, _TIMES[k])
        if kind == "at_most":
            return _pick(rng, (f"{{{a}}} {n} max", f"at most {n} visits to {{{a}}}" if k > 1 else f"at most one visit to {{{a}}}",
                               f"limit yourself to {n} at {{{a}}}", f"never visit {{{a}}} more than {n}",
                               f"go to {{{a}}} no more than {n} during the mission"))
        if kind == "at_least":
            return _pick(rng, (f"visit {{{a}}} a minimum of {n}", f"go to {{{a}}} {n} or more", f"at least {n} visits to {{{a}}}",
                               f"visit {{{a}}} on at least {n.replace('times', 'separate occasions') if 'times' in n else n} ",
                               f"make at least {n} separate visits to {{{a}}}" if "times" not in n else f"make {n} or more trips to {{{a}}}"))
        return _pick(rng, (f"{{{a}}} exactly {n}", f"visit {{{a}}} {n} , not more , not less", f"precisely {n} at {{{a}}}",
                           f"go to {{{a}}} exactly {n} during the mission", f"{n} at {{{a}}} , exactly"))
    return say


def _x_instant(rng, s):
    a, b = s
    return _pick(rng, (f"be in {{{b}}} whenever you are in {{{a}}}", f"whenever you are at {{{a}}} , also be at {{{b}}}",
                       f"while at {{{a}}} you must also be in {{{b}}}", f"being at {{{a}}} requires being in {{{b}}}"))


def _x_delayed(rng, s):
    a, b = s
    return _pick(rng, (f"each time you visit {{{a}}} , visit {{{b}}} later", f"every visit to {{{a}}} must eventually be followed by {{{b}}}",
                       f"always follow a visit to {{{a}}} with a trip to {{{b}}} at some point",
                       f"whenever you've been to {{{a}}} , make sure {{{b}}} comes at some point after"))


def _x_prompt(rng, s):
    a, b = s
    return _pick(rng, (f"immediately after {{{a}}} go to {{{b}}}, every time", f"after every visit to {{{a}}} , go directly to {{{b}}}",
                       f"whenever at {{{a}}} , the very next place must be {{{b}}}", f"from {{{a}}} always go straight to {{{b}}}",
                       f"every time you are at {{{a}}} , be at {{{b}}} right after"))


def _x_bound(rng, s):
    a, b = s
    return _pick(rng, (f"go to {{{b}}} right after {{{a}}} and only right after {{{a}}}",
                       f"be at {{{b}}} next if and only if you are at {{{a}}} now",
                       f"{{{b}}} follows {{{a}}} immediately , and {{{b}}} only ever comes right after {{{a}}}"))


def _x_wait(rng, s):
    a, b = s
    return _pick(rng, (f"hang around {{{a}}} until {{{b}}}", f"stay at {{{a}}} until you get to {{{b}}}",
                       f"remain in {{{a}}} till {{{b}}}", f"wait in {{{a}}} , and only leave for {{{b}}}",
                       f"keep waiting at {{{a}}} until {{{b}}} is reached", f"don't move from {{{a}}} until {{{b}}}"))


def _x_stay(rng, s):
    a = s[0]
    return _pick(rng, (f"end at {{{a}}} and stay", f"finally stay at {{{a}}} forever", f"park at {{{a}}}",
                       f"remain at {{{a}}} indefinitely after reaching it", f"go to {{{a}}} and stay there for good",
                       f"your final destination is {{{a}}} , stay there", f"go to {{{a}}} and don't leave"))


EXTRA: dict[str, Callable] = {
    "visit": _x_visit, "sequenced_visit": _x_sequenced, "ordered_visit": _x_ordered, "strictly_ordered_visit": _x_strict,
    "fair_visit": _x_fair, "fair_patrolling": lambda rng, s: _x_fair(rng, s, True), "patrolling": _x_patrol,
    "sequenced_patrolling": _x_seq_patrol, "global_avoidance": _x_avoid, "past_avoidance": _x_past,
    "future_avoidance": _x_future, "instantaneous_reaction": _x_instant, "delayed_reaction": _x_delayed,
    "prompt_reaction": _x_prompt, "bound_delay": _x_bound, "wait": _x_wait, "stay": _x_stay,
    **{f"{kind}_{k}": _x_counted(kind, k) for kind in ("at_most", "at_least", "exactly") for k in (1, 2, 3)},
}
#: wrappers people put around a task
FRAMES = ("for this mission , {s}", "the drone should {s}", "{s} , thanks", "ok , {s}", "hey robot , {s}",
          "task : {s}", "i'd like you to {s}", "mission : {s}", "robot , {s}", "{s} please", "today , {s}")


def _one(name: str, rng: R, slots) -> str:
    if name in EXTRA and rng.random() < 0.5:
        return EXTRA[name](rng, slots)
    return SAYERS[name](rng, slots)


def say(inst: Instance, rng: R) -> str:
    """One English template (realiser slot language, roles = slot letters) for ``inst``."""
    offset, clauses = 0, []
    for name, n in inst.parts:
        clauses.append(_one(name, rng, SLOTS[offset:offset + n]))
        offset += n
    if len(clauses) == 1:
        return _pick(rng, FRAMES).format(s=clauses[0]) if rng.random() < 0.08 else clauses[0]
    first, second = clauses
    join = _pick(rng, (" , and ", " and ", " , but ", " while you ", " ; ", " . also , ", " , and also ", " , "))
    if join == " while you " and not second.startswith(("avoid", "stay", "keep", "steer", "never")):
        join = " , and "
    if rng.random() < 0.3:  # the avoidance said first ("never enter c , and patrol a and b")
        return f"{second} , {_pick(rng, ('and', 'but', 'and also', ''))} {first}"
    return f"{first}{join}{second}"

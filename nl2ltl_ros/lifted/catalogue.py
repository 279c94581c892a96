"""The robotic-mission pattern catalogue, as LTL over slot letters.

The families and their formulas follow Menghi et al., "Specification Patterns for
Robotic Missions" (IEEE TSE 2019), built on Dwyer et al.'s property patterns: visits
(unordered, sequenced, ordered, strictly ordered, fair), surveillance (patrolling and
its sequenced / ordered / strict / fair variants), avoidance (global, past, future,
at most / at least / exactly k visits), reactions (instantaneous, delayed, prompt,
bound delay), wait and stay, and the conjunctions people say in one breath ("patrol a
and b and never enter c").

One deliberate change from the paper's templates: a *visit* is one stay in a place
(entering, staying any number of steps, leaving), not one time step.  A planned or
flown trajectory is sampled at knots, so a drone inside a room for three knots has
visited it once; the step-counting templates (``G(l -> X(!l W m))``,
``F(l & X F(l ...))``) would call that three visits, and "visit a at most once"
would forbid hovering.  So "after leaving l" is ``l & X !l``, the k-th visit is
``F(l & (l U (!l & ...)))``, and "l only once before m" is ``!l U (l U (!l U m))``.
Every formula is checked against its English definition on random lasso words in
``test/lifted/test_catalogue.py``.

A :class:`Pattern` builds its template for n places over the slot letters ``a``…``e``
(in the order the task needs them); :func:`instances` lists every (pattern, n) the
library carries, with the names the lifted library and domain files use.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

from ..domain.model import SLOT_LETTERS

#: slot letters, in task order; a domain template may use only these and the domain's APs
SLOTS = SLOT_LETTERS
#: the most places one pattern instance names
MAX_PLACES = len(SLOTS)


def _all(parts: Sequence[str]) -> str:
    return parts[0] if len(parts) == 1 else " & ".join(f"({p})" for p in parts)


def _seq(s: Sequence[str]) -> str:
    """F(s1 & F(s2 & … F sn))."""
    out = f"F {s[-1]}"
    for x in reversed(s[:-1]):
        out = f"F({x} & {out})"
    return out


def _weak_until(x: str, y: str) -> str:
    """x W y, in the core's operators."""
    return f"(({x}) U {y}) | G({x})"


def _left(x: str) -> str:
    """The step at which a stay in x ends (x now, not x next)."""
    return f"({x} & X !{x})"


def _visits(x: str, k: int) -> str:
    """At least k separate stays in x."""
    out = f"F {x}"
    for _ in range(k - 1):
        out = f"F({x} & ({x} U (!{x} & {out})))"
    return out


def visit(s):
    return _all([f"F {x}" for x in s])


def sequenced_visit(s):
    return _seq(s)


def _not_before(s):
    return [f"!{s[i + 1]} U {s[i]}" for i in range(len(s) - 1)]


def ordered_visit(s):
    return _all([_seq(s), *_not_before(s)])


def strictly_ordered_visit(s):
    once = [f"!{s[i]} U ({s[i]} U (!{s[i]} U {s[i + 1]}))" for i in range(len(s) - 1)]
    return _all([ordered_visit(s), *once])


def _fair(s):
    n = len(s)
    return [f"G({_left(s[i])} -> X({_weak_until('!' + s[i], s[(i + 1) % n])}))" for i in range(n)]


def fair_visit(s):
    return _all([visit(s), *_fair(s)])


def patrolling(s):
    return _all([f"G F {x}" for x in s])


def sequenced_patrolling(s):
    return f"G({_seq(s)})"


def ordered_patrolling(s):
    n = len(s)
    back = [f"G({_left(s[(i + 1) % n])} -> X(!{s[(i + 1) % n]} U {s[i]}))" for i in range(n)]
    return _all([sequenced_patrolling(s), *_not_before(s), *back])


def strictly_ordered_patrolling(s):
    n = len(s)
    once = [f"G({_left(s[i])} -> X(!{s[i]} U {s[(i + 1) % n]}))" for i in range(n)]
    return _all([ordered_patrolling(s), *once])


def fair_patrolling(s):
    return _all([patrolling(s), *_fair(s)])


def global_avoidance(s):
    return _all([f"G !{x}" for x in s])


def past_avoidance(s):          # a: avoided, b: what ends the avoidance
    return f"!{s[0]} U {s[1]}"


def future_avoidance(s):        # a: avoided, b: the trigger
    return f"G({s[1]} -> G !{s[0]})"


def at_most(k):
    return lambda s: f"!({_visits(s[0], k + 1)})"


def at_least(k):
    return lambda s: _visits(s[0], k)


def exactly(k):
    return lambda s: f"{_visits(s[0], k)} & !({_visits(s[0], k + 1)})"


def instantaneous_reaction(s):  # a: stimulus, b: reaction
    return f"G({s[0]} -> {s[1]})"


def delayed_reaction(s):
    return f"G({s[0]} -> F {s[1]})"


def prompt_reaction(s):
    return f"G({s[0]} -> X {s[1]})"


def bound_delay(s):             # a now exactly when b next: G(a <-> X b)
    return f"G(({s[0]} -> X {s[1]}) & (X {s[1]} -> {s[0]}))"


def wait(s):                    # stay at a until b
    return f"{s[0]} U {s[1]}"


def stay(s):
    return f"F G {s[0]}"


@dataclass(frozen=True)
class Pattern:
    name: str
    family: str                              # visit | surveillance | avoidance | reaction | wait | stay
    places: tuple[int, ...]                  # how many places an instance may name
    build: Callable[[Sequence[str]], str]    # slot letters (task order) -> infix template
    definition: str                          # the English definition the test checks against
    example: str                             # a command, for the README's table

    def template(self, n: int) -> str:
        if n not in self.places:
            raise ValueError(f"pattern {self.name!r} takes {self.places} places, not {n}")
        return self.build(SLOTS[:n])

    def instance_name(self, n: int) -> str:
        return self.name if len(self.places) == 1 else f"{self.name}_{n}"


#: the catalogue, family by family
CATALOGUE: tuple[Pattern, ...] = (
    Pattern("visit", "visit", (1, 2, 3, 4, 5), visit, "visit every place, in any order",
            "go to the pier, the chapel and the lighthouse in any order"),
    Pattern("sequenced_visit", "visit", (2, 3, 4, 5), sequenced_visit,
            "visit the places one after another (a later one may also be passed earlier)",
            "go to the pier and then to the chapel"),
    Pattern("ordered_visit", "visit", (2, 3, 4, 5), ordered_visit,
            "visit the places in order, never reaching one before the one it follows",
            "visit the pier, then the chapel, but not the chapel before the pier"),
    Pattern("strictly_ordered_visit", "visit", (2, 3, 4, 5), strictly_ordered_visit,
            "visit in order, each place in one single stay before the next",
            "go to the pier exactly once and only then to the chapel"),
    Pattern("fair_visit", "visit", (2, 3, 4), fair_visit,
            "visit every place; after leaving one, visit the next before returning (as often each)",
            "visit the pier and the chapel equally often"),
    Pattern("patrolling", "surveillance", (1, 2, 3, 4, 5), patrolling,
            "keep visiting every place forever, in any order",
            "keep going back to the pier and the chapel forever"),
    Pattern("sequenced_patrolling", "surveillance", (2, 3, 4, 5), sequenced_patrolling,
            "forever repeat the sequence of places",
            "patrol the pier, the chapel and the lighthouse in that order, over and over"),
    Pattern("ordered_patrolling", "surveillance", (2, 3, 4), ordered_patrolling,
            "patrol in order: never a place before its predecessor, first time and every round",
            "patrol the pier then the chapel, never the chapel before the pier"),
    Pattern("strictly_ordered_patrolling", "surveillance", (2, 3, 4), strictly_ordered_patrolling,
            "patrol in strict order: each place once per round, in order",
            "circle pier, chapel, pier, chapel forever, each once per round"),
    Pattern("fair_patrolling", "surveillance", (2, 3, 4), fair_patrolling,
            "patrol every place forever, visiting them equally often",
            "patrol the pier and the chapel, visiting both equally often"),
    Pattern("global_avoidance", "avoidance", (1, 2, 3, 4, 5), global_avoidance,
            "never visit any of the places", "never go near the pier or the chapel"),
    Pattern("past_avoidance", "avoidance", (2,), past_avoidance,
            "stay out of the first place until the second is reached",
            "do not enter the pier until you have been to the chapel"),
    Pattern("future_avoidance", "avoidance", (2,), future_avoidance,
            "once the second place is visited, never visit the first again",
            "after you visit the chapel, never go to the pier again"),
    *(Pattern(f"at_most_{k}", "avoidance", (1,), at_most(k), f"visit the place at most {k} time(s)",
              f"visit the pier at most {word} ") for k, word in ((1, "once"), (2, "twice"), (3, "three times"))),
    *(Pattern(f"at_least_{k}", "avoidance", (1,), at_least(k), f"visit the place at least {k} times",
              f"visit the pier at least {word}") for k, word in ((2, "twice"), (3, "three times"))),
    *(Pattern(f"exactly_{k}", "avoidance", (1,), exactly(k), f"visit the place exactly {k} time(s)",
              f"visit the pier {word}") for k, word in ((1, "exactly once"), (2, "exactly twice"),
                                                        (3, "exactly three times"))),
    Pattern("instantaneous_reaction", "reaction", (2,), instantaneous_reaction,
            "whenever in the first place, be in the second too", "whenever you are on the pier, be at the chapel too"),
    Pattern("delayed_reaction", "reaction", (2,), delayed_reaction,
            "every visit to the first place is followed, some time later, by the second",
            "every time you pass the pier, go to the chapel afterwards"),
    Pattern("prompt_reaction", "reaction", (2,), prompt_reaction,
            "whenever in the first place, be in the second at the next step",
            "right after each visit to the pier, be at the chapel"),
    Pattern("bound_delay", "reaction", (2,), bound_delay,
            "be in the second place at the next step exactly when in the first now",
            "be at the chapel right after the pier, and only then"),
    Pattern("wait", "wait", (2,), wait, "stay in the first place until the second holds",
            "wait at the pier until you can go to the chapel"),
    Pattern("stay", "stay", (1,), stay, "eventually reach the place and stay there forever",
            "go to the pier and stay there"),
)

#: positive patterns that combine with global avoidance of the other places
COMBINABLE = ("visit", "sequenced_visit", "ordered_visit", "patrolling", "sequenced_patrolling")


def pattern(name: str) -> Pattern:
    for p in CATALOGUE:
        if p.name == name:
            return p
    raise KeyError(name)


@dataclass(frozen=True)
class Instance:
    name: str                 # library / domain-file name, e.g. ordered_visit_3
    family: str
    template: str             # infix over slot letters, in task order
    parts: tuple              # ((pattern name, n), ...): one, or two for a combination

    @property
    def places(self) -> int:
        return sum(n for _, n in self.parts)


def combination(first: str, m: int, avoided: int) -> Instance:
    """``first`` over the first m slots and global avoidance of the next ``avoided``."""
    p, g = pattern(first), pattern("global_avoidance")
    tpl = f"({p.build(SLOTS[:m])}) & ({g.build(SLOTS[m:m + avoided])})"
    return Instance(f"{p.instance_name(m)}+avoid_{avoided}", "combination", tpl, ((first, m), ("global_avoidance", avoided)))


def pair(first: Instance, second: Instance) -> Instance:
    """Two single-pattern instances said together: ``second``'s slots follow ``first``'s."""
    from ..ltl.ast import Atom, substitute
    from ..ltl.infix import parse_infix, print_infix

    shift = {s: Atom(SLOTS[first.places + i]) for i, s in enumerate(SLOTS[:second.places])}
    moved = print_infix(substitute(parse_infix(second.template), shift))
    return Instance(f"{first.name}+{second.name}", "combination", f"({first.template}) & ({moved})",
                    first.parts + second.parts)


def instances() -> tuple[Instance, ...]:
    """Every catalogue instance the library carries: each pattern at each allowed n, and the
    combinations of a positive pattern with global avoidance, five places at most."""
    out = [Instance(p.instance_name(n), p.family, p.template(n), ((p.name, n),)) for p in CATALOGUE for n in p.places]
    for name in COMBINABLE:
        for m in pattern(name).places:
            for avoided in range(1, MAX_PLACES - m + 1):
                out.append(combination(name, m, avoided))
    return tuple(out)

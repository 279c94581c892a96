"""Which lifted formulas a target domain allows: its own structures, lifted.

A domain file lists its LTL structures, and a per-domain model can only answer
with them (trie decoding).  The lifted translator keeps that promise without
training on the domain: a command naming k things is decoded among the
domain's structures with k atoms, their atoms renamed onto the first k
placeholders in every order.  The datasets disagree on conventions (drone's
"go to a without b" is ``F(a & !b)``, cleanup's is ``F a & G !b``), and only the
domain file can say which one it means.

A structure may also name fixed APs (pick's ``G((scan U !a) & F a)``): when the
command names only the slots, the fixed APs take the next placeholders, which
are grounded to them implicitly.  A domain without a structure for k atoms
gets the whole library for k (so a command beyond the file's structures still
gets an answer).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Sequence

from ..domain import Domain
from ..ltl.ast import Atom, Formula, ac_key, atoms, substitute
from .patterns import MAX_REFERENCES, PLACEHOLDERS, lifted_domain


@dataclass(frozen=True)
class AllowedLifted:
    formulas: tuple[Formula, ...]                                 # lifted formulas, over placeholders
    implicit: dict = field(default_factory=dict)                  # formula → {placeholder: fixed AP}
    from_domain: bool = True                                      # False: the library fallback


def allowed_lifted(domain: Domain, k: int) -> AllowedLifted:
    """The lifted formulas ``domain`` allows for a command naming ``k`` things."""
    out: dict[Formula, dict[str, str]] = {}
    for s in domain.structures:
        slots = list(s.placeholders)
        fixed = sorted(atoms(s.template) - set(slots))
        if len(slots) + len(fixed) == k:  # every atom named in the command (fixed ones too)
            for perm in itertools.permutations(PLACEHOLDERS[:k]):
                out.setdefault(substitute(s.template, {n: Atom(p) for n, p in zip(slots + fixed, perm)}), {})
        if fixed and len(slots) == k and k + len(fixed) <= MAX_REFERENCES:  # fixed APs left implicit
            extra = PLACEHOLDERS[k : k + len(fixed)]
            for perm in itertools.permutations(PLACEHOLDERS[:k]):
                ren = {n: Atom(p) for n, p in zip(slots, perm)}
                ren.update({n: Atom(p) for n, p in zip(fixed, extra)})
                out.setdefault(substitute(s.template, ren), dict(zip(extra, fixed)))
    if not out:
        return AllowedLifted(lifted_domain(k).formulas, {}, from_domain=False)
    return AllowedLifted(tuple(out), out)


@lru_cache(maxsize=65536)
def _implies(g: Formula, f: Formula) -> bool:
    from ..ltl.spot_bridge import to_spot

    import spot

    return bool(spot.contains(to_spot(f), to_spot(g)))  # every trace of g is one of f


#: Spot inclusion checks one refinement search may make (~4 ms each).  Candidates are first
#: filtered by their truth on a fixed set of lasso words (a formula implied by another is true
#: wherever it is), so Spot only confirms; a search that runs out finds nothing, which makes the
#: answer ``clarify``: never a wrong ``ok``.
CHECK_BUDGET = 200


def _lassos() -> tuple:
    import random

    rng = random.Random(0)
    out = []
    for _ in range(24):
        n = rng.randint(2, 9)
        word = []
        for _ in range(n):
            u = rng.random()
            word.append(frozenset() if u < 0.15 else frozenset(rng.sample(PLACEHOLDERS, 1 if u < 0.9 else 2)))
        out.append((tuple(word), rng.randrange(n)))
    return tuple(out)


_LASSOS = _lassos()


@lru_cache(maxsize=65536)
def _fingerprint(f: Formula) -> tuple:
    from ..ltl.trace import evaluate

    return tuple(evaluate(f, w, loop) for w, loop in _LASSOS)


def _may_imply(g: Formula, f: Formula) -> bool:
    return all(b or not a for a, b in zip(_fingerprint(g), _fingerprint(f)))


@lru_cache(maxsize=65536)
def _shape(f: Formula) -> tuple:
    """f with its atoms erased, up to the order of & / | operands."""
    return ac_key(substitute(f, {a: Atom("_") for a in atoms(f)}))


@lru_cache(maxsize=65536)
def _key(f: Formula) -> tuple:
    return ac_key(f)


def refinements(f: Formula, allowed: Sequence[Formula], split: bool = False, budget: int = CHECK_BUDGET,
                stronger: bool = True):
    """The allowed formulas that say what ``f`` says: the equivalent ones first, then the
    ones that imply it (satisfying them satisfies ``f``), each group in ``allowed``'s order.
    A domain that writes "go to a without b" as ``F a & G !b`` refines the library's
    ``F(a & !b)``; ``F(a & F b)`` does not.  ``split``: the two groups as a pair.

    Formulas equal to ``f`` up to the order of & / | operands are equivalent without asking
    Spot; ``stronger=False`` looks for equivalents only and stops at such a match.  Others must
    agree with ``f`` on a fixed set of lasso words (be true only where it is), and Spot is asked
    about at most ``budget`` of those, same shape first."""
    key = _key(f)
    same = [g for g in allowed if _key(g) == key]
    if same and not stronger:
        return (same, []) if split else same
    shape, mark = _shape(f), _fingerprint(f)
    rest = [g for g in allowed if _key(g) != key and (
        _may_imply(g, f) if stronger else _fingerprint(g) == mark)]
    rest.sort(key=lambda g: _shape(g) != shape)
    checked = set(rest[:max(0, budget)])
    implied = [g for g in allowed if _key(g) == key or (g in checked and _implies(g, f))]
    equal = [g for g in implied if _key(g) == key or _implies(f, g)]
    strong = [g for g in implied if g not in equal]
    return (equal, strong) if split else equal + strong

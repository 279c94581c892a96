"""A task domain: its atomic propositions, LTL structures and syntaxes.

A domain is data (``config/domains/<name>.yaml``, see :mod:`.loader`); this
module is the typed value the rest of the project works with.  It knows how to
read and write a formula in every syntax the domain uses (:class:`Syntax`) and
enumerates its formula set (structures × AP assignments, paper §IV-A).
"""

from __future__ import annotations

import enum
import itertools
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Mapping, Optional

from ..ltl.ast import Atom, Binary, Formula, Unary, atoms, substitute
from ..ltl.canonical import CanonicalStyle, parse_canonical, print_canonical
from ..ltl.errors import LTLSyntaxError
from ..ltl.grammar import OP_SPECS
from ..ltl.incremental import canonical_start, infix_start, prefix_start
from ..ltl.infix import InfixStyle, parse_infix, print_infix
from ..ltl.prefix import parse_prefix, print_prefix
from ..ltl.spot_bridge import to_spot_string


#: the slot letters a structure template may use besides the domain's APs, in task order
SLOT_LETTERS = ("a", "b", "c", "d", "e")


class Syntax(str, enum.Enum):
    """Surface syntaxes.  ``RAW`` is whichever the domain's dataset uses."""

    INFIX = "infix"
    PREFIX = "prefix"
    CANONICAL = "canonical"
    SPOT = "spot"
    RAW = "raw"


@dataclass(frozen=True)
class AtomicProposition:
    """One AP: ``name`` (identifier in formulas), ``phrase`` (its canonical-form
    words), ``letter`` (prefix-notation token, where the dataset uses one),
    ``descriptions`` (English referring expressions for synthesis) and
    ``tags`` (groups that structure fills can range over) and ``actions``
    (imperative verb phrases that achieve it, for APs that are not plain
    places, e.g. "push the chair into the blue room"; used by synthesis)."""

    name: str
    phrase: str
    letter: Optional[str] = None
    descriptions: tuple[str, ...] = ()
    tags: tuple[str, ...] = ()
    actions: tuple[str, ...] = ()


@dataclass(frozen=True)
class Structure:
    """An LTL structure: a template over placeholders, e.g. ``F(a & F b)``.

    ``fills`` lists assignment blocks, each mapping a placeholder to the APs it
    ranges over; the formulas of the structure are the union over blocks of
    the Cartesian product (placeholders pairwise distinct when ``distinct``).
    ``english`` holds human back-translation templates (``{a}`` placeholders).
    """

    name: str
    template_text: str
    template: Formula
    placeholders: tuple[str, ...]
    fills: tuple[Mapping[str, tuple[str, ...]], ...]
    distinct: bool = True
    english: tuple[str, ...] = ()

    def assignments(self) -> list[dict[str, str]]:
        out, seen = [], set()
        for block in self.fills:
            pools = [block[p] for p in self.placeholders]
            for combo in itertools.product(*pools):
                if self.distinct and len(set(combo)) < len(combo):
                    continue
                if combo not in seen:
                    seen.add(combo)
                    out.append(dict(zip(self.placeholders, combo)))
        return out

    def instantiate(self, assignment: Mapping[str, str]) -> Formula:
        return substitute(self.template, {p: Atom(a) for p, a in assignment.items()})

    def match(self, f: Formula) -> Optional[dict[str, str]]:
        """The assignment that makes this structure ``f`` (None if none does): the template
        walked against ``f`` node by node, each placeholder bound to one atom, then checked
        against the fills.  Linear in the formula, so membership never needs the formula set
        (which a 5-slot structure over 8 APs makes 6,720 formulas long)."""
        binding: dict[str, str] = {}
        todo = [(self.template, f)]
        while todo:
            t, g = todo.pop()
            if isinstance(t, Atom) and t.name in self.placeholders:
                if not isinstance(g, Atom) or binding.setdefault(t.name, g.name) != g.name:
                    return None
            elif type(t) is not type(g):
                return None
            elif isinstance(t, Unary):
                if t.op is not g.op:
                    return None
                todo.append((t.operand, g.operand))
            elif isinstance(t, Binary):
                if t.op is not g.op:
                    return None
                todo.extend(((t.left, g.left), (t.right, g.right)))
            elif t != g:
                return None
        if self.distinct and len(set(binding.values())) < len(binding):
            return None
        if any(all(binding[p] in block[p] for p in self.placeholders) for block in self.fills):
            return binding
        return None


@dataclass(frozen=True)
class Domain:
    name: str
    description: str
    aps: tuple[AtomicProposition, ...]
    structures: tuple[Structure, ...]
    raw_syntax: Syntax
    infix_style: InfixStyle = InfixStyle()
    canonical_style: CanonicalStyle = CanonicalStyle()
    #: other names people give an attribute value the APs say ("red" → "orange", "pink"),
    #: as (word, names) pairs; synthesis sometimes says a name for the word (synthesis/names.py)
    value_names: tuple[tuple[str, tuple[str, ...]], ...] = ()
    path: Optional[Path] = field(default=None, compare=False)

    # --- lookup -----------------------------------------------------------
    @cached_property
    def atom_names(self) -> tuple[str, ...]:
        return tuple(ap.name for ap in self.aps)

    def ap(self, name: str) -> AtomicProposition:
        for ap in self.aps:
            if ap.name == name:
                return ap
        raise KeyError(f"domain {self.name!r} has no atomic proposition {name!r}")

    @cached_property
    def letters(self) -> dict[str, str]:
        """Prefix letter → atom name."""
        return {ap.letter: ap.name for ap in self.aps if ap.letter}

    def structure(self, name: str) -> Structure:
        for s in self.structures:
            if s.name == name:
                return s
        raise KeyError(f"domain {self.name!r} has no structure {name!r}")

    # --- syntaxes ---------------------------------------------------------
    def resolve(self, syntax: Syntax | str) -> Syntax:
        syntax = Syntax(syntax)
        return self.raw_syntax if syntax is Syntax.RAW else syntax

    def parse(self, text: str, syntax: Syntax | str = Syntax.RAW) -> Formula:
        """Parse ``text``; every atom must be one of this domain's APs."""
        syntax = self.resolve(syntax)
        if syntax is Syntax.CANONICAL:
            return parse_canonical(text, self.canonical_style)
        if syntax is Syntax.PREFIX:
            return parse_prefix(text, self.letters, strict=True)
        return parse_infix(text, known_atoms=self.atom_names)

    def parse_any(self, text: str) -> tuple[Formula, Syntax]:
        """Try the domain's syntaxes in turn (raw first); the first that parses wins.
        On failure the error of the raw syntax is raised."""
        order = [self.raw_syntax] + [s for s in (Syntax.INFIX, Syntax.PREFIX, Syntax.CANONICAL) if s is not self.raw_syntax]
        first_error: Optional[LTLSyntaxError] = None
        for s in order:
            try:
                return self.parse(text, s), s
            except LTLSyntaxError as e:
                first_error = first_error or e
        assert first_error is not None
        raise first_error

    def print(self, f: Formula, syntax: Syntax | str = Syntax.RAW) -> str:
        syntax = self.resolve(syntax)
        if syntax is Syntax.CANONICAL:
            return print_canonical(f, self.canonical_style)
        if syntax is Syntax.PREFIX:
            return print_prefix(f, {ap.name: ap.letter for ap in self.aps if ap.letter})
        if syntax is Syntax.SPOT:
            return to_spot_string(f)
        return print_infix(f, self.infix_style)

    def grammar_start(self, syntax: Syntax | str = Syntax.RAW):
        """Incremental recogniser (:mod:`nl2ltl_ros.ltl.incremental`) of every
        well-formed formula over this domain's APs, word by word, in ``syntax``."""
        syntax = self.resolve(syntax)
        if syntax is Syntax.CANONICAL:
            return canonical_start(self.canonical_style)
        if syntax is Syntax.PREFIX:
            return prefix_start(self.letters)
        if syntax is Syntax.SPOT:
            raise ValueError("the spot syntax has no word-level recogniser; use infix")
        return infix_start(self.atom_names, {op: self.infix_style.symbol(op) for op in OP_SPECS})

    # --- the formula set --------------------------------------------------
    @cached_property
    def formulas(self) -> tuple[Formula, ...]:
        """All formulas of the domain (structures × assignments), in order, no repeats."""
        seen: dict[Formula, None] = {}
        for s in self.structures:
            for a in s.assignments():
                seen.setdefault(s.instantiate(a), None)
        return tuple(seen)

    @cached_property
    def formula_set(self) -> frozenset[Formula]:
        return frozenset(self.formulas)

    def contains(self, f: Formula) -> bool:
        """Is ``f`` one of the domain's formulas?  (By matching structures, not by the set.)"""
        return any(s.match(f) is not None for s in self.structures)

    def structure_of(self, f: Formula) -> Optional[Structure]:
        """The first structure that generates ``f`` (None if none does)."""
        return self._structure_index.get(f)

    @cached_property
    def _structure_index(self) -> dict[Formula, Structure]:
        idx: dict[Formula, Structure] = {}
        for s in self.structures:
            for a in s.assignments():
                idx.setdefault(s.instantiate(a), s)
        return idx

    def check_atoms(self, f: Formula) -> None:
        unknown = sorted(atoms(f) - set(self.atom_names))
        if unknown:
            raise KeyError(f"domain {self.name!r} has no atomic proposition {unknown[0]!r}")

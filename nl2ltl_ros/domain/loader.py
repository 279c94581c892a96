"""Load domains from YAML (``config/domains/<name>.yaml``).

File format (every key but ``name``, ``atomic_propositions`` and
``structures`` is optional)::

    name: cleanup
    description: Cleanup World navigation (Gopalan et al. 2018)
    raw_syntax: prefix            # the dataset's LTL syntax: infix | prefix
    infix_style:                  # printer conventions, see ltl.infix.InfixStyle
      symbols: {not: "~"}
      bracket_unary_operand: true
      bare_negated_atom_under: [and]
      bracket_atom_operands_of: [until]
    canonical:
      words: {globally: always}   # operator → canonical word
      bare_root_unary_atom: true  # ``finally go to the blue room`` at top level
    value_names:                  # other names of a value the APs' words say (synthesis)
      red: [orange, pink]
    atomic_propositions:
      - {name: blue_room, letter: B, phrase: go to the blue room,
         descriptions: [the blue room], tags: [room]}
    structures:
      - name: sequence
        template: "F(a & F b)"    # infix; atoms that are not APs are placeholders
        fill:                     # optional; default: every placeholder over all APs
          - {a: room, b: room}    # a tag, or a list of AP names
          - {a: [red_room], b: [blue_room_with_chair]}
        distinct: true
        english: ["go to {a} and then to {b}"]

A new domain is a new file; no code changes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Union

import yaml

from ..ltl.ast import atoms
from ..ltl.canonical import CanonicalStyle
from ..ltl.errors import LTLSyntaxError
from ..ltl.grammar import Op
from ..ltl.infix import InfixStyle, parse_infix
from ..resources import config_dir
from .model import SLOT_LETTERS, AtomicProposition, Domain, Structure, Syntax


class DomainError(ValueError):
    """A domain that does not exist or whose file is malformed."""


def domains_dir() -> Path:
    return config_dir() / "domains"


def list_domains() -> list[str]:
    return sorted(p.stem for p in domains_dir().glob("*.yaml"))


_CACHE: dict[Path, Domain] = {}


def load_domain(name_or_path: Union[str, Path]) -> Domain:
    """A domain by name (``drone``) or by path to its YAML file (cached).  ``lifted`` is the
    built-in pattern library over placeholders (:mod:`nl2ltl_ros.lifted.patterns`)."""
    if str(name_or_path) == "lifted":
        from ..lifted.patterns import lifted_domain

        return lifted_domain()
    p = Path(name_or_path)
    if p.suffix not in (".yaml", ".yml"):
        p = domains_dir() / f"{name_or_path}.yaml"
        if not p.is_file():
            raise DomainError(f"unknown domain {str(name_or_path)!r}; known: {', '.join(list_domains())}")
    p = p.resolve()
    if p not in _CACHE:
        try:
            data = yaml.safe_load(p.read_text(encoding="utf-8"))
        except (OSError, yaml.YAMLError) as e:
            raise DomainError(f"cannot read domain file {p}: {e}") from e
        _CACHE[p] = domain_from_dict(data, path=p)
    return _CACHE[p]


def _ops(names: Any, where: str) -> frozenset:
    try:
        return frozenset(Op[n.upper()] for n in names or [])
    except KeyError as e:
        raise DomainError(f"{where}: unknown operator {e}") from None


def domain_from_dict(data: dict, *, path: Path | None = None) -> Domain:
    where = str(path or "domain")
    if not isinstance(data, dict):
        raise DomainError(f"{where}: expected a mapping at top level")
    for key in ("name", "atomic_propositions", "structures"):
        if key not in data:
            raise DomainError(f"{where}: missing key {key!r}")
    aps = []
    for i, a in enumerate(data["atomic_propositions"]):
        if "name" not in a or "phrase" not in a:
            raise DomainError(f"{where}: atomic_propositions[{i}] needs 'name' and 'phrase'")
        aps.append(AtomicProposition(
            name=str(a["name"]), phrase=" ".join(str(a["phrase"]).split()),
            letter=str(a["letter"]) if a.get("letter") is not None else None,
            descriptions=tuple(a.get("descriptions") or ()), tags=tuple(a.get("tags") or ()),
            actions=tuple(a.get("actions") or ()),
        ))
    names = [a.name for a in aps]
    if len(set(names)) != len(names):
        raise DomainError(f"{where}: duplicate AP names")
    letters = [a.letter for a in aps if a.letter]
    if len(set(letters)) != len(letters):
        raise DomainError(f"{where}: duplicate AP letters")
    phrases = [a.phrase for a in aps]
    if len(set(phrases)) != len(phrases):
        raise DomainError(f"{where}: duplicate AP phrases")

    ist = data.get("infix_style") or {}
    symbols = {Op[k.upper()]: v for k, v in (ist.get("symbols") or {}).items()}
    infix_style = InfixStyle(
        symbols=symbols,
        bracket_unary_operand=bool(ist.get("bracket_unary_operand", True)),
        bare_negated_atom_under=_ops(ist.get("bare_negated_atom_under"), where),
        bracket_atom_operands_of=_ops(ist.get("bracket_atom_operands_of"), where),
    )
    can = data.get("canonical") or {}
    words = {Op[k.upper()]: v for k, v in (can.get("words") or {}).items()}
    canonical_style = CanonicalStyle(
        op_words=words,
        constant_words={v == "true": w for v, w in (can.get("constants") or {}).items()},
        phrases={a.name: a.phrase for a in aps},
        bare_root_unary_atom=bool(can.get("bare_root_unary_atom", False)),
    )
    for a in aps:
        first = a.phrase.split()[0]
        if first in ("(", ")", ","):
            raise DomainError(f"{where}: AP phrase {a.phrase!r} may not start with punctuation")

    structures = tuple(_structure(s, aps, where) for s in data["structures"])
    return Domain(
        name=str(data["name"]), description=str(data.get("description", "")), aps=tuple(aps),
        structures=structures, raw_syntax=Syntax(data.get("raw_syntax", "infix")),
        infix_style=infix_style, canonical_style=canonical_style,
        value_names=_value_names(data.get("value_names"), aps, where), path=path,
    )


def _value_names(spec: Any, aps: list[AtomicProposition], where: str) -> tuple:
    """``value_names`` checked: each key a word the APs say, each name a new word or words
    that no AP says (else "red: [blue]" would make two APs one) and no other key names."""
    if spec is None:
        return ()
    if not isinstance(spec, dict) or not spec:
        raise DomainError(f"{where}: value_names must be a mapping of a word to a list of its other names")
    said = {w for a in aps for t in (a.phrase, *a.descriptions, *a.actions) for w in t.lower().split()}
    out, seen = [], set(map(str, spec))
    for word, names in spec.items():
        word = str(word)
        if word not in said:
            raise DomainError(f"{where}: value_names: no AP says {word!r}")
        if isinstance(names, str) or not isinstance(names, list) or not names:
            raise DomainError(f"{where}: value_names: {word!r} needs a list of names")
        clean = []
        for n in names:
            n = " ".join(str(n).lower().split())
            if not n or not all(w.isalpha() for w in n.split()):
                raise DomainError(f"{where}: value_names: {word!r}: name {n!r} must be words")
            if n in seen or set(n.split()) & said:
                raise DomainError(f"{where}: value_names: {word!r}: name {n!r} is already a word of the domain")
            seen.add(n)
            clean.append(n)
        out.append((word, tuple(clean)))
    return tuple(out)


def _structure(s: dict, aps: list[AtomicProposition], where: str) -> Structure:
    name = s.get("name")
    if not name or "template" not in s:
        raise DomainError(f"{where}: each structure needs 'name' and 'template'")
    try:
        template = parse_infix(str(s["template"]))
    except LTLSyntaxError as e:
        raise DomainError(f"{where}: structure {name!r}: {e}") from None
    ap_names = [a.name for a in aps]
    placeholders = tuple(sorted(atoms(template) - set(ap_names)))
    # an atom that is neither a slot letter nor an AP is a typo ("Fa" for "F a"), not a new slot
    stray = [p for p in placeholders if p not in SLOT_LETTERS]
    if stray:
        raise DomainError(f"{where}: structure {name!r}: template atom {stray[0]!r} is neither a slot letter "
                          f"({', '.join(SLOT_LETTERS)}) nor an AP of the domain")

    def pool(spec: Any) -> tuple[str, ...]:
        if isinstance(spec, str):
            members = tuple(a.name for a in aps if spec in a.tags)
            if not members:
                raise DomainError(f"{where}: structure {name!r}: no AP is tagged {spec!r}")
            return members
        unknown = [n for n in spec if n not in ap_names]
        if unknown:
            raise DomainError(f"{where}: structure {name!r}: unknown AP {unknown[0]!r}")
        return tuple(spec)

    blocks = s.get("fill") or [{}]
    fills = []
    for b in blocks:
        extra = set(b) - set(placeholders)
        if extra:
            raise DomainError(f"{where}: structure {name!r}: fill names non-placeholder {sorted(extra)[0]!r}")
        fills.append({p: pool(b[p]) if p in b else tuple(ap_names) for p in placeholders})
    return Structure(
        name=str(name), template_text=str(s["template"]), template=template,
        placeholders=placeholders, fills=tuple(fills), distinct=bool(s.get("distinct", True)),
        english=tuple(s.get("english") or ()),
    )

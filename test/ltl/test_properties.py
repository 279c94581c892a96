"""Property-based tests: print→parse round trips, and parsers on junk."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import (
    Atom, Binary, Constant, LTLSyntaxError, equivalent, Op, Unary, parse_canonical, parse_infix, parse_prefix,
    print_canonical, print_infix, print_prefix,
)
from nl2ltl_ros.ltl.grammar import BINARY_OPS, UNARY_OPS

DOMAINS = {n: load_domain(n) for n in ("drone", "cleanup", "pick")}


def formulas(atom_names, allow_next=True):
    unary = [op for op in UNARY_OPS if allow_next or op is not Op.NEXT]
    leaves = st.one_of(st.sampled_from(sorted(atom_names)).map(Atom), st.booleans().map(Constant))
    return st.recursive(
        leaves,
        lambda sub: st.one_of(
            st.builds(Unary, st.sampled_from(unary), sub),
            st.builds(Binary, st.sampled_from(BINARY_OPS), sub, sub),
        ),
        max_leaves=12,
    )


@st.composite
def domain_formula(draw):
    name = draw(st.sampled_from(sorted(DOMAINS)))
    dom = DOMAINS[name]
    # Cleanup's letter X shadows the next operator in its prefix syntax
    f = draw(formulas(dom.atom_names, allow_next="X" not in dom.letters))
    return dom, f


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(domain_formula(), st.sampled_from(["infix", "prefix", "canonical", "spot"]))
def test_domain_print_parse_round_trip(df, syntax):
    dom, f = df
    if syntax == "prefix" and not dom.letters:
        return
    text = dom.print(f, syntax)
    if syntax == "spot":  # Spot simplifies trivially (!false = true, FFa = Fa): compare meaning
        assert equivalent(dom.parse(text, "infix"), f)
    else:
        assert dom.parse(text, syntax) == f


@settings(max_examples=300, deadline=None)
@given(formulas(["a", "b", "c_d", "X", "true_ish"]))
def test_generic_round_trip(f):
    assert parse_infix(print_infix(f)) == f
    assert parse_canonical(print_canonical(f)) == f
    names = {"a", "b", "c_d", "true_ish"}
    if all(g.name in names for g in _atoms(f)):
        assert parse_prefix(print_prefix(f)) == f


def _atoms(f):
    from nl2ltl_ros.ltl import subformulas

    return [g for g in subformulas(f) if isinstance(g, Atom)]


VOCAB = ["(", ")", ",", "&", "|", "!", "~", "U", "F", "G", "X", "->", "finally", "and", "not",
         "until", "always", "the", "blue", "room", "landmark", "1", "B", "R", "true", "\"", "a"]


@settings(max_examples=500, deadline=None)
@given(st.one_of(st.text(max_size=60), st.lists(st.sampled_from(VOCAB), max_size=20).map(" ".join)))
def test_parsers_raise_only_syntax_errors_on_junk(text):
    parsers = [parse_infix, parse_prefix, parse_canonical]
    for dom in DOMAINS.values():
        for syntax in ("infix", "prefix", "canonical"):
            parsers.append(lambda t, d=dom, s=syntax: d.parse(t, s))
    for parse in parsers:
        try:
            parse(text)
        except LTLSyntaxError as e:
            assert 0 <= e.position <= len(text)

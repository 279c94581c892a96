"""Parsers and printers of the three syntaxes on hand-checked cases."""

from __future__ import annotations

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import (
    And, Atom, F, G, Implies, LTLSyntaxError, Not, Or, Until, X, TRUE, parse_canonical, parse_infix,
    parse_prefix, print_canonical, print_infix, print_prefix,
)

a, b, c = Atom("a"), Atom("b"), Atom("c")


@pytest.mark.parametrize("text, expected", [
    ("F ( a & F ( b ) )", F(And(a, F(b)))),
    ("a & b U c", And(a, Until(b, c))),          # U binds tighter than &, as in Spot
    ("a | b & c", Or(a, And(b, c))),
    ("a -> b -> c", Implies(a, Implies(b, c))),  # right-associative
    ("a U b U c", Until(a, Until(b, c))),
    ("a & b & c", And(And(a, b), c)),            # left-associative
    ("~a & !b", And(Not(a), Not(b))),
    ("[] <> a", G(F(a))),
    ("X true", X(TRUE)),
    ('"X" U a', Until(Atom("X"), a)),
])
def test_infix_parses(text, expected):
    assert parse_infix(text) == expected


def test_spot_glued_operators_split_when_atoms_are_known():
    assert parse_infix("GFa & Fb", known_atoms={"a", "b"}) == And(G(F(a)), F(b))
    with pytest.raises(LTLSyntaxError):
        parse_infix("Fz", known_atoms={"a"})


@pytest.mark.parametrize("text, position", [
    ("", 0), ("F (", 3), ("a &", 3), ("a b", 2), (")", 0), ("& a", 0), ("a @ b", 2), ("F ( a ) )", 8),
    ('"unterminated', 0),
])
def test_infix_errors_carry_position(text, position):
    with pytest.raises(LTLSyntaxError) as err:
        parse_infix(text)
    assert err.value.position == position
    assert "^" in err.value.pointer()


def test_prefix_letters_shadow_operators():
    cleanup = load_domain("cleanup")
    f = cleanup.parse("F & R F X", "prefix")
    assert f == F(And(Atom("red_room"), F(Atom("blue_room_with_chair"))))
    with pytest.raises(ValueError):
        cleanup.print(X(Atom("red_room")), "prefix")
    assert parse_prefix("X a") == X(a)  # without a domain X is next


@pytest.mark.parametrize("text, position", [("", 0), ("F", 1), ("& a", 3), ("a b", 2)])
def test_prefix_errors(text, position):
    with pytest.raises(LTLSyntaxError) as err:
        parse_prefix(text)
    assert err.value.position == position


def test_prefix_strict_rejects_unknown_letters():
    with pytest.raises(LTLSyntaxError) as err:
        load_domain("cleanup").parse("F & B F Q", "prefix")
    assert err.value.position == 8


def test_canonical_bare_root_form():
    cleanup = load_domain("cleanup")
    f = F(Atom("blue_room"))
    assert cleanup.print(f, "canonical") == "finally go to the blue room"
    assert cleanup.parse("finally go to the blue room", "canonical") == f
    assert cleanup.parse("finally ( go to the blue room )", "canonical") == f
    # not bare below the root
    assert cleanup.print(G(F(Atom("blue_room"))), "canonical") == "globally ( finally ( go to the blue room ) )"


def test_canonical_longest_phrase_wins():
    cleanup = load_domain("cleanup")
    f = cleanup.parse("finally ( go to the blue room with chair )", "canonical")
    assert f == F(Atom("blue_room_with_chair"))


@pytest.mark.parametrize("text", [
    "finally ( the blue room", "and ( the blue room )", "finally ( the pink room )",
    "and the blue room", "the blue room the red room", "(",
])
def test_canonical_errors(text):
    with pytest.raises(LTLSyntaxError):
        load_domain("drone").parse(text, "canonical")


def test_generic_printers_without_domain():
    f = G(Implies(a, F(b)))
    assert print_infix(f) == "G ( a -> F ( b ) )"
    assert print_prefix(f) == "G -> a F b"
    assert print_canonical(f) == "globally ( implies ( a , finally ( b ) ) )"
    assert parse_canonical(print_canonical(f)) == f


def test_formulas_are_immutable_hashable_values():
    f1, f2 = F(And(a, F(b))), parse_infix("F(a & F b)")
    assert f1 == f2 and hash(f1) == hash(f2) and len({f1, f2}) == 1
    with pytest.raises(Exception):
        f1.operand = a  # type: ignore[misc]


def test_pointer_of_a_long_formula_is_a_window_with_the_caret_under_the_error():
    text = "F ( " * 120 + "blue_room" + " )" * 120 + " )"  # one ")" too many, at the very end
    with pytest.raises(LTLSyntaxError) as err:
        parse_infix(text)
    line, caret = err.value.pointer().split("\n")
    assert len(line) <= 102 and line.startswith("…")
    assert line[caret.index("^")] == text[err.value.position]

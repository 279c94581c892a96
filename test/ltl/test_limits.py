"""Size and depth bounds of every LTL stage: no RecursionError, no exponential rewriting."""

from __future__ import annotations

import time

import pytest

from nl2ltl_ros.ltl import (MAX_DEPTH, FormulaTooLargeError, LTLSyntaxError, depth, parse_canonical, parse_infix,
                            parse_prefix, parse_spot, print_infix, size, to_spot_string)


@pytest.mark.parametrize("parse, text", [
    (parse_infix, "F ( " * 800 + "a" + " )" * 800),
    (parse_infix, "! " * 5000 + "a"),
    (parse_infix, " U ".join(["a"] * 3000)),  # right-associative chain
    (parse_infix, "X" * 3000 + "(a)"),  # Spot's glued unary run
    (parse_prefix, "F " * 5000 + "a"),
    (parse_canonical, "finally ( " * 800 + "a" + " )" * 800),
])
def test_deep_nesting_is_a_positioned_syntax_error(parse, text):
    with pytest.raises(LTLSyntaxError, match=f"nested deeper than {MAX_DEPTH} levels") as e:
        parse(text)
    assert 0 < e.value.position <= len(text)


def test_nesting_up_to_the_bound_parses_and_prints():
    f = parse_infix("F ( " * 40 + "a" + " )" * 40)
    assert depth(f) == 41 and parse_infix(print_infix(f)) == f


@pytest.mark.parametrize("op", ["<->", "xor"])
def test_equivalence_chain_is_refused_before_it_is_rewritten(op):
    text = "F blue_room"
    for k in range(20):
        text = f"(F room_{k} {op} {text})"
    t0 = time.perf_counter()
    with pytest.raises(FormulaTooLargeError, match="nodes after rewriting"):
        parse_spot(text)
    assert time.perf_counter() - t0 < 30.0  # building it took 218 s: refused from the measure alone


@pytest.mark.parametrize("text", ["a <-> b", "a xor b", "a W b", "a M b", "a R b",
                                  "(F a <-> (G b xor X c)) W (a R (b M F c))"])
def test_the_measured_size_and_depth_are_those_built(text):
    import spot

    from nl2ltl_ros.ltl.spot_bridge import _measure

    f = parse_spot(text)
    assert _measure(spot.formula(text)) == (size(f), depth(f))


def test_small_equivalences_are_rewritten_and_bounded():
    assert parse_spot("a <-> b", max_nodes=7) is not None
    with pytest.raises(FormulaTooLargeError):
        parse_spot("a <-> b", max_nodes=6)


@pytest.mark.parametrize("text, words", [
    ("X[3] a", "bounded operators"),
    ("F[1..3] a", "bounded operators"),
    ("{a;b}[]-> c", "SERE operators"),
    ("a <-> b", "'<->' (equivalence) is not supported by this parser"),
])
def test_spot_only_syntax_is_named_by_our_parser(text, words):
    with pytest.raises(LTLSyntaxError, match=words.replace("(", r"\(").replace(")", r"\)")):
        parse_infix(text)


def test_spot_reads_bounded_operators_and_refuses_seres():
    assert to_spot_string(parse_spot("X[2] a")) == "X(X(a))"
    with pytest.raises(ValueError, match="UConcat is not supported"):
        parse_spot("{a;b}[]-> c")

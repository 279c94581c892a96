"""Spot bridge and the trace evaluator, cross-checked against Spot."""

from __future__ import annotations

import spot
from hypothesis import given, settings
from hypothesis import strategies as st

from nl2ltl_ros.ltl import (
    And, Atom, F, G, Not, Or, Until, equivalent, evaluate, evaluate_positions, from_spot, to_spot,
)
from test_properties import formulas

a, b = Atom("a"), Atom("b")
NAMES = ["a", "b", "c"]


def test_equivalence_handles_reserved_letters():
    # X and R are Spot operators; as AP names they must still work
    x, r = Atom("X"), Atom("R")
    assert equivalent(F(And(x, r)), F(And(r, x)))
    assert equivalent(Not(G(x)), F(Not(x)))
    assert not equivalent(F(And(x, F(r))), F(And(r, F(x))))


def test_to_and_from_spot():
    f = Until(Not(a), b)
    assert equivalent(from_spot(to_spot(f)), f)
    assert from_spot(spot.formula("a R b")) is not None
    assert equivalent(from_spot(spot.formula("a R b")), Not(Until(Not(a), Not(b))))
    assert equivalent(from_spot(spot.formula("a W b")), Or(Until(a, b), G(a)))


def test_trace_evaluator_hand_cases():
    trace = [{"a"}, set(), {"b"}]
    assert evaluate(F(b), trace)
    assert not evaluate(G(a), trace)
    assert evaluate(F(And(a, F(b))), trace)
    assert not evaluate(F(And(b, F(a))), trace)
    assert evaluate(F(And(b, F(a))), trace, loop_start=0)  # the loop returns to a
    assert not evaluate(Until(a, b), trace)                 # a fails at step 1
    assert evaluate_positions(Until(Not(a), b), trace) == [False, True, True]


def _word_string(trace, loop_start):
    def step(s):
        return " & ".join(n if n in s else f"!{n}" for n in NAMES)

    prefix = [step(s) for s in trace[:loop_start]]
    cycle = [step(s) for s in trace[loop_start:]]
    return "; ".join(prefix + [f"cycle{{{'; '.join(cycle)}}}"])


def _strong_next(f) -> str:
    from nl2ltl_ros.ltl import Binary, Constant, Op, Unary

    if isinstance(f, Atom):
        return f.name
    if isinstance(f, Constant):
        return "1" if f.value else "0"
    if isinstance(f, Unary):
        sym = {Op.NOT: "!", Op.NEXT: "X[!]", Op.FINALLY: "F", Op.GLOBALLY: "G"}[f.op]
        return f"{sym}({_strong_next(f.operand)})"
    sym = {Op.AND: "&", Op.OR: "|", Op.UNTIL: "U", Op.IMPLIES: "->"}[f.op]
    return f"({_strong_next(f.left)}) {sym} ({_strong_next(f.right)})"


traces = st.lists(st.sets(st.sampled_from(NAMES)), min_size=1, max_size=6)


@settings(max_examples=300, deadline=None)
@given(formulas(NAMES), traces, st.data())
def test_lasso_evaluation_matches_spot(f, trace, data):
    loop = data.draw(st.integers(0, len(trace) - 1))
    word = spot.parse_word(_word_string(trace, loop))
    expected = spot.translate(to_spot(f)).intersects(word.as_automaton())
    assert evaluate(f, trace, loop_start=loop) == expected


@settings(max_examples=300, deadline=None)
@given(formulas(NAMES), traces)
def test_finite_evaluation_matches_spot_ltlf(f, trace):
    # Spot's LTLf → LTL rewriting: the finite word w becomes w·(¬alive)^ω.
    # Our finite X is the strong next, which Spot writes X[!].
    ltl = spot.from_ltlf(spot.formula(_strong_next(f)), "alive")
    steps = [" & ".join([n if n in s else f"!{n}" for n in NAMES] + ["alive"]) for s in trace]
    end = " & ".join([f"!{n}" for n in NAMES] + ["!alive"])
    word = spot.parse_word("; ".join(steps + [f"cycle{{{end}}}"]))
    assert evaluate(f, trace) == spot.translate(ltl).intersects(word.as_automaton())


@settings(max_examples=300, deadline=None)
@given(formulas(["a", "b", "Fa", "X", "R", "true_x", "c1"]))
def test_spot_string_reads_the_same_in_spot_and_our_parser(f):
    from nl2ltl_ros.ltl import parse_infix, to_spot_string

    text = to_spot_string(f)
    assert spot.formula(text) == to_spot(f)
    assert parse_infix(text) == f

"""Monitor verdicts: early only when every continuation agrees, exact once the drone holds."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from nl2ltl_ros.flight import TraceMonitor, Verdict, parse_formula
from nl2ltl_ros.flight.monitor import END, _at_end, nnf
from nl2ltl_ros.ltl import Atom, Binary, Op, Unary, evaluate, parse_infix, subformulas
from nl2ltl_ros.planning import load_world

WORLD = load_world("drone")
HALL, RED, BLUE, LM1 = (6.0, 4.0, 1.0), (10.0, 6.0, 1.0), (2.0, 2.0, 1.0), (6.0, 1.5, 1.0)


def _fly(formula: str, points, end_after: int | None = None, dt: float = 0.1):
    """Feed positions at rest, one per ``dt``; the plan ends after ``end_after`` samples."""
    n = len(points) if end_after is None else end_after
    mon = TraceMonitor(parse_infix(formula), WORLD, start_time=0.0, end_time=(n - 1) * dt - 1e-9)
    for k, p in enumerate(points):
        mon.add(k * dt, np.array([*p, 0, 0, 0, 0, 0, 0, 0, 0, 0], float))
    return mon.state


def test_reach_is_satisfied_as_soon_as_reached():
    s = _fly("F red_room", [HALL, HALL, RED], end_after=100)
    assert s.verdict is Verdict.SATISFIED and s.final and "whatever follows" in s.reason


def test_pending_while_nothing_is_decided():
    s = _fly("F ( landmark_1 & F ( red_room ) )", [HALL, LM1], end_after=100)
    assert s.verdict is Verdict.PENDING and not s.final


def test_safety_is_violated_as_soon_as_broken():
    s = _fly("G first_floor", [HALL, (6.0, 4.0, 4.0)], end_after=100)
    assert s.verdict is Verdict.VIOLATED and s.final


def test_until_violated_by_entering_the_avoided_region_first():
    s = _fly("! blue_room U red_room", [HALL, BLUE], end_after=100)
    assert s.verdict is Verdict.VIOLATED


def test_final_verdict_on_the_hold_at_the_end():
    assert _fly("F red_room & G first_floor", [HALL, RED, RED]).verdict is Verdict.SATISFIED
    s = _fly("F ( landmark_1 & F ( red_room ) )", [HALL, LM1, HALL])
    assert s.verdict is Verdict.VIOLATED and s.final and "flight over" in s.reason


def test_region_crossed_between_samples_is_seen():
    # one step from x=4.6 to x=7.4 at 28 m/s through landmark_1 (x 5.5..6.5): the samples miss it,
    # the Hermite interpolation between them does not
    mon = TraceMonitor(parse_infix("F landmark_1"), WORLD, start_time=0.0, end_time=10.0)
    mon.add(0.0, [4.6, 1.5, 1.0, 0, 0, 0, 28.0, 0, 0, 0, 0, 0])
    mon.add(0.1, [7.4, 1.5, 1.0, 0, 0, 0, 28.0, 0, 0, 0, 0, 0])
    assert mon.state.verdict is Verdict.SATISFIED


def test_old_samples_and_samples_before_the_plan_are_ignored():
    mon = TraceMonitor(parse_infix("G ! red_room"), WORLD, start_time=1.0, end_time=5.0)
    assert not mon.add(0.5, [*RED, *[0] * 9])  # before the plan started
    mon.add(1.0, [*HALL, *[0] * 9])
    assert not mon.add(0.9, [*RED, *[0] * 9])
    assert mon.state.verdict is Verdict.PENDING and mon.samples == 1


def test_stutter_free_trace_stays_short():
    mon = TraceMonitor(parse_infix("F red_room"), WORLD, start_time=0.0, end_time=1e9)
    for k in range(500):
        mon.add(k * 0.05, [*HALL, *[0] * 9])
    assert len(mon.trace) == 1 and mon.samples == 500


def test_unknown_atoms_are_refused():
    with pytest.raises(ValueError, match="kitchen"):
        TraceMonitor(parse_infix("F kitchen"), WORLD, start_time=0, end_time=1)


def test_spot_syntax_is_read():
    assert parse_formula("F(landmark_1 & F(red_room))") == parse_infix("F ( landmark_1 & F ( red_room ) )")
    assert parse_formula("!purple_room U landmark_3") == parse_infix("! purple_room U landmark_3")


FORMULAS = ["F a", "G a", "a U b", "! ( a U b )", "F ( a & F b )", "G ( a -> F b )", "! G ( a | X b )",
            "F a & G ! b", "X ( ! a U b )", "G F a"]


@pytest.mark.parametrize("text", FORMULAS)
def test_nnf_is_equivalent_and_early_verdicts_are_sound(text):
    """Exhaustive on short words: NNF agrees with the formula on every lasso, and an early verdict
    on a prefix holds for every continuation (checked on all continuations of length <= 2)."""
    f = parse_infix(text)
    negated = [g.operand for g in subformulas(nnf(f)) if isinstance(g, Unary) and g.op is Op.NOT]
    assert all(isinstance(g, Atom) for g in negated)  # negations only on atoms
    assert not any(isinstance(g, Binary) and g.op is Op.IMPLIES for g in subformulas(nnf(f)))
    letters = [frozenset(s) for s in ([], ["a"], ["b"], ["a", "b"])]
    for n in (1, 2, 3):
        for word in itertools.product(letters, repeat=n):
            for loop in range(n):
                assert evaluate(nnf(f), list(word), loop) == evaluate(f, list(word), loop)
    opt, pes = _at_end(nnf(f), True), _at_end(nnf(f), False)
    for n in (1, 2):
        for prefix in itertools.product(letters, repeat=n):
            ext = list(prefix) + [frozenset({END})]
            sat, vio = evaluate(pes, ext, n), not evaluate(opt, ext, n)
            assert not (sat and vio)
            for m in (1, 2):
                for cont in itertools.product(letters, repeat=m):
                    for loop in range(m):
                        truth = evaluate(f, list(prefix) + list(cont), n + loop)
                        assert not sat or truth, (text, prefix, cont, loop)
                        assert not vio or not truth, (text, prefix, cont, loop)


def _nested_negated_until(depth: int, names=("landmark_1", "red_room", "blue_room")) -> str:
    """``!(a U !(b U !(c U … z)))`` in Spot syntax, ``3·depth + 1`` nodes."""
    text = "green_room"
    for k in range(depth):
        text = f"!({names[k % len(names)]} U {text})"
    return text


def test_nested_negated_until_is_judged_in_linear_work(monkeypatch):
    """The issue-25 formula: NNF shares ``¬b`` three times per negated U, so written out as a tree it
    has ~3^26 nodes; the monitor builds and evaluates each distinct node once."""
    from nl2ltl_ros.ltl import trace as trace_mod
    from nl2ltl_ros.ltl.dag import dag_size, tree_size

    f = parse_formula(_nested_negated_until(26))
    assert tree_size(f) == 79
    mon = TraceMonitor(f, WORLD, start_time=0.0, end_time=1.0)
    assert tree_size(mon._optimistic) > 10 ** 7  # what a tree walk would have to visit (53 s to build)
    assert dag_size(mon._optimistic) <= 20 * 79 and dag_size(mon._pessimistic) <= 20 * 79
    calls = []
    real = trace_mod._node
    monkeypatch.setattr(trace_mod, "_node", lambda g, *a: calls.append(g) or real(g, *a))
    for k, p in enumerate([HALL, LM1, RED, BLUE, HALL]):
        mon.add(0.25 * k, [*p, *[0] * 9])
    assert mon.state.final
    assert len(calls) <= 5 * 2 * 20 * 79  # two NNF copies per sample at most, each node once
    exact = evaluate(f, mon.trace, loop_start=len(mon.trace) - 1)
    assert (mon.state.verdict is Verdict.SATISFIED) == exact


def test_nested_negated_until_agrees_with_the_formula_on_short_words():
    f = parse_formula(_nested_negated_until(4, ("a", "b")).replace("green_room", "a"))
    n = nnf(f)
    letters = [frozenset(s) for s in ([], ["a"], ["b"], ["a", "b"])]
    for size in (1, 2, 3):
        for word in itertools.product(letters, repeat=size):
            for loop in range(size):
                assert evaluate(n, list(word), loop) == evaluate(f, list(word), loop)


def test_monitor_applies_the_planners_node_bound():
    from nl2ltl_ros.ltl import FormulaTooLargeError

    text = _nested_negated_until(30)  # 91 nodes
    with pytest.raises(FormulaTooLargeError):
        parse_formula(text, max_nodes=90)
    with pytest.raises(FormulaTooLargeError):
        TraceMonitor(parse_formula(text), WORLD, start_time=0.0, end_time=1.0, max_nodes=90)
    TraceMonitor(parse_formula(text, max_nodes=91), WORLD, start_time=0.0, end_time=1.0, max_nodes=91)

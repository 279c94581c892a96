"""Walks over shared subformulas are linear in the DAG, not exponential in the tree."""

from __future__ import annotations

import pytest

from nl2ltl_ros.ltl import And, Atom, F, FormulaTooLargeError, G, Not, Until, X, evaluate, evaluate_positions
from nl2ltl_ros.ltl import trace as trace_mod
from nl2ltl_ros.ltl.dag import check_size, dag_atoms, dag_nodes, dag_size, has_op, tree_size


def _doubling(k: int):
    """``a ∧ a``, then that ∧ itself, ``k`` times: ``k + 1`` distinct nodes, ``2^(k+1) - 1`` as a tree."""
    f = Atom("a")
    for _ in range(k):
        f = And(f, f)
    return f


def test_shared_nodes_are_visited_once():
    f = _doubling(80)
    assert dag_size(f) == 81 and len(dag_nodes(f)) == 81
    assert tree_size(f) == 2 ** 81 - 1
    assert tree_size(f, limit=500) == 501  # the count stops past the limit
    assert dag_atoms(f) == {"a"} and has_op(f, And(Atom("a"), Atom("a")).op) and not has_op(f, X(f).op)
    with pytest.raises(FormulaTooLargeError, match="more than 500 nodes"):
        check_size(f, 500)
    check_size(_doubling(3), 15)


def test_children_come_before_parents():
    f = Until(Not(Atom("a")), F(Atom("b")))
    order = {id(g): i for i, g in enumerate(dag_nodes(f))}
    assert order[id(f)] == len(order) - 1
    assert order[id(f.left.operand)] < order[id(f.left)] and order[id(f.right.operand)] < order[id(f.right)]


def test_evaluator_evaluates_each_distinct_node_once(monkeypatch):
    calls = []
    real = trace_mod._node
    monkeypatch.setattr(trace_mod, "_node", lambda g, *a: calls.append(g) or real(g, *a))
    f = G(_doubling(60))
    word = [{"a"}, {"a"}, {"a", "b"}]
    assert evaluate(f, word, loop_start=1) is True
    assert len(calls) == 62
    assert evaluate_positions(F(Not(_doubling(40))), word, loop_start=None) == [False, False, False]


def test_deep_doubling_does_not_recurse():
    f = _doubling(3000)  # deeper than Python's recursion limit: the walks are iterative
    assert dag_size(f) == 3001 and evaluate(f, [{"a"}], loop_start=0)

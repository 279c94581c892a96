"""Runtime monitor: is the formula satisfied, violated or still pending on the flown trace?

The executed trace is the sequence of AP valuations of the drone's positions.  Three
verdicts, all computed by the LTL core's trace evaluator (:mod:`nl2ltl_ros.ltl.trace`):

* before the plan's end, a prefix ``w`` gets a verdict only when every continuation agrees.
  The formula is put in negation normal form, where it is monotone in its literals, and
  evaluated on ``w`` followed by a marker state ``end`` repeated forever (a lasso).  In the
  *pessimistic* copy every literal is false at ``end``; in the *optimistic* copy every literal
  is true there.  Any real continuation lies between the two, so pessimistic true means
  ``satisfied`` for every continuation and optimistic false means ``violated``; otherwise
  ``pending``.  (``F a`` is satisfied once ``a`` was seen; ``G a`` is violated once left.)
* from the plan's end on the drone holds its last pose, so the executed infinite trace is
  the lasso that repeats the last valuation: its exact truth is the final verdict.

Positions between two odometry samples are filled in by cubic Hermite interpolation (the
samples carry velocities), so a region crossed between samples is not missed.  For formulas
without ``X`` (stutter-invariant) repeated valuations are merged, which keeps the trace as
short as the number of region changes; ``X`` would count samples, so those formulas keep
every (interpolated) sample.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Optional

import numpy as np

from ..ltl import MAX_NODES, parse_spot
from ..ltl.ast import Atom, Binary, Constant, Formula, Unary
from ..ltl.dag import check_size, dag_atoms, fold, has_op
from ..ltl.grammar import Op
from ..ltl.trace import evaluate

END = "__end__"  # the marker atom of the continuation state; not a valid AP name in any domain


class Verdict(str, enum.Enum):
    SATISFIED = "satisfied"
    VIOLATED = "violated"
    PENDING = "pending"
    PREEMPTED = "preempted"  # final: another plan became active before this one was decided


@dataclass(frozen=True)
class MonitorState:
    verdict: Verdict
    final: bool  # the verdict no longer changes for this plan
    reason: str
    samples: int
    time: float  # stamp of the last sample judged [s]


def parse_formula(text: str, max_nodes: int = MAX_NODES) -> Formula:
    """A formula in Spot syntax (``F(a & Fb)``, what plan_status carries) or our infix,
    through the LTL core's Spot bridge (LTLSyntaxError / ValueError when it is neither;
    FormulaTooLargeError past ``max_nodes`` nodes, the planner's ``max_formula_nodes``)."""
    f = parse_spot(text, max_nodes=max_nodes)
    check_size(f, max_nodes)  # also when our own parser read it
    return f


_DUAL = {Op.FINALLY: Op.GLOBALLY, Op.GLOBALLY: Op.FINALLY, Op.NEXT: Op.NEXT}


def nnf(f: Formula, negate: bool = False) -> Formula:
    """Negation normal form over ∧, ∨, X, F, G, U; ``¬(a U b)`` becomes ``G ¬b ∨ (¬b U (¬a ∧ ¬b))``.

    The result shares ``¬b`` three times per negated ``U``: it is built once per (node,
    polarity), memoised on node identity (:mod:`nl2ltl_ros.ltl.dag`), so it has at most a few
    distinct nodes per node of ``f`` although written out as a tree it can be exponential."""
    memo: dict[tuple[int, bool], Formula] = {}
    keep: list[Formula] = []  # the memo's nodes stay alive, so no id is reused

    def go(g: Formula, neg: bool) -> Formula:
        key = (id(g), neg)
        hit = memo.get(key)
        if hit is None:
            hit = memo[key] = _nnf_node(g, neg, go)
            keep.append(g)
        return hit

    return go(f, negate)


def _nnf_node(f: Formula, negate: bool, go) -> Formula:
    if isinstance(f, Constant):
        return Constant(f.value != negate)
    if isinstance(f, Atom):
        return Unary(Op.NOT, f) if negate else f
    if isinstance(f, Unary):
        if f.op is Op.NOT:
            return go(f.operand, not negate)
        return Unary(_DUAL[f.op] if negate else f.op, go(f.operand, negate))
    if isinstance(f, Binary):
        if f.op is Op.IMPLIES:  # a → b = ¬a ∨ b
            if negate:
                return Binary(Op.AND, go(f.left, False), go(f.right, True))
            return Binary(Op.OR, go(f.left, True), go(f.right, False))
        if f.op in (Op.AND, Op.OR):
            op = {Op.AND: Op.OR, Op.OR: Op.AND}[f.op] if negate else f.op
            return Binary(op, go(f.left, negate), go(f.right, negate))
        if f.op is Op.UNTIL:
            if not negate:
                return Binary(Op.UNTIL, go(f.left, False), go(f.right, False))
            na, nb = go(f.left, True), go(f.right, True)  # ¬(a U b) = (¬a) R (¬b), as G and U
            return Binary(Op.OR, Unary(Op.GLOBALLY, nb), Binary(Op.UNTIL, nb, Binary(Op.AND, na, nb)))
    raise TypeError(f"not a formula: {f!r}")


def _at_end(f: Formula, optimistic: bool) -> Formula:
    """Every literal of NNF ``f`` forced true (optimistic) or false (pessimistic) in the ``end`` state
    (once per distinct node of ``f``, so shared subformulas stay shared)."""
    end = Atom(END)
    not_end = Unary(Op.NOT, end)

    def node(g: Formula, kids: tuple) -> Formula:
        if isinstance(g, Atom) or (isinstance(g, Unary) and g.op is Op.NOT):
            return Binary(Op.OR, g, end) if optimistic else Binary(Op.AND, g, not_end)
        if isinstance(g, Unary):
            return Unary(g.op, kids[0])
        if isinstance(g, Binary):
            return Binary(g.op, kids[0], kids[1])
        return g

    return fold(f, node)


def hermite(p0, v0, p1, v1, dt: float, n: int) -> np.ndarray:
    """``n`` points at ``j·dt/n``, ``j = 1..n``, of the cubic through ``(p0, v0)`` and ``(p1, v1)``."""
    s = (np.arange(1, n + 1) / n)[:, None]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * p0 + h10 * dt * v0 + h01 * p1 + h11 * dt * v1


class TraceMonitor:
    """``TraceMonitor(formula, world, start_time=t0, end_time=t1)``; ``add(t, state)`` per sample."""

    def __init__(self, formula: Formula, world, *, start_time: float, end_time: float, substeps: int = 10,
                 max_nodes: int = MAX_NODES) -> None:
        check_size(formula, max_nodes)  # FormulaTooLargeError, as the planner's max_formula_nodes
        names = dag_atoms(formula)
        unknown = sorted(names - set(world.regions))
        if unknown:
            raise ValueError(f"unknown atomic proposition(s) {', '.join(unknown)}")
        if END in names:
            raise ValueError(f"{END} is reserved")
        self.formula, self.world = formula, world
        self.start_time, self.end_time = float(start_time), float(end_time)
        self.substeps = max(int(substeps), 1)
        self.stutter_free = not has_op(formula, Op.NEXT)
        n = nnf(formula)
        self._optimistic, self._pessimistic = _at_end(n, True), _at_end(n, False)
        self.trace: list[frozenset] = []
        self.samples = 0
        self._last: Optional[tuple[float, np.ndarray]] = None
        self._state = MonitorState(Verdict.PENDING, False, "no sample yet", 0, self.start_time)

    @property
    def state(self) -> MonitorState:
        return self._state

    def preempt(self, reason: str) -> None:
        """End an undecided plan: final ``preempted`` (another plan is flown now)."""
        if not self._state.final:
            self._state = MonitorState(Verdict.PREEMPTED, True, reason, self.samples, self._state.time)

    def add(self, t: float, state) -> bool:
        """Judge one sample (12D state, or a position) at stamp ``t``; True when the verdict changed."""
        if self._state.final or t < self.start_time:
            return False
        x = np.asarray(state, float).reshape(-1)
        p, v = x[:3], (x[6:9] if x.size >= 9 else np.zeros(3))
        if self._last is None:
            points = p[None, :]
        elif t <= self._last[0]:
            return False  # an old or repeated sample
        else:
            t_prev, x_prev = self._last
            points = hermite(x_prev[:3], x_prev[3:], p, v, t - t_prev, self.substeps)
        self._last = (float(t), np.concatenate([p, v]))
        self.samples += 1
        grew = self._extend(self.world.valuations(points))
        done = t >= self.end_time
        if not grew and not done and self._state.samples:
            self._state = MonitorState(self._state.verdict, False, self._state.reason, self.samples, float(t))
            return False
        old = self._state.verdict
        self._state = self._judge(float(t), done)
        return self._state.verdict is not old or self._state.final

    def _extend(self, vals: list[frozenset]) -> bool:
        grew = False
        for val in vals:
            if self.stutter_free and self.trace and self.trace[-1] == val:
                continue
            self.trace.append(val)
            grew = True
        return grew

    def _judge(self, t: float, done: bool) -> MonitorState:
        n = len(self.trace)
        if done:  # the drone holds: the trace is the lasso on its last valuation
            ok = evaluate(self.formula, self.trace, loop_start=n - 1)
            where = ", ".join(sorted(self.trace[-1])) or "no region"
            return MonitorState(Verdict.SATISFIED if ok else Verdict.VIOLATED, True,
                                f"flight over, holding in {where}: the executed trace "
                                f"{'satisfies' if ok else 'violates'} the formula", self.samples, t)
        ext = list(self.trace) + [frozenset({END})]
        if evaluate(self._pessimistic, ext, loop_start=n):
            return MonitorState(Verdict.SATISFIED, True, "satisfied by the trace so far, whatever follows",
                                self.samples, t)
        if not evaluate(self._optimistic, ext, loop_start=n):
            return MonitorState(Verdict.VIOLATED, True, "violated by the trace so far, whatever follows",
                                self.samples, t)
        return MonitorState(Verdict.PENDING, False, "in flight: the trace so far decides nothing yet", self.samples, t)

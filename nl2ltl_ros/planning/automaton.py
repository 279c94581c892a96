"""A Büchi automaton of an X-free formula, read on words of region valuations with stuttering.

Used by :mod:`.schedule` to search for a discrete first schedule.  Spot translates the formula
into a Büchi automaton ``A = (Q, q0, δ, Acc)`` over letters ``σ ⊆ AP`` (here: the set of the
formula's regions a point lies in), with accepting *transitions* (a state-based automaton marks
every edge leaving an accepting state).

Stuttering: a flown path sees each letter for an interval of time, not once, and an X-free
formula is stutter-invariant, so a straight move that crosses letters ``σ_1 … σ_n`` (after the
letter ``σ_0`` of its start point) is read as ``σ_0^* σ_1^+ … σ_n^+``.  :meth:`Buchi.read`
returns every ``(q', acc)`` such that some such run goes from ``q`` to ``q'``, ``acc`` telling
whether it took an accepting transition.  A plan that ends hovering at a point of letter ``σ``
reads ``σ^ω`` from there: :meth:`Buchi.hover_ok` tests that some reachable cycle of
``σ``-transitions from ``q`` holds an accepting one.
"""

from __future__ import annotations

from functools import lru_cache

from ..ltl.ast import Formula
from ..ltl.spot_bridge import to_spot

Letter = frozenset
MAX_EDGES = 20_000  # beyond it decoding the edges and the search cost more than the MILP stages


class AutomatonTooLarge(ValueError):
    """The formula's automaton is too large for a schedule search worth its time."""


class Buchi:
    """``Buchi(formula)``: the automaton, its transitions per letter cached."""

    def __init__(self, formula: Formula):
        import spot  # deferred, as in :mod:`..ltl.spot_bridge`
        from spot import buddy

        # "low": no minimisation. "small" spent 5.7 s on (F a | G b) & … (4 pairs) and cannot be
        # interrupted within the planner's time limit; a bigger automaton only costs the search a little
        aut = spot.translate(to_spot(formula), "Buchi", "state-based", "low")
        if aut.num_edges() > MAX_EDGES:
            raise AutomatonTooLarge(f"{aut.num_edges()} edges (at most {MAX_EDGES})")
        self.init = int(aut.get_init_state_number())
        self.n = int(aut.num_states())
        d = aut.get_dict()
        # each edge's condition as cubes (positive, negative atoms), decoded while the automaton is
        # alive: no BDD is kept (BDDs outliving their automaton crashed BuDDy in a long run)
        self._edges = [[] for _ in range(self.n)]
        for e in aut.edges():
            isop, cubes = spot.minato_isop(e.cond), []
            c = isop.next()
            while c != buddy.bddfalse:
                cubes.append(_cube(spot.bdd_to_formula(c, d), spot))
                c = isop.next()
            self._edges[int(e.src)].append((int(e.dst), tuple(cubes), bool(e.acc)))
        self._step: dict = {}
        self._read: dict = {}
        self._hover: dict = {}

    def step(self, q: int, letter: Letter) -> tuple:
        """``((q', acc), …)``: the transitions from ``q`` that ``letter`` enables."""
        key = (q, letter)
        if key not in self._step:
            self._step[key] = tuple((dst, acc) for dst, cubes, acc in self._edges[q]
                                    if any(pos <= letter and not neg & letter for pos, neg in cubes))
        return self._step[key]

    def start(self, letter: Letter) -> frozenset:
        """States after reading ``letter^+`` from the initial state."""
        return frozenset(q for q, _ in self.read_from(self.init, (letter,), first=True))

    def read(self, q: int, word: tuple) -> frozenset:
        """``{(q', acc)}`` after ``word = (σ_0, σ_1, …, σ_n)`` read as ``σ_0^* σ_1^+ … σ_n^+``."""
        key = (q, word)
        if key not in self._read:
            self._read[key] = self.read_from(q, word)
        return self._read[key]

    def read_from(self, q: int, word: tuple, first: bool = False) -> frozenset:
        # search over (k, q, acc): letters before k are read, word[k-1] may be read again
        k0 = 0 if first else 1
        seen, todo = {(k0, q, False)}, [(k0, q, False)]
        while todo:
            k, s, acc = todo.pop()
            moves = []
            if k > 0:
                moves += [(k, t, acc or a) for t, a in self.step(s, word[k - 1])]
            if k < len(word):
                moves += [(k + 1, t, acc or a) for t, a in self.step(s, word[k])]
            for m in moves:
                if m not in seen:
                    seen.add(m)
                    todo.append(m)
        return frozenset((s, acc) for k, s, acc in seen if k == len(word) and (k > k0 or not first))

    def hover_ok(self, q: int, letter: Letter) -> bool:
        """Whether ``letter^ω`` is accepted from ``q``."""
        key = (q, letter)
        if key not in self._hover:
            reach = _closure(self, {q}, letter)
            self._hover[key] = any(a and s in _closure(self, {t}, letter)
                                   for s in reach for t, a in self.step(s, letter))
        return self._hover[key]


def _cube(f, spot) -> tuple:
    """A conjunction of literals (Spot formula) → ``(positive atoms, negative atoms)``."""
    lits = [f] if f.kind() != spot.op_And else list(f)
    pos = frozenset(g.ap_name() for g in lits if g.kind() == spot.op_ap)
    neg = frozenset(g[0].ap_name() for g in lits if g.kind() == spot.op_Not)
    return pos, neg


def _closure(aut: Buchi, states: set, letter: Letter) -> set:
    """States reachable from ``states`` by ``letter``-transitions (``states`` included)."""
    out, todo = set(states), list(states)
    while todo:
        for t, _ in aut.step(todo.pop(), letter):
            if t not in out:
                out.add(t)
                todo.append(t)
    return out


@lru_cache(maxsize=64)
def buchi(formula: Formula) -> Buchi:
    """The (cached) automaton of ``formula``; formulas are immutable and hashable."""
    return Buchi(formula)

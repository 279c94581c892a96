"""A first schedule for obstacle worlds: a discrete search over the free cells and the automaton.

Why: with walls the fine MILP has about 1000 cell binaries, and neither it nor the coarse MILPs
of :mod:`.refine` find a first plan of a multi-floor task within the default limit, although
such plans exist.  Which cells and regions to pass, in which order, is a graph search; the MILP
is then only asked for the trajectory near that schedule (``restrict_to_schedule``).

Graph.  Waypoints ``W``: the start, the centre of each overlap of two free cells (``lo_c, hi_c``,
:mod:`.cells`), of each cell, and of each region box ∩ cell of positive volume (regions of the
formula).  Two waypoints are joined when some cell holds both: the cells are convex, so the
straight segment stays in that cell and off every obstacle.  A move costs the rest-to-rest
time of its longest axis under the per-axis limits ``v, a`` (bang-bang, cruising when
``d > v²/a``)::

        τ(d) = 2 √(d / a)            if d ≤ v² / a,       d / v + v / a   otherwise,

so a path of moves that stop at every waypoint is flyable and its time is an upper estimate.

Labels.  Regions are convex, so a segment ``p + t (q − p)``, ``t ∈ [0, 1]``, is inside region
``r`` on one interval; between the interval ends its letter (the set of regions holding it) is
constant, which gives the segment's exact word ``σ_0 σ_1 … σ_n``.

Search.  Dijkstra over ``(waypoint, automaton state)`` (:mod:`.automaton`, stutter-closed reads of
each segment's word), by time.  Hover: the first ``(w, q)`` popped with ``σ(w)^ω`` accepted from
``q`` ends the path (the plan hovers there).  Lasso (the formula needs a cycle): for the cheapest
accepting product edges ``(u, q) → (v, q')`` a second Dijkstra from ``(v, q')`` back to
``(u, q)`` closes the cycle; the cheapest prefix + cycle wins.

Time stamps.  The path's times are kept when they fit ``T·dt`` (a hovering plan then waits at
the end), else scaled to fit (a lasso is always scaled to end at ``T``: its loop closes there);
each move follows the 1D rest-to-rest profile of its longest axis.  The positions at the fine
knots ``k·dt`` are a "coarse" plan at the fine steps for :func:`~.refine.restrict_to_schedule`,
whose window lets every switch move by ``± schedule_window`` steps.  Nothing here is a proof: the
MILP and the verifier decide; no schedule (None) or no restricted plan falls through.
"""

from __future__ import annotations

import heapq
from itertools import product
import math
import time
from typing import Optional

import numpy as np

from ..ltl.ast import Atom, Binary, Formula, Unary, atoms
from ..ltl.grammar import Op
from .automaton import buchi
from .cells import cells_holding, free_cells
from .config import PlannerConfig
from .results import PlanResult
from .timeline import smooth, stamp
from .world import BOUNDARY_TOL, World

LASSO_CANDIDATES = 12  # accepting product edges tried as the closing edge of a cycle
MAX_STRETCH = 1.5  # a path estimated longer than this many horizons is given up
MIN_SIDE = 0.05  # m; a region ∩ cell thinner than this gives no waypoint
AVOID_GAP = 0.05  # m; waypoints beside an avoided region keep this far from it (more than the margin)


def _beside(region: tuple, blo: np.ndarray, bhi: np.ndarray) -> np.ndarray:
    """Centres of the parts of each box that meets ``region`` (a box) cut at the region's faces
    (``AVOID_GAP`` away), except the part inside it: points to pass the region by."""
    rlo, rhi = region
    out = []
    for bl, bh in zip(blo, bhi):
        if np.any(rhi <= bl) or np.any(rlo >= bh):
            continue
        pieces = []
        for i in range(3):
            ax = [((max(bl[i], rlo[i]), min(bh[i], rhi[i])), True)]
            if rlo[i] - AVOID_GAP - bl[i] >= MIN_SIDE:
                ax.append(((bl[i], rlo[i] - AVOID_GAP), False))
            if bh[i] - rhi[i] - AVOID_GAP >= MIN_SIDE:
                ax.append(((rhi[i] + AVOID_GAP, bh[i]), False))
            pieces.append(ax)
        out += [[0.5 * sum(c[0]) for c in combo] for combo in product(*pieces) if not all(c[1] for c in combo)]
    return np.array(out).reshape(-1, 3)


def travel_time(d: np.ndarray, v: float, a: float) -> np.ndarray:
    """Rest-to-rest time of the per-axis distances ``d (..., 3)``: the slowest axis."""
    d = np.abs(np.asarray(d, float))
    t = np.where(d <= v * v / a, 2 * np.sqrt(d / a), d / v + v / a)
    return t.max(axis=-1)


class ScheduleGraph:
    """Waypoints, their cells and letters, and segment words for one formula and world."""

    def __init__(self, world: World, names, lo: np.ndarray, hi: np.ndarray, start: np.ndarray, avoid=()):
        self.names = sorted(names)
        self.regions = [world.regions[n] for n in self.names]
        blo, bhi = [lo], [hi]  # the cells and their overlaps
        for i in range(len(lo)):
            olo, ohi = np.maximum(lo[i], lo[i + 1:]), np.minimum(hi[i], hi[i + 1:])
            ok = np.all(olo <= ohi + 1e-9, axis=1)
            blo.append(olo[ok])
            bhi.append(ohi[ok])
        blo, bhi = np.vstack(blo), np.vstack(bhi)
        pts = [np.asarray(start, float)[None], 0.5 * (blo + bhi)]
        for r in self.regions:
            rlo, rhi = r.box
            olo, ohi = np.maximum(rlo, lo), np.minimum(rhi, hi)
            c = 0.5 * (olo + ohi)
            ok = np.all(ohi - olo >= MIN_SIDE, axis=1) & r.contains(c, BOUNDARY_TOL)
            pts.append(c[ok])
        visits = {tuple(x) for x in np.round(np.vstack([pts[0]] + pts[2:]), 6)}
        for n in avoid:  # beside each avoided region: the boxes cut at its faces, less the region
            pts.append(_beside(world.regions[n].box, blo, bhi))
        P = np.vstack([np.atleast_2d(p) for p in pts])
        _, first = np.unique(np.round(P, 6), axis=0, return_index=True)
        keep = np.sort(first)
        if 0 not in keep:
            keep = np.concatenate([[0], keep])
        self.P = P[keep]
        self.visit = np.array([tuple(x) in visits for x in np.round(self.P, 6)])  # start, region points
        member = cells_holding(lo, hi, self.P)
        self.adj = (member.astype(int) @ member.T.astype(int)) > 0
        np.fill_diagonal(self.adj, False)
        self.letters = [self._letter(p) for p in self.P]
        self._words: dict = {}

    def _letter(self, p: np.ndarray) -> frozenset:
        return frozenset(n for n, r in zip(self.names, self.regions) if r.contains(p, BOUNDARY_TOL))

    def word(self, i: int, j: int) -> tuple:
        """The letters along the segment from waypoint ``i`` to ``j``, repeats merged."""
        key = (i, j)
        if key not in self._words:
            self._words[key] = segment_word(self.names, self.regions, self.P[i], self.P[j])
        return self._words[key]


def segment_word(names, regions, p: np.ndarray, q: np.ndarray) -> tuple:
    """The letters (sets of ``names`` holding the point) along the segment ``p → q``, repeats merged."""
    d = q - p
    ends, ivs = {0.0, 1.0}, []
    for r in regions:
        ad, slack = r.A @ d, r.b + BOUNDARY_TOL - r.A @ p
        lo, hi = 0.0, 1.0
        for s, x in zip(ad, slack):
            if abs(s) < 1e-12:
                if x < 0:
                    lo, hi = 1.0, 0.0
            elif s > 0:
                hi = min(hi, x / s)
            else:
                lo = max(lo, x / s)
        ivs.append((lo, hi))
        ends |= {t for t in (lo, hi) if 0.0 < t < 1.0 and lo <= hi}
    ts = sorted(ends)
    word = []
    for t in sorted(set(ts) | {0.5 * (x + y) for x, y in zip(ts, ts[1:])}):
        letter = frozenset(n for n, (lo, hi) in zip(names, ivs) if lo <= t <= hi)
        if not word or word[-1] != letter:
            word.append(letter)
    return tuple(word)


def _dijkstra(g: ScheduleGraph, aut, sources: dict, cost: np.ndarray, stop=None):
    """Shortest times over ``(waypoint, state)`` from ``sources {node: time}``; ``stop(node)`` ends
    the search at the first node popped that it accepts.  → ``(dist, parent, accepting edges, stopped)``."""
    dist, parent, acc_edges = dict(sources), {n: None for n in sources}, []
    heap = [(t, n) for n, t in sources.items()]
    heapq.heapify(heap)
    done = set()
    while heap:
        t, node = heapq.heappop(heap)
        if node in done:
            continue
        done.add(node)
        if stop is not None and stop(node):
            return dist, parent, acc_edges, node
        i, q = node
        for j in np.flatnonzero(g.adj[i]):
            j = int(j)
            c = t + cost[i, j]
            for q2, acc in aut.read(q, g.word(i, j)):
                nxt = (j, q2)
                if acc:
                    acc_edges.append((t + cost[i, j], node, nxt))
                if c < dist.get(nxt, math.inf) - 1e-9:
                    dist[nxt], parent[nxt] = c, node
                    heapq.heappush(heap, (c, nxt))
    return dist, parent, acc_edges, None


def _path(parent: dict, node) -> list:
    out = []
    while node is not None:
        out.append(node[0])
        node = parent[node]
    return out[::-1]


def negated_atoms(f: Formula, negative: bool = False) -> set:
    """Atoms that occur under an odd number of negations (``→``'s left side counts as one)."""
    if isinstance(f, Atom):
        return {f.name} if negative else set()
    if isinstance(f, Unary):
        return negated_atoms(f.operand, negative ^ (f.op is Op.NOT))
    if isinstance(f, Binary):
        return negated_atoms(f.left, negative ^ (f.op is Op.IMPLIES)) | negated_atoms(f.right, negative)
    return set()


def search(formula: Formula, world: World, cfg: PlannerConfig, start: np.ndarray, loop: str = "auto"):
    """``(waypoints (m, 3), loop point index or None, visit flags (m,))`` of the fastest schedule
    found, or None (visits: the start and the region points, which the path must not cut).

    ``loop``: ``hover`` (end at rest), ``free`` (a lasso), ``auto`` (hover, else a lasso)."""
    cells = free_cells(world, cfg.margin)
    if cells is None:
        return None
    g = ScheduleGraph(world, atoms(formula), *cells, start, avoid=negated_atoms(formula))
    aut = buchi(formula)
    v, a = float(cfg.max_velocity), float(cfg.max_acceleration)
    cost = travel_time(g.P[None, :, :] - g.P[:, None, :], v, a)
    sources = {(0, q): 0.0 for q in aut.start(g.letters[0])}
    if not sources:
        return None
    if loop in ("auto", "hover"):
        _, parent, _, end = _dijkstra(g, aut, sources, cost, stop=lambda n: aut.hover_ok(n[1], g.letters[n[0]]))
        if end is not None:
            path = _path(parent, end)
            return g.P[path], None, g.visit[path]
        if loop == "hover":
            return None
    dist, parent, acc_edges, _ = _dijkstra(g, aut, sources, cost)
    best, tried = None, set()
    for t_e, u, w in sorted(acc_edges, key=lambda e: e[0]):
        if len(tried) >= LASSO_CANDIDATES or (best is not None and t_e >= best[0]):
            break
        if (u, w) in tried:
            continue
        tried.add((u, w))
        back, bparent, _, hit = _dijkstra(g, aut, {w: 0.0}, cost, stop=lambda n, u=u: n == u)
        if hit is not None and (best is None or t_e + back[hit] < best[0]):
            best = (t_e + back[hit], _path(parent, u), _path(bparent, hit))
    if best is None:
        return None
    prefix, cycle = best[1], best[2]
    return g.P[prefix + cycle], len(prefix) - 1, g.visit[prefix + cycle]


def accepts(aut, names, regions, points: np.ndarray, loop: Optional[int]) -> bool:
    """Whether the automaton accepts the path's words: ending hovering at its last point
    (``loop`` None), or closing the cycle from waypoint ``loop`` to the end through an accepting
    transition (the last point is the loop point)."""
    letter = lambda p: frozenset(n for n, r in zip(names, regions) if r.contains(p, BOUNDARY_TOL))  # noqa: E731
    words = [segment_word(names, regions, p, q) for p, q in zip(points[:-1], points[1:])]
    states = {(q, False) for q in aut.start(letter(points[0]))}
    at_loop = states if loop == 0 else set()
    for k, w in enumerate(words):
        states = {(t, acc or a) for q, acc in states for t, a in aut.read(q, w)}
        if loop is not None and k + 1 == loop:
            at_loop = {(q, False) for q, _ in states}
    if loop is None:
        return any(aut.hover_ok(q, letter(points[-1])) for q, _ in states)
    closed = {(q, False) for q, _ in at_loop}
    for w in words[loop:]:
        closed = {(t, acc or a) for q, acc in closed for t, a in aut.read(q, w)}
    return any(acc and (q, False) in at_loop for q, acc in closed)


def first_schedule(formula: Formula, world: World, cfg: PlannerConfig, x0: np.ndarray) -> Optional[PlanResult]:
    """The schedule as a plan at the fine steps (:func:`~.timeline.stamp`), or None (no free cells,
    none found, too long).  The path is shortened (:func:`~.timeline.smooth`) when the automaton
    still accepts it."""
    x0 = np.asarray(x0, float)
    found = search(formula, world, cfg, x0[:3], cfg.loop)
    if found is None:
        return None
    points, loop, visit = found
    visit = visit.copy()
    lo, hi = free_cells(world, cfg.margin)
    names = sorted(atoms(formula))
    regions = [world.regions[n] for n in names]
    letter = lambda p: frozenset(n for n, r in zip(names, regions) if r.contains(p, BOUNDARY_TOL))  # noqa: E731
    for k in range(1, len(points)):  # a waypoint that touches a region its moves do not cross
        around = [letter(0.5 * (points[k] + points[j])) for j in (k - 1, k + 1) if j < len(points)]
        visit[k] |= any(not letter(points[k]) <= m for m in around)
    keep = set(np.flatnonzero(visit).tolist()) | {0} | (set() if loop is None else {loop, len(points) - 1})
    short = smooth(points, lo, hi, keep, lambda p: [r.box for r in regions if r.contains(p, BOUNDARY_TOL)])
    if accepts(buchi(formula), names, regions, short, loop):
        points = short
    return stamp(points, loop, cfg, x0, MAX_STRETCH, dwell=keep - {0})


def scheduled(planner, formula: Formula, cfg: PlannerConfig, x0: np.ndarray, times: tuple, timing):
    """The planner's first stage in obstacle worlds: the fine MILP restricted to :func:`first_schedule`
    within ``± schedule_window`` steps, with no node limit, until its first plan or ``COARSE_RETRY_END``
    of the time limit, then the planner's local search → :class:`~.certify.Attempt`; else a note
    why not (the coarse plans follow with what is left).  ``times``: ``(stage start, end of the
    shortcut's shares, deadline)``."""
    from .certify import Attempt, certified_target, effort_bound
    from .planner import COARSE_RETRY_END

    t_stage, shortcut_end, deadline = times
    with timing.stage("coarse"):
        sched = first_schedule(formula, planner.world, cfg, x0)
    if sched is None:
        return ""
    hover = sched.loop_index == cfg.horizon - 1
    target = certified_target(effort_bound(formula, planner.world, cfg, x0, hover), cfg)
    first = min(deadline, t_stage + COARSE_RETRY_END * cfg.time_limit)
    out = planner._solve(formula, cfg.replace(pass_max_nodes=0, max_improving_solutions=1), x0, hover, first,
                         timing, sched, width=cfg.schedule_window, target=target)
    if not planner._better(formula, cfg, x0, out, math.inf, timing):
        return f" (the free-cell schedule found none: {out.outcome.value})"
    share = min(deadline, max(shortcut_end, time.perf_counter() + 0.5 * cfg.refine_time_share * cfg.time_limit))
    return Attempt(planner._improve(formula, cfg, x0, hover, out, share, timing, target), hover, refined=True)
